//! Deforming-cage transport: disc robots that carry a part in a ring whose gaps stay below a bound
//! `g_max`, checked every step against the part's coverage diameter (Vongmasa & Sudsang,
//! "Coverage Diameters of Polygons", §II, Lemma 1: the part stays caged, however the ring deforms,
//! while every gap between neighbouring robots is below `φ_cov`).
//!
//! The control law, per robot `i` with slot offset `o_i`, gain factor `k_i`, delay `τ_i`:
//!
//! 1. *Tracking.* The robot sees the formation reference (centre `c`, heading `h`) as it was at
//!    `t − τ_i`; its slot is `s_i = c + R(h) o_i` with velocity `ṡ_i`. It commands
//!    `u = ṡ_i + K (s_i − p_i)` (`K` = [`ControllerParams::gain`]).
//! 2. *Gap keeping, attraction.* For each ring neighbour `j` with surface gap
//!    `g_ij = ‖p_j − p_i‖ − 2r` above `g_on = (1 − band) g_max`, it adds
//!    `K (g_ij − g_on) n_ij` (`n_ij` the unit vector towards `j`): near the bound the robot moves
//!    toward its neighbour.
//! 3. *Gap keeping, barrier.* It projects `u` onto the half-planes
//!    `u · n_ij ≥ −β_ij / (1 + e)` for both neighbours, with
//!    `β_ij = (α/2) (g_max − ε − g_ij)` (`α` = [`ControllerParams::barrier_rate`], `e` =
//!    [`ControllerParams::speed_error`]). If both robots of a pair obey it, whatever their unknown
//!    gain factors in `[1 − e, 1 + e]`, the gap grows at most at rate `α (g_max − ε − g)`: it
//!    approaches `g_max − ε` exponentially and never crosses it. The shift
//!    `ε = (2 v_max dt)² / (4 r) / (α dt)` absorbs the second-order growth of a distance under a
//!    sideways relative step (at most `(2 v_max dt)² / (2 · 2r)` a step) that the linear
//!    condition does not see, so the bound holds in discrete time too. Projection onto convex
//!    sets that contain the origin never lengthens `u`.
//!    *Yielding.* A robot whose disc overlaps the part deeper than the yield depth
//!    (`yield_depth · r`) adds the half-plane `u · n ≤ v_s · n − α (depth − yield_depth · r)`
//!    (`n` from the robot into the part, `v_s` the part's surface velocity there): it pushes the
//!    part but never crushes it, as a force-limited robot would. Kinematic robots would
//!    otherwise squeeze a part wedged between them as deep as they like. `u` goes to the nearest
//!    point of all three half-planes; if the yield plane conflicts with the gap planes it is
//!    dropped (the cage comes first).
//! 4. *Actuation.* The robot moves at `k_i u`, capped at [`ControllerParams::max_speed`]. The
//!    cap shortens the vector, which keeps every barrier half-plane that contains the origin.
//!
//! A robot senses its neighbours' current positions (local range sensing); only the reference,
//! which would be broadcast, is delayed. The guarantee of step 3 needs the gaps to start below
//! `g_max − ε`, so [`CageController::start_transport`] refuses a bound below the formation's
//! largest gap.

use super::SimWorld;
use crate::caging::{
    cage_status, coverage_diameter, form_cage_with, winding_number, CageOptions, CagingError,
};
use crate::geometry::{point_segment_distance, Point, Vector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use std::f64::consts::TAU;

/// Parameters of the robots' controllers; every field has a documented default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerParams {
    /// Bound `e` on each robot's speed error: its actuator gain is drawn in `[1 − e, 1 + e]`
    /// (default 0.1). Must lie in `[0, 1)`.
    pub speed_error: f64,
    /// Bound `d` on each robot's delay (s): it sees the reference as it was `τ_i` ago, `τ_i` drawn
    /// in `[0, d]` (default 0.2 s).
    pub max_delay: f64,
    /// Top speed of a robot, world units per second (default 200, the world files' default).
    pub max_speed: f64,
    /// Tracking gain `K`, 1/s (default 4).
    pub gain: f64,
    /// The part has arrived when its centre of mass is this close to the last waypoint (world
    /// units, default 5).
    pub arrival_tolerance: f64,
    /// Distance between the robots' surfaces and the part's convex hull when the cage is formed
    /// (default `None`: the caging API's `r / 50`). A deforming ring needs room: robots that lag
    /// behind by up to `speed × max_delay` squeeze the part unless the clearance covers it.
    pub clearance: Option<f64>,
    /// Barrier rate `α`, 1/s (default 60): how fast a gap may approach `g_max`. Clamped so that
    /// `α dt ≤ 1`.
    pub barrier_rate: f64,
    /// Attraction band, a fraction of `g_max` (default 0.15): a robot moves toward a neighbour
    /// whose gap exceeds `(1 − band) g_max`.
    pub gap_band: f64,
    /// Whether the formation turns to face the path's tangent (default false: it translates).
    pub face_path: bool,
    /// Yield depth, a fraction of the robot radius (default 0.05): a robot whose disc overlaps
    /// the part deeper than this stops pressing in (it is force-limited, not a vice).
    pub yield_depth: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        ControllerParams {
            speed_error: 0.1,
            max_delay: 0.2,
            max_speed: 200.0,
            gain: 4.0,
            arrival_tolerance: 5.0,
            clearance: None,
            barrier_rate: 60.0,
            gap_band: 0.15,
            face_path: false,
            yield_depth: 0.05,
        }
    }
}

/// Why a cage could not be formed or a transport started. Each message names the bad quantity.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TransportError {
    /// No part with this index in the world.
    #[error("no part with index {0} in the world")]
    NoPart(usize),
    /// A parameter is out of range.
    #[error("{what} = {value} is out of range: {expected}")]
    BadParameter {
        /// The parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The caging API refused (bad radius, margin ≥ φ_cov, …).
    #[error("cannot form a cage: {0}")]
    Caging(#[from] CagingError),
    /// A robot of the formation would overlap something already in the world.
    #[error("robot {robot} of the cage at ({x:.3}, {y:.3}) would overlap {other}")]
    Overlap {
        /// The robot (index in the formation).
        robot: usize,
        /// Its centre.
        x: f64,
        /// Its centre.
        y: f64,
        /// What it overlaps ("fence `bottom`", "part `b`", "robot 3", "pusher `p`").
        other: String,
    },
    /// The path has no waypoint, or a non-finite one.
    #[error("the transport path {0}")]
    BadPath(String),
    /// The gap bound is below the formation's largest gap: the ring would have to contract into
    /// the part.
    #[error(
        "g_max = {g_max} is not above the formation's largest gap {max_gap} plus the discrete \
         shift {shift:.4}: form the cage with a larger margin"
    )]
    GapBoundTooSmall {
        /// The bound asked for.
        g_max: f64,
        /// The formation's largest gap.
        max_gap: f64,
        /// The barrier's discrete-time shift `ε`.
        shift: f64,
    },
}

/// What the controller saw at one step (before the step is taken).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CageStep {
    /// Simulation time (s).
    pub time: f64,
    /// Largest surface gap between ring neighbours.
    pub max_gap: f64,
    /// The ring neighbours `(i, i + 1 mod k)` (formation indices) with the largest gap.
    pub max_gap_pair: (usize, usize),
    /// `φ_cov − max_gap`: positive while Lemma 1's condition holds.
    pub margin: f64,
    /// The part's centre of mass has left the robots' polygon, or the ring's winding number about
    /// it is 0 (the caging API's [`crate::caging::CageStatus::escaped`]).
    pub escaped: bool,
    /// The part lies wholly outside the ring: no vertex of it has a non-zero winding number and
    /// no ring edge meets it. This is the escape Lemma 1 rules out while the gaps stay below
    /// `φ_cov`. [`CageStep::escaped`] is weaker: the centre of mass can cross the segment between
    /// two robot centres while the part is still caged, whenever the part has a chord through its
    /// centre of mass shorter than that gap (a triangle's chord parallel to a side through its
    /// centroid is 2/3 of the side), so `escaped` may fire below `φ_cov` and `released` may not.
    pub released: bool,
    /// `max_gap ≥ g_max` or `max_gap ≥ φ_cov`.
    pub gap_violation: bool,
    /// The part's centre of mass is within the arrival tolerance of the last waypoint (only
    /// after a transport has started).
    pub arrived: bool,
    /// The formation's reference centre (undelayed).
    pub reference: Point,
    /// The part's centre of mass.
    pub com: Point,
    /// Deepest overlap of a robot disc into the part (`r − distance`), 0 if none: the contact
    /// solver's penetration, a check that the simulation stays honest.
    pub penetration: f64,
}

/// One robot's own controller.
#[derive(Clone, Copy, Debug)]
struct RobotController {
    /// Index in the sim.
    sim_index: usize,
    /// Slot offset from the reference centre at heading 0.
    slot: Vector,
    /// Actuator gain factor `k_i`.
    gain_factor: f64,
    /// Delay in steps.
    delay_steps: usize,
}

/// A reference sample.
#[derive(Clone, Copy, Debug)]
struct RefSample {
    centre: Point,
    heading: f64,
}

/// A path being followed: polyline, cumulative lengths, speed.
#[derive(Clone, Debug)]
struct Transport {
    path: Vec<Point>,
    cum: Vec<f64>,
    speed: f64,
    /// Heading of the formation at each segment's midpoint (unwrapped, relative to the first).
    headings: Vec<f64>,
    start_time: f64,
}

impl Transport {
    fn length(&self) -> f64 {
        *self.cum.last().expect("a path has a waypoint")
    }

    fn point_at(&self, s: f64) -> Point {
        let n = self.path.len();
        if n == 1 || s <= 0.0 {
            return self.path[0];
        }
        if s >= self.length() {
            return self.path[n - 1];
        }
        let k = match self.cum.binary_search_by(|x| x.total_cmp(&s)) {
            Ok(k) => k.min(n - 2),
            Err(k) => k - 1,
        };
        let len = self.cum[k + 1] - self.cum[k];
        let f = if len > 0.0 {
            (s - self.cum[k]) / len
        } else {
            0.0
        };
        self.path[k] + (self.path[k + 1] - self.path[k]) * f
    }

    /// Heading at arc length `s`: piecewise linear between segment midpoints, so it is
    /// continuous through the waypoints.
    fn heading_at(&self, s: f64) -> f64 {
        let m = self.headings.len();
        if m == 0 {
            return 0.0;
        }
        let mid = |k: usize| 0.5 * (self.cum[k] + self.cum[k + 1]);
        if s <= mid(0) {
            return self.headings[0];
        }
        for k in 0..m - 1 {
            let (a, b) = (mid(k), mid(k + 1));
            if s <= b {
                let f = if b > a { (s - a) / (b - a) } else { 1.0 };
                return self.headings[k] + (self.headings[k + 1] - self.headings[k]) * f;
            }
        }
        self.headings[m - 1]
    }
}

/// A cage of disc robots around one part of a [`SimWorld`], and their controllers.
///
/// The scenario runner drives it: [`CageController::form`] once, optionally
/// [`CageController::start_transport`], then before every step
/// `let s = ctrl.control(&mut sim);` (log `s`; `s.escaped` is a fault; `s.arrived` ends the
/// transport) and `sim.step()`.
///
/// ```
/// use tabletop::geometry::{pt, Polygon, Pose};
/// use tabletop::scenario::{PartDef, TableDef, World};
/// use tabletop::sim::{CageController, ControllerParams, SimWorld};
/// let rect = Polygon::new(vec![pt(0.0, 0.0), pt(60.0, 0.0), pt(60.0, 30.0), pt(0.0, 30.0)]).unwrap();
/// let def = PartDef { name: "rect".into(), polygon: rect, density: 1e-3, friction: 0.0, restitution: 0.0 };
/// let world = World {
///     path: "inline".into(), name: "inline".into(), units: "mm".into(), gravity: 9810.0,
///     description: String::new(), table: TableDef { friction: 0.3, bounds: None },
///     parts: vec![def.clone()], fences: vec![], pushers: vec![], conveyors: vec![],
///     cone_sensors: vec![], detectors: vec![], probes: vec![], robots: None, warnings: vec![],
/// };
/// let mut sim = SimWorld::new(&world, 1.0 / 240.0).unwrap();
/// let part = sim.add_part("rect", &def, Pose::new(0.0, 0.0, 0.0)).unwrap();
/// let params = ControllerParams { clearance: Some(4.0), ..ControllerParams::default() };
/// let mut ctrl = CageController::form(&mut sim, part, 6.0, 8.0, 0.0, 7, params).unwrap();
/// ctrl.start_transport(vec![pt(30.0, 15.0), pt(90.0, 15.0)], 40.0, 25.0).unwrap();
/// let mut arrived = false;
/// for _ in 0..240 * 6 {
///     let s = ctrl.control(&mut sim);
///     assert!(!s.escaped && s.max_gap < 25.0);
///     if s.arrived { arrived = true; break; }
///     sim.step().unwrap();
/// }
/// assert!(arrived);
/// ```
#[derive(Clone, Debug)]
pub struct CageController {
    part: usize,
    r: f64,
    phi_cov: f64,
    g_max: f64,
    params: ControllerParams,
    robots: Vec<RobotController>,
    /// Reference history, newest last, at most `max_delay_steps + 2` samples.
    history: VecDeque<RefSample>,
    max_delay_steps: usize,
    /// Reference before any transport: the part's centre of mass at formation.
    origin: Point,
    transport: Option<Transport>,
    /// The reference's homing position once the path has been run.
    homing: Option<Point>,
    dt: f64,
}

fn check(
    what: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), TransportError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(TransportError::BadParameter {
            what,
            value,
            expected,
        })
    }
}

impl ControllerParams {
    fn validate(&self) -> Result<(), TransportError> {
        check(
            "speed_error",
            self.speed_error,
            (0.0..1.0).contains(&self.speed_error),
            "in [0, 1)",
        )?;
        check(
            "max_delay",
            self.max_delay,
            self.max_delay >= 0.0,
            "a finite number ≥ 0",
        )?;
        check(
            "max_speed",
            self.max_speed,
            self.max_speed > 0.0,
            "a finite number > 0",
        )?;
        check("gain", self.gain, self.gain > 0.0, "a finite number > 0")?;
        check(
            "arrival_tolerance",
            self.arrival_tolerance,
            self.arrival_tolerance > 0.0,
            "a finite number > 0",
        )?;
        if let Some(c) = self.clearance {
            check("clearance", c, c > 0.0, "a finite number > 0")?;
        }
        check(
            "barrier_rate",
            self.barrier_rate,
            self.barrier_rate > 0.0,
            "a finite number > 0",
        )?;
        check(
            "gap_band",
            self.gap_band,
            (0.0..1.0).contains(&self.gap_band),
            "in [0, 1)",
        )?;
        check(
            "yield_depth",
            self.yield_depth,
            (0.0..1.0).contains(&self.yield_depth),
            "in [0, 1)",
        )
    }
}

impl CageController {
    /// Forms a cage around part `part` at its current pose: computes the part's coverage diameter
    /// `φ_cov` on its own polygon, places the fewest robots of radius `radius` whose gaps are
    /// below `φ_cov − margin` (the caging API's [`crate::caging::form_cage_with`], at
    /// [`ControllerParams::clearance`]), checks them against the world's fences, other parts,
    /// pushers and robots, and adds them to the sim with contact `friction`. `seed` draws each
    /// robot's gain factor and delay. Until a transport starts, the robots hold their slots and
    /// `g_max` is `φ_cov`.
    ///
    /// Errors: a bad part index or parameter, the caging API's errors (bad radius or margin,
    /// `margin ≥ φ_cov`), and [`TransportError::Overlap`] naming the first robot that would
    /// overlap something (nothing is added to the sim then).
    pub fn form(
        sim: &mut SimWorld,
        part: usize,
        radius: f64,
        margin: f64,
        friction: f64,
        seed: u64,
        params: ControllerParams,
    ) -> Result<CageController, TransportError> {
        if part >= sim.parts.len() {
            return Err(TransportError::NoPart(part));
        }
        params.validate()?;
        check("friction", friction, friction >= 0.0, "a finite number ≥ 0")?;
        let polygon = sim.parts[part].polygon.clone();
        let phi_cov = coverage_diameter(&polygon)?.phi_cov;
        let pose = sim.part_pose(part);
        let options = CageOptions {
            clearance: params.clearance,
            phi_cov: Some(phi_cov),
            ..CageOptions::default()
        };
        let cage = form_cage_with(&polygon, pose, radius, margin, &options)?;
        check_free(sim, part, &cage.centres, radius)?;
        let origin = sim.part_com(part);
        let dt = sim.dt();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let max_delay_steps = (params.max_delay / dt).round() as usize;
        let robots = cage
            .centres
            .iter()
            .map(|c| {
                let gain_factor = 1.0 + params.speed_error * rng.random_range(-1.0..=1.0);
                let delay = params.max_delay * rng.random_range(0.0..=1.0);
                RobotController {
                    sim_index: sim.add_robot(*c, radius, friction),
                    slot: c - origin,
                    gain_factor,
                    delay_steps: ((delay / dt).round() as usize).min(max_delay_steps),
                }
            })
            .collect();
        let mut history = VecDeque::with_capacity(max_delay_steps + 3);
        history.push_back(RefSample {
            centre: origin,
            heading: 0.0,
        });
        Ok(CageController {
            part,
            r: radius,
            phi_cov,
            g_max: phi_cov,
            params,
            robots,
            history,
            max_delay_steps,
            origin,
            transport: None,
            homing: None,
            dt,
        })
    }

    /// The part's coverage diameter `φ_cov`.
    pub fn phi_cov(&self) -> f64 {
        self.phi_cov
    }

    /// The robots' radius.
    pub fn radius(&self) -> f64 {
        self.r
    }

    /// The part this cage holds (its index in the sim).
    pub fn part(&self) -> usize {
        self.part
    }

    /// Sets the arrival tolerance ([`ControllerParams::arrival_tolerance`]) for the transports
    /// that follow. Errors: a tolerance that is not positive and finite.
    pub fn set_arrival_tolerance(&mut self, tolerance: f64) -> Result<(), TransportError> {
        check(
            "arrival_tolerance",
            tolerance,
            tolerance > 0.0,
            "a finite number > 0",
        )?;
        self.params.arrival_tolerance = tolerance;
        Ok(())
    }

    /// The gap bound the controllers keep.
    pub fn g_max(&self) -> f64 {
        self.g_max
    }

    /// The robots' indices in the sim, in ring order (counterclockwise at formation).
    pub fn robot_indices(&self) -> Vec<usize> {
        self.robots.iter().map(|r| r.sim_index).collect()
    }

    /// Each robot's actuator gain factor `k_i` and delay (s), in ring order.
    pub fn robot_errors(&self) -> Vec<(f64, f64)> {
        self.robots
            .iter()
            .map(|r| (r.gain_factor, r.delay_steps as f64 * self.dt))
            .collect()
    }

    /// The barrier's discrete-time shift `ε` (see the module doc).
    pub fn barrier_shift(&self) -> f64 {
        let a_dt = self.alpha() * self.dt;
        let step = 2.0 * self.params.max_speed * self.dt;
        step * step / (4.0 * self.r) / a_dt
    }

    fn alpha(&self) -> f64 {
        self.params.barrier_rate.min(1.0 / self.dt)
    }

    /// Starts moving the formation's reference along the polyline `path` at `speed`, from the
    /// reference's current position (the first segment runs from there to `path[0]`), keeping
    /// every gap below `g_max`. After the last waypoint the reference homes: it moves at `speed`
    /// toward `goal + (reference − com)`, so the ring pushes the part's centre of mass onto the
    /// goal, and stops once within half the arrival tolerance.
    ///
    /// Errors: an empty path, a non-finite waypoint, a speed that is not positive and finite,
    /// and a `g_max` not above the ring's largest gap plus the barrier shift
    /// ([`TransportError::GapBoundTooSmall`]).
    pub fn start_transport(
        &mut self,
        path: Vec<Point>,
        speed: f64,
        g_max: f64,
    ) -> Result<(), TransportError> {
        self.start_transport_in(None, path, speed, g_max)
    }

    /// As [`CageController::start_transport`], checking `g_max` against the robots' current gaps
    /// in `sim` rather than the formation's (use it to start a second transport later on).
    pub fn start_transport_in(
        &mut self,
        sim: Option<&SimWorld>,
        path: Vec<Point>,
        speed: f64,
        g_max: f64,
    ) -> Result<(), TransportError> {
        if path.is_empty() {
            return Err(TransportError::BadPath("has no waypoint".into()));
        }
        if let Some(i) = path
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(TransportError::BadPath(format!(
                "has a non-finite waypoint {i}"
            )));
        }
        check("speed", speed, speed > 0.0, "a finite number > 0")?;
        check("g_max", g_max, g_max > 0.0, "a finite number > 0")?;
        let centres: Vec<Point> = match sim {
            Some(s) => {
                let all = s.robot_centres();
                self.robots.iter().map(|r| all[r.sim_index]).collect()
            }
            None => {
                let h = self.history.back().expect("history is never empty");
                self.robots
                    .iter()
                    .map(|r| h.centre + rotate(&r.slot, h.heading))
                    .collect()
            }
        };
        let max_gap = max_surface_gap(&centres, self.r);
        let shift = {
            let old = self.g_max;
            self.g_max = g_max;
            let s = self.barrier_shift();
            self.g_max = old;
            s
        };
        if max_gap + shift >= g_max {
            return Err(TransportError::GapBoundTooSmall {
                g_max,
                max_gap,
                shift,
            });
        }
        let now = self.history.back().expect("history is never empty");
        let mut pts: Vec<Point> = Vec::with_capacity(path.len() + 1);
        for q in std::iter::once(now.centre).chain(path) {
            // Repeated waypoints would give segments without a direction.
            if pts.last() != Some(&q) {
                pts.push(q);
            }
        }
        let mut cum = vec![0.0];
        for w in pts.windows(2) {
            cum.push(cum.last().unwrap() + (w[1] - w[0]).norm());
        }
        let mut headings = Vec::new();
        let mut prev: Option<f64> = None;
        for w in pts.windows(2) {
            let d = w[1] - w[0];
            let a = d.y.atan2(d.x);
            let a = match prev {
                Some(p) => p + crate::geometry::angle_diff(a, p),
                None => a,
            };
            headings.push(a);
            prev = Some(a);
        }
        let base = headings.first().copied().unwrap_or(0.0);
        for h in &mut headings {
            *h = *h - base + now.heading;
        }
        self.g_max = g_max;
        self.homing = None;
        self.transport = Some(Transport {
            path: pts,
            cum,
            speed,
            headings,
            start_time: f64::NAN,
        });
        Ok(())
    }

    /// One control step: reads the world, advances the reference, runs each robot's controller
    /// and sets every robot's velocity for the next step, and reports the cage's state (as it
    /// is before the step). Call it exactly once before every [`SimWorld::step`]: the delays are
    /// counted in calls, one timestep each.
    pub fn control(&mut self, sim: &mut SimWorld) -> CageStep {
        let t = sim.time();
        let all = sim.robot_centres();
        let centres: Vec<Point> = self.robots.iter().map(|r| all[r.sim_index]).collect();
        let part_world = sim.part_world_polygon(self.part);
        let com = sim.part_com(self.part);
        let status = cage_status(&part_world, com, &centres, self.r, self.phi_cov);
        let reference = self.advance_reference(t, com);
        let goal = self.transport.as_ref().map(|tr| *tr.path.last().unwrap());
        let arrived = goal.is_some_and(|g| (com - g).norm() <= self.params.arrival_tolerance);
        let penetration = centres
            .iter()
            .map(|c| {
                let d = if part_world.contains(c) {
                    -part_world.boundary_distance(c)
                } else {
                    part_world.boundary_distance(c)
                };
                (self.r - d).max(0.0)
            })
            .fold(0.0, f64::max);
        let released = !status.part_inside
            && part_world
                .vertices()
                .iter()
                .all(|v| winding_number(&centres, v) == 0)
            && !ring_meets(&centres, &part_world);
        let (v_part, omega) = sim.part_velocity(self.part);
        let contact: Vec<Option<(Vector, f64)>> = centres
            .iter()
            .map(|c| self.yield_plane(c, &part_world, &com, &v_part, omega))
            .collect();
        let velocities = self.robot_velocities(&centres, &contact);
        for (rc, v) in self.robots.iter().zip(&velocities) {
            sim.set_robot_velocity(rc.sim_index, *v);
        }
        CageStep {
            time: t,
            max_gap: status.max_gap,
            max_gap_pair: status.max_gap_pair,
            margin: status.margin,
            escaped: status.escaped,
            released,
            gap_violation: !(status.max_gap < self.g_max && status.max_gap < self.phi_cov),
            arrived,
            reference,
            com,
            penetration,
        }
    }

    /// Advances the undelayed reference to time `t` and records it.
    fn advance_reference(&mut self, t: f64, com: Point) -> Point {
        let last = *self.history.back().expect("history is never empty");
        let mut next = last;
        if let Some(tr) = &mut self.transport {
            if tr.start_time.is_nan() {
                tr.start_time = t;
            }
            let s = tr.speed * (t - tr.start_time);
            if s < tr.length() {
                next.centre = tr.point_at(s);
                if self.params.face_path {
                    next.heading = tr.heading_at(s);
                }
            } else {
                if self.homing.is_none() {
                    self.homing = Some(*tr.path.last().unwrap());
                }
                let goal = *tr.path.last().unwrap();
                let miss = goal - com;
                if miss.norm() > 0.5 * self.params.arrival_tolerance {
                    let step = (tr.speed * self.dt).min(miss.norm());
                    next.centre = last.centre + miss.normalize() * step;
                } else {
                    next.centre = last.centre;
                }
                if self.params.face_path {
                    next.heading = tr.heading_at(tr.length());
                }
            }
        } else {
            next.centre = self.origin;
        }
        self.history.push_back(next);
        while self.history.len() > self.max_delay_steps + 2 {
            self.history.pop_front();
        }
        next.centre
    }

    /// The reference sample `steps` steps ago (the oldest kept if the history is shorter).
    fn delayed(&self, steps: usize) -> RefSample {
        let n = self.history.len();
        self.history[n - 1 - steps.min(n - 1)]
    }

    /// Robot at `c`'s yield plane (module doc, step 3): when its disc overlaps the part by more
    /// than the yield depth, it may approach the part's surface no faster than the surface moves,
    /// and backs out at the barrier rate times the excess depth.
    fn yield_plane(
        &self,
        c: &Point,
        part: &crate::geometry::Polygon,
        com: &Point,
        v_part: &Vector,
        omega: f64,
    ) -> Option<(Vector, f64)> {
        let (mut q, mut d) = (*c, f64::INFINITY);
        for (a, b) in part.edges() {
            let f = crate::geometry::project_on_segment(c, &a, &b);
            let dist = (f - c).norm();
            if dist < d {
                (q, d) = (f, dist);
            }
        }
        let inside = part.contains(c);
        let depth = if inside { self.r + d } else { self.r - d };
        let excess = depth - self.params.yield_depth * self.r;
        if excess <= 0.0 || d == 0.0 {
            return None;
        }
        // Unit vector from the robot into the part.
        let n = if inside { (c - q) / d } else { (q - c) / d };
        let rq = q - com;
        let v_surface = v_part + Vector::new(-omega * rq.y, omega * rq.x);
        // v · n ≤ v_surface · n − α · excess, written as (−n) · v ≥ α · excess − v_surface · n.
        Some((-n, self.alpha() * excess - v_surface.dot(&n)))
    }

    /// Every robot's velocity for the next step (control law of the module doc); `contact[i]` is
    /// robot `i`'s yield plane, if it presses into the part.
    fn robot_velocities(
        &self,
        centres: &[Point],
        contact: &[Option<(Vector, f64)>],
    ) -> Vec<Vector> {
        let k = centres.len();
        let p = &self.params;
        let alpha = self.alpha();
        let shift = self.barrier_shift();
        let g_on = (1.0 - p.gap_band) * self.g_max;
        (0..k)
            .map(|i| {
                let rc = &self.robots[i];
                let now = self.delayed(rc.delay_steps);
                let before = self.delayed(rc.delay_steps + 1);
                let slot = now.centre + rotate(&rc.slot, now.heading);
                let slot_before = before.centre + rotate(&rc.slot, before.heading);
                let feedforward = (slot - slot_before) / self.dt;
                let mut u = feedforward + (slot - centres[i]) * p.gain;
                let mut planes: Vec<(Vector, f64)> = Vec::with_capacity(2);
                for j in [(i + k - 1) % k, (i + 1) % k] {
                    let d = centres[j] - centres[i];
                    let dist = d.norm();
                    if dist == 0.0 {
                        continue;
                    }
                    let n = d / dist;
                    let g = dist - 2.0 * self.r;
                    if g > g_on {
                        u += n * (p.gain * (g - g_on));
                    }
                    let beta = 0.5 * alpha * (self.g_max - shift - g);
                    // The robot knows only the bound on its gain factor.
                    let b = if beta >= 0.0 {
                        beta / (1.0 + p.speed_error)
                    } else {
                        beta / (1.0 - p.speed_error)
                    };
                    planes.push((n, -b));
                }
                let u = match contact[i] {
                    // Yield first to the gap barrier: drop the contact plane if both conflict.
                    Some(plane) => {
                        let mut all = planes.clone();
                        all.push(plane);
                        nearest_feasible(u, &all).unwrap_or_else(|| project_half_planes(u, &planes))
                    }
                    None => project_half_planes(u, &planes),
                };
                let w = u * rc.gain_factor;
                let s = w.norm();
                if s > p.max_speed {
                    w * (p.max_speed / s)
                } else {
                    w
                }
            })
            .collect()
    }
}

/// Checks that discs of radius `r` at `centres` overlap no fence, other part, pusher or robot.
fn check_free(
    sim: &SimWorld,
    part: usize,
    centres: &[Point],
    r: f64,
) -> Result<(), TransportError> {
    let fences = sim.fence_segments();
    let others: Vec<(String, crate::geometry::Polygon)> = (0..sim.parts.len())
        .filter(|&j| j != part)
        .map(|j| {
            (
                format!("part `{}`", sim.parts[j].name),
                sim.part_world_polygon(j),
            )
        })
        .chain(
            sim.pusher_polygons()
                .into_iter()
                .map(|(n, p)| (format!("pusher `{n}`"), p)),
        )
        .collect();
    let robots = sim.robot_centres();
    for (i, c) in centres.iter().enumerate() {
        let overlap = |other: String| TransportError::Overlap {
            robot: i,
            x: c.x,
            y: c.y,
            other,
        };
        for (name, a, b) in &fences {
            if point_segment_distance(c, a, b) < r {
                return Err(overlap(format!("fence `{name}`")));
            }
        }
        for (name, poly) in &others {
            if poly.contains(c) || poly.boundary_distance(c) < r {
                return Err(overlap(name.clone()));
            }
        }
        for (j, q) in robots.iter().enumerate() {
            if (q - c).norm() < r + sim.robot_radius(j) {
                return Err(overlap(format!("robot {j}")));
            }
        }
    }
    Ok(())
}

/// Whether a segment between consecutive ring centres meets an edge of `part` (exact).
fn ring_meets(centres: &[Point], part: &crate::geometry::Polygon) -> bool {
    let k = centres.len();
    (0..k).any(|i| {
        let (p, q) = (centres[i], centres[(i + 1) % k]);
        part.edges()
            .any(|(u, v)| crate::geometry::predicates::segments_intersect(&p, &q, &u, &v))
    })
}

fn rotate(v: &Vector, a: f64) -> Vector {
    let (s, c) = a.sin_cos();
    Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn max_surface_gap(centres: &[Point], r: f64) -> f64 {
    let k = centres.len();
    (0..k)
        .map(|i| (centres[(i + 1) % k] - centres[i]).norm() - 2.0 * r)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The point of `{v : v · n_m ≥ c_m for every plane m}` closest to `u` (any number of planes;
/// the nearest point is the unconstrained `u`, a projection onto one plane, or the vertex of two),
/// or `None` if the set is empty.
fn nearest_feasible(u: Vector, planes: &[(Vector, f64)]) -> Option<Vector> {
    let ok = |v: &Vector| planes.iter().all(|(n, c)| v.dot(n) >= c - 1e-9);
    if ok(&u) {
        return Some(u);
    }
    let mut best: Option<Vector> = None;
    let mut consider = |v: Vector| {
        if ok(&v) && best.is_none_or(|b| (b - u).norm() > (v - u).norm()) {
            best = Some(v);
        }
    };
    for (n, c) in planes {
        consider(u + n * (c - u.dot(n)));
    }
    for (a, (n1, c1)) in planes.iter().enumerate() {
        for (n2, c2) in &planes[a + 1..] {
            let det = n1.x * n2.y - n1.y * n2.x;
            if det.abs() > 1e-12 {
                consider(Vector::new(
                    (c1 * n2.y - c2 * n1.y) / det,
                    (n1.x * c2 - n2.x * c1) / det,
                ));
            }
        }
    }
    best
}

/// [`nearest_feasible`] for the two gap planes, falling back to the midpoint of two opposite
/// planes' boundaries (the least violation of both) when their set is empty.
fn project_half_planes(u: Vector, planes: &[(Vector, f64)]) -> Vector {
    nearest_feasible(u, planes).unwrap_or_else(|| match planes {
        [(n1, c1), (n2, c2)] => (n1 * *c1 + n2 * *c2) * 0.5,
        _ => u,
    })
}

/// How large a random disturbance may be: the largest acceleration `accel` (world units/s²) of
/// the part's centre of mass, and the largest lever arm `lever` (world units) of the force about
/// it, so the largest torque is `m · accel · lever`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisturbanceScale {
    /// Largest acceleration of the centre of mass.
    pub accel: f64,
    /// Largest lever arm.
    pub lever: f64,
}

impl DisturbanceScale {
    /// A disturbance of acceleration up to `accel`, capped so that it cannot tunnel the part
    /// through a robot: a gust held for `duration` seconds adds at most `accel · duration` to the
    /// part's speed (table friction only takes away), and the part then moves at most
    /// `accel · duration · dt` a step; the cap keeps that below a quarter of the robot radius
    /// `r`, well inside the contact solver's reach (the part also has CCD). Table friction only
    /// slows the part, so the cap holds with it too; robots pushing add at most their top speed.
    /// The lever arm is half the part's radius about its centroid.
    pub fn capped(
        accel: f64,
        duration: f64,
        dt: f64,
        r: f64,
        part: &crate::geometry::Polygon,
    ) -> DisturbanceScale {
        DisturbanceScale {
            accel: accel.min(Self::tunnelling_cap(duration, dt, r)),
            lever: 0.5 * part.radius_about_centroid(),
        }
    }

    /// The acceleration cap of [`DisturbanceScale::capped`]: `r / (4 · duration · dt)`.
    pub fn tunnelling_cap(duration: f64, dt: f64, r: f64) -> f64 {
        r / (4.0 * duration.max(dt) * dt)
    }
}

/// A seeded random disturbance of a part of mass `part_mass`: a force through the centre of mass
/// of magnitude uniform in `[0, m · accel]` and uniform direction, and a torque of that force at a
/// lever arm uniform in `[−lever, lever]`. Pass it to [`SimWorld::disturb`] each step it acts.
pub fn random_disturbance<R: Rng>(
    rng: &mut R,
    part_mass: f64,
    scale: DisturbanceScale,
) -> (Vector, f64) {
    let f = part_mass * scale.accel * rng.random_range(0.0..=1.0);
    let a = rng.random_range(0.0..TAU);
    let lever = scale.lever * rng.random_range(-1.0..=1.0);
    (Vector::new(f * a.cos(), f * a.sin()), f * lever)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::caging::coverage_diameter;
    use crate::geometry::{pt, Polygon, Pose};
    use crate::scenario::{FenceDef, PartDef, TableDef, World};

    fn world_with(parts: Vec<PartDef>, fences: Vec<FenceDef>) -> World {
        World {
            path: "test".into(),
            name: "test".into(),
            units: "mm".into(),
            gravity: 9810.0,
            description: String::new(),
            table: TableDef {
                friction: 0.3,
                bounds: None,
            },
            parts,
            fences,
            pushers: vec![],
            conveyors: vec![],
            cone_sensors: vec![],
            detectors: vec![],
            probes: vec![],
            robots: None,
            warnings: vec![],
        }
    }

    fn def(name: &str, vs: &[(f64, f64)]) -> PartDef {
        PartDef {
            name: name.into(),
            polygon: Polygon::new(vs.iter().map(|&(x, y)| pt(x, y)).collect()).unwrap(),
            density: 1e-3,
            friction: 0.0,
            restitution: 0.0,
        }
    }

    fn catalogue() -> Vec<PartDef> {
        crate::scenario::load_world(std::path::Path::new("worlds/parts.toml"))
            .unwrap()
            .parts
    }

    #[test]
    fn projection_is_the_nearest_feasible_point() {
        // Oracle: the nearest of many random feasible points, and of points on each boundary.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for case in 0..2000 {
            let m = rng.random_range(1..=3);
            let planes: Vec<(Vector, f64)> = (0..m)
                .map(|_| {
                    let a: f64 = rng.random_range(0.0..TAU);
                    (Vector::new(a.cos(), a.sin()), rng.random_range(-2.0..2.0))
                })
                .collect();
            let u = Vector::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
            let feasible = |v: &Vector| planes.iter().all(|(n, c)| v.dot(n) >= c - 1e-9);
            let Some(p) = nearest_feasible(u, &planes) else {
                continue;
            };
            // Planes whose set is empty (or beyond the samples' reach) are skipped.
            let mut best = if feasible(&u) { 0.0 } else { f64::INFINITY };
            for _ in 0..4000 {
                let v = u + Vector::new(rng.random_range(-8.0..8.0), rng.random_range(-8.0..8.0));
                if feasible(&v) {
                    best = best.min((v - u).norm());
                }
            }
            for (n, c) in &planes {
                let foot = u + n * (c - u.dot(n));
                let t = Vector::new(-n.y, n.x);
                for k in -4000..=4000 {
                    let v = foot + t * (k as f64 * 0.01);
                    if feasible(&v) {
                        best = best.min((v - u).norm());
                    }
                }
            }
            if best.is_infinite() {
                continue;
            }
            assert!(feasible(&p), "case {case}: projection infeasible");
            assert!((p - u).norm() <= best + 1e-9, "case {case}");
            assert!(
                (p - u).norm() >= best - 0.05,
                "case {case}: {u:?} {planes:?} → {p:?}, best {best}"
            );
            // Sets containing the origin never lengthen the vector.
            if planes.iter().all(|(_, c)| *c <= 0.0) {
                assert!(p.norm() <= u.norm() + 1e-9, "case {case}");
            }
        }
    }

    #[test]
    fn bad_inputs_give_typed_errors() {
        let rect = def(
            "rect",
            &[(0.0, 0.0), (60.0, 0.0), (60.0, 30.0), (0.0, 30.0)],
        );
        let other = def(
            "other",
            &[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)],
        );
        let fence = FenceDef {
            name: "wall".into(),
            from: pt(-100.0, -4.0),
            to: pt(200.0, -4.0),
            friction: 0.0,
            combine: crate::scenario::Combine::Min,
            thickness: 5.0,
            movable: false,
        };
        let world = world_with(vec![rect.clone(), other.clone()], vec![fence]);
        let mut sim = SimWorld::new(&world, 1.0 / 240.0).unwrap();
        let p = sim
            .add_part("rect", &rect, Pose::new(0.0, 0.0, 0.0))
            .unwrap();
        let q = sim
            .add_part("other", &other, Pose::new(75.0, 10.0, 0.0))
            .unwrap();
        let ok = ControllerParams::default();
        let e = CageController::form(&mut sim, 9, 5.0, 2.0, 0.0, 1, ok).unwrap_err();
        assert_eq!(e, TransportError::NoPart(9));
        let e = CageController::form(&mut sim, p, 5.0, 40.0, 0.0, 1, ok).unwrap_err();
        assert!(matches!(
            e,
            TransportError::Caging(CagingError::NoCagePossible { .. })
        ));
        assert!(e.to_string().contains("margin"), "{e}");
        let e = CageController::form(&mut sim, p, -1.0, 2.0, 0.0, 1, ok).unwrap_err();
        assert!(matches!(
            e,
            TransportError::Caging(CagingError::BadRadius { .. })
        ));
        let bad = ControllerParams {
            speed_error: 1.0,
            ..ok
        };
        let e = CageController::form(&mut sim, p, 5.0, 2.0, 0.0, 1, bad).unwrap_err();
        assert!(e.to_string().contains("speed_error"), "{e}");
        let bad = ControllerParams {
            max_delay: f64::NAN,
            ..ok
        };
        assert!(CageController::form(&mut sim, p, 5.0, 2.0, 0.0, 1, bad).is_err());
        // The fence 4 below the part and the other part 15 to its right are both in the way.
        let e = CageController::form(&mut sim, p, 5.0, 2.0, 0.0, 1, ok).unwrap_err();
        match &e {
            TransportError::Overlap { other, .. } => {
                assert!(other == "fence `wall`" || other == "part `other`", "{e}")
            }
            _ => panic!("{e}"),
        }
        assert_eq!(sim.robot_count(), 0, "nothing added on error");
        // Around the small part, clear of the fence and the rectangle.
        let mut c = CageController::form(&mut sim, q, 2.0, 3.0, 0.0, 1, ok).unwrap();
        let n = sim.robot_count();
        assert_eq!(c.robot_indices(), (0..n).collect::<Vec<_>>());
        // A second cage whose robots would sit on the first's.
        let e = CageController::form(&mut sim, q, 2.0, 3.0, 0.0, 1, ok).unwrap_err();
        assert!(e.to_string().contains("robot"), "{e}");
        assert!(matches!(
            c.start_transport(vec![], 10.0, 9.0),
            Err(TransportError::BadPath(_))
        ));
        assert!(matches!(
            c.start_transport(vec![pt(f64::NAN, 0.0)], 10.0, 9.0),
            Err(TransportError::BadPath(_))
        ));
        assert!(c.start_transport(vec![pt(90.0, 10.0)], 0.0, 9.0).is_err());
        let e = c
            .start_transport(vec![pt(90.0, 10.0)], 10.0, 0.1)
            .unwrap_err();
        assert!(matches!(e, TransportError::GapBoundTooSmall { .. }), "{e}");
        let phi = c.phi_cov();
        c.start_transport(vec![pt(90.0, 10.0)], 10.0, phi).unwrap();
    }

    /// The theorem, with the robots held still: a ring whose gaps are below `φ_cov` (margin 3 %
    /// of it) around a part with room to rattle, under gusts at the tunnelling cap, never lets
    /// the part out, for every part of the catalogue.
    #[test]
    fn held_ring_below_phi_cov_never_releases_the_part() {
        let dt = 1.0 / 240.0;
        let r = 5.0;
        for (k, d) in catalogue().into_iter().enumerate() {
            let phi = coverage_diameter(&d.polygon).unwrap().phi_cov;
            let world = world_with(vec![d.clone()], vec![]);
            let mut sim = SimWorld::new(&world, dt).unwrap();
            let part = sim
                .add_part(&d.name, &d, Pose::new(0.0, 0.0, 0.4 * k as f64))
                .unwrap();
            let params = ControllerParams {
                clearance: Some(0.5 * phi),
                ..ControllerParams::default()
            };
            let mut ctrl =
                CageController::form(&mut sim, part, r, 0.03 * phi, 0.0, k as u64, params).unwrap();
            let scale = DisturbanceScale::capped(1e9, 0.1, dt, r, &d.polygon);
            let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
            let mut gust = (Vector::zeros(), 0.0);
            for step in 0..240 * 3 {
                let s = ctrl.control(&mut sim);
                assert!(s.max_gap < phi, "{}: gap {}", d.name, s.max_gap);
                assert!(!s.released, "{} escaped at t = {}", d.name, s.time);
                assert!(
                    s.penetration < 0.5 * r,
                    "{}: penetration {}",
                    d.name,
                    s.penetration
                );
                if step % 24 == 0 {
                    gust = random_disturbance(&mut rng, sim.parts[part].mass, scale);
                }
                sim.disturb(part, gust.0, gust.1);
                sim.step().unwrap();
            }
        }
    }

    /// Two robots at the witness pair's separation: with their surfaces `φ_cov + δ` apart a push
    /// carries a convex part through the gate; at `φ_cov − δ` it is stopped.
    #[test]
    fn gate_at_witness_separation_passes_a_pushed_part_only_above_phi_cov() {
        let dt = 1.0 / 240.0;
        let r = 5.0;
        let convex: Vec<PartDef> = catalogue()
            .into_iter()
            .filter(|d| d.polygon.is_convex())
            .collect();
        assert!(convex.len() >= 5);
        for d in &convex {
            let cov = coverage_diameter(&d.polygon).unwrap();
            let phi = cov.phi_cov;
            let [a, b] = cov.witness;
            // Turn the part so the witness segment lies along x; the push is along +y.
            let ang = -(b - a).y.atan2((b - a).x);
            let turned = d.polygon.transformed(&Pose::new(0.0, 0.0, ang));
            let (lo, hi) = turned.aabb();
            let pose = Pose::new(-0.5 * (lo.x + hi.x), -hi.y - 2.0 * r, ang);
            for (delta, passes) in [(0.04 * phi, true), (-0.1 * phi, false)] {
                let world = world_with(vec![d.clone()], vec![]);
                let mut sim = SimWorld::new(&world, dt).unwrap();
                let part = sim.add_part(&d.name, d, pose).unwrap();
                let half = 0.5 * (phi + delta) + r;
                sim.add_robot(pt(-half, 0.0), r, 0.0);
                sim.add_robot(pt(half, 0.0), r, 0.0);
                sim.set_push(part, Some(Vector::new(0.0, 1.5 * 0.3 * 9810.0)));
                for _ in 0..240 * 2 {
                    sim.step().unwrap();
                }
                let poly = sim.part_world_polygon(part);
                let beyond = poly.vertices().iter().all(|v| v.y > r);
                assert_eq!(beyond, passes, "{} with δ = {delta}", d.name);
            }
        }
    }
}
