//! Benchmarks of the Rapier world: simulated steps per second for one part among 10 disc robots
//! (target ≥ 20 000), with and without the deforming-cage controller, and simulated seconds per
//! wall-clock second for one part settling in the fence corner of `worlds/corner.toml` under a
//! push at a 1/240 s step (target ≥ 1000× real time), and the same for a part shaken in the
//! corner by the drop protocol's vibrating tray. Each bench prints the rate it implies.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::path::Path;
use std::time::{Duration, Instant};
use tabletop::geometry::{Point, Pose, Vector};
use tabletop::scenario::{load_world, World};
use tabletop::sim::{CageController, ControllerParams, SimWorld};

const DT: f64 = 1.0 / 240.0;

fn parts() -> World {
    load_world(Path::new("worlds/parts.toml")).expect("worlds/parts.toml loads")
}

/// The rectangle with 10 robots of radius 6 on a circle around it, the ring moving at 40 mm/s
/// and the rear robots pushing the part.
fn ten_robots() -> SimWorld {
    let pw = parts();
    let def = pw
        .part("rectangle")
        .expect("catalogue has a rectangle")
        .clone();
    let mut sim = SimWorld::new(&pw.single_part(&def), DT).unwrap();
    let part = sim
        .add_part("rectangle", &def, Pose::new(-30.0, -15.0, 0.0))
        .unwrap();
    for i in 0..10 {
        let a = i as f64 * std::f64::consts::TAU / 10.0;
        let c = Point::new(41.0 * a.cos(), 41.0 * a.sin());
        let k = sim.add_robot(c, 6.0, 0.0);
        sim.set_robot_velocity(k, Vector::new(40.0, 0.0));
    }
    // Bring the rear robots into contact so the bench measures pushing, not free flight.
    for _ in 0..240 {
        sim.step().unwrap();
    }
    let _ = part;
    sim
}

fn report(label: &str, per_iter: Duration, steps: f64) {
    let s = per_iter.as_secs_f64();
    println!(
        "{label}: {:.0} steps/s, {:.0}× real time at dt = 1/240 s",
        steps / s,
        steps * DT / s
    );
}

fn measure(f: &mut dyn FnMut(), steps: f64) -> Duration {
    let n = 2000.0 / steps;
    let t = Instant::now();
    for _ in 0..n.ceil() as usize {
        f();
    }
    t.elapsed() / n.ceil() as u32
}

fn bench_ten_robots(c: &mut Criterion) {
    let mut sim = ten_robots();
    let d = measure(&mut || sim.step().unwrap(), 1.0);
    report("step, 10 robots + 1 part", d, 1.0);
    c.bench_function("sim/step_10_robots_1_part", |b| {
        b.iter(|| sim.step().unwrap())
    });

    let pw = parts();
    let def = pw.part("rectangle").unwrap().clone();
    let mut sim = SimWorld::new(&pw.single_part(&def), DT).unwrap();
    let part = sim
        .add_part("rectangle", &def, Pose::new(0.0, 0.0, 0.0))
        .unwrap();
    let params = ControllerParams {
        clearance: Some(8.0),
        ..ControllerParams::default()
    };
    let mut ctrl = CageController::form(&mut sim, part, 6.0, 6.0, 0.0, 1, params).unwrap();
    let far: Vec<Point> = (0..=400)
        .map(|i| Point::new(30.0 + i as f64 * 100.0, 15.0))
        .collect();
    ctrl.start_transport(far, 40.0, 0.99 * ctrl.phi_cov())
        .unwrap();
    println!("controller ring: {} robots", ctrl.robot_indices().len());
    let d = measure(
        &mut || {
            ctrl.control(&mut sim);
            sim.step().unwrap();
        },
        1.0,
    );
    report("control + step, cage transport", d, 1.0);
    c.bench_function("sim/control_and_step_cage_transport", |b| {
        b.iter(|| {
            ctrl.control(&mut sim);
            sim.step().unwrap()
        })
    });
}

/// One simulated second (240 steps) of a part pushed into the corner from 100 mm away: it
/// arrives after 0.3 s, stops, and the world is put to rest at about 0.65 s (`SimWorld`'s rest
/// detection). `…_every_step` is the same second with rest detection off.
fn bench_corner(c: &mut Criterion) {
    let world = load_world(Path::new("worlds/corner.toml")).expect("worlds/corner.toml loads");
    let def = world
        .part("l_bracket")
        .expect("catalogue has l_bracket")
        .clone();
    let make = || {
        let mut sim = SimWorld::new(&world, DT).unwrap();
        let p = sim
            .add_part("p", &def, Pose::new(100.0, 80.0, 0.3))
            .unwrap();
        let a = 2.0 * world.table.friction * world.gravity;
        let b = std::f64::consts::FRAC_PI_4;
        sim.set_push(p, Some(Vector::new(-a * b.cos(), -a * b.sin())));
        sim
    };
    let mut sim = make();
    let d = measure(
        &mut || {
            for _ in 0..240 {
                sim.step().unwrap();
            }
        },
        240.0,
    );
    report("corner, kept on after its first second (at rest)", d, 240.0);
    c.bench_function("sim/corner_settle_1s_simulated", |b| {
        b.iter_batched(
            make,
            |mut sim| {
                for _ in 0..240 {
                    sim.step().unwrap();
                }
                sim
            },
            BatchSize::LargeInput,
        )
    });
    c.bench_function("sim/corner_settle_1s_simulated_every_step", |b| {
        b.iter_batched(
            || {
                let mut sim = make();
                sim.set_rest_detection(false);
                sim
            },
            |mut sim| {
                for _ in 0..240 {
                    sim.step().unwrap();
                }
                sim
            },
            BatchSize::LargeInput,
        )
    });
}

/// One simulated second (240 steps) of the drop protocol's vibrating tray with the part already
/// in the corner: `feeding_corner::tray_push` from 5 s into the vibration (shake 1.8 × tilt).
fn bench_corner_vibrated(c: &mut Criterion) {
    use rand::SeedableRng;
    use tabletop::experiments::feeding_corner::{tray_push, VIBRATE_S};
    use tabletop::sim::Vibration;
    let world = load_world(Path::new("worlds/corner.toml")).expect("worlds/corner.toml loads");
    let def = world
        .part("l_bracket")
        .expect("catalogue has l_bracket")
        .clone();
    let down = Vector::new(-1.0, -1.0).normalize();
    let shake = Vibration::new(down * 4000.0, (VIBRATE_S / DT).round() as usize);
    let start = (5.0 / DT) as usize;
    let make = || {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut sim = SimWorld::new(&world, DT).unwrap();
        sim.add_part("p", &def, Pose::new(40.0, 40.0, 0.3)).unwrap();
        for k in 0..start {
            sim.set_push(0, tray_push(&shake, k, DT, &mut rng));
            sim.step().unwrap();
        }
        (sim, rng)
    };
    let run = |(mut sim, mut rng): (SimWorld, rand_chacha::ChaCha8Rng)| {
        for k in start..start + 240 {
            sim.set_push(0, tray_push(&shake, k, DT, &mut rng));
            sim.step().unwrap();
        }
        (sim, rng)
    };
    let mut state = Some(make());
    let d = measure(
        &mut || {
            let s = state.take().unwrap_or_else(make);
            state = Some(run(s));
        },
        240.0,
    );
    report("corner, vibrated tray (1 s simulated)", d, 240.0);
    c.bench_function("sim/corner_vibrated_1s_simulated", |b| {
        b.iter_batched(make, run, BatchSize::LargeInput)
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    targets = bench_ten_robots, bench_corner, bench_corner_vibrated
}
criterion_main!(benches);
