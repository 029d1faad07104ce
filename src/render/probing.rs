//! A figure like Fig. 1 of Adler et al.: the known disk D, the p-disks, the condensed
//! cp-disks' lines, ∂R (orange), the query set Q (filled dots: Q*, open: Q \ Q*) and the
//! confirmed polygon, either at the end of the run or after a given number of probes
//! ([`crate::sensing::probing::ProbeOptions::figure_at`]).

use super::{Style, Svg};
use crate::geometry::{Point, Polygon, Vector};
use crate::sensing::probing::{Disk, Failure, FigureState, ProbeRecord, Reconstruction};

/// Draws a reconstruction run. `truth` (the probed polygon), if given, is drawn underneath.
///
/// ```
/// use tabletop::geometry::{pt, Polygon};
/// use tabletop::render::probing::reconstruction_svg;
/// use tabletop::sensing::probing::{reconstruct, Disk, PolygonOracle, ProbeOptions};
/// let sq = Polygon::new(vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)]).unwrap();
/// let r = reconstruct(&mut PolygonOracle::new(sq.clone()), Disk::new(pt(0.5, 0.5), 2.0).unwrap(),
///                     &ProbeOptions::default()).unwrap();
/// let svg = reconstruction_svg(&r, Some(&sq));
/// assert!(svg.contains("<circle"));
/// ```
pub fn reconstruction_svg(r: &Reconstruction, truth: Option<&Polygon>) -> String {
    let at = r.figure.after_probes;
    let when = if at < r.count() {
        format!("; drawn after probe {at}")
    } else {
        String::new()
    };
    let title = format!(
        "proximity probing: n = {}, k = {}, {} probes (bound 3.5n + k + 2 = {}){when}",
        r.vertices.len(),
        r.acute,
        r.count(),
        r.bound
    );
    draw(&title, &r.figure, &r.probes, &r.vertices, truth).finish()
}

/// Draws a run that stopped without an answer ([`crate::sensing::probing::reconstruct_traced`]):
/// the same figure, in the state the run stopped in, titled with the error. A probe that read
/// −1 (inside the part) is drawn as a red cross.
pub fn failed_reconstruction_svg(f: &Failure, truth: Option<&Polygon>) -> String {
    let figure = f.figure.clone().unwrap_or_default();
    let title = format!("proximity probing stopped: {}", f.error);
    let mut svg = draw(&title, &figure, &f.probes, &[], truth);
    if let Some(p) = f.probes.iter().find(|p| p.reading < 0.0) {
        let l = 0.03 * figure.disk.map_or(1.0, |d| d.radius);
        let red = Style::stroke("#c0392b", 2.5);
        let (a, b) = (Vector::new(l, l), Vector::new(l, -l));
        svg.line(&(p.point - a), &(p.point + a), &red);
        svg.line(&(p.point - b), &(p.point + b), &red);
    }
    svg.finish()
}

fn draw(
    title: &str,
    figure: &FigureState,
    probes: &[ProbeRecord],
    vertices: &[Point],
    truth: Option<&Polygon>,
) -> Svg {
    let d = figure.disk.unwrap_or(Disk {
        center: Point::origin(),
        radius: 1.0,
    });
    let lo = Point::new(d.center.x - d.radius, d.center.y - d.radius);
    let hi = Point::new(d.center.x + d.radius, d.center.y + d.radius);
    let mut svg = Svg::new(lo, hi, 720.0);
    let at = figure.after_probes;
    svg.title(title);
    svg.circle(&d.center, d.radius, &Style::stroke("#333", 1.5));
    if let Some(t) = truth {
        svg.polygon(t, &Style::filled("#bbb", 0.6, "none"));
    }
    // Every p-disk taken by then (dashed), the probe centres as small dots.
    for p in probes.iter().take(at) {
        if p.reading > 0.0 {
            svg.circle(&p.point, p.reading, &Style::stroke("#4a7fb5", 0.8).dashed());
        }
        svg.dot(&p.point, 2.0, "#4a7fb5");
    }
    // cp-disks still open at the end.
    for c in &figure.open_disks {
        if c.radius > 0.0 {
            svg.circle(&c.center, c.radius, &Style::stroke("black", 1.2));
        }
    }
    // Condensed cp-disks: their contact and a short stretch of L(C*).
    let l = 0.08 * d.radius;
    for (p, u) in &figure.condensed {
        svg.line(&(p - l * u), &(p + l * u), &Style::stroke("#888", 1.0));
        svg.dot(p, 2.5, "black");
    }
    // The confirmed polygon, at the end only (under way it is not known yet).
    if vertices.len() >= 3 && at >= probes.len() {
        svg.polygon_points(vertices, &Style::stroke("#c0392b", 2.0));
    }
    // ∂R.
    for piece in &figure.region {
        svg.polyline(piece, &Style::stroke("#e67e22", 2.0));
    }
    let ring = 4.0 / svg.scale();
    for (q, star) in &figure.query {
        if *star {
            svg.dot(q, 4.0, "#27ae60");
        } else {
            svg.circle(q, ring, &Style::stroke("#27ae60", 1.5));
        }
    }
    for (i, p) in probes.iter().enumerate().take(at.min(40)) {
        svg.text(&p.point, &format!("{i}"), 10.0, "#4a7fb5");
    }
    svg
}
