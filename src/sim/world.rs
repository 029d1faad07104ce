//! Building and stepping the Rapier world.

use super::convert::{pose_to_rapier, pt_to_rapier, vec_from_rapier, vec_to_rapier};
use super::support_friction::SupportFriction;
use crate::geometry::{
    angle_diff, convex_decomposition, point_segment_distance, Point, Polygon, Pose, Vector,
};
use crate::scenario::{Combine, PartDef, World};
use crate::sensing::scene::Scene;
use rapier2d_f64::prelude as rp;

/// Why a world could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The timestep is not a positive finite number.
    #[error("timestep {0} must be a finite number > 0")]
    BadTimestep(f64),
    /// Two placed parts have the same instance name.
    #[error("a part named `{0}` is already placed")]
    DuplicatePart(String),
    /// A placed part overlaps a fence or another part.
    #[error("part `{part}` placed at {pose} overlaps {other}")]
    Overlap {
        /// The part being placed.
        part: String,
        /// Its pose.
        pose: Pose,
        /// What it overlaps.
        other: String,
    },
    /// A placed part's centre of mass lies off the table (the first step would fault).
    #[error("part `{part}` placed at {pose} has its centre of mass off the table")]
    OffTable {
        /// The part being placed.
        part: String,
        /// Its pose.
        pose: Pose,
    },
    /// A name does not exist in the world.
    #[error("no {kind} named `{name}` in the world")]
    Unknown {
        /// "part", "pusher", "fence".
        kind: &'static str,
        /// The name.
        name: String,
    },
}

/// Something went wrong during a run: the scenario stops, the log records it, exit 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimFault {
    /// A body's state became NaN or infinite.
    #[error("part `{part}` has a non-finite state at t = {t:.4} s")]
    NonFinite {
        /// The part.
        part: String,
        /// Simulation time.
        t: f64,
    },
    /// A part's centre of mass left the table.
    #[error("part `{part}` left the table at t = {t:.4} s")]
    LeftTable {
        /// The part.
        part: String,
        /// Simulation time.
        t: f64,
    },
    /// A part's centre of mass crossed a fence's working face.
    #[error("part `{part}` passed through fence `{fence}` at t = {t:.4} s")]
    Tunnelled {
        /// The part.
        part: String,
        /// The fence.
        fence: String,
        /// Simulation time.
        t: f64,
    },
}

/// A dynamic part in the world.
#[derive(Clone, Debug)]
pub struct SimPart {
    /// Instance name (unique in the run).
    pub name: String,
    /// Name of its definition in the world file.
    pub def: String,
    /// Polygon in the part's own frame.
    pub polygon: Polygon,
    /// Centre of mass in the part's own frame (the true polygon's area centroid).
    pub com_local: Point,
    /// Mass.
    pub mass: f64,
    /// Moment of inertia about the centre of mass.
    pub inertia: f64,
    /// A constant in-plane acceleration applied as a force (the tilted tray), if any.
    pub push: Option<Vector>,
    handle: rp::RigidBodyHandle,
    friction: SupportFriction,
    theta: f64,
    raw_angle: f64,
    fence_side: Vec<f64>,
    extra_force: Vector,
    extra_torque: f64,
    /// Radius about the centre of mass, the scale of rest detection.
    radius: f64,
}

struct SimFence {
    name: String,
    from: Point,
    to: Point,
    handle: Option<rp::RigidBodyHandle>,
}

/// A kinematic disc robot.
#[derive(Clone, Debug)]
struct SimRobot {
    radius: f64,
    handle: rp::RigidBodyHandle,
}

struct SimPusher {
    name: String,
    polygon: Polygon,
    handle: rp::RigidBodyHandle,
}

/// The live Rapier world of a run.
pub struct SimWorld {
    phys: rp::PhysicsWorld,
    /// Parts, in placement order.
    pub parts: Vec<SimPart>,
    fences: Vec<SimFence>,
    pushers: Vec<SimPusher>,
    robots: Vec<SimRobot>,
    conveyors: Vec<crate::scenario::ConveyorDef>,
    mu_table: f64,
    gravity: f64,
    bounds: Option<(Point, Point)>,
    /// Cone-sensor sites and probe homes, with what to call them: no part may cover one.
    sites: Vec<(String, Point)>,
    dt: f64,
    steps: u64,
    rest: Rest,
}

/// Rest detection: the whole world's step is skipped while nothing in it moves.
///
/// After every real step each part's motion is bounded by the largest displacement of any of its
/// points, both from where it stood when it last started standing still (|Δc| + r·|Δθ|, with r
/// its radius about the centre of mass) and over one step at its current velocities
/// ((|v| + r·|ω|)·dt). When both stay at or below [`REST_DISPLACEMENT`] × r for every part for
/// [`REST_TIME`] seconds, while every kinematic body (robot, pusher, movable fence) stands
/// still, the world is at rest: the state is a fixed point of the step, and further steps only
/// advance the clock. Measuring from the window's start rather than step by step keeps a slow
/// steady drift (a part carried by a slow belt, say) from passing for rest. Any change of input ends the
/// rest before the next step runs: a new push, a disturbance, a kinematic velocity, an added
/// part or robot. Like sleeping in Box2D or Rapier, but for the world as a whole, so that a
/// part at rest is never left asleep while something else moves towards it.
#[derive(Clone, Debug)]
struct Rest {
    enabled: bool,
    /// Consecutive quiet steps so far.
    quiet: usize,
    asleep: bool,
    /// Each part's pose when the current quiet window began.
    anchor: Vec<Pose>,
    /// Each part's push when the world came to rest.
    pushes: Vec<Option<Vector>>,
}

/// Largest displacement of a part's points, as a fraction of the part's radius, that still
/// counts as standing still (see [`Rest`]). Rapier's position correction keeps a part
/// that has stopped against a fence creeping out of the fence for a while after its velocity is
/// zero, by a geometrically shrinking amount; at 1e-6 r per step what is left of that creep is
/// a few 1e-6 r in all, three orders below the 1e-3 r to which resting poses are compared with
/// the analytic ones (docs/feeding.md, "Speed").
pub const REST_DISPLACEMENT: f64 = 1e-5;

/// How long (s) every part must stand still before the world is put to rest.
pub const REST_TIME: f64 = 0.1;

fn rule(c: Combine) -> rp::CoefficientCombineRule {
    match c {
        Combine::Min => rp::CoefficientCombineRule::Min,
        Combine::Max => rp::CoefficientCombineRule::Max,
        Combine::Average => rp::CoefficientCombineRule::Average,
        Combine::Multiply => rp::CoefficientCombineRule::Multiply,
    }
}

/// An end of a fence closer than this fraction of its thickness to another fence is a joint.
const JOINT_TOL: f64 = 1e-6;

/// Rapier substeps per step (its `num_solver_iterations`). The solver's cost grows with them
/// (one part in the corner: 2 substeps step 1.9 times as fast as 8), and 2 are enough for the
/// corner drops to end on the analytic poses (docs/feeding.md, "Speed").
const SUBSTEPS: usize = 2;

impl SimWorld {
    /// Builds the static part of a world (table, fences, pushers, conveyors) with timestep `dt`.
    /// Parts are added with [`SimWorld::add_part`].
    pub fn new(world: &World, dt: f64) -> Result<SimWorld, SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::BadTimestep(dt));
        }
        let mut phys = rp::PhysicsWorld::new();
        phys.gravity = rp::Vector::ZERO;
        phys.integration_parameters.dt = dt;
        // Contacts are tuned in metres by default; scale tolerances to the parts' size.
        let scale = world
            .parts
            .iter()
            .map(|p| p.polygon.radius_about_centroid())
            .fold(0.0, f64::max);
        if scale > 0.0 {
            phys.integration_parameters.length_unit = scale;
        }
        // Rapier's default penetration slop (0.5% of the length unit) shifts resting poses by
        // a visible fraction of a millimetre on millimetre parts; stable poses are compared to
        // analytic ones at 1e-3 of the part size, so keep the slop well below that.
        phys.integration_parameters.normalized_allowed_linear_error = 2e-5;
        // Stiffer contacts than Rapier's game-oriented defaults (30/60 Hz): a part pressed into
        // the corner by a tray's push would otherwise sink tenths of a millimetre into the walls.
        // The natural frequency must stay well under the step rate (240 Hz) for stability.
        phys.integration_parameters
            .contact_softness
            .natural_frequency = 120.0;
        phys.integration_parameters
            .static_contact_softness
            .natural_frequency = 120.0;
        phys.integration_parameters.num_solver_iterations = SUBSTEPS;
        // Rapier recycles a contact pair's points while the pair moves less than 5% of the
        // length unit. A part pivoting slowly about the corner vertex then keeps a stale contact
        // and stops about 1e-3 rad short of the breakpoint where its edge lies flush; full
        // contact determination every step costs time but ends on the analytic pose.
        phys.integration_parameters.contact_recycling = false;
        let mut fences = Vec::new();
        for (i, f) in world.fences.iter().enumerate() {
            // The wall behind the working face is a trapezoid that widens by `thickness` past
            // each free end, so that the face keeps its length. At a joint (an end that meets
            // another fence) the face itself runs on by `thickness`, into the other fence's wall.
            // Tapering there instead would leave the two walls meeting along a seam through the
            // corner, and a part vertex pressed into the corner would be inside whichever wall
            // is nearer across the seam, with a contact normal along the seam, perpendicular to
            // the push: it sinks into the corner and tilts the part off its stable pose.
            let d = (f.to - f.from).normalize();
            let right = Vector::new(d.y, -d.x);
            let t = f.thickness;
            // Only where the run-on lies behind the other fence, out of the parts' reach.
            let joint = |p: &Point, run_on: &Point| {
                world.fences.iter().enumerate().any(|(j, g)| {
                    j != i
                        && point_segment_distance(p, &g.from, &g.to) <= JOINT_TOL * t
                        && side_of(&g.from, &g.to, run_on) < 0.0
                })
            };
            let from = match f.from - d * t {
                q if joint(&f.from, &q) => q,
                _ => f.from,
            };
            let to = match f.to + d * t {
                q if joint(&f.to, &q) => q,
                _ => f.to,
            };
            let wall = [from, to, to + right * t + d * t, from + right * t - d * t];
            let body = if f.movable {
                rp::RigidBodyBuilder::kinematic_velocity_based()
            } else {
                rp::RigidBodyBuilder::fixed()
            }
            .build();
            let h = phys.bodies.insert(body);
            let pts: Vec<rp::Vector> = wall.iter().map(pt_to_rapier).collect();
            let col = rp::ColliderBuilder::convex_hull(&pts)
                .expect("a fence wall has area")
                .friction(f.friction)
                .friction_combine_rule(rule(f.combine))
                .restitution(0.0)
                .build();
            phys.colliders.insert_with_parent(col, h, &mut phys.bodies);
            fences.push(SimFence {
                name: f.name.clone(),
                from: f.from,
                to: f.to,
                handle: f.movable.then_some(h),
            });
        }
        let mut pushers = Vec::new();
        for p in &world.pushers {
            let body = rp::RigidBodyBuilder::kinematic_velocity_based()
                .pose(pose_to_rapier(&p.pose))
                .build();
            let h = phys.bodies.insert(body);
            let pts: Vec<rp::Vector> = p.polygon.vertices().iter().map(pt_to_rapier).collect();
            let col = rp::ColliderBuilder::convex_hull(&pts)
                .expect("a validated convex polygon has a hull")
                .friction(p.friction)
                .friction_combine_rule(rule(p.combine))
                .build();
            phys.colliders.insert_with_parent(col, h, &mut phys.bodies);
            pushers.push(SimPusher {
                name: p.name.clone(),
                polygon: p.polygon.clone(),
                handle: h,
            });
        }
        Ok(SimWorld {
            phys,
            parts: Vec::new(),
            fences,
            pushers,
            robots: Vec::new(),
            conveyors: world.conveyors.clone(),
            mu_table: world.table.friction,
            gravity: world.gravity,
            bounds: world.table.bounds,
            sites: world
                .cone_sensors
                .iter()
                .map(|c| (format!("the site of cone sensor `{}`", c.name), c.site))
                .chain(
                    world
                        .probes
                        .iter()
                        .map(|p| (format!("the home of probe `{}`", p.name), p.home)),
                )
                .collect(),
            dt,
            steps: 0,
            rest: Rest {
                enabled: true,
                quiet: 0,
                asleep: false,
                anchor: Vec::new(),
                pushes: Vec::new(),
            },
        })
    }

    /// Places a dynamic part. Its collider is the polygon (convex) or a convex decomposition of
    /// it (non-convex); its mass properties are those of the true polygon (area centroid,
    /// polar moment) at the definition's density. Rapier's own sleeping is off; the world as a
    /// whole rests instead (see [`REST_DISPLACEMENT`]).
    pub fn add_part(&mut self, name: &str, def: &PartDef, pose: Pose) -> Result<usize, SimError> {
        if self.parts.iter().any(|p| p.name == name) {
            return Err(SimError::DuplicatePart(name.into()));
        }
        let placed = def.polygon.transformed(&pose);
        if let Some((lo, hi)) = self.bounds {
            let c = pose.apply(&def.polygon.centroid());
            if !(c.x >= lo.x && c.y >= lo.y && c.x <= hi.x && c.y <= hi.y) {
                return Err(SimError::OffTable {
                    part: name.into(),
                    pose,
                });
            }
        }
        for (what, at) in &self.sites {
            if placed.containment(at) != crate::geometry::Containment::Outside {
                return Err(SimError::Overlap {
                    part: name.into(),
                    pose,
                    other: format!("{what} at ({}, {})", at.x, at.y),
                });
            }
        }
        for f in &self.fences {
            if segment_hits_polygon(&f.from, &f.to, &placed) {
                return Err(SimError::Overlap {
                    part: name.into(),
                    pose,
                    other: format!("fence `{}`", f.name),
                });
            }
        }
        for p in &self.parts {
            if self.part_polygon(p).intersects(&placed) {
                return Err(SimError::Overlap {
                    part: name.into(),
                    pose,
                    other: format!("part `{}`", p.name),
                });
            }
        }
        for p in &self.pushers {
            let pp = p
                .polygon
                .transformed(&pose_from_rapier(self.phys.bodies[p.handle].position()));
            if pp.intersects(&placed) {
                return Err(SimError::Overlap {
                    part: name.into(),
                    pose,
                    other: format!("pusher `{}`", p.name),
                });
            }
        }
        let com = def.polygon.centroid();
        let area = def.polygon.area();
        let mass = def.density * area;
        let inertia = def.density * def.polygon.polar_moment_about_centroid();
        let body = rp::RigidBodyBuilder::dynamic()
            .pose(pose_to_rapier(&pose))
            .can_sleep(false)
            .ccd_enabled(true)
            .additional_mass_properties(rp::MassProperties::new(pt_to_rapier(&com), mass, inertia))
            .build();
        let h = self.phys.bodies.insert(body);
        let pieces = convex_decomposition(&def.polygon);
        let builder = if pieces.len() == 1 {
            let pts: Vec<rp::Vector> = pieces[0].iter().map(pt_to_rapier).collect();
            rp::ColliderBuilder::convex_hull(&pts).expect("a valid polygon has a hull")
        } else {
            let shapes = pieces
                .iter()
                .map(|piece| {
                    let pts: Vec<rp::Vector> = piece.iter().map(pt_to_rapier).collect();
                    (
                        rp::Pose::IDENTITY,
                        rp::SharedShape::convex_polyline(pts).expect("convex piece"),
                    )
                })
                .collect();
            rp::ColliderBuilder::compound(shapes)
        };
        let col = builder
            .density(0.0)
            .friction(def.friction)
            .restitution(def.restitution)
            .build();
        self.phys
            .colliders
            .insert_with_parent(col, h, &mut self.phys.bodies);
        let com_world = pose.apply(&com);
        let fence_side = self
            .fences
            .iter()
            .map(|f| side_of(&f.from, &f.to, &com_world))
            .collect();
        self.parts.push(SimPart {
            name: name.into(),
            def: def.name.clone(),
            polygon: def.polygon.clone(),
            com_local: com,
            mass,
            inertia,
            push: None,
            handle: h,
            friction: SupportFriction::new(&def.polygon, &com, 96),
            theta: pose.theta,
            raw_angle: pose.theta,
            fence_side,
            extra_force: Vector::zeros(),
            extra_torque: 0.0,
            radius: def.polygon.radius_about_centroid(),
        });
        self.rest.anchor.push(pose);
        self.wake();
        Ok(self.parts.len() - 1)
    }

    /// Index of the part with instance name `name`.
    pub fn part_index(&self, name: &str) -> Option<usize> {
        self.parts.iter().position(|p| p.name == name)
    }

    /// The part's pose, with `theta` unwrapped (continuous over the run).
    pub fn part_pose(&self, i: usize) -> Pose {
        let p = &self.parts[i];
        let t = self.phys.bodies[p.handle].translation();
        Pose::new(t.x, t.y, p.theta)
    }

    /// The part's polygon in world coordinates.
    pub fn part_world_polygon(&self, i: usize) -> Polygon {
        self.part_polygon(&self.parts[i])
    }

    fn part_polygon(&self, p: &SimPart) -> Polygon {
        let t = self.phys.bodies[p.handle].translation();
        p.polygon.transformed(&Pose::new(t.x, t.y, p.theta))
    }

    /// The part's centre of mass in world coordinates.
    pub fn part_com(&self, i: usize) -> Point {
        self.part_pose(i).apply(&self.parts[i].com_local)
    }

    /// Linear velocity of the centre of mass and angular velocity.
    pub fn part_velocity(&self, i: usize) -> (Vector, f64) {
        let b = &self.phys.bodies[self.parts[i].handle];
        (vec_from_rapier(b.linvel()), b.angvel())
    }

    /// Sets or clears the constant in-plane push (an acceleration: force = mass × accel).
    pub fn set_push(&mut self, i: usize, accel: Option<Vector>) {
        self.parts[i].push = accel;
    }

    /// Adds a force (through the centre of mass) and torque for the next step only.
    pub fn disturb(&mut self, i: usize, force: Vector, torque: f64) {
        self.parts[i].extra_force += force;
        self.parts[i].extra_torque += torque;
    }

    /// Sets a pusher's (or a movable fence's) velocity; it keeps it until set again.
    pub fn set_kinematic_velocity(
        &mut self,
        name: &str,
        v: Vector,
        omega: f64,
    ) -> Result<(), SimError> {
        let h = self
            .pushers
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.handle)
            .or_else(|| {
                self.fences
                    .iter()
                    .find(|f| f.name == name)
                    .and_then(|f| f.handle)
            })
            .ok_or_else(|| SimError::Unknown {
                kind: "pusher or movable fence",
                name: name.into(),
            })?;
        let b = &mut self.phys.bodies[h];
        b.set_linvel(vec_to_rapier(&v), true);
        b.set_angvel(omega, true);
        Ok(())
    }

    /// Adds a kinematic disc robot (velocity-driven) of `radius` at `centre`, with contact
    /// `friction` (combine rule min). Returns its index.
    pub fn add_robot(&mut self, centre: Point, radius: f64, friction: f64) -> usize {
        let body = rp::RigidBodyBuilder::kinematic_velocity_based()
            .translation(pt_to_rapier(&centre))
            .build();
        let h = self.phys.bodies.insert(body);
        let col = rp::ColliderBuilder::ball(radius)
            .friction(friction)
            .friction_combine_rule(rp::CoefficientCombineRule::Min)
            .build();
        self.phys
            .colliders
            .insert_with_parent(col, h, &mut self.phys.bodies);
        self.robots.push(SimRobot { radius, handle: h });
        self.wake();
        self.robots.len() - 1
    }

    /// Sets robot `i`'s velocity for the following steps.
    pub fn set_robot_velocity(&mut self, i: usize, v: Vector) {
        let h = self.robots[i].handle;
        self.phys.bodies[h].set_linvel(vec_to_rapier(&v), true);
    }

    /// Centres of every robot, in the order added.
    pub fn robot_centres(&self) -> Vec<Point> {
        self.robots
            .iter()
            .map(|r| {
                let t = self.phys.bodies[r.handle].translation();
                Point::new(t.x, t.y)
            })
            .collect()
    }

    /// Radius of robot `i`.
    pub fn robot_radius(&self, i: usize) -> f64 {
        self.robots[i].radius
    }

    /// Number of robots.
    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    /// Pushers' world polygons, with names, in world-file order.
    pub fn pusher_polygons(&self) -> Vec<(String, Polygon)> {
        self.pushers
            .iter()
            .map(|p| {
                (
                    p.name.clone(),
                    p.polygon
                        .transformed(&pose_from_rapier(self.phys.bodies[p.handle].position())),
                )
            })
            .collect()
    }

    /// A pusher's current pose.
    pub fn pusher_pose(&self, name: &str) -> Option<Pose> {
        self.pushers
            .iter()
            .find(|p| p.name == name)
            .map(|p| pose_from_rapier(self.phys.bodies[p.handle].position()))
    }

    /// Fences' current working faces (movable fences move).
    pub fn fence_segments(&self) -> Vec<(String, Point, Point)> {
        self.fences
            .iter()
            .map(|f| match f.handle {
                // A movable fence's body starts at the identity: its pose is its displacement.
                Some(h) => {
                    let p = pose_from_rapier(self.phys.bodies[h].position());
                    (f.name.clone(), p.apply(&f.from), p.apply(&f.to))
                }
                None => (f.name.clone(), f.from, f.to),
            })
            .collect()
    }

    /// Turns rest detection (see [`REST_DISPLACEMENT`]) on or off; it is on by default. Off,
    /// every step runs Rapier, which is what a comparison of the two needs.
    pub fn set_rest_detection(&mut self, on: bool) {
        self.rest.enabled = on;
        self.wake();
    }

    /// Whether the world is at rest: every part has stood still for [`REST_TIME`] and nothing
    /// has changed since, so that steps only advance the clock.
    pub fn at_rest(&self) -> bool {
        self.rest.asleep
    }

    fn wake(&mut self) {
        self.rest.quiet = 0;
        self.rest.asleep = false;
    }

    /// Whether anything an input can change has changed since the world came to rest: a push,
    /// a pending disturbance, a kinematic body's velocity.
    fn inputs_changed(&self) -> bool {
        self.parts
            .iter()
            .zip(&self.rest.pushes)
            .any(|(p, q)| p.push != *q || p.extra_force != Vector::zeros() || p.extra_torque != 0.0)
            || self.kinematic_moving()
    }

    fn kinematic_moving(&self) -> bool {
        let moving = |h: rp::RigidBodyHandle| {
            let b = &self.phys.bodies[h];
            b.linvel() != rp::Vector::ZERO || b.angvel() != 0.0
        };
        self.robots.iter().any(|r| moving(r.handle))
            || self.pushers.iter().any(|p| moving(p.handle))
            || self.fences.iter().filter_map(|f| f.handle).any(moving)
    }

    /// After a real step: counts quiet steps and puts the world to rest after [`REST_TIME`].
    fn update_rest(&mut self) {
        if !self.rest.enabled {
            return;
        }
        let quiet = !self.kinematic_moving() && (0..self.parts.len()).all(|k| self.stands_still(k));
        if quiet {
            self.rest.quiet += 1;
        } else {
            self.rest.quiet = 0;
            for k in 0..self.parts.len() {
                self.rest.anchor[k] = self.part_pose(k);
            }
        }
        if self.rest.quiet as f64 * self.dt >= REST_TIME {
            self.rest.asleep = true;
            self.rest.pushes = self.parts.iter().map(|p| p.push).collect();
        }
    }

    /// Whether part k has stayed within [`REST_DISPLACEMENT`] of where the quiet window began,
    /// and would over one more step at its velocities.
    fn stands_still(&self, k: usize) -> bool {
        let (pose, (v, w)) = (self.part_pose(k), self.part_velocity(k));
        let p = &self.parts[k];
        let from = self.rest.anchor[k];
        let r = p.radius;
        let moved = (pose.apply(&p.com_local) - from.apply(&p.com_local)).norm()
            + r * (pose.theta - from.theta).abs();
        let speed = (v.norm() + r * w.abs()) * self.dt;
        moved.max(speed) <= REST_DISPLACEMENT * r
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// The timestep (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    fn belt_velocity(&self, p: &Point) -> Vector {
        for c in &self.conveyors {
            if p.x >= c.min.x && p.x <= c.max.x && p.y >= c.min.y && p.y <= c.max.y {
                return c.velocity;
            }
        }
        Vector::zeros()
    }

    /// Advances one timestep: applies pushes, disturbances and support friction, steps Rapier,
    /// then checks every part for a non-finite state, leaving the table, or passing a fence.
    pub fn step(&mut self) -> Result<(), SimFault> {
        if self.rest.asleep {
            if !self.inputs_changed() {
                self.steps += 1;
                return Ok(());
            }
            self.wake();
        }
        let t = self.time();
        for p in &mut self.parts {
            let ext = p.push.map_or(Vector::zeros(), |a| a * p.mass) + p.extra_force;
            // A load whose magnitude overflows makes Rapier's velocity non-finite, which it
            // then resets to rest without a word; stop the run instead of freezing the part.
            if !(ext.norm().is_finite() && p.extra_torque.is_finite()) {
                return Err(SimFault::NonFinite {
                    part: p.name.clone(),
                    t,
                });
            }
            let b = &mut self.phys.bodies[p.handle];
            b.reset_forces(true);
            b.reset_torques(true);
            b.add_force(vec_to_rapier(&ext), true);
            b.add_torque(p.extra_torque, true);
            p.extra_force = Vector::zeros();
            p.extra_torque = 0.0;
        }
        self.phys.step();
        self.steps += 1;
        let t = self.time();
        // Checked before support friction too: a speed whose square overflows would be read
        // by the friction model as "stopped", and the part would silently freeze in place.
        self.check_finite(t)?;
        self.apply_support_friction();
        self.check_finite(t)?;
        for k in 0..self.parts.len() {
            let raw = self.phys.bodies[self.parts[k].handle].rotation().angle();
            let p = &mut self.parts[k];
            p.theta += angle_diff(raw, p.raw_angle);
            p.raw_angle = raw;
            let com = self.part_com(k);
            // Fences first: a part driven through a fence and off the table in one step passed
            // the fence (which lies on the table) before it left.
            for (fi, f) in self.fences.iter().enumerate() {
                let s = side_of(&f.from, &f.to, &com);
                let was = self.parts[k].fence_side[fi];
                if was > 0.0 && s < 0.0 && within_extent(&f.from, &f.to, &com) {
                    return Err(SimFault::Tunnelled {
                        part: self.parts[k].name.clone(),
                        fence: f.name.clone(),
                        t,
                    });
                }
                self.parts[k].fence_side[fi] = s;
            }
            if let Some((lo, hi)) = self.bounds {
                if com.x < lo.x || com.y < lo.y || com.x > hi.x || com.y > hi.y {
                    return Err(SimFault::LeftTable {
                        part: self.parts[k].name.clone(),
                        t,
                    });
                }
            }
        }
        self.update_rest();
        Ok(())
    }

    /// A part whose pose or velocity is NaN or infinite, or whose speed overflows.
    fn check_finite(&self, t: f64) -> Result<(), SimFault> {
        for p in &self.parts {
            let b = &self.phys.bodies[p.handle];
            let (tr, lv) = (b.translation(), b.linvel());
            if !(b.rotation().angle().is_finite()
                && tr.x.is_finite()
                && tr.y.is_finite()
                && lv.length().is_finite()
                && b.angvel().is_finite())
            {
                return Err(SimFault::NonFinite {
                    part: p.name.clone(),
                    t,
                });
            }
        }
        Ok(())
    }

    fn apply_support_friction(&mut self) {
        let (mu, g, dt) = (self.mu_table, self.gravity, self.dt);
        for k in 0..self.parts.len() {
            let (v, omega) = self.part_velocity(k);
            let p = &self.parts[k];
            let t = self.phys.bodies[p.handle].translation();
            let raw = self.phys.bodies[p.handle].rotation().angle();
            let pose = Pose::new(t.x, t.y, raw);
            let com = pose.apply(&p.com_local);
            let belt = |q: &Point| self.belt_velocity(q);
            let (v2, w2) = p
                .friction
                .apply(mu, g, p.mass, p.inertia, dt, &com, raw, &v, omega, &belt);
            // Rapier has already integrated the pose with the velocity before friction acted;
            // undo that part of the motion, so that the friction impulse acts before the position
            // update (semi-implicit Euler, as if friction were inside the solver). Without this a
            // part held by static friction creeps by a·dt² every step.
            // Rapier advanced the pose over `n` substeps whose velocity ramped from the
            // previous step's to `v`: the share of the final velocity in that motion is
            // (n + 1) / 2n for a steady push.
            let share = (SUBSTEPS + 1) as f64 / (2 * SUBSTEPS) as f64;
            let (dv, dw) = ((v2 - v) * share, (w2 - omega) * share);
            let theta = raw + dw * dt;
            let com2 = com + dv * dt;
            let origin = com2 - Pose::new(0.0, 0.0, theta).rotate(&p.com_local.coords);
            let h = p.handle;
            let b = &mut self.phys.bodies[h];
            b.set_position(pose_to_rapier(&Pose::new(origin.x, origin.y, theta)), true);
            b.set_linvel(vec_to_rapier(&v2), true);
            b.set_angvel(w2, true);
        }
    }

    /// Poses of every body worth logging (parts, pushers, then movable fences, whose poses are
    /// their displacements from where the world file puts them), in a fixed order.
    pub fn body_poses(&self) -> Vec<(String, Pose)> {
        let mut v: Vec<(String, Pose)> = (0..self.parts.len())
            .map(|i| (self.parts[i].name.clone(), self.part_pose(i)))
            .collect();
        for p in &self.pushers {
            v.push((
                p.name.clone(),
                pose_from_rapier(self.phys.bodies[p.handle].position()),
            ));
        }
        for f in &self.fences {
            if let Some(h) = f.handle {
                v.push((
                    f.name.clone(),
                    pose_from_rapier(self.phys.bodies[h].position()),
                ));
            }
        }
        v
    }
}

impl Scene for SimWorld {
    fn part_polygons(&self) -> Vec<Polygon> {
        (0..self.parts.len())
            .map(|i| self.part_world_polygon(i))
            .collect()
    }
}

fn pose_from_rapier(p: &rp::Pose) -> Pose {
    Pose::new(p.translation.x, p.translation.y, p.rotation.angle())
}

/// Signed distance-like side test: > 0 when `p` is left of `a → b`.
fn side_of(a: &Point, b: &Point, p: &Point) -> f64 {
    crate::geometry::predicates::orient2d(a, b, p)
}

fn within_extent(a: &Point, b: &Point, p: &Point) -> bool {
    let d = b - a;
    let t = (p - a).dot(&d) / d.norm_squared();
    (0.0..=1.0).contains(&t)
}

fn segment_hits_polygon(a: &Point, b: &Point, poly: &Polygon) -> bool {
    if poly.containment(a) == crate::geometry::Containment::Inside
        || poly.containment(b) == crate::geometry::Containment::Inside
    {
        return true;
    }
    poly.edges().any(|(c, d)| {
        use crate::geometry::predicates::{orientation, Orientation};
        // Proper crossing only: touching a fence face is a valid placement.
        let o1 = orientation(a, b, &c);
        let o2 = orientation(a, b, &d);
        let o3 = orientation(&c, &d, a);
        let o4 = orientation(&c, &d, b);
        o1 != o2
            && o3 != o4
            && o1 != Orientation::Collinear
            && o2 != Orientation::Collinear
            && o3 != Orientation::Collinear
            && o4 != Orientation::Collinear
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{load_world, ConveyorDef};
    use rand::{Rng, SeedableRng};
    use std::path::Path;

    fn corner() -> World {
        load_world(&Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/corner.toml"))
            .expect("the corner world loads")
    }

    const DT: f64 = 1.0 / 240.0;

    /// `def` dropped at `pose` and pushed at 45° into the corner for `steps` steps, with rest
    /// detection on or off.
    fn pushed(world: &World, def: &PartDef, pose: Pose, steps: usize, rest: bool) -> SimWorld {
        let mut sim = SimWorld::new(world, DT).unwrap();
        sim.set_rest_detection(rest);
        sim.add_part("p", def, pose).unwrap();
        sim.set_push(0, Some(Vector::new(-1.0, -1.0).normalize() * 4000.0));
        for _ in 0..steps {
            sim.step().unwrap();
        }
        sim
    }

    /// The oracle is Rapier itself: every part of the corner world, dropped at random poses and
    /// pushed into the corner, ends at rest within 1e-3 of its size and 1e-3 rad (the tolerance
    /// to which resting poses are matched with the analytic ones) of where the same run with
    /// every step simulated leaves it. Most differ by a few 1e-6 or less; the largest gaps, about
    /// 1.7e-4, come from the simulated run: its position correction can jump a part that has
    /// stood still for a second (docs/feeding.md, "Speed").
    #[test]
    fn resting_leaves_each_part_where_every_step_would() {
        let world = corner();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut rested = 0;
        for def in &world.parts {
            let size = def.polygon.radius_about_centroid();
            for _ in 0..3 {
                let theta = rng.random_range(0.0..std::f64::consts::TAU);
                let c = Pose::new(0.0, 0.0, theta).apply(&def.polygon.centroid());
                let at = 3.0 * size;
                let pose = Pose::new(at - c.x, at - c.y, theta);
                let a = pushed(&world, def, pose, 720, true);
                let b = pushed(&world, def, pose, 720, false);
                assert!(!b.at_rest(), "rest detection off never rests");
                rested += usize::from(a.at_rest());
                let (pa, pb) = (a.part_pose(0), b.part_pose(0));
                assert!(
                    (pa.x - pb.x).hypot(pa.y - pb.y) <= 1e-3 * size
                        && (pa.theta - pb.theta).abs() <= 1e-3,
                    "{}: rested at {pa}, every step gives {pb}",
                    def.name
                );
                assert_eq!(a.steps(), b.steps());
            }
        }
        // A part that rocks on into a later pose would not rest in 3 s; most do.
        assert!(rested >= 2 * 3 * world.parts.len() / 3, "{rested} rested");
    }

    fn l_bracket_at_rest() -> (World, SimWorld) {
        let world = corner();
        let def = world.part("l_bracket").unwrap().clone();
        let sim = pushed(&world, &def, Pose::new(100.0, 80.0, 0.3), 480, true);
        assert!(
            sim.at_rest(),
            "the L bracket rests in the corner within 2 s"
        );
        (world, sim)
    }

    #[test]
    fn a_new_push_ends_the_rest() {
        let (_, mut sim) = l_bracket_at_rest();
        let before = sim.part_com(0);
        sim.set_push(0, Some(Vector::new(4000.0, 1000.0)));
        sim.step().unwrap();
        assert!(!sim.at_rest());
        for _ in 0..120 {
            sim.step().unwrap();
        }
        let moved = sim.part_com(0) - before;
        assert!(moved.x > 10.0, "moved by {moved:?}");
    }

    #[test]
    fn a_disturbance_ends_the_rest() {
        let (_, mut sim) = l_bracket_at_rest();
        let before = sim.part_pose(0);
        let m = sim.parts[0].mass;
        // A kick away from both fences, far beyond what table friction stops in one step.
        sim.disturb(0, Vector::new(1.0, 1.0) * (m * 2e5), 0.0);
        sim.step().unwrap();
        assert!(!sim.at_rest());
        let after = sim.part_pose(0);
        assert!(
            after.x - before.x > 1e-3 && after.y - before.y > 1e-3,
            "{before} → {after}"
        );
    }

    /// A robot driven into a resting part moves it: the world does not rest while a kinematic
    /// body moves, even one that starts out of reach.
    #[test]
    fn a_moving_robot_ends_the_rest_and_pushes_the_part() {
        let world = corner();
        let def = world.part("rectangle").unwrap().clone();
        let mut sim = SimWorld::new(&world, DT).unwrap();
        sim.add_part("p", &def, Pose::new(200.0, 200.0, 0.0))
            .unwrap();
        for _ in 0..60 {
            sim.step().unwrap();
        }
        assert!(sim.at_rest(), "a part left alone on the table rests");
        let before = sim.part_com(0);
        let size = def.polygon.radius_about_centroid();
        let r = sim.add_robot(Point::new(before.x + size + 60.0, before.y), 5.0, 0.0);
        assert!(!sim.at_rest(), "a new robot ends the rest");
        sim.set_robot_velocity(r, Vector::new(-100.0, 0.0));
        for _ in 0..480 {
            sim.step().unwrap();
            assert!(!sim.at_rest(), "rested at t = {}", sim.time());
        }
        let moved = before.x - sim.part_com(0).x;
        assert!(moved > 50.0, "moved {moved}");
    }

    /// A part carried by a belt at 2e-4 of its size per second moves about 2e-5 of its size in
    /// a rest window, twice what passes for standing still: it is never put to rest, and
    /// it travels as far as the belt takes it.
    #[test]
    fn a_slow_steady_drift_is_not_rest() {
        let mut world = corner();
        let def = world.part("rectangle").unwrap().clone();
        let size = def.polygon.radius_about_centroid();
        let speed = 2.0 * REST_DISPLACEMENT / REST_TIME * size;
        world.conveyors.push(ConveyorDef {
            name: "slow".into(),
            min: Point::new(-20.0, -20.0),
            max: Point::new(400.0, 400.0),
            velocity: Vector::new(speed, 0.0),
        });
        let mut sim = SimWorld::new(&world, DT).unwrap();
        sim.add_part("p", &def, Pose::new(150.0, 150.0, 0.0))
            .unwrap();
        let before = sim.part_com(0);
        for _ in 0..2400 {
            sim.step().unwrap();
            assert!(!sim.at_rest(), "rested at t = {}", sim.time());
        }
        let moved = sim.part_com(0).x - before.x;
        assert!(
            (moved - 10.0 * speed).abs() < 0.1 * 10.0 * speed,
            "moved {moved}"
        );
    }
}
