//! Matching a simulated resting pose to an analytic stable pose.

use crate::geometry::{angle_diff, Pose};

/// The index of the pose in `poses` that `pose` matches: orientation within `angle_tol` (radians,
/// with wrapping, so 2π − 1e-9 matches 0) and position within `pos_tol` (world units, Euclidean).
/// When several match (they can only if the tolerances are wider than the poses' separation), the
/// nearest in the combined measure `|Δθ|/angle_tol + |Δp|/pos_tol` wins. Non-finite inputs match
/// nothing.
///
/// ```
/// use tabletop::feeding::match_pose;
/// use tabletop::geometry::Pose;
/// let poses = [Pose::new(1.0, 2.0, 0.0), Pose::new(2.0, 1.0, std::f64::consts::FRAC_PI_2)];
/// let settled = Pose::new(1.0004, 2.0, std::f64::consts::TAU - 1e-4);
/// assert_eq!(match_pose(&poses, &settled, 1e-3, 1e-3), Some(0));
/// assert_eq!(match_pose(&poses, &settled, 1e-5, 1e-3), None);
/// ```
pub fn match_pose(poses: &[Pose], pose: &Pose, angle_tol: f64, pos_tol: f64) -> Option<usize> {
    if !pose.is_finite()
        || angle_tol.is_nan()
        || pos_tol.is_nan()
        || angle_tol < 0.0
        || pos_tol < 0.0
    {
        return None;
    }
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in poses.iter().enumerate() {
        let da = angle_diff(pose.theta, p.theta).abs();
        let dp = (pose.x - p.x).hypot(pose.y - p.y);
        if da <= angle_tol && dp <= pos_tol {
            let score = da / angle_tol.max(f64::MIN_POSITIVE) + dp / pos_tol.max(f64::MIN_POSITIVE);
            if best.is_none_or(|(_, s)| score < s) {
                best = Some((i, score));
            }
        }
    }
    best.map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_and_nearest_win() {
        let poses = [Pose::new(0.0, 0.0, 0.001), Pose::new(0.0, 0.0, -0.001)];
        assert_eq!(
            match_pose(
                &poses,
                &Pose::new(0.0, 0.0, std::f64::consts::TAU - 2e-4),
                0.01,
                0.1
            ),
            Some(1)
        );
        assert_eq!(
            match_pose(&poses, &Pose::new(0.0, 0.0, 0.0008), 0.01, 0.1),
            Some(0)
        );
        assert_eq!(
            match_pose(&poses, &Pose::new(0.2, 0.0, 0.0), 0.01, 0.1),
            None
        );
        assert_eq!(
            match_pose(&poses, &Pose::new(f64::NAN, 0.0, 0.0), 0.01, 0.1),
            None
        );
        assert_eq!(match_pose(&[], &Pose::new(0.0, 0.0, 0.0), 0.01, 0.1), None);
    }
}
