//! Pictures of stable poses: all poses of a part overlaid in the fence corner, as in
//! Jia & Erdmann 1994, Fig. 7(a), or against one fence.

use super::{Style, Svg};
use crate::feeding::{CornerPoses, FencePoses};
use crate::geometry::{Point, Polygon, Vector};

/// A distinct colour for item `i` of `n` (evenly spaced hues).
fn colour(i: usize, n: usize) -> String {
    let h = 360.0 * i as f64 / n.max(1) as f64;
    format!("hsl({h:.0},70%,42%)")
}

/// The corner fixture with every stable pose of `polygon` overlaid, each in its own colour and
/// labelled with its index at its centre of mass; the fences dashed, the push direction an arrow.
pub fn corner_poses_svg(polygon: &Polygon, corner: &CornerPoses, width_px: f64) -> String {
    let placed: Vec<Polygon> = corner
        .poses
        .iter()
        .map(|p| polygon.transformed(&p.pose))
        .collect();
    let mut hi = Point::new(1e-9, 1e-9);
    for p in &placed {
        let (_, h) = p.aabb();
        hi.x = hi.x.max(h.x);
        hi.y = hi.y.max(h.y);
    }
    let span = hi.x.max(hi.y);
    let lo = Point::new(-0.08 * span, -0.08 * span);
    let mut svg = Svg::new(lo, Point::new(hi.x * 1.05, hi.y * 1.05), width_px);
    svg.title(&format!(
        "{} stable poses in the corner, push along −(cos β, sin β), β = {:.1}°",
        corner.poses.len(),
        corner.beta.to_degrees()
    ));
    let fence = Style::stroke("black", 2.0).dashed();
    svg.line(&Point::new(0.0, 0.0), &Point::new(hi.x * 1.05, 0.0), &fence);
    svg.line(&Point::new(0.0, 0.0), &Point::new(0.0, hi.y * 1.05), &fence);
    let n = placed.len();
    for (i, (p, pose)) in placed.iter().zip(&corner.poses).enumerate() {
        let c = colour(i, n);
        svg.polygon(p, &Style::filled(&c, 0.08, &c));
        let cm = pose.pose.apply(&corner.centroid);
        svg.dot(&cm, 2.5, &c);
        svg.text(&cm, &format!("{i}"), 11.0, &c);
    }
    // The push direction, from the far corner of the picture.
    let d = Vector::new(corner.beta.cos(), corner.beta.sin());
    let tip = Point::new(hi.x, hi.y) - d * 0.1 * span;
    svg.line(&Point::new(hi.x, hi.y), &tip, &Style::stroke("black", 1.5));
    svg.dot(&tip, 3.0, "black");
    svg.finish()
}

/// One fence with every stable pose of `polygon` overlaid (each with its centre of mass on the
/// fence's normal through the origin).
pub fn fence_poses_svg(polygon: &Polygon, fence: &FencePoses, width_px: f64) -> String {
    let placed: Vec<Polygon> = fence
        .poses
        .iter()
        .map(|p| polygon.transformed(&p.pose))
        .collect();
    let n_in = Vector::new(fence.push_angle.cos(), fence.push_angle.sin());
    let t = Vector::new(-n_in.y, n_in.x);
    let r = polygon.radius_about_centroid().max(1e-9);
    let ends = [Point::origin() + t * 1.6 * r, Point::origin() - t * 1.6 * r];
    let mut pts: Vec<Point> = placed.iter().flat_map(|p| p.vertices().to_vec()).collect();
    pts.extend_from_slice(&ends);
    let mut svg = Svg::fitting(pts.iter(), width_px);
    svg.title(&format!(
        "{} stable poses against a fence with inward normal at {:.1}°",
        fence.poses.len(),
        fence.push_angle.to_degrees()
    ));
    svg.line(&ends[0], &ends[1], &Style::stroke("black", 2.0).dashed());
    let n = placed.len();
    for (i, (p, pose)) in placed.iter().zip(&fence.poses).enumerate() {
        let c = colour(i, n);
        svg.polygon(p, &Style::filled(&c, 0.08, &c));
        let cm = pose.pose.apply(&fence.centroid);
        svg.dot(&cm, 2.5, &c);
        svg.text(&cm, &format!("{i}"), 11.0, &c);
    }
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::feeding::{corner_stable_poses, fence_stable_poses};
    use crate::geometry::pt;

    #[test]
    fn pictures_draw_every_pose_and_the_fences() {
        let l = Polygon::new(vec![
            pt(0.0, 0.0),
            pt(3.0, 0.0),
            pt(3.0, 1.0),
            pt(1.0, 1.0),
            pt(1.0, 2.0),
            pt(0.0, 2.0),
        ])
        .unwrap();
        let c = corner_stable_poses(&l, 0.7).unwrap();
        let s = corner_poses_svg(&l, &c, 500.0);
        assert_eq!(s.matches("<polygon").count(), c.poses.len());
        assert!(s.matches("stroke-dasharray").count() >= 2);
        let f = fence_stable_poses(&l, 1.0).unwrap();
        let s = fence_poses_svg(&l, &f, 500.0);
        assert_eq!(s.matches("<polygon").count(), f.poses.len());
    }
}
