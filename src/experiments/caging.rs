//! Pure-geometric experiments on coverage diameters and cage formation (Vongmasa & Sudsang).
//! The Rapier transport experiment is `caging-transport`.

use super::{parallel, ExperimentError, ExperimentParams, ExperimentResult, ExperimentSpec};
use crate::caging::{
    coverage_diameter, coverage_diameter_sampled, coverage_diameter_with, form_cage, Formulation,
};
use crate::geometry::{random, Polygon, Pose};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![
        ExperimentSpec {
            name: "coverage-diameter",
            about:
                "coverage diameter vs minimum width (convex) and a sampled oracle (non-convex); \
                    how often the paper's graph of §IV-D is wrong",
            run: coverage_experiment,
        },
        ExperimentSpec {
            name: "cage-formation",
            about: "fewest disc robots caging each part of worlds/parts.toml, against the lower \
                    bound for any ring, over random poses",
            run: cage_experiment,
        },
    ]
}

/// For each family of random polygons and size: the largest disagreement with the independent
/// value (the minimum width for convex families; for star polygons the sampled oracle, as a
/// fraction of its error bound, which must stay in [0, 1]), how often the paper's own graph
/// (§IV-D) gives a larger value, and the mean ratio of φ_cov to the hull's minimum width.
/// Default 100 trials a row.
fn coverage_experiment(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    let trials = p.trials.unwrap_or(100).max(1);
    const FAMILIES: [(&str, bool); 4] = [
        ("hull of points in disc", true),
        ("hull of points in square", true),
        ("circular march", true),
        ("star polygon", false),
    ];
    const SIZES: [usize; 3] = [6, 12, 24];
    // Polygon `t` of family `f` and size `s` is trial `(f · 3 + s) · trials + t`. Its outcome:
    // the disagreement with the independent value, whether the paper's graph gave a larger
    // value, φ_cov over the hull's width, and the share of the state graph settled.
    let outs: Vec<(f64, bool, f64, f64)> =
        parallel::trials(FAMILIES.len() * SIZES.len() * trials, |j| {
            let (row, t) = (j / trials, j % trials);
            let ((family, convex), n) = (FAMILIES[row / SIZES.len()], SIZES[row % SIZES.len()]);
            let mut rng = ChaCha8Rng::seed_from_u64(parallel::trial_seed(
                p.seed,
                &[(row / SIZES.len()) as u64, n as u64, t as u64],
            ));
            let poly: Polygon = match family {
                "hull of points in disc" => random::hull_of_points_in_disc(&mut rng, n, 1.0)
                    .polygon()
                    .clone(),
                "hull of points in square" => random::hull_of_points_in_square(&mut rng, n, 2.0)
                    .polygon()
                    .clone(),
                "circular march" => random::circular_march(&mut rng, n, 1.0).polygon().clone(),
                _ => random::star_polygon(&mut rng, n, 0.3, 1.0),
            };
            let cov =
                coverage_diameter(&poly).map_err(|e| ExperimentError::Internal(e.to_string()))?;
            let w = poly.convex_hull().min_width().0;
            let off = if convex {
                (cov.phi_cov - w).abs()
            } else {
                let step = (poly.perimeter() / 600.0).max(1e-3);
                let s = coverage_diameter_sampled(&poly, step)
                    .map_err(|e| ExperimentError::Internal(e.to_string()))?;
                (s.value - cov.phi_cov) / s.error_bound
            };
            let paper = coverage_diameter_with(&poly, Formulation::Paper)
                .map_err(|e| ExperimentError::Internal(e.to_string()))?;
            Ok((
                off,
                paper.phi_cov > cov.phi_cov * (1.0 + 1e-12),
                cov.phi_cov / w,
                cov.settled as f64 / (2 * poly.len() * poly.len()) as f64,
            ))
        })?;
    let mut rows = Vec::new();
    for (row, mine) in outs.chunks(trials).enumerate() {
        let ((family, convex), n) = (FAMILIES[row / SIZES.len()], SIZES[row % SIZES.len()]);
        let worst = mine.iter().map(|o| o.0).fold(0.0f64, f64::max);
        let paper_wrong = mine.iter().filter(|o| o.1).count();
        let ratio: f64 = mine.iter().map(|o| o.2).sum();
        let settled: f64 = mine.iter().map(|o| o.3).sum();
        let t = trials as f64;
        rows.push(json!({
            "family": family,
            "n": n,
            "trials": trials,
            "check": if convex { "max |φ_cov − min width|" } else { "max (oracle − φ_cov)/h" },
            "worst": worst,
            "paper graph too large %": 100.0 * paper_wrong as f64 / t,
            "mean φ_cov / hull width": ratio / t,
            "mean settled / 2n²": settled / t,
        }));
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            "Convex rows: φ_cov must equal the minimum width (worst ≈ 1e-15). Star rows: the \
             sampled oracle's value v satisfies φ_cov ≤ v ≤ φ_cov + h, so worst lies in [0, 1]."
                .into(),
            "The paper's graph lacks transitions between opposite sides of a square E_i × E_j; \
             the percentage is how often that makes its value too large."
                .into(),
        ],
    })
}

/// For each part of the parts file and robot radius r ∈ {0.1, 0.25, 0.5, 1} × φ_cov, margin
/// 0.2 φ_cov: the fewest robots over random poses (min and max of the count), the lower bound
/// any ring must meet, and the worst gap as a fraction of the bound. Default 20 poses a row.
fn cage_experiment(p: &ExperimentParams) -> Result<ExperimentResult, ExperimentError> {
    const RADII: [f64; 4] = [0.1, 0.25, 0.5, 1.0];
    let trials = p.trials.unwrap_or(20).max(1);
    let path = p
        .parts_file
        .clone()
        .unwrap_or_else(|| "worlds/parts.toml".into());
    let world = crate::scenario::load_world(&path)
        .map_err(|e| ExperimentError::Input(format!("--parts {}: {e}", path.display())))?;
    let phis = world
        .parts
        .iter()
        .map(|def| {
            coverage_diameter(&def.polygon)
                .map(|c| c.phi_cov)
                .map_err(|e| ExperimentError::Input(format!("part {}: {e}", def.name)))
        })
        .collect::<Result<Vec<f64>, _>>()?;
    // Pose `t` of part `k` and radius `i` is trial `(k · 4 + i) · trials + t`. Its outcome: the
    // cage's robots, the ring's lower bound and the largest gap over the gap bound.
    let outs: Vec<(usize, usize, f64)> =
        parallel::trials(world.parts.len() * RADII.len() * trials, |j| {
            let (row, t) = (j / trials, j % trials);
            let (k, i) = (row / RADII.len(), row % RADII.len());
            let (def, phi) = (&world.parts[k], phis[k]);
            let mut rng = ChaCha8Rng::seed_from_u64(parallel::trial_seed(
                p.seed,
                &[k as u64, i as u64, t as u64],
            ));
            let pose = Pose::new(0.0, 0.0, rng.random_range(0.0..std::f64::consts::TAU));
            let cage = form_cage(&def.polygon, pose, RADII[i] * phi, 0.2 * phi)
                .map_err(|e| ExperimentError::Internal(format!("part {}: {e}", def.name)))?;
            Ok((
                cage.centres.len(),
                cage.lower_bound,
                cage.max_gap() / cage.gap_bound,
            ))
        })?;
    let mut rows = Vec::new();
    for (row, mine) in outs.chunks(trials).enumerate() {
        let (k, i) = (row / RADII.len(), row % RADII.len());
        let def = &world.parts[k];
        rows.push(json!({
            "part": def.name,
            "vertices": def.polygon.len(),
            "φ_cov": phis[k],
            "r/φ_cov": RADII[i],
            "robots min": mine.iter().map(|o| o.0).min(),
            "robots max": mine.iter().map(|o| o.0).max(),
            "lower bound": mine.iter().map(|o| o.1).min(),
            "worst gap / bound": mine.iter().map(|o| o.2).fold(0.0f64, f64::max),
        }));
    }
    Ok(ExperimentResult {
        rows,
        notes: vec![
            "margin = 0.2 φ_cov; robots on the offset curve of the part's hull, evenly spaced by \
             arc length; the lower bound ⌊perimeter(hull)/(2r + φ_cov − margin)⌋ + 1 holds for \
             any ring."
                .into(),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_experiment_rows_meet_their_bounds() {
        let p = ExperimentParams {
            trials: Some(5),
            seed: 3,
            site_ratio: None,
            parts_file: None,
            exact_budget: None,
        };
        let res = coverage_experiment(&p).unwrap();
        assert_eq!(res.rows.len(), 12);
        for row in &res.rows {
            let worst = row["worst"].as_f64().unwrap();
            if row["family"] == "star polygon" {
                assert!((-1e-9..=1.0 + 1e-9).contains(&worst), "{row}");
            } else {
                assert!(worst < 1e-9, "{row}");
            }
        }
    }
}
