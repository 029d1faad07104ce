//! Step 1 of the arrangement: split every polygon edge at every point where another edge meets
//! it, merge coincident points, and return the plane graph's vertices and edges.
//!
//! Every combinatorial decision (do two edges cross, touch, overlap?) is an exact orientation
//! predicate on the input coordinates. Only proper crossings create new coordinates; they are
//! computed in floating point from the exact-sign orientation values, so they are accurate to a
//! few ulps of the scene's coordinates. Points closer than the snapping tolerance `tol` (L∞) are
//! merged into one vertex, keeping an input vertex's exact coordinates when the cluster has one.
//! Finally every edge is routed through each merged vertex that lies within `tol` of it, so the
//! straight-line drawing of the graph has no crossing edges (a vertex snapped across an edge it
//! nearly touched would otherwise create one).

use super::super::predicates::{on_segment, orient2d};
use super::super::{point_segment_distance, Point, Polygon};

/// A polygon edge to be split.
struct Seg {
    a: Point,
    b: Point,
    poly: u32,
    /// Point ids on this segment with their parameters in `[0, 1]` (endpoints included).
    splits: Vec<(f64, u32)>,
}

/// The plane graph before faces are traced.
pub(super) struct Graph {
    /// Vertex coordinates.
    pub vertices: Vec<Point>,
    /// Undirected edges `(u, v)` with `u < v` and the polygons whose boundary runs along them.
    pub edges: Vec<(u32, u32, Vec<u32>)>,
}

/// Splits, merges and routes; `tol` is the snapping tolerance in world units.
pub(super) fn build_graph(polys: &[Polygon], tol: f64) -> Graph {
    // Input vertices come first, so they have the smallest ids (see `merge_points`).
    let mut points: Vec<Point> = Vec::new();
    let mut segs: Vec<Seg> = Vec::new();
    for (k, p) in polys.iter().enumerate() {
        let first = points.len() as u32;
        let n = p.len() as u32;
        for v in p.vertices() {
            points.push(*v);
        }
        for i in 0..n {
            let (ia, ib) = (first + i, first + (i + 1) % n);
            segs.push(Seg {
                a: points[ia as usize],
                b: points[ib as usize],
                poly: k as u32,
                splits: vec![(0.0, ia), (1.0, ib)],
            });
        }
    }
    let pairs = candidate_pairs(&segs, tol);
    for &(i, j) in &pairs {
        intersect_pair(&mut segs, i as usize, j as usize, &mut points, tol);
    }
    let rep = merge_points(&points, tol);
    route_near_vertices(&mut segs, &pairs, &points, &rep, tol);
    assemble(&segs, &points, &rep)
}

/// Pairs of segments whose bounding boxes, grown by `tol`, overlap (an x-sorted sweep).
fn candidate_pairs(segs: &[Seg], tol: f64) -> Vec<(u32, u32)> {
    let mut order: Vec<(f64, f64, f64, f64, u32)> = segs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            (
                s.a.x.min(s.b.x) - tol,
                s.a.x.max(s.b.x) + tol,
                s.a.y.min(s.b.y) - tol,
                s.a.y.max(s.b.y) + tol,
                i as u32,
            )
        })
        .collect();
    order.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.4.cmp(&q.4)));
    let mut active: Vec<usize> = Vec::new();
    let mut out = Vec::new();
    for k in 0..order.len() {
        let (lo, _, ylo, yhi, i) = order[k];
        active.retain(|&m| order[m].1 >= lo);
        for &m in &active {
            let o = &order[m];
            if o.2 <= yhi && ylo <= o.3 {
                let j = o.4;
                out.push((i.min(j), i.max(j)));
            }
        }
        active.push(k);
    }
    out.sort_unstable();
    out
}

/// Parameter of `p` along `a → b` by projection.
fn param(a: &Point, b: &Point, p: &Point) -> f64 {
    let ab = b - a;
    ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
}

fn intersect_pair(segs: &mut [Seg], i: usize, j: usize, points: &mut Vec<Point>, tol: f64) {
    let (a, b, c, d) = (segs[i].a, segs[i].b, segs[j].a, segs[j].b);
    let (o1, o2) = (orient2d(&a, &b, &c), orient2d(&a, &b, &d));
    let (o3, o4) = (orient2d(&c, &d, &a), orient2d(&c, &d, &b));
    let proper = o1 != 0.0
        && o2 != 0.0
        && o3 != 0.0
        && o4 != 0.0
        && (o1 > 0.0) != (o2 > 0.0)
        && (o3 > 0.0) != (o4 > 0.0);
    if proper {
        // The orientation values carry exact signs and are accurate to rounding, so this
        // parameter is accurate even for nearly parallel edges.
        let t = o3 / (o3 - o4);
        let p = a + (b - a) * t;
        let id = points.len() as u32;
        points.push(p);
        segs[i].splits.push((t, id));
        let u = param(&c, &d, &p);
        segs[j].splits.push((u, id));
        return;
    }
    // Touching, T-junctions and collinear overlaps: an endpoint of one edge lies on the other
    // (exactly, or within the snapping tolerance). Endpoint ids are the segments' own.
    let ends_j = [(c, segs[j].splits[0].1), (d, segs[j].splits[1].1)];
    let ends_i = [(a, segs[i].splits[0].1), (b, segs[i].splits[1].1)];
    for (p, id) in ends_j {
        let exact = orient2d(&a, &b, &p) == 0.0 && on_segment(&a, &b, &p);
        if exact || point_segment_distance(&p, &a, &b) <= tol {
            segs[i].splits.push((param(&a, &b, &p), id));
        }
    }
    for (p, id) in ends_i {
        let exact = orient2d(&c, &d, &p) == 0.0 && on_segment(&c, &d, &p);
        if exact || point_segment_distance(&p, &c, &d) <= tol {
            segs[j].splits.push((param(&c, &d, &p), id));
        }
    }
}

/// Union of points within `tol` (L∞) of each other; returns each point's representative, whose
/// coordinates are an input vertex's where the cluster has one.
fn merge_points(points: &[Point], tol: f64) -> Vec<u32> {
    let n = points.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            let p = parent[parent[x as usize] as usize];
            parent[x as usize] = p;
            x = p;
        }
        x
    }
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_by(|&p, &q| {
        let (a, b) = (&points[p as usize], &points[q as usize]);
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(p.cmp(&q))
    });
    for k in 0..n {
        let p = &points[order[k] as usize];
        for m in k + 1..n {
            let q = &points[order[m] as usize];
            if q.x - p.x > tol {
                break;
            }
            if (q.y - p.y).abs() <= tol {
                let (ra, rb) = (find(&mut parent, order[k]), find(&mut parent, order[m]));
                if ra != rb {
                    // Keep the smaller id as root: input vertices come first in `points`.
                    let (lo, hi) = (ra.min(rb), ra.max(rb));
                    parent[hi as usize] = lo;
                }
            }
        }
    }
    (0..n as u32).map(|x| find(&mut parent, x)).collect()
}

/// Adds to each segment every merged vertex of a neighbouring segment that lies within `tol`.
///
/// For a pair `(s, r)` only the stretch of `r` within a few `tol` of the line through `s` can
/// hold such vertices; it is an interval of `r`'s parameter, found in O(1), and `r`'s points in
/// it are found by binary search in its sorted split list.
fn route_near_vertices(
    segs: &mut [Seg],
    pairs: &[(u32, u32)],
    points: &[Point],
    rep: &[u32],
    tol: f64,
) {
    for s in segs.iter_mut() {
        s.splits
            .sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    }
    // Snapped coordinates move a point by at most the cluster's spread: keep a margin.
    let margin = 4.0 * tol;
    let mut extra: Vec<Vec<(f64, u32)>> = vec![Vec::new(); segs.len()];
    for &(i, j) in pairs {
        for (s, r) in [(i as usize, j as usize), (j as usize, i as usize)] {
            let (a, b) = (segs[s].a, segs[s].b);
            let (c, d) = (segs[r].a, segs[r].b);
            let ab = b - a;
            let len = ab.norm();
            let side = |p: &Point| (ab.x * (p.y - a.y) - ab.y * (p.x - a.x)) / len;
            let (d0, d1) = (side(&c), side(&d));
            let (lo, hi) = if (d1 - d0).abs() <= f64::EPSILON * (d0.abs() + d1.abs()) {
                if d0.abs() > margin {
                    continue;
                }
                (0.0, 1.0)
            } else {
                let t0 = (-margin - d0) / (d1 - d0);
                let t1 = (margin - d0) / (d1 - d0);
                (t0.min(t1).max(0.0), t0.max(t1).min(1.0))
            };
            if lo > hi {
                continue;
            }
            let sp = &segs[r].splits;
            let first = sp.partition_point(|x| x.0 < lo);
            for &(t, id) in &sp[first..] {
                if t > hi {
                    break;
                }
                let root = rep[id as usize];
                let p = points[root as usize];
                if point_segment_distance(&p, &a, &b) > tol
                    || segs[s].splits.iter().any(|&(_, q)| rep[q as usize] == root)
                    || extra[s].iter().any(|&(_, q)| q == root)
                {
                    continue;
                }
                extra[s].push((param(&a, &b, &p), root));
            }
        }
    }
    for (s, e) in segs.iter_mut().zip(extra) {
        s.splits.extend(e);
    }
}

/// Sub-edges between consecutive merged vertices along each segment, deduplicated, with the
/// polygons whose boundary runs along each (a polygon listed twice cancels out).
fn assemble(segs: &[Seg], points: &[Point], rep: &[u32]) -> Graph {
    let mut raw: Vec<(u32, u32, u32)> = Vec::new();
    let mut chain: Vec<u32> = Vec::new();
    // Position of each representative in the current chain (valid while `chain[pos] == r`).
    let mut pos_in_chain = vec![u32::MAX; points.len()];
    for s in segs {
        let mut sp = s.splits.clone();
        sp.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        chain.clear();
        for &(_, id) in &sp {
            let r = rep[id as usize];
            let p = pos_in_chain[r as usize] as usize;
            if p < chain.len() && chain[p] == r {
                // A cluster met twice along one edge: drop the loop between the visits.
                chain.truncate(p + 1);
            } else {
                pos_in_chain[r as usize] = chain.len() as u32;
                chain.push(r);
            }
        }
        for w in chain.windows(2) {
            raw.push((w[0].min(w[1]), w[0].max(w[1]), s.poly));
        }
    }
    raw.sort_unstable();
    // Dense vertex ids in order of first use.
    let mut dense = vec![u32::MAX; points.len()];
    let mut vertices = Vec::new();
    let mut id_of = |r: u32, vertices: &mut Vec<Point>| -> u32 {
        if dense[r as usize] == u32::MAX {
            dense[r as usize] = vertices.len() as u32;
            vertices.push(points[r as usize]);
        }
        dense[r as usize]
    };
    let mut edges: Vec<(u32, u32, Vec<u32>)> = Vec::new();
    let mut k = 0;
    while k < raw.len() {
        let (u, v) = (raw[k].0, raw[k].1);
        let mut polys: Vec<u32> = Vec::new();
        while k < raw.len() && raw[k].0 == u && raw[k].1 == v {
            let p = raw[k].2;
            if polys.last() == Some(&p) {
                polys.pop();
            } else {
                polys.push(p);
            }
            k += 1;
        }
        if !polys.is_empty() {
            let (a, b) = (id_of(u, &mut vertices), id_of(v, &mut vertices));
            edges.push((a.min(b), a.max(b), polys));
        }
    }
    Graph { vertices, edges }
}
