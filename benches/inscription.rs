//! Benchmarks of sensing by inscription (Jia & Erdmann 1994, §2): two-cone solves for a 10-gon
//! and a 1000-gon, and Table 2's 10,000-test row ("10 sq.", two cones, site ratio 2).

use criterion::{criterion_group, criterion_main, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use tabletop::geometry::{ConvexPolygon, Pose};
use tabletop::sensing::inscription::instances::{cone_of, DataSource};
use tabletop::sensing::inscription::{poses_from_cones_prepared, Cone, PreparedPart, Tolerance};

fn two_cones_for(part: &ConvexPolygon, rng: &mut ChaCha8Rng) -> [Cone; 2] {
    let src = DataSource::Circle10;
    let a = cone_of(part, &Pose::identity(), &src.site(rng, 2.0)).unwrap();
    let b = cone_of(part, &Pose::identity(), &src.site(rng, 2.0)).unwrap();
    [a, b]
}

fn ellipse_gon(rng: &mut ChaCha8Rng, n: usize) -> ConvexPolygon {
    use rand::Rng;
    let mut a: Vec<f64> = (0..n)
        .map(|_| rng.random::<f64>() * std::f64::consts::TAU)
        .collect();
    a.sort_by(f64::total_cmp);
    let pts: Vec<_> = a
        .iter()
        .map(|t| tabletop::geometry::pt(t.cos(), 0.6 * t.sin()))
        .collect();
    ConvexPolygon::new(pts).unwrap()
}

fn two_cone_solve(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for n in [10usize, 1000] {
        // Vertices at sorted random angles on an ellipse of axes 1 and 0.6 (a 1000-gon from
        // the paper's generators is never that large: hulls of 1000 points have ~20-40).
        let part = ellipse_gon(&mut rng, n);
        let cones = two_cones_for(&part, &mut rng);
        let prepared = PreparedPart::new(&part);
        c.bench_function(&format!("two-cone solve, {n}-gon (prepared part)"), |b| {
            b.iter(|| {
                poses_from_cones_prepared(
                    black_box(&prepared),
                    black_box(&cones),
                    &Tolerance::exact(),
                )
                .unwrap()
            })
        });
        c.bench_function(
            &format!("two-cone solve, {n}-gon (including preparation)"),
            |b| {
                b.iter(|| {
                    tabletop::sensing::inscription::poses_from_cones(
                        black_box(&part),
                        black_box(&cones),
                        &Tolerance::exact(),
                    )
                    .unwrap()
                })
            },
        );
    }
}

fn table2_row(c: &mut Criterion) {
    let mut g = c.benchmark_group("table 2");
    g.sample_size(10);
    g.bench_function("10 sq., 10,000 tests (generate, view, solve)", |b| {
        b.iter(|| {
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            let src = DataSource::Square10;
            let mut total = 0;
            for _ in 0..10_000 {
                let part = src.polygon(&mut rng);
                let prepared = PreparedPart::new(&part);
                let a = cone_of(&part, &Pose::identity(), &src.site(&mut rng, 2.0)).unwrap();
                let b = cone_of(&part, &Pose::identity(), &src.site(&mut rng, 2.0)).unwrap();
                total += poses_from_cones_prepared(&prepared, &[a, b], &Tolerance::exact())
                    .unwrap()
                    .len();
            }
            total
        })
    });
    g.finish();
}

criterion_group!(benches, two_cone_solve, table2_row);
criterion_main!(benches);
