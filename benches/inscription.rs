//! Benchmarks of sensing by inscription (Jia & Erdmann 1994, §2): two-cone solves for a 10-gon
//! and a 1000-gon, and Table 2's 10,000-test row ("10 sq.", two cones, site ratio 2).
//!
//! The solves are measured twice: in wall-clock time (criterion's default) and in the thread's
//! CPU time ([`ThreadCpu`]). On a shared machine the wall clock also counts the time the
//! scheduler gives to other processes (a sample of many iterations spans several time slices),
//! so under load it overstates the cost by the inverse of the CPU share the benchmark gets; the
//! thread CPU clock counts only the time the solve runs.

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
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

/// The calling thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), in nanoseconds.
struct ThreadCpu;

fn thread_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the clock id is a constant the kernel knows.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

impl Measurement for ThreadCpu {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns() - start
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

/// Nanoseconds shown as ns, µs, ms or s (CPU time).
struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (div, unit) = if typical < 1e3 {
            (1.0, "ns (cpu)")
        } else if typical < 1e6 {
            (1e3, "µs (cpu)")
        } else if typical < 1e9 {
            (1e6, "ms (cpu)")
        } else {
            (1e9, "s (cpu)")
        };
        for v in values.iter_mut() {
            *v /= div;
        }
        unit
    }
    fn scale_throughputs(&self, _typical: f64, t: &Throughput, values: &mut [f64]) -> &'static str {
        let per = match t {
            Throughput::Elements(n)
            | Throughput::Bytes(n)
            | Throughput::BytesDecimal(n)
            | Throughput::Bits(n) => *n,
        } as f64;
        for v in values.iter_mut() {
            *v = per * 1e9 / *v;
        }
        "elem/s (cpu)"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn two_cone_solve_cpu(c: &mut Criterion<ThreadCpu>) {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for n in [10usize, 1000] {
        // The same parts and cones as `two_cone_solve` (same seed, same draws).
        let part = ellipse_gon(&mut rng, n);
        let cones = two_cones_for(&part, &mut rng);
        let prepared = PreparedPart::new(&part);
        c.bench_function(
            &format!("two-cone solve, {n}-gon (prepared part, thread CPU time)"),
            |b| {
                b.iter(|| {
                    poses_from_cones_prepared(
                        black_box(&prepared),
                        black_box(&cones),
                        &Tolerance::exact(),
                    )
                    .unwrap()
                })
            },
        );
    }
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
criterion_group! {
    name = cpu;
    config = Criterion::default().with_measurement(ThreadCpu);
    targets = two_cone_solve_cpu
}
criterion_main!(benches, cpu);
