//! Scenario files: a world, a seed, the timestep and duration, placements, a timeline of actions
//! and expectations. Every key is documented in `scenarios/README.md`.

use super::source::{FileError, Source};
use super::values::{Angle, Num, Pair, PoseValue, Pt};
use super::world::{
    finite_pose, finite_pt, load_world, opt_nonneg, opt_positive, positive, stem, World,
};
use crate::geometry::{Pose, Vector};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    scenario: Meta,
    #[serde(default)]
    place: Vec<PlaceFile>,
    #[serde(default)]
    step: Vec<Spanned<StepFile>>,
    #[serde(default)]
    expect: Vec<Spanned<ExpectFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Meta {
    name: Option<String>,
    description: Option<String>,
    world: Spanned<String>,
    #[serde(default)]
    seed: u64,
    timestep: Option<Num>,
    duration: Option<Num>,
    log_every: Option<Spanned<u32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaceFile {
    part: Spanned<String>,
    name: Option<Spanned<String>>,
    pose: Option<Spanned<PoseValue>>,
    random: Option<Spanned<RandomPose>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RandomPose {
    x: Pair<f64>,
    y: Pair<f64>,
    theta: Pair<Angle>,
}

/// One `[[step]]` table. Keys are checked against the action's own list after parsing, so an
/// error can name the key, its line and the action.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct StepFile {
    action: Option<Spanned<String>>,
    part: Option<Spanned<String>>,
    direction: Option<Spanned<Angle>>,
    acceleration: Option<Num>,
    body: Option<Spanned<String>>,
    velocity: Option<Pt>,
    angular: Option<Spanned<Angle>>,
    duration: Option<Num>,
    speed: Option<Num>,
    angular_speed: Option<Spanned<Angle>>,
    hold: Option<Num>,
    timeout: Option<Num>,
    sensors: Option<Spanned<Vec<String>>>,
    clearance: Option<Num>,
    margin: Option<Num>,
    path: Option<Spanned<Vec<Pt>>>,
    g_max: Option<Num>,
    gap_ratio: Option<Num>,
    tolerance: Option<Num>,
    gust: Option<Num>,
    shake: Option<Num>,
    boost: Option<Num>,
    probe: Option<Spanned<String>>,
    disk: Option<Spanned<Vec<f64>>>,
    name: Option<Spanned<String>>,
}

impl StepFile {
    fn present(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        macro_rules! has {
            ($($f:ident),*) => { $( if self.$f.is_some() { v.push(stringify!($f)); } )* };
        }
        has!(
            part,
            direction,
            acceleration,
            body,
            velocity,
            angular,
            duration,
            speed,
            angular_speed,
            hold,
            timeout,
            sensors,
            clearance,
            margin,
            path,
            g_max,
            gap_ratio,
            tolerance,
            gust,
            shake,
            boost,
            probe,
            disk,
            name
        );
        v
    }
}

/// One `[[expect]]` table, checked against its kind's key list after parsing.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ExpectFile {
    kind: Option<Spanned<String>>,
    part: Option<Spanned<String>>,
    pose: Option<Spanned<PoseValue>>,
    position_tolerance: Option<Num>,
    angle_tolerance: Option<Spanned<Angle>>,
    symmetry: Option<Spanned<Angle>>,
    fences: Option<Spanned<Vec<String>>>,
    tolerance: Option<Spanned<toml::Value>>,
    theta: Option<Spanned<Angle>>,
    push_angle: Option<Spanned<Angle>>,
    /// Taken by every kind, so not in [`ExpectFile::present`].
    at: Option<Spanned<String>>,
}

impl ExpectFile {
    fn present(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        macro_rules! has {
            ($($f:ident),*) => { $( if self.$f.is_some() { v.push(stringify!($f)); } )* };
        }
        has!(
            part,
            pose,
            position_tolerance,
            angle_tolerance,
            symmetry,
            fences,
            tolerance,
            theta,
            push_angle
        );
        v
    }
}

/// The keys each action takes: (required, optional).
const STEP_KEYS: &[(&str, &[&str], &[&str])] = &[
    ("push", &["part", "direction", "acceleration"], &[]),
    (
        "vibrate",
        &["part", "direction", "acceleration", "duration"],
        &["shake", "boost"],
    ),
    ("release", &["part"], &[]),
    ("move", &["body", "velocity", "duration"], &["angular"]),
    ("wait", &["duration"], &[]),
    ("sense_cones", &["part", "sensors"], &[]),
    ("identify_points", &["part"], &["clearance"]),
    ("form_cage", &["part"], &["margin", "clearance"]),
    (
        "transport",
        &["part", "path", "speed"],
        &["g_max", "gap_ratio", "tolerance", "timeout"],
    ),
    ("disturb", &["part", "acceleration"], &["gust", "duration"]),
    (
        "settle",
        &["timeout"],
        &["part", "speed", "angular_speed", "hold"],
    ),
    ("probe", &["part", "probe", "disk"], &["tolerance"]),
    ("checkpoint", &["name"], &[]),
];

/// The keys each expectation kind takes: (required, optional).
const EXPECT_KEYS: &[(&str, &[&str], &[&str])] = &[
    (
        "pose",
        &["part", "pose", "position_tolerance", "angle_tolerance"],
        &["symmetry"],
    ),
    ("against", &["part", "fences", "tolerance"], &[]),
    ("settled", &["part"], &[]),
    (
        "orientation",
        &["part", "theta", "tolerance"],
        &["symmetry"],
    ),
    (
        "stable_pose",
        &["part"],
        &["push_angle", "angle_tolerance", "position_tolerance"],
    ),
    ("no_escape", &["part"], &[]),
    ("caged", &["part"], &[]),
    ("margin_positive", &["part"], &[]),
    ("arrives", &["part", "tolerance"], &[]),
];

/// Checks a table's keys against its kind's lists; returns the kind.
#[allow(clippy::too_many_arguments)]
fn check_keys(
    src: &Source,
    table: &str,
    index: usize,
    tag_key: &str,
    tag: &Option<Spanned<String>>,
    span: std::ops::Range<usize>,
    present: &[&str],
    lists: &[(&str, &[&str], &[&str])],
) -> Result<String, FileError> {
    let kinds: Vec<&str> = lists.iter().map(|(k, _, _)| *k).collect();
    let Some(tag) = tag else {
        return Err(src.error(
            span,
            format!(
                "key `{table}[{index}].{tag_key}`: missing; one of {}",
                kinds.join(", ")
            ),
        ));
    };
    let Some((_, req, opt)) = lists.iter().find(|(k, _, _)| k == tag.get_ref()) else {
        return Err(src.error(
            tag.span(),
            format!(
                "key `{table}[{index}].{tag_key}`: unknown {tag_key} `{}`; one of {}",
                tag.get_ref(),
                kinds.join(", ")
            ),
        ));
    };
    for r in req.iter() {
        if !present.contains(r) {
            return Err(src.error(
                span.clone(),
                format!(
                    "key `{table}[{index}].{r}`: required by {tag_key} `{}`",
                    tag.get_ref()
                ),
            ));
        }
    }
    for p in present {
        if !req.contains(p) && !opt.contains(p) {
            return Err(src.error(
                span.clone(),
                format!(
                    "key `{table}[{index}].{p}`: not used by {tag_key} `{}` (it takes {})",
                    tag.get_ref(),
                    req.iter()
                        .chain(opt.iter())
                        .copied()
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    }
    Ok(tag.get_ref().clone())
}

/// Where a part starts.
#[derive(Clone, Debug, PartialEq)]
pub enum PoseSpec {
    /// A fixed pose.
    Fixed(Pose),
    /// Drawn uniformly from ranges with the scenario's seeded generator.
    Random {
        /// Range of x.
        x: (f64, f64),
        /// Range of y.
        y: (f64, f64),
        /// Range of theta.
        theta: (f64, f64),
    },
}

/// A part placed at the start of the run.
#[derive(Clone, Debug)]
pub struct Placement {
    /// The part definition's name in the world.
    pub part: String,
    /// The instance name (default: the part's name).
    pub name: String,
    /// The starting pose.
    pub pose: PoseSpec,
    /// Where it was written (line), for errors found when placing.
    pub line: usize,
}

/// One action of the timeline; they run in order, each starting when the previous ends.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Start a constant in-plane push on a part, as on a tilted tray: an acceleration along
    /// `direction` (force = mass × acceleration). It lasts until released. Takes no time.
    Push {
        /// Instance name.
        part: String,
        /// Acceleration vector.
        accel: Vector,
    },
    /// Vibrate a tilted tray: for `duration` the push is the tilt × (1 + boost·f) plus a shake
    /// of shake × |tilt| × f in a fresh random direction every step (seeded), with
    /// f = (1 − t/duration)² fading to 0; then the plain tilt stays on, as after `push`
    /// (see [`crate::sim::Vibration`] for why a corner needs it).
    Vibrate {
        /// Instance name.
        part: String,
        /// The steady tilt push (an acceleration).
        tilt: Vector,
        /// Shake amplitude at the start (× |tilt|).
        shake: f64,
        /// Extra tilt at the start (× tilt).
        boost: f64,
        /// How long (s).
        duration: f64,
    },
    /// Stop a part's push. Takes no time.
    Release {
        /// Instance name.
        part: String,
    },
    /// Move a pusher or movable fence at a constant velocity for a duration, then stop it.
    Move {
        /// Pusher or fence name.
        body: String,
        /// Linear velocity.
        velocity: Vector,
        /// Angular velocity (rad/s).
        angular: f64,
        /// How long.
        duration: f64,
    },
    /// Let time pass.
    Wait {
        /// How long.
        duration: f64,
    },
    /// Read the named cone sensors on a part and compute every pose consistent with the cones
    /// (Jia & Erdmann 1994, §2.2.4, Algorithm 2); the run records whether the part's true pose
    /// is among them. Takes no time.
    SenseCones {
        /// Instance name.
        part: String,
        /// Cone-sensor names of the world.
        sensors: Vec<String>,
    },
    /// Tell the part's corner stable poses apart with point detectors (Jia & Erdmann 1994, §3):
    /// plan sample points for the analytic poses (β = 45°), place a detector at each, read them
    /// on the live part, identify the pose, and record whether it is the pose the part rests in.
    /// Takes no time.
    IdentifyPoints {
        /// Instance name.
        part: String,
        /// Least distance from a detector to any pose boundary (world units; default 1).
        clearance: f64,
    },
    /// Form a cage of the world's disc robots around a part at its current pose (Vongmasa &
    /// Sudsang, Lemma 1): the fewest robots whose surface gaps are below `φ_cov − margin`
    /// ([`crate::sim::CageController::form`]). From then on, before every step, each robot runs
    /// its own controller, and the run checks and logs the cage on `/cage`; a part wholly
    /// outside the ring, or a gap at or above the controllers' bound, stops the run with a fault.
    /// Takes no time.
    FormCage {
        /// Instance name.
        part: String,
        /// Gaps start below `φ_cov − margin` (world units; default `None`: 0.15 φ_cov, the
        /// controllers' attraction band, so the ring starts where gap keeping begins).
        margin: Option<f64>,
        /// The controllers' parameters (radius, speed and delay bounds from the world's
        /// `[robots]`; clearance from the step).
        params: crate::sim::ControllerParams,
        /// Robot radius (the world's `robots.radius`).
        radius: f64,
        /// Robot contact friction (the world's `robots.friction`).
        friction: f64,
    },
    /// Carry a caged part along a path of waypoints: the formation's reference moves from its
    /// current position through each waypoint at `speed`, the robots keep every gap below
    /// `g_max`, and the step ends when the part's centre of mass is within `tolerance` of the
    /// last waypoint, or after `timeout` (then the run records a failed expectation and goes on).
    Transport {
        /// Instance name (a part caged by an earlier `form_cage`).
        part: String,
        /// Waypoints.
        path: Vec<crate::geometry::Point>,
        /// Reference speed (world units/s).
        speed: f64,
        /// Gap bound the controllers keep, in world units, or (`gap_ratio`) as a multiple of
        /// `φ_cov`; at most one is set (default: `φ_cov`).
        g_max: Option<f64>,
        /// The gap bound as a multiple of `φ_cov`.
        gap_ratio: Option<f64>,
        /// Arrival tolerance (default 5 world units).
        tolerance: f64,
        /// Give up after this long (default `None`: the path's length over `speed`, plus 10 s).
        timeout: Option<f64>,
    },
    /// Start seeded random disturbances on a part: every `gust` seconds a new force through its
    /// centre of mass, of magnitude uniform up to mass × `acceleration` in a uniform direction,
    /// with the torque of that force at a lever uniform within half the part's radius
    /// ([`crate::sim::random_disturbance`]); held for the gust. While the part is caged, the
    /// acceleration is capped so that a gust cannot tunnel the part through a robot
    /// ([`crate::sim::DisturbanceScale::capped`]). Lasts `duration` seconds or to the end of the
    /// run. Takes no time.
    Disturb {
        /// Instance name.
        part: String,
        /// Largest acceleration of the centre of mass (world units/s²).
        accel: f64,
        /// Duration of one gust (default 0.1 s).
        gust: f64,
        /// How long the disturbances last (default `None`: to the end of the run).
        duration: Option<f64>,
    },
    /// Run until the part (or every part) has stayed below both speeds for `hold` seconds, or
    /// `timeout` passes (then the run records a failed "settle" expectation).
    Settle {
        /// Instance name, or every part.
        part: Option<String>,
        /// Linear speed threshold (default 0.5 world units/s).
        speed: f64,
        /// Angular speed threshold (default 0.5°/s).
        angular_speed: f64,
        /// How long the part must stay slow (default 0.25 s).
        hold: f64,
        /// Give up after this long.
        timeout: f64,
    },
    /// Reconstruct a convex part with a world probe carried by a robot finger (Adler, Panahi,
    /// van der Stappen & Goldberg, Algorithm 1): the finger places the probe where the
    /// algorithm asks, each reading is the exact distance to the nearest part's collider polygon
    /// in the live world ([`crate::sensing::scene::read_probe`]), and the run records whether the
    /// reconstructed polygon is the part at its true pose (every vertex within `tolerance` × the
    /// part's size) and whether the probe count is within 3.5n + k + 2. Takes no time.
    Probe {
        /// Instance name.
        part: String,
        /// The world probe's name.
        probe: String,
        /// The known disk D that must strictly contain the part.
        disk: crate::sensing::probing::Disk,
        /// Vertex tolerance relative to the part's size, its largest centroid-to-vertex distance
        /// (default 1e-7; a noisy probe needs a wider one).
        tolerance: f64,
    },
    /// Mark the end of a stage: every expectation with `at = "<name>"` is evaluated here, on
    /// the world as it is now, and logged at this time. Takes no time.
    Checkpoint {
        /// The stage's name.
        name: String,
    },
}

/// What must hold at the end of the run.
#[derive(Clone, Debug, PartialEq)]
pub enum Expectation {
    /// The part's final pose is within tolerances of a pose (angles compared modulo `symmetry`).
    Pose {
        /// Instance name.
        part: String,
        /// The expected pose.
        pose: Pose,
        /// Position tolerance (world units).
        position_tolerance: f64,
        /// Angle tolerance (rad).
        angle_tolerance: f64,
        /// Angles equal modulo this (rad; default 2π).
        symmetry: f64,
    },
    /// The part rests against each named fence: its boundary comes within `tolerance` of the
    /// fence's working face.
    Against {
        /// Instance name.
        part: String,
        /// Fence names.
        fences: Vec<String>,
        /// Distance tolerance (world units).
        tolerance: f64,
    },
    /// The part met its last settle condition (it did not time out).
    Settled {
        /// Instance name.
        part: String,
    },
    /// The part rests in one of its analytic stable poses in the fence corner of DESIGN.md
    /// (fences on y = 0 and x = 0, push along −(cos β, sin β); `feeding::corner_stable_poses`).
    StablePose {
        /// Instance name.
        part: String,
        /// The push angle β (default 45°).
        push_angle: f64,
        /// Angle tolerance (default 1e-3 rad).
        angle_tolerance: f64,
        /// Position tolerance (default 1e-3 of the part's size, its largest centroid-to-vertex
        /// distance).
        position_tolerance: Option<f64>,
    },
    /// The part was caged (a `form_cage` ran) and never got wholly outside the ring of robots
    /// at any checked step ([`crate::sim::CageStep::released`], the escape Lemma 1 rules out).
    NoEscape {
        /// Instance name.
        part: String,
    },
    /// At the end of the run the part is caged by Lemma 1's condition: it lies inside the
    /// ring and every surface gap is below `φ_cov` ([`crate::caging::CageStatus::caged`]).
    Caged {
        /// Instance name.
        part: String,
    },
    /// The margin `φ_cov − largest gap` stayed positive at every checked step since the cage
    /// was formed.
    MarginPositive {
        /// Instance name.
        part: String,
    },
    /// The part's centre of mass ends within `tolerance` of the last waypoint of its last
    /// `transport`.
    Arrives {
        /// Instance name.
        part: String,
        /// Distance tolerance (world units).
        tolerance: f64,
    },
    /// The part's final orientation is within `tolerance` of `theta` modulo `symmetry`.
    Orientation {
        /// Instance name.
        part: String,
        /// Expected orientation.
        theta: f64,
        /// Tolerance (rad).
        tolerance: f64,
        /// Angles equal modulo this (rad; default 2π).
        symmetry: f64,
    },
}

/// A validated scenario with its world.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The file.
    pub path: PathBuf,
    /// Name (default: the file stem); names the log `logs/<name>.mcap`.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The world it runs in.
    pub world: World,
    /// Seed of the run's portable generator (default 0).
    pub seed: u64,
    /// Timestep, s (default 1/240).
    pub timestep: f64,
    /// Longest simulated time, s (default 60): a run that reaches it stops with a fault.
    pub duration: f64,
    /// Log every k-th step (default 4).
    pub log_every: u32,
    /// Initial placements.
    pub placements: Vec<Placement>,
    /// The timeline.
    pub timeline: Vec<Action>,
    /// Expectations, in file order.
    pub expectations: Vec<Expectation>,
    /// Where each expectation (same index) is evaluated: the checkpoint it names with `at`, or
    /// `None` for the end of the run.
    pub expect_at: Vec<Option<String>>,
}

/// Loads and validates a scenario file and the world it names (relative to the scenario's
/// folder).
pub fn load_scenario(path: &Path) -> Result<Scenario, FileError> {
    let src = Source::read(path)?;
    scenario_from_source(&src)
}

/// Validates a scenario from its text; its world is loaded relative to `src.path`.
pub fn scenario_from_source(src: &Source) -> Result<Scenario, FileError> {
    let f: ScenarioFile = src.parse()?;
    let m = &f.scenario;
    let wpath = src
        .path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(m.world.get_ref());
    if wpath.extension().and_then(|e| e.to_str()) != Some("toml") {
        return Err(src.error(
            m.world.span(),
            "key `scenario.world`: must name a .toml world file",
        ));
    }
    if same_file(&wpath, &src.path) {
        return Err(src.error(
            m.world.span(),
            "key `scenario.world`: a scenario cannot name itself as its world",
        ));
    }
    let world = load_world(&wpath).map_err(|e| {
        if e.line == 0 && !wpath.exists() {
            src.error(
                m.world.span(),
                format!(
                    "key `scenario.world`: world file {} not found",
                    wpath.display()
                ),
            )
        } else {
            // Named at this key, with the world's own file, line and key inside.
            src.error(m.world.span(), format!("key `scenario.world`: {e}"))
        }
    })?;
    let timestep = opt_positive(src, &m.timestep, "scenario.timestep", 1.0 / 240.0)?;
    if timestep > 0.1 {
        let n = m.timestep.as_ref().unwrap();
        return Err(src.error(
            n.span(),
            "key `scenario.timestep`: above 0.1 s is too coarse for contact",
        ));
    }
    let duration = opt_positive(src, &m.duration, "scenario.duration", 60.0)?;
    if duration / timestep > 1e8 {
        // Blame the key that was written: the duration, or a tiny timestep under the default.
        let (span, key) = match (&m.duration, &m.timestep) {
            (Some(n), _) => (n.span(), "scenario.duration"),
            (None, Some(n)) => (n.span(), "scenario.timestep"),
            (None, None) => (m.world.span(), "scenario"),
        };
        return Err(src.error(
            span,
            format!("key `{key}`: duration / timestep is more than 1e8 steps"),
        ));
    }
    let log_every = match &m.log_every {
        Some(s) if *s.get_ref() == 0 => {
            return Err(src.error(s.span(), "key `scenario.log_every`: must be ≥ 1"))
        }
        Some(s) => *s.get_ref(),
        None => 4,
    };
    let mut placements: Vec<Placement> = Vec::new();
    for (i, p) in f.place.iter().enumerate() {
        let part = p.part.get_ref().clone();
        if world.part(&part).is_none() {
            return Err(src.error(
                p.part.span(),
                format!(
                    "key `place[{i}].part`: world `{}` has no part `{part}`",
                    world.name
                ),
            ));
        }
        let name = p
            .name
            .as_ref()
            .map_or(part.clone(), |n| n.get_ref().clone());
        if placements.iter().any(|q| q.name == name) {
            let span = p.name.as_ref().map_or(p.part.span(), |n| n.span());
            return Err(src.error(
                span,
                format!(
                    "key `place[{i}].name`: `{name}` is placed twice; give each copy a distinct `name`"
                ),
            ));
        }
        let pose = match (&p.pose, &p.random) {
            (Some(ps), None) => PoseSpec::Fixed(finite_pose(src, ps, &format!("place[{i}].pose"))?),
            (None, Some(r)) => {
                let rr = r.get_ref();
                let ok = |a: f64, b: f64| a.is_finite() && b.is_finite() && a <= b;
                if !(ok(rr.x[0], rr.x[1])
                    && ok(rr.y[0], rr.y[1])
                    && ok(rr.theta[0].0, rr.theta[1].0))
                {
                    return Err(src.error(
                        r.span(),
                        format!("key `place[{i}].random`: each range must be [low, high] with finite low ≤ high"),
                    ));
                }
                PoseSpec::Random {
                    x: (rr.x[0], rr.x[1]),
                    y: (rr.y[0], rr.y[1]),
                    theta: (rr.theta[0].0, rr.theta[1].0),
                }
            }
            _ => {
                return Err(src.error(
                    p.part.span(),
                    format!("key `place[{i}]`: give exactly one of `pose` or `random`"),
                ))
            }
        };
        placements.push(Placement {
            part,
            name,
            pose,
            line: src.line_col(p.part.span().start).0,
        });
    }
    let instance = |name: &Spanned<String>, key: &str| -> Result<String, FileError> {
        if placements.iter().any(|p| p.name == *name.get_ref()) {
            Ok(name.get_ref().clone())
        } else {
            Err(src.error(
                name.span(),
                format!("key `{key}`: no placed part named `{}`", name.get_ref()),
            ))
        }
    };
    let angle = |a: &Spanned<Angle>, key: &str, positive_only: bool| -> Result<f64, FileError> {
        let v = a.get_ref().0;
        if !v.is_finite() || (positive_only && v <= 0.0) {
            return Err(src.error(
                a.span(),
                format!(
                    "key `{key}`: must be a finite angle{}",
                    if positive_only { " > 0" } else { "" }
                ),
            ));
        }
        Ok(v)
    };
    let mut timeline = Vec::new();
    // Parts caged so far along the timeline: `transport` needs an earlier `form_cage`.
    let mut caged: Vec<String> = Vec::new();
    // Checkpoint names so far: unique, and what `expect.at` may name.
    let mut checkpoints: Vec<String> = Vec::new();
    for (i, s) in f.step.iter().enumerate() {
        let span = s.span();
        let st = s.get_ref();
        let kind = check_keys(
            src,
            "step",
            i,
            "action",
            &st.action,
            span.clone(),
            &st.present(),
            STEP_KEYS,
        )?;
        let k = |f: &str| format!("step[{i}].{f}");
        timeline.push(match kind.as_str() {
            "push" => {
                let part = instance(st.part.as_ref().unwrap(), &k("part"))?;
                let dir = angle(st.direction.as_ref().unwrap(), &k("direction"), false)?;
                let a = positive(src, st.acceleration.as_ref().unwrap(), &k("acceleration"))?;
                Action::Push {
                    part,
                    accel: Vector::new(dir.cos(), dir.sin()) * a,
                }
            }
            "vibrate" => {
                let part = instance(st.part.as_ref().unwrap(), &k("part"))?;
                let dir = angle(st.direction.as_ref().unwrap(), &k("direction"), false)?;
                let a = positive(src, st.acceleration.as_ref().unwrap(), &k("acceleration"))?;
                Action::Vibrate {
                    part,
                    tilt: Vector::new(dir.cos(), dir.sin()) * a,
                    shake: opt_nonneg(
                        src,
                        &st.shake,
                        &k("shake"),
                        crate::sim::Vibration::DEFAULT_SHAKE,
                    )?,
                    boost: opt_nonneg(
                        src,
                        &st.boost,
                        &k("boost"),
                        crate::sim::Vibration::DEFAULT_BOOST,
                    )?,
                    duration: positive(src, st.duration.as_ref().unwrap(), &k("duration"))?,
                }
            }
            "release" => Action::Release {
                part: instance(st.part.as_ref().unwrap(), &k("part"))?,
            },
            "move" => {
                let body = st.body.as_ref().unwrap();
                let b = body.get_ref();
                let movable = world.pushers.iter().any(|p| &p.name == b)
                    || world.fences.iter().any(|f| &f.name == b && f.movable);
                if !movable {
                    return Err(src.error(
                        body.span(),
                        format!(
                            "key `{}`: `{b}` is not a pusher or a movable fence of world `{}`",
                            k("body"),
                            world.name
                        ),
                    ));
                }
                Action::Move {
                    body: b.clone(),
                    velocity: finite_pt(src, st.velocity.as_ref().unwrap(), &k("velocity"))?.coords,
                    angular: match &st.angular {
                        Some(a) => angle(a, &k("angular"), false)?,
                        None => 0.0,
                    },
                    duration: positive(src, st.duration.as_ref().unwrap(), &k("duration"))?,
                }
            }
            "sense_cones" => {
                let part = instance(st.part.as_ref().unwrap(), &k("part"))?;
                let sensors = st.sensors.as_ref().unwrap();
                for name in sensors.get_ref() {
                    if !world.cone_sensors.iter().any(|c| &c.name == name) {
                        return Err(src.error(
                            sensors.span(),
                            format!(
                                "key `{}`: world `{}` has no cone sensor `{name}`",
                                k("sensors"),
                                world.name
                            ),
                        ));
                    }
                }
                if sensors.get_ref().len() < 2 {
                    return Err(src.error(
                        sensors.span(),
                        format!("key `{}`: name at least two cone sensors", k("sensors")),
                    ));
                }
                Action::SenseCones {
                    part,
                    sensors: sensors.get_ref().clone(),
                }
            }
            "identify_points" => Action::IdentifyPoints {
                part: instance(st.part.as_ref().unwrap(), &k("part"))?,
                clearance: opt_positive(src, &st.clearance, &k("clearance"), 1.0)?,
            },
            "wait" => Action::Wait {
                duration: positive(src, st.duration.as_ref().unwrap(), &k("duration"))?,
            },
            "form_cage" => {
                let name = st.part.as_ref().unwrap();
                let part = instance(name, &k("part"))?;
                let Some(robots) = &world.robots else {
                    return Err(src.error(
                        span.clone(),
                        format!(
                            "key `{}`: world `{}` has no `[robots]` table to form a cage from",
                            k("action"),
                            world.name
                        ),
                    ));
                };
                if caged.contains(&part) {
                    return Err(src.error(
                        name.span(),
                        format!("key `{}`: `{part}` is already caged", k("part")),
                    ));
                }
                caged.push(part.clone());
                Action::FormCage {
                    part,
                    margin: match &st.margin {
                        Some(n) => Some(positive(src, n, &k("margin"))?),
                        None => None,
                    },
                    params: crate::sim::ControllerParams {
                        speed_error: robots.speed_error,
                        max_delay: robots.max_delay,
                        max_speed: robots.max_speed,
                        clearance: match &st.clearance {
                            Some(n) => Some(positive(src, n, &k("clearance"))?),
                            None => None,
                        },
                        ..crate::sim::ControllerParams::default()
                    },
                    radius: robots.radius,
                    friction: robots.friction,
                }
            }
            "transport" => {
                let name = st.part.as_ref().unwrap();
                let part = instance(name, &k("part"))?;
                if !caged.contains(&part) {
                    return Err(src.error(
                        name.span(),
                        format!(
                            "key `{}`: `{part}` is not caged; a `form_cage` step must come first",
                            k("part")
                        ),
                    ));
                }
                let p = st.path.as_ref().unwrap();
                if p.get_ref().is_empty() {
                    return Err(src.error(
                        p.span(),
                        format!("key `{}`: give at least one waypoint [x, y]", k("path")),
                    ));
                }
                let mut path = Vec::new();
                for (j, q) in p.get_ref().iter().enumerate() {
                    path.push(finite_pt(src, q, &format!("{}[{j}]", k("path")))?);
                }
                Action::Transport {
                    part,
                    path,
                    speed: positive(src, st.speed.as_ref().unwrap(), &k("speed"))?,
                    g_max: match &st.g_max {
                        Some(n) => Some(positive(src, n, &k("g_max"))?),
                        None => None,
                    },
                    gap_ratio: match (&st.gap_ratio, &st.g_max) {
                        (Some(n), Some(_)) => {
                            return Err(src.error(
                                n.span(),
                                format!(
                                    "key `{}`: give `g_max` or `gap_ratio`, not both",
                                    k("gap_ratio")
                                ),
                            ))
                        }
                        (Some(n), None) => Some(positive(src, n, &k("gap_ratio"))?),
                        (None, _) => None,
                    },
                    tolerance: opt_positive(src, &st.tolerance, &k("tolerance"), 5.0)?,
                    timeout: match &st.timeout {
                        Some(n) => Some(positive(src, n, &k("timeout"))?),
                        None => None,
                    },
                }
            }
            "disturb" => Action::Disturb {
                part: instance(st.part.as_ref().unwrap(), &k("part"))?,
                accel: positive(src, st.acceleration.as_ref().unwrap(), &k("acceleration"))?,
                gust: opt_positive(src, &st.gust, &k("gust"), 0.1)?,
                duration: match &st.duration {
                    Some(n) => Some(positive(src, n, &k("duration"))?),
                    None => None,
                },
            },
            "settle" => Action::Settle {
                part: match &st.part {
                    Some(p) => Some(instance(p, &k("part"))?),
                    None => None,
                },
                speed: opt_positive(src, &st.speed, &k("speed"), 0.5)?,
                angular_speed: match &st.angular_speed {
                    Some(a) => angle(a, &k("angular_speed"), true)?,
                    None => 0.5f64.to_radians(),
                },
                hold: opt_nonneg(src, &st.hold, &k("hold"), 0.25)?,
                timeout: positive(src, st.timeout.as_ref().unwrap(), &k("timeout"))?,
            },
            "probe" => {
                let name = st.part.as_ref().unwrap();
                let part = instance(name, &k("part"))?;
                let def = placements
                    .iter()
                    .find(|p| p.name == part)
                    .and_then(|p| world.part(&p.part))
                    .expect("instance checked above");
                if !def.polygon.is_convex() {
                    let v = def.polygon.reflex_vertices()[0];
                    return Err(src.error(
                        name.span(),
                        format!(
                            "key `{}`: part `{part}` is not convex (vertex {v} is reflex): the probe reconstructs convex parts",
                            k("part")
                        ),
                    ));
                }
                let pname = st.probe.as_ref().unwrap();
                if !world.probes.iter().any(|p| &p.name == pname.get_ref()) {
                    return Err(src.error(
                        pname.span(),
                        format!(
                            "key `{}`: world `{}` has no probe `{}`",
                            k("probe"),
                            world.name,
                            pname.get_ref()
                        ),
                    ));
                }
                let d = st.disk.as_ref().unwrap();
                let disk = match d.get_ref().as_slice() {
                    [cx, cy, r] => crate::sensing::probing::Disk::new(
                        crate::geometry::Point::new(*cx, *cy),
                        *r,
                    )
                    .map_err(|_| {
                        src.error(
                            d.span(),
                            format!(
                                "key `{}`: the centre must be finite and the radius a finite number > 0",
                                k("disk")
                            ),
                        )
                    })?,
                    _ => {
                        return Err(src.error(
                            d.span(),
                            format!(
                                "key `{}`: expected the known disk [cx, cy, radius]",
                                k("disk")
                            ),
                        ))
                    }
                };
                // Wherever the part comes to rest, a disk no wider than the part cannot hold it.
                let vs = def.polygon.vertices();
                let half = 0.5
                    * vs.iter()
                        .flat_map(|a| vs.iter().map(move |b| (a - b).norm()))
                        .fold(0.0, f64::max);
                if disk.radius <= half {
                    return Err(src.error(
                        d.span(),
                        format!(
                            "key `{}`: radius {} cannot contain part `{part}` (half its diameter is {half:.4})",
                            k("disk"),
                            disk.radius
                        ),
                    ));
                }
                Action::Probe {
                    part,
                    probe: pname.get_ref().clone(),
                    disk,
                    tolerance: opt_positive(src, &st.tolerance, &k("tolerance"), 1e-7)?,
                }
            }
            "checkpoint" => {
                let n = st.name.as_ref().unwrap();
                if n.get_ref().trim().is_empty() {
                    return Err(src.error(
                        n.span(),
                        format!("key `{}`: a checkpoint needs a name", k("name")),
                    ));
                }
                if checkpoints.contains(n.get_ref()) {
                    return Err(src.error(
                        n.span(),
                        format!(
                            "key `{}`: checkpoint `{}` is named twice",
                            k("name"),
                            n.get_ref()
                        ),
                    ));
                }
                checkpoints.push(n.get_ref().clone());
                Action::Checkpoint {
                    name: n.get_ref().clone(),
                }
            }
            _ => unreachable!("check_keys accepts only listed actions"),
        });
    }
    let mut expectations = Vec::new();
    let mut expect_at = Vec::new();
    for (i, e) in f.expect.iter().enumerate() {
        let span = e.span();
        let ex = e.get_ref();
        let kind = check_keys(
            src,
            "expect",
            i,
            "kind",
            &ex.kind,
            span.clone(),
            &ex.present(),
            EXPECT_KEYS,
        )?;
        let k = |f: &str| format!("expect[{i}].{f}");
        let part = instance(ex.part.as_ref().unwrap(), &k("part"))?;
        expect_at.push(match &ex.at {
            Some(a) if checkpoints.contains(a.get_ref()) => Some(a.get_ref().clone()),
            Some(a) => {
                return Err(src.error(
                    a.span(),
                    format!(
                        "key `{}`: no checkpoint step named `{}`{}",
                        k("at"),
                        a.get_ref(),
                        if checkpoints.is_empty() {
                            String::new()
                        } else {
                            format!(" (the timeline has {})", checkpoints.join(", "))
                        }
                    ),
                ))
            }
            None => None,
        });
        let symmetry = match &ex.symmetry {
            Some(s) => angle(s, &k("symmetry"), true)?,
            None => std::f64::consts::TAU,
        };
        expectations.push(match kind.as_str() {
            "pose" => Expectation::Pose {
                part,
                pose: finite_pose(src, ex.pose.as_ref().unwrap(), &k("pose"))?,
                position_tolerance: positive(
                    src,
                    ex.position_tolerance.as_ref().unwrap(),
                    &k("position_tolerance"),
                )?,
                angle_tolerance: angle(
                    ex.angle_tolerance.as_ref().unwrap(),
                    &k("angle_tolerance"),
                    true,
                )?,
                symmetry,
            },
            "against" => {
                let fences = ex.fences.as_ref().unwrap();
                for fname in fences.get_ref() {
                    if world.fence(fname).is_none() {
                        return Err(src.error(
                            fences.span(),
                            format!(
                                "key `{}`: world `{}` has no fence `{fname}`",
                                k("fences"),
                                world.name
                            ),
                        ));
                    }
                }
                if fences.get_ref().is_empty() {
                    return Err(src.error(
                        fences.span(),
                        format!("key `{}`: name at least one fence", k("fences")),
                    ));
                }
                Expectation::Against {
                    part,
                    fences: fences.get_ref().clone(),
                    tolerance: length_value(src, ex.tolerance.as_ref().unwrap(), &k("tolerance"))?,
                }
            }
            "settled" => Expectation::Settled { part },
            "stable_pose" => {
                let push_angle = match &ex.push_angle {
                    Some(a) => angle(a, &k("push_angle"), true)?,
                    None => std::f64::consts::FRAC_PI_4,
                };
                if push_angle >= std::f64::consts::FRAC_PI_2 {
                    let a = ex.push_angle.as_ref().unwrap();
                    return Err(src.error(
                        a.span(),
                        format!("key `{}`: must lie in (0°, 90°)", k("push_angle")),
                    ));
                }
                Expectation::StablePose {
                    part,
                    push_angle,
                    angle_tolerance: match &ex.angle_tolerance {
                        Some(a) => angle(a, &k("angle_tolerance"), true)?,
                        None => 1e-3,
                    },
                    position_tolerance: match &ex.position_tolerance {
                        Some(n) => Some(positive(src, n, &k("position_tolerance"))?),
                        None => None,
                    },
                }
            }
            "no_escape" => Expectation::NoEscape { part },
            "caged" => Expectation::Caged { part },
            "margin_positive" => Expectation::MarginPositive { part },
            "arrives" => Expectation::Arrives {
                part,
                tolerance: length_value(src, ex.tolerance.as_ref().unwrap(), &k("tolerance"))?,
            },
            "orientation" => Expectation::Orientation {
                part,
                theta: angle(ex.theta.as_ref().unwrap(), &k("theta"), false)?,
                tolerance: angle_value(src, ex.tolerance.as_ref().unwrap(), &k("tolerance"))?,
                symmetry,
            },
            _ => unreachable!("check_keys accepts only listed kinds"),
        });
    }
    Ok(Scenario {
        path: src.path.clone(),
        name: m.name.clone().unwrap_or_else(|| stem(&src.path)),
        description: m.description.clone().unwrap_or_default(),
        world,
        seed: m.seed,
        timestep,
        duration,
        log_every,
        placements,
        timeline,
        expectations,
        expect_at,
    })
}

/// A positive length from a TOML number.
fn length_value(src: &Source, v: &Spanned<toml::Value>, key: &str) -> Result<f64, FileError> {
    let x = match v.get_ref() {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        _ => {
            return Err(src.error(
                v.span(),
                format!("key `{key}`: expected a length (a number)"),
            ))
        }
    };
    if !(x.is_finite() && x > 0.0) {
        return Err(src.error(
            v.span(),
            format!("key `{key}`: must be a finite number > 0, got {x}"),
        ));
    }
    Ok(x)
}

/// A positive angle from a TOML number (radians) or a "…deg" string.
fn angle_value(src: &Source, v: &Spanned<toml::Value>, key: &str) -> Result<f64, FileError> {
    let x = match v.get_ref() {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        toml::Value::String(s) => crate::units::parse_angle(s)
            .map_err(|e| src.error(v.span(), format!("key `{key}`: {e}")))?,
        _ => return Err(src.error(v.span(), format!("key `{key}`: expected an angle"))),
    };
    if !(x.is_finite() && x > 0.0) {
        return Err(src.error(v.span(), format!("key `{key}`: must be a finite angle > 0")));
    }
    Ok(x)
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}
