//! `identify_points`: point detectors at the sample points of the analytic corner poses name the
//! resting pose (Jia–Erdmann §3).

use super::super::run::{Runner, Stop};
use crate::log::{self, Level};
use serde_json::json;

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
        self.log.json(
            "/sensors/detectors",
            t,
            &json!({"part": part, "points": plan.points.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(), "covered": readings}),
        )?;
        let got = identify(&plan, &readings);
        // The pose it actually rests in, if any: support friction can hold a part off every
        // analytic pose (near a potential maximum, where the push's torque is small); then there
        // is nothing to identify and the expectation says so.
        let truth = self.sim.part_pose(i);
        let size = poly.radius_about_centroid();
        let rests = crate::feeding::match_pose(&analytic, &truth, 0.02, 0.02 * size);
        self.log.json(
            "/estimates",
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
}
