//! Triangulation (ear clipping) and convex decomposition (Hertel–Mehlhorn) of simple polygons.

use super::predicates::{orient2d, orientation, Orientation};
use super::{Point, Polygon};

/// Triangulates a simple polygon by ear clipping with exact predicates. Returns `n − 2`
/// triangles as index triples into `poly.vertices()`, each counterclockwise. O(n²).
pub fn triangulate(poly: &Polygon) -> Vec<[usize; 3]> {
    let vs = poly.vertices();
    let mut idx: Vec<usize> = (0..vs.len()).collect();
    let mut tris = Vec::with_capacity(vs.len().saturating_sub(2));
    let mut guard = 0usize;
    let mut i = 0usize;
    while idx.len() > 3 {
        let m = idx.len();
        let (a, b, c) = (idx[(i + m - 1) % m], idx[i % m], idx[(i + 1) % m]);
        if is_ear(vs, &idx, a, b, c) {
            tris.push([a, b, c]);
            idx.remove(i % m);
            guard = 0;
            if i >= idx.len() {
                i = 0;
            }
        } else {
            i = (i + 1) % m;
            guard += 1;
            if guard > 2 * m {
                // Cannot happen for a valid simple polygon (two-ears theorem); fall back to a fan
                // of what is left so callers still get a cover.
                for k in 1..idx.len() - 1 {
                    tris.push([idx[0], idx[k], idx[k + 1]]);
                }
                return tris;
            }
        }
    }
    tris.push([idx[0], idx[1], idx[2]]);
    tris
}

fn is_ear(vs: &[Point], idx: &[usize], a: usize, b: usize, c: usize) -> bool {
    if orient2d(&vs[a], &vs[b], &vs[c]) <= 0.0 {
        return false;
    }
    idx.iter().all(|&k| {
        if k == a || k == b || k == c {
            return true;
        }
        let p = &vs[k];
        // Strictly outside, or a vertex coinciding with a corner (not possible: no repeats).
        !(orientation(&vs[a], &vs[b], p) != Orientation::Right
            && orientation(&vs[b], &vs[c], p) != Orientation::Right
            && orientation(&vs[c], &vs[a], p) != Orientation::Right)
    })
}

/// Splits a simple polygon into convex pieces (Hertel–Mehlhorn: triangulate, then remove
/// diagonals whose removal keeps both sides convex). At most four times the optimal number of
/// pieces. Each piece is a counterclockwise vertex list; a convex polygon comes back whole.
pub fn convex_decomposition(poly: &Polygon) -> Vec<Vec<Point>> {
    let vs = poly.vertices();
    if poly.is_convex() {
        return vec![vs.to_vec()];
    }
    let mut pieces: Vec<Vec<usize>> = triangulate(poly).into_iter().map(|t| t.to_vec()).collect();
    let mut merged = true;
    while merged {
        merged = false;
        'outer: for i in 0..pieces.len() {
            for j in (i + 1)..pieces.len() {
                if let Some(u) = merge_if_convex(vs, &pieces[i], &pieces[j]) {
                    pieces[i] = u;
                    pieces.swap_remove(j);
                    merged = true;
                    break 'outer;
                }
            }
        }
    }
    pieces
        .into_iter()
        .map(|p| p.into_iter().map(|k| vs[k]).collect())
        .collect()
}

/// If pieces `p` and `q` share an edge (a diagonal) and their union is convex, the union.
fn merge_if_convex(vs: &[Point], p: &[usize], q: &[usize]) -> Option<Vec<usize>> {
    let (np, nq) = (p.len(), q.len());
    for i in 0..np {
        let (a, b) = (p[i], p[(i + 1) % np]);
        for j in 0..nq {
            if q[j] == b && q[(j + 1) % nq] == a {
                // Union: p from b around to a, then q from a around to b (excluding endpoints).
                let mut u = Vec::with_capacity(np + nq - 2);
                for k in 0..np {
                    u.push(p[(i + 1 + k) % np]);
                }
                for k in 2..nq {
                    u.push(q[(j + k) % nq]);
                }
                let n = u.len();
                let convex = (0..n).all(|k| {
                    orient2d(&vs[u[(k + n - 1) % n]], &vs[u[k]], &vs[u[(k + 1) % n]]) > 0.0
                });
                return convex.then_some(u);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{pt, random};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn area(pts: &[Point]) -> f64 {
        crate::geometry::polygon::signed_area(pts)
    }

    #[test]
    fn pieces_are_convex_and_tile_the_polygon() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        for n in 3..60 {
            let poly = random::star_polygon(&mut rng, n, 0.3, 1.0);
            let tris = triangulate(&poly);
            assert_eq!(tris.len(), poly.len() - 2);
            let ta: f64 = tris
                .iter()
                .map(|t| area(&[poly.vertex(t[0]), poly.vertex(t[1]), poly.vertex(t[2])]))
                .sum();
            assert!((ta - poly.area()).abs() < 1e-9 * poly.area().max(1.0));
            let pieces = convex_decomposition(&poly);
            let total: f64 = pieces.iter().map(|p| area(p)).sum();
            assert!((total - poly.area()).abs() < 1e-9);
            for p in &pieces {
                assert!(area(p) > 0.0);
                let m = p.len();
                for k in 0..m {
                    assert!(orient2d(&p[(k + m - 1) % m], &p[k], &p[(k + 1) % m]) > 0.0);
                }
                // Each piece's centroid lies inside the polygon.
                let c = Polygon::new(p.clone()).unwrap().centroid();
                assert!(poly.contains(&c));
            }
        }
    }

    #[test]
    fn l_shape_needs_two_pieces() {
        let l = Polygon::new(vec![
            pt(0.0, 0.0),
            pt(2.0, 0.0),
            pt(2.0, 1.0),
            pt(1.0, 1.0),
            pt(1.0, 2.0),
            pt(0.0, 2.0),
        ])
        .unwrap();
        assert_eq!(convex_decomposition(&l).len(), 2);
    }
}
