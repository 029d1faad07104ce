//! Analytic stable poses: the corner (Jia & Erdmann 1994, §3.1) and the single fence (Goldberg
//! 1993) for 1000-vertex parts; target under 1 ms for the corner.

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, TAU};
use std::hint::black_box;
use tabletop::feeding::{
    corner_stable_poses, fence_stable_poses, plan_fence_feeder, FeederConfig, PushHull,
};
use tabletop::geometry::{random, ConvexPolygon, Point, Polygon};

/// A convex 1000-gon: sorted random angles on an ellipse.
fn convex_1000(rng: &mut ChaCha8Rng) -> Polygon {
    let mut a: Vec<f64> = (0..1000).map(|_| rng.random::<f64>() * TAU).collect();
    a.sort_by(f64::total_cmp);
    let pts: Vec<Point> = a
        .iter()
        .map(|t| Point::new(2.0 * t.cos(), t.sin()))
        .collect();
    ConvexPolygon::new(pts).expect("convex").polygon().clone()
}

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let convex = convex_1000(&mut rng);
    let star = random::star_polygon(&mut rng, 1000, 0.5, 1.0);
    eprintln!(
        "convex part: {} vertices, {} corner poses; star part: {} vertices, {} corner poses",
        convex.len(),
        corner_stable_poses(&convex, FRAC_PI_4).unwrap().poses.len(),
        star.len(),
        corner_stable_poses(&star, FRAC_PI_4).unwrap().poses.len()
    );
    c.bench_function("corner_stable_poses convex 1000", |b| {
        b.iter(|| corner_stable_poses(black_box(&convex), FRAC_PI_4).unwrap())
    });
    c.bench_function("push_hull convex 1000", |b| {
        b.iter(|| PushHull::new(black_box(&convex)))
    });
    c.bench_function("is_convex 1000", |b| {
        b.iter(|| black_box(&convex).is_convex())
    });
    c.bench_function("corner_stable_poses star 1000", |b| {
        b.iter(|| corner_stable_poses(black_box(&star), FRAC_PI_4).unwrap())
    });
    c.bench_function("fence_stable_poses convex 1000", |b| {
        b.iter(|| fence_stable_poses(black_box(&convex), FRAC_PI_2).unwrap())
    });
    let part = random::hull_of_points_in_square(&mut rng, 8, 2.0)
        .polygon()
        .clone();
    c.bench_function("plan_fence_feeder random 8-point hull", |b| {
        b.iter(|| plan_fence_feeder(black_box(&part), &FeederConfig::default()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
