//! Algorithm 1 (Adler et al.) on a regular 10-gon and a regular 1000-gon (target: O(n), under
//! 2 ms for 1000 vertices), with and without the a-posteriori check against every reading.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tabletop::geometry::{Point, Polygon};
use tabletop::sensing::probing::{reconstruct, Disk, PolygonOracle, ProbeOptions};

fn regular(n: usize) -> Polygon {
    let pts = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * (i as f64 + 0.3) / n as f64;
            Point::new(a.cos(), a.sin())
        })
        .collect();
    Polygon::new(pts).expect("regular polygon")
}

fn bench(c: &mut Criterion) {
    for n in [10usize, 1000] {
        let poly = regular(n);
        let disk = Disk::new(Point::new(0.05, -0.02), 1.6).expect("disk");
        for verify in [false, true] {
            let opts = ProbeOptions {
                verify,
                ..Default::default()
            };
            let name = format!(
                "reconstruct {n}-gon{}",
                if verify { " + verify" } else { "" }
            );
            c.bench_function(&name, |b| {
                b.iter(|| {
                    let mut o = PolygonOracle::new(poly.clone());
                    black_box(reconstruct(&mut o, disk, &opts).map(|r| r.count()).ok())
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
