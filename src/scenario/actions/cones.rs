//! `sense_cones`: cone sensors read the live part; Jia–Erdmann Algorithm 2 recovers its pose.
//!
//! Besides the readings (`/sensors/cones`) and the estimate (`/estimates`), the action draws on
//! `/scene`, in the `world` frame, what Jia & Erdmann draw in Fig. 2 and 6: each cone's two rays
//! from its site, the locus of the part's centroid in that cone (Algorithm 1), and the outline of
//! every candidate pose. Entity ids name the sensor set (`cones/cam_a+cam_b/...`), so a repeated
//! reading by the same sensors replaces the earlier picture and different sets stay side by side.

use super::super::run::{Runner, Stop};
use crate::geometry::{ConvexPolygon, Point, Pose};
use crate::log::{self, Label, Level, Polyline, Rgba, SceneEntity};
use crate::sensing::inscription::{one_cone_locus, Cone, PoseCandidate};
use serde_json::{json, Value};

/// The topic of cone readings: one message per sensor each time `sense_cones` reads it.
pub const CONES_TOPIC: &str = "/sensors/cones";
/// The schema name of a reading on [`CONES_TOPIC`].
pub const CONE_READING_SCHEMA: &str = "tabletop.ConeReading";

/// The JSON schema of a cone reading.
pub fn cone_reading_schema() -> Value {
    let vector =
        json!({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2});
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": CONE_READING_SCHEMA,
        "description": "One cone view of a part from a sensor site: its apex and the unit directions of its two outermost occluding rays, after the sensor's noise (Jia & Erdmann §2.2).",
        "type": "object",
        "properties": {
            "sensor": {"type": "string", "description": "The cone sensor's name."},
            "apex": {"description": "The sensor's site, world frame.", "type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
            "left": vector,
            "right": vector
        },
        "required": ["sensor", "apex", "left", "right"],
        "additionalProperties": false
    })
}

/// Cone rays.
const RAY: Rgba = Rgba::rgb(0.72, 0.53, 0.04);
/// The centroid's locus in one cone.
const LOCUS: Rgba = Rgba::new(0.55, 0.55, 0.55, 0.8);
/// A candidate pose whose tolerance holds the true pose.
const TRUE_CANDIDATE: Rgba = Rgba::rgb(0.17, 0.63, 0.17);
/// Any other candidate pose.
const OTHER_CANDIDATE: Rgba = Rgba::rgb(0.84, 0.15, 0.16);

/// The scene entities of one cone reading: per sensor its rays and centroid locus, then the
/// candidates. Rays run from the apex to 1.3 times the farthest candidate vertex (or true
/// vertex), so they pass every pose drawn.
fn cone_entities(
    set: &str,
    sensors: &[String],
    cones: &[Cone],
    hull: &ConvexPolygon,
    truth: &Pose,
    cands: &[PoseCandidate],
    hit: Option<usize>,
) -> Vec<SceneEntity> {
    let placed: Vec<ConvexPolygon> = cands.iter().map(|c| hull.transformed(&c.pose)).collect();
    let true_placed = hull.transformed(truth);
    let size = hull.radius_about_centroid().max(1e-9);
    let g = hull.centroid();
    let mut out = Vec::new();
    for (name, c) in sensors.iter().zip(cones) {
        let reach = placed
            .iter()
            .chain(std::iter::once(&true_placed))
            .flat_map(|p| p.vertices().iter())
            .map(|v| (v - c.apex).norm())
            .fold(0.0, f64::max)
            * 1.3;
        let ray = |d: &crate::geometry::Vector| Polyline {
            points: vec![c.apex, c.apex + d * reach],
            closed: false,
            colour: RAY,
            thickness: 0.01 * size,
        };
        out.push(
            SceneEntity::new(format!("cones/{set}/{name}/rays"), "world")
                .polyline(ray(&c.left))
                .polyline(ray(&c.right)),
        );
        let locus = one_cone_locus(hull, c);
        let mut e = SceneEntity::new(format!("cones/{set}/{name}/locus"), "world");
        for piece in &locus.pieces {
            let curve = piece.curve_of(&c.apex, &g);
            let steps = (((piece.hi - piece.lo) / 0.01).ceil() as usize).max(2);
            let points: Vec<Point> = (0..=steps)
                .map(|k| curve.at(piece.lo + (piece.hi - piece.lo) * k as f64 / steps as f64))
                .collect();
            e = e.polyline(Polyline {
                points,
                closed: false,
                colour: LOCUS,
                thickness: 0.005 * size,
            });
        }
        out.push(e);
    }
    let mut e = SceneEntity::new(format!("cones/{set}/candidates"), "world");
    for (k, (c, p)) in cands.iter().zip(&placed).enumerate() {
        let colour = if hit == Some(k) {
            TRUE_CANDIDATE
        } else {
            OTHER_CANDIDATE
        };
        e = e
            .polyline(Polyline {
                points: p.vertices().to_vec(),
                closed: true,
                colour,
                thickness: 0.015 * size,
            })
            .label(Label {
                at: c.pose.apply(&g),
                text: format!("{k}"),
                size: 0.15 * size,
            });
    }
    out.push(e);
    out
}

impl Runner<'_> {
    pub(in crate::scenario) fn sense_cones(
        &mut self,
        part: &str,
        sensors: &[String],
    ) -> Result<(), Stop> {
        use crate::sensing::inscription::{poses_from_cones, Tolerance};
        use crate::sensing::scene::{read_cone, StaticScene};
        use rand_distr::{Distribution, Normal};
        let t = self.sim.time();
        let i = self.index(part);
        // The sensors see this part alone (one part on the table).
        let scene = StaticScene {
            parts: vec![self.sim.part_world_polygon(i)],
        };
        let mut cones = Vec::new();
        let mut sigma: f64 = 0.0;
        for name in sensors {
            let s = self
                .sc
                .world
                .cone_sensors
                .iter()
                .find(|c| &c.name == name)
                .expect("validated on load");
            let tan = read_cone(&scene, &s.site)
                .map_err(|e| Stop::Fault(format!("cone sensor `{name}`: {e}")))?;
            let mut c = Cone::from_tangents(&tan);
            if s.noise > 0.0 {
                sigma = sigma.max(s.noise);
                let n = Normal::new(0.0, s.noise).expect("validated noise");
                let (a, b) = (n.sample(&mut self.rng), n.sample(&mut self.rng));
                c.left = Pose::new(0.0, 0.0, a).rotate(&c.left);
                c.right = Pose::new(0.0, 0.0, b).rotate(&c.right);
            }
            self.log
                .register_json(CONES_TOPIC, CONE_READING_SCHEMA, &cone_reading_schema())?;
            self.log.json(
                CONES_TOPIC,
                t,
                &json!({"sensor": name, "apex": [c.apex.x, c.apex.y], "left": [c.left.x, c.left.y], "right": [c.right.x, c.right.y]}),
            )?;
            cones.push(c);
        }
        let hull = self.sim.parts[i].polygon.convex_hull();
        let tol = if sigma > 0.0 {
            Tolerance::angular(sigma)
        } else {
            Tolerance::exact()
        };
        let truth = self.sim.part_pose(i);
        let what = format!(
            "the true pose of `{part}` is among the poses consistent with cones from {}",
            sensors.join(", ")
        );
        match poses_from_cones(&hull, &cones, &tol) {
            Ok(cands) => {
                let hit = cands.iter().position(|c| c.contains(&truth));
                self.log_estimate(
                    t,
                    &json!({"method": "cones", "part": part, "count": cands.len(), "true_pose_index": hit,
                        "poses": cands.iter().map(|c| json!({"x": c.pose.x, "y": c.pose.y, "theta": c.pose.theta, "residual": c.residual})).collect::<Vec<_>>()}),
                )?;
                let set = sensors.join("+");
                self.log.scene(
                    t,
                    &cone_entities(&set, sensors, &cones, &hull, &truth, &cands, hit),
                )?;
                self.log.event(
                    t,
                    Level::Info,
                    "sense_cones",
                    &format!("{} candidate poses from {} cones", cands.len(), cones.len()),
                )?;
                self.implicit.push(log::Expectation {
                    what,
                    passed: hit.is_some(),
                    detail: format!(
                        "{} candidates; true pose {truth} is {}",
                        cands.len(),
                        hit.map_or("missing".to_string(), |h| format!("candidate #{h}"))
                    ),
                });
            }
            Err(e) => {
                // The readings are still drawn, with no candidate.
                let set = sensors.join("+");
                self.log.scene(
                    t,
                    &cone_entities(&set, sensors, &cones, &hull, &truth, &[], None),
                )?;
                self.log
                    .event(t, Level::Error, "sense_cones", &e.to_string())?;
                self.implicit.push(log::Expectation {
                    what,
                    passed: false,
                    detail: e.to_string(),
                });
            }
        }
        Ok(())
    }
}
