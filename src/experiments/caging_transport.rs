//! Experiment `caging-transport`: parts carried along an S-shaped path in a deforming cage of
//! disc robots whose gaps are kept below `g_max`, for `g_max / φ_cov` from 0.5 to 1.5, under
//! random disturbances (Vongmasa & Sudsang, §II, Lemma 1: below ratio 1 no part may escape).
//!
//! Each trial builds its own world in code (one part, no fences, the parts world's table
//! friction and gravity), forms the cage with [`CageController::form`] at gaps below
//! `(1 − band) · min(g_max, φ_cov)`, and runs the scenario runner's loop
//! (`control`, disturb, `step`) until the part arrives, escapes or the time runs out.

use super::{ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::geometry::{Point, Pose, Vector};
use crate::scenario::{PartDef, World};
use crate::sim::{
    random_disturbance, CageController, ControllerParams, DisturbanceScale, SimWorld,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::f64::consts::TAU;

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![ExperimentSpec {
        name: "caging-transport",
        about: "Vongmasa & Sudsang, Lemma 1: deforming-cage transport along an S path, g_max/φ_cov 0.5-1.5, disturbed (--trials per part and ratio, default 20; --part world file, default worlds/parts.toml)",
        run: caging_transport,
    }]
}

/// Default trials per part and ratio.
pub const DEFAULT_TRIALS: usize = 20;

/// The fixed set-up of every trial (documented in docs/caging_transport.md).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TrialSetup {
    /// Timestep (s).
    pub dt: f64,
    /// Robot radius.
    pub r: f64,
    /// Path speed.
    pub speed: f64,
    /// Length along x of the S path.
    pub path_length: f64,
    /// Amplitude of the S path.
    pub amplitude: f64,
    /// Controller parameters (clearance set from the speed and delay).
    pub params: ControllerParams,
    /// Requested disturbance acceleration, in units of `μ g` (before the tunnelling cap).
    pub disturbance: f64,
    /// Duration of one gust (s).
    pub gust: f64,
    /// Time allowed after the path's nominal duration (s).
    pub extra_time: f64,
}

impl Default for TrialSetup {
    fn default() -> Self {
        let speed = 40.0;
        let max_delay = 0.5;
        let speed_error = 0.3;
        let gain = 4.0;
        // Room for the ring to deform: the along-track lag between robots (speed × delay) plus
        // the steady tracking offset of a slow robot, speed·e / ((1 − e) K).
        let clearance = speed * max_delay + speed * speed_error / ((1.0 - speed_error) * gain);
        TrialSetup {
            dt: 1.0 / 240.0,
            r: 6.0,
            speed,
            path_length: 200.0,
            amplitude: 40.0,
            params: ControllerParams {
                speed_error,
                max_delay,
                max_speed: 200.0,
                gain,
                arrival_tolerance: 5.0,
                clearance: Some(clearance),
                ..ControllerParams::default()
            },
            disturbance: 1.5,
            gust: 0.1,
            extra_time: 8.0,
        }
    }
}

/// What one trial did.
#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct TrialOutcome {
    /// The part got wholly outside the ring ([`crate::sim::CageStep::released`]).
    pub escaped: bool,
    /// The runner's per-step test fired: the centre of mass left the ring polygon
    /// ([`crate::sim::CageStep::escaped`]).
    pub com_escaped: bool,
    pub arrived: bool,
    pub arrival_time: f64,
    /// Smallest `φ_cov − max_gap` over the run.
    pub worst_margin: f64,
    /// Largest gap / φ_cov over the run.
    pub worst_gap_ratio: f64,
    /// Some gap reached `φ_cov`.
    pub violation: bool,
    /// Some gap reached `g_max`.
    pub gmax_reached: bool,
    /// Deepest robot penetration into the part.
    pub penetration: f64,
    /// Robots in the ring.
    pub robots: usize,
    /// The sim faulted (non-finite state).
    pub fault: bool,
}

/// The S path from `start`: one sine period along x.
pub(crate) fn s_path(start: Point, length: f64, amplitude: f64) -> Vec<Point> {
    let n = 48;
    (0..=n)
        .map(|i| {
            let x = length * i as f64 / n as f64;
            Point::new(start.x + x, start.y + amplitude * (TAU * x / length).sin())
        })
        .collect()
}

/// One trial: form, transport along the S path with `g_max = ratio · φ_cov`, disturb.
pub(crate) fn run_trial(
    world: &World,
    def: &PartDef,
    phi_cov: f64,
    ratio: f64,
    setup: &TrialSetup,
    seed: u64,
    observe: &mut dyn FnMut(&SimWorld, &CageController, &crate::sim::CageStep),
) -> Result<TrialOutcome, ExperimentError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sim = SimWorld::new(world, setup.dt).map_err(internal)?;
    let theta = rng.random_range(0.0..TAU);
    let part = sim
        .add_part(&def.name, def, Pose::new(0.0, 0.0, theta))
        .map_err(internal)?;
    let g_max = ratio * phi_cov;
    let band = setup.params.gap_band;
    let margin = phi_cov - (1.0 - band) * g_max.min(phi_cov);
    let r = world.robots.as_ref().map_or(setup.r, |rb| rb.radius);
    let friction = world.robots.as_ref().map_or(0.0, |rb| rb.friction);
    let mut ctrl = CageController::form(
        &mut sim,
        part,
        r,
        margin,
        friction,
        rng.random(),
        setup.params,
    )
    .map_err(internal)?;
    let com = sim.part_com(part);
    let path = s_path(com, setup.path_length, setup.amplitude);
    let nominal: f64 = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>() / setup.speed;
    ctrl.start_transport(path, setup.speed, g_max)
        .map_err(internal)?;
    let mu_g = world.table.friction * world.gravity;
    let scale = DisturbanceScale::capped(
        setup.disturbance * mu_g.max(1e-9),
        setup.gust,
        setup.dt,
        r,
        &def.polygon,
    );
    let gust_steps = ((setup.gust / setup.dt).round() as usize).max(1);
    let mass = sim.parts[part].mass;
    let mut gust = (Vector::zeros(), 0.0);
    let mut out = TrialOutcome {
        worst_margin: f64::INFINITY,
        robots: ctrl.robot_indices().len(),
        ..TrialOutcome::default()
    };
    let steps = ((nominal + setup.extra_time) / setup.dt).ceil() as usize;
    for k in 0..steps {
        let s = ctrl.control(&mut sim);
        observe(&sim, &ctrl, &s);
        out.worst_margin = out.worst_margin.min(s.margin);
        out.worst_gap_ratio = out.worst_gap_ratio.max(s.max_gap / phi_cov);
        out.violation |= s.max_gap >= phi_cov;
        out.gmax_reached |= s.max_gap >= g_max;
        out.penetration = out.penetration.max(s.penetration);
        out.com_escaped |= s.escaped;
        if s.released {
            out.escaped = true;
            break;
        }
        if s.arrived {
            out.arrived = true;
            out.arrival_time = s.time;
            break;
        }
        if k % gust_steps == 0 {
            gust = random_disturbance(&mut rng, mass, scale);
        }
        sim.disturb(part, gust.0, gust.1);
        if sim.step().is_err() {
            out.fault = true;
            break;
        }
    }
    Ok(out)
}

fn internal(e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Internal(e.to_string())
}

/// The ratios `g_max / φ_cov` of the sweep.
pub(crate) fn ratios() -> Vec<f64> {
    (5..=15).map(|i| i as f64 / 10.0).collect()
}

fn trial_seed(seed: u64, part: usize, ratio: usize, trial: usize) -> u64 {
    // SplitMix64 of the indices, so neighbouring trials get unrelated streams.
    let mut z = seed
        ^ ((part as u64) << 40)
        ^ ((ratio as u64) << 24)
        ^ (trial as u64)
        ^ 0x9E37_79B9_7F4A_7C15;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn caging_transport(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let path = p
        .parts_file
        .clone()
        .unwrap_or_else(|| std::path::PathBuf::from("worlds/parts.toml"));
    let parts_world =
        crate::scenario::load_world(&path).map_err(|e| ExperimentError::Input(e.to_string()))?;
    if parts_world.parts.is_empty() {
        return Err(ExperimentError::Input(format!(
            "{} holds no part",
            path.display()
        )));
    }
    let trials = p.trials.unwrap_or(DEFAULT_TRIALS);
    if trials == 0 {
        return Err(ExperimentError::Input("--trials must be at least 1".into()));
    }
    let setup = TrialSetup::default();
    let ratios = ratios();
    let mut jobs = Vec::new();
    let mut phis = Vec::new();
    for (pi, def) in parts_world.parts.iter().enumerate() {
        let phi = crate::caging::coverage_diameter(&def.polygon)
            .map_err(|e| ExperimentError::Input(format!("part `{}`: {e}", def.name)))?
            .phi_cov;
        phis.push(phi);
        for ri in 0..ratios.len() {
            for t in 0..trials {
                jobs.push((pi, ri, t));
            }
        }
    }
    let worlds: Vec<World> = parts_world
        .parts
        .iter()
        .map(|d| parts_world.single_part(d))
        .collect();
    // Every trial is seeded from its indices, so they run in any order, on any core or shard.
    let outcomes = super::parallel::trials(jobs.len(), |j| {
        let (pi, ri, t) = jobs[j];
        run_trial(
            &worlds[pi],
            &parts_world.parts[pi],
            phis[pi],
            ratios[ri],
            &setup,
            trial_seed(p.seed, pi, ri, t),
            &mut |_, _, _| {},
        )
    })?;
    let mut res = ExperimentResult::default();
    // Escapes above ratio 1, counted per part, in catalogue order.
    let mut escapes_above = vec![0usize; parts_world.parts.len()];
    for (ri, &ratio) in ratios.iter().enumerate() {
        let sel: Vec<&TrialOutcome> = jobs
            .iter()
            .zip(&outcomes)
            .filter(|((_, r, _), _)| *r == ri)
            .map(|(_, o)| o)
            .collect();
        let n = sel.len() as f64;
        let count = |f: &dyn Fn(&TrialOutcome) -> bool| sel.iter().filter(|o| f(o)).count();
        let arrived: Vec<f64> = sel
            .iter()
            .filter(|o| o.arrived)
            .map(|o| o.arrival_time)
            .collect();
        let worst_margin = jobs
            .iter()
            .zip(&outcomes)
            .filter(|((_, r, _), _)| *r == ri)
            .map(|((pi, _, _), o)| o.worst_margin / phis[*pi])
            .fold(f64::INFINITY, f64::min);
        let robots_min = sel.iter().map(|o| o.robots).min().unwrap_or(0);
        let robots_max = sel.iter().map(|o| o.robots).max().unwrap_or(0);
        res.rows.push(json!({
            "g_max/phi_cov": ratio,
            "trials": sel.len(),
            "robots": format!("{robots_min}-{robots_max}"),
            "escape rate": count(&|o| o.escaped) as f64 / n,
            "com-escape rate": count(&|o| o.com_escaped) as f64 / n,
            "arrival rate": count(&|o| o.arrived) as f64 / n,
            "mean arrival time (s)": if arrived.is_empty() { serde_json::Value::Null } else { json!(arrived.iter().sum::<f64>() / arrived.len() as f64) },
            "worst margin/phi_cov": worst_margin,
            "worst gap/phi_cov": sel.iter().map(|o| o.worst_gap_ratio).fold(0.0, f64::max),
            "gap >= phi, escape": count(&|o| o.violation && o.escaped),
            "gap >= phi, no escape": count(&|o| o.violation && !o.escaped),
            "gap < phi, escape": count(&|o| !o.violation && o.escaped),
            "gap < phi, no escape": count(&|o| !o.violation && !o.escaped),
            "max penetration": sel.iter().map(|o| o.penetration).fold(0.0, f64::max),
            "faults": count(&|o| o.fault),
        }));
        for ((pi, _, _), o) in jobs.iter().zip(&outcomes).filter(|((_, r, _), _)| *r == ri) {
            if o.escaped && ratio > 1.0 {
                escapes_above[*pi] += 1;
            }
        }
    }
    let below_escapes: usize = jobs
        .iter()
        .zip(&outcomes)
        .filter(|((_, r, _), o)| ratios[*r] < 1.0 && o.escaped)
        .count();
    res.notes.push(format!(
        "{} parts × {} ratios × {trials} trials; S path {:.0} long, amplitude {:.0}, at {:.0}/s; \
         robots r = {}, speed error ±{:.0}%, delay ≤ {} s, clearance {:.1}; gusts of {} s up to \
         {}·μg, capped against tunnelling at r/(4·gust·dt). \"escape\": the part wholly outside the ring; \"com-escape\": the runner's per-step test (centre of mass outside the ring polygon or winding 0), which a part can trip while still caged.",
        parts_world.parts.len(),
        ratios.len(),
        setup.path_length,
        setup.amplitude,
        setup.speed,
        setup.r,
        setup.params.speed_error * 100.0,
        setup.params.max_delay,
        setup.params.clearance.unwrap_or(0.0),
        setup.gust,
        setup.disturbance,
    ));
    res.notes.push(format!(
        "Escapes below ratio 1 (Lemma 1 forbids them): {below_escapes}."
    ));
    let listed: Vec<String> = escapes_above
        .iter()
        .zip(&parts_world.parts)
        .filter(|(n, _)| **n > 0)
        .map(|(n, d)| format!("{} {n}", d.name))
        .collect();
    if !listed.is_empty() {
        res.notes.push(format!(
            "Escapes above ratio 1, per part (of {} trials each): {}.",
            trials * ratios.iter().filter(|r| **r > 1.0).count(),
            listed.join(", ")
        ));
    }
    Ok(res)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parts_world() -> World {
        crate::scenario::load_world(std::path::Path::new("worlds/parts.toml")).unwrap()
    }

    /// Lemma 1 in the physics: with `g_max ≤ φ_cov`, the controller keeps every gap below
    /// `φ_cov` at every step and no part gets out, under disturbances at the tunnelling cap.
    #[test]
    fn gaps_held_below_phi_cov_never_let_a_disturbed_part_escape() {
        let pw = parts_world();
        let setup = TrialSetup {
            disturbance: 3.0,
            ..TrialSetup::default()
        };
        for name in [
            "rectangle",
            "scalene_triangle",
            "l_bracket",
            "random_nonconvex_b",
        ] {
            let def = pw.part(name).unwrap();
            let phi = crate::caging::coverage_diameter(&def.polygon)
                .unwrap()
                .phi_cov;
            let world = pw.single_part(def);
            for ratio in [0.9, 1.0] {
                for trial in 0..2 {
                    let seed = trial_seed(11, name.len(), (ratio * 10.0) as usize, trial);
                    let mut worst = f64::NEG_INFINITY;
                    let o = run_trial(&world, def, phi, ratio, &setup, seed, &mut |_, _, s| {
                        worst = worst.max(s.max_gap);
                    })
                    .unwrap();
                    assert!(worst < phi, "{name} at {ratio}: gap {worst} ≥ φ_cov {phi}");
                    assert!(!o.escaped && !o.fault, "{name} at {ratio}, trial {trial}");
                    assert!(o.penetration < 0.25 * setup.r, "{name}: {}", o.penetration);
                }
            }
        }
    }

    /// Undisturbed, the controller keeps every gap below `g_max` (< `φ_cov`) at every step,
    /// the centre of mass never leaves the ring, and the part arrives at the goal.
    #[test]
    fn undisturbed_transport_keeps_gaps_below_g_max_and_arrives() {
        let pw = parts_world();
        let setup = TrialSetup {
            disturbance: 0.0,
            ..TrialSetup::default()
        };
        for name in ["hexagon", "t_part", "random_nonconvex_a"] {
            let def = pw.part(name).unwrap();
            let phi = crate::caging::coverage_diameter(&def.polygon)
                .unwrap()
                .phi_cov;
            let world = pw.single_part(def);
            for ratio in [0.6, 0.9] {
                let g_max = ratio * phi;
                let mut last = (false, f64::INFINITY);
                let mut start = Point::origin();
                let o = run_trial(&world, def, phi, ratio, &setup, 3, &mut |sim, ctrl, s| {
                    assert!(
                        s.max_gap < g_max,
                        "{name}: gap {} ≥ g_max {g_max}",
                        s.max_gap
                    );
                    assert!(!s.escaped && !s.gap_violation, "{name} at t = {}", s.time);
                    assert_eq!(ctrl.g_max(), g_max);
                    // Oracle for `arrived`: the distance to the S path's end, recomputed from
                    // the start of the path (the centre of mass before anything moved).
                    if s.time == 0.0 {
                        last.1 = f64::NAN;
                        start = sim.part_com(0);
                    }
                    let goal = Point::new(start.x + setup.path_length, start.y);
                    last = (s.arrived, (sim.part_com(0) - goal).norm());
                })
                .unwrap();
                assert!(o.arrived && !o.com_escaped, "{name} at {ratio}");
                assert!(
                    last.0 && last.1 <= setup.params.arrival_tolerance,
                    "{name}: {last:?}"
                );
            }
        }
    }

    #[test]
    fn the_experiment_is_registered_and_rejects_bad_input() {
        let spec = crate::experiments::find("caging-transport").unwrap();
        let p = ExperimentParams {
            trials: Some(1),
            seed: 1,
            site_ratio: None,
            parts_file: Some("worlds/no_such_world.toml".into()),
            exact_budget: None,
        };
        assert!(matches!((spec.run)(&p), Err(ExperimentError::Input(_))));
        let p = ExperimentParams {
            trials: Some(0),
            parts_file: None,
            exact_budget: None,
            ..p
        };
        assert!(matches!((spec.run)(&p), Err(ExperimentError::Input(_))));
    }

    #[test]
    fn the_s_path_is_one_sine_period_from_the_start() {
        let p = s_path(Point::new(3.0, -2.0), 200.0, 40.0);
        assert_eq!(p[0], Point::new(3.0, -2.0));
        let end = *p.last().unwrap();
        assert!((end - Point::new(203.0, -2.0)).norm() < 1e-9);
        let top = p.iter().map(|q| q.y).fold(f64::NEG_INFINITY, f64::max);
        assert!((top - 38.0).abs() < 1e-9);
    }
}
