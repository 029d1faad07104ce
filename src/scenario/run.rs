//! The timeline runner: builds the Rapier world, runs the actions in order, checks the
//! expectations, and writes one MCAP log.

use super::actions::{CageCheck, CageRun, DisturbRun};
use super::draw::{body_entity, colours, static_entities};
use super::{Action, Expectation, PoseSpec, Scenario};
use crate::geometry::{point_segment_distance, Point, Pose};
use crate::log::{self, Level, LogError, LogWriter};
use crate::sim::{SimError, SimFault, SimWorld};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Folder for `<scenario>.mcap` (default `logs`).
    pub log_dir: PathBuf,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            log_dir: PathBuf::from("logs"),
        }
    }
}

/// What a run found.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// Scenario name.
    pub name: String,
    /// Every expectation held and no fault occurred.
    pub passed: bool,
    /// The finished log.
    pub log: PathBuf,
    /// Each expectation's outcome, in file order (then implicit ones: settling, faults).
    pub expectations: Vec<log::Expectation>,
    /// The fault that stopped the run, if any.
    pub fault: Option<String>,
    /// Whether the run was interrupted (SIGINT).
    pub interrupted: bool,
    /// Simulated time at the end (s).
    pub sim_time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Final pose of every part, by instance name.
    pub final_poses: Vec<(String, Pose)>,
    /// Each part's centre-of-mass path, sampled when poses were logged.
    pub trajectories: Vec<(String, Vec<Point>)>,
    /// Each cage formed during the run: its part and robots at every logged step.
    pub cages: Vec<super::CageTrace>,
}

/// Why a run could not start or its log could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario is inconsistent with its world (an overlapping placement, a bad timestep);
    /// nothing was written.
    #[error("{path}:{line}: {message}")]
    Input {
        /// The scenario file.
        path: PathBuf,
        /// Line of the offending entry (0 if none).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Writing the log failed.
    #[error(transparent)]
    Log(#[from] LogError),
}

pub(super) struct Runner<'a> {
    pub(super) sc: &'a Scenario,
    pub(super) sim: SimWorld,
    pub(super) log: LogWriter,
    pub(super) settled: Vec<Option<bool>>,
    pub(super) implicit: Vec<log::Expectation>,
    pub(super) interrupt: Option<&'a AtomicBool>,
    pub(super) max_steps: u64,
    pub(super) paths: Vec<Vec<Point>>,
    pub(super) rng: ChaCha8Rng,
    pub(super) cages: Vec<CageRun>,
    pub(super) disturbances: Vec<DisturbRun>,
    /// Results of expectations evaluated at a checkpoint, by expectation index.
    pub(super) staged: Vec<Option<log::Expectation>>,
}

pub(super) enum Stop {
    Fault(String),
    Interrupted,
    Log(LogError),
}

impl From<LogError> for Stop {
    fn from(e: LogError) -> Self {
        Stop::Log(e)
    }
}

/// Places the scenario's parts in a fresh world: the checks that must pass before any log is
/// written.
pub fn build_world(sc: &Scenario) -> Result<SimWorld, RunError> {
    let input = |line: usize, message: String| RunError::Input {
        path: sc.path.clone(),
        line,
        message,
    };
    let mut sim = SimWorld::new(&sc.world, sc.timestep).map_err(|e| input(0, e.to_string()))?;
    let mut rng = ChaCha8Rng::seed_from_u64(sc.seed);
    for (i, p) in sc.placements.iter().enumerate() {
        let def = sc.world.part(&p.part).expect("validated on load");
        match &p.pose {
            PoseSpec::Fixed(pose) => {
                sim.add_part(&p.name, def, *pose)
                    .map_err(|e| input(p.line, format!("key `place[{i}]`: {e}")))?;
            }
            PoseSpec::Random { x, y, theta } => {
                let mut last = None;
                for _ in 0..1000 {
                    let pose = Pose::new(
                        draw(&mut rng, *x),
                        draw(&mut rng, *y),
                        draw(&mut rng, *theta),
                    );
                    match sim.add_part(&p.name, def, pose) {
                        Ok(_) => {
                            last = None;
                            break;
                        }
                        Err(e @ (SimError::Overlap { .. } | SimError::OffTable { .. })) => {
                            last = Some(e)
                        }
                        Err(e) => return Err(input(p.line, format!("key `place[{i}]`: {e}"))),
                    }
                }
                if let Some(e) = last {
                    return Err(input(
                        p.line,
                        format!(
                            "place `{}`: no random pose in 1000 draws avoids overlap (last: {e})",
                            p.name
                        ),
                    ));
                }
            }
        }
    }
    Ok(sim)
}

fn draw(rng: &mut ChaCha8Rng, (a, b): (f64, f64)) -> f64 {
    if a == b {
        a
    } else {
        rng.random_range(a..b)
    }
}

/// Runs a scenario and writes `<log_dir>/<name>.mcap`. `interrupt`, when set during the run,
/// stops it and still finishes the log.
pub fn run_scenario(
    sc: &Scenario,
    opts: &RunOptions,
    interrupt: Option<&AtomicBool>,
) -> Result<RunReport, RunError> {
    let sim = build_world(sc)?;
    let path = opts.log_dir.join(format!("{}.mcap", sc.name));
    let log = LogWriter::create(&path)?;
    let n = sim.parts.len();
    let mut r = Runner {
        sc,
        sim,
        log,
        settled: vec![None; n],
        implicit: Vec::new(),
        interrupt,
        max_steps: (sc.duration / sc.timestep).ceil() as u64,
        paths: vec![Vec::new(); n],
        rng: ChaCha8Rng::seed_from_u64(sc.seed ^ 0x5e45_0c0e),
        cages: Vec::new(),
        disturbances: Vec::new(),
        staged: vec![None; sc.expectations.len()],
    };
    let outcome = r.run();
    let (fault, interrupted) = match outcome {
        Ok(()) => (None, false),
        Err(Stop::Fault(f)) => (Some(f), false),
        Err(Stop::Interrupted) => (Some("interrupted (SIGINT)".to_string()), true),
        Err(Stop::Log(e)) => return Err(e.into()),
    };
    let t = r.sim.time();
    if let Some(f) = &fault {
        r.log.event(t, Level::Error, "fault", f)?;
        r.implicit.push(log::Expectation {
            what: "the run completes without a fault".into(),
            passed: false,
            detail: f.clone(),
        });
    }
    // Expectations a checkpoint already evaluated (and logged) keep that result; a checkpoint
    // the run never reached (a fault stopped it) leaves a failure that says so.
    let mut results = Vec::with_capacity(sc.expectations.len() + r.implicit.len());
    for (k, e) in sc.expectations.iter().enumerate() {
        match (r.staged[k].take(), &sc.expect_at[k]) {
            (Some(done), _) => results.push(done),
            (None, Some(at)) => {
                let mut x = r.evaluate(e);
                x.what = format!("at `{at}`: {}", x.what);
                x.passed = false;
                x.detail = format!("the run did not reach checkpoint `{at}`");
                r.log.expectation(t, &x)?;
                results.push(x);
            }
            (None, None) => {
                let x = r.evaluate(e);
                r.log.expectation(t, &x)?;
                results.push(x);
            }
        }
    }
    for e in &r.implicit {
        r.log.expectation(t, e)?;
    }
    results.append(&mut r.implicit);
    let passed = fault.is_none() && results.iter().all(|e| e.passed);
    r.log.event(
        t,
        if passed { Level::Info } else { Level::Error },
        "end",
        &format!(
            "{}: {} of {} expectations held",
            if passed { "passed" } else { "failed" },
            results.iter().filter(|e| e.passed).count(),
            results.len()
        ),
    )?;
    let final_poses = (0..n)
        .map(|i| (r.sim.parts[i].name.clone(), r.sim.part_pose(i)))
        .collect();
    let steps = r.sim.steps();
    let trajectories = (0..n)
        .map(|i| (r.sim.parts[i].name.clone(), std::mem::take(&mut r.paths[i])))
        .collect();
    let cages = r.take_cage_traces();
    let log = r.log.finish()?;
    Ok(RunReport {
        name: sc.name.clone(),
        passed,
        log,
        expectations: results,
        fault,
        interrupted,
        sim_time: t,
        steps,
        final_poses,
        trajectories,
        cages,
    })
}

impl Runner<'_> {
    fn run(&mut self) -> Result<(), Stop> {
        let mut scene = static_entities(&self.sc.world);
        for p in &self.sim.parts {
            scene.push(body_entity(&p.name, &p.polygon, colours::PART));
        }
        for (name, poly) in self.sim.pusher_polygons() {
            let pose = self.sim.pusher_pose(&name).unwrap_or_default();
            scene.push(body_entity(
                &name,
                &poly.transformed(&pose.inverse()),
                colours::PUSHER,
            ));
        }
        self.log.scene(0.0, &scene)?;
        self.log_poses()?;
        self.log.event(
            0.0,
            Level::Info,
            "start",
            &format!(
                "scenario `{}` in world `{}`: {} parts, dt = {} s, seed {}",
                self.sc.name,
                self.sc.world.name,
                self.sim.parts.len(),
                self.sc.timestep,
                self.sc.seed
            ),
        )?;
        for w in &self.sc.world.warnings {
            self.log.event(0.0, Level::Warning, "world", w)?;
        }
        for a in &self.sc.timeline {
            self.action(a)?;
        }
        self.log_poses()?;
        Ok(())
    }

    pub(super) fn log_poses(&mut self) -> Result<(), LogError> {
        let t = self.sim.time();
        for i in 0..self.sim.parts.len() {
            let c = self.sim.part_com(i);
            self.paths[i].push(c);
        }
        self.log.poses(t, "world", &self.sim.body_poses())
    }

    pub(super) fn step(&mut self) -> Result<(), Stop> {
        if self.sim.steps() >= self.max_steps {
            return Err(Stop::Fault(format!(
                "the run reached its duration limit of {} s before the timeline ended",
                self.sc.duration
            )));
        }
        if let Some(flag) = self.interrupt {
            if flag.load(Ordering::Relaxed) {
                return Err(Stop::Interrupted);
            }
        }
        self.before_step()?;
        self.sim
            .step()
            .map_err(|f: SimFault| Stop::Fault(f.to_string()))?;
        if self.sim.steps().is_multiple_of(self.sc.log_every as u64) {
            self.log_poses()?;
        }
        Ok(())
    }

    pub(super) fn steps_for(&self, duration: f64) -> u64 {
        (duration / self.sc.timestep).round().max(1.0) as u64
    }

    pub(super) fn index(&self, name: &str) -> usize {
        self.sim.part_index(name).expect("validated on load")
    }

    fn action(&mut self, a: &Action) -> Result<(), Stop> {
        let t = self.sim.time();
        match a {
            Action::Push { part, accel } => {
                let i = self.index(part);
                self.sim.set_push(i, Some(*accel));
                self.log.event(
                    t,
                    Level::Info,
                    "push",
                    &format!("push `{part}` at ({:.3}, {:.3}) units/s²", accel.x, accel.y),
                )?;
            }
            Action::Vibrate {
                part,
                tilt,
                shake,
                boost,
                duration,
            } => self.vibrate(part, *tilt, *shake, *boost, *duration)?,
            Action::Release { part } => {
                let i = self.index(part);
                self.sim.set_push(i, None);
                self.log
                    .event(t, Level::Info, "release", &format!("release `{part}`"))?;
            }
            Action::Move {
                body,
                velocity,
                angular,
                duration,
            } => {
                self.sim
                    .set_kinematic_velocity(body, *velocity, *angular)
                    .map_err(|e| Stop::Fault(e.to_string()))?;
                self.log.event(
                    t,
                    Level::Info,
                    "move",
                    &format!(
                        "move `{body}` at ({:.3}, {:.3}) for {duration} s",
                        velocity.x, velocity.y
                    ),
                )?;
                for _ in 0..self.steps_for(*duration) {
                    self.step()?;
                }
                self.sim
                    .set_kinematic_velocity(body, crate::geometry::Vector::zeros(), 0.0)
                    .map_err(|e| Stop::Fault(e.to_string()))?;
            }
            Action::Wait { duration } => {
                for _ in 0..self.steps_for(*duration) {
                    self.step()?;
                }
            }
            Action::SenseCones { part, sensors } => self.sense_cones(part, sensors)?,
            Action::IdentifyPoints { part, clearance } => self.identify_points(part, *clearance)?,
            Action::FormCage {
                part,
                margin,
                params,
                radius,
                friction,
            } => self.form_cage(part, *margin, params, *radius, *friction)?,
            Action::Transport {
                part,
                path,
                speed,
                g_max,
                gap_ratio,
                tolerance,
                timeout,
            } => self.transport(
                part,
                path,
                *speed,
                (*g_max, *gap_ratio),
                *tolerance,
                *timeout,
            )?,
            Action::Disturb {
                part,
                accel,
                gust,
                duration,
            } => self.disturb(part, *accel, *gust, *duration)?,
            Action::Settle {
                part,
                speed,
                angular_speed,
                hold,
                timeout,
            } => self.settle(part.as_deref(), *speed, *angular_speed, *hold, *timeout)?,
            Action::Probe {
                part,
                probe,
                disk,
                tolerance,
            } => self.probe(part, probe, *disk, *tolerance)?,
            Action::Checkpoint { name } => self.checkpoint(name)?,
        }
        Ok(())
    }

    fn settle(
        &mut self,
        part: Option<&str>,
        speed: f64,
        angular_speed: f64,
        hold: f64,
        timeout: f64,
    ) -> Result<(), Stop> {
        let which: Vec<usize> = match part {
            Some(p) => vec![self.index(p)],
            None => (0..self.sim.parts.len()).collect(),
        };
        let hold_steps = (hold / self.sc.timestep).round() as u64;
        let max = self.steps_for(timeout);
        let mut slow = vec![0u64; which.len()];
        let start = self.sim.time();
        for _ in 0..max {
            self.step()?;
            let mut all = true;
            for (k, &i) in which.iter().enumerate() {
                let (v, w) = self.sim.part_velocity(i);
                if v.norm() < speed && w.abs() < angular_speed {
                    slow[k] += 1;
                } else {
                    slow[k] = 0;
                }
                all &= slow[k] > hold_steps;
            }
            if all {
                let t = self.sim.time();
                for &i in &which {
                    self.settled[i] = Some(true);
                    let p = self.sim.part_pose(i);
                    let name = self.sim.parts[i].name.clone();
                    self.log
                        .register_json(SETTLE_TOPIC, SETTLE_SCHEMA, &settle_schema())?;
                    self.log.json(
                        SETTLE_TOPIC,
                        t,
                        &json!({"part": name, "settled": true, "after": t - start, "pose": {"x": p.x, "y": p.y, "theta": p.theta}}),
                    )?;
                }
                self.log.event(
                    t,
                    Level::Info,
                    "settle",
                    &format!("settled after {:.3} s", t - start),
                )?;
                return Ok(());
            }
        }
        let t = self.sim.time();
        for &i in &which {
            self.settled[i] = Some(false);
        }
        let names: Vec<String> = which
            .iter()
            .map(|&i| self.sim.parts[i].name.clone())
            .collect();
        let msg = format!("{} did not settle within {timeout} s", names.join(", "));
        self.log.event(t, Level::Warning, "settle", &msg)?;
        self.implicit.push(log::Expectation {
            what: format!("{} settles within {timeout} s", names.join(", ")),
            passed: false,
            detail: msg,
        });
        Ok(())
    }

    /// Evaluates and logs every expectation that names checkpoint `name`, and logs the stage's
    /// end on `/events` and `/checkpoints` (the time and every part's pose).
    fn checkpoint(&mut self, name: &str) -> Result<(), Stop> {
        let t = self.sim.time();
        let mut held = 0;
        let mut count = 0;
        for (k, e) in self.sc.expectations.iter().enumerate() {
            if self.sc.expect_at[k].as_deref() != Some(name) {
                continue;
            }
            let mut x = self.evaluate(e);
            x.what = format!("at `{name}`: {}", x.what);
            self.log.expectation(t, &x)?;
            count += 1;
            held += usize::from(x.passed);
            self.staged[k] = Some(x);
        }
        let poses: Vec<serde_json::Value> = (0..self.sim.parts.len())
            .map(|i| {
                let p = self.sim.part_pose(i);
                json!({"part": self.sim.parts[i].name, "x": p.x, "y": p.y, "theta": p.theta})
            })
            .collect();
        self.log
            .register_json(CHECKPOINTS_TOPIC, CHECKPOINT_SCHEMA, &checkpoint_schema())?;
        self.log.json(
            CHECKPOINTS_TOPIC,
            t,
            &json!({"checkpoint": name, "expectations": count, "held": held, "poses": poses}),
        )?;
        self.log.event(
            t,
            if held == count {
                Level::Info
            } else {
                Level::Warning
            },
            "checkpoint",
            &format!("checkpoint `{name}`: {held} of {count} expectations held"),
        )?;
        Ok(())
    }

    fn evaluate(&self, e: &Expectation) -> log::Expectation {
        match e {
            Expectation::Pose {
                part,
                pose,
                position_tolerance,
                angle_tolerance,
                symmetry,
            } => {
                let got = self.sim.part_pose(self.index(part));
                let dp = ((got.x - pose.x).powi(2) + (got.y - pose.y).powi(2)).sqrt();
                let da = angle_error(got.theta, pose.theta, *symmetry);
                log::Expectation {
                    what: format!(
                        "`{part}` ends at ({}, {}, {:.4} rad) within {} units and {:.3}°",
                        pose.x,
                        pose.y,
                        pose.theta,
                        position_tolerance,
                        angle_tolerance.to_degrees()
                    ),
                    passed: dp <= *position_tolerance && da <= *angle_tolerance,
                    detail: format!(
                        "final pose ({:.4}, {:.4}, {:.6} rad): off by {dp:.4} units and {:.4}°",
                        got.x,
                        got.y,
                        got.theta,
                        da.to_degrees()
                    ),
                }
            }
            Expectation::Orientation {
                part,
                theta,
                tolerance,
                symmetry,
            } => {
                let got = self.sim.part_pose(self.index(part));
                let da = angle_error(got.theta, *theta, *symmetry);
                log::Expectation {
                    what: format!(
                        "`{part}` ends at orientation {:.3}° (mod {:.1}°) within {:.3}°",
                        theta.to_degrees(),
                        symmetry.to_degrees(),
                        tolerance.to_degrees()
                    ),
                    passed: da <= *tolerance,
                    detail: format!(
                        "final θ = {:.4}°: off by {:.4}°",
                        got.theta.to_degrees(),
                        da.to_degrees()
                    ),
                }
            }
            Expectation::Against {
                part,
                fences,
                tolerance,
            } => {
                let poly = self.sim.part_world_polygon(self.index(part));
                let segs = self.sim.fence_segments();
                let mut gaps = Vec::new();
                let mut ok = true;
                for f in fences {
                    let (_, a, b) = segs
                        .iter()
                        .find(|(n, _, _)| n == f)
                        .expect("validated on load");
                    let d = polygon_segment_distance(&poly, a, b);
                    ok &= d <= *tolerance;
                    gaps.push(format!("{f}: {d:.4}"));
                }
                log::Expectation {
                    what: format!(
                        "`{part}` rests against {} within {tolerance} units",
                        fences.join(" and ")
                    ),
                    passed: ok,
                    detail: format!("distance to each fence: {}", gaps.join(", ")),
                }
            }
            Expectation::StablePose {
                part,
                push_angle,
                angle_tolerance,
                position_tolerance,
            } => {
                let i = self.index(part);
                let poly = &self.sim.parts[i].polygon;
                let tol = position_tolerance.unwrap_or(1e-3 * poly.radius_about_centroid());
                let got = self.sim.part_pose(i);
                let what = format!(
                    "`{part}` rests in an analytic corner stable pose (β = {:.1}°) within {:.2e} rad and {tol:.3e} units",
                    push_angle.to_degrees(),
                    angle_tolerance
                );
                match crate::feeding::corner_stable_poses(poly, *push_angle) {
                    Err(e) => log::Expectation {
                        what,
                        passed: false,
                        detail: format!("no analytic poses: {e}"),
                    },
                    Ok(cp) => {
                        let list = cp.pose_list();
                        let nearest = list
                            .iter()
                            .enumerate()
                            .map(|(k, p)| {
                                let da = angle_error(got.theta, p.theta, std::f64::consts::TAU);
                                let dp = ((got.x - p.x).powi(2) + (got.y - p.y).powi(2)).sqrt();
                                (k, da, dp)
                            })
                            .min_by(|a, b| {
                                (a.1 / angle_tolerance + a.2 / tol)
                                    .total_cmp(&(b.1 / angle_tolerance + b.2 / tol))
                            });
                        let hit = crate::feeding::match_pose(&list, &got, *angle_tolerance, tol);
                        log::Expectation {
                            what,
                            passed: hit.is_some(),
                            detail: match nearest {
                                Some((k, da, dp)) => format!(
                                    "final pose {got}; nearest of {} analytic poses is #{k} {}: off by {da:.2e} rad and {dp:.3e} units",
                                    list.len(),
                                    list[k]
                                ),
                                None => "the part has no stable pose".into(),
                            },
                        }
                    }
                }
            }
            Expectation::NoEscape { part } => self.evaluate_cage(part, CageCheck::NoEscape),
            Expectation::Caged { part } => self.evaluate_cage(part, CageCheck::Caged),
            Expectation::MarginPositive { part } => {
                self.evaluate_cage(part, CageCheck::MarginPositive)
            }
            Expectation::Arrives { part, tolerance } => {
                self.evaluate_cage(part, CageCheck::Arrives(*tolerance))
            }
            Expectation::Settled { part } => {
                let s = self.settled[self.index(part)];
                log::Expectation {
                    what: format!("`{part}` settled"),
                    passed: s == Some(true),
                    detail: match s {
                        Some(true) => "settled".into(),
                        Some(false) => "timed out while settling".into(),
                        None => "no settle step ran for this part".into(),
                    },
                }
            }
        }
    }
}

/// The topic of settling: one message per part each time a `settle` step sees it come to rest.
pub const SETTLE_TOPIC: &str = "/settle";
/// The schema name of a message on [`SETTLE_TOPIC`].
pub const SETTLE_SCHEMA: &str = "tabletop.Settle";

/// The JSON schema of a settle message.
fn settle_schema() -> serde_json::Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": SETTLE_SCHEMA,
        "description": "A part came to rest: it stayed below the step's speeds for its hold time.",
        "type": "object",
        "properties": {
            "part": {"type": "string"},
            "settled": {"type": "boolean"},
            "after": {"type": "number", "minimum": 0, "description": "Seconds since the settle step began."},
            "pose": {
                "type": "object",
                "properties": {
                    "x": {"type": "number"},
                    "y": {"type": "number"},
                    "theta": {"type": "number", "description": "Radians, unwrapped."}
                },
                "required": ["x", "y", "theta"],
                "additionalProperties": false
            }
        },
        "required": ["part", "settled", "after", "pose"],
        "additionalProperties": false
    })
}

/// The topic of checkpoints: one message each time a `checkpoint` step ends a stage.
pub const CHECKPOINTS_TOPIC: &str = "/checkpoints";
/// The schema name of a message on [`CHECKPOINTS_TOPIC`].
pub const CHECKPOINT_SCHEMA: &str = "tabletop.Checkpoint";

/// The JSON schema of a checkpoint message.
fn checkpoint_schema() -> serde_json::Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": CHECKPOINT_SCHEMA,
        "description": "The end of a stage of the timeline: how its expectations (those with `at` naming it) fared, and where every part was.",
        "type": "object",
        "properties": {
            "checkpoint": {"type": "string", "description": "The checkpoint's name."},
            "expectations": {"type": "integer", "minimum": 0, "description": "Expectations evaluated here."},
            "held": {"type": "integer", "minimum": 0, "description": "How many of them held."},
            "poses": {
                "type": "array",
                "description": "Every part's pose, in placement order.",
                "items": {
                    "type": "object",
                    "properties": {
                        "part": {"type": "string"},
                        "x": {"type": "number"},
                        "y": {"type": "number"},
                        "theta": {"type": "number", "description": "Radians, unwrapped."}
                    },
                    "required": ["part", "x", "y", "theta"],
                    "additionalProperties": false
                }
            }
        },
        "required": ["checkpoint", "expectations", "held", "poses"],
        "additionalProperties": false
    })
}

/// |a − b| modulo `period`, in [0, period/2].
pub fn angle_error(a: f64, b: f64, period: f64) -> f64 {
    let d = (a - b).rem_euclid(period);
    d.min(period - d)
}

/// Distance between a polygon's boundary and a segment (0 if they touch or cross).
pub fn polygon_segment_distance(poly: &crate::geometry::Polygon, a: &Point, b: &Point) -> f64 {
    let mut d = poly.boundary_distance(a).min(poly.boundary_distance(b));
    for v in poly.vertices() {
        d = d.min(point_segment_distance(v, a, b));
    }
    for (c, e) in poly.edges() {
        if crate::geometry::predicates::segments_intersect(a, b, &c, &e) {
            return 0.0;
        }
    }
    d
}

/// The log path a scenario will write.
pub fn log_path(sc: &Scenario, dir: &Path) -> PathBuf {
    dir.join(format!("{}.mcap", sc.name))
}
