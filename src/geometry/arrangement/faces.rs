//! Step 2 of the arrangement: a half-edge structure over the plane graph, its face cycles, the
//! outer boundary of each connected component, the containing set of every face, and the
//! attachment of each component, as a hole, to the face it lies in.
//!
//! Angular order around a vertex uses exact orientation predicates on the (snapped) vertex
//! coordinates. The outer cycle of a component is found combinatorially — at its leftmost-lowest
//! vertex the unbounded side is the wedge that contains the direction −x — so no decision rests
//! on the sign of a floating-point area.

use super::bitset::PolySet;
use super::split::Graph;
use super::{ArrangementError, Face};
use crate::geometry::predicates::orient2d;
use crate::geometry::{Containment, Point, Polygon};
use std::cmp::Ordering;

/// The faces of the graph, their containing sets, and the number of connected components.
pub(super) struct Traced {
    pub faces: Vec<Face>,
    pub components: usize,
    pub cycles: usize,
}

/// Which half-plane a direction lies in: 0 for angles in [0, π), 1 for [π, 2π).
#[inline]
fn half(o: &Point, p: &Point) -> u8 {
    if p.y > o.y || (p.y == o.y && p.x > o.x) {
        0
    } else {
        1
    }
}

/// Counterclockwise angular order of directions `o → p` and `o → q`, starting at +x (exact).
fn angle_cmp(o: &Point, p: &Point, q: &Point) -> Ordering {
    half(o, p).cmp(&half(o, q)).then_with(|| {
        let d = orient2d(o, p, q);
        if d > 0.0 {
            Ordering::Less
        } else if d < 0.0 {
            Ordering::Greater
        } else {
            Ordering::Equal
        }
    })
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[parent[x as usize] as usize];
        parent[x as usize] = p;
        x = p;
    }
    x
}

/// Signed area of a vertex ring (shifted to its first vertex for accuracy).
pub(super) fn ring_area(vs: &[Point], ring: &[u32]) -> f64 {
    let o = vs[ring[0] as usize];
    let mut s = 0.0;
    for k in 0..ring.len() {
        let p = vs[ring[k] as usize] - o;
        let q = vs[ring[(k + 1) % ring.len()] as usize] - o;
        s += p.x * q.y - q.x * p.y;
    }
    0.5 * s
}

/// Exact winding-number test of `p` against a ring.
fn ring_contains(vs: &[Point], ring: &[u32], p: &Point) -> Containment {
    let mut w = 0i32;
    for k in 0..ring.len() {
        let a = vs[ring[k] as usize];
        let b = vs[ring[(k + 1) % ring.len()] as usize];
        let o = orient2d(&a, &b, p);
        if o == 0.0 && crate::geometry::predicates::on_segment(&a, &b, p) {
            return Containment::Boundary;
        }
        if a.y <= p.y {
            if b.y > p.y && o > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && o < 0.0 {
            w -= 1;
        }
    }
    if w != 0 {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

pub(super) fn trace(g: &Graph, polys: &[Polygon]) -> Result<Traced, ArrangementError> {
    let vs = &g.vertices;
    let nv = vs.len();
    let ne = g.edges.len();
    let nh = 2 * ne;
    let origin = |h: usize| -> u32 {
        let (u, v, _) = &g.edges[h / 2];
        if h.is_multiple_of(2) {
            *u
        } else {
            *v
        }
    };
    // Outgoing half-edges per vertex, sorted counterclockwise (CSR layout).
    let mut start = vec![0u32; nv + 1];
    for h in 0..nh {
        start[origin(h) as usize + 1] += 1;
    }
    for i in 0..nv {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut out = vec![0u32; nh];
    for h in 0..nh {
        let o = origin(h) as usize;
        out[fill[o] as usize] = h as u32;
        fill[o] += 1;
    }
    let mut pos = vec![0u32; nh];
    for v in 0..nv {
        let o = vs[v];
        let list = &mut out[start[v] as usize..start[v + 1] as usize];
        list.sort_by(|&h1, &h2| {
            let t1 = vs[origin(h1 as usize ^ 1) as usize];
            let t2 = vs[origin(h2 as usize ^ 1) as usize];
            angle_cmp(&o, &t1, &t2)
        });
        for w in list.windows(2) {
            let t1 = vs[origin(w[0] as usize ^ 1) as usize];
            let t2 = vs[origin(w[1] as usize ^ 1) as usize];
            if angle_cmp(&o, &t1, &t2) == Ordering::Equal {
                return Err(ArrangementError::Degenerate(format!(
                    "two edges leave vertex ({}, {}) in the same direction after snapping",
                    o.x, o.y
                )));
            }
        }
        for (k, &h) in list.iter().enumerate() {
            pos[h as usize] = k as u32;
        }
    }
    // next(h): at h's head, the outgoing edge just clockwise of h's twin; faces lie to the left.
    let next = |h: usize| -> usize {
        let t = h ^ 1;
        let v = origin(t) as usize;
        let (s, e) = (start[v] as usize, start[v + 1] as usize);
        let len = e - s;
        out[s + (pos[t] as usize + len - 1) % len] as usize
    };
    let mut cycle_of = vec![u32::MAX; nh];
    let mut cycles: Vec<Vec<u32>> = Vec::new(); // half-edges of each cycle
    for h0 in 0..nh {
        if cycle_of[h0] != u32::MAX {
            continue;
        }
        let c = cycles.len() as u32;
        let mut hs = Vec::new();
        let mut h = h0;
        loop {
            if cycle_of[h] != u32::MAX {
                return Err(ArrangementError::Degenerate(
                    "face walk is not a permutation".into(),
                ));
            }
            cycle_of[h] = c;
            hs.push(h as u32);
            h = next(h);
            if h == h0 {
                break;
            }
        }
        cycles.push(hs);
    }
    // Connected components.
    let mut parent: Vec<u32> = (0..nv as u32).collect();
    for (u, v, _) in &g.edges {
        let (a, b) = (find(&mut parent, *u), find(&mut parent, *v));
        if a != b {
            parent[a.max(b) as usize] = a.min(b);
        }
    }
    let mut comp_of_root = vec![u32::MAX; nv];
    let mut comp = vec![0u32; nv];
    let mut leftmost: Vec<u32> = Vec::new();
    for v in 0..nv {
        let r = find(&mut parent, v as u32) as usize;
        if comp_of_root[r] == u32::MAX {
            comp_of_root[r] = leftmost.len() as u32;
            leftmost.push(v as u32);
        }
        let k = comp_of_root[r];
        comp[v] = k;
        let l = leftmost[k as usize] as usize;
        if (vs[v].x, vs[v].y) < (vs[l].x, vs[l].y) {
            leftmost[k as usize] = v as u32;
        }
    }
    let nc = leftmost.len();
    if nv as i64 - ne as i64 + cycles.len() as i64 != 2 * nc as i64 {
        return Err(ArrangementError::Degenerate(format!(
            "Euler's formula fails: V − E + cycles = {} − {} + {} ≠ 2C = {}",
            nv,
            ne,
            cycles.len(),
            2 * nc
        )));
    }
    // The outer cycle of each component.
    let mut outer_of = vec![0u32; nc];
    let mut is_outer = vec![false; cycles.len()];
    for (k, &l) in leftmost.iter().enumerate() {
        let l = l as usize;
        let o = vs[l];
        let list = &out[start[l] as usize..start[l + 1] as usize];
        let f = list
            .iter()
            .position(|&h| half(&o, &vs[origin(h as usize ^ 1) as usize]) == 1)
            .unwrap_or(list.len());
        let h = list[(f + list.len() - 1) % list.len()] as usize;
        let c = cycle_of[h];
        outer_of[k] = c;
        is_outer[c as usize] = true;
    }
    let rings: Vec<Vec<u32>> = cycles
        .iter()
        .map(|hs| hs.iter().map(|&h| origin(h as usize)).collect())
        .collect();
    let areas: Vec<f64> = rings.iter().map(|r| ring_area(vs, r)).collect();
    for (c, &a) in areas.iter().enumerate() {
        if is_outer[c] == (a > 0.0) && a != 0.0 {
            return Err(ArrangementError::Degenerate(format!(
                "a {} face cycle has signed area {a}",
                if is_outer[c] { "outer" } else { "bounded" }
            )));
        }
    }
    // Containing sets: seed each component's outer side by exact point-in-polygon tests of its
    // leftmost vertex against the polygons of other components, then cross edges, toggling the
    // polygons whose boundary each edge lies on.
    let width = polys.len();
    let mut poly_comp = vec![u32::MAX; width];
    for (u, _, ps) in &g.edges {
        for &p in ps {
            poly_comp[p as usize] = comp[*u as usize];
        }
    }
    let boxes: Vec<(Point, Point)> = polys.iter().map(|p| p.aabb()).collect();
    let mut sets: Vec<Option<PolySet>> = vec![None; cycles.len()];
    let mut seed_sets: Vec<PolySet> = Vec::with_capacity(nc);
    let mut queue: Vec<u32> = Vec::new();
    for k in 0..nc {
        let v = vs[leftmost[k] as usize];
        let mut s = PolySet::new(width);
        for (p, poly) in polys.iter().enumerate() {
            let (lo, hi) = boxes[p];
            if poly_comp[p] == k as u32 || v.x < lo.x || v.x > hi.x || v.y < lo.y || v.y > hi.y {
                continue;
            }
            if poly.containment(&v) == Containment::Inside {
                s.insert(p);
            }
        }
        sets[outer_of[k] as usize] = Some(s.clone());
        seed_sets.push(s);
        queue.push(outer_of[k]);
    }
    while let Some(c) = queue.pop() {
        let here = sets[c as usize].clone().expect("queued cycles have sets");
        for &h in &cycles[c as usize] {
            let c2 = cycle_of[h as usize ^ 1] as usize;
            let mut s = here.clone();
            for &p in &g.edges[h as usize / 2].2 {
                s.toggle(p as usize);
            }
            match &sets[c2] {
                None => {
                    sets[c2] = Some(s);
                    queue.push(c2 as u32);
                }
                Some(t) if *t != s => {
                    return Err(ArrangementError::Degenerate(
                        "containing sets disagree across a face".into(),
                    ));
                }
                Some(_) => {}
            }
        }
    }
    // Faces: every bounded cycle, with the components it directly encloses as holes. The face
    // that holds a component is the smallest bounded cycle of another component around the
    // component's leftmost vertex.
    let mut bounded: Vec<usize> = (0..cycles.len()).filter(|&c| !is_outer[c]).collect();
    bounded.sort_by(|&a, &b| areas[a].total_cmp(&areas[b]).then(a.cmp(&b)));
    let cycle_comp: Vec<u32> = rings.iter().map(|r| comp[r[0] as usize]).collect();
    let cycle_box: Vec<(Point, Point)> = rings
        .iter()
        .map(|r| {
            let mut lo = vs[r[0] as usize];
            let mut hi = lo;
            for &i in r {
                let p = vs[i as usize];
                lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
                hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
            }
            (lo, hi)
        })
        .collect();
    // Faces are listed largest first, so that ties in later choices favour roomy regions.
    let mut face_index = vec![usize::MAX; cycles.len()];
    for (i, &c) in bounded.iter().rev().enumerate() {
        face_index[c] = i;
    }
    let mut faces: Vec<Face> = bounded
        .iter()
        .rev()
        .map(|&c| Face {
            outer: rings[c].clone(),
            holes: Vec::new(),
            containing: sets[c].clone().expect("every cycle is reached"),
            area: areas[c],
        })
        .collect();
    for k in 0..nc {
        let v = vs[leftmost[k] as usize];
        let host = bounded.iter().copied().find(|&c| {
            let (lo, hi) = cycle_box[c];
            cycle_comp[c] != k as u32
                && v.x >= lo.x
                && v.x <= hi.x
                && v.y >= lo.y
                && v.y <= hi.y
                && ring_contains(vs, &rings[c], &v) != Containment::Outside
        });
        let host_set = match host {
            Some(c) => sets[c].as_ref().expect("reached"),
            None => &PolySet::new(width),
        };
        if *host_set != seed_sets[k] {
            return Err(ArrangementError::Degenerate(
                "a component's surroundings disagree with the face that holds it".into(),
            ));
        }
        if let Some(c) = host {
            let f = &mut faces[face_index[c]];
            let hole = rings[outer_of[k] as usize].clone();
            f.area += areas[outer_of[k] as usize];
            f.holes.push(hole);
        }
    }
    Ok(Traced {
        faces,
        components: nc,
        cycles: cycles.len(),
    })
}
