//! What the `/scene` topic draws: our small scene vocabulary (polylines, discs, labels, fills)
//! and its conversion to Foxglove's `SceneEntity` primitives.
//!
//! The vocabulary is deliberately 2D: every primitive lies in the plane z = 0 of its frame, so a
//! top-down 3D panel in Foxglove or Lichtblick shows the table as the simulator sees it.

use crate::geometry::{triangulate, Point, Polygon};
use foxglove::messages as fg;

/// A colour with red, green, blue and alpha in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Rgba {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha (1 is opaque).
    pub a: f64,
}

impl Rgba {
    /// A colour from its four components.
    pub const fn new(r: f64, g: f64, b: f64, a: f64) -> Self {
        Rgba { r, g, b, a }
    }

    /// An opaque colour.
    pub const fn rgb(r: f64, g: f64, b: f64) -> Self {
        Rgba { r, g, b, a: 1.0 }
    }

    /// The same colour with another alpha.
    pub const fn with_alpha(self, a: f64) -> Self {
        Rgba { a, ..self }
    }
}

/// A chain of segments through `points`; `closed` joins the last point back to the first
/// (a part's outline is a closed polyline of its vertices).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Polyline {
    /// The points, in the entity's frame.
    pub points: Vec<Point>,
    /// Whether the last point joins the first.
    pub closed: bool,
    /// Line colour.
    pub colour: Rgba,
    /// Line thickness in world units.
    pub thickness: f64,
}

/// A disc (a robot, a probe tip, a detector). Filled discs become a flat Foxglove
/// `CylinderPrimitive`; unfilled ones an outline of [`Disc::OUTLINE_SEGMENTS`] segments,
/// drawn [`Disc::OUTLINE_PIXELS`] screen pixels wide because a disc names no line thickness.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Disc {
    /// Centre, in the entity's frame.
    pub centre: Point,
    /// Radius in world units.
    pub radius: f64,
    /// Colour of the fill or the outline.
    pub colour: Rgba,
    /// Filled disc (true) or outline only (false).
    pub filled: bool,
}

impl Disc {
    /// Segments of an unfilled disc's outline.
    pub const OUTLINE_SEGMENTS: usize = 64;
    /// Screen width of an unfilled disc's outline, in pixels.
    pub const OUTLINE_PIXELS: f64 = 2.0;
    /// Height of a filled disc's cylinder as a fraction of its radius: thin enough to read as a
    /// disc from any angle, thick enough not to vanish edge-on.
    pub const HEIGHT_FRACTION: f64 = 0.02;
}

/// A text label centred at a point, always facing the camera.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Label {
    /// Centre of the text, in the entity's frame.
    pub at: Point,
    /// The text.
    pub text: String,
    /// Height of one line of text in world units.
    pub size: f64,
}

impl Label {
    /// Text colour: white, readable on the dark default background of Foxglove's 3D panel.
    pub const COLOUR: Rgba = Rgba::rgb(1.0, 1.0, 1.0);
}

/// A filled polygon (a part's area, under its closed outline), triangulated by the geometry
/// kernel's ear clipping ([`triangulate`]) into a Foxglove `TriangleListPrimitive`. The
/// polygon is a validated [`Polygon`], so the triangles tile it exactly, convex or not.
#[derive(Clone, Debug, PartialEq)]
pub struct Fill {
    /// The polygon, in the entity's frame.
    pub polygon: Polygon,
    /// Fill colour.
    pub colour: Rgba,
}

/// One thing in the scene, named by `id` (unique on `/scene`; a later entity with the same id
/// replaces it, a deletion removes it) and drawn in frame `frame_id` (`world`, or a part's name
/// so that it moves with the part's transform on `/tf`).
///
/// Entities live until replaced or deleted (Foxglove lifetime 0) and are frame-locked, so an
/// entity in a part's frame follows that frame's later transforms.
///
/// ```
/// use tabletop::geometry::pt;
/// use tabletop::log::{Polyline, Rgba, SceneEntity};
/// let square = SceneEntity::new("part/square", "square").polyline(Polyline {
///     points: vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(0.0, 10.0)],
///     closed: true,
///     colour: Rgba::rgb(0.9, 0.6, 0.1),
///     thickness: 0.5,
/// });
/// assert_eq!(square.polylines.len(), 1);
/// ```
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SceneEntity {
    /// Unique id on the topic.
    pub id: String,
    /// The frame its coordinates are in.
    pub frame_id: String,
    /// Outlines and paths.
    pub polylines: Vec<Polyline>,
    /// Discs.
    pub circles: Vec<Disc>,
    /// Labels.
    pub texts: Vec<Label>,
    /// Filled polygons.
    pub fills: Vec<Fill>,
}

impl SceneEntity {
    /// An empty entity.
    pub fn new(id: impl Into<String>, frame_id: impl Into<String>) -> Self {
        SceneEntity {
            id: id.into(),
            frame_id: frame_id.into(),
            ..Default::default()
        }
    }

    /// Adds a polyline.
    pub fn polyline(mut self, p: Polyline) -> Self {
        self.polylines.push(p);
        self
    }

    /// Adds a disc.
    pub fn disc(mut self, d: Disc) -> Self {
        self.circles.push(d);
        self
    }

    /// Adds a label.
    pub fn label(mut self, l: Label) -> Self {
        self.texts.push(l);
        self
    }

    /// Adds a filled polygon.
    pub fn fill(mut self, f: Fill) -> Self {
        self.fills.push(f);
        self
    }

    /// The Foxglove entity stamped `timestamp`.
    pub(crate) fn to_foxglove(&self, timestamp: fg::Timestamp) -> fg::SceneEntity {
        let mut lines: Vec<fg::LinePrimitive> = self.polylines.iter().map(line).collect();
        let mut cylinders = Vec::new();
        for d in &self.circles {
            if d.filled {
                cylinders.push(cylinder(d));
            } else {
                lines.push(outline(d));
            }
        }
        fg::SceneEntity {
            timestamp: Some(timestamp),
            frame_id: self.frame_id.clone(),
            id: self.id.clone(),
            lifetime: Some(fg::Duration::new(0, 0)),
            frame_locked: true,
            lines,
            cylinders,
            texts: self.texts.iter().map(text).collect(),
            triangles: self.fills.iter().map(triangles).collect(),
            ..Default::default()
        }
    }
}

fn colour(c: &Rgba) -> fg::Color {
    fg::Color {
        r: c.r,
        g: c.g,
        b: c.b,
        a: c.a,
    }
}

fn point3(p: &Point) -> fg::Point3 {
    fg::Point3 {
        x: p.x,
        y: p.y,
        z: 0.0,
    }
}

/// The pose `(x, y, 0)` with identity orientation.
fn at(x: f64, y: f64) -> fg::Pose {
    fg::Pose {
        position: Some(fg::Vector3 { x, y, z: 0.0 }),
        orientation: Some(fg::Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }),
    }
}

fn line(p: &Polyline) -> fg::LinePrimitive {
    let kind = if p.closed {
        fg::line_primitive::Type::LineLoop
    } else {
        fg::line_primitive::Type::LineStrip
    };
    fg::LinePrimitive {
        r#type: kind as i32,
        pose: Some(at(0.0, 0.0)),
        thickness: p.thickness,
        scale_invariant: false,
        points: p.points.iter().map(point3).collect(),
        color: Some(colour(&p.colour)),
        ..Default::default()
    }
}

fn outline(d: &Disc) -> fg::LinePrimitive {
    let points = (0..Disc::OUTLINE_SEGMENTS)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / Disc::OUTLINE_SEGMENTS as f64;
            let (s, c) = a.sin_cos();
            fg::Point3 {
                x: d.centre.x + d.radius * c,
                y: d.centre.y + d.radius * s,
                z: 0.0,
            }
        })
        .collect();
    fg::LinePrimitive {
        r#type: fg::line_primitive::Type::LineLoop as i32,
        pose: Some(at(0.0, 0.0)),
        thickness: Disc::OUTLINE_PIXELS,
        scale_invariant: true,
        points,
        color: Some(colour(&d.colour)),
        ..Default::default()
    }
}

fn cylinder(d: &Disc) -> fg::CylinderPrimitive {
    let diameter = 2.0 * d.radius;
    fg::CylinderPrimitive {
        pose: Some(at(d.centre.x, d.centre.y)),
        size: Some(fg::Vector3 {
            x: diameter,
            y: diameter,
            z: Disc::HEIGHT_FRACTION * d.radius,
        }),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(colour(&d.colour)),
    }
}

fn text(l: &Label) -> fg::TextPrimitive {
    fg::TextPrimitive {
        pose: Some(at(l.at.x, l.at.y)),
        billboard: true,
        font_size: l.size,
        scale_invariant: false,
        color: Some(colour(&Label::COLOUR)),
        text: l.text.clone(),
    }
}

fn triangles(f: &Fill) -> fg::TriangleListPrimitive {
    fg::TriangleListPrimitive {
        pose: Some(at(0.0, 0.0)),
        points: f.polygon.vertices().iter().map(point3).collect(),
        color: Some(colour(&f.colour)),
        indices: triangulate(&f.polygon)
            .into_iter()
            .flatten()
            .map(|i| i as u32)
            .collect(),
        ..Default::default()
    }
}
