//! `identify_points`: point detectors at the sample points of the analytic corner poses name the
//! resting pose (Jia–Erdmann §3).

use super::super::run::{Runner, Stop};
use crate::geometry::Point;
use crate::log::{self, Disc, Label, Level, LogError, Rgba, SceneEntity};
use serde_json::{json, Value};

/// The topic of point-detector readings: one message per detector each time it is read.
pub const DETECTORS_TOPIC: &str = "/detectors";
/// The schema name of a reading on [`DETECTORS_TOPIC`].
pub const DETECTOR_SCHEMA: &str = "tabletop.DetectorReading";

/// The JSON schema of a point-detector reading.
fn detector_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": DETECTOR_SCHEMA,
        "description": "One point detector read on the live part: whether the part covers its point.",
        "type": "object",
        "properties": {
            "detector": {"type": "string", "description": "The detector's name (`<part>/p<k>` for the k-th sample point)."},
            "part": {"type": "string", "description": "The part whose poses the detector tells apart."},
            "point": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2, "description": "Where the detector is, world frame."},
            "covered": {"type": "boolean", "description": "Whether the part covers the point (its exact polygon; the boundary counts)."}
        },
        "required": ["detector", "part", "point", "covered"],
        "additionalProperties": false
    })
}

/// The topic of a detector set's readings together: one message each time `identify_points`
/// reads its detectors (each reading is also on `/detectors`).
pub const DETECTOR_SET_TOPIC: &str = "/sensors/detectors";
/// The schema name of a message on [`DETECTOR_SET_TOPIC`].
pub const DETECTOR_SET_SCHEMA: &str = "tabletop.DetectorSet";

/// The JSON schema of a detector set's readings.
pub fn detector_set_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": DETECTOR_SET_SCHEMA,
        "description": "The sample points planned for a part's corner stable poses and whether the part covers each (Jia & Erdmann §3).",
        "type": "object",
        "properties": {
            "part": {"type": "string"},
            "points": {"type": "array", "items": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}, "description": "The detectors' points, world frame, in plan order."},
            "covered": {"type": "array", "items": {"type": "boolean"}, "description": "Whether the part covers each point (same order)."}
        },
        "required": ["part", "points", "covered"],
        "additionalProperties": false
    })
}

/// Covered detectors are drawn filled in this colour, uncovered ones as grey outlines.
const COVERED: Rgba = Rgba::rgb(0.90, 0.10, 0.10);
const UNCOVERED: Rgba = Rgba::rgb(0.65, 0.65, 0.65);

impl Runner<'_> {
    pub(in crate::scenario) fn identify_points(
        &mut self,
        part: &str,
        clearance: f64,
    ) -> Result<(), Stop> {
        use crate::sensing::sampling::{identify, sample_points};
        use crate::sensing::scene::{read_detector, StaticScene};
        let t = self.sim.time();
        let i = self.index(part);
        let poly = self.sim.parts[i].polygon.clone();
        let what = format!("point detectors identify the corner stable pose `{part}` rests in");
        let analytic = match crate::feeding::corner_stable_poses(&poly, std::f64::consts::FRAC_PI_4)
        {
            Ok(cp) => cp.pose_list(),
            Err(e) => {
                self.implicit.push(log::Expectation {
                    what,
                    passed: false,
                    detail: e.to_string(),
                });
                return Ok(());
            }
        };
        let placed: Vec<crate::geometry::Polygon> =
            analytic.iter().map(|p| poly.transformed(p)).collect();
        let plan = match sample_points(&placed, clearance) {
            Ok(p) => p,
            Err(e) => {
                self.log
                    .event(t, Level::Error, "identify_points", &e.to_string())?;
                self.implicit.push(log::Expectation {
                    what,
                    passed: false,
                    detail: e.to_string(),
                });
                return Ok(());
            }
        };
        let scene = StaticScene {
            parts: vec![self.sim.part_world_polygon(i)],
        };
        let readings: Vec<bool> = plan
            .points
            .iter()
            .map(|p| read_detector(&scene, p))
            .collect();
        self.log.register_json(
            DETECTOR_SET_TOPIC,
            DETECTOR_SET_SCHEMA,
            &detector_set_schema(),
        )?;
        self.log.json(
            DETECTOR_SET_TOPIC,
            t,
            &json!({"part": part, "points": plan.points.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(), "covered": readings}),
        )?;
        self.log_detectors(part, &plan.points, &readings, poly.radius_about_centroid())?;
        let got = identify(&plan, &readings);
        // The pose it actually rests in, if any: support friction can hold a part off every
        // analytic pose (near a potential maximum, where the push's torque is small); then there
        // is nothing to identify and the expectation says so.
        let truth = self.sim.part_pose(i);
        let size = poly.radius_about_centroid();
        let rests = crate::feeding::match_pose(&analytic, &truth, 0.02, 0.02 * size);
        self.log_estimate(
            t,
            &json!({"method": "points", "part": part, "detectors": plan.points.len(), "poses": analytic.len(), "identified": got, "resting_pose": rests}),
        )?;
        self.log.event(
            t,
            Level::Info,
            "identify_points",
            &format!(
                "{} detectors, {} poses: identified {:?}, resting in {:?}",
                plan.points.len(),
                analytic.len(),
                got,
                rests
            ),
        )?;
        self.implicit.push(log::Expectation {
            what,
            passed: got.is_some() && got == rests,
            detail: match rests {
                Some(_) => format!(
                    "{} detectors over {} analytic poses: identified {got:?}, resting in {rests:?}",
                    plan.points.len(),
                    analytic.len()
                ),
                None => format!("the part rests at {truth}, off every analytic pose (beyond 0.02 rad / 0.02 of its size): nothing to identify"),
            },
        });
        Ok(())
    }

    /// Logs each detector's reading on [`DETECTORS_TOPIC`] and draws the detectors on `/scene`
    /// (`detector/<part>/p<k>`, world frame): filled red when covered, a grey outline when not.
    fn log_detectors(
        &mut self,
        part: &str,
        points: &[Point],
        covered: &[bool],
        size: f64,
    ) -> Result<(), LogError> {
        let t = self.sim.time();
        self.log
            .register_json(DETECTORS_TOPIC, DETECTOR_SCHEMA, &detector_schema())?;
        let mut entities = Vec::with_capacity(points.len());
        for (k, (q, &c)) in points.iter().zip(covered).enumerate() {
            let name = format!("{part}/p{k}");
            self.log.json(
                DETECTORS_TOPIC,
                t,
                &json!({"detector": name, "part": part, "point": [q.x, q.y], "covered": c}),
            )?;
            entities.push(
                SceneEntity::new(format!("detector/{name}"), "world")
                    .disc(Disc {
                        centre: *q,
                        radius: 0.04 * size,
                        colour: if c { COVERED } else { UNCOVERED },
                        filled: c,
                    })
                    .label(Label {
                        at: *q + crate::geometry::Vector::new(0.0, 0.09 * size),
                        text: format!("p{k} {}", if c { "covered" } else { "clear" }),
                        size: 0.06 * size,
                    }),
            );
        }
        self.log.scene(t, &entities)
    }
}
