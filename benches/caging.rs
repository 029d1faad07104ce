//! Benchmarks of the coverage diameter (Vongmasa & Sudsang report 3 s for n = 1000 on a
//! 1.5 GHz machine) and of cage formation and the per-step cage check. Peak heap use of one
//! coverage computation is measured with a counting global allocator and printed first.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use tabletop::caging::{
    cage_status, coverage_diameter, coverage_diameter_reference, form_cage, Formulation,
};
use tabletop::geometry::{random, Polygon, Pose};

struct Counting;

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = CURRENT.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// Peak heap bytes allocated while `f` runs, above what was live before.
fn peak_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = CURRENT.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let out = f();
    (out, PEAK.load(Ordering::Relaxed) - base)
}

/// Two families: points on a circle (convex, the worst case: nearly every pair of boundary points
/// is closer than the width, so the search settles nearly all 2n² states) and star polygons.
fn parts(n: usize) -> Vec<(&'static str, Polygon)> {
    let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
    vec![
        (
            "circle",
            random::circular_march(&mut rng, n, 100.0).polygon().clone(),
        ),
        ("star", random::star_polygon(&mut rng, n, 50.0, 100.0)),
    ]
}

fn report_memory() {
    for n in [100usize, 1000, 5000] {
        for (name, p) in parts(n) {
            let t = Instant::now();
            let (cov, peak) = peak_during(|| coverage_diameter(&p).unwrap());
            eprintln!(
                "coverage_diameter {name} n={n}: phi_cov={:.4} settled={} of {} states, \
                 peak heap {:.1} MB, one run {:.1} ms",
                cov.phi_cov,
                cov.settled,
                2 * n * n,
                peak as f64 / 1e6,
                t.elapsed().as_secs_f64() * 1e3
            );
        }
    }
    let (_, p) = parts(100).remove(0);
    let t = Instant::now();
    let (_, peak) = peak_during(|| coverage_diameter_reference(&p, Formulation::Complete).unwrap());
    eprintln!(
        "coverage_diameter_reference (petgraph) circle n=100: peak heap {:.1} MB, one run {:.1} ms",
        peak as f64 / 1e6,
        t.elapsed().as_secs_f64() * 1e3
    );
}

fn bench_coverage(c: &mut Criterion) {
    report_memory();
    let mut g = c.benchmark_group("coverage_diameter");
    g.sample_size(10);
    for n in [100usize, 1000, 5000] {
        for (name, p) in parts(n) {
            g.bench_with_input(BenchmarkId::new(name, n), &p, |b, p| {
                b.iter(|| coverage_diameter(p).unwrap().phi_cov)
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("coverage_diameter_reference");
    g.sample_size(10);
    for n in [30usize, 100] {
        let (_, p) = parts(n).remove(0);
        g.bench_with_input(BenchmarkId::new("circle", n), &p, |b, p| {
            b.iter(|| {
                coverage_diameter_reference(p, Formulation::Complete)
                    .unwrap()
                    .phi_cov
            })
        });
    }
    g.finish();
}

fn bench_cage(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let part = random::star_polygon(&mut rng, 12, 30.0, 60.0);
    let phi = coverage_diameter(&part).unwrap().phi_cov;
    let pose = Pose::new(200.0, 100.0, 0.4);
    c.bench_function("form_cage star12 r=10", |b| {
        b.iter(|| {
            form_cage(&part, pose, 10.0, 0.2 * phi)
                .unwrap()
                .centres
                .len()
        })
    });
    let cage = form_cage(&part, pose, 10.0, 0.2 * phi).unwrap();
    let world = part.transformed(&pose);
    let com = world.centroid();
    c.bench_function("cage_status star12", |b| {
        b.iter(|| cage_status(&world, com, &cage.centres, 10.0, phi).margin)
    });
}

criterion_group!(benches, bench_coverage, bench_cage);
criterion_main!(benches);
