//! `tabletop sense points`: sample points that tell a set of poses apart
//! (Jia & Erdmann 1994, §3: greedy region basis, robust sample points).

use super::{AngleArg, CliError, Globals, Outcome, PartArgs, PoseArg};
use crate::geometry::{Polygon, Pose};
use crate::sensing::sampling::{plan_sampling, GreedyMethod, SamplingError, SamplingOptions};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use std::fmt::Write;

/// Where the poses come from when `--pose` is not given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PosesFrom {
    /// The part's stable poses in the fence corner (fences on y = 0 and x = 0).
    Corner,
}

/// Arguments.
#[derive(Debug, Args)]
pub struct SensePointsArgs {
    #[command(flatten)]
    part: PartArgs,
    /// A pose of the part, X,Y,THETA (repeat for each pose to tell apart).
    #[arg(long = "pose", value_name = "X,Y,THETA", allow_hyphen_values = true)]
    poses: Vec<PoseArg>,
    /// Take the poses from an analysis instead of --pose.
    #[arg(long, value_enum, conflicts_with = "poses")]
    poses_from: Option<PosesFrom>,
    /// Push angle β for `--poses-from corner` (radians or `deg`).
    #[arg(long, default_value = "45deg", allow_hyphen_values = true)]
    push_angle: AngleArg,
    /// Every sample point is at least this far from every pose's boundary (world units).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    clearance: f64,
    /// Node budget of the exact minimum (branch and bound, at most 64 poses); 0 skips it.
    #[arg(long, default_value_t = 200_000)]
    exact_budget: u64,
    /// Write a figure (the poses and points, and the subdivision) to this SVG file.
    #[arg(long, value_name = "FILE")]
    svg: Option<std::path::PathBuf>,
    /// The part where it actually rests, X,Y,THETA (e.g. a run's final pose): read a detector at
    /// each sample point on it, identify the pose, and draw it in the figure.
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    live_pose: Option<PoseArg>,
}

fn pose_json(p: &Pose) -> Value {
    json!({"theta": p.theta, "x": p.x, "y": p.y})
}

pub fn run(a: &SensePointsArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let part = a.part.resolve()?;
    let mut notes = Vec::new();
    let poses: Vec<Pose> = match a.poses_from {
        Some(PosesFrom::Corner) => {
            let c = crate::feeding::corner_stable_poses(&part, a.push_angle.0)
                .map_err(|e| CliError::Input(format!("--push-angle: {e}")))?;
            // Congruent poses of a symmetric part cover the same region: keep the first of each.
            let mut keep = Vec::new();
            for (k, p) in c.poses.iter().enumerate() {
                if p.congruent_to.iter().any(|&j| j < k) {
                    notes.push(format!(
                        "corner pose {k} is congruent to pose {} and is not listed separately",
                        p.congruent_to[0]
                    ));
                } else {
                    keep.push(p.pose);
                }
            }
            keep
        }
        None => a.poses.iter().map(|p| p.0).collect(),
    };
    if poses.is_empty() {
        return Err(CliError::Input(
            "give the poses to tell apart with --pose X,Y,THETA (repeated) or --poses-from corner"
                .into(),
        ));
    }
    if let Some(k) = poses.iter().position(|p| !p.is_finite()) {
        return Err(CliError::Input(format!("--pose {k}: not finite")));
    }
    let placed: Vec<Polygon> = poses.iter().map(|p| part.transformed(p)).collect();
    let opts = SamplingOptions {
        clearance: a.clearance,
        method: GreedyMethod::Auto,
        exact_budget: (a.exact_budget > 0).then_some(a.exact_budget),
    };
    let poses_json: Vec<Value> = poses.iter().map(pose_json).collect();
    let report = match plan_sampling(&placed, &opts) {
        Ok(r) => r,
        Err(SamplingError::BadClearance(c)) => {
            return Err(CliError::Input(format!(
                "--clearance {c}: must be a finite number ≥ 0"
            )))
        }
        Err(e @ SamplingError::Indistinguishable { first, second }) => {
            let msg = e.to_string();
            return Ok(Outcome {
                json: json!({"error": msg, "indistinguishable": [first, second],
                             "poses": poses_json, "points": []}),
                text: format!("undecidable: {msg}"),
                code: 1,
            });
        }
        Err(
            e @ SamplingError::NoBasisAtClearance {
                largest,
                first,
                second,
                ..
            },
        ) => {
            let msg = e.to_string();
            return Ok(Outcome {
                json: json!({"error": msg, "largest_clearance": largest,
                             "limiting_pair": [first, second], "poses": poses_json,
                             "points": []}),
                text: format!("undecidable: {msg}"),
                code: 1,
            });
        }
        Err(e @ SamplingError::Arrangement(_)) | Err(e @ SamplingError::Internal(_)) => {
            return Err(CliError::Internal(e.to_string()))
        }
        Err(e @ SamplingError::NoPoses) => return Err(CliError::Input(e.to_string())),
    };
    let plan = &report.plan;
    let live = match &a.live_pose {
        Some(p) => {
            let at_rest = part.transformed(&p.0);
            let scene = crate::sensing::scene::StaticScene {
                parts: vec![at_rest.clone()],
            };
            let covered: Vec<bool> = plan
                .points
                .iter()
                .map(|q| crate::sensing::scene::read_detector(&scene, q))
                .collect();
            let identified = crate::sensing::sampling::identify(plan, &covered);
            Some((p.0, at_rest, covered, identified))
        }
        None => None,
    };
    if let Some(path) = &a.svg {
        let svg = crate::render::sampling::sampling_figure_live(
            &placed,
            &report,
            a.poses_from == Some(PosesFrom::Corner),
            live.as_ref().map(|(_, part, covered, identified)| {
                crate::render::sampling::LiveReading {
                    part,
                    covered,
                    identified: *identified,
                }
            }),
        );
        std::fs::write(path, svg)
            .map_err(|e| CliError::Input(format!("--svg {}: {e}", path.display())))?;
    }
    let points: Vec<Value> = plan.points.iter().map(|p| json!([p.x, p.y])).collect();
    let json = json!({
        "points": points,
        "regions": report.regions,
        "poses": poses_json,
        "lower_bound": report.lower_bound,
        "upper_bound": poses.len().saturating_sub(1),
        "exact_minimum": report.exact_minimum,
        "signatures": plan.signatures,
        "point_clearance": plan.point_clearance,
        "clearance": plan.clearance,
        "faces": report.arrangement.faces().len(),
        "method": format!("{:?}", report.method).to_lowercase(),
        "notes": notes,
    });
    let mut json = json;
    if let Some((pose, _, covered, identified)) = &live {
        json["live"] =
            json!({"pose": pose_json(pose), "covered": covered, "identified": identified});
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{} poses, {} regions: {} sample points (lower bound ⌈log₂ n⌉ = {}, exact minimum {})",
        poses.len(),
        report.regions,
        plan.points.len(),
        report.lower_bound,
        report
            .exact_minimum
            .map_or("not computed".to_string(), |m| m.to_string())
    );
    for (k, p) in plan.points.iter().enumerate() {
        let _ = writeln!(
            text,
            "  point {k}: ({:.6}, {:.6})  clearance {:.6}",
            p.x, p.y, plan.point_clearance[k]
        );
    }
    let _ = writeln!(text, "signatures (1 = pose covers the point):");
    for (k, s) in plan.signatures.iter().enumerate() {
        let bits: String = s.iter().map(|&b| if b { '1' } else { '0' }).collect();
        let p = &poses[k];
        let _ = writeln!(
            text,
            "  pose {k} ({:.4}, {:.4}, {:.4}): {bits}",
            p.x, p.y, p.theta
        );
    }
    if let Some((pose, _, covered, identified)) = &live {
        let bits: String = covered.iter().map(|&b| if b { '1' } else { '0' }).collect();
        let _ = writeln!(
            text,
            "live pose ({:.4}, {:.4}, {:.4}): detectors read {bits}, identified pose {}",
            pose.x,
            pose.y,
            pose.theta,
            identified.map_or("none".to_string(), |k| k.to_string())
        );
    }
    for n in &notes {
        let _ = writeln!(text, "note: {n}");
    }
    Ok(Outcome::ok(json, text))
}

#[cfg(test)]
mod tests {
    use crate::cli::{dispatch, Cli};
    use clap::Parser;

    fn run(args: &[&str]) -> Result<crate::cli::Outcome, crate::cli::CliError> {
        let mut v = vec!["tabletop", "--json", "sense", "points"];
        v.extend_from_slice(args);
        dispatch(&Cli::try_parse_from(v).expect("flags parse"))
    }

    #[test]
    fn json_has_the_contract_keys_and_signatures_identify_poses() {
        let out = run(&[
            "--polygon",
            "0,0 4,0 4,1 0,1",
            "--pose",
            "0,0,0",
            "--pose",
            "1,0,0",
            "--pose",
            "0,0,90deg",
            "--clearance",
            "0.05",
        ])
        .unwrap();
        assert_eq!(out.code, 0);
        let j = &out.json;
        for key in [
            "points",
            "regions",
            "poses",
            "lower_bound",
            "signatures",
            "exact_minimum",
        ] {
            assert!(j.get(key).is_some(), "missing {key}");
        }
        let sigs = j["signatures"].as_array().unwrap();
        assert_eq!(sigs.len(), 3);
        assert_ne!(sigs[0], sigs[1]);
        assert_ne!(sigs[1], sigs[2]);
        assert_eq!(j["lower_bound"], 2);
    }

    #[test]
    fn undecidable_and_bad_input_exit_codes() {
        let same = run(&[
            "--polygon",
            "0,0 1,0 0,1",
            "--pose",
            "0,0,0",
            "--pose",
            "0,0,0",
        ])
        .unwrap();
        assert_eq!(same.code, 1);
        assert_eq!(same.json["indistinguishable"], serde_json::json!([0, 1]));
        let tight = run(&[
            "--polygon",
            "0,0 4,0 4,1 0,1",
            "--pose",
            "0,0,0",
            "--pose",
            "0.1,0,0",
            "--clearance",
            "1",
        ])
        .unwrap();
        assert_eq!(tight.code, 1);
        assert!(tight.json["largest_clearance"].as_f64().unwrap() < 1.0);
        let bad = run(&[
            "--polygon",
            "0,0 1,0 0,1",
            "--pose",
            "0,0,0",
            "--clearance",
            "-1",
        ]);
        assert_eq!(bad.unwrap_err().exit_code(), 2);
        let none = run(&["--polygon", "0,0 1,0 0,1"]);
        assert_eq!(none.unwrap_err().exit_code(), 2);
    }

    #[test]
    fn live_pose_reads_detectors_and_identifies_it() {
        let base = [
            "--polygon",
            "0,0 4,0 4,1 0,1",
            "--pose",
            "0,0,0",
            "--pose",
            "1,0,0",
            "--pose",
            "0,0,90deg",
            "--clearance",
            "0.05",
        ];
        for (k, at) in ["0,0,0", "1,0,0", "0,0,90deg"].iter().enumerate() {
            let mut args = base.to_vec();
            args.extend_from_slice(&["--live-pose", at]);
            let out = run(&args).unwrap();
            assert_eq!(out.code, 0);
            // Oracle: the signature the plan lists for pose k.
            assert_eq!(out.json["live"]["covered"], out.json["signatures"][k]);
            assert_eq!(out.json["live"]["identified"], k);
        }
        let mut args = base.to_vec();
        args.extend_from_slice(&["--live-pose", "100,100,0"]);
        // Far from every pose: no detector is covered, which names the pose (if any) that
        // covers none of the points.
        let far = run(&args).unwrap();
        let covered = far.json["live"]["covered"].as_array().unwrap().clone();
        assert!(covered.iter().all(|c| c == false));
        let none = far.json["signatures"]
            .as_array()
            .unwrap()
            .iter()
            .position(|s| s.as_array().unwrap().iter().all(|c| c == false));
        assert_eq!(far.json["live"]["identified"], serde_json::json!(none));
    }

    #[test]
    fn corner_poses_of_a_symmetric_part_are_listed_once() {
        let out = run(&["--polygon", "0,0 2,0 2,1 0,1", "--poses-from", "corner"]).unwrap();
        assert_eq!(out.code, 0, "{}", out.text);
        // A 2 × 1 rectangle has four corner poses, congruent in pairs.
        assert_eq!(out.json["poses"].as_array().unwrap().len(), 2);
        assert_eq!(out.json["notes"].as_array().unwrap().len(), 2);
    }
}
