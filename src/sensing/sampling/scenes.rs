//! Random scenes of §3.6.1: polygons extracted from an arrangement of random lines by a random
//! walk, scaled to a perimeter and placed uniformly in a square.

use crate::geometry::{Point, Polygon, Pose};
use rand::Rng;
use std::f64::consts::{PI, TAU};

/// The plane graph of an arrangement of random lines, clipped to the unit disc: vertices are
/// the pairwise intersections inside the disc, edges join consecutive intersections along a line.
#[derive(Clone, Debug)]
pub struct LineArrangement {
    vertices: Vec<Point>,
    adjacency: Vec<Vec<u32>>,
}

impl LineArrangement {
    /// `lines ≥ 3` random lines meeting the unit disc (direction uniform, signed distance from
    /// the centre uniform in (−1, 1)). The paper used 100 lines and a topological sweep; any
    /// construction of the same graph will do.
    pub fn random<R: Rng + ?Sized>(rng: &mut R, lines: usize) -> LineArrangement {
        assert!(lines >= 3, "an arrangement needs at least 3 lines");
        let ls: Vec<(Point, Point)> = (0..lines)
            .map(|_| {
                let phi = rng.random::<f64>() * PI;
                let rho = rng.random::<f64>() * 2.0 - 1.0;
                let nrm = Point::new(phi.cos(), phi.sin());
                (
                    Point::new(rho * nrm.x, rho * nrm.y),
                    Point::new(-nrm.y, nrm.x),
                )
            })
            .collect();
        let mut vertices = Vec::new();
        let mut on_line: Vec<Vec<(f64, u32)>> = vec![Vec::new(); lines];
        for i in 0..lines {
            for j in i + 1..lines {
                let (p, d) = ls[i];
                let (q, e) = ls[j];
                let den = d.x * e.y - d.y * e.x;
                if den.abs() < 1e-12 {
                    continue;
                }
                let t = ((q.x - p.x) * e.y - (q.y - p.y) * e.x) / den;
                let x = Point::new(p.x + t * d.x, p.y + t * d.y);
                if x.coords.norm() >= 1.0 {
                    continue;
                }
                let u = (x - q).dot(&e.coords);
                let id = vertices.len() as u32;
                vertices.push(x);
                on_line[i].push((t, id));
                on_line[j].push((u, id));
            }
        }
        let mut adjacency = vec![Vec::new(); vertices.len()];
        for l in &mut on_line {
            l.sort_by(|a, b| a.0.total_cmp(&b.0));
            for w in l.windows(2) {
                adjacency[w[0].1 as usize].push(w[1].1);
                adjacency[w[1].1 as usize].push(w[0].1);
            }
        }
        LineArrangement {
            vertices,
            adjacency,
        }
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }

    /// A random polygon: the first cycle of at least `min_vertices` corners closed by a
    /// non-backtracking random walk on the graph. Shorter cycles are erased from the walk as they
    /// close (a loop-erased walk), which is our reading of the paper's "first valid cycle
    /// occurring in a random walk". A cycle of a plane graph is a simple polygon; vertices where
    /// the walk goes straight on along one line are dropped.
    pub fn random_polygon<R: Rng + ?Sized>(&self, rng: &mut R, min_vertices: usize) -> Polygon {
        let nv = self.vertices.len();
        assert!(nv >= 3, "the arrangement has too few vertices");
        loop {
            let mut path: Vec<u32> = vec![rng.random_range(0..nv) as u32];
            let mut at = vec![u32::MAX; nv];
            at[path[0] as usize] = 0;
            for _ in 0..20 * nv {
                let cur = *path.last().expect("non-empty") as usize;
                let prev = if path.len() >= 2 {
                    Some(path[path.len() - 2])
                } else {
                    None
                };
                let opts: Vec<u32> = self.adjacency[cur]
                    .iter()
                    .copied()
                    .filter(|&w| Some(w) != prev)
                    .collect();
                let next = if opts.is_empty() {
                    match prev {
                        Some(p) => p,
                        None => break,
                    }
                } else {
                    opts[rng.random_range(0..opts.len())]
                };
                let k = at[next as usize];
                if k == u32::MAX {
                    at[next as usize] = path.len() as u32;
                    path.push(next);
                    continue;
                }
                let cycle: Vec<Point> = path[k as usize..]
                    .iter()
                    .map(|&v| self.vertices[v as usize])
                    .collect();
                if cycle.len() >= 3 {
                    if let Ok(p) = Polygon::new(cycle) {
                        if p.len() >= min_vertices {
                            return p;
                        }
                    }
                }
                for &v in &path[k as usize + 1..] {
                    at[v as usize] = u32::MAX;
                }
                path.truncate(k as usize + 1);
            }
        }
    }
}

/// `poly` translated so its centroid is at the origin and scaled to the given perimeter.
pub fn scaled_to_perimeter(poly: &Polygon, perimeter: f64) -> Polygon {
    let c = poly.centroid();
    poly.translated(&(-c.coords))
        .scaled(perimeter / poly.perimeter())
}

/// The diameter (largest vertex distance) of a polygon.
pub fn diameter(poly: &Polygon) -> f64 {
    let vs = poly.vertices();
    let mut d: f64 = 0.0;
    for (i, a) in vs.iter().enumerate() {
        for b in &vs[i + 1..] {
            d = d.max((a - b).norm());
        }
    }
    d
}

/// A pose of `poly` "uniform" in the square `[0, side]²` as in §3.6.1: the orientation uniform in
/// `[0, 2π)`, then the position uniform over the rectangle of positions at which the rotated
/// polygon lies in the square. Orientations at which it does not fit are redrawn; `None` if the
/// polygon is wider than the square's diagonal allows at every tried orientation.
pub fn uniform_pose_in_square<R: Rng + ?Sized>(
    rng: &mut R,
    poly: &Polygon,
    side: f64,
) -> Option<Pose> {
    for _ in 0..1000 {
        let theta = rng.random::<f64>() * TAU;
        let rotated = poly.transformed(&Pose::new(0.0, 0.0, theta));
        let (lo, hi) = rotated.aabb();
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        if w > side || h > side {
            continue;
        }
        let x = -lo.x + rng.random::<f64>() * (side - w);
        let y = -lo.y + rng.random::<f64>() * (side - h);
        return Some(Pose::new(x, y, theta));
    }
    None
}
