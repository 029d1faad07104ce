//! `form_cage`, `transport` and `disturb`: disc robots carry a part in a deforming cage
//! (Vongmasa & Sudsang, "Coverage Diameters of Polygons", §II, Lemma 1), checked and logged on
//! `/cage` before every step; seeded random gusts push the part about.
//!
//! Faults: the part wholly outside the ring ([`CageStep::released`], the escape Lemma 1 rules
//! out), or a gap at or above the bound the controllers keep. The centre-of-mass test
//! ([`CageStep::escaped`]) is logged but is no fault: a part whose chord through its centre of
//! mass is shorter than a gap can show its centre of mass outside the ring while still caged.

use super::super::draw::colours;
use super::super::run::{Runner, Stop};
use crate::geometry::{Point, Polygon, Vector};
use crate::log::{self, Disc, Level, Polyline, Rgba, SceneEntity};
use crate::sim::{
    random_disturbance, CageController, CageStep, ControllerParams, DisturbanceScale,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;

/// The topic of the per-step cage record.
pub const CAGE_TOPIC: &str = "/cage";
/// The topic of the disturbance gusts.
pub const DISTURBANCE_TOPIC: &str = "/disturbance";

/// The part and its robots at one logged step.
#[derive(Clone, Debug)]
pub struct CageFrame {
    /// Simulation time (s).
    pub time: f64,
    /// The part in world coordinates.
    pub part: Polygon,
    /// Robot centres, in ring order.
    pub robots: Vec<Point>,
    /// Largest surface gap between ring neighbours.
    pub max_gap: f64,
}

/// What one cage did during a run: its constants, the paths it was sent along, and a frame at
/// every logged step (for pictures and reports).
#[derive(Clone, Debug)]
pub struct CageTrace {
    /// The caged part's instance name.
    pub part: String,
    /// Robot radius.
    pub radius: f64,
    /// The part's coverage diameter.
    pub phi_cov: f64,
    /// The waypoints of each transport, in order.
    pub paths: Vec<Vec<Point>>,
    /// One frame per logged step.
    pub frames: Vec<CageFrame>,
}

/// A live cage in the runner, with what the checks have seen so far.
pub(in crate::scenario) struct CageRun {
    pub(in crate::scenario) ctrl: CageController,
    /// Steps checked.
    pub(in crate::scenario) checked: u64,
    /// Steps at which the centre of mass was outside the ring (logged, not a fault).
    pub(in crate::scenario) com_escapes: u64,
    /// When the part was first wholly outside the ring.
    pub(in crate::scenario) released_at: Option<f64>,
    /// Deepest robot overlap into the part seen (a check on the contact solver).
    pub(in crate::scenario) penetration: f64,
    /// Smallest margin `φ_cov − max_gap` seen, and when.
    pub(in crate::scenario) worst_margin: Option<(f64, f64)>,
    /// The last waypoint of the last transport.
    pub(in crate::scenario) goal: Option<Point>,
    /// When the controller reported arrival in the current transport.
    pub(in crate::scenario) arrived_at: Option<f64>,
    pub(in crate::scenario) trace: CageTrace,
}

/// Seeded gusts on one part.
pub(in crate::scenario) struct DisturbRun {
    part: usize,
    accel: f64,
    gust_steps: u64,
    /// Steps left (`None`: to the end of the run).
    left: Option<u64>,
    applied: u64,
    rng: ChaCha8Rng,
    force: Vector,
    torque: f64,
}

/// The JSON schema of a `/disturbance` message.
pub fn disturbance_schema() -> serde_json::Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "tabletop.Disturbance",
        "description": "A new random gust on a part: a force through its centre of mass and a torque, held until the next gust.",
        "type": "object",
        "properties": {
            "part": {"type": "string"},
            "force": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
            "torque": {"type": "number"},
            "accel_cap": {"type": "number", "description": "Largest acceleration of the gusts after the tunnelling cap."}
        },
        "required": ["part", "force", "torque", "accel_cap"]
    })
}

/// The JSON schema of a `/cage` message.
pub fn cage_schema() -> serde_json::Value {
    let pair = json!({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2});
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "tabletop.Cage",
        "description": "A cage of disc robots around a part, checked before a step (Vongmasa & Sudsang, Lemma 1: caged while every gap is below phi_cov).",
        "type": "object",
        "properties": {
            "part": {"type": "string", "description": "The caged part."},
            "robots": {"type": "array", "items": pair, "description": "Robot centres in ring order."},
            "radius": {"type": "number", "description": "Robot radius."},
            "max_gap": {"type": "number", "description": "Largest surface gap between ring neighbours (centre distance - 2r)."},
            "max_gap_pair": {"type": "array", "items": {"type": "integer"}, "description": "The ring neighbours with the largest gap."},
            "phi_cov": {"type": "number", "description": "The part's coverage diameter."},
            "g_max": {"type": "number", "description": "The gap bound the controllers keep."},
            "margin": {"type": "number", "description": "phi_cov - max_gap: positive while Lemma 1's condition holds."},
            "escaped": {"type": "boolean", "description": "Centre of mass outside the ring polygon or winding number 0 (not a fault)."},
            "released": {"type": "boolean", "description": "The part wholly outside the ring: an escape (a fault)."},
            "winding": {"type": "integer", "description": "Winding number of the ring about the centre of mass."},
            "com": pair,
            "reference": pair,
            "penetration": {"type": "number", "description": "Deepest robot overlap into the part."},
            "arrived": {"type": "boolean", "description": "The centre of mass is within the arrival tolerance of the transport's goal."}
        },
        "required": ["part", "robots", "max_gap", "phi_cov", "g_max", "margin", "escaped", "released", "winding", "com"]
    })
}

fn xy(p: &Point) -> [f64; 2] {
    [p.x, p.y]
}

impl Runner<'_> {
    pub(in crate::scenario) fn form_cage(
        &mut self,
        part: &str,
        margin: Option<f64>,
        params: &ControllerParams,
        radius: f64,
        friction: f64,
    ) -> Result<(), Stop> {
        let t = self.sim.time();
        let i = self.index(part);
        let fault = |e: &dyn std::fmt::Display| Stop::Fault(format!("form_cage `{part}`: {e}"));
        let phi = crate::caging::coverage_diameter(&self.sim.parts[i].polygon)
            .map_err(|e| fault(&e))?
            .phi_cov;
        let margin = margin.unwrap_or(params.gap_band * phi);
        let seed: u64 = self.rng.random();
        let ctrl = CageController::form(&mut self.sim, i, radius, margin, friction, seed, *params)
            .map_err(|e| fault(&e))?;
        self.log
            .register_json(CAGE_TOPIC, "tabletop.Cage", &cage_schema())?;
        let idx = ctrl.robot_indices();
        self.log.event(
            t,
            Level::Info,
            "form_cage",
            &format!(
                "{} robots of radius {radius} around `{part}`: φ_cov = {phi:.4}, gaps below φ_cov − {margin:.4} = {:.4}",
                idx.len(),
                phi - margin
            ),
        )?;
        self.cages.push(CageRun {
            ctrl,
            checked: 0,
            com_escapes: 0,
            released_at: None,
            penetration: 0.0,
            worst_margin: None,
            goal: None,
            arrived_at: None,
            trace: CageTrace {
                part: part.to_string(),
                radius,
                phi_cov: phi,
                paths: Vec::new(),
                frames: Vec::new(),
            },
        });
        let c = self.cages.len() - 1;
        let centres = self.cage_centres(c);
        let entity = self.cage_entity(c, &centres, None);
        self.log.scene(t, &[entity])?;
        Ok(())
    }

    /// The cage around part instance `part`.
    pub(in crate::scenario) fn cage_of(&self, part: &str) -> Option<usize> {
        let i = self.sim.part_index(part)?;
        self.cages.iter().position(|c| c.ctrl.part() == i)
    }

    /// `bound` is the gap bound in world units or as a multiple of `φ_cov` (at most one set).
    pub(in crate::scenario) fn transport(
        &mut self,
        part: &str,
        path: &[Point],
        speed: f64,
        bound: (Option<f64>, Option<f64>),
        tolerance: f64,
        timeout: Option<f64>,
    ) -> Result<(), Stop> {
        let t = self.sim.time();
        let c = self
            .cage_of(part)
            .expect("validated on load: form_cage comes first");
        let fault = |e: &dyn std::fmt::Display| Stop::Fault(format!("transport `{part}`: {e}"));
        let cage = &mut self.cages[c];
        let phi = cage.ctrl.phi_cov();
        let g_max = match bound {
            (Some(g), _) => g,
            (None, Some(ratio)) => ratio * phi,
            (None, None) => phi,
        };
        cage.ctrl
            .set_arrival_tolerance(tolerance)
            .map_err(|e| fault(&e))?;
        cage.ctrl
            .start_transport_in(Some(&self.sim), path.to_vec(), speed, g_max)
            .map_err(|e| fault(&e))?;
        let goal = *path.last().expect("validated on load: a waypoint at least");
        cage.goal = Some(goal);
        cage.arrived_at = None;
        cage.trace.paths.push(path.to_vec());
        let com = self.sim.part_com(self.cages[c].ctrl.part());
        let length: f64 = std::iter::once(com)
            .chain(path.iter().copied())
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| (w[1] - w[0]).norm())
            .sum();
        let timeout = timeout.unwrap_or(length / speed + 10.0);
        self.log.event(
            t,
            Level::Info,
            "transport",
            &format!(
                "carry `{part}` through {} waypoints ({length:.1} units) at {speed} units/s, gaps below g_max = {g_max:.4}, to within {tolerance} of ({:.2}, {:.2})",
                path.len(),
                goal.x,
                goal.y
            ),
        )?;
        let mut line = vec![com];
        line.extend_from_slice(path);
        self.log.scene(
            t,
            &[
                SceneEntity::new(format!("path/{part}"), "world").polyline(Polyline {
                    points: line,
                    closed: false,
                    colour: Rgba::rgb(0.6, 0.6, 0.6),
                    thickness: 0.5,
                }),
            ],
        )?;
        for _ in 0..self.steps_for(timeout) {
            self.step()?;
            if let Some(at) = self.cages[c].arrived_at {
                let com = self.sim.part_com(self.cages[c].ctrl.part());
                self.log.event(
                    self.sim.time(),
                    Level::Info,
                    "transport",
                    &format!(
                        "`{part}` arrived at t = {at:.3} s: centre of mass ({:.2}, {:.2}), {:.3} from the goal",
                        com.x,
                        com.y,
                        (com - goal).norm()
                    ),
                )?;
                return Ok(());
            }
        }
        let com = self.sim.part_com(self.cages[c].ctrl.part());
        let msg = format!(
            "`{part}` did not arrive within {timeout:.1} s: centre of mass ({:.2}, {:.2}) is {:.3} from the goal",
            com.x,
            com.y,
            (com - goal).norm()
        );
        self.log
            .event(self.sim.time(), Level::Warning, "transport", &msg)?;
        self.implicit.push(log::Expectation {
            what: format!("`{part}` arrives within {timeout:.1} s"),
            passed: false,
            detail: msg,
        });
        Ok(())
    }

    pub(in crate::scenario) fn disturb(
        &mut self,
        part: &str,
        accel: f64,
        gust: f64,
        duration: Option<f64>,
    ) -> Result<(), Stop> {
        let t = self.sim.time();
        let i = self.index(part);
        let gust_steps = self.steps_for(gust);
        let left = duration.map(|d| self.steps_for(d));
        let seed: u64 = self.rng.random();
        self.log.register_json(
            DISTURBANCE_TOPIC,
            "tabletop.Disturbance",
            &disturbance_schema(),
        )?;
        self.disturbances.push(DisturbRun {
            part: i,
            accel,
            gust_steps,
            left,
            applied: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
            force: Vector::zeros(),
            torque: 0.0,
        });
        self.log.event(
            t,
            Level::Info,
            "disturb",
            &format!(
                "random gusts on `{part}` up to {accel} units/s², a new one every {gust} s, {}",
                duration.map_or("to the end of the run".to_string(), |d| format!(
                    "for {d} s"
                ))
            ),
        )?;
        Ok(())
    }

    /// Robot centres of cage `c`, in ring order.
    fn cage_centres(&self, c: usize) -> Vec<Point> {
        let all = self.sim.robot_centres();
        self.cages[c]
            .ctrl
            .robot_indices()
            .iter()
            .map(|&k| all[k])
            .collect()
    }

    /// The robots and their ring on `/scene`; the largest gap is drawn green while the margin
    /// is above the attraction band, orange while positive, red at or below 0.
    fn cage_entity(&self, c: usize, centres: &[Point], step: Option<&CageStep>) -> SceneEntity {
        let cage = &self.cages[c];
        let r = cage.ctrl.radius();
        let mut e =
            SceneEntity::new(format!("cage/{}", cage.trace.part), "world").polyline(Polyline {
                points: centres.to_vec(),
                closed: true,
                colour: colours::ROBOT.with_alpha(0.5),
                thickness: 0.5,
            });
        for p in centres {
            e = e.disc(Disc {
                centre: *p,
                radius: r,
                colour: colours::ROBOT,
                filled: true,
            });
        }
        if let Some(s) = step {
            let (a, b) = s.max_gap_pair;
            let phi = cage.ctrl.phi_cov();
            let colour = if s.margin > 0.15 * phi {
                Rgba::rgb(0.2, 0.7, 0.3)
            } else if s.margin > 0.0 {
                Rgba::rgb(0.95, 0.6, 0.1)
            } else {
                Rgba::rgb(0.9, 0.15, 0.15)
            };
            if a < centres.len() && b < centres.len() {
                e = e.polyline(Polyline {
                    points: vec![centres[a], centres[b]],
                    closed: false,
                    colour,
                    thickness: 1.5,
                });
            }
        }
        e
    }

    /// Before every step: each cage's controllers run and the cage is checked (and logged every
    /// `log_every` steps, and at a fault); then the gusts act.
    pub(in crate::scenario) fn before_step(&mut self) -> Result<(), Stop> {
        let log_now = self.sim.steps().is_multiple_of(self.sc.log_every as u64);
        for c in 0..self.cages.len() {
            let s = self.cages[c].ctrl.control(&mut self.sim);
            let centres = self.cage_centres(c);
            let cage = &mut self.cages[c];
            let phi = cage.ctrl.phi_cov();
            let g_max = cage.ctrl.g_max();
            cage.checked += 1;
            cage.com_escapes += s.escaped as u64;
            cage.penetration = cage.penetration.max(s.penetration);
            if cage.worst_margin.is_none_or(|(m, _)| s.margin < m) {
                cage.worst_margin = Some((s.margin, s.time));
            }
            if s.arrived && cage.goal.is_some() && cage.arrived_at.is_none() {
                cage.arrived_at = Some(s.time);
            }
            let released = s.released && cage.released_at.is_none();
            if released {
                cage.released_at = Some(s.time);
            }
            let lost_bound = s.max_gap >= g_max;
            // A robot sunk into the part beyond its own radius means the contact solver has let
            // the part through it: what follows is not physics, and an escape would be a lie.
            let r = cage.ctrl.radius();
            let crushed = s.penetration > r;
            let part = cage.trace.part.clone();
            if log_now || released || lost_bound || crushed {
                let i = cage.ctrl.part();
                let winding = crate::caging::winding_number(&centres, &s.com);
                cage.trace.frames.push(CageFrame {
                    time: s.time,
                    part: self.sim.part_world_polygon(i),
                    robots: centres.clone(),
                    max_gap: s.max_gap,
                });
                let (a, b) = s.max_gap_pair;
                self.log.json(
                    CAGE_TOPIC,
                    s.time,
                    &json!({
                        "part": part,
                        "robots": centres.iter().map(xy).collect::<Vec<_>>(),
                        "radius": cage.ctrl.radius(),
                        "max_gap": s.max_gap,
                        "max_gap_pair": [a, b],
                        "phi_cov": phi,
                        "g_max": g_max,
                        "margin": s.margin,
                        "escaped": s.escaped,
                        "released": s.released,
                        "winding": winding,
                        "com": xy(&s.com),
                        "reference": xy(&s.reference),
                        "penetration": s.penetration,
                        "arrived": s.arrived,
                    }),
                )?;
                let entity = self.cage_entity(c, &centres, Some(&s));
                self.log.scene(s.time, &[entity])?;
            }
            if crushed {
                return Err(Stop::Fault(format!(
                    "the contact solver failed around `{part}` at t = {:.3} s: a robot overlaps the part by {:.4}, more than its radius {}; the run stops before it reports a tunnelled part as an escape",
                    s.time, s.penetration, r
                )));
            }
            if released {
                let (a, b) = s.max_gap_pair;
                return Err(Stop::Fault(format!(
                    "`{part}` escaped its cage at t = {:.3} s: the part is wholly outside the ring of {} robots (largest gap {:.4} between robots {a} and {b}, φ_cov = {phi:.4})",
                    s.time,
                    centres.len(),
                    s.max_gap
                )));
            }
            if lost_bound {
                let (a, b) = s.max_gap_pair;
                return Err(Stop::Fault(format!(
                    "the cage around `{part}` lost its gap bound at t = {:.3} s: the gap between robots {a} and {b} is {:.4} ≥ g_max = {g_max:.4} (φ_cov = {phi:.4})",
                    s.time, s.max_gap
                )));
            }
        }
        let dt = self.sim.dt();
        for d in &mut self.disturbances {
            if d.left == Some(0) {
                continue;
            }
            if d.applied.is_multiple_of(d.gust_steps) {
                let poly = &self.sim.parts[d.part].polygon;
                let scale = match self.cages.iter().find(|c| c.ctrl.part() == d.part) {
                    Some(c) => DisturbanceScale::capped(
                        d.accel,
                        d.gust_steps as f64 * dt,
                        dt,
                        c.ctrl.radius(),
                        poly,
                    ),
                    None => DisturbanceScale {
                        accel: d.accel,
                        lever: 0.5 * poly.radius_about_centroid(),
                    },
                };
                let mass = self.sim.parts[d.part].mass;
                (d.force, d.torque) = random_disturbance(&mut d.rng, mass, scale);
                self.log.json(
                    DISTURBANCE_TOPIC,
                    self.sim.time(),
                    &json!({
                        "part": self.sim.parts[d.part].name,
                        "force": [d.force.x, d.force.y],
                        "torque": d.torque,
                        "accel_cap": scale.accel,
                    }),
                )?;
            }
            self.sim.disturb(d.part, d.force, d.torque);
            d.applied += 1;
            if let Some(n) = &mut d.left {
                *n -= 1;
            }
        }
        Ok(())
    }

    /// The trace of every cage, for the run's report.
    pub(in crate::scenario) fn take_cage_traces(&mut self) -> Vec<CageTrace> {
        self.cages
            .iter_mut()
            .map(|c| {
                let empty = CageTrace {
                    part: c.trace.part.clone(),
                    radius: c.trace.radius,
                    phi_cov: c.trace.phi_cov,
                    paths: Vec::new(),
                    frames: Vec::new(),
                };
                std::mem::replace(&mut c.trace, empty)
            })
            .collect()
    }

    /// Expectations on a cage: `no_escape`, `caged`, `margin_positive`, `arrives`.
    pub(in crate::scenario) fn evaluate_cage(
        &self,
        part: &str,
        kind: CageCheck,
    ) -> log::Expectation {
        let what = match kind {
            CageCheck::NoEscape => format!("`{part}` never escapes its cage"),
            CageCheck::Caged => {
                format!("`{part}` ends caged: in the ring with every gap below φ_cov")
            }
            CageCheck::MarginPositive => {
                format!("the margin φ_cov − largest gap around `{part}` stays positive")
            }
            CageCheck::Arrives(tol) => {
                format!("`{part}` arrives within {tol} units of its transport's goal")
            }
        };
        let Some(c) = self.cage_of(part) else {
            return log::Expectation {
                what,
                passed: false,
                detail: "no cage was formed around the part".into(),
            };
        };
        let cage = &self.cages[c];
        let phi = cage.ctrl.phi_cov();
        let depth = format!(
            "deepest robot overlap into the part {:.3} (r = {})",
            cage.penetration,
            cage.ctrl.radius()
        );
        let (passed, detail) = match kind {
            CageCheck::NoEscape => match cage.released_at {
                Some(t) => (false, format!("wholly outside the ring at t = {t:.3} s; {depth}")),
                None => (
                    cage.checked > 0,
                    format!(
                        "never wholly outside the ring in {} checked steps (centre of mass outside the ring polygon at {} of them, which Lemma 1 allows); {depth}",
                        cage.checked, cage.com_escapes
                    ),
                ),
            },
            CageCheck::Caged => {
                let i = cage.ctrl.part();
                let centres = self.cage_centres(c);
                let poly = self.sim.part_world_polygon(i);
                let st = crate::caging::cage_status(
                    &poly,
                    self.sim.part_com(i),
                    &centres,
                    cage.ctrl.radius(),
                    phi,
                );
                // A part pressed by the robots may reach into a gap, across the segment between
                // two robot centres; it is still in the ring (and caged while that gap is below
                // φ_cov). Only a part wholly outside has left it.
                let k = centres.len();
                let crosses = (0..k).any(|j| {
                    poly.edges().any(|(u, v)| {
                        crate::geometry::predicates::segments_intersect(
                            &centres[j],
                            &centres[(j + 1) % k],
                            &u,
                            &v,
                        )
                    })
                });
                let place = if st.part_inside {
                    "wholly inside the ring"
                } else if crosses
                    || poly
                        .vertices()
                        .iter()
                        .any(|v| crate::caging::winding_number(&centres, v) != 0)
                {
                    "in the ring, reaching into a gap"
                } else {
                    "outside the ring"
                };
                (
                    place != "outside the ring" && st.max_gap < phi,
                    format!(
                        "part {place}; largest gap {:.4} vs φ_cov = {phi:.4}",
                        st.max_gap
                    ),
                )
            }
            CageCheck::MarginPositive => match cage.worst_margin {
                Some((m, t)) => (
                    m > 0.0,
                    format!(
                        "worst margin {m:.4} ({:.1} % of φ_cov = {phi:.4}) at t = {t:.3} s over {} checked steps",
                        100.0 * m / phi,
                        cage.checked
                    ),
                ),
                None => (false, "no step was checked after the cage formed".into()),
            },
            CageCheck::Arrives(tol) => match cage.goal {
                Some(g) => {
                    let com = self.sim.part_com(cage.ctrl.part());
                    let d = (com - g).norm();
                    (
                        d <= tol,
                        format!(
                            "final centre of mass ({:.3}, {:.3}) is {d:.3} from the goal ({:.3}, {:.3}){}",
                            com.x,
                            com.y,
                            g.x,
                            g.y,
                            cage.arrived_at
                                .map_or(String::new(), |t| format!("; arrived at t = {t:.3} s"))
                        ),
                    )
                }
                None => (false, "no transport ran for the part".into()),
            },
        };
        log::Expectation {
            what,
            passed,
            detail,
        }
    }
}

/// Which cage expectation to evaluate.
#[derive(Clone, Copy, Debug)]
pub(in crate::scenario) enum CageCheck {
    NoEscape,
    Caged,
    MarginPositive,
    Arrives(f64),
}
