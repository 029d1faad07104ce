//! Pictures of sensing by inscription, like Jia & Erdmann 1994, Fig. 2, 5 and 6: the cones,
//! every candidate pose, and the locus curves whose meetings are the candidates.

use super::{Style, Svg};
use crate::geometry::{ConvexPolygon, Point, Pose};
use crate::sensing::inscription::{one_cone_locus, Cone, PoseCandidate};

const COLOURS: [&str; 8] = [
    "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
];

/// An SVG of `cones` (apex, both rays and a light wedge), the part at every candidate pose
/// (outlined, numbered), the true pose if known (filled grey), and for each cone the locus of the
/// part's centroid (Algorithm 1, §2.2.2), dashed: the candidates sit where the loci of all cones
/// pass through the same point at the same orientation.
///
/// ```
/// use tabletop::geometry::{pt, ConvexPolygon, Pose};
/// use tabletop::render::inscription::cones_figure;
/// use tabletop::sensing::inscription::{poses_from_cones, Cone, Tolerance};
/// let part = ConvexPolygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(1.0, 1.5)]).unwrap();
/// let cones: Vec<Cone> = [pt(-4.0, 1.0), pt(3.0, 5.0)]
///     .iter()
///     .map(|s| Cone::from_tangents(&part.tangents_from(s).unwrap()))
///     .collect();
/// let poses = poses_from_cones(&part, &cones, &Tolerance::exact()).unwrap();
/// let svg = cones_figure(&part, &cones, &poses, Some(&Pose::identity()));
/// assert!(svg.starts_with("<svg") && svg.contains("<polygon"));
/// ```
pub fn cones_figure(
    part: &ConvexPolygon,
    cones: &[Cone],
    poses: &[PoseCandidate],
    truth: Option<&Pose>,
) -> String {
    let mut placed: Vec<ConvexPolygon> = poses.iter().map(|c| part.transformed(&c.pose)).collect();
    if let Some(t) = truth {
        placed.push(part.transformed(t));
    }
    let mut pts: Vec<Point> = cones.iter().map(|c| c.apex).collect();
    for p in &placed {
        pts.extend_from_slice(p.vertices());
    }
    let mut svg = Svg::fitting(pts.iter(), 800.0);
    // Ray length: past every drawn polygon.
    let reach = |c: &Cone| pts.iter().map(|p| (p - c.apex).norm()).fold(0.0, f64::max) * 1.15;
    for (i, c) in cones.iter().enumerate() {
        let l = reach(c);
        let (a, b) = (c.apex + c.left * l, c.apex + c.right * l);
        svg.polygon_points(&[c.apex, a, b], &Style::filled("#f2d16b", 0.12, "none"));
        svg.line(&c.apex, &a, &Style::stroke("#b8860b", 1.2));
        svg.line(&c.apex, &b, &Style::stroke("#b8860b", 1.2));
        svg.dot(&c.apex, 4.0, "black");
        svg.text(
            &(c.apex + nalgebra::Vector2::new(0.0, 0.0)),
            &format!(" o{}", i + 1),
            13.0,
            "black",
        );
    }
    // Loci of the centroid, one per cone.
    let g = part.centroid();
    for (i, c) in cones.iter().enumerate() {
        let locus = one_cone_locus(part, c);
        let colour = if i % 2 == 0 { "#555555" } else { "#999999" };
        for piece in &locus.pieces {
            let curve = piece.curve_of(&c.apex, &g);
            let steps = (((piece.hi - piece.lo) / 0.01).ceil() as usize).max(2);
            let line: Vec<Point> = (0..=steps)
                .map(|k| curve.at(piece.lo + (piece.hi - piece.lo) * k as f64 / steps as f64))
                .collect();
            svg.polyline(&line, &Style::stroke(colour, 0.8).dashed());
        }
    }
    if let Some(t) = truth {
        let p = part.transformed(t);
        svg.polygon(&p, &Style::filled("#bbbbbb", 0.6, "#444444"));
    }
    for (i, (c, p)) in poses.iter().zip(&placed).enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        svg.polygon(p, &Style::stroke(colour, 2.0));
        let at = c.pose.apply(&g);
        svg.dot(&at, 3.0, colour);
        svg.text(&at, &format!(" {}", i), 12.0, colour);
    }
    svg.title(&format!(
        "{} cone{}, {} pose{} consistent (dashed: locus of the centroid in each cone)",
        cones.len(),
        if cones.len() == 1 { "" } else { "s" },
        poses.len(),
        if poses.len() == 1 { "" } else { "s" }
    ));
    svg.finish()
}
