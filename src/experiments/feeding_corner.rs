//! `feeding-corner`: drop every catalogue part into the fence corner of `worlds/corner.toml` at
//! random orientations under a tilted-tray push in Rapier, and compare where it rests with the
//! analytic stable poses (Jia & Erdmann 1994, §3.1, Fig. 7).

use super::{parallel, ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::feeding::{corner_stable_poses, match_pose};
use crate::geometry::{Pose, Vector};
use crate::scenario::{load_world, World};
use crate::sim::{SimWorld, Vibration};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::path::Path;

/// This experiment.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![
        ExperimentSpec {
            name: "feeding-corner",
            about: "Rapier drops of each catalogue part into the frictionless fence corner vs the analytic stable poses",
            run: run_experiment,
        },
        ExperimentSpec {
            name: "feeding-fence-friction",
            about: "the same drops with fence friction 0, 0.1, 0.3 and 0.6: how many end off the analytic poses, in how many extra resting poses",
            run: run_friction,
        },
    ]
}

/// Length of the vibration's fade (s): [`Vibration`] with its defaults over this time, which
/// the hold below interrupts. A 10 s fade with the hold still left about 3 of 1000 drops of
/// `random_nonconvex_b` on the shallow slopes around its maxima (|U′| under 0.2 of its size),
/// which a part can still hop under a shake of 1–1.5 × tilt late in the fade and then not
/// leave; the 20 s fade left none of 1200.
pub const VIBRATE_S: f64 = 20.0;

/// The fade level f at which the vibration holds: a shake of 2 × tilt on a tilt of 1.8 ×.
pub const HOLD_LEVEL: f64 = 0.4;

/// How long the vibration holds at [`HOLD_LEVEL`] (s).
pub const HOLD_S: f64 = 3.0;

/// The tray's push at step `k` of the vibration: the fade of `shake` down to [`HOLD_LEVEL`],
/// [`HOLD_S`] seconds at that level, then the rest of the fade; `None` once it is over.
///
/// Why the hold: a part near a maximum of U(θ) feels almost no torque from the tilt, and only
/// the shake moves it away. Its drift grows steeply with the shake (at a shake of 2 × tilt it
/// leaves the maximum of `random_convex_b` at θ = 4.566 for the minimum in under 0.5 s; at 1 ×
/// it takes several seconds, at 0.5 × it barely moves), while above about 2.5 × the shake throws
/// parts back over the maxima. In the plain fade the shake passes the useful level in about a
/// second and a half; a part still near a maximum then stops in the friction-held band around
/// it when the shake dies (2 of 200 drops of `random_convex_b`).
pub fn tray_push(shake: &Vibration, k: usize, dt: f64, rng: &mut ChaCha8Rng) -> Option<Vector> {
    let at = ((1.0 - HOLD_LEVEL.sqrt()) * shake.steps as f64).round() as usize;
    let hold = (HOLD_S / dt).round() as usize;
    // The schedule is the fade of `shake` with its step `at` lasting `hold` steps.
    let j = match k {
        k if k < at => k,
        k if k < at + hold => at,
        k if k < shake.steps + hold => k - hold,
        _ => return None,
    };
    Some(shake.push(j, rng))
}

/// One drop's outcome.
#[derive(Clone, Debug)]
pub struct Drop {
    /// The resting pose.
    pub pose: Pose,
    /// Index of the analytic pose it matches, if any.
    pub matched: Option<usize>,
    /// Whether it settled before the timeout.
    pub settled: bool,
}

/// Drops part `name` of `world` (a corner world) once from a random pose and lets it settle.
///
/// The tray is tilted toward the corner (β = 45°, push `accel`) and vibrated for
/// [`VIBRATE_S`] + [`HOLD_S`] seconds ([`tray_push`]; [`Vibration`] says why), then the plain tilt
/// holds the part until it settles, and the tray is levelled (push off) for one second so that
/// the contacts relax out of the walls. A drop matches an analytic pose within the tolerances
/// the feeding issue states: 1e-3 rad and 1e-3 of the part's size.
pub fn drop_once(
    world: &World,
    name: &str,
    accel: f64,
    rng: &mut ChaCha8Rng,
) -> Result<Drop, String> {
    let def = world
        .part(name)
        .ok_or_else(|| format!("no part `{name}`"))?;
    let size = def.polygon.radius_about_centroid();
    let poses = corner_stable_poses(&def.polygon, std::f64::consts::FRAC_PI_4)
        .map_err(|e| e.to_string())?
        .pose_list();
    let mut sim = SimWorld::new(world, 1.0 / 240.0).map_err(|e| e.to_string())?;
    let c = def.polygon.centroid();
    loop {
        let theta = rng.random_range(0.0..std::f64::consts::TAU);
        let at = Vector::new(rng.random_range(2.5..4.0), rng.random_range(2.5..4.0)) * size;
        // Place the centroid at `at`.
        let r = Pose::new(0.0, 0.0, theta).apply(&c);
        let pose = Pose::new(at.x - r.x, at.y - r.y, theta);
        if sim.add_part(name, def, pose).is_ok() {
            break;
        }
    }
    let down = Vector::new(-1.0, -1.0).normalize();
    let shake = Vibration::new(down * accel, (VIBRATE_S / sim.dt()).round() as usize);
    let mut k = 0;
    while let Some(push) = tray_push(&shake, k, sim.dt(), rng) {
        sim.set_push(0, Some(push));
        sim.step().map_err(|e| e.to_string())?;
        k += 1;
    }
    sim.set_push(0, Some(down * accel));
    let (mut slow, mut settled) = (0, false);
    for _ in 0..(240 * 20) {
        sim.step().map_err(|e| e.to_string())?;
        let (v, w) = sim.part_velocity(0);
        if v.norm() < 0.01 * size && w.abs() < 5e-4 {
            slow += 1;
        } else {
            slow = 0;
        }
        if slow > 120 {
            settled = true;
            break;
        }
    }
    sim.set_push(0, None);
    for _ in 0..240 {
        sim.step().map_err(|e| e.to_string())?;
    }
    let pose = sim.part_pose(0);
    Ok(Drop {
        pose,
        matched: match_pose(&poses, &pose, 1e-3, 1e-3 * size),
        settled,
    })
}

fn run_experiment(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let trials = p.trials.unwrap_or(200);
    let corner = Path::new("worlds/corner.toml");
    let world = load_world(corner).map_err(|e| ExperimentError::Input(e.to_string()))?;
    let accel = 4000.0;
    // Drop `t` of part `k` is trial `k · trials + t`, with its own stream.
    let drops: Vec<(Option<usize>, bool)> = parallel::trials(world.parts.len() * trials, |j| {
        let (k, t) = (j / trials, j % trials);
        let def = &world.parts[k];
        let mut rng =
            ChaCha8Rng::seed_from_u64(parallel::trial_seed(p.seed, &[k as u64, t as u64]));
        let d = drop_once(&world, &def.name, accel, &mut rng).map_err(ExperimentError::Internal)?;
        Ok((d.matched, d.settled))
    })?;
    let mut rows = Vec::new();
    for (k, def) in world.parts.iter().enumerate() {
        let cp = corner_stable_poses(&def.polygon, std::f64::consts::FRAC_PI_4)
            .map_err(|e| ExperimentError::Internal(e.to_string()))?;
        let mut hits = vec![0usize; cp.poses.len()];
        let (mut other, mut unsettled) = (0, 0);
        for &(matched, settled) in &drops[k * trials..(k + 1) * trials] {
            match matched {
                Some(i) if i < hits.len() => hits[i] += 1,
                _ => other += 1,
            }
            unsettled += usize::from(!settled);
        }
        rows.push(json!({
            "part": def.name,
            "analytic poses": cp.poses.len(),
            "reached": hits.iter().filter(|&&h| h > 0).count(),
            "drops": trials,
            "not analytic": other,
            "unsettled": unsettled,
            "hits per pose": hits.iter().map(|h| h.to_string()).collect::<Vec<_>>().join(" "),
        }));
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            "frictionless fences (combine min), table μ = 0.3, tilt push 4000 mm/s², dt = 1/240 s".into(),
            "each drop: 23 s of fading vibration (push ×(1+2f) plus a random shake of 5×push×f, f = (1 − t/20 s)², held 3 s at f = 0.4), then the plain push until settled, then 1 s with the tray level".into(),
            "a drop matches when it rests within 1e-3 rad and 1e-3 of the part size of an analytic pose".into(),
        ],
    })
}

/// Fence friction coefficients of `feeding-fence-friction`.
const FENCE_FRICTION: [f64; 4] = [0.0, 0.1, 0.3, 0.6];

/// `feeding-fence-friction`: drops as in `feeding-corner` (default 50 per part and
/// coefficient) with both fences' friction set to μ_f and the combine rule max, so that the
/// contact coefficient is μ_f whatever the part's own (0 by default). A drop that matches no analytic pose is an
/// extra resting pose; extra poses closer than 0.01 rad (and 0.01 of the part's size) are counted
/// once.
fn run_friction(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let trials = p.trials.unwrap_or(50);
    let corner = Path::new("worlds/corner.toml");
    let base = load_world(corner).map_err(|e| ExperimentError::Input(e.to_string()))?;
    let worlds: Vec<World> = FENCE_FRICTION
        .iter()
        .map(|&mu| {
            let mut w = base.clone();
            for f in &mut w.fences {
                f.friction = mu;
                f.combine = crate::scenario::Combine::Max;
            }
            w
        })
        .collect();
    let (np, nf) = (base.parts.len(), FENCE_FRICTION.len());
    // Trial j: part k, coefficient m, drop t.
    let drops: Vec<(Option<usize>, [f64; 3])> = parallel::trials(np * nf * trials, |j| {
        let (k, m, t) = (j / (nf * trials), (j / trials) % nf, j % trials);
        let def = &base.parts[k];
        let mut rng = ChaCha8Rng::seed_from_u64(parallel::trial_seed(
            p.seed,
            &[k as u64, m as u64, t as u64],
        ));
        let d = drop_once(&worlds[m], &def.name, 4000.0, &mut rng)
            .map_err(ExperimentError::Internal)?;
        Ok((d.matched, [d.pose.x, d.pose.y, d.pose.theta]))
    })?;
    let mut rows = Vec::new();
    for (k, def) in base.parts.iter().enumerate() {
        let size = def.polygon.radius_about_centroid();
        let mut row = serde_json::Map::new();
        row.insert("part".into(), json!(def.name));
        for (m, mu) in FENCE_FRICTION.iter().enumerate() {
            let start = (k * nf + m) * trials;
            let mut extra: Vec<Pose> = Vec::new();
            let mut off = 0;
            for (matched, q) in &drops[start..start + trials] {
                if matched.is_some() {
                    continue;
                }
                off += 1;
                let pose = Pose::new(q[0], q[1], q[2]);
                if match_pose(&extra, &pose, 0.01, 0.01 * size).is_none() {
                    extra.push(pose);
                }
            }
            row.insert(format!("off-pose μf={mu}"), json!(off));
            row.insert(format!("extra poses μf={mu}"), json!(extra.len()));
        }
        rows.push(serde_json::Value::Object(row));
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            format!("{trials} drops per part and fence friction μf, protocol of feeding-corner (vibrated tilt 4000 mm/s², table μ = 0.3)"),
            "off-pose: drops resting off every analytic pose (1e-3 rad, 1e-3 of the size); extra poses: those drops grouped within 0.01 rad and 0.01 of the size".into(),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every analytic pose with a vertex in the corner itself (touching both fences) holds under
    /// the tilt: the part placed on it, pushed into the corner for 2 s and released for 1 s, is
    /// still within 1e-3 rad and 1e-3 of its size of that pose. Where the fences' walls met
    /// along a seam through the corner, the vertex sank into the seam and tilted the part off
    /// (1.8e-3 rad for pose 2 of `random_nonconvex_b`).
    #[test]
    fn a_vertex_pushed_into_the_corner_stays_there() {
        let world = load_world(&Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/corner.toml"))
            .expect("the corner world loads");
        let down = Vector::new(-1.0, -1.0).normalize() * 4000.0;
        let mut checked = 0;
        for def in &world.parts {
            let size = def.polygon.radius_about_centroid();
            let cp = corner_stable_poses(&def.polygon, std::f64::consts::FRAC_PI_4).unwrap();
            for (i, p) in cp.poses.iter().enumerate() {
                if !p
                    .contacts
                    .bottom
                    .iter()
                    .any(|v| p.contacts.left.contains(v))
                {
                    continue;
                }
                let mut sim = SimWorld::new(&world, 1.0 / 240.0).unwrap();
                let start = Pose::new(p.pose.x + 1e-4, p.pose.y + 1e-4, p.pose.theta);
                sim.add_part("p", def, start).unwrap();
                sim.set_push(0, Some(down));
                for _ in 0..480 {
                    sim.step().unwrap();
                }
                sim.set_push(0, None);
                for _ in 0..240 {
                    sim.step().unwrap();
                }
                let end = sim.part_pose(0);
                assert_eq!(
                    match_pose(&[p.pose], &end, 1e-3, 1e-3 * size),
                    Some(0),
                    "{} pose {i} {} ends at {end}",
                    def.name,
                    p.pose
                );
                checked += 1;
            }
        }
        assert!(checked >= 10, "{checked}");
    }

    /// The Rapier drop test: every shipped part, dropped at random orientations into the
    /// frictionless corner of a vibrated tray, comes to rest within 1e-3 rad and 1e-3 of its size
    /// of one of the analytic stable poses (computed independently, from U(θ) alone).
    #[test]
    fn every_drop_rests_in_an_analytic_pose() {
        let world = load_world(&Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/corner.toml"))
            .expect("the corner world loads");
        assert!(world.parts.len() >= 8);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut reached = 0;
        for def in &world.parts {
            let n = corner_stable_poses(&def.polygon, std::f64::consts::FRAC_PI_4)
                .unwrap()
                .poses
                .len();
            let mut hit = vec![false; n];
            for trial in 0..10 {
                let d = drop_once(&world, &def.name, 4000.0, &mut rng).unwrap();
                assert!(d.settled, "{} drop {trial} did not settle", def.name);
                let k = d.matched.unwrap_or_else(|| {
                    panic!(
                        "{} drop {trial} rests at {}: no analytic pose",
                        def.name, d.pose
                    )
                });
                hit[k] = true;
            }
            reached += hit.iter().filter(|&&h| h).count();
        }
        // The drops are not all funnelled into one pose per part.
        assert!(reached > world.parts.len() * 2, "{reached}");
    }
}
