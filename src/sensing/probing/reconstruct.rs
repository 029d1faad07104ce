//! Algorithm 1 of Adler, Panahi, van der Stappen & Goldberg (§III): determine an unknown convex
//! polygon inside a known disk with at most 3.5n + k + 2 proximity probes.

use super::kit::rot90;
use super::ring::{Contradiction, Corner, Kind, Ring};
use super::{Disk, ProbeOptions, ProbeOracle, ProbeRecord, ProbingError};
use crate::geometry::{cross, Containment, ConvexPolygon, Point, Vector};

/// The result of [`reconstruct`].
#[derive(Clone, Debug)]
pub struct Reconstruction {
    /// The polygon's vertices, counterclockwise (confirmed vertices V_c).
    pub vertices: Vec<Point>,
    /// Every probe, in order.
    pub probes: Vec<ProbeRecord>,
    /// Number of acute interior angles of the reconstructed polygon (the paper's k ≤ 3).
    pub acute: usize,
    /// The paper's bound 3.5n + k + 2 for the reconstructed n and k (Theorem IV.9).
    pub bound: f64,
    /// Probes made in Phase 1 (until the first edge was confirmed).
    pub phase1_probes: usize,
    /// A snapshot of the final state for figures: the cp-disks and query points.
    pub figure: FigureState,
}

impl Reconstruction {
    /// Number of probes used.
    pub fn count(&self) -> usize {
        self.probes.len()
    }
}

/// What a figure like the paper's Fig. 1 draws: every p-disk, the cp-disks left at the end, the
/// corners of ∂R (the query set Q) and the known disk.
#[derive(Clone, Debug, Default)]
pub struct FigureState {
    /// The known disk D.
    pub disk: Option<Disk>,
    /// Condensed cp-disks: contact point and the unit direction of L(C*) (clockwise).
    pub condensed: Vec<(Point, Vector)>,
    /// Uncondensed cp-disks (centre, radius).
    pub open_disks: Vec<Disk>,
    /// Corners of ∂R not at confirmed vertices (Q), with whether each is in Q*.
    pub query: Vec<(Point, bool)>,
}

/// The paper's bound 3.5n + k + 2 (Theorem IV.9).
pub fn probe_bound(n: usize, k: usize) -> f64 {
    3.5 * n as f64 + k as f64 + 2.0
}

/// Number of acute interior angles of a convex polygon given by its vertices (either order).
pub fn acute_angles(vs: &[Point]) -> usize {
    let n = vs.len();
    (0..n)
        .filter(|&i| {
            let a = vs[(i + n - 1) % n] - vs[i];
            let b = vs[(i + 1) % n] - vs[i];
            // Relative slack: a right angle that rounding tilts is not acute.
            a.dot(&b) > 1e-9 * a.norm() * b.norm()
        })
        .count()
}

/// Determines an unknown convex polygon P ⊂ Int(D) from proximity probes: Algorithm 1 of Adler,
/// Panahi, van der Stappen & Goldberg ("Efficient Proximity Probing Algorithms for Metrology",
/// §III), within 3.5n + k + 2 probes (Theorem IV.9).
///
/// The run keeps the clockwise ring X of cp-disks (§II.B–C), the corners of the
/// neighbour-infeasible region R (§II.D–E) as the query set Q and its subset Q* (§II.F), and
/// - probes one point of ∂D, then, in **Phase 1**, points of Q* (else Q), most recent first,
///   until an edge is confirmed;
/// - in **Phase 2** walks the edges clockwise: with e_{t−1} confirmed it probes ρ(l, R̄), the
///   last point of the confirmed line in the closure of the feasible region (case b), or, when
///   that point is on an nf-arc ζ(i), the other end of ζ(i) ∩ ∂R (case c); at a confirmed vertex
///   it runs *Next Edge* (case a), probing the far end of the last condensed line at the vertex;
/// - after every probe condenses it with its two neighbours in X, and confirms contacts, vertices
///   and edges from the local corners (§II.F).
///
/// Each probe's choice and update touches O(1) cp-disks, so a run is O(n) after Phase 1; the
/// Phase 1 query stack is amortised O(1).
///
/// Decisions where the paper is exact and we are not: see [`super::Tolerances`]; every probe
/// point is pushed `nudge` into R so that a vertex computed on ∂P does not read −1. A reading
/// of −1 (only possible with noise) stops the run with [`ProbingError::ProbeInside`]; an empty
/// feasible arc with [`ProbingError::Inconsistent`]; the probe budget with
/// [`ProbingError::BudgetExceeded`]. The run never loops: every loop is capped.
///
/// ```
/// use tabletop::geometry::{pt, Polygon};
/// use tabletop::sensing::probing::{reconstruct, Disk, PolygonOracle, ProbeOptions};
/// let tri = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(0.5, 1.5)]).unwrap();
/// let mut oracle = PolygonOracle::new(tri.clone());
/// let disk = Disk::new(pt(0.8, 0.5), 3.0).unwrap();
/// let r = reconstruct(&mut oracle, disk, &ProbeOptions::default()).unwrap();
/// assert_eq!(r.vertices.len(), 3);
/// for v in tri.vertices() {
///     assert!(r.vertices.iter().any(|w| (w - v).norm() < 1e-9));
/// }
/// assert!(r.count() as f64 <= r.bound);
/// ```
pub fn reconstruct(
    oracle: &mut dyn ProbeOracle,
    disk: Disk,
    opts: &ProbeOptions,
) -> Result<Reconstruction, ProbingError> {
    let disk = Disk::new(disk.center, disk.radius)?;
    if opts.max_probes < 2 {
        return Err(ProbingError::BadOption(format!(
            "max_probes = {}: at least 2 are needed",
            opts.max_probes
        )));
    }
    if !opts.start_angle.is_finite() {
        return Err(ProbingError::BadOption("start_angle is not finite".into()));
    }
    let mut run = Run {
        oracle,
        probes: Vec::new(),
        ring: None,
        disk,
        tol: opts.tolerances.scaled(disk.radius),
        budget: opts.max_probes,
        stack: Vec::new(),
        first_edge: None,
        verify: opts.verify,
    };
    run.go(opts.start_angle)
}

struct Run<'o> {
    oracle: &'o mut dyn ProbeOracle,
    probes: Vec<ProbeRecord>,
    ring: Option<Ring>,
    disk: Disk,
    tol: super::Tolerances,
    budget: usize,
    /// Phase 1 query stack: nodes whose corner changed, most recent last.
    stack: Vec<usize>,
    first_edge: Option<(usize, usize)>,
    verify: bool,
}

/// Where a probe's disk goes in X.
#[derive(Clone, Copy)]
struct Placement {
    after: usize,
    at_q: bool,
}

impl<'o> Run<'o> {
    fn ring(&mut self) -> &mut Ring {
        self.ring
            .as_mut()
            .expect("ring exists after the first probe")
    }

    fn contradiction(&self, c: Contradiction) -> ProbingError {
        ProbingError::Inconsistent {
            probes: self.probes.len(),
            what: c.0,
        }
    }

    /// Probes `x` (pushed `nudge` along `nrm`) and returns the reading.
    fn read(&mut self, x: Point, nrm: Vector) -> Result<(Point, f64), ProbingError> {
        if self.probes.len() >= self.budget {
            return Err(ProbingError::BudgetExceeded {
                budget: self.budget,
            });
        }
        let x = x + self.tol.nudge * nrm;
        let index = self.probes.len();
        let f = self.oracle.probe(x);
        self.probes.push(ProbeRecord {
            index,
            point: x,
            reading: f,
        });
        if f == -1.0 {
            return Err(ProbingError::ProbeInside { index, point: x });
        }
        if !(f.is_finite() && f >= 0.0) {
            return Err(ProbingError::BadReading {
                index,
                point: x,
                reading: f,
            });
        }
        Ok((x, if f <= self.tol.zero { 0.0 } else { f }))
    }

    fn go(&mut self, start_angle: f64) -> Result<Reconstruction, ProbingError> {
        let d = self.disk;
        let x0 = d.center + d.radius * super::kit::dir(start_angle);
        let (x0, r0) = self.read(x0, Vector::zeros())?;
        if r0 <= 0.0 {
            return Err(ProbingError::NotInsideDisk {
                point: x0,
                reading: r0,
            });
        }
        self.ring = Some(Ring::new(d, self.tol, Kind::Disk { c: x0, r: r0 }));
        // Phase 1.
        let mut guard = 0usize;
        while self.first_edge.is_none() {
            guard += 1;
            if guard > self.budget + 10 {
                return Err(ProbingError::BudgetExceeded {
                    budget: self.budget,
                });
            }
            let (x, nrm, place) = self.phase1_choice()?;
            self.probe_and_insert(x, nrm, place)?;
        }
        let phase1 = self.probes.len();
        let vs = self.phase2()?;
        let mut vertices = vs;
        vertices.reverse(); // clockwise walk → counterclockwise
        if self.verify {
            self.check_against_readings(&vertices)?;
        }
        let acute = acute_angles(&vertices);
        let bound = probe_bound(vertices.len(), acute);
        let figure = self.figure();
        Ok(Reconstruction {
            vertices,
            probes: std::mem::take(&mut self.probes),
            acute,
            bound,
            phase1_probes: phase1,
            figure,
        })
    }

    /// A posteriori check: the reconstructed polygon must be convex and explain every reading
    /// (to `inconsistent`); otherwise the run reports [`ProbingError::Inconsistent`] instead of
    /// a wrong polygon. O(n) per probe.
    fn check_against_readings(&self, vs: &[Point]) -> Result<(), ProbingError> {
        let poly = ConvexPolygon::new(vs.to_vec()).map_err(|e| ProbingError::Inconsistent {
            probes: self.probes.len(),
            what: format!("the confirmed vertices do not form a convex polygon ({e})"),
        })?;
        for pr in &self.probes {
            // Signed distance, so that a probe rounding onto the wrong side of ∂P compares well.
            let b = poly.boundary_distance(&pr.point);
            let d = if poly.containment(&pr.point) == Containment::Inside {
                -b
            } else {
                b
            };
            if (d - pr.reading).abs() > self.tol.inconsistent {
                return Err(ProbingError::Inconsistent {
                    probes: self.probes.len(),
                    what: format!(
                        "the reconstructed polygon is at {d} from probe {} but it read {}",
                        pr.index, pr.reading
                    ),
                });
            }
        }
        Ok(())
    }

    /// Phase 1: a point of Q*, else of Q (most recently created first).
    fn phase1_choice(&mut self) -> Result<(Point, Vector, Placement), ProbingError> {
        let ring = self.ring.as_ref().expect("ring");
        if ring.len == 1 {
            let i = ring.head;
            let (c, r) = ring.kind(i).as_disk();
            let pts = match ring.kind(i) {
                Kind::Disk { .. } => {
                    super::kit::circle_circle(c, r, d_c(ring), ring.d.radius, self.tol.tangent)
                }
                Kind::Cond { p, n } => {
                    let u = super::kit::rot_cw(n);
                    super::kit::line_circle(p, u, d_c(ring), ring.d.radius, self.tol.tangent)
                        .into_iter()
                        .map(|t| p + t * u)
                        .collect()
                }
            };
            let q = pts
                .first()
                .copied()
                .ok_or_else(|| ProbingError::Inconsistent {
                    probes: self.probes.len(),
                    what: "the first probe disk does not meet the known disk's boundary".into(),
                })?;
            let out = (q - ring.d.center).normalize();
            return Ok((
                q,
                out,
                Placement {
                    after: i,
                    at_q: true,
                },
            ));
        }
        // Scan the stack from the top for Q*, remembering the first Q.
        let mut fallback: Option<(Point, Vector, usize)> = None;
        let mut k = self.stack.len();
        while k > 0 {
            k -= 1;
            let a = self.stack[k];
            if !ring.nodes[a].alive {
                self.stack.remove(k);
                continue;
            }
            match ring.corner_q(a) {
                Some((p, nrm, true)) => {
                    return Ok((
                        p,
                        nrm,
                        Placement {
                            after: a,
                            at_q: true,
                        },
                    ))
                }
                Some((p, nrm, false)) => {
                    if fallback.is_none() {
                        fallback = Some((p, nrm, a));
                    }
                }
                None => {
                    self.stack.remove(k);
                }
            }
        }
        if fallback.is_none() {
            // The stack may have lost a corner that is still a query point: scan the ring.
            let mut i = ring.head;
            for _ in 0..ring.len {
                match ring.corner_q(i) {
                    Some((p, nrm, true)) => {
                        return Ok((
                            p,
                            nrm,
                            Placement {
                                after: i,
                                at_q: true,
                            },
                        ))
                    }
                    Some((p, nrm, false)) if fallback.is_none() => fallback = Some((p, nrm, i)),
                    _ => {}
                }
                i = ring.next(i);
            }
        }
        let (p, nrm, a) = fallback.ok_or_else(|| ProbingError::Inconsistent {
            probes: self.probes.len(),
            what: "the query set is empty but no edge is confirmed".into(),
        })?;
        Ok((
            p,
            nrm,
            Placement {
                after: a,
                at_q: true,
            },
        ))
    }

    /// Probes, inserts the new disk into X after `place.after`, condenses it with its
    /// neighbours and propagates confirmations (§III.B).
    fn probe_and_insert(
        &mut self,
        x: Point,
        nrm: Vector,
        place: Placement,
    ) -> Result<(), ProbingError> {
        let (x, r) = self.read(x, nrm)?;
        let tol = self.tol;
        let ring = self.ring();
        let a = place.after;
        let id = ring.insert_after(a, Kind::Disk { c: x, r });
        if r == 0.0 {
            ring.nodes[id].vertex = place.at_q;
        }
        let b = ring.next(id);
        let mut work: Vec<(usize, Point)> = Vec::new();
        let mut alive_new = true;
        for j in [a, b] {
            if !alive_new || j == id || !ring.nodes[j].alive {
                continue;
            }
            let kn = ring.kind(id);
            let (x, r) = kn.as_disk();
            match (kn, ring.kind(j)) {
                (Kind::Disk { .. }, Kind::Disk { c: cj, r: rj }) if rj > 0.0 => {
                    let dxy = (x - cj).norm();
                    if r == 0.0 {
                        if (dxy - rj).abs() <= tol.zero {
                            work.push((j, x));
                        }
                    } else if dxy + r <= rj + tol.contain {
                        // C_new ⊂ C_j: they touch P at one point; keep the zero-disk there with
                        // H(C_j, p).
                        let p = if dxy > 0.0 {
                            cj + rj * (x - cj) / dxy
                        } else {
                            x
                        };
                        ring.nodes[j].kind = Kind::Cond {
                            p,
                            n: (cj - p) / rj,
                        };
                        ring.remove(id);
                        alive_new = false;
                        work.push((j, p));
                    } else if dxy + rj <= r + tol.contain {
                        let p = if dxy > 0.0 {
                            x + r * (cj - x) / dxy
                        } else {
                            cj
                        };
                        ring.nodes[id].kind = Kind::Cond { p, n: (x - p) / r };
                        ring.remove(j);
                        work.push((id, p));
                    }
                }
                (Kind::Disk { .. }, kj) => {
                    if let Some(q) = kj.known_point() {
                        let dq = (x - q).norm();
                        if r == 0.0 {
                            if dq <= tol.point {
                                let v = ring.nodes[id].vertex;
                                ring.nodes[j].vertex |= v;
                                ring.remove(id);
                                alive_new = false;
                            }
                        } else if (dq - r).abs() <= tol.zero {
                            ring.nodes[id].kind = Kind::Cond {
                                p: q,
                                n: (x - q) / r,
                            };
                            work.push((id, q));
                        }
                    }
                }
                _ => {}
            }
        }
        if alive_new {
            if let Kind::Disk { c, r: 0.0 } = ring.kind(id) {
                work.push((id, c));
            }
        }
        let anchor = if alive_new {
            id
        } else {
            ring.alive_at_or_before(a)
        };
        let res = self.settle(anchor, work);
        if std::env::var_os("PROBE_DEBUG").is_some() {
            eprintln!(
                "after probe {} at ({:.6},{:.6}) r={r:.6}:\n{}",
                self.probes.len() - 1,
                x.x,
                x.y,
                self.ring.as_ref().expect("ring").dump()
            );
        }
        res
    }

    /// Recomputes corners around `m`, then condenses every cp-disk whose contact became known,
    /// until nothing changes (capped).
    fn settle(&mut self, m: usize, mut work: Vec<(usize, Point)>) -> Result<(), ProbingError> {
        let mut touched: Vec<usize> = vec![m];
        let mut guard = 0usize;
        loop {
            guard += 1;
            if guard > 10_000 {
                return Err(ProbingError::Inconsistent {
                    probes: self.probes.len(),
                    what: "condensation did not settle".into(),
                });
            }
            while let Some((i, p)) = work.pop() {
                let more = self.condense_at(i, p);
                for j in more {
                    touched.push(j);
                }
                touched.push(self.ring().alive_at_or_before(i));
            }
            // Recompute corners around everything touched.
            let mut around: Vec<usize> = Vec::new();
            {
                let ring = self.ring.as_ref().expect("ring");
                if ring.len <= 8 {
                    let mut i = ring.head;
                    for _ in 0..ring.len {
                        around.push(i);
                        i = ring.next(i);
                    }
                } else {
                    for &t in &touched {
                        let t = ring.alive_at_or_before(t);
                        let mut w = ring.prev(ring.prev(t));
                        for _ in 0..4 {
                            around.push(w);
                            w = ring.next(w);
                        }
                    }
                }
            }
            touched.clear();
            self.refine_edge_lines(&around);
            let passes = if self.ring().len <= 8 { 3 } else { 2 };
            for _ in 0..passes {
                for &i in &around {
                    if self.ring().nodes[i].alive {
                        self.ring().compute_corner(i);
                    }
                }
            }
            for &i in &around {
                self.stack.push(i);
            }
            // Which disks now have a determined contact?
            let mut check: Vec<usize> = Vec::new();
            {
                let ring = self.ring.as_ref().expect("ring");
                for &i in &around {
                    if !ring.nodes[i].alive {
                        continue;
                    }
                    check.push(i);
                    check.push(ring.next(i));
                }
            }
            check.sort_unstable();
            check.dedup();
            for i in check {
                let ring = self.ring.as_ref().expect("ring");
                if !ring.nodes[i].alive || ring.len < 3 {
                    continue;
                }
                match ring.determined_contact(i) {
                    Ok(Some(p)) => work.push((i, p)),
                    Ok(None) => {}
                    Err(c) => return Err(self.contradiction(c)),
                }
            }
            // Edges confirmed among the window (Phase 1 stops at the first).
            if self.first_edge.is_none() {
                let ring = self.ring.as_ref().expect("ring");
                for &i in &around {
                    if ring.nodes[i].alive && self.edge_joined(i, ring.next(i)) {
                        self.first_edge = Some((i, ring.next(i)));
                        break;
                    }
                }
            }
            if work.is_empty() {
                return Ok(());
            }
        }
    }

    /// Node `i`'s contact is the point `p` of P: make it a condensed zero-disk with H(C_i, p), and
    /// condense every neighbour whose circle passes through `p` (they touch P there too).
    /// Returns the nodes changed.
    fn condense_at(&mut self, i: usize, p: Point) -> Vec<usize> {
        let tol = self.tol;
        let ring = self.ring();
        let mut changed = Vec::new();
        if !ring.nodes[i].alive {
            return changed;
        }
        if let Kind::Disk { c, r } = ring.kind(i) {
            if r > 0.0 {
                let n = (c - p) / (c - p).norm().max(f64::MIN_POSITIVE);
                ring.nodes[i].kind = Kind::Cond { p, n };
                changed.push(i);
            }
        }
        // Neighbours through p, walking outwards while they touch p.
        for dir in [false, true] {
            let mut j = if dir { ring.next(i) } else { ring.prev(i) };
            for _ in 0..6 {
                if j == i || !ring.nodes[j].alive {
                    break;
                }
                let nextj = if dir { ring.next(j) } else { ring.prev(j) };
                match ring.kind(j) {
                    Kind::Disk { c, r } if r > 0.0 && ((c - p).norm() - r).abs() <= tol.zero => {
                        ring.nodes[j].kind = Kind::Cond { p, n: (c - p) / r };
                        changed.push(j);
                    }
                    Kind::Disk { c, r } if r == 0.0 && (c - p).norm() <= tol.point => {
                        // A zero-disk at p is the same point of P: merge it.
                        if matches!(ring.kind(i), Kind::Cond { .. }) {
                            let v = ring.nodes[j].vertex;
                            ring.nodes[i].vertex |= v;
                            ring.remove(j);
                        } else {
                            break;
                        }
                    }
                    Kind::Cond { p: q, .. } if (q - p).norm() <= tol.point => {}
                    _ => break,
                }
                j = nextj;
            }
        }
        self.sort_group(i);
        changed
    }

    /// Orders the condensed cp-disks sharing one contact point by their lines, turning clockwise
    /// (§II.C: cp-disks with one contact point are ordered by their tangent lines).
    fn sort_group(&mut self, i: usize) {
        let tol = self.tol;
        let ring = self.ring();
        let Some(p) = ring.kind(i).known_point() else {
            return;
        };
        let same = |k: Kind| k.known_point().is_some_and(|q| (q - p).norm() <= tol.point);
        let mut first = i;
        for _ in 0..8 {
            let pv = ring.prev(first);
            if pv == i || !same(ring.kind(pv)) {
                break;
            }
            first = pv;
        }
        let mut members = vec![first];
        let mut j = ring.next(first);
        while j != first && same(ring.kind(j)) && members.len() < 8 {
            members.push(j);
            j = ring.next(j);
        }
        if members.len() < 2 {
            return;
        }
        let mut kinds: Vec<(Kind, bool)> = members
            .iter()
            .map(|&m| (ring.kind(m), ring.nodes[m].vertex))
            .collect();
        let ref_dir = kinds
            .iter()
            .find_map(|(k, _)| k.line_dir())
            .unwrap_or(Vector::x());
        let key = |k: &Kind| -> f64 {
            match k.line_dir() {
                Some(d) => -cross(&ref_dir, &d).atan2(ref_dir.dot(&d)),
                // A plain zero-disk goes first.
                None => f64::NEG_INFINITY,
            }
        };
        kinds.sort_by(|a, b| key(&a.0).total_cmp(&key(&b.0)));
        for (m, (k, v)) in members.iter().zip(kinds) {
            ring.nodes[*m].kind = k;
            ring.nodes[*m].vertex = v;
        }
    }

    /// Where two consecutive known points confirm an edge, the condensed lines along it are
    /// replaced by the line through the two points: a degenerate arc's midpoint may lie up to
    /// `arc` off its true contact along the circle, which tilts the circle's tangent, but not
    /// the chord between two contacts.
    fn refine_edge_lines(&mut self, around: &[usize]) {
        for &a in around {
            let ring = self.ring.as_ref().expect("ring");
            if !ring.nodes[a].alive {
                continue;
            }
            let b = ring.next(a);
            if !self.edge_joined(a, b) {
                continue;
            }
            let ring = self.ring.as_ref().expect("ring");
            let (pa, pb) = (
                ring.kind(a).known_point().expect("known"),
                ring.kind(b).known_point().expect("known"),
            );
            let n_pq = rot90((pb - pa).normalize());
            let ring = self.ring();
            for j in [a, b] {
                if let Kind::Cond { p, n } = ring.kind(j) {
                    if cross(&n, &n_pq).abs() < 1e-6 && n.dot(&n_pq) > 0.0 {
                        ring.nodes[j].kind = Kind::Cond { p, n: n_pq };
                    }
                }
            }
        }
    }

    /// Consecutive known points `a`, `b` of ∂P lie on a common supporting line (the line of
    /// either when condensed): the segment between them is part of an edge (§II.F).
    fn edge_joined(&self, a: usize, b: usize) -> bool {
        let ring = self.ring.as_ref().expect("ring");
        if a == b {
            return false;
        }
        let (Some(pa), Some(pb)) = (ring.kind(a).known_point(), ring.kind(b).known_point()) else {
            return false;
        };
        if (pb - pa).norm() <= self.tol.point {
            return false;
        }
        let on = |k: Kind, q: Point| match k {
            Kind::Cond { p, n } => n.dot(&(q - p)).abs() <= self.tol.point,
            _ => false,
        };
        on(ring.kind(a), pb) || on(ring.kind(b), pa)
    }

    /// Phase 2 with Next Edge (§III.A, step 2): walks the edges clockwise from e_1 and returns
    /// the vertices v_1, …, v_n in clockwise order.
    fn phase2(&mut self) -> Result<Vec<Point>, ProbingError> {
        let (e1a, e1b) = self.first_edge.expect("phase 1 ended with an edge");
        let ring = self.ring.as_ref().expect("ring");
        let pa = ring.kind(e1a).known_point().expect("known");
        let pb = ring.kind(e1b).known_point().expect("known");
        let e1 = (pa, (pb - pa).normalize());
        let mut edge = e1;
        let mut cur = e1b;
        let mut vertices: Vec<Point> = Vec::new();
        let mut last_probe: Option<Point> = None;
        let mut stalls = 0usize;
        let tol = self.tol;
        let on_line = |l: (Point, Vector), q: Point| cross(&l.1, &(q - l.0)).abs() <= tol.point;
        loop {
            cur = self.ring().alive_at_or_before(cur);
            // Advance along known points.
            let mut steps = 0usize;
            loop {
                steps += 1;
                let ring = self.ring.as_ref().expect("ring");
                if steps > ring.len + 4 {
                    return Err(ProbingError::Inconsistent {
                        probes: self.probes.len(),
                        what: "the edge walk went round without closing".into(),
                    });
                }
                let nx = ring.next(cur);
                let (Some(q), Some(pc)) =
                    (ring.kind(nx).known_point(), ring.kind(cur).known_point())
                else {
                    break;
                };
                if (q - pc).norm() <= tol.point {
                    cur = nx;
                    continue;
                }
                if on_line(edge, q) {
                    // Refit the edge through its first point and the farthest one seen.
                    if (q - edge.0).norm() > (pc - edge.0).norm() {
                        edge.1 = (q - edge.0).normalize();
                    }
                    cur = nx;
                    continue;
                }
                if self.edge_joined(cur, nx) {
                    vertices.push(pc);
                    edge = (pc, (q - pc).normalize());
                    cur = nx;
                    if vertices.len() > 2 * self.ring().len + 8 {
                        return Err(ProbingError::Inconsistent {
                            probes: self.probes.len(),
                            what: "more vertices than cp-disks".into(),
                        });
                    }
                    if on_line(e1, q) && on_line(e1, pc) && edge.1.dot(&e1.1) > 0.0 {
                        return Ok(vertices);
                    }
                    continue;
                }
                break;
            }
            let ring = self.ring.as_ref().expect("ring");
            let pc = ring
                .kind(cur)
                .known_point()
                .ok_or_else(|| ProbingError::Inconsistent {
                    probes: self.probes.len(),
                    what: "the edge walk lost its confirmed point".into(),
                })?;
            // Is pc a confirmed vertex? (a flagged zero reading, or a condensed line at pc that
            // is not the current edge's line)
            let mut vertex = false;
            {
                let mut j = cur;
                for _ in 0..8 {
                    let k = ring.kind(j);
                    if k.known_point().is_none_or(|q| (q - pc).norm() > tol.point) {
                        break;
                    }
                    if ring.nodes[j].vertex {
                        vertex = true;
                    }
                    if let Some(d) = k.line_dir() {
                        if cross(&d, &edge.1).abs() > 1e-9 {
                            vertex = true;
                        }
                    }
                    j = ring.prev(j);
                    if j == cur {
                        break;
                    }
                }
            }
            let nx = ring.next(cur);
            let corner = ring.nodes[cur].corner;
            let (x, nrm, place) = if vertex {
                // Case (a), Next Edge: the far end of the last condensed line at v_{t−1}.
                match corner {
                    Corner::Meet { p, nrm, .. } => (
                        p,
                        nrm,
                        Placement {
                            after: cur,
                            at_q: true,
                        },
                    ),
                    Corner::Gap { exit, nexit, .. } => (
                        exit,
                        nexit,
                        Placement {
                            after: cur,
                            at_q: true,
                        },
                    ),
                    _ => {
                        return Err(ProbingError::Inconsistent {
                            probes: self.probes.len(),
                            what: "no corner after a confirmed vertex".into(),
                        })
                    }
                }
            } else {
                match corner {
                    Corner::Meet { b_arc: true, .. } => {
                        // Case (c): the other end of ζ(nx) ∩ ∂R.
                        let (arc, _s0, s1) =
                            ring.arc_portion(nx)
                                .ok_or_else(|| ProbingError::Inconsistent {
                                    probes: self.probes.len(),
                                    what: "case (c) without an arc".into(),
                                })?;
                        let s1 = s1.clamp(0.0, arc.span);
                        let q = arc.at(s1);
                        let at_q = match ring.nodes[nx].corner {
                            Corner::Meet { p, a_arc: true, .. } => (p - q).norm() <= tol.point,
                            Corner::Gap {
                                exit, a_arc: true, ..
                            } => (exit - q).norm() <= tol.point,
                            _ => false,
                        };
                        let nrm = match ring.nodes[nx].corner {
                            Corner::Meet { p, nrm, .. } if at_q && (p - q).norm() <= tol.point => {
                                nrm
                            }
                            _ => (arc.c - q) / arc.r,
                        };
                        (q, nrm, Placement { after: nx, at_q })
                    }
                    Corner::Meet { p, nrm, .. } => (
                        p,
                        nrm,
                        Placement {
                            after: cur,
                            at_q: true,
                        },
                    ),
                    Corner::Gap { exit, nexit, .. } => (
                        exit,
                        nexit,
                        Placement {
                            after: cur,
                            at_q: true,
                        },
                    ),
                    _ => {
                        return Err(ProbingError::Inconsistent {
                            probes: self.probes.len(),
                            what: "the confirmed line has no end in R".into(),
                        })
                    }
                }
            };
            if let Some(lp) = last_probe {
                if (lp - x).norm() <= tol.point {
                    stalls += 1;
                    if stalls > 2 {
                        return Err(ProbingError::Inconsistent {
                            probes: self.probes.len(),
                            what: format!("stalled at ({:.9}, {:.9})", x.x, x.y),
                        });
                    }
                } else {
                    stalls = 0;
                }
            }
            last_probe = Some(x);
            self.probe_and_insert(x, nrm, place)?;
        }
    }

    fn figure(&self) -> FigureState {
        let mut f = FigureState {
            disk: Some(self.disk),
            ..Default::default()
        };
        let Some(ring) = self.ring.as_ref() else {
            return f;
        };
        let mut i = ring.head;
        for _ in 0..ring.len {
            match ring.kind(i) {
                Kind::Cond { p, n } => f.condensed.push((p, super::kit::rot_cw(n))),
                Kind::Disk { c, r } => f.open_disks.push(Disk {
                    center: c,
                    radius: r,
                }),
            }
            if ring.len >= 2 {
                if let Some((p, _, star)) = ring.corner_q(i) {
                    f.query.push((p, star));
                }
                if let Corner::Gap { entry, .. } = ring.nodes[i].corner {
                    f.query.push((entry, true));
                }
            }
            i = ring.next(i);
        }
        f
    }
}

fn d_c(r: &Ring) -> Point {
    r.d.center
}
