//! Tests of the inscription algorithms against independent oracles.

use super::instances::{cone_of, random_pose, supporting_half_planes, DataSource};
use super::worst_case::appendix_a;
use super::*;
use crate::geometry::{pt, ConvexPolygon, Point, Pose, Vector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Brute-force support `max_k ⟨x_k, n⟩` of the part placed at `p` (O(n), no tables).
fn brute_support(part: &ConvexPolygon, p: &Pose, n: &Vector) -> f64 {
    part.vertices()
        .iter()
        .map(|v| p.apply(v).coords.dot(n))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Largest miss of the part at `p` against a cone's two lines (brute force).
fn cone_miss(part: &ConvexPolygon, p: &Pose, c: &Cone) -> f64 {
    c.half_planes()
        .iter()
        .map(|h| (brute_support(part, p, &h.normal) - h.offset).abs())
        .fold(0.0, f64::max)
}

fn same_pose(a: &Pose, b: &Pose, eps: f64) -> bool {
    crate::geometry::angle_diff(a.theta, b.theta).abs() <= eps
        && (a.x - b.x).abs() <= eps
        && (a.y - b.y).abs() <= eps
}

/// A random two-cone instance: a polygon from `src` at a random pose, two sites drawn around it
/// as §2.3 draws them (translated with the pose).
fn instance(rng: &mut ChaCha8Rng, src: DataSource, ratio: f64) -> (ConvexPolygon, Pose, [Cone; 2]) {
    let part = src.polygon(rng);
    let pose = random_pose(rng, 3.0);
    let mut cones = Vec::new();
    while cones.len() < 2 {
        let s = src.site(rng, ratio);
        // Sites are drawn about the polygon as generated, then carried with the pose.
        let s = pose.apply(&s);
        if let Some(c) = cone_of(&part, &pose, &s) {
            if cones.first().is_none_or(|c0: &Cone| c0.apex != c.apex) {
                cones.push(c);
            }
        }
    }
    (part, pose, [cones[0], cones[1]])
}

#[test]
fn sanity_two_cones_square() {
    let part =
        ConvexPolygon::new(vec![pt(0.0, 0.0), pt(3.0, 0.0), pt(2.0, 2.0), pt(0.0, 1.0)]).unwrap();
    let truth = Pose::new(1.0, 2.0, 0.4);
    let c = [
        cone_of(&part, &truth, &pt(-6.0, 0.0)).unwrap(),
        cone_of(&part, &truth, &pt(5.0, 9.0)).unwrap(),
    ];
    let poses = poses_from_cones(&part, &c, &Tolerance::exact()).unwrap();
    assert!(
        poses.iter().any(|p| same_pose(&p.pose, &truth, 1e-9)),
        "{poses:?}"
    );
}

/// The scale of a two-cone problem (part radius plus apex spread).
fn scale_of(part: &ConvexPolygon, cones: &[Cone]) -> f64 {
    let r = part
        .vertices()
        .iter()
        .map(|v| v.coords.norm())
        .fold(0.0, f64::max);
    let s = cones
        .iter()
        .map(|c| (c.apex - cones[0].apex).norm())
        .fold(0.0, f64::max);
    r + s
}

/// Independent counter of two-cone poses: a dense orientation sweep. At each θ the translation
/// is solved from cone 1's two support equations (brute-force support, a 2×2 solve), and the
/// residuals of the remaining lines are measured. Roots are bracketed two ways: sign changes of
/// the first residual (refined by bisection; this catches steep crossings) and grid minima of
/// the residual norm (refined by golden section; this catches tangential roots); a refined
/// point counts when every residual vanishes there. Shares no code with the solver.
fn sweep_count(part: &ConvexPolygon, first: &Cone, rest: &[HalfPlane], scale: f64) -> usize {
    let [hl, hr] = first.half_planes();
    let resid_vec = |theta: f64| -> Vec<f64> {
        let rot = Pose::new(0.0, 0.0, theta);
        let pl = hl.offset - brute_support(part, &rot, &hl.normal);
        let pr = hr.offset - brute_support(part, &rot, &hr.normal);
        let (a, b) = (hl.normal, hr.normal);
        let det = a.x * b.y - a.y * b.x;
        let tx = (b.y * pl - a.y * pr) / det;
        let ty = (-b.x * pl + a.x * pr) / det;
        let p = Pose::new(tx, ty, theta);
        rest.iter()
            .map(|h| brute_support(part, &p, &h.normal) - h.offset)
            .collect()
    };
    let resid = |theta: f64| resid_vec(theta).iter().map(|r| r * r).sum::<f64>().sqrt();
    let n = 6000;
    let step = std::f64::consts::TAU / n as f64;
    let vals: Vec<Vec<f64>> = (0..n).map(|i| resid_vec(i as f64 * step)).collect();
    let f: Vec<f64> = vals
        .iter()
        .map(|v| v.iter().map(|r| r * r).sum::<f64>().sqrt())
        .collect();
    let mut roots: Vec<f64> = Vec::new();
    let add = |x: f64, roots: &mut Vec<f64>| {
        if resid(x) <= 1e-7 * scale {
            let x = crate::geometry::wrap_angle(x);
            if !roots
                .iter()
                .any(|r| crate::geometry::angle_diff(*r, x).abs() < 1e-6)
            {
                roots.push(x);
            }
        }
    };
    for i in 0..n {
        // Sign change of the first residual in [θ_i, θ_{i+1}].
        let (r0, r1) = (vals[i][0], vals[(i + 1) % n][0]);
        if r0 == 0.0 {
            add(i as f64 * step, &mut roots);
        } else if r0 * r1 < 0.0 {
            let (mut lo, mut hi) = (i as f64 * step, (i + 1) as f64 * step);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if (resid_vec(mid)[0] < 0.0) == (r0 < 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            add(0.5 * (lo + hi), &mut roots);
        }
        let (fp, fc, fnx) = (f[(i + n - 1) % n], f[i], f[(i + 1) % n]);
        if !(fc <= fp && fc <= fnx) {
            continue;
        }
        let (lo, hi) = ((i as f64 - 1.0) * step, (i as f64 + 1.0) * step);
        let x = crate::geometry::golden_section_min(&resid, lo, hi, 80).expect("finite residuals");
        add(x, &mut roots);
    }
    roots.len()
}

/// The cone formed by two half-planes whose lines meet.
fn cone_of_half_planes(a: &HalfPlane, b: &HalfPlane) -> Cone {
    let (a, b) = if crate::geometry::cross(&a.normal, &b.normal) > 0.0 {
        (a, b)
    } else {
        (b, a)
    };
    let det = crate::geometry::cross(&a.normal, &b.normal);
    let apex = Point::new(
        (b.normal.y * a.offset - a.normal.y * b.offset) / det,
        (-b.normal.x * a.offset + a.normal.x * b.offset) / det,
    );
    Cone::new(
        apex,
        Vector::new(a.normal.y, -a.normal.x),
        Vector::new(-b.normal.y, b.normal.x),
        0,
    )
    .unwrap()
}

#[test]
fn exact_cones_recover_the_true_pose_within_6n() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut count = 0;
    let mut multi = 0;
    for trial in 0..10_500 {
        let src = match trial % 21 {
            0 => DataSource::Square100,
            1 => DataSource::Circle100,
            2 if trial % 105 == 2 => DataSource::Square1000,
            3 if trial % 105 == 3 => DataSource::Circle1000,
            k if k < 9 => DataSource::Square10,
            k if k < 15 => DataSource::Circle10,
            _ => DataSource::CircularMarch,
        };
        let ratio = [2.0, 5.0, 10.0][trial % 3];
        let (part, truth, cones) = instance(&mut rng, src, ratio);
        let poses = poses_from_cones(&part, &cones, &Tolerance::exact()).unwrap();
        let scale = scale_of(&part, &cones);
        assert!(
            poses.iter().any(|p| same_pose(&p.pose, &truth, 1e-9)),
            "trial {trial}: true pose {truth:?} not among {poses:?}"
        );
        assert!(
            poses.len() <= 6 * part.len(),
            "trial {trial}: {} poses",
            poses.len()
        );
        for p in &poses {
            for c in &cones {
                assert!(
                    cone_miss(&part, &p.pose, c) <= 1e-8 * scale,
                    "trial {trial}"
                );
            }
        }
        multi += usize::from(poses.len() > 1);
        count += 1;
    }
    assert!(count >= 10_000);
    // Two cones usually decide (Table 2); a solver returning everything would fail this.
    assert!(multi < count / 10, "{multi} ambiguous of {count}");
}

#[test]
fn pose_count_matches_a_dense_sweep() {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut several = 0;
    for trial in 0..1000 {
        let src = [
            DataSource::Square10,
            DataSource::Circle10,
            DataSource::CircularMarch,
        ][trial % 3];
        let ratio = [2.0, 10.0][trial % 2];
        let (part, _, cones) = instance(&mut rng, src, ratio);
        let scale = scale_of(&part, &cones);
        let poses = poses_from_cones(&part, &cones, &Tolerance::exact()).unwrap();
        let expect = sweep_count(&part, &cones[0], &cones[1].half_planes(), scale);
        assert_eq!(poses.len(), expect, "trial {trial}: {poses:?}");
        several += usize::from(expect > 1);
    }
    assert!(
        several > 0,
        "the oracle comparison never met an ambiguous case"
    );
}

/// Whether `p` places the part inside all three half-planes, touching each line (brute force).
fn embedded(part: &ConvexPolygon, p: &Pose, h: &[HalfPlane], eps: f64) -> bool {
    h.iter()
        .all(|h| (brute_support(part, p, &h.normal) - h.offset).abs() <= eps)
}

#[test]
fn appendix_a_worst_case_reaches_6n_exactly() {
    for n in 3..=12 {
        let (part, tri, h) = appendix_a(n);
        let th1 = embed_in_half_planes(&part, &h).unwrap();
        assert_eq!(th1.len(), 6 * n, "Theorem 1, n = {n}");
        for (i, a) in th1.iter().enumerate() {
            assert!(
                embedded(&part, &a.pose, &h, 1e-9),
                "n = {n}: pose {i} not embedded"
            );
            for b in &th1[i + 1..] {
                assert!(
                    !same_pose(&a.pose, &b.pose, 1e-7),
                    "n = {n}: duplicate poses"
                );
            }
        }
        // The same count by polygon inscription (Algorithm 2 on the triangle's vertex cones),
        // and by two cones at two corners (Corollary 1's bound is reached).
        assert_eq!(
            inscribe_in_polygon(&part, &tri).unwrap().len(),
            6 * n,
            "n = {n}"
        );
        let cones = Cone::at_vertices(&tri);
        let two = poses_from_cones(&part, &cones[..2], &Tolerance::exact()).unwrap();
        assert_eq!(two.len(), 6 * n, "two cones, n = {n}");
        // And by the independent sweep.
        let scale = scale_of(&part, &cones);
        // Cone 0 is bounded by the lines of edges 2 and 0; the third line is edge 1.
        assert_eq!(
            sweep_count(&part, &cones[0], &[h[1]], scale),
            6 * n,
            "sweep, n = {n}"
        );
    }
}

#[test]
fn theorem_1_agrees_with_two_cones_sharing_a_line_and_the_sweep() {
    let mut rng = ChaCha8Rng::seed_from_u64(43);
    let mut total = 0;
    for trial in 0..1500 {
        let src = [
            DataSource::Square10,
            DataSource::Circle10,
            DataSource::CircularMarch,
            DataSource::Square100,
        ][trial % 4];
        let part = src.polygon(&mut rng);
        let h = supporting_half_planes(&mut rng, &part);
        let poses = embed_in_half_planes(&part, &h).unwrap();
        assert!(poses.len() <= 6 * part.len(), "trial {trial}");
        assert!(
            poses
                .iter()
                .any(|p| same_pose(&p.pose, &Pose::identity(), 1e-9)),
            "trial {trial}: the drawn pose is missing"
        );
        // Second method: cones (h0, h1) and (h1, h2) through the two-cone solver.
        let par = |a: &HalfPlane, b: &HalfPlane| {
            crate::geometry::cross(&a.normal, &b.normal).abs() < 1e-9
        };
        if par(&h[0], &h[1]) || par(&h[1], &h[2]) {
            continue;
        }
        let c = [
            cone_of_half_planes(&h[0], &h[1]),
            cone_of_half_planes(&h[1], &h[2]),
        ];
        if c[0].apex == c[1].apex {
            continue;
        }
        let two = poses_from_cones(&part, &c, &Tolerance::exact()).unwrap();
        assert_eq!(
            two.len(),
            poses.len(),
            "trial {trial}: {two:?} vs {poses:?}"
        );
        if trial % 3 == 0 {
            let scale = scale_of(&part, &c);
            assert_eq!(
                sweep_count(&part, &c[0], &[h[2]], scale),
                poses.len(),
                "trial {trial}"
            );
        }
        total += poses.len();
    }
    assert!(
        total > 1500 * 2,
        "three half-planes should usually leave several poses"
    );
}

#[test]
fn one_cone_locus_pieces_are_tangent_and_at_most_2n() {
    let mut rng = ChaCha8Rng::seed_from_u64(44);
    for trial in 0..2000 {
        let src = DataSource::ALL[trial % 7];
        if matches!(src, DataSource::Square1000 | DataSource::Circle1000) && trial % 10 != 4 {
            continue;
        }
        let part = src.polygon(&mut rng);
        let site = src.site(&mut rng, 3.0);
        let cone = cone_of(&part, &Pose::identity(), &site).unwrap();
        let locus = one_cone_locus(&part, &cone);
        let n = part.len();
        // At most 2n intervals; the piece split at θ = 0 is counted once.
        let wrap_split = locus.pieces.len() > 1
            && locus.pieces[0].left_vertex == locus.pieces.last().unwrap().left_vertex
            && locus.pieces[0].right_vertex == locus.pieces.last().unwrap().right_vertex;
        assert!(
            locus.pieces.len() - usize::from(wrap_split) <= 2 * n,
            "trial {trial}"
        );
        assert_eq!(locus.pieces[0].lo, 0.0);
        assert_eq!(locus.pieces.last().unwrap().hi, std::f64::consts::TAU);
        for w in locus.pieces.windows(2) {
            assert_eq!(w[0].hi, w[1].lo);
        }
        let scale = scale_of(&part, &[cone]);
        for piece in &locus.pieces {
            let mid = 0.5 * (piece.lo + piece.hi);
            let p = piece.pose(&cone.apex, mid);
            assert!(
                cone_miss(&part, &p, &cone) <= 1e-12 * scale,
                "trial {trial}"
            );
            // The contact vertices are the brute-force support vertices.
            let [hl, hr] = cone.half_planes();
            let arg = |n: &Vector| {
                let placed = part.transformed(&p);
                placed.support_vertex(n)
            };
            assert_eq!(piece.left_vertex, arg(&hl.normal), "trial {trial}");
            assert_eq!(piece.right_vertex, arg(&hr.normal), "trial {trial}");
        }
        // The locus is continuous across interval boundaries.
        for w in locus.pieces.windows(2) {
            let a = w[0].pose(&cone.apex, w[0].hi);
            let b = w[1].pose(&cone.apex, w[1].lo);
            assert!((a.x - b.x).hypot(a.y - b.y) <= 1e-9 * scale);
        }
    }
}

/// §2.2.1: a triangle sliding in a cone. `p_0` traces an ellipse unless it lies on the circle
/// through the apex and the two contacts, `r/s = sin(φ ∓ α)/sin φ`, when the ellipse degenerates
/// into a segment of the line `cos(φ/2 − α) x + sin(φ/2 − α) y = 0` (case (a), in the paper's frame:
/// apex at the origin, y axis bisecting the cone).
#[test]
fn triangle_locus_degenerates_on_the_papers_condition() {
    let mut rng = ChaCha8Rng::seed_from_u64(45);
    for _ in 0..300 {
        let phi: f64 = rng.random_range(0.3..2.5);
        let alpha: f64 = rng.random_range(0.05..(phi.min(std::f64::consts::PI - phi)));
        let s: f64 = rng.random_range(0.5..2.0);
        let on_circle = rng.random_bool(0.5);
        let r_circle = s * (phi - alpha).sin() / phi.sin();
        let r = if on_circle {
            r_circle
        } else {
            r_circle * rng.random_range(0.3..0.9)
        };
        // The triangle in its own frame: p2 at the origin, p1 at (−s, 0) (γ = π), p0 above
        // at angle α from p2p1.
        let p2 = pt(0.0, 0.0);
        let p1 = pt(-s, 0.0);
        let p0 = pt(
            r * (std::f64::consts::PI - alpha).cos(),
            r * (std::f64::consts::PI - alpha).sin(),
        );
        let tri = ConvexPolygon::new(vec![p2, p0, p1]).unwrap();
        let cone = Cone::new(
            pt(0.0, 0.0),
            Vector::new(-(phi / 2.0).sin(), (phi / 2.0).cos()),
            Vector::new((phi / 2.0).sin(), (phi / 2.0).cos()),
            0,
        )
        .unwrap();
        let locus = one_cone_locus(&tri, &cone);
        // The piece where p1 is on the left ray and p2 on the right.
        let i1 = tri.vertices().iter().position(|v| *v == p1).unwrap();
        let i2 = tri.vertices().iter().position(|v| *v == p2).unwrap();
        let piece = locus
            .pieces
            .iter()
            .find(|p| p.left_vertex == i1 && p.right_vertex == i2)
            .expect("the sliding piece");
        let curve = piece.curve_of(&cone.apex, &p0);
        if on_circle {
            assert!(matches!(curve, LocusCurve::Segment { .. }), "{curve:?}");
            let (c, sn) = ((phi / 2.0 - alpha).cos(), (phi / 2.0 - alpha).sin());
            for k in 0..=8 {
                let th = piece.lo + (piece.hi - piece.lo) * k as f64 / 8.0;
                let q = curve.at(th);
                assert!((c * q.x + sn * q.y).abs() < 1e-9, "off the paper's line");
            }
        } else {
            assert!(matches!(curve, LocusCurve::Ellipse { .. }), "{curve:?}");
        }
    }
}

#[test]
fn noisy_cones_keep_the_true_pose_within_tolerance() {
    let mut rng = ChaCha8Rng::seed_from_u64(46);
    let sigma = 0.1f64.to_radians();
    let normal = rand_distr::Normal::new(0.0, sigma).unwrap();
    let mut hits = 0;
    let trials = 1000;
    for trial in 0..trials {
        let src = [
            DataSource::Square10,
            DataSource::Circle10,
            DataSource::CircularMarch,
        ][trial % 3];
        let (part, truth, cones) = instance(&mut rng, src, 2.0);
        let noisy: Vec<Cone> = cones
            .iter()
            .map(|c| {
                let turn = |v: Vector, a: f64| {
                    Vector::new(v.x * a.cos() - v.y * a.sin(), v.x * a.sin() + v.y * a.cos())
                };
                let l = turn(c.left, rng.sample(normal));
                let r = turn(c.right, rng.sample(normal));
                Cone::new(c.apex, l, r, 0).unwrap()
            })
            .collect();
        let poses = poses_from_cones(&part, &noisy, &Tolerance::angular(sigma)).unwrap();
        hits += usize::from(poses.iter().any(|p| p.contains(&truth)));
    }
    assert!(hits * 100 >= 99 * trials, "{hits} of {trials}");
}

#[test]
fn many_cones_equal_brute_force_filtering() {
    let mut rng = ChaCha8Rng::seed_from_u64(47);
    for trial in 0..1000 {
        let src = [DataSource::Square10, DataSource::CircularMarch][trial % 2];
        let part = src.polygon(&mut rng);
        let truth = random_pose(&mut rng, 2.0);
        let m = rng.random_range(2..=10);
        let mut cones = Vec::new();
        while cones.len() < m {
            let s = truth.apply(&src.site(&mut rng, 5.0));
            cones.push(cone_of(&part, &truth, &s).unwrap());
        }
        let scale = scale_of(&part, &cones);
        let all = poses_from_cones(&part, &cones, &Tolerance::exact()).unwrap();
        let two = poses_from_cones(&part, &cones[..2], &Tolerance::exact()).unwrap();
        let kept: Vec<&PoseCandidate> = two
            .iter()
            .filter(|p| {
                cones
                    .iter()
                    .all(|c| cone_miss(&part, &p.pose, c) <= 1e-9 * scale)
            })
            .collect();
        assert_eq!(all.len(), kept.len(), "trial {trial}");
        assert!(all.iter().any(|p| same_pose(&p.pose, &truth, 1e-9)));
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let part = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(0.0, 1.0)]).unwrap();
    let c = Cone::new(
        pt(-3.0, 0.0),
        Vector::new(1.0, 0.5),
        Vector::new(1.0, -0.5),
        0,
    )
    .unwrap();
    assert!(matches!(
        poses_from_cones(&part, &[c], &Tolerance::exact()),
        Err(InscriptionError::TooFew { .. })
    ));
    assert!(matches!(
        poses_from_cones(&part, &[c, c], &Tolerance::exact()),
        Err(InscriptionError::CoincidentApexes { .. })
    ));
    let swapped = Cone {
        apex: pt(3.0, 3.0),
        left: c.right,
        right: c.left,
    };
    assert!(matches!(
        poses_from_cones(&part, &[c, swapped], &Tolerance::exact()),
        Err(InscriptionError::BadCone { cone: 1, .. })
    ));
    let nan = Cone {
        apex: pt(f64::NAN, 0.0),
        ..c
    };
    assert!(matches!(
        poses_from_cones(&part, &[c, nan], &Tolerance::exact()),
        Err(InscriptionError::NonFinite { .. })
    ));
    assert!(poses_from_cones(
        &part,
        &[
            c,
            Cone {
                apex: pt(0.0, -4.0),
                ..c
            }
        ],
        &Tolerance::angular(-1.0)
    )
    .is_err());
    let h = HalfPlane::through(pt(0.0, 0.0), Vector::new(1.0, 0.0), 0).unwrap();
    assert!(matches!(
        embed_in_half_planes(&part, &[h, h, h]),
        Err(InscriptionError::DegenerateLines(_))
    ));
    let h2 = HalfPlane::through(pt(0.0, 0.0), Vector::new(0.0, 1.0), 1).unwrap();
    let h3 = HalfPlane::through(pt(0.0, 0.0), Vector::new(-1.0, -1.0), 2).unwrap();
    assert!(matches!(
        embed_in_half_planes(&part, &[h, h2, h3]),
        Err(InscriptionError::DegenerateLines("concurrent"))
    ));
    assert!(HalfPlane::through(pt(0.0, 0.0), Vector::new(0.0, 0.0), 0).is_err());
}
