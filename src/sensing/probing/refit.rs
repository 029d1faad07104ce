//! The refit of Algorithm 1's answer: every edge's line fitted to all the readings that touch
//! its interior, the vertices then taken again where consecutive lines cross. A numerical
//! completion the paper does not need (with exact arithmetic §II.F's vertices are exact).
//!
//! The walk places each vertex from the members that confirmed its two lines. Where the lines
//! come from known points a few 1e-5 apart, each placed to the nudge, a line's direction is
//! known only to nudge ÷ 1e-5 rad, and where the two edges turn by 1e-3 rad their crossing
//! moves along them by that error ÷ the turn: a few 1e-7 of the part's size. Yet every reading
//! is exact to rounding. A probe at q that read f, whose nearest point of P lies inside edge t,
//! says u·q − h = f for the edge's outward normal u and offset h; fitted by least squares to all
//! such readings, spread along the edge, the line is known to rounding ÷ their spread.
//!
//! Which edge a reading touches is judged against the answer itself. For q outside a convex
//! polygon, u_t·q − h_t ≤ dist(q, P) for every edge t, with equality exactly for the edge whose
//! interior holds the nearest point; so that edge is the one with the largest u_t·q − h_t, a
//! unimodal function of t where it is positive (the support function of P − q is convex where it
//! is negative). It is found from the edge the ray from the answer's centroid through q crosses,
//! climbing to the largest value. A reading whose foot lies within `margin` of an end of its
//! edge may touch the vertex instead and is left out, as is one the answer misses by more than
//! `loose`. O(m + p log m) for m edges and p readings.

use super::{ProbeRecord, Tolerances};
use crate::geometry::{Point, Vector};

/// The refit's limits, as lengths in world units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Limits {
    /// A reading counts for an edge only if its foot lies this far inside it.
    pub margin: f64,
    /// ... and the answer explains it to within this.
    pub loose: f64,
    /// After the fit every reading must be explained to within this; the worst is dropped
    /// until they are (a reading that touches a vertex reads more than its distance to the line).
    pub fit_tol: f64,
    /// The readings' feet must spread at least this far along the edge, and `spread_frac` of
    /// its length: a tight cluster fixes the line's offset there, not its direction.
    pub min_spread: f64,
    pub spread_frac: f64,
    /// A vertex whose refitted lines cross farther than this from it stays where it was.
    pub max_move: f64,
}

impl Limits {
    /// From the run's tolerances `tol` (in world units, for a known disk of radius `radius`):
    /// `margin` and `max_move` 1000 × `point`, `min_spread` 100 × `point`, `loose`
    /// `inconsistent`, `fit_tol` `zero`, `spread_frac` 1 %; with the defaults, 1e-6, 1e-6,
    /// 1e-7, 1e-9 and 1.2e-11 × R. `None` where `zero` is wider than its default, as
    /// [`Tolerances::for_noise`] makes it: the refit assumes readings exact to rounding. Two
    /// readings of error ±ε 1 % of an edge apart fix its direction only to 200 ε ÷ the edge's
    /// length, worse than the walk's own lines.
    pub fn new(tol: &Tolerances, radius: f64) -> Option<Limits> {
        if tol.zero > Tolerances::default().zero * radius * (1.0 + 1e-9) {
            return None;
        }
        Some(Limits {
            margin: 1000.0 * tol.point,
            loose: tol.inconsistent,
            fit_tol: tol.zero,
            min_spread: 100.0 * tol.point,
            spread_frac: 0.01,
            max_move: 1000.0 * tol.point,
        })
    }
}

/// A line u·x = h with P on the side u·x ≤ h.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Line {
    u: Vector,
    h: f64,
}

impl Line {
    /// The line of the counterclockwise edge a → b.
    fn through(a: Point, b: Point) -> Option<Line> {
        let d = b - a;
        let l = d.norm();
        if l <= 0.0 {
            return None;
        }
        let u = Vector::new(d.y, -d.x) / l;
        Some(Line {
            u,
            h: u.dot(&a.coords),
        })
    }

    /// The edge's direction (u turned a quarter counterclockwise).
    fn dir(&self) -> Vector {
        Vector::new(-self.u.y, self.u.x)
    }

    fn residual(&self, r: &ProbeRecord) -> f64 {
        self.u.dot(&r.point.coords) - self.h - r.reading
    }

    fn cross(&self, o: &Line) -> Option<Point> {
        let det = self.u.x * o.u.y - self.u.y * o.u.x;
        if det.abs() <= 1e-14 {
            return None;
        }
        Some(Point::new(
            (self.h * o.u.y - self.u.y * o.h) / det,
            (self.u.x * o.h - self.h * o.u.x) / det,
        ))
    }
}

/// What the refit found.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Refit {
    pub vertices: Vec<Point>,
    /// Edges whose line was refitted.
    pub refitted: usize,
    /// The largest |u·q − h − f| over the readings kept, against the answer and against the
    /// refitted lines.
    pub before: f64,
    pub after: f64,
}

/// Least squares of u·q − h = f over `rs`: Gauss–Newton in (direction, offset) from `l`, about
/// the readings' mean foot. `None` if their feet spread less than `spread`.
fn fit(l: Line, rs: &[ProbeRecord], spread: f64) -> Option<Line> {
    let mut line = l;
    let k = rs.len() as f64;
    for _ in 0..3 {
        let d = line.dir();
        let mean = rs.iter().map(|r| d.dot(&r.point.coords)).sum::<f64>() / k;
        let (mut sww, mut swr, mut sr) = (0.0, 0.0, 0.0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in rs {
            let w = d.dot(&r.point.coords) - mean;
            let res = line.residual(r);
            sww += w * w;
            swr += w * res;
            sr += res;
            lo = lo.min(w);
            hi = hi.max(w);
        }
        if hi - lo < spread || sww <= 0.0 {
            return None;
        }
        // Linearised, r_i + w_i·dθ − dg = 0 with Σ w_i = 0: dθ from the centred sums, dg the
        // mean residual. The line turns by dθ about its point p0 at the mean foot.
        let dth = -swr / sww;
        let dg = sr / k;
        let (s, c) = dth.sin_cos();
        let u = Vector::new(c * line.u.x - s * line.u.y, s * line.u.x + c * line.u.y);
        let p0 = mean * d + line.h * line.u;
        line = Line {
            u,
            h: u.dot(&p0) + dg,
        };
        // The step's own error is of order dθ² × the spread: below rounding once dθ is.
        if dth.abs() <= 1e-9 {
            break;
        }
    }
    Some(line)
}

/// [`fit`], dropping the worst reading while one is left over `fit_tol`; `None` once fewer
/// than two remain. `rs` is left reordered and shortened.
fn fit_robust(l: Line, rs: &mut Vec<ProbeRecord>, spread: f64, fit_tol: f64) -> Option<Line> {
    while rs.len() >= 2 {
        let line = fit(l, rs, spread)?;
        let (worst, res) = rs
            .iter()
            .map(|r| line.residual(r).abs())
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        if res <= fit_tol {
            return Some(line);
        }
        rs.swap_remove(worst);
    }
    None
}

/// An angle-like key of v, increasing with its angle over (−π, π] (no trigonometry).
fn pseudo_angle(v: Vector) -> f64 {
    let p = v.y / (v.x.abs() + v.y.abs());
    // p runs −1 → 1 over the right half-plane; the left half maps beyond ±1.
    if v.x >= 0.0 {
        p
    } else if v.y >= 0.0 {
        2.0 - p
    } else {
        -2.0 - p
    }
}

/// The edges of a convex, counterclockwise polygon, with what finds the edge nearest a point.
struct Edges<'a> {
    vs: &'a [Point],
    lines: Vec<Line>,
    /// The centroid of the vertices, and their pseudo-angles about it in increasing order from
    /// vertex `first`.
    c: Point,
    first: usize,
    sorted: Vec<f64>,
}

impl<'a> Edges<'a> {
    fn new(vs: &'a [Point]) -> Option<Edges<'a>> {
        let m = vs.len();
        if m < 3 {
            return None;
        }
        let lines: Vec<Line> = (0..m)
            .map(|t| Line::through(vs[t], vs[(t + 1) % m]))
            .collect::<Option<_>>()?;
        let c = Point::from(vs.iter().map(|v| v.coords).sum::<Vector>() / m as f64);
        let keys: Vec<f64> = vs.iter().map(|v| pseudo_angle(v - c)).collect();
        let first = (0..m).min_by(|&a, &b| keys[a].total_cmp(&keys[b]))?;
        let sorted = (0..m).map(|o| keys[(first + o) % m]).collect();
        Some(Edges {
            vs,
            lines,
            c,
            first,
            sorted,
        })
    }

    fn len(&self, t: usize) -> f64 {
        (self.vs[(t + 1) % self.vs.len()] - self.vs[t]).norm()
    }

    /// The edge t with the largest u_t·q − h_t, and that value, for q outside the polygon (module
    /// docs): from the edge the ray from the centroid through q crosses, climbing.
    fn nearest(&self, q: Point) -> Option<(usize, f64)> {
        let m = self.vs.len();
        if q == self.c {
            return None;
        }
        let g = |t: usize| self.lines[t].u.dot(&q.coords) - self.lines[t].h;
        // The ray crosses the edge from the last vertex at or before q's key.
        let o = self
            .sorted
            .partition_point(|&k| k <= pseudo_angle(q - self.c));
        let mut t = (self.first + o + m - 1) % m;
        let mut gt = g(t);
        for _ in 0..m {
            let (a, b) = ((t + m - 1) % m, (t + 1) % m);
            let (ga, gb) = (g(a), g(b));
            if ga > gt && ga >= gb {
                (t, gt) = (a, ga);
            } else if gb > gt {
                (t, gt) = (b, gb);
            } else {
                break;
            }
        }
        Some((t, gt))
    }
}

/// Refits the edges of the convex, counterclockwise `vs` to the readings `rs` (module docs).
/// `None` if `vs` has a repeated vertex or fewer than three.
pub(super) fn refit(vs: &[Point], rs: &[ProbeRecord], lim: &Limits) -> Option<Refit> {
    let m = vs.len();
    let edges = Edges::new(vs)?;
    let lines = &edges.lines;
    // (edge, index in `rs`) of each reading that touches the inside of an edge.
    let mut touch: Vec<(usize, usize)> = Vec::new();
    for (i, r) in rs.iter().enumerate().filter(|(_, r)| r.reading >= 0.0) {
        let Some((t, gt)) = edges.nearest(r.point) else {
            continue;
        };
        let s = lines[t].dir().dot(&(r.point - vs[t]));
        if s >= lim.margin && s <= edges.len(t) - lim.margin && (gt - r.reading).abs() <= lim.loose
        {
            touch.push((t, i));
        }
    }
    // The readings by edge (a counting sort: `start[t]..start[t + 1]` are edge t's).
    let mut start = vec![0usize; m + 1];
    for &(t, _) in &touch {
        start[t + 1] += 1;
    }
    for t in 0..m {
        start[t + 1] += start[t];
    }
    let mut by_edge = vec![0usize; touch.len()];
    let mut fill = start.clone();
    for &(t, i) in &touch {
        by_edge[fill[t]] = i;
        fill[t] += 1;
    }
    let mut new = lines.clone();
    let (mut before, mut after, mut refitted) = (0.0f64, 0.0f64, 0);
    let mut kept = Vec::new();
    for t in (0..m).filter(|&t| start[t + 1] - start[t] >= 2) {
        kept.clear();
        kept.extend(by_edge[start[t]..start[t + 1]].iter().map(|&i| rs[i]));
        let spread = lim.min_spread.max(lim.spread_frac * edges.len(t));
        if let Some(l) = fit_robust(lines[t], &mut kept, spread, lim.fit_tol) {
            for r in &kept {
                before = before.max(lines[t].residual(r).abs());
                after = after.max(l.residual(r).abs());
            }
            new[t] = l;
            refitted += 1;
        }
    }
    let vertices = (0..m)
        .map(|t| {
            let v = vs[t];
            new[(t + m - 1) % m]
                .cross(&new[t])
                .filter(|x| (x - v).norm() <= lim.max_move)
                .unwrap_or(v)
        })
        .collect();
    Some(Refit {
        vertices,
        refitted,
        before,
        after,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cross, point_segment_distance, project_on_segment, Containment};
    use crate::sensing::probing::tests::size;
    use crate::sensing::probing::Family;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::TAU;

    fn limits(r: f64) -> Limits {
        Limits::new(&Tolerances::default().scaled(r), r).expect("exact tolerances")
    }

    fn unit(a: f64) -> Vector {
        Vector::new(a.cos(), a.sin())
    }

    /// The exact reading at q, from the polygon's own distance (not from the refit's lines).
    fn reading(p: &crate::geometry::Polygon, q: Point) -> ProbeRecord {
        ProbeRecord {
            index: 0,
            point: q,
            reading: p.boundary_distance(&q),
        }
    }

    /// Readings off the middle 90 % of every edge, spread along it, each straight out along the edge's normal
    /// by 1e-10 to 0.3 of the size: each touches its edge at the foot.
    fn edge_readings(
        rng: &mut ChaCha8Rng,
        p: &crate::geometry::Polygon,
        per_edge: usize,
    ) -> Vec<ProbeRecord> {
        let vs = p.vertices();
        let (m, sz) = (vs.len(), size(p));
        let mut rs = Vec::new();
        for t in 0..m {
            let (a, b) = (vs[t], vs[(t + 1) % m]);
            let d = b - a;
            let u = Vector::new(d.y, -d.x).normalize();
            for i in 0..per_edge {
                // One foot in each of `per_edge` equal parts of the middle 90 %.
                let part = 0.9 / per_edge as f64;
                let at = 0.05 + part * (i as f64 + rng.random_range(0.0..1.0));
                let foot = a + at * d;
                let off = 10f64.powf(rng.random_range(-10.0..-0.5)) * sz;
                rs.push(reading(p, foot + off * u));
            }
        }
        rs
    }

    /// The climb finds the edge of the nearest point: for points all round random polygons of
    /// every family, at 1e-9 to 2 sizes away, the edge it returns has the largest u·q − h of
    /// all (by brute force), and where the nearest point of P (by the distance to every edge)
    /// lies inside an edge, it is that edge and u·q − h is the distance.
    #[test]
    fn the_climb_finds_the_edge_of_the_nearest_point() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut inside_edge, mut cases) = (0, 0);
        for k in 0..400 {
            let fam = Family::ALL[k % Family::ALL.len()];
            let n = rng.random_range(3..60);
            let p = fam.sample(&mut rng, n);
            let vs = p.vertices();
            let (m, sz) = (vs.len(), size(&p));
            let edges = Edges::new(vs).expect("a polygon");
            for _ in 0..50 {
                let t0 = rng.random_range(0..m);
                let on = vs[t0] + rng.random_range(0.0..1.0) * (vs[(t0 + 1) % m] - vs[t0]);
                let q = on
                    + 10f64.powf(rng.random_range(-9.0..0.3))
                        * sz
                        * unit(rng.random_range(0.0..TAU));
                if p.containment(&q) != Containment::Outside {
                    continue;
                }
                cases += 1;
                let (t, gt) = edges.nearest(q).expect("q is not the centroid");
                let best = (0..m)
                    .map(|s| edges.lines[s].u.dot(&q.coords) - edges.lines[s].h)
                    .fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(
                    gt, best,
                    "polygon {k}, q {q:?}: edge {t} is not the highest"
                );
                let (tb, db) = (0..m)
                    .map(|s| (s, point_segment_distance(&q, &vs[s], &vs[(s + 1) % m])))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("edges");
                let foot = project_on_segment(&q, &vs[tb], &vs[(tb + 1) % m]);
                let ends = (foot - vs[tb]).norm().min((foot - vs[(tb + 1) % m]).norm());
                if ends > 1e-9 * sz {
                    inside_edge += 1;
                    assert_eq!(t, tb, "polygon {k}, q {q:?}");
                    assert!((gt - db).abs() <= 1e-12 * sz, "{gt} against {db}");
                }
            }
        }
        assert!(
            cases > 10_000 && inside_edge > cases / 2,
            "{inside_edge} of {cases}"
        );
    }

    /// A near-flat vertex slid along one of its edges by 3e-7 of the size, as the walk's are,
    /// comes back: over 600 random polygons of every family with readings off every edge, each
    /// vertex of the refit lies within 1e-8 of the size of the true one.
    #[test]
    fn a_slid_vertex_comes_back() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut worst = 0.0f64;
        let mut slid = 0;
        for k in 0..600 {
            let fam = Family::ALL[k % Family::ALL.len()];
            let n = rng.random_range(3..40);
            let p = fam.sample(&mut rng, n);
            let vs = p.vertices();
            let (m, sz) = (vs.len(), size(&p));
            let rs = edge_readings(&mut rng, &p, 3);
            // Slide every vertex whose edges turn by less than 2e-3 along one of its edges
            // (which moves the other edge's line by under 1e-9 of the size, as the walk's
            // lines are known).
            let mut answer = vs.to_vec();
            for t in 0..m {
                let (a, v, b) = (vs[(t + m - 1) % m], vs[t], vs[(t + 1) % m]);
                let turn = cross(&(v - a).normalize(), &(b - v).normalize()).asin();
                if turn < 2e-3 {
                    let along = if rng.random_bool(0.5) { v - a } else { b - v };
                    answer[t] =
                        v + 3e-7 * sz * rng.random_range(-1.0..1.0f64).signum() * along.normalize();
                    slid += 1;
                }
            }
            let f = refit(&answer, &rs, &limits(sz)).expect("a polygon");
            assert_eq!(
                f.refitted, m,
                "polygon {k}: every edge has three readings spread along it"
            );
            for (got, want) in f.vertices.iter().zip(vs) {
                let e = (got - want).norm() / sz;
                worst = worst.max(e);
                assert!(
                    e <= 1e-8,
                    "polygon {k} ({}): a vertex {e:e} of the size off",
                    fam.name()
                );
            }
        }
        assert!(slid > 600, "{slid} vertices slid");
        eprintln!("refit: {slid} slid vertices, worst {worst:e} of the size");
    }

    /// Readings that touch a vertex, or an edge within the margin of its end, bend no line: with
    /// the true polygon as the answer and such readings beside the edges' own, no vertex moves
    /// by more than 1e-10 of the size.
    #[test]
    fn readings_at_vertices_bend_no_line() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for k in 0..400 {
            let fam = Family::ALL[k % Family::ALL.len()];
            let n = rng.random_range(3..40);
            let p = fam.sample(&mut rng, n);
            let vs = p.vertices();
            let (m, sz) = (vs.len(), size(&p));
            let mut rs = edge_readings(&mut rng, &p, 2);
            for t in 0..m {
                let (a, v, b) = (vs[(t + m - 1) % m], vs[t], vs[(t + 1) % m]);
                let (da, db) = ((v - a).normalize(), (b - v).normalize());
                let (ua, ub) = (Vector::new(da.y, -da.x), Vector::new(db.y, -db.x));
                for _ in 0..3 {
                    // In the vertex's normal cone, at 1e-11 to 0.1 of the size.
                    let w = rng.random_range(0.0..1.0);
                    let dir = (w * ua + (1.0 - w) * ub).normalize();
                    let off = 10f64.powf(rng.random_range(-11.0..-1.0)) * sz;
                    rs.push(reading(&p, v + off * dir));
                    // Off the edge within 1e-7 of the vertex, beside it.
                    let foot = v + rng.random_range(0.0..1e-7) * sz * db;
                    rs.push(reading(&p, foot + off * ub));
                }
            }
            let f = refit(vs, &rs, &limits(sz)).expect("a polygon");
            for (got, want) in f.vertices.iter().zip(vs) {
                let e = (got - want).norm() / sz;
                assert!(
                    e <= 1e-10,
                    "polygon {k} ({}): a vertex moved {e:e} of the size",
                    fam.name()
                );
            }
        }
    }

    /// A cluster of readings fixes an edge's offset, not its direction: the edge keeps its line.
    #[test]
    fn a_tight_cluster_leaves_its_edge_alone() {
        let vs = [
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 1.0),
            Point::new(0.0, 1.0),
        ];
        let p = crate::geometry::Polygon::new(vs.to_vec()).expect("a square");
        let mut rs: Vec<ProbeRecord> = (0..3)
            .map(|i| reading(&p, Point::new(1.0 + 1e-4 * i as f64, -0.1)))
            .collect();
        for (a, b) in [(vs[1], vs[2]), (vs[2], vs[3]), (vs[3], vs[0])] {
            let u = Vector::new((b - a).y, -(b - a).x).normalize();
            for s in [0.2, 0.5, 0.8] {
                rs.push(reading(&p, a + s * (b - a) + 0.1 * u));
            }
        }
        // The answer's first edge is tilted by 1e-9: the cluster alone cannot straighten it.
        let mut answer = vs;
        answer[1].y += 2e-9;
        let f = refit(&answer, &rs, &limits(2.0)).expect("a polygon");
        assert_eq!(f.refitted, 3);
        assert!(
            (f.vertices[1] - answer[1]).norm() <= 1e-14,
            "{:?}",
            f.vertices[1]
        );
    }
}
