//! Figures for sensing by point sampling, after Jia & Erdmann 1994, Fig. 7: (a) the poses and
//! the sample points, (b) the planar subdivision with its faces coloured by containing set.

use super::{Style, Svg};
use crate::geometry::{Point, Polygon};
use crate::sensing::sampling::SamplingReport;

/// A colour for a containing set (stable: derived from the set's bits).
fn colour(words: &[u64]) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for w in words {
        h ^= *w;
        h = h.wrapping_mul(0x100000001b3);
        h ^= h >> 29;
    }
    format!("hsl({}, 65%, {}%)", h % 360, 55 + (h >> 16) % 25)
}

/// The part as a live run left it, and what the detectors at the sample points read.
#[derive(Clone, Copy, Debug)]
pub struct LiveReading<'a> {
    /// The part's polygon where it rests (world frame).
    pub part: &'a Polygon,
    /// `covered[k]`: whether the part covers sample point `k`.
    pub covered: &'a [bool],
    /// The pose the readings identify (index into the poses), if any.
    pub identified: Option<usize>,
}

/// Two panels side by side: (a) the poses (outlines), the sample points (numbered dots) and, if
/// `fences` is set, the corner fences on `x = 0` and `y = 0` (dashed); (b) the subdivision, each
/// region filled with a colour of its containing set, holes white, basis regions outlined.
pub fn sampling_figure(poses: &[Polygon], report: &SamplingReport, fences: bool) -> String {
    sampling_figure_live(poses, report, fences, None)
}

/// [`sampling_figure`] with, in panel (a), the part where a live run left it (filled) and each
/// detector drawn by its reading: a filled dot when covered, a hollow ring when not; the pose the
/// readings identify is outlined bold.
pub fn sampling_figure_live(
    poses: &[Polygon],
    report: &SamplingReport,
    fences: bool,
    live: Option<LiveReading>,
) -> String {
    let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in poses {
        let (a, b) = p.aabb();
        lo = Point::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Point::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    if fences {
        lo = Point::new(lo.x.min(0.0), lo.y.min(0.0));
    }
    let w = hi.x - lo.x;
    let gap = 0.15 * w.max(hi.y - lo.y);
    let dx = w + gap;
    let mut svg = Svg::new(lo, Point::new(hi.x + dx, hi.y), 1400.0);
    let plan = &report.plan;
    let live_note = live.map_or(String::new(), |l| {
        format!(
            "; the part at rest covers {} of them: pose {}",
            l.covered.iter().filter(|&&c| c).count(),
            l.identified.map_or("none".to_string(), |k| k.to_string())
        )
    });
    svg.title(&format!(
        "(a) {} poses, {} sample points (lower bound {}){live_note}    (b) {} regions",
        poses.len(),
        plan.points.len(),
        report.lower_bound,
        report.regions
    ));
    if fences {
        let fence = Style::stroke("#444", 2.0).dashed();
        svg.line(&Point::new(0.0, 0.0), &Point::new(hi.x, 0.0), &fence);
        svg.line(&Point::new(0.0, 0.0), &Point::new(0.0, hi.y), &fence);
    }
    if let Some(l) = live {
        svg.polygon(l.part, &Style::filled("#3a6fd8", 0.35, "#1d3f8a"));
    }
    for (k, p) in poses.iter().enumerate() {
        let c = format!("hsl({}, 70%, 38%)", (k * 137) % 360);
        let mut st = Style::filled(&c, 0.06, &c);
        st.width = if live.is_some_and(|l| l.identified == Some(k)) {
            3.0
        } else {
            1.5
        };
        svg.polygon(p, &st);
    }
    for (k, q) in plan.points.iter().enumerate() {
        svg.circle(q, plan.point_clearance[k], &Style::stroke("#c00", 0.7));
        match live.map(|l| l.covered[k]) {
            Some(false) => {
                // A ring: uncovered.
                svg.dot(q, 4.0, "#c00");
                svg.dot(q, 2.4, "white");
            }
            _ => {
                svg.dot(q, 3.5, "#c00");
            }
        }
        svg.text(&Point::new(q.x, q.y), &format!(" {k}"), 11.0, "#900");
    }
    // Panel (b): faces drawn outermost first, so faces inside a hole paint over it.
    let arr = &report.arrangement;
    let shift = |p: &Point| Point::new(p.x + dx, p.y);
    let mut order: Vec<usize> = (0..arr.faces().len()).collect();
    let outer_area = |f: usize| -> f64 {
        let pts = arr.ring_points(&arr.faces()[f].outer);
        Polygon::new(pts).map(|p| p.area()).unwrap_or(0.0)
    };
    let areas: Vec<f64> = order.iter().map(|&f| outer_area(f)).collect();
    order.sort_by(|&a, &b| areas[b].total_cmp(&areas[a]));
    for f in order {
        let face = &arr.faces()[f];
        let pts: Vec<Point> = arr.ring_points(&face.outer).iter().map(shift).collect();
        let fill = if face.containing.is_empty() {
            "white".to_string()
        } else {
            colour(face.containing.words())
        };
        let mut st = Style::filled(&fill, 0.9, "#333");
        st.width = 0.4;
        svg.polygon_points(&pts, &st);
    }
    for &f in &report.basis_faces {
        let pts: Vec<Point> = arr
            .ring_points(&arr.faces()[f].outer)
            .iter()
            .map(shift)
            .collect();
        svg.polygon_points(&pts, &Style::stroke("#c00", 2.0));
    }
    for q in &plan.points {
        svg.dot(&shift(q), 3.0, "#c00");
    }
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::pt;
    use crate::sensing::sampling::{plan_sampling, SamplingOptions};

    #[test]
    fn figure_has_every_face_and_point() {
        let sq = |x: f64| {
            Polygon::new(vec![
                pt(x, 0.0),
                pt(x + 2.0, 0.0),
                pt(x + 2.0, 2.0),
                pt(x, 2.0),
            ])
            .unwrap()
        };
        let poses = [sq(0.0), sq(1.0), sq(1.5)];
        let r = plan_sampling(&poses, &SamplingOptions::default()).unwrap();
        let s = sampling_figure(&poses, &r, true);
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        // Poses + faces + basis outlines.
        let expect = poses.len() + r.arrangement.faces().len() + r.basis_faces.len();
        assert_eq!(s.matches("<polygon").count(), expect);
    }
}
