//! Benchmarks of sensing by point sampling: the whole pipeline (subdivision, containing sets,
//! greedy region basis, sample points) on the scenes of Jia & Erdmann 1994, Tables 4 and 5, and
//! its growth to 1000 polygons.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use tabletop::geometry::{arrangement::Arrangement, Polygon};
use tabletop::sensing::sampling::scenes::{
    diameter, scaled_to_perimeter, uniform_pose_in_square, LineArrangement,
};
use tabletop::sensing::sampling::{plan_sampling, GreedyMethod, SamplingOptions};

fn polygon(rng: &mut ChaCha8Rng, lines: &LineArrangement, perimeter: f64) -> Polygon {
    let k = rng.random_range(3..=7);
    scaled_to_perimeter(&lines.random_polygon(rng, k), perimeter)
}

/// `n` distinct polygons with perimeters in `[lo, hi]` in a square of side `side`.
fn distinct(seed: u64, n: usize, side: f64, lo: f64, hi: f64) -> Vec<Polygon> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let lines = LineArrangement::random(&mut rng, 100);
    (0..n)
        .map(|_| loop {
            let per = rng.random_range(lo..=hi);
            let p = polygon(&mut rng, &lines, per);
            if diameter(&p) < side {
                if let Some(pose) = uniform_pose_in_square(&mut rng, &p, side) {
                    break p.transformed(&pose);
                }
            }
        })
        .collect()
}

/// `n` poses of one fat polygon of perimeter 625 in a square of side `side`.
fn poses(seed: u64, n: usize, side: f64) -> Vec<Polygon> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let lines = LineArrangement::random(&mut rng, 100);
    let p = loop {
        let p = polygon(&mut rng, &lines, 625.0);
        if diameter(&p) < 225.0 {
            break p;
        }
    };
    (0..n)
        .map(|_| p.transformed(&uniform_pose_in_square(&mut rng, &p, side).unwrap()))
        .collect()
}

fn opts(method: GreedyMethod) -> SamplingOptions {
    SamplingOptions {
        clearance: 0.5,
        method,
        exact_budget: None,
    }
}

fn pipeline(c: &mut Criterion) {
    let sparse = distinct(1, 100, 1000.0, 250.0, 750.0);
    let dense = poses(2, 40, 250.0);
    for (name, scene) in [
        ("table4a_100_sparse", &sparse),
        ("table5d_40_dense_poses", &dense),
    ] {
        let r = plan_sampling(scene, &opts(GreedyMethod::Auto)).unwrap();
        eprintln!(
            "{name}: {} regions, {} points",
            r.regions,
            r.plan.points.len()
        );
        let mut g = c.benchmark_group(name);
        g.sample_size(30);
        g.bench_function("arrangement", |b| {
            b.iter(|| Arrangement::new(black_box(scene)).unwrap())
        });
        for (label, m) in [
            ("pipeline_partition", GreedyMethod::Partition),
            ("pipeline_bucket", GreedyMethod::Bucket),
        ] {
            g.bench_function(label, |b| {
                b.iter(|| plan_sampling(black_box(scene), &opts(m)).unwrap())
            });
        }
        g.finish();
    }
}

fn growth(c: &mut Criterion) {
    let mut g = c.benchmark_group("growth_sparse_constant_density");
    g.sample_size(10);
    for n in [100usize, 200, 500, 1000] {
        // The square grows with √n so the density stays that of Table 4 at n = 100.
        let side = 1000.0 * (n as f64 / 100.0).sqrt();
        let scene = distinct(3, n, side, 250.0, 750.0);
        let r = plan_sampling(&scene, &opts(GreedyMethod::Auto)).unwrap();
        eprintln!(
            "growth n = {n}: {} regions, {} points",
            r.regions,
            r.plan.points.len()
        );
        g.bench_with_input(BenchmarkId::from_parameter(n), &scene, |b, s| {
            b.iter(|| plan_sampling(black_box(s), &opts(GreedyMethod::Auto)).unwrap())
        });
    }
    g.finish();
    let mut g = c.benchmark_group("growth_fixed_square");
    g.sample_size(10);
    for n in [100usize, 200, 400, 700, 1000] {
        // Table 4's square and perimeters with more polygons: density grows with n.
        let scene = distinct(4, n, 1000.0, 250.0, 750.0);
        let r = plan_sampling(&scene, &opts(GreedyMethod::Auto)).unwrap();
        eprintln!(
            "fixed square n = {n}: {} regions, {} points",
            r.regions,
            r.plan.points.len()
        );
        g.bench_with_input(BenchmarkId::from_parameter(n), &scene, |b, s| {
            b.iter(|| plan_sampling(black_box(s), &opts(GreedyMethod::Auto)).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, pipeline, growth);
criterion_main!(benches);
