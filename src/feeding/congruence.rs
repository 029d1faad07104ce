//! Which stable poses of a symmetric part place it identically (congruent poses).

use crate::geometry::{Point, Polygon, Pose};

/// For each pose, the indices of the *other* poses that place `polygon` on exactly the same region
/// of the plane (to `tol`, world units): the part's rotational symmetry maps one to the other, so
/// no sensor can tell them apart. Detected by comparing the placed polygons themselves, vertex by
/// vertex under a cyclic shift, not by any assumption about the part.
///
/// Cost: O(n) per pair of poses whose placed centroids already agree (other pairs are rejected in
/// O(1)), so O(m² + k·n) for m poses with k candidate pairs.
pub fn congruent_poses(polygon: &Polygon, poses: &[Pose], tol: f64) -> Vec<Vec<usize>> {
    let c = polygon.centroid();
    let placed_c: Vec<Point> = poses.iter().map(|p| p.apply(&c)).collect();
    let mut out = vec![Vec::new(); poses.len()];
    let mut placed: Vec<Option<Vec<Point>>> = vec![None; poses.len()];
    for i in 0..poses.len() {
        for j in i + 1..poses.len() {
            if (placed_c[i] - placed_c[j]).norm() > tol {
                continue;
            }
            for k in [i, j] {
                if placed[k].is_none() {
                    placed[k] = Some(
                        polygon
                            .vertices()
                            .iter()
                            .map(|v| poses[k].apply(v))
                            .collect(),
                    );
                }
            }
            let (a, b) = (placed[i].as_ref().unwrap(), placed[j].as_ref().unwrap());
            if same_cyclic(a, b, tol) {
                out[i].push(j);
                out[j].push(i);
            }
        }
    }
    out
}

/// Whether `b` is a cyclic shift of `a`, vertex by vertex within `tol`.
fn same_cyclic(a: &[Point], b: &[Point], tol: f64) -> bool {
    let n = a.len();
    if n != b.len() {
        return false;
    }
    (0..n).any(|s| {
        (b[s] - a[0]).norm() <= tol && (0..n).all(|m| (b[(m + s) % n] - a[m]).norm() <= tol)
    })
}
