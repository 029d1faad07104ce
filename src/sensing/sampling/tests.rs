//! Tests of point sampling against independent oracles: brute-force minimum discriminating sets,
//! point-in-polygon signatures, boundary distances, the closed forms of Fig. 8.

use super::scenes::{scaled_to_perimeter, uniform_pose_in_square, LineArrangement};
use super::*;
use crate::geometry::{pt, Polygon};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
    Polygon::new(vec![pt(x0, y0), pt(x1, y0), pt(x1, y1), pt(x0, y1)]).unwrap()
}

/// The harmonic number H(k).
fn harmonic(k: u64) -> f64 {
    (1..=k).map(|i| 1.0 / i as f64).sum()
}

/// Smallest discriminating set by enumerating subsets of elements in order of size.
fn brute_force_minimum(inst: &DiscriminatingSet) -> Option<usize> {
    let m = inst.elements();
    assert!(m <= 16);
    (0..(1u32 << m))
        .filter(|mask| {
            let chosen: Vec<usize> = (0..m).filter(|e| mask >> e & 1 == 1).collect();
            inst.discriminates(&chosen)
        })
        .map(|mask| mask.count_ones() as usize)
        .min()
}

fn random_instance(rng: &mut ChaCha8Rng, n: usize, m: usize) -> DiscriminatingSet {
    let cols = (0..m)
        .map(|_| {
            let p = rng.random_range(0.1..0.9);
            (0..n as u32).filter(|_| rng.random_bool(p)).collect()
        })
        .collect();
    DiscriminatingSet::from_columns(n, cols)
}

#[test]
fn exact_matches_brute_force_and_greedy_meets_its_ratio() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let mut solved = 0;
    for _ in 0..400 {
        let n = rng.random_range(2..10);
        let m = rng.random_range(1..13);
        let inst = random_instance(&mut rng, n, m);
        let brute = brute_force_minimum(&inst);
        let bucket = greedy_hitting_set(&inst, |_| true);
        let part = greedy_partition(&inst, |_| true);
        match brute {
            None => {
                assert!(inst.indistinguishable_pair().is_some());
                assert!(!bucket.unresolved.is_empty() && !part.unresolved.is_empty());
                assert_eq!(
                    exact_minimum(&inst, |_| true, None, 1 << 20),
                    ExactResult::Infeasible
                );
            }
            Some(min) => {
                solved += 1;
                let ExactResult::Optimal(ex) = exact_minimum(&inst, |_| true, None, 1 << 20) else {
                    panic!("exact search did not finish");
                };
                assert_eq!(ex.len(), min);
                assert!(inst.discriminates(&ex));
                let max_deg = (0..m).map(|e| inst.pairs_split(e)).max().unwrap();
                for g in [&bucket, &part] {
                    assert!(g.unresolved.is_empty());
                    assert!(inst.discriminates(&g.chosen));
                    check_lemma1(n, g.chosen.len()).unwrap();
                    assert!(g.chosen.len() >= min);
                    // Johnson–Lovász: greedy ≤ H(max degree) · optimum < 2 ln n · optimum.
                    assert!(g.chosen.len() as f64 <= harmonic(max_deg) * min as f64 + 1e-9);
                    assert!(n < 3 || g.chosen.len() as f64 <= 2.0 * (n as f64).ln() * min as f64);
                }
                check_lemma1(n, min).unwrap();
            }
        }
    }
    assert!(solved > 150);
}

/// Smallest discriminating set by enumerating `k`-subsets of distinct columns for `k = 0, 1, …`
/// (an independent second method for instances too large for subset-of-all enumeration).
fn combinations_minimum(inst: &DiscriminatingSet, usable: impl Fn(usize) -> bool) -> Option<usize> {
    let mut cols: Vec<usize> = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for e in 0..inst.elements() {
        if usable(e) && seen.insert(inst.col(e).to_vec()) {
            cols.push(e);
        }
    }
    if !inst.discriminates(&cols) {
        return None;
    }
    fn search(
        cols: &[usize],
        k: usize,
        start: usize,
        pick: &mut Vec<usize>,
        inst: &DiscriminatingSet,
    ) -> bool {
        if pick.len() == k {
            return inst.discriminates(pick);
        }
        for i in start..cols.len() {
            pick.push(cols[i]);
            if search(cols, k, i + 1, pick, inst) {
                return true;
            }
            pick.pop();
        }
        false
    }
    (0..=cols.len()).find(|&k| search(&cols, k, 0, &mut Vec::new(), inst))
}

#[test]
fn exact_matches_a_combinations_search_on_medium_instances() {
    // Instances with 8–14 subsets and up to 30 elements: too many elements for subsets-of-all,
    // and with minima near ⌈log₂ n⌉, where the balance filter and pair packing do the work.
    let mut rng = ChaCha8Rng::seed_from_u64(57);
    let mut optimal = 0;
    for round in 0..60 {
        let n = rng.random_range(8..15);
        let m = rng.random_range(10..31);
        let inst = random_instance(&mut rng, n, m);
        let usable = |e: usize| round % 3 != 0 || e % 4 != 1;
        let want = combinations_minimum(&inst, usable);
        match exact_minimum(&inst, usable, None, 1 << 22) {
            ExactResult::Optimal(s) => {
                optimal += 1;
                assert!(s.iter().all(|&e| usable(e)) && inst.discriminates(&s));
                assert_eq!(Some(s.len()), want, "round {round}");
            }
            ExactResult::Infeasible => assert_eq!(want, None, "round {round}"),
            other => panic!("round {round}: {other:?}"),
        }
    }
    assert!(optimal > 40);
}

#[test]
fn exhausted_budget_reports_unknown_with_a_valid_lower_bound() {
    // A dense random instance: a budget of a few nodes cannot finish it.
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let inst = random_instance(&mut rng, 40, 400);
    let g = greedy_partition(&inst, |_| true);
    match exact_minimum(&inst, |_| true, Some(&g.chosen), 5) {
        ExactResult::Unknown { best, lower_bound } => {
            assert_eq!(best.as_deref(), Some(&g.chosen[..]));
            assert!(lower_bound >= ceil_log2(40) && lower_bound <= g.chosen.len());
        }
        other => panic!("{other:?}"),
    }
    // More than 64 subsets: not searched.
    let big = random_instance(&mut rng, 65, 30);
    assert!(matches!(
        exact_minimum(&big, |_| true, None, 1 << 20),
        ExactResult::Unknown { .. }
    ));
}

#[test]
fn usable_filter_is_respected_by_both_greedies_and_exact() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for _ in 0..200 {
        let inst = random_instance(&mut rng, 6, 12);
        let ok = |e: usize| !e.is_multiple_of(3);
        for g in [greedy_hitting_set(&inst, ok), greedy_partition(&inst, ok)] {
            assert!(g.chosen.iter().all(|&e| ok(e)));
            // Unresolved pairs are exactly those no usable element splits.
            for i in 0..6 {
                for j in i + 1..6 {
                    let splittable = (0..12).filter(|&e| ok(e)).any(|e| {
                        inst.col(e).contains(&(i as u32)) != inst.col(e).contains(&(j as u32))
                    });
                    assert_eq!(splittable, !g.unresolved.contains(&(i, j)));
                }
            }
        }
        if let ExactResult::Optimal(s) = exact_minimum(&inst, ok, None, 1 << 20) {
            assert!(s.iter().all(|&e| ok(e)) && inst.discriminates(&s));
        }
    }
}

#[test]
fn lemma1_bounds() {
    assert_eq!(ceil_log2(1), 0);
    assert_eq!(ceil_log2(2), 1);
    assert_eq!(ceil_log2(5), 3);
    assert_eq!(ceil_log2(8), 3);
    assert_eq!(ceil_log2(9), 4);
    assert!(check_lemma1(8, 2).is_err());
    assert!(check_lemma1(8, 8).is_err());
    assert!(check_lemma1(8, 3).is_ok() && check_lemma1(8, 7).is_ok());
}

#[test]
fn fig8_constructions_reach_the_bounds_exactly() {
    for n in 2..=16 {
        let lower = fig8_lower(n);
        let r = plan_sampling(
            &lower,
            &SamplingOptions {
                exact_budget: Some(1 << 20),
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(r.regions, n + ceil_log2(n), "Fig. 8(a), n = {n}");
        assert_eq!(r.exact_minimum, Some(ceil_log2(n)), "Fig. 8(a), n = {n}");
        assert!(r.plan.points.len() >= ceil_log2(n));
    }
    for n in 2..=12 {
        let upper = fig8_upper(n);
        let r = plan_sampling(
            &upper,
            &SamplingOptions {
                exact_budget: Some(1 << 20),
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(r.regions, n);
        assert_eq!(r.exact_minimum, Some(n - 1), "Fig. 8(b), n = {n}");
        assert_eq!(r.plan.points.len(), n - 1);
    }
}

/// Every check a plan must pass against the poses themselves.
fn verify_plan(poses: &[Polygon], plan: &SamplePlan) {
    assert_eq!(plan.signatures.len(), poses.len());
    for (k, p) in poses.iter().enumerate() {
        for (j, q) in plan.points.iter().enumerate() {
            // Oracle: exact point-in-polygon.
            assert_eq!(p.contains(q), plan.signatures[k][j], "pose {k} point {j}");
            // Clearance from every edge of every pose.
            let d = p.boundary_distance(q);
            assert!(d >= plan.clearance, "point {j} is {d} from pose {k}");
            assert!(d >= plan.point_clearance[j] * (1.0 - 1e-9) - 1e-12);
        }
        assert_eq!(identify(plan, &plan.signatures[k]), Some(k));
    }
    let mut sigs = plan.signatures.clone();
    sigs.sort();
    assert!(sigs.windows(2).all(|w| w[0] != w[1]), "signatures distinct");
}

#[test]
fn random_scenes_give_discriminating_points_with_clearance() {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let lines = LineArrangement::random(&mut rng, 40);
    let mut exact_checked = 0;
    for scene in 0..150 {
        let n = rng.random_range(2..12);
        let side = 10.0;
        let same = rng.random_bool(0.5);
        let base = scaled_to_perimeter(
            &lines.random_polygon(&mut rng, 3),
            rng.random_range(4.0..9.0),
        );
        let poses: Vec<Polygon> = (0..n)
            .map(|_| {
                let shape = if same {
                    base.clone()
                } else {
                    let k = rng.random_range(3..8);
                    scaled_to_perimeter(
                        &lines.random_polygon(&mut rng, k),
                        rng.random_range(4.0..9.0),
                    )
                };
                let pose = uniform_pose_in_square(&mut rng, &shape, side).expect("fits");
                shape.transformed(&pose)
            })
            .collect();
        let clearance = [0.0, 0.01, 0.05][scene % 3];
        let opts = SamplingOptions {
            clearance,
            exact_budget: Some(200_000),
            method: [GreedyMethod::Bucket, GreedyMethod::Partition][scene % 2],
        };
        match plan_sampling(&poses, &opts) {
            Ok(r) => {
                verify_plan(&poses, &r.plan);
                let g = r.plan.points.len();
                check_lemma1(n, g).unwrap();
                if let Some(ex) = r.exact_minimum {
                    exact_checked += 1;
                    assert!(ex <= g && ex >= ceil_log2(n));
                    assert!(g as f64 <= 2.0 * (n as f64).ln() * ex as f64, "{g} vs {ex}");
                }
            }
            Err(SamplingError::NoBasisAtClearance { largest, .. }) => {
                assert!(largest < clearance);
                let again = SamplingOptions {
                    clearance: largest,
                    ..opts
                };
                let r = plan_sampling(&poses, &again).expect("the reported clearance works");
                verify_plan(&poses, &r.plan);
            }
            Err(e) => panic!("scene {scene}: {e}"),
        }
    }
    assert!(exact_checked > 100);
}

#[test]
fn identical_poses_are_named() {
    let a = rect(0.0, 0.0, 2.0, 1.0);
    let b = rect(1.0, 0.0, 3.0, 1.0);
    let err = sample_points(&[a.clone(), b.clone(), a.clone()], 0.0).unwrap_err();
    assert_eq!(
        err,
        SamplingError::Indistinguishable {
            first: 0,
            second: 2
        }
    );
    assert!(err.to_string().contains("poses 0 and 2"));
}

#[test]
fn degenerate_scenes_still_plan() {
    let scenes: Vec<Vec<Polygon>> = vec![
        // Shared edges.
        vec![
            rect(0.0, 0.0, 1.0, 1.0),
            rect(1.0, 0.0, 2.0, 1.0),
            rect(0.0, 1.0, 2.0, 2.0),
        ],
        // Touching vertices.
        vec![
            rect(0.0, 0.0, 1.0, 1.0),
            rect(1.0, 1.0, 2.0, 2.0),
            rect(2.0, 0.0, 3.0, 1.0),
        ],
        // Collinear overlapping edges.
        vec![
            rect(0.0, 0.0, 2.0, 1.0),
            rect(1.0, 0.0, 3.0, 1.0),
            rect(0.5, 0.0, 2.5, 0.5),
        ],
        // Nested, with holes.
        fig8_upper(5),
    ];
    for poses in scenes {
        let plan = sample_points(&poses, 0.1).unwrap();
        verify_plan(&poses, &plan);
    }
}

#[test]
fn clearance_too_large_reports_the_largest_that_works() {
    // Two long rectangles offset by 0.2: they differ only in strips 0.2 wide.
    let poses = [rect(0.0, 0.0, 10.0, 1.0), rect(0.2, 0.0, 10.2, 1.0)];
    let err = sample_points(&poses, 0.5).unwrap_err();
    let SamplingError::NoBasisAtClearance { largest, .. } = err else {
        panic!("{err}");
    };
    // The strips are 0.2 × 1: their largest inscribed circle has radius 0.1.
    assert!((largest - 0.1).abs() < 1e-3, "{largest}");
    verify_plan(&poses, &sample_points(&poses, largest).unwrap());
}

#[test]
fn bad_input_is_a_typed_error() {
    assert_eq!(sample_points(&[], 0.0), Err(SamplingError::NoPoses));
    let a = rect(0.0, 0.0, 1.0, 1.0);
    assert!(matches!(
        sample_points(std::slice::from_ref(&a), f64::NAN),
        Err(SamplingError::BadClearance(_))
    ));
    assert!(matches!(
        sample_points(std::slice::from_ref(&a), -1.0),
        Err(SamplingError::BadClearance(_))
    ));
    let one = sample_points(&[a], 0.0).unwrap();
    assert!(one.points.is_empty());
    assert_eq!(identify(&one, &[]), Some(0));
    assert_eq!(identify(&one, &[true]), None);
}

#[test]
fn random_walk_polygons_are_valid_and_varied() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let lines = LineArrangement::random(&mut rng, 100);
    let sizes: Vec<usize> = (0..200)
        .map(|_| {
            let k = rng.random_range(3..8);
            let p = lines.random_polygon(&mut rng, k);
            assert!(p.len() >= k);
            p.len()
        })
        .collect();
    let mean = sizes.iter().sum::<usize>() as f64 / sizes.len() as f64;
    assert!(
        mean > 4.0 && *sizes.iter().max().unwrap() > 8,
        "mean {mean}"
    );
    let p = scaled_to_perimeter(&lines.random_polygon(&mut rng, 5), 7.0);
    assert!((p.perimeter() - 7.0).abs() < 1e-9);
    assert!(p.centroid().coords.norm() < 1e-9);
}
