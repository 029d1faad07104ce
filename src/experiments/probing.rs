//! Experiments of proximity probing (Adler, Panahi, van der Stappen & Goldberg): probe counts of
//! Algorithm 1 beside its bound 3.5n + k + 2, and of Algorithm 2 beside 2n + 2.

use super::{ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::geometry::ConvexPolygon;
use crate::sensing::probing::{
    acute_angles, identify, probe_bound, reconstruct, Disk, Family, PolygonOracle, ProbeOptions,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![ExperimentSpec {
        name: "probing",
        about: "Adler et al.: Algorithm 1 probes vs 3.5n+k+2 (n = 3..200, 9 families); Algorithm 2 vs 2n+2",
        run,
    }]
}

const NS: [usize; 12] = [3, 4, 5, 6, 8, 10, 15, 20, 30, 50, 100, 200];

fn run(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let trials = p.trials.unwrap_or(20);
    if trials == 0 {
        return Err(ExperimentError::Input("--trials must be at least 1".into()));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let mut rows = Vec::new();
    for fam in Family::ALL {
        for &n in &NS {
            if fam == Family::Thin && n > 3 {
                continue;
            }
            let (mut lo, mut hi, mut sum, mut ok, mut fails, mut over) =
                (usize::MAX, 0usize, 0usize, 0usize, 0usize, 0usize);
            let mut bound: f64 = 0.0;
            let mut nsum = 0usize;
            for _ in 0..trials {
                let poly = fam.sample(&mut rng, n);
                let disk = Disk::around(&poly, rng.random_range(0.1..1.0));
                let opts = ProbeOptions {
                    start_angle: rng.random::<f64>() * std::f64::consts::TAU,
                    max_probes: 8 * poly.len() + 40,
                    ..Default::default()
                };
                let k = acute_angles(poly.vertices());
                let b = probe_bound(poly.len(), k);
                bound = bound.max(b);
                nsum += poly.len();
                match reconstruct(&mut PolygonOracle::new((*poly).clone()), disk, &opts) {
                    Ok(r) => {
                        let c = r.count();
                        ok += 1;
                        lo = lo.min(c);
                        hi = hi.max(c);
                        sum += c;
                        if c as f64 > b {
                            over += 1;
                        }
                    }
                    Err(_) => fails += 1,
                }
            }
            let mean_n = nsum as f64 / trials as f64;
            rows.push(json!({
                "algorithm": "1",
                "family": fam.name(),
                "n": mean_n,
                "trials": trials,
                "failed": fails,
                "min": if ok > 0 { json!(lo) } else { json!(null) },
                "mean": if ok > 0 { json!(sum as f64 / ok as f64) } else { json!(null) },
                "max": if ok > 0 { json!(hi) } else { json!(null) },
                "bound": bound,
                "over_bound": over,
                "lower_bound_2n": 2.0 * mean_n,
            }));
        }
    }
    for &m in &[2usize, 5, 10, 20, 50] {
        let (mut lo, mut hi, mut sum, mut ok, mut fails, mut over, mut wrong) =
            (usize::MAX, 0usize, 0usize, 0usize, 0usize, 0usize, 0usize);
        for _ in 0..trials {
            let set: Vec<ConvexPolygon> = (0..m)
                .map(|_| {
                    let n = rng.random_range(3..12);
                    Family::Disc.sample(&mut rng, n)
                })
                .collect();
            let pick = rng.random_range(0..m);
            let pose = crate::geometry::Pose::new(
                rng.random_range(-5.0..5.0),
                rng.random_range(-5.0..5.0),
                rng.random::<f64>() * std::f64::consts::TAU,
            );
            let placed = set[pick].transformed(&pose);
            let disk = Disk::around(&placed, rng.random_range(0.2..1.0));
            let opts = ProbeOptions {
                start_angle: rng.random::<f64>() * std::f64::consts::TAU,
                max_probes: 200,
                ..Default::default()
            };
            match identify(
                &mut PolygonOracle::new((*placed).clone()),
                disk,
                &set,
                false,
                &opts,
            ) {
                Ok(id) => {
                    let c = id.count();
                    if id.index != pick && !id.consistent.iter().any(|(i, _)| *i == pick) {
                        wrong += 1;
                    }
                    ok += 1;
                    lo = lo.min(c);
                    hi = hi.max(c);
                    sum += c;
                    if c as f64 > 2.0 * set[pick].len() as f64 + 2.0 {
                        over += 1;
                    }
                }
                Err(_) => fails += 1,
            }
        }
        rows.push(json!({
            "algorithm": "2",
            "family": format!("|Γ| = {m}"),
            "n": "3..11",
            "trials": trials,
            "failed": fails,
            "min": if ok > 0 { json!(lo) } else { json!(null) },
            "mean": if ok > 0 { json!(sum as f64 / ok as f64) } else { json!(null) },
            "max": if ok > 0 { json!(hi) } else { json!(null) },
            "bound": "2n + 2",
            "over_bound": over,
            "wrong": wrong,
        }));
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            "bound: the largest 3.5n + k + 2 over the trials (Theorem IV.9); over_bound counts runs above their own polygon's bound".into(),
            "lower_bound_2n: a reading is one number and a convex n-gon has 2n degrees of freedom, so no strategy uses fewer than 2n probes in general".into(),
            "failed: runs that stopped with a typed error (never a wrong polygon: results are checked against every reading)".into(),
        ],
    })
}
