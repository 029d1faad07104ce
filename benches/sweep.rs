//! A sweep on one thread and on two: `feeding-corner` (Rapier drops of every catalogue part into
//! the fence corner, 4 drops a part, 44 in all, about 1.3 s of CPU) through the shared trial loop
//! on rayon pools of 1 and 2 threads. Target: two threads at least 1.7× faster. The bench prints
//! the ratio of the means.

use criterion::{criterion_group, criterion_main, Criterion};
use std::time::{Duration, Instant};
use tabletop::experiments::{self, parallel, ExperimentParams};

const TRIALS: usize = 4;

fn sweep(threads: usize) -> serde_json::Value {
    let spec = experiments::find("feeding-corner").expect("feeding-corner is registered");
    let params = ExperimentParams {
        trials: Some(TRIALS),
        seed: 1,
        site_ratio: None,
        parts_file: None,
        exact_budget: None,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a pool starts");
    let res = pool
        .install(|| parallel::run_full(&spec, &params))
        .expect("the sweep runs");
    serde_json::Value::Array(res.rows)
}

fn bench(c: &mut Criterion) {
    // The rows do not depend on the thread count.
    assert_eq!(sweep(1), sweep(2));
    // Total time and iterations of each, warm-up included.
    let mut total = [(Duration::ZERO, 0u64); 2];
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for (slot, threads) in [1usize, 2].into_iter().enumerate() {
        g.bench_function(
            format!("feeding-corner {TRIALS} drops a part, {threads} thread(s)"),
            |b| {
                b.iter_custom(|iters| {
                    let t = Instant::now();
                    for _ in 0..iters {
                        std::hint::black_box(sweep(threads));
                    }
                    let e = t.elapsed();
                    total[slot].0 += e;
                    total[slot].1 += iters;
                    e
                })
            },
        );
    }
    g.finish();
    let mean: Vec<f64> = total
        .iter()
        .map(|(d, n)| d.as_secs_f64() / (*n).max(1) as f64)
        .collect();
    println!(
        "sweep: 1 thread {:.3} s, 2 threads {:.3} s: {:.2}× faster on two (target ≥ 1.7×)",
        mean[0],
        mean[1],
        mean[0] / mean[1]
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
