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

/// An SVG of a caging transport from a run: the path, and at `count` moments evenly spaced over
/// the run (the first and last included) the part and its ring of robots in one colour per
/// moment, labelled with its time. A gap between ring neighbours at or above `0.85 φ_cov` is
/// drawn thick, orange below `φ_cov` and red at or above it.
///
/// Returns a picture with only the title when the trace has no frame.
pub fn cage_snapshots_svg(trace: &crate::scenario::CageTrace, count: usize) -> String {
    const HUES: [&str; 6] = [
        "#2b6cb0", "#2f855a", "#805ad5", "#b7791f", "#c05621", "#b83280",
    ];
    let frames = &trace.frames;
    let r = trace.radius;
    let mut extent: Vec<Point> = Vec::new();
    for f in frames {
        extent.extend_from_slice(f.part.vertices());
        for p in &f.robots {
            // Room for the time label above each ring.
            extent.push(Point::new(p.x - r, p.y - r));
            extent.push(Point::new(p.x + r, p.y + 5.0 * r));
        }
    }
    for p in &trace.paths {
        extent.extend_from_slice(p);
    }
    let mut svg = Svg::fitting(&extent, 900.0);
    let picked: Vec<usize> = match (frames.len(), count) {
        (0, _) | (_, 0) => Vec::new(),
        (n, 1) => vec![n - 1],
        (n, k) => {
            let mut v: Vec<usize> = (0..k)
                .map(|j| ((j * (n - 1)) as f64 / (k - 1) as f64).round() as usize)
                .collect();
            v.dedup();
            v
        }
    };
    let worst = frames.iter().map(|f| f.max_gap).fold(0.0, f64::max);
    svg.title(&format!(
        "`{}` carried by {} robots (r = {r}); φ_cov = {:.3}, largest gap over the run {:.3}",
        trace.part,
        frames.first().map_or(0, |f| f.robots.len()),
        trace.phi_cov,
        worst,
    ));
    for p in &trace.paths {
        svg.polyline(p, &Style::stroke("#999999", 1.0).dashed());
        if let Some(g) = p.last() {
            svg.dot(g, 4.0, "#555555");
        }
    }
    for (j, &fi) in picked.iter().enumerate() {
        let f = &frames[fi];
        let hue = HUES[j % HUES.len()];
        svg.polygon(&f.part, &Style::filled(hue, 0.25, hue));
        let k = f.robots.len();
        for i in 0..k {
            let (p, q) = (f.robots[i], f.robots[(i + 1) % k]);
            let d = (q - p).norm();
            if d <= 2.0 * r {
                continue;
            }
            let u = (q - p) / d;
            let gap = d - 2.0 * r;
            let style = if gap < 0.85 * trace.phi_cov {
                Style::stroke(hue, 0.8)
            } else if gap < trace.phi_cov {
                Style::stroke("#dd6b20", 2.5)
            } else {
                Style::stroke("#c53030", 2.5)
            };
            svg.line(&(p + u * r), &(q - u * r), &style);
        }
        for p in &f.robots {
            svg.circle(p, r, &Style::filled(hue, 0.45, hue));
        }
        let top = f
            .robots
            .iter()
            .map(|p| p.y + r)
            .fold(f64::NEG_INFINITY, f64::max);
        let cx = f.robots.iter().map(|p| p.x).sum::<f64>() / k.max(1) as f64;
        svg.text(
            &Point::new(cx, top + 2.0 * r),
            &format!("t = {:.2} s", f.time),
            13.0,
            hue,
        );
    }
    svg.finish()
}
