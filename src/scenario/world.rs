//! World files: parts, table, fences, pushers, conveyors, sensors and robots.
//! Every key is documented in `worlds/README.md`.

use super::source::{FileError, Source};
use super::values::{point, Angle, Num, PoseValue, Pt};
use crate::geometry::{Point, Polygon, PolygonError, Pose};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WorldFile {
    world: WorldMeta,
    #[serde(default)]
    table: Option<TableFile>,
    #[serde(default)]
    part: Vec<PartFile>,
    #[serde(default)]
    fence: Vec<FenceFile>,
    #[serde(default)]
    pusher: Vec<PusherFile>,
    #[serde(default)]
    conveyor: Vec<ConveyorFile>,
    #[serde(default)]
    cone_sensor: Vec<ConeSensorFile>,
    #[serde(default)]
    detector: Vec<DetectorFile>,
    #[serde(default)]
    probe: Vec<ProbeFile>,
    #[serde(default)]
    robots: Option<RobotsFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WorldMeta {
    name: Option<String>,
    #[serde(default = "default_units")]
    units: String,
    gravity: Option<Num>,
    description: Option<String>,
    #[serde(default)]
    parts_from: Vec<Spanned<String>>,
}

fn default_units() -> String {
    "mm".into()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    friction: Option<Num>,
    min: Option<Pt>,
    max: Option<Pt>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartFile {
    name: Spanned<String>,
    vertices: Spanned<Vec<Pt>>,
    density: Option<Num>,
    friction: Option<Num>,
    restitution: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FenceFile {
    name: Spanned<String>,
    from: Pt,
    to: Pt,
    friction: Option<Num>,
    combine: Option<Spanned<String>>,
    thickness: Option<Num>,
    #[serde(default)]
    movable: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PusherFile {
    name: Spanned<String>,
    vertices: Spanned<Vec<Pt>>,
    pose: Option<Spanned<PoseValue>>,
    friction: Option<Num>,
    combine: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConveyorFile {
    name: Spanned<String>,
    min: Pt,
    max: Pt,
    velocity: Pt,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConeSensorFile {
    name: Spanned<String>,
    site: Pt,
    noise: Option<Spanned<Angle>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DetectorFile {
    name: Spanned<String>,
    at: Pt,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProbeFile {
    name: Spanned<String>,
    home: Pt,
    noise: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotsFile {
    radius: Num,
    max_speed: Option<Num>,
    friction: Option<Num>,
    speed_error: Option<Num>,
    max_delay: Option<Num>,
}

/// How the friction coefficients of two touching bodies combine (Rapier's rules).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Combine {
    /// The smaller coefficient: a frictionless fence stays frictionless.
    Min,
    /// The larger coefficient.
    Max,
    /// The mean (Rapier's default).
    Average,
    /// The product.
    Multiply,
}

impl Combine {
    fn parse(s: &str) -> Option<Combine> {
        Some(match s {
            "min" => Combine::Min,
            "max" => Combine::Max,
            "average" => Combine::Average,
            "multiply" => Combine::Multiply,
            _ => return None,
        })
    }
}

/// A part: a simple polygon in its own frame, with material.
#[derive(Clone, Debug)]
pub struct PartDef {
    /// Unique name.
    pub name: String,
    /// The validated polygon (counterclockwise) in the part's own frame.
    pub polygon: Polygon,
    /// Mass per unit area (default 1e-3).
    pub density: f64,
    /// Contact friction with fences, pushers and robots (default 0).
    pub friction: f64,
    /// Restitution (default 0).
    pub restitution: f64,
}

/// A fence: a straight wall whose working face is the segment `from → to`; the wall's body
/// extends `thickness` to the right of that direction, so parts live on its left.
#[derive(Clone, Debug)]
pub struct FenceDef {
    /// Unique name.
    pub name: String,
    /// Start of the working face.
    pub from: Point,
    /// End of the working face.
    pub to: Point,
    /// Contact friction coefficient (default 0).
    pub friction: f64,
    /// How it combines with the part's coefficient (default min).
    pub combine: Combine,
    /// Wall thickness behind the face (default 5 world units).
    pub thickness: f64,
    /// Whether the timeline may move it (a kinematic body) (default false: static).
    pub movable: bool,
}

/// A kinematic pusher: a convex polygon moved by the timeline.
#[derive(Clone, Debug)]
pub struct PusherDef {
    /// Unique name.
    pub name: String,
    /// Its polygon in its own frame.
    pub polygon: Polygon,
    /// Initial pose (default identity).
    pub pose: Pose,
    /// Contact friction (default 0).
    pub friction: f64,
    /// Combine rule (default min).
    pub combine: Combine,
}

/// A conveyor belt: an axis-aligned region of the table that moves at a constant velocity and
/// drags parts on it through support friction.
#[derive(Clone, Debug)]
pub struct ConveyorDef {
    /// Unique name.
    pub name: String,
    /// Lower-left corner of the belt region.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
    /// Belt velocity (world units per second).
    pub velocity: crate::geometry::Vector,
}

/// A cone-view sensor at a fixed exterior site.
#[derive(Clone, Debug)]
pub struct ConeSensorDef {
    /// Unique name.
    pub name: String,
    /// The site (the cone's apex).
    pub site: Point,
    /// Standard deviation of Gaussian angular noise on each ray, radians (default 0).
    pub noise: f64,
}

/// A point detector under the table: covered or not.
#[derive(Clone, Debug)]
pub struct DetectorDef {
    /// Unique name.
    pub name: String,
    /// Where it is.
    pub at: Point,
}

/// A proximity probe carried by a robot finger.
#[derive(Clone, Debug)]
pub struct ProbeDef {
    /// Unique name.
    pub name: String,
    /// Where the finger waits between probes.
    pub home: Point,
    /// Bound on the reading's error (uniform in ±noise; default 0).
    pub noise: f64,
}

/// The disc robots that form cages.
#[derive(Clone, Debug)]
pub struct RobotsDef {
    /// Radius of each disc robot.
    pub radius: f64,
    /// Top speed (world units per second; default 200).
    pub max_speed: f64,
    /// Contact friction (default 0).
    pub friction: f64,
    /// Bound `e` on each robot's actuator error: its speed is its command times a gain factor
    /// drawn (seeded) in `[1 − e, 1 + e]` (default 0.1, must lie in `[0, 1)`).
    pub speed_error: f64,
    /// Bound on each robot's delay in seeing the formation's reference, s: each robot's delay is
    /// drawn (seeded) in `[0, max_delay]` (default 0.2).
    pub max_delay: f64,
}

/// The table: support friction and extent.
#[derive(Clone, Debug)]
pub struct TableDef {
    /// Coulomb coefficient between parts and table (default 0.3).
    pub friction: f64,
    /// Table extent; a part whose centroid leaves it faults the run (default unbounded).
    pub bounds: Option<(Point, Point)>,
}

/// A validated world.
#[derive(Clone, Debug)]
pub struct World {
    /// The file it came from.
    pub path: PathBuf,
    /// Name (default: the file stem).
    pub name: String,
    /// Length unit name (default "mm").
    pub units: String,
    /// Gravity magnitude, world units per s² (default 9810, i.e. mm/s²): the table's normal load.
    pub gravity: f64,
    /// Free text.
    pub description: String,
    /// The table.
    pub table: TableDef,
    /// Parts, in file order.
    pub parts: Vec<PartDef>,
    /// Fences, in file order.
    pub fences: Vec<FenceDef>,
    /// Pushers.
    pub pushers: Vec<PusherDef>,
    /// Conveyors.
    pub conveyors: Vec<ConveyorDef>,
    /// Cone-view sensors.
    pub cone_sensors: Vec<ConeSensorDef>,
    /// Point detectors.
    pub detectors: Vec<DetectorDef>,
    /// Proximity probes.
    pub probes: Vec<ProbeDef>,
    /// Disc robots.
    pub robots: Option<RobotsDef>,
    /// Warnings raised while loading (dropped collinear vertices).
    pub warnings: Vec<String>,
}

impl World {
    /// The part named `name`.
    pub fn part(&self, name: &str) -> Option<&PartDef> {
        self.parts.iter().find(|p| p.name == name)
    }
    /// The fence named `name`.
    pub fn fence(&self, name: &str) -> Option<&FenceDef> {
        self.fences.iter().find(|p| p.name == name)
    }

    /// An open table holding only `part`: this world's gravity, table friction and robots, no
    /// table bounds, fences, pushers, belts or sensors (for trials and benchmarks).
    pub fn single_part(&self, part: &PartDef) -> World {
        World {
            path: self.path.clone(),
            name: format!("{}/{}", self.name, part.name),
            units: self.units.clone(),
            gravity: self.gravity,
            description: String::new(),
            table: TableDef {
                friction: self.table.friction,
                bounds: None,
            },
            parts: vec![part.clone()],
            fences: vec![],
            pushers: vec![],
            conveyors: vec![],
            cone_sensors: vec![],
            detectors: vec![],
            probes: vec![],
            robots: self.robots.clone(),
            warnings: vec![],
        }
    }
}

/// Loads and validates a world file.
pub fn load_world(path: &Path) -> Result<World, FileError> {
    let src = Source::read(path)?;
    world_from_source(&src)
}

/// Validates a world from its text (the path names it in errors).
pub fn world_from_source(src: &Source) -> Result<World, FileError> {
    let f: WorldFile = src.parse()?;
    let mut names: Vec<(String, std::ops::Range<usize>)> = Vec::new();
    let mut warnings = Vec::new();
    let mut parts: Vec<PartDef> = Vec::new();
    for inc in &f.world.parts_from {
        let ipath = src
            .path
            .parent()
            .unwrap_or_else(|| Path::new("."))
            .join(inc.get_ref());
        if ipath.canonicalize().ok() == src.path.canonicalize().ok() {
            return Err(src.error(
                inc.span(),
                "key `world.parts_from`: a world cannot import itself",
            ));
        }
        if !ipath.exists() {
            return Err(src.error(
                inc.span(),
                format!("key `world.parts_from`: {} not found", ipath.display()),
            ));
        }
        let other = load_world(&ipath)?;
        if !other.fences.is_empty() || !other.pushers.is_empty() {
            return Err(src.error(
                inc.span(),
                format!(
                    "key `world.parts_from`: {} must hold only parts",
                    ipath.display()
                ),
            ));
        }
        for p in other.parts {
            if parts.iter().any(|q| q.name == p.name) {
                return Err(src.error(
                    inc.span(),
                    format!(
                        "key `world.parts_from`: part `{}` is imported twice",
                        p.name
                    ),
                ));
            }
            names.push((p.name.clone(), inc.span()));
            parts.push(p);
        }
        warnings.extend(other.warnings);
    }
    let mut unique = |n: &Spanned<String>, what: &str| -> Result<String, FileError> {
        let s = n.get_ref().trim().to_string();
        if s.is_empty() {
            return Err(src.error(
                n.span(),
                format!("key `{what}.name`: a name may not be empty"),
            ));
        }
        if s.contains('#') || s.contains('/') {
            return Err(src.error(
                n.span(),
                format!("key `{what}.name`: `{s}` may not contain `#` or `/`"),
            ));
        }
        if let Some((_, first)) = names.iter().find(|(m, _)| *m == s) {
            let (l, _) = src.line_col(first.start);
            return Err(src.error(
                n.span(),
                format!("key `{what}.name`: `{s}` is already used on line {l}"),
            ));
        }
        names.push((s.clone(), n.span()));
        Ok(s)
    };
    let gravity = opt_positive(src, &f.world.gravity, "world.gravity", 9810.0)?;
    let table = match &f.table {
        None => TableDef {
            friction: 0.3,
            bounds: None,
        },
        Some(t) => {
            let friction = opt_nonneg(src, &t.friction, "table.friction", 0.3)?;
            let bounds = match (&t.min, &t.max) {
                (Some(lo), Some(hi)) => {
                    let (a, b) = (
                        finite_pt(src, lo, "table.min")?,
                        finite_pt(src, hi, "table.max")?,
                    );
                    if !(a.x < b.x && a.y < b.y) {
                        return Err(src.error(
                            hi.span(),
                            "key `table.max`: must exceed table.min in x and y",
                        ));
                    }
                    Some((a, b))
                }
                (None, None) => None,
                (Some(p), None) | (None, Some(p)) => {
                    return Err(
                        src.error(p.span(), "key `table`: give both min and max, or neither")
                    )
                }
            };
            TableDef { friction, bounds }
        }
    };
    for (i, p) in f.part.iter().enumerate() {
        let name = unique(&p.name, &format!("part[{i}]"))?;
        let polygon = polygon_from(
            src,
            &p.vertices,
            &format!("part `{name}`"),
            &format!("part[{i}].vertices"),
            &mut warnings,
        )?;
        parts.push(PartDef {
            name,
            polygon,
            density: opt_positive(src, &p.density, &format!("part[{i}].density"), 1e-3)?,
            friction: opt_nonneg(src, &p.friction, &format!("part[{i}].friction"), 0.0)?,
            restitution: opt_nonneg(src, &p.restitution, &format!("part[{i}].restitution"), 0.0)?,
        });
    }
    let mut fences = Vec::new();
    for (i, fe) in f.fence.iter().enumerate() {
        let name = unique(&fe.name, &format!("fence[{i}]"))?;
        let from = finite_pt(src, &fe.from, &format!("fence[{i}].from"))?;
        let to = finite_pt(src, &fe.to, &format!("fence[{i}].to"))?;
        if from == to {
            return Err(src.error(
                fe.to.span(),
                format!("key `fence[{i}].to`: fence `{name}` has zero length"),
            ));
        }
        fences.push(FenceDef {
            name,
            from,
            to,
            friction: opt_nonneg(src, &fe.friction, &format!("fence[{i}].friction"), 0.0)?,
            combine: combine(src, &fe.combine, &format!("fence[{i}].combine"))?,
            thickness: opt_positive(src, &fe.thickness, &format!("fence[{i}].thickness"), 5.0)?,
            movable: fe.movable,
        });
    }
    let mut pushers = Vec::new();
    for (i, p) in f.pusher.iter().enumerate() {
        let name = unique(&p.name, &format!("pusher[{i}]"))?;
        let polygon = polygon_from(
            src,
            &p.vertices,
            &format!("pusher `{name}`"),
            &format!("pusher[{i}].vertices"),
            &mut warnings,
        )?;
        if let Some(&v) = polygon.reflex_vertices().first() {
            return Err(src.error(
                p.vertices.span(),
                format!("key `pusher[{i}].vertices`: pusher `{name}` must be convex; vertex {v} (stored order) is reflex"),
            ));
        }
        let pose = match &p.pose {
            Some(s) => finite_pose(src, s, &format!("pusher[{i}].pose"))?,
            None => Pose::identity(),
        };
        pushers.push(PusherDef {
            name,
            polygon,
            pose,
            friction: opt_nonneg(src, &p.friction, &format!("pusher[{i}].friction"), 0.0)?,
            combine: combine(src, &p.combine, &format!("pusher[{i}].combine"))?,
        });
    }
    let mut conveyors = Vec::new();
    for (i, c) in f.conveyor.iter().enumerate() {
        let name = unique(&c.name, &format!("conveyor[{i}]"))?;
        let (min, max) = (
            finite_pt(src, &c.min, &format!("conveyor[{i}].min"))?,
            finite_pt(src, &c.max, &format!("conveyor[{i}].max"))?,
        );
        if !(min.x < max.x && min.y < max.y) {
            return Err(src.error(
                c.max.span(),
                format!("key `conveyor[{i}].max`: must exceed conveyor.min in x and y"),
            ));
        }
        let v = finite_pt(src, &c.velocity, &format!("conveyor[{i}].velocity"))?;
        conveyors.push(ConveyorDef {
            name,
            min,
            max,
            velocity: v.coords,
        });
    }
    let mut cone_sensors = Vec::new();
    for (i, c) in f.cone_sensor.iter().enumerate() {
        let name = unique(&c.name, &format!("cone_sensor[{i}]"))?;
        let noise = match &c.noise {
            Some(n) => {
                let v = n.get_ref().0;
                if !(v.is_finite() && v >= 0.0) {
                    return Err(src.error(
                        n.span(),
                        format!("key `cone_sensor[{i}].noise`: must be a finite angle ≥ 0"),
                    ));
                }
                v
            }
            None => 0.0,
        };
        let site = finite_pt(src, &c.site, &format!("cone_sensor[{i}].site"))?;
        cone_sensors.push(ConeSensorDef { name, site, noise });
    }
    let mut detectors = Vec::new();
    for (i, d) in f.detector.iter().enumerate() {
        let name = unique(&d.name, &format!("detector[{i}]"))?;
        detectors.push(DetectorDef {
            name,
            at: finite_pt(src, &d.at, &format!("detector[{i}].at"))?,
        });
    }
    let mut probes = Vec::new();
    for (i, p) in f.probe.iter().enumerate() {
        let name = unique(&p.name, &format!("probe[{i}]"))?;
        probes.push(ProbeDef {
            name,
            home: finite_pt(src, &p.home, &format!("probe[{i}].home"))?,
            noise: opt_nonneg(src, &p.noise, &format!("probe[{i}].noise"), 0.0)?,
        });
    }
    let robots = match &f.robots {
        None => None,
        Some(r) => Some(RobotsDef {
            radius: positive(src, &r.radius, "robots.radius")?,
            max_speed: opt_positive(src, &r.max_speed, "robots.max_speed", 200.0)?,
            friction: opt_nonneg(src, &r.friction, "robots.friction", 0.0)?,
            speed_error: match &r.speed_error {
                Some(n) if !(0.0..1.0).contains(n.get_ref()) => {
                    return Err(src.error(
                        n.span(),
                        format!(
                            "key `robots.speed_error`: must lie in [0, 1), got {}",
                            n.get_ref()
                        ),
                    ))
                }
                Some(n) => *n.get_ref(),
                None => 0.1,
            },
            max_delay: opt_nonneg(src, &r.max_delay, "robots.max_delay", 0.2)?,
        }),
    };
    let name = f.world.name.clone().unwrap_or_else(|| stem(&src.path));
    Ok(World {
        path: src.path.clone(),
        name,
        units: f.world.units.clone(),
        gravity,
        description: f.world.description.clone().unwrap_or_default(),
        table,
        parts,
        fences,
        pushers,
        conveyors,
        cone_sensors,
        detectors,
        probes,
        robots,
        warnings,
    })
}

pub(crate) fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "unnamed".into())
}

/// Validates a spanned vertex list, pointing errors at the offending vertex.
pub(crate) fn polygon_from(
    src: &Source,
    vs: &Spanned<Vec<Pt>>,
    what: &str,
    key: &str,
    warnings: &mut Vec<String>,
) -> Result<Polygon, FileError> {
    let pts: Vec<Point> = vs.get_ref().iter().map(point).collect();
    let at = |i: usize| {
        vs.get_ref()
            .get(i)
            .map(|p| p.span())
            .unwrap_or_else(|| vs.span())
    };
    match Polygon::new_with_warnings(pts) {
        Ok((p, w)) => {
            for w in w {
                let crate::geometry::PolygonWarning::CollinearDropped { vertex } = w;
                let (l, c) = src.line_col(at(vertex).start);
                warnings.push(format!(
                    "{}:{l}:{c}: key `{key}[{vertex}]`: {what}: {w}",
                    src.path.display()
                ));
            }
            Ok(p)
        }
        Err(e) => {
            let vertex = match &e {
                PolygonError::NonFinite { vertex }
                | PolygonError::OutOfRange { vertex }
                | PolygonError::Repeated { vertex, .. }
                | PolygonError::ZeroArea { vertex }
                | PolygonError::Reflex { vertex } => Some(*vertex),
                PolygonError::SelfIntersection { edge_b, .. } => Some(*edge_b),
                PolygonError::TooFew { .. } => None,
            };
            let (span, k) = match vertex {
                Some(v) => (at(v), format!("{key}[{v}]")),
                None => (vs.span(), key.to_string()),
            };
            Err(src.error(span, format!("key `{k}`: {what}: {e}")))
        }
    }
}

pub(crate) fn finite_pt(src: &Source, p: &Pt, key: &str) -> Result<Point, FileError> {
    let v = p.get_ref();
    if !(v[0].is_finite() && v[1].is_finite()) {
        return Err(src.error(p.span(), format!("key `{key}`: coordinates must be finite")));
    }
    if v[0].abs() > 1e12 || v[1].abs() > 1e12 {
        return Err(src.error(
            p.span(),
            format!("key `{key}`: coordinates beyond ±1e12 are not supported"),
        ));
    }
    Ok(point(p))
}

pub(crate) fn finite_pose(
    src: &Source,
    p: &Spanned<PoseValue>,
    key: &str,
) -> Result<Pose, FileError> {
    let v = p.get_ref().0;
    if !v.is_finite() {
        return Err(src.error(p.span(), format!("key `{key}`: pose must be finite")));
    }
    if v.x.abs() > 1e12 || v.y.abs() > 1e12 {
        return Err(src.error(
            p.span(),
            format!("key `{key}`: coordinates beyond ±1e12 are not supported"),
        ));
    }
    Ok(v)
}

pub(crate) fn positive(src: &Source, n: &Num, key: &str) -> Result<f64, FileError> {
    let v = *n.get_ref();
    if !(v.is_finite() && v > 0.0) {
        return Err(src.error(
            n.span(),
            format!("key `{key}`: must be a finite number > 0, got {v}"),
        ));
    }
    Ok(v)
}

pub(crate) fn opt_positive(
    src: &Source,
    n: &Option<Num>,
    key: &str,
    default: f64,
) -> Result<f64, FileError> {
    n.as_ref().map_or(Ok(default), |n| positive(src, n, key))
}

pub(crate) fn opt_nonneg(
    src: &Source,
    n: &Option<Num>,
    key: &str,
    default: f64,
) -> Result<f64, FileError> {
    match n {
        None => Ok(default),
        Some(n) => {
            let v = *n.get_ref();
            if !(v.is_finite() && v >= 0.0) {
                return Err(src.error(
                    n.span(),
                    format!("key `{key}`: must be a finite number ≥ 0, got {v}"),
                ));
            }
            Ok(v)
        }
    }
}

fn combine(src: &Source, c: &Option<Spanned<String>>, key: &str) -> Result<Combine, FileError> {
    match c {
        None => Ok(Combine::Min),
        Some(s) => Combine::parse(s.get_ref()).ok_or_else(|| {
            src.error(
                s.span(),
                format!(
                    "key `{key}`: `{}` is not one of min, max, average, multiply",
                    s.get_ref()
                ),
            )
        }),
    }
}
