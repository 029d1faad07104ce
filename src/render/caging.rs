//! Pictures of coverage diameters and cages (Vongmasa & Sudsang, Fig. 8).

use super::{Style, Svg};
use crate::caging::{Cage, Coverage};
use crate::geometry::{Point, Polygon, Pose};

/// Chords drawn along the boundary coverage, besides one at each waypoint.
const MAX_CHORDS: usize = 60;

/// An SVG of `part` at `pose` with its coverage diameter drawn as in Fig. 8 of Vongmasa & Sudsang:
/// the witness pair joined by a dotted segment, and, faintly, chords `a b` along the boundary
/// coverage that attains it (the gap sliding over the part, from the first split to the final
/// meeting). With a cage, its robots are drawn as discs and each surface gap as a segment,
/// green below `φ_cov − margin`, orange below `φ_cov`, red otherwise.
///
/// `coverage` is in the part's own frame (as [`crate::caging::coverage_diameter`] returns it);
/// `cage` is in the world frame (as [`crate::caging::form_cage`] returns it).
///
/// ```
/// use tabletop::caging::coverage_diameter;
/// use tabletop::geometry::{pt, Polygon, Pose};
/// use tabletop::render::caging::coverage_svg;
/// let l = Polygon::new(vec![pt(0.0, 0.0), pt(4.0, 0.0), pt(4.0, 1.0), pt(1.0, 1.0), pt(1.0, 3.0),
///     pt(0.0, 3.0)]).unwrap();
/// let svg = coverage_svg(&l, Pose::identity(), &coverage_diameter(&l).unwrap(), None);
/// assert!(svg.contains("stroke-dasharray") && svg.ends_with("</svg>\n"));
/// ```
pub fn coverage_svg(
    part: &Polygon,
    pose: Pose,
    coverage: &Coverage,
    cage: Option<&Cage>,
) -> String {
    let world = part.transformed(&pose);
    let mut extent: Vec<Point> = world.vertices().to_vec();
    if let Some(c) = cage {
        for p in &c.centres {
            extent.push(Point::new(p.x - c.r, p.y - c.r));
            extent.push(Point::new(p.x + c.r, p.y + c.r));
        }
    }
    let mut svg = Svg::fitting(&extent, 640.0);
    let mut title = format!("coverage diameter φ_cov = {:.4}", coverage.phi_cov);
    if let Some(c) = cage {
        title.push_str(&format!(
            "; {} robots r = {}, largest gap {:.4} < {:.4}",
            c.centres.len(),
            c.r,
            c.max_gap(),
            c.gap_bound
        ));
    }
    svg.title(&title);
    svg.polygon(&world, &Style::filled("#d9d9d9", 1.0, "black"));
    let steps = &coverage.path;
    // Chords of the motion, evenly spaced in its parameter (the motion is linear between
    // waypoints), plus one at every waypoint.
    let chord = Style::stroke("#4a7ebb", 0.6);
    for k in 0..=MAX_CHORDS {
        let (a, b) = coverage.pair_at(k as f64 / MAX_CHORDS as f64);
        svg.line(&pose.apply(&a), &pose.apply(&b), &chord);
    }
    for s in steps {
        svg.line(&pose.apply(&s.a), &pose.apply(&s.b), &chord);
    }
    // The paths of the two points along the boundary.
    let a_path: Vec<Point> = steps.iter().map(|s| pose.apply(&s.a)).collect();
    let b_path: Vec<Point> = steps.iter().map(|s| pose.apply(&s.b)).collect();
    svg.polyline(&a_path, &Style::stroke("#2b6cb0", 2.0));
    svg.polyline(&b_path, &Style::stroke("#c05621", 2.0));
    let [wa, wb] = coverage.witness;
    let (wa, wb) = (pose.apply(&wa), pose.apply(&wb));
    let mut dotted = Style::stroke("black", 2.0);
    dotted.dash = "2 3".into();
    svg.line(&wa, &wb, &dotted);
    svg.dot(&wa, 4.0, "black").dot(&wb, 4.0, "black");
    let mid = Point::from((wa.coords + wb.coords) / 2.0);
    svg.text(&mid, "  φ_cov", 13.0, "black");
    let start = pose.apply(&steps[0].a);
    svg.dot(&start, 3.5, "#2f855a");
    if let Some(c) = cage {
        let k = c.centres.len();
        for i in 0..k {
            let (p, q) = (c.centres[i], c.centres[(i + 1) % k]);
            let u = (q - p) / (q - p).norm();
            let gap = (q - p).norm() - 2.0 * c.r;
            let colour = if gap < c.gap_bound {
                "#2f855a"
            } else if gap < c.phi_cov {
                "#dd6b20"
            } else {
                "#c53030"
            };
            svg.line(&(p + u * c.r), &(q - u * c.r), &Style::stroke(colour, 2.0));
        }
        for p in &c.centres {
            svg.circle(p, c.r, &Style::filled("#90cdf4", 0.8, "#2c5282"));
        }
    }
    svg.raw(concat!(
        r##"<text x="10" y="36" font-family="sans-serif" font-size="11" fill="#2b6cb0">"##,
        "a (clockwise)</text>",
        r##"<text x="100" y="36" font-family="sans-serif" font-size="11" fill="#c05621">"##,
        "b (counterclockwise)</text>",
        r##"<text x="240" y="36" font-family="sans-serif" font-size="11" fill="#4a7ebb">"##,
        "chords a–b of the boundary coverage</text>\n"
    ));
    svg.finish()
}
