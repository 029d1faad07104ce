//! `sense_cones`: cone sensors read the live part; Jia–Erdmann Algorithm 2 recovers its pose.

use super::super::run::{Runner, Stop};
use crate::log::{self, Level};
use serde_json::json;

impl Runner<'_> {
    pub(in crate::scenario) fn sense_cones(
        &mut self,
        part: &str,
        sensors: &[String],
    ) -> Result<(), Stop> {
        use crate::sensing::inscription::{poses_from_cones, Cone, Tolerance};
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
                c.left = crate::geometry::Pose::new(0.0, 0.0, a).rotate(&c.left);
                c.right = crate::geometry::Pose::new(0.0, 0.0, b).rotate(&c.right);
            }
            self.log.json(
                "/sensors/cones",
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
                self.log.json(
                    "/estimates",
                    t,
                    &json!({"method": "cones", "part": part, "count": cands.len(), "true_pose_index": hit,
                        "poses": cands.iter().map(|c| json!({"x": c.pose.x, "y": c.pose.y, "theta": c.pose.theta, "residual": c.residual})).collect::<Vec<_>>()}),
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
