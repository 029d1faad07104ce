//! Pictures of worlds and scenarios: fences, belts, table, sensors, pushers and parts.

use super::{Style, Svg};
use crate::geometry::{pt, Point, Polygon, Pose, Vector};
use crate::scenario::World;

/// One part drawn at a pose, with a label and a style.
#[derive(Clone, Debug)]
pub struct PlacedPart {
    /// Label drawn at its centroid.
    pub label: String,
    /// The polygon in world coordinates.
    pub polygon: Polygon,
    /// How to draw it.
    pub style: Style,
    /// Where the label goes (default: beside the centroid).
    pub label_at: Option<Point>,
}

/// The extent of everything drawn: fences, belts, table, sensors, pushers, and extra points.
fn extent(world: &World, extra: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = extra.to_vec();
    for f in &world.fences {
        pts.push(f.from);
        pts.push(f.to);
    }
    for c in &world.conveyors {
        pts.push(c.min);
        pts.push(c.max);
    }
    for s in &world.cone_sensors {
        pts.push(s.site);
    }
    for d in &world.detectors {
        pts.push(d.at);
    }
    for p in &world.probes {
        pts.push(p.home);
    }
    for p in &world.pushers {
        pts.extend(p.polygon.transformed(&p.pose).vertices().iter().copied());
    }
    pts
}

/// Draws a world with parts at given poses (and optional polylines, e.g. trajectories).
pub fn draw_world(
    world: &World,
    parts: &[PlacedPart],
    paths: &[(Vec<Point>, Style)],
    title: &str,
    focus: Option<(Point, Point)>,
) -> String {
    let mut extra: Vec<Point> = parts
        .iter()
        .flat_map(|p| p.polygon.vertices().to_vec())
        .collect();
    for (path, _) in paths {
        extra.extend(path.iter().copied());
    }
    let pts = match focus {
        Some((lo, hi)) => vec![lo, hi],
        None => extent(world, &extra),
    };
    let mut svg = Svg::fitting(pts.iter(), 900.0);
    svg.title(title);
    if let Some((lo, hi)) = world.table.bounds {
        svg.polygon_points(
            &[lo, pt(hi.x, lo.y), hi, pt(lo.x, hi.y)],
            &Style::filled("#f4f1ea", 1.0, "#bbbbbb"),
        );
    }
    for c in &world.conveyors {
        svg.polygon_points(
            &[c.min, pt(c.max.x, c.min.y), c.max, pt(c.min.x, c.max.y)],
            &Style::filled("#d9d3a0", 0.6, "#99904a"),
        );
        let mid = Point::from((c.min.coords + c.max.coords) * 0.5);
        let v = c.velocity;
        if v.norm() > 0.0 {
            let d = v.normalize() * (0.1 * (c.max.x - c.min.x).min(c.max.y - c.min.y).max(1.0));
            arrow(&mut svg, &(mid - d), &(mid + d), "#99904a");
        }
        svg.text(
            &c.min,
            &format!("{} ({:.0}, {:.0})/s", c.name, v.x, v.y),
            11.0,
            "#6b6430",
        );
    }
    for f in &world.fences {
        let d = (f.to - f.from).normalize();
        let right = Vector::new(d.y, -d.x) * f.thickness;
        svg.polygon_points(
            &[f.from, f.to, f.to + right, f.from + right],
            &Style::filled("#777788", 0.8, "#444455"),
        );
        svg.line(&f.from, &f.to, &Style::stroke("#222233", 2.5));
        svg.text(
            &(f.from + (f.to - f.from) * 0.5 + right * 1.5),
            &f.name,
            11.0,
            "#222233",
        );
    }
    for p in &world.pushers {
        svg.polygon(
            &p.polygon.transformed(&p.pose),
            &Style::filled("#e08a3c", 0.6, "#a0561a"),
        );
        let c = p.polygon.transformed(&p.pose).centroid();
        svg.text(&c, &p.name, 11.0, "#7a3e0e");
    }
    for (path, style) in paths {
        svg.polyline(path, style);
    }
    for p in parts {
        svg.polygon(&p.polygon, &p.style);
        let c = p.polygon.centroid();
        svg.dot(&c, 2.5, &p.style.stroke);
        if !p.label.is_empty() {
            let at = p.label_at.unwrap_or(c + Vector::new(2.0, 2.0));
            svg.text(&at, &p.label, 11.0, "#112244");
        }
    }
    for s in &world.cone_sensors {
        svg.dot(&s.site, 5.0, "#cc1166");
        svg.text(&s.site, &format!("  {}", s.name), 11.0, "#cc1166");
    }
    for d in &world.detectors {
        svg.dot(&d.at, 3.0, "#cc1166");
    }
    for p in &world.probes {
        svg.dot(&p.home, 4.0, "#119966");
        svg.text(&p.home, &format!("  {}", p.name), 11.0, "#119966");
    }
    svg.finish()
}

/// An arrow from `a` to `b`.
pub fn arrow(svg: &mut Svg, a: &Point, b: &Point, colour: &str) {
    svg.line(a, b, &Style::stroke(colour, 2.0));
    let d = b - a;
    let l = d.norm();
    if l == 0.0 {
        return;
    }
    let u = d / l;
    let n = Vector::new(-u.y, u.x);
    let h = 0.25 * l;
    svg.polygon_points(
        &[*b, b - u * h + n * (0.4 * h), b - u * h - n * (0.4 * h)],
        &Style::filled(colour, 1.0, colour),
    );
}

/// The parts catalogue of a world laid out on a grid (four a row), each at the identity
/// orientation with its name underneath.
pub fn catalogue(world: &World) -> Vec<PlacedPart> {
    let cell = world
        .parts
        .iter()
        .map(|p| {
            let (lo, hi) = p.polygon.aabb();
            (hi.x - lo.x).max(hi.y - lo.y)
        })
        .fold(1.0, f64::max)
        * 1.4;
    let mut out = Vec::new();
    for (k, p) in world.parts.iter().enumerate() {
        let (col, row) = ((k % 4) as f64, (k / 4) as f64);
        let (lo, _) = p.polygon.aabb();
        let shift = Pose::new(col * cell - lo.x, -row * cell * 1.2 - lo.y, 0.0);
        out.push(PlacedPart {
            label: p.name.clone(),
            polygon: p.polygon.transformed(&shift),
            style: Style::filled("#3a73d9", 0.35, "#1d4a9a"),
            label_at: Some(pt(col * cell, -row * cell * 1.2 - 0.12 * cell)),
        });
    }
    out
}
