//! `probe`: a proximity probe carried by a robot finger reconstructs the convex part where it
//! rests (Adler, Panahi, van der Stappen & Goldberg, Algorithm 1).
//!
//! The readings come from the live world through [`SceneProbe`]: each is the exact distance to
//! the nearest part's collider polygon at its current pose (−1 inside a part). Every probe is
//! logged on [`PROBES_TOPIC`] with its point, its reading and the known disk; the result goes on
//! `/estimates`; and the action draws on `/scene`, in the `world` frame, what the paper draws in
//! Fig. 1: the known disk D, every probe's p-disk (its point and the circle of its reading), the
//! finger's route from its home through the probes, and the reconstructed polygon; and, under
//! `probe/<name>/fig1`, the state of the run a third of the way through (or where it stopped,
//! if it failed): the cp-disks still open, the condensed ones with a stretch of their
//! supporting line, the boundary of the neighbour-infeasible region R, and the query points Q
//! (filled where they are in Q*).

use super::super::run::{Runner, Stop};
use crate::geometry::{Point, Polygon};
use crate::log::{self, Disc, Label, Level, LogError, Polyline, Rgba, SceneEntity};
use crate::sensing::probing::{
    acute_angles, probe_bound, reconstruct, reconstruct_traced, vertex_mismatch, Disk, FigureState,
    NoisyOracle, ProbeOptions, ProbeOracle, ProbeRecord, Reconstruction, RecordingOracle,
    ReplayOracle, Tolerances,
};
use crate::sensing::scene::SceneProbe;
use rand::Rng;
use serde_json::{json, Value};

/// The topic of proximity-probe readings: one message per probe, in the order they were made.
pub const PROBES_TOPIC: &str = "/probes";
/// The schema name of a reading on [`PROBES_TOPIC`].
pub const PROBE_SCHEMA: &str = "tabletop.ProbeReading";

/// The JSON schema of one probe reading.
fn probe_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": PROBE_SCHEMA,
        "description": "One proximity probe placed by a robot finger: where, what it read, and the known disk D of the reconstruction it belongs to (Adler et al., Algorithm 1).",
        "type": "object",
        "properties": {
            "probe": {"type": "string", "description": "The world probe's name."},
            "part": {"type": "string", "description": "The part being reconstructed."},
            "index": {"type": "integer", "minimum": 0, "description": "0-based index of the probe in its run."},
            "point": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2, "description": "Where the probe was placed, world frame."},
            "reading": {"type": "number", "description": "Distance to the nearest part boundary (world units), or −1 inside a part; the probe's p-disk has this radius."},
            "disk": {
                "type": "object",
                "description": "The known disk D that contains the part.",
                "properties": {
                    "center": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
                    "radius": {"type": "number"}
                },
                "required": ["center", "radius"],
                "additionalProperties": false
            }
        },
        "required": ["probe", "part", "index", "point", "reading", "disk"],
        "additionalProperties": false
    })
}

/// The known disk D.
const DISK: Rgba = Rgba::new(0.45, 0.45, 0.45, 0.9);
/// Probe points and their p-disks.
const READING: Rgba = Rgba::new(0.58, 0.20, 0.72, 0.8);
/// The finger's route.
const FINGER: Rgba = Rgba::new(0.58, 0.20, 0.72, 0.3);
/// The reconstructed polygon.
const RECONSTRUCTED: Rgba = Rgba::rgb(0.10, 0.60, 0.20);
/// ∂R, the boundary of the neighbour-infeasible region.
const REGION: Rgba = Rgba::rgb(0.90, 0.49, 0.13);
/// Query points (Q; filled for Q*).
const QUERY: Rgba = Rgba::rgb(0.15, 0.68, 0.38);
/// cp-disks: open ones, condensed ones and their supporting lines.
const CP_DISK: Rgba = Rgba::new(0.0, 0.0, 0.0, 0.8);

/// The Fig. 1 entity: `figure`'s cp-disks, ∂R and query points.
fn figure_entity(probe: &str, figure: &FigureState, size: f64) -> SceneEntity {
    let thin = 0.01 * size;
    let mut e = SceneEntity::new(format!("probe/{probe}/fig1"), "world");
    for c in &figure.open_disks {
        e = e.disc(Disc {
            centre: c.center,
            radius: c.radius,
            colour: CP_DISK,
            filled: false,
        });
    }
    let l = 0.3 * size;
    for (p, u) in &figure.condensed {
        e = e
            .polyline(Polyline {
                points: vec![p - l * u, p + l * u],
                closed: false,
                colour: CP_DISK.with_alpha(0.4),
                thickness: thin,
            })
            .disc(Disc {
                centre: *p,
                radius: 0.02 * size,
                colour: CP_DISK,
                filled: true,
            });
    }
    for piece in &figure.region {
        e = e.polyline(Polyline {
            points: piece.clone(),
            closed: false,
            colour: REGION,
            thickness: 1.5 * thin,
        });
    }
    for (q, star) in &figure.query {
        e = e.disc(Disc {
            centre: *q,
            radius: 0.04 * size,
            colour: QUERY,
            filled: *star,
        });
    }
    if let Some(d) = figure.disk {
        e = e.label(Label {
            at: d.center + crate::geometry::Vector::new(0.0, -d.radius * 1.12),
            text: format!(
                "R and Q after {} probes ({} open cp-disks, {} query points)",
                figure.after_probes,
                figure.open_disks.len(),
                figure.query.len()
            ),
            size: 0.12 * size,
        });
    }
    e
}

/// Whether every probe lies outside the true polygon, judged by the polygon itself (exact
/// predicates), not by the reading: `Ok` with the smallest distance from a probe to the
/// boundary, or `Err` with the indices of the probes strictly inside or on the boundary (a
/// reading of −1 is also counted as inside, whatever the geometry says).
fn records_outside(truth: &Polygon, records: &[ProbeRecord]) -> Result<f64, Vec<usize>> {
    let inside: Vec<usize> = records
        .iter()
        .filter(|r| truth.contains(&r.point) || r.reading < 0.0)
        .map(|r| r.index)
        .collect();
    if inside.is_empty() {
        Ok(records
            .iter()
            .map(|r| truth.boundary_distance(&r.point))
            .fold(f64::INFINITY, f64::min))
    } else {
        Err(inside)
    }
}

/// What one probing run drew on the scene.
struct Drawing<'a> {
    probe: &'a str,
    home: Point,
    disk: Disk,
    records: &'a [ProbeRecord],
    vertices: &'a [Point],
    size: f64,
}

fn probe_entities(d: &Drawing) -> Vec<SceneEntity> {
    let frame = "world";
    let thin = 0.01 * d.size;
    let disk = SceneEntity::new(format!("probe/{}/disk", d.probe), frame)
        .disc(Disc {
            centre: d.disk.center,
            radius: d.disk.radius,
            colour: DISK,
            filled: false,
        })
        .label(Label {
            at: d.disk.center + crate::geometry::Vector::new(0.0, d.disk.radius * 1.05),
            text: format!("D ({} probes)", d.records.len()),
            size: 0.15 * d.size,
        });
    let mut readings = SceneEntity::new(format!("probe/{}/readings", d.probe), frame);
    for r in d.records {
        readings = readings.disc(Disc {
            centre: r.point,
            radius: 0.025 * d.size,
            colour: READING,
            filled: true,
        });
        if r.reading > 0.0 {
            readings = readings.disc(Disc {
                centre: r.point,
                radius: r.reading,
                colour: READING.with_alpha(0.35),
                filled: false,
            });
        }
    }
    let mut route = vec![d.home];
    route.extend(d.records.iter().map(|r| r.point));
    route.push(d.home);
    let finger = SceneEntity::new(format!("probe/{}/finger", d.probe), frame).polyline(Polyline {
        points: route,
        closed: false,
        colour: FINGER,
        thickness: thin,
    });
    let mut out = vec![disk, readings, finger];
    if d.vertices.len() >= 3 {
        out.push(
            SceneEntity::new(format!("probe/{}/reconstruction", d.probe), frame).polyline(
                Polyline {
                    points: d.vertices.to_vec(),
                    closed: true,
                    colour: RECONSTRUCTED,
                    thickness: 2.0 * thin,
                },
            ),
        );
    }
    out
}

impl Runner<'_> {
    /// The `probe` action: see [`crate::scenario::Action::Probe`].
    pub(in crate::scenario) fn probe(
        &mut self,
        part: &str,
        probe: &str,
        disk: Disk,
        tolerance: f64,
    ) -> Result<(), Stop> {
        let t = self.sim.time();
        let i = self.index(part);
        let def = self
            .sc
            .world
            .probes
            .iter()
            .find(|p| p.name == probe)
            .expect("validated on load")
            .clone();
        let truth = self.sim.part_world_polygon(i);
        let size = self.sim.parts[i].polygon.radius_about_centroid();
        let tol = tolerance * size;
        let what_shape = format!(
            "probe `{probe}` reconstructs `{part}` at its pose: every vertex within {tol:.3e} units ({tolerance:.1e} of its size)"
        );
        let (n, k) = (truth.len(), acute_angles(truth.vertices()));
        let bound = probe_bound(n, k);
        let what_count = format!(
            "probe `{probe}` determines `{part}` within 3.5n + k + 2 = {bound} probes (n = {n}, k = {k})"
        );
        let what_outside = format!("no probe of `{probe}` lands inside `{part}`");
        if !disk.strictly_contains(&truth) {
            let msg = format!(
                "the known disk (centre ({}, {}), radius {}) does not strictly contain `{part}` where it rests ({}): nothing was probed",
                disk.center.x,
                disk.center.y,
                disk.radius,
                self.sim.part_pose(i)
            );
            self.log.event(t, Level::Error, "probe", &msg)?;
            for what in [what_shape, what_count, what_outside] {
                self.implicit.push(log::Expectation {
                    what,
                    passed: false,
                    detail: msg.clone(),
                });
            }
            return Ok(());
        }
        // Drawn whether or not the probe is noisy, so that noise never shifts later draws.
        let seed: u64 = self.rng.random();
        let opts = ProbeOptions {
            tolerances: if def.noise > 0.0 {
                Tolerances::for_noise(def.noise, disk.radius)
            } else {
                Tolerances::default()
            },
            ..ProbeOptions::default()
        };
        let (result, records) = {
            let mut live = SceneProbe::new(&self.sim);
            let mut noisy;
            let inner: &mut dyn ProbeOracle = if def.noise > 0.0 {
                noisy = NoisyOracle::new(&mut live, def.noise, seed);
                &mut noisy
            } else {
                &mut live
            };
            let mut rec = RecordingOracle::new(inner);
            let result = reconstruct_traced(&mut rec, disk, &opts);
            (result, rec.records)
        };
        // Fig. 1: a finished run's state a third of the way through, from its own readings
        // replayed; a failed run's state where it stopped.
        let figure = match &result {
            Ok(r) => {
                let third = ProbeOptions {
                    figure_at: Some((r.count() / 3).max(2)),
                    ..opts
                };
                reconstruct(&mut ReplayOracle::new(&records), disk, &third)
                    .ok()
                    .map(|m| m.figure)
            }
            Err(f) => f.figure.clone(),
        };
        let result = result.map_err(|f| f.error);
        self.log_probes(probe, part, &disk, &records)?;
        let vertices: Vec<Point> = match &result {
            Ok(r) => r.vertices.clone(),
            Err(_) => Vec::new(),
        };
        let mut entities = probe_entities(&Drawing {
            probe,
            home: def.home,
            disk,
            records: &records,
            vertices: &vertices,
            size,
        });
        if let Some(f) = &figure {
            entities.push(figure_entity(probe, f, size));
        }
        self.log.scene(t, &entities)?;
        let outside = records_outside(&truth, &records);
        self.implicit.push(log::Expectation {
            what: what_outside,
            passed: outside.is_ok(),
            detail: match outside {
                Ok(d) => format!(
                    "{} probes, all outside; the nearest is {d:.3e} units from the boundary",
                    records.len()
                ),
                Err(inside) => format!(
                    "{} of {} probes inside (first: #{})",
                    inside.len(),
                    records.len(),
                    inside[0]
                ),
            },
        });
        match result {
            Ok(r) => self.probe_result(
                part,
                probe,
                &truth,
                &r,
                (tol, bound),
                [what_shape, what_count],
            ),
            Err(e) => {
                let msg = format!("after {} probes: {e}", records.len());
                self.log_estimate(
                    t,
                    &json!({"method": "probe", "part": part, "probe": probe, "count": records.len(), "bound": bound, "vertices": [], "error": e.to_string()}),
                )?;
                self.log.event(t, Level::Error, "probe", &msg)?;
                for what in [what_shape, what_count] {
                    self.implicit.push(log::Expectation {
                        what,
                        passed: false,
                        detail: msg.clone(),
                    });
                }
                Ok(())
            }
        }
    }

    /// Logs a finished reconstruction and records its two expectations.
    fn probe_result(
        &mut self,
        part: &str,
        probe: &str,
        truth: &Polygon,
        r: &Reconstruction,
        (tol, bound): (f64, f64),
        [what_shape, what_count]: [String; 2],
    ) -> Result<(), Stop> {
        let t = self.sim.time();
        let err = vertex_mismatch(truth.vertices(), &r.vertices);
        let same_n = r.vertices.len() == truth.len();
        self.log_estimate(
            t,
            &json!({"method": "probe", "part": part, "probe": probe, "count": r.count(), "bound": bound,
                "acute": r.acute, "phase1_probes": r.phase1_probes,
                "vertices": r.vertices.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>(),
                "max_vertex_error": err, "error": null}),
        )?;
        self.log.event(
            t,
            Level::Info,
            "probe",
            &format!(
                "`{probe}` reconstructed `{part}` as a {}-gon with {} probes (bound {bound}); largest vertex error {err:.3e}",
                r.vertices.len(),
                r.count()
            ),
        )?;
        self.implicit.push(log::Expectation {
            what: what_shape,
            passed: same_n && err <= tol,
            detail: format!(
                "{} vertices reconstructed for {} true ones; largest vertex error {err:.3e} units",
                r.vertices.len(),
                truth.len()
            ),
        });
        self.implicit.push(log::Expectation {
            what: what_count,
            passed: r.count() as f64 <= bound,
            detail: format!("{} probes ({} in phase 1)", r.count(), r.phase1_probes),
        });
        Ok(())
    }

    /// Logs each probe on [`PROBES_TOPIC`].
    fn log_probes(
        &mut self,
        probe: &str,
        part: &str,
        disk: &Disk,
        records: &[ProbeRecord],
    ) -> Result<(), LogError> {
        let t = self.sim.time();
        self.log
            .register_json(PROBES_TOPIC, PROBE_SCHEMA, &probe_schema())?;
        for r in records {
            self.log.json(
                PROBES_TOPIC,
                t,
                &json!({"probe": probe, "part": part, "index": r.index, "point": [r.point.x, r.point.y],
                    "reading": r.reading, "disk": {"center": [disk.center.x, disk.center.y], "radius": disk.radius}}),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;

    #[test]
    fn records_outside_names_probes_inside_on_the_boundary_or_reading_inside() {
        let square =
            Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(2.0, 2.0), pt(0.0, 2.0)]).unwrap();
        let rec = |index: usize, x: f64, y: f64, reading: f64| ProbeRecord {
            index,
            point: pt(x, y),
            reading,
        };
        // Outside: the nearest is (3, 1), 1 from the edge x = 2.
        let out = [rec(0, 3.0, 1.0, 1.0), rec(1, -2.0, -2.0, 8f64.sqrt())];
        assert_eq!(records_outside(&square, &out), Ok(1.0));
        // Inside (1, 1), on the boundary (2, 1), and a reading of -1 where the geometry says
        // outside: all three are named.
        let bad = [
            rec(0, 3.0, 1.0, 1.0),
            rec(1, 1.0, 1.0, -1.0),
            rec(2, 2.0, 1.0, 0.0),
            rec(3, 5.0, 5.0, -1.0),
        ];
        assert_eq!(records_outside(&square, &bad), Err(vec![1, 2, 3]));
    }
}
