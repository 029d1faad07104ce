//! Experiments of proximity probing (Adler, Panahi, van der Stappen & Goldberg): probe counts of
//! Algorithm 1 beside its bound 3.5n + k + 2, and of Algorithm 2 beside 2n + 2.

use super::{parallel, ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::sensing::probing::{
    acute_angles, identify, identify_case, probe_bound, reconstruct, vertex_mismatch, Disk, Family,
    IdentifyCase, PolygonOracle, ProbeOptions, Strategy,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![ExperimentSpec {
        name: "probing",
        about: "Adler et al.: Algorithm 1 probes vs 3.5n+k+2 (n = 3..200, 9 families); Algorithm 2 vs 2n+2",
        run,
    }]
}

const NS: [usize; 12] = [3, 4, 5, 6, 8, 10, 15, 20, 30, 50, 100, 200];

/// One row of the table: Algorithm 1 on a family and size, or Algorithm 2 on a set of `m`.
#[derive(Clone, Copy)]
enum Case {
    Reconstruct(Family, usize),
    Identify(usize),
}

/// One probing run.
#[derive(Serialize, Deserialize)]
struct ProbeRun {
    /// Vertices of the probed polygon.
    n: usize,
    /// Its bound 3.5n + k + 2 (Algorithm 1) or 2n + 2 (Algorithm 2).
    bound: f64,
    /// Probes used, or `None` when the run stopped with a typed error.
    probes: Option<usize>,
    /// Algorithm 2: neither the answer nor a consistent member was the probed one.
    wrong: bool,
    /// Algorithm 1 only: probes of the baseline strategy (`Strategy::QueryOnly`) on the same
    /// polygon, disk and first probe, or `None` when it stopped with a typed error.
    baseline: Option<usize>,
    /// Algorithm 1 only: probes of the audit among `probes` (`ProbeOptions::audit`).
    #[serde(default)]
    audit: Option<usize>,
}

/// Algorithm 1 on one polygon of `fam` with about `n` vertices, everything drawn from `rng`.
fn reconstruct_run(rng: &mut ChaCha8Rng, fam: Family, n: usize) -> ProbeRun {
    let poly = fam.sample(rng, n);
    let disk = Disk::around(&poly, rng.random_range(0.1..1.0));
    let opts = ProbeOptions {
        start_angle: rng.random::<f64>() * std::f64::consts::TAU,
        max_probes: 8 * poly.len() + 40,
        ..Default::default()
    };
    let k = acute_angles(poly.vertices());
    let bound = probe_bound(poly.len(), k);
    let result = reconstruct(&mut PolygonOracle::new((*poly).clone()), disk, &opts).ok();
    let probes = result.as_ref().map(|r| r.count());
    // An answer is right if every true vertex has a reconstructed one within 1e-7 of the
    // polygon's size and back.
    let wrong = result.as_ref().is_some_and(|r| {
        let (lo, hi) = poly.aabb();
        r.vertices.len() != poly.len()
            || vertex_mismatch(poly.vertices(), &r.vertices) > 1e-7 * (hi - lo).norm()
    });
    let query_only = ProbeOptions {
        strategy: Strategy::QueryOnly,
        ..opts
    };
    let baseline = reconstruct(&mut PolygonOracle::new((*poly).clone()), disk, &query_only)
        .ok()
        .map(|r| r.count());
    ProbeRun {
        n: poly.len(),
        bound,
        probes,
        wrong,
        baseline,
        audit: result.as_ref().map(|r| r.audit_probes),
    }
}

/// Algorithm 2 on a random set of `m` disc polygons, one of them placed at a random pose.
fn identify_run(rng: &mut ChaCha8Rng, m: usize) -> ProbeRun {
    let IdentifyCase {
        set,
        pick,
        placed,
        disk,
        start,
    } = identify_case(rng, m, |_| Family::Disc);
    let opts = ProbeOptions {
        start_angle: start,
        max_probes: 200,
        ..Default::default()
    };
    let id = identify(
        &mut PolygonOracle::new((*placed).clone()),
        disk,
        &set,
        false,
        &opts,
    )
    .ok();
    let n = set[pick].len();
    ProbeRun {
        n,
        bound: 2.0 * n as f64 + 2.0,
        probes: id.as_ref().map(|id| id.count()),
        wrong: id
            .is_some_and(|id| id.index != pick && !id.consistent.iter().any(|(i, _)| *i == pick)),
        baseline: None,
        audit: None,
    }
}

/// min, mean and max probes of the runs that answered, and how many went over their bound.
fn summary(runs: &[ProbeRun]) -> (Value, Value, Value, usize) {
    let counts: Vec<usize> = runs.iter().filter_map(|r| r.probes).collect();
    let over = runs
        .iter()
        .filter(|r| r.probes.is_some_and(|c| c as f64 > r.bound))
        .count();
    if counts.is_empty() {
        return (Value::Null, Value::Null, Value::Null, over);
    }
    (
        json!(counts.iter().min()),
        json!(counts.iter().sum::<usize>() as f64 / counts.len() as f64),
        json!(counts.iter().max()),
        over,
    )
}

fn run(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let trials = p.trials.unwrap_or(20);
    if trials == 0 {
        return Err(ExperimentError::Input("--trials must be at least 1".into()));
    }
    let mut cases: Vec<Case> = Family::ALL
        .into_iter()
        .flat_map(|fam| NS.iter().map(move |&n| Case::Reconstruct(fam, n)))
        .filter(|c| !matches!(c, Case::Reconstruct(Family::Thin, n) if *n > 3))
        .collect();
    cases.extend([2usize, 5, 10, 20, 50].map(Case::Identify));
    // Run `t` of row `r` is trial `r · trials + t`, drawn from its own stream.
    let runs: Vec<ProbeRun> = parallel::trials(cases.len() * trials, |j| {
        let (r, t) = (j / trials, j % trials);
        let mut rng =
            ChaCha8Rng::seed_from_u64(parallel::trial_seed(p.seed, &[r as u64, t as u64]));
        Ok(match cases[r] {
            Case::Reconstruct(fam, n) => reconstruct_run(&mut rng, fam, n),
            Case::Identify(m) => identify_run(&mut rng, m),
        })
    })?;
    let mut rows = Vec::new();
    for (case, mine) in cases.iter().zip(runs.chunks(trials)) {
        let (min, mean, max, over) = summary(mine);
        let fails = mine.iter().filter(|r| r.probes.is_none()).count();
        match *case {
            Case::Reconstruct(fam, _) => {
                let answered: Vec<usize> = mine.iter().filter_map(|r| r.baseline).collect();
                let baseline_mean = if answered.is_empty() {
                    Value::Null
                } else {
                    json!(answered.iter().sum::<usize>() as f64 / answered.len() as f64)
                };
                let audits: Vec<usize> = mine.iter().filter_map(|r| r.audit).collect();
                let audit_mean = if audits.is_empty() {
                    Value::Null
                } else {
                    json!(audits.iter().sum::<usize>() as f64 / audits.len() as f64)
                };
                let mean_n = mine.iter().map(|r| r.n).sum::<usize>() as f64 / trials as f64;
                rows.push(json!({
                    "algorithm": "1",
                    "family": fam.name(),
                    "n": mean_n,
                    "trials": trials,
                    "failed": fails,
                    "min": min,
                    "mean": mean,
                    "max": max,
                    "bound": mine.iter().map(|r| r.bound).fold(0.0f64, f64::max),
                    "over_bound": over,
                    "wrong": mine.iter().filter(|r| r.wrong).count(),
                    "lower_bound_2n": 2.0 * mean_n,
                    "baseline_failed": mine.iter().filter(|r| r.baseline.is_none()).count(),
                    "baseline_mean": baseline_mean,
                    "audit_mean": audit_mean,
                }));
            }
            Case::Identify(m) => rows.push(json!({
                "algorithm": "2",
                "family": format!("|Γ| = {m}"),
                "n": "3..11",
                "trials": trials,
                "failed": fails,
                "min": min,
                "mean": mean,
                "max": max,
                "bound": "2n + 2",
                "over_bound": over,
                "wrong": mine.iter().filter(|r| r.wrong).count(),
            })),
        }
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            "bound: the largest 3.5n + k + 2 over the trials (Theorem IV.9); over_bound counts runs above their own polygon's bound".into(),
            "lower_bound_2n: a reading is one number and a convex n-gon has 2n degrees of freedom, so no strategy uses fewer than 2n probes in general".into(),
            "failed: runs that stopped with a typed error; wrong: runs that answered with vertices more than 1e-7 of the polygon's size from the true ones (Algorithm 1) or named a member that is not the probed one (Algorithm 2)".into(),
            "audit_mean: of the probes of the runs that answered, how many the audit took on average (the probes left under 3.5n + k + 2 once the walk answered, testing the stretches of edges no reading saw; counted in min, mean and max)".into(),
            "baseline_failed, baseline_mean: the same polygons with Strategy::QueryOnly, Phase 1's choice of query points until every edge is confirmed (no Phase 2 walk), same budget".into(),
        ],
    })
}
