//! Largest inscribed circles of polygonal regions with holes: the robust sample point of a region
//! (Jia & Erdmann 1994, §3.6: "the sampling point of every region in the region basis was
//! selected as the center of a maximum inscribed circle in that region").
//!
//! The paper finds the centre at a vertex of the medial axis with an O(n⁴) brute force. We use a
//! best-first quadtree search instead (the "polylabel" method): cells are explored in order of
//! the largest distance any point in them could have, `d(c) + h√2` for a cell of half-size `h`
//! centred at `c`, which is a valid bound because the signed boundary distance is 1-Lipschitz.
//! The search stops when no unexplored cell can beat the best centre by more than `precision`,
//! so the returned radius `r` satisfies `r ≤ r* ≤ r + precision` for the true largest radius
//! `r*`; and `r` is the exact (to rounding) distance from the returned centre to the boundary,
//! so a circle of radius `r` about it lies in the region. If the cell budget runs out first, the
//! bound actually achieved is reported in [`InscribedCircle::bound`].

use super::predicates::{on_segment, orient2d};
use super::{point_segment_distance, Point};
use std::collections::BinaryHeap;

/// A circle inside a region, with a bound on how far it is from the largest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InscribedCircle {
    /// The centre: the sample point.
    pub centre: Point,
    /// Distance from the centre to the region's boundary.
    pub radius: f64,
    /// The largest inscribed radius is at most `radius + bound`.
    pub bound: f64,
}

/// Cells explored before the search gives up (keeping its achieved bound).
const CELL_BUDGET: usize = 20_000;

struct Cell {
    c: Point,
    h: f64,
    d: f64,
    max: f64,
}

impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.max == o.max
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.max.total_cmp(&o.max)
    }
}

/// Signed distance from `p` to the region bounded by `outer` and `holes` (positive inside).
pub fn signed_distance(outer: &[Point], holes: &[Vec<Point>], p: &Point) -> f64 {
    let mut d = f64::INFINITY;
    let mut inside = false;
    for ring in std::iter::once(outer).chain(holes.iter().map(|h| h.as_slice())) {
        let n = ring.len();
        for k in 0..n {
            let (a, b) = (ring[k], ring[(k + 1) % n]);
            d = d.min(point_segment_distance(p, &a, &b));
            // Even-odd crossing rule with an exact side test.
            if (a.y > p.y) != (b.y > p.y) {
                let o = orient2d(&a, &b, p);
                if (o > 0.0) == (b.y > a.y) {
                    inside = !inside;
                }
            } else if orient2d(&a, &b, p) == 0.0 && on_segment(&a, &b, p) {
                return 0.0;
            }
        }
    }
    if inside {
        d
    } else {
        -d
    }
}

/// The largest inscribed circle of the region inside `outer` (either orientation) and outside
/// every ring of `holes`, to within `precision` (world units; use a small fraction of the
/// region's size). See the module documentation for the bound.
///
/// ```
/// use tabletop::geometry::{inscribed_circle::largest_inscribed_circle, pt};
/// let square = [pt(0.0, 0.0), pt(4.0, 0.0), pt(4.0, 4.0), pt(0.0, 4.0)];
/// let c = largest_inscribed_circle(&square, &[], 1e-6);
/// assert!((c.radius - 2.0).abs() <= 1e-6);
/// assert!((c.centre - pt(2.0, 2.0)).norm() < 1e-3);
/// ```
///
/// An empty `outer` bounds no region: the answer is then a zero circle at the origin whose
/// `bound` is infinite (nothing is known of the largest radius).
pub fn largest_inscribed_circle(
    outer: &[Point],
    holes: &[Vec<Point>],
    precision: f64,
) -> InscribedCircle {
    let Some(&first) = outer.first() else {
        return InscribedCircle {
            centre: Point::origin(),
            radius: 0.0,
            bound: f64::INFINITY,
        };
    };
    let mut lo = first;
    let mut hi = outer[0];
    for p in outer {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    // Square cells no smaller than 1/64 of the long side, so slivers do not explode the grid.
    let size = w.min(h).max(w.max(h) / 64.0);
    let precision = precision.max(f64::EPSILON * w.max(h));
    let sdf = |p: &Point| signed_distance(outer, holes, p);
    let mk = |c: Point, h: f64| {
        let d = sdf(&c);
        Cell {
            c,
            h,
            d,
            max: d + h * std::f64::consts::SQRT_2,
        }
    };
    let mut heap = BinaryHeap::new();
    let half = size / 2.0;
    // At most 64 cells a side by the choice of `size` (65 for rounding). A region whose extent
    // is a few subnormals has size / 64 = 0: then one cell, not w / 0 = ∞ of them.
    let cells = |ext: f64| {
        let k = (ext / size).ceil();
        if k.is_finite() && k >= 1.0 {
            (k as usize).min(65)
        } else {
            1
        }
    };
    let (nx, ny) = (cells(w), cells(h));
    for i in 0..nx {
        for j in 0..ny {
            let c = Point::new(lo.x + half + i as f64 * size, lo.y + half + j as f64 * size);
            heap.push(mk(c, half));
        }
    }
    // Start from the best of the vertex centroid and the box centre.
    let n = outer.len() as f64;
    let centroid = Point::new(
        outer.iter().map(|p| p.x).sum::<f64>() / n,
        outer.iter().map(|p| p.y).sum::<f64>() / n,
    );
    let mut best = mk(centroid, 0.0);
    let mid = mk(Point::new(lo.x + w / 2.0, lo.y + h / 2.0), 0.0);
    if mid.d > best.d {
        best = mid;
    }
    let mut explored = 0usize;
    let mut converged = true;
    while let Some(cell) = heap.pop() {
        if cell.d > best.d {
            best = Cell { ..cell };
        }
        if cell.max - best.d <= precision {
            // The heap is ordered by `max`: nothing left can do better.
            heap.clear();
            break;
        }
        explored += 1;
        if explored > CELL_BUDGET {
            heap.push(cell);
            converged = false;
            break;
        }
        let q = cell.h / 2.0;
        for (dx, dy) in [(-q, -q), (q, -q), (-q, q), (q, q)] {
            heap.push(mk(Point::new(cell.c.x + dx, cell.c.y + dy), q));
        }
    }
    let bound = if converged {
        precision
    } else {
        heap.peek()
            .map_or(precision, |c| (c.max - best.d).max(precision))
    };
    InscribedCircle {
        centre: best.c,
        radius: best.d.max(0.0),
        bound,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{pt, random::star_polygon};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Two points a subnormal apart on one line: the cell size rounds to 0, and the grid used
    /// to be w / 0 = ∞ cells wide (a loop that filled memory until the process was killed).
    #[test]
    fn a_region_a_subnormal_wide_has_a_one_cell_grid() {
        let c = largest_inscribed_circle(&[pt(0.0, 0.0), pt(5e-324, 0.0)], &[], 1e-3);
        assert_eq!(c.radius, 0.0);
        let c = largest_inscribed_circle(
            &[pt(0.0, 1.0), pt(0.0, 1.0 + f64::EPSILON), pt(4e-323, 1.0)],
            &[],
            0.0,
        );
        assert!(c.radius.is_finite() && c.bound.is_finite());
    }

    #[test]
    fn regular_polygon_radius_is_the_apothem() {
        for n in 3..12 {
            let r = 3.0;
            let ring: Vec<Point> = (0..n)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / n as f64 + 0.3;
                    pt(1.0 + r * a.cos(), -2.0 + r * a.sin())
                })
                .collect();
            let c = largest_inscribed_circle(&ring, &[], 1e-7);
            let apothem = r * (std::f64::consts::PI / n as f64).cos();
            assert!(
                c.radius <= apothem + 1e-9 && c.radius >= apothem - 1e-7,
                "n = {n}"
            );
        }
    }

    #[test]
    fn hole_pushes_the_centre_away() {
        // A 10×10 square with a 2×2 hole in the middle: the best circle sits in a corner pocket,
        // touching two outer sides and the hole's corner; radius r solves
        // (4 − r)√2 = r + ... — checked against a fine grid instead of a formula.
        let outer = vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(0.0, 10.0)];
        let hole = vec![pt(4.0, 4.0), pt(4.0, 6.0), pt(6.0, 6.0), pt(6.0, 4.0)];
        let c = largest_inscribed_circle(&outer, std::slice::from_ref(&hole), 1e-6);
        let mut grid_best: f64 = 0.0;
        for i in 0..=400 {
            for j in 0..=400 {
                let p = pt(i as f64 * 0.025, j as f64 * 0.025);
                grid_best = grid_best.max(signed_distance(&outer, std::slice::from_ref(&hole), &p));
            }
        }
        assert!(
            c.radius + 1e-6 >= grid_best,
            "{} vs grid {}",
            c.radius,
            grid_best
        );
        assert!(c.radius <= grid_best + 0.025 * std::f64::consts::SQRT_2);
        assert!(signed_distance(&outer, &[hole], &c.centre) >= c.radius - 1e-12);
    }

    #[test]
    fn never_worse_than_dense_sampling_on_random_stars() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..40 {
            let n = rng.random_range(3..15);
            let poly = star_polygon(&mut rng, n, 0.3, 2.0);
            let c = largest_inscribed_circle(poly.vertices(), &[], 1e-5);
            // The centre is inside, at the distance claimed.
            assert!(poly.contains(&c.centre));
            assert!((poly.boundary_distance(&c.centre) - c.radius).abs() < 1e-12);
            let (lo, hi) = poly.aabb();
            let m = 120;
            let mut best: f64 = 0.0;
            for i in 0..=m {
                for j in 0..=m {
                    let p = pt(
                        lo.x + (hi.x - lo.x) * i as f64 / m as f64,
                        lo.y + (hi.y - lo.y) * j as f64 / m as f64,
                    );
                    if poly.contains(&p) {
                        best = best.max(poly.boundary_distance(&p));
                    }
                }
            }
            assert!(c.radius + c.bound + 1e-12 >= best);
            assert!(c.bound <= 1e-5 + 1e-12);
        }
    }
}
