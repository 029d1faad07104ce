//! Algorithm 1 (Adler et al.) on regular 10-, 500- and 1000-gons (target: O(n), under
//! 2 ms for 1000 vertices).
//!
//! Three figures per polygon: the run against the exact polygon oracle (whose every reading
//! costs O(n), so the whole run is O(n²) whatever the algorithm does), the same with the
//! a-posteriori check against every reading (also O(n) per probe), and the algorithm alone:
//! the run replayed against its own recorded readings, O(1) per reading.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tabletop::geometry::{Point, Polygon};
use tabletop::sensing::probing::{
    reconstruct, Disk, PolygonOracle, ProbeOptions, RecordingOracle, ReplayOracle,
};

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
    for n in [10usize, 500, 1000] {
        let poly = regular(n);
        let disk = Disk::new(Point::new(0.05, -0.02), 1.6).expect("disk");
        let quiet = ProbeOptions {
            verify: false,
            max_probes: 10 * n + 100,
            ..Default::default()
        };
        let checked = ProbeOptions {
            verify: true,
            ..quiet
        };
        let mut rec = RecordingOracle::new(PolygonOracle::new(poly.clone()));
        let outcome = reconstruct(&mut rec, disk, &quiet);
        eprintln!(
            "{n}-gon: {} probes, {}",
            rec.count(),
            match &outcome {
                Ok(r) => format!("{} vertices (bound {})", r.vertices.len(), r.bound),
                Err(e) => format!("failed: {e}"),
            }
        );
        let records = rec.records;
        // The replay must be the same run, or "algorithm alone" would time an early stop.
        let replayed = reconstruct(&mut ReplayOracle::new(&records), disk, &quiet);
        assert_eq!(
            replayed.as_ref().map(|r| r.count()).ok(),
            outcome.as_ref().map(|r| r.count()).ok(),
            "the replay of the {n}-gon diverged: {replayed:?}"
        );
        c.bench_function(&format!("reconstruct {n}-gon, polygon oracle"), |b| {
            b.iter(|| {
                let mut o = PolygonOracle::new(poly.clone());
                black_box(reconstruct(&mut o, disk, &quiet).map(|r| r.count()).ok())
            })
        });
        c.bench_function(
            &format!("reconstruct {n}-gon, polygon oracle + verify"),
            |b| {
                b.iter(|| {
                    let mut o = PolygonOracle::new(poly.clone());
                    black_box(reconstruct(&mut o, disk, &checked).map(|r| r.count()).ok())
                })
            },
        );
        c.bench_function(&format!("reconstruct {n}-gon, algorithm alone"), |b| {
            b.iter(|| {
                let mut o = ReplayOracle::new(&records);
                black_box(reconstruct(&mut o, disk, &quiet).map(|r| r.count()).ok())
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
