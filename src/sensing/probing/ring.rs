//! The clockwise ring X of condensed probe disks and the boundary of the neighbour-infeasible
//! region R between consecutive ones (Adler et al., §II.B–F).
//!
//! Each cp-disk is either a disk (centre, radius; radius 0 for a probe that read 0) or a
//! condensed zero-disk: a known point p of ∂P with its half-plane H (§II.B). Between consecutive
//! cp-disks a → b the boundary of R is followed along a's *outgoing chain* (its nf-arc ζ(a), then
//! the ray l(a) on the tangent L_{a−1,a}; for a condensed disk the ray along L(C*)) until it meets
//! b's *incoming chain* (the ray l'(b) on L'_{b+1,b}, then ζ(b); for a condensed disk its line).
//! That meeting point is a corner of ∂R, a member of the query set Q (§II.F); if a's chain
//! leaves D first, ∂R runs along ∂D between an exit and an entry point, both in Q.
//!
//! Decision: the paper defines R globally; we compute ∂R locally from each cp-disk's two
//! neighbours (as §II.E's decomposition of ∂R into ζ(i), l(i), l'(i) implies), which keeps each
//! update O(1): an insertion or a condensation changes the corners of four consecutive pairs.

use super::kit::{ang, circle_circle, line_circle, line_line, outer_tangent, rot90, rot_cw, Arc};
use super::{Disk, Tolerances};
use crate::geometry::{cross, Point, Vector};

/// What a cp-disk is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// A probe disk (radius 0 if the probe read 0 and no neighbour contained it).
    Disk { c: Point, r: f64 },
    /// A condensed zero-disk at contact point `p`; `n` is the unit normal of L(C*) pointing into
    /// the infeasible half-plane H(C*).
    Cond { p: Point, n: Vector },
}

impl Kind {
    /// As a disk for tangent computations (condensed: the point, radius 0).
    pub fn as_disk(&self) -> (Point, f64) {
        match *self {
            Kind::Disk { c, r } => (c, r),
            Kind::Cond { p, .. } => (p, 0.0),
        }
    }

    /// The known point of ∂P, if this cp-disk is one.
    pub fn known_point(&self) -> Option<Point> {
        match *self {
            Kind::Disk { c, r: 0.0 } => Some(c),
            Kind::Cond { p, .. } => Some(p),
            _ => None,
        }
    }

    /// Clockwise direction along L(C*) (P on the right, H on the left).
    pub fn line_dir(&self) -> Option<Vector> {
        match *self {
            Kind::Cond { n, .. } => Some(rot_cw(n)),
            _ => None,
        }
    }
}

/// A position along a chain: piece (0 = first, 1 = second) and parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Key {
    pub piece: u8,
    pub t: f64,
}

impl Key {
    const fn new(piece: u8, t: f64) -> Key {
        Key { piece, t }
    }
    fn less(&self, o: &Key) -> bool {
        (self.piece, self.t) < (o.piece, o.t)
    }
    fn at_least(&self, o: &Key, tol: f64) -> bool {
        self.piece > o.piece || (self.piece == o.piece && self.t >= o.t - tol)
    }
}

/// The corner of ∂R between a cp-disk and its clockwise successor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Corner {
    /// Not computed (ring of one).
    None,
    /// The chains meet at `p`. `a`/`b` locate it on the two chains; `b_arc` says it lies on the
    /// successor's arc, `circles` that it is the intersection of two p-disk boundaries (not in
    /// Q*); `nrm` points into R (for the probe nudge).
    Meet {
        p: Point,
        a: Key,
        b: Key,
        a_arc: bool,
        b_arc: bool,
        circles: bool,
        nrm: Vector,
    },
    /// ∂R runs along ∂D from `exit` (on the first chain) to `entry` (on the second).
    Gap {
        exit: Point,
        a: Key,
        a_arc: bool,
        entry: Point,
        b: Key,
        nexit: Vector,
        nentry: Vector,
    },
    /// Two condensed disks on one supporting line: the boundary runs straight on (no corner).
    Joined { a: Key, b: Key },
}

impl Corner {
    fn a_key(&self) -> Option<Key> {
        match *self {
            Corner::Meet { a, .. } | Corner::Gap { a, .. } | Corner::Joined { a, .. } => Some(a),
            Corner::None => None,
        }
    }
    fn b_key(&self) -> Option<Key> {
        match *self {
            Corner::Meet { b, .. } | Corner::Gap { b, .. } | Corner::Joined { b, .. } => Some(b),
            Corner::None => None,
        }
    }
}

/// A node of the ring.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub kind: Kind,
    pub prev: usize,
    pub next: usize,
    pub alive: bool,
    /// A probe read 0 at a point of Q here: a confirmed vertex (§II.F, second rule).
    pub vertex: bool,
    /// Corner with `next`.
    pub corner: Corner,
}

/// The chains of one cp-disk (see the module comment).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Chain {
    pub arc: Option<Arc>,
    pub out_o: Point,
    pub out_u: Vector,
    pub in_o: Point,
    pub in_u: Vector,
    pub line: bool,
}

/// The ring X, the known disk D and the tolerances (in world units).
#[derive(Clone, Debug)]
pub(crate) struct Ring {
    pub nodes: Vec<Node>,
    pub head: usize,
    pub len: usize,
    pub d: Disk,
    pub tol: Tolerances,
}

/// A contradiction found while updating.
#[derive(Debug)]
pub(crate) struct Contradiction(pub String);

impl Ring {
    pub fn new(d: Disk, tol: Tolerances, first: Kind) -> Ring {
        Ring {
            nodes: vec![Node {
                kind: first,
                prev: 0,
                next: 0,
                alive: true,
                vertex: false,
                corner: Corner::None,
            }],
            head: 0,
            len: 1,
            d,
            tol,
        }
    }

    pub fn next(&self, i: usize) -> usize {
        self.nodes[i].next
    }
    pub fn prev(&self, i: usize) -> usize {
        self.nodes[i].prev
    }
    pub fn kind(&self, i: usize) -> Kind {
        self.nodes[i].kind
    }

    /// Inserts a new cp-disk after `a`; returns its id.
    pub fn insert_after(&mut self, a: usize, kind: Kind) -> usize {
        let b = self.nodes[a].next;
        let id = self.nodes.len();
        self.nodes.push(Node {
            kind,
            prev: a,
            next: b,
            alive: true,
            vertex: false,
            corner: Corner::None,
        });
        self.nodes[a].next = id;
        self.nodes[b].prev = id;
        self.len += 1;
        id
    }

    /// Removes a cp-disk (never the last one).
    pub fn remove(&mut self, i: usize) {
        if self.len <= 1 || !self.nodes[i].alive {
            return;
        }
        let (p, n) = (self.nodes[i].prev, self.nodes[i].next);
        self.nodes[p].next = n;
        self.nodes[n].prev = p;
        self.nodes[i].alive = false;
        self.len -= 1;
        if self.head == i {
            self.head = n;
        }
    }

    /// The nearest alive node at or before `i` (removed nodes keep their old `prev`).
    pub fn alive_at_or_before(&self, mut i: usize) -> usize {
        let mut guard = 0;
        while !self.nodes[i].alive && guard < self.nodes.len() {
            i = self.nodes[i].prev;
            guard += 1;
        }
        if self.nodes[i].alive {
            i
        } else {
            self.head
        }
    }

    /// The outgoing and incoming chains of node `i` (needs a ring of at least two).
    pub fn chain(&self, i: usize) -> Chain {
        let k = self.kind(i);
        let (pj, nk) = (self.prev(i), self.next(i));
        match k {
            Kind::Cond { p, n } => {
                let d = rot_cw(n);
                Chain {
                    arc: None,
                    out_o: p,
                    out_u: d,
                    in_o: p,
                    in_u: -d,
                    line: true,
                }
            }
            Kind::Disk { c, r } => {
                let (cj, rj) = self.kind(pj).as_disk();
                let (ck, rk) = self.kind(nk).as_disk();
                // l(i): on L_{i−1,i}, source on C_i; l'(i): on L'_{i+1,i}, source on C_i.
                let lt = outer_tangent(cj, rj, c, r, true);
                let lp = outer_tangent(ck, rk, c, r, false);
                let (out_o, out_u) = lt.map(|t| (t.t2, t.u)).unwrap_or((c, Vector::x()));
                let (in_o, in_u) = lp.map(|t| (t.t2, t.u)).unwrap_or((c, -Vector::x()));
                let arc = if r > 0.0 {
                    let a0 = ang(in_o - c);
                    let mut span = super::kit::ccw_offset(a0, ang(out_o - c));
                    // A span within a hair of 2π is a slightly negative one: a single point.
                    if (std::f64::consts::TAU - span) * r <= 1e3 * self.tol.arc {
                        span = 0.0;
                    }
                    Some(Arc { c, r, a0, span })
                } else {
                    None
                };
                Chain {
                    arc,
                    out_o,
                    out_u,
                    in_o,
                    in_u,
                    line: false,
                }
            }
        }
    }

    /// Where node `i`'s part of ∂R starts, as a key on its outgoing chain.
    pub fn start_key(&self, i: usize) -> Key {
        let bk = match self.nodes[self.prev(i)].corner.b_key() {
            Some(k) => k,
            None => return Key::new(0, f64::NEG_INFINITY),
        };
        match self.kind(i) {
            Kind::Disk { r, .. } if r > 0.0 => {
                if bk.piece == 0 {
                    Key::new(0, 0.0)
                } else {
                    Key::new(0, bk.t)
                }
            }
            Kind::Disk { .. } => Key::new(1, 0.0),
            Kind::Cond { .. } => Key::new(1, bk.t.max(0.0)),
        }
    }

    /// Recomputes the corner between `a` and its successor.
    pub fn compute_corner(&mut self, a: usize) {
        if self.len < 2 {
            self.nodes[a].corner = Corner::None;
            return;
        }
        let b = self.next(a);
        let c = self.corner_between(a, b);
        self.nodes[a].corner = c;
    }

    fn corner_between(&self, a: usize, b: usize) -> Corner {
        let tol = self.tol;
        let ca = self.chain(a);
        let cb = self.chain(b);
        let start = self.start_key(a);
        // Two condensed disks on one line: no corner.
        if let (Kind::Cond { p: pa, n: na }, Kind::Cond { p: pb, n: nb }) =
            (self.kind(a), self.kind(b))
        {
            if na.dot(&nb) > 0.0
                && cross(&na, &nb).abs() <= 1e-9
                && na.dot(&(pb - pa)).abs() <= tol.point
                && (pb - pa).norm() > tol.point
            {
                return Corner::Joined {
                    a: Key::new(1, (pb - pa).dot(&rot_cw(na))),
                    b: Key::new(0, 0.0),
                };
            }
        }
        // Candidates (a-key, b-key, point, a on arc, b on arc, nA, nB).
        // In a ring of two, the corner before `a` is also between a and b: skip it.
        let skip = if self.prev(a) == b {
            match self.nodes[b].corner {
                Corner::Meet { p, .. } => Some(p),
                _ => None,
            }
        } else {
            None
        };
        let mut best: Option<(Key, Key, Point, bool, bool, Vector, Vector)> = None;
        let ktol = |k: &Key| match ca.arc {
            Some(arc) if k.piece == 0 => tol.point / arc.r,
            _ => tol.point,
        };
        let mut offer = |ak: Key, bk: Key, p: Point, aa: bool, ba: bool, na: Vector, nb: Vector| {
            if !ak.at_least(&start, ktol(&start)) {
                return;
            }
            if skip.is_some_and(|q| (q - p).norm() <= tol.point) {
                return;
            }
            if best.as_ref().is_none_or(|bst| ak.less(&bst.0)) {
                best = Some((ak, bk, p, aa, ba, na, nb));
            }
        };
        // B's pieces as (origin, direction, is_line, allowed s range); key mapping below.
        let b_lin: (Point, Vector) = if cb.line {
            (cb.out_o, cb.out_u)
        } else {
            (cb.in_o, cb.in_u)
        };
        let nb_lin = if cb.line {
            rot90(cb.out_u)
        } else {
            rot90(-cb.in_u)
        };
        let b_key_lin = |s: f64| -> Option<Key> {
            if cb.line {
                Some(Key::new(0, s))
            } else if s >= -tol.point {
                Some(Key::new(0, -s.max(0.0)))
            } else {
                None
            }
        };
        // A's arc.
        if let Some(arc) = ca.arc {
            for t in line_circle(b_lin.0, b_lin.1, arc.c, arc.r, tol.tangent) {
                let q = b_lin.0 + t * b_lin.1;
                if let (Some(bk), Some(s)) = (b_key_lin(t), arc.offset_of(q, tol.point)) {
                    offer(
                        Key::new(0, s),
                        bk,
                        q,
                        true,
                        false,
                        (arc.c - q) / arc.r,
                        nb_lin,
                    );
                }
            }
            if let Some(barc) = cb.arc {
                for q in circle_circle(arc.c, arc.r, barc.c, barc.r, tol.tangent) {
                    if let (Some(s), Some(tb)) =
                        (arc.offset_of(q, tol.point), barc.offset_of(q, tol.point))
                    {
                        offer(
                            Key::new(0, s),
                            Key::new(1, tb),
                            q,
                            true,
                            true,
                            (arc.c - q) / arc.r,
                            (barc.c - q) / barc.r,
                        );
                    }
                }
            }
        }
        // A's ray.
        let na_ray = rot90(ca.out_u);
        if let Some((t, s)) = line_line(ca.out_o, ca.out_u, b_lin.0, b_lin.1) {
            if t >= -tol.point {
                if let Some(bk) = b_key_lin(s) {
                    let q = ca.out_o + t.max(0.0) * ca.out_u;
                    offer(Key::new(1, t.max(0.0)), bk, q, false, false, na_ray, nb_lin);
                }
            }
        }
        if let Some(barc) = cb.arc {
            for t in line_circle(ca.out_o, ca.out_u, barc.c, barc.r, tol.tangent) {
                if t >= -tol.point {
                    let q = ca.out_o + t.max(0.0) * ca.out_u;
                    if let Some(tb) = barc.offset_of(q, tol.point) {
                        offer(
                            Key::new(1, t.max(0.0)),
                            Key::new(1, tb),
                            q,
                            false,
                            true,
                            na_ray,
                            (barc.c - q) / barc.r,
                        );
                    }
                }
            }
        }
        let inside = |q: &Point| (q - self.d.center).norm() <= self.d.radius * (1.0 + 1e-12);
        if let Some((ak, bk, p, aa, ba, na, nb)) = best {
            if inside(&p) {
                let s = na + nb;
                let nrm = if s.norm() > 1e-9 { s.normalize() } else { na };
                return Corner::Meet {
                    p,
                    a: ak,
                    b: bk,
                    a_arc: aa,
                    b_arc: ba,
                    circles: aa && ba,
                    nrm,
                };
            }
        }
        // The chains leave D before they meet: exit along A, entry along B.
        let (dc, dr) = (self.d.center, self.d.radius);
        let mut exit: Option<(Key, Point, bool, Vector)> = None;
        let mut take_exit = |k: Key, q: Point, on_arc: bool, nrm: Vector| {
            if !k.at_least(&start, ktol(&start)) {
                return;
            }
            if exit.as_ref().is_none_or(|e| e.0.less(&k)) {
                exit = Some((k, q, on_arc, nrm));
            }
        };
        if let Some(arc) = ca.arc {
            for q in circle_circle(arc.c, arc.r, dc, dr, tol.tangent) {
                if let Some(s) = arc.offset_of(q, tol.point) {
                    take_exit(Key::new(0, s), q, true, (arc.c - q) / arc.r);
                }
            }
        }
        for t in line_circle(ca.out_o, ca.out_u, dc, dr, tol.tangent) {
            if t >= 0.0 {
                take_exit(Key::new(1, t), ca.out_o + t * ca.out_u, false, na_ray);
            }
        }
        let mut entry: Option<(Key, Point, Vector)> = None;
        let mut take_entry = |k: Key, q: Point, nrm: Vector| {
            if entry.as_ref().is_none_or(|e| k.less(&e.0)) {
                entry = Some((k, q, nrm));
            }
        };
        for t in line_circle(b_lin.0, b_lin.1, dc, dr, tol.tangent) {
            if let Some(bk) = b_key_lin(t) {
                take_entry(bk, b_lin.0 + t * b_lin.1, nb_lin);
            }
        }
        if let Some(barc) = cb.arc {
            for q in circle_circle(barc.c, barc.r, dc, dr, tol.tangent) {
                if let Some(tb) = barc.offset_of(q, tol.point) {
                    take_entry(Key::new(1, tb), q, (barc.c - q) / barc.r);
                }
            }
        }
        let (ak, ep, a_arc, na) = exit.unwrap_or((start, ca.out_o, false, na_ray));
        let (bk, np, nb) = entry.unwrap_or((Key::new(0, 0.0), b_lin.0, nb_lin));
        let radial = |q: &Point| {
            let v = q - dc;
            if v.norm() > 0.0 {
                v.normalize()
            } else {
                Vector::x()
            }
        };
        let nexit = (na + radial(&ep)).try_normalize(1e-12).unwrap_or(na);
        let nentry = (nb + radial(&np)).try_normalize(1e-12).unwrap_or(nb);
        Corner::Gap {
            exit: ep,
            a: ak,
            a_arc,
            entry: np,
            b: bk,
            nexit,
            nentry,
        }
    }

    /// The part of disk `i`'s nf-arc that lies on ∂R, as offsets [σ0, σ1] on its arc (σ1 < σ0
    /// when it is empty), clipped by the half-planes of condensed neighbours.
    pub fn arc_portion(&self, i: usize) -> Option<(Arc, f64, f64)> {
        if self.len < 2 {
            return None;
        }
        let ch = self.chain(i);
        let arc = ch.arc?;
        let s = self.start_key(i);
        let mut s0 = if s.piece == 0 { s.t.max(0.0) } else { arc.span };
        let e = self.nodes[i].corner.a_key();
        let mut s1 = match e {
            Some(k) if k.piece == 0 => k.t,
            _ => arc.span,
        };
        for j in [self.prev(i), self.next(i)] {
            if let Kind::Cond { p, n } = self.kind(j) {
                let h = n.dot(&(arc.c - p));
                if h <= -arc.r {
                    continue;
                }
                let centre = ang(-n);
                let mut o = super::kit::ccw_offset(arc.a0, centre);
                let w = if h >= arc.r - self.tol.tangent {
                    0.0
                } else {
                    (h / arc.r).clamp(-1.0, 1.0).acos()
                };
                // Pick the copy of the feasible window nearest the portion.
                let mid = 0.5 * (s0 + s1);
                for cand in [o - std::f64::consts::TAU, o + std::f64::consts::TAU] {
                    if (cand - mid).abs() < (o - mid).abs() {
                        o = cand;
                    }
                }
                let slack = self.tol.tangent / arc.r;
                s0 = s0.max(o - w - slack);
                s1 = s1.min(o + w + slack);
            }
        }
        Some((arc, s0, s1))
    }

    /// Whether disk `i`'s contact with P is determined (its feasible arc on ∂R is one point):
    /// `Ok(Some(contact))`; `Err` if the arc is empty beyond tolerance.
    pub fn determined_contact(&self, i: usize) -> Result<Option<Point>, Contradiction> {
        let Some((arc, s0, s1)) = self.arc_portion(i) else {
            return Ok(None);
        };
        let len = (s1 - s0) * arc.r;
        // Degenerate when the arc is short as an angle (so that the contact's tangent is
        // accurate even for a small disk), allowing for the rounding of angles measured on a
        // small circle far from the origin.
        let ang_tol = self.tol.arc / self.d.radius + 4e-15 * self.d.radius / arc.r;
        if s1 - s0 <= ang_tol {
            if len < -self.tol.inconsistent && self.len >= 3 {
                return Err(Contradiction(format!(
                    "the feasible arc of the probe disk centred at ({:.6}, {:.6}) is empty",
                    arc.c.x, arc.c.y
                )));
            }
            let m = (0.5 * (s0 + s1)).clamp(0.0, arc.span);
            return Ok(Some(arc.at(m)));
        }
        Ok(None)
    }

    /// Whether the corner after `a` is a query point (a corner of ∂R that is no confirmed
    /// vertex or edge), and whether it is in Q* (not the intersection of two p-disk boundaries).
    pub fn corner_q(&self, a: usize) -> Option<(Point, Vector, bool)> {
        let b = self.next(a);
        match self.nodes[a].corner {
            Corner::Meet {
                p, circles, nrm, ..
            } => {
                for j in [a, b] {
                    if let Some(q) = self.kind(j).known_point() {
                        if (q - p).norm() <= self.tol.point {
                            return None;
                        }
                    }
                }
                Some((p, nrm, !circles))
            }
            Corner::Gap { exit, nexit, .. } => Some((exit, nexit, true)),
            _ => None,
        }
    }
}

impl Ring {
    /// A text dump for debugging.
    #[allow(dead_code)]
    pub fn dump(&self) -> String {
        let mut s = String::new();
        let mut i = self.head;
        for _ in 0..self.len {
            let n = &self.nodes[i];
            s += &format!("#{i} {:?} v={} corner={:?}", n.kind, n.vertex, n.corner);
            if let Some((arc, s0, s1)) = self.arc_portion(i) {
                s += &format!(
                    " arc a0={:.4} span={:.4} portion=[{:.4},{:.4}]",
                    arc.a0, arc.span, s0, s1
                );
            }
            s += "\n";
            i = n.next;
        }
        s
    }
}
