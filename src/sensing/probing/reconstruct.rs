//! Algorithm 1 of Adler, Panahi, van der Stappen & Goldberg (§III): determine an unknown convex
//! polygon inside a known disk with at most 3.5n + k + 2 proximity probes.
//!
//! The paper walks ∂P clockwise; this module walks it counterclockwise (the mirror image), so
//! "clockwise" in the paper reads "counterclockwise" here and left and right swap.
//!
//! # Representation
//!
//! X, the cyclic list of cp-disks (§II.B–C), is a ring of *entries* in counterclockwise order of
//! their contact points with P. An entry is either a probe disk of positive radius whose contact
//! is unknown, or a *point*: a known point of ∂P (a zero reading, a condensed disk, a tangent
//! point on a confirmed line), with the normal cone `[lo, hi]` of the supporting lines known
//! there (the half-planes H(C*) of the condense operation).
//!
//! Angles are outward normals of P in radians. `u(φ)` is the unit normal and `w(φ)` the
//! direction of travel along a line of normal φ with P on its left; the contact of a disk (c, r)
//! at normal φ is c − r·u(φ).
//!
//! # The boundary of R
//!
//! Each entry i owns a *chain*, the part of ∂S(i) that can lie on ∂R (§II.E), traversed with
//! the feasible region on its left, parametrised by arc length s:
//! - a disk (or a bare point) arrives on the common tangent with its successor, extended back
//!   (the ray l′(i), s < 0), follows its nf-arc ζ(i) (0 ≤ s ≤ r·|ζ(i)|) and leaves along the
//!   common tangent with its predecessor (the ray l(i));
//! - a point with known supporting lines arrives on the line of normal `lo` and leaves on the
//!   line of normal `hi` (the boundary of H(C*), §II.E b).
//!
//! The corner between entries i and k = next(i) is the first point where chain(i) enters S(k)
//! (a point of the query set Q, §II.F; in Q* unless it is the crossing of two circles), or, if
//! chain(i) leaves D first, the arc of ∂D between the two chains (a *gap*, whose exit is in Q).

use super::audit;
use super::kit::circle_chord;
use super::refit;
use super::{Disk, ProbeOptions, ProbeOracle, ProbeRecord, ProbingError, Strategy, Tolerances};
use crate::geometry::{cross, Containment, ConvexPolygon, Point, Vector};
use std::f64::consts::{PI, TAU};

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
    /// Probes the audit took after the walk answered ([`ProbeOptions::audit`]), counted in
    /// [`Reconstruction::probes`] too.
    pub audit_probes: usize,
    /// Edges whose line the refit fitted to the readings ([`ProbeOptions::refit`]); 0 where
    /// it was off, skipped, or its lines explained the readings no better.
    pub refit_edges: usize,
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
    /// Condensed cp-disks: contact point and the unit direction of L(C*).
    pub condensed: Vec<(Point, Vector)>,
    /// Uncondensed cp-disks (centre, radius).
    pub open_disks: Vec<Disk>,
    /// Corners of ∂R not at confirmed vertices (Q), with whether each is in Q*.
    pub query: Vec<(Point, bool)>,
    /// ∂R, the boundary of the neighbour-infeasible region (§II.D–E), as polylines: each
    /// entry's piece of ∂S(i) from the corner with its predecessor to the corner with its
    /// successor, and each run of consecutive confirmed edges as one polyline through its
    /// points. Where ∂R runs along ∂D between two pieces, it is D's circle.
    pub region: Vec<Vec<Point>>,
    /// How many probes had been taken when the figure was taken.
    pub after_probes: usize,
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

/// The largest distance from a vertex of either list to the nearest vertex of the other (the
/// vertex sets' Hausdorff distance): how far a reconstruction's vertices are from the true ones
/// (∞ when either list is empty).
pub(crate) fn vertex_mismatch(a: &[Point], b: &[Point]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return f64::INFINITY;
    }
    let one_way = |a: &[Point], b: &[Point]| {
        a.iter()
            .map(|p| {
                b.iter()
                    .map(|q| (p - q).norm())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}

/// Determines an unknown convex polygon P ⊂ Int(D) from proximity probes: Algorithm 1 of Adler,
/// Panahi, van der Stappen & Goldberg ("Efficient Proximity Probing Algorithms for Metrology",
/// §III), within 3.5n + k + 2 probes (Theorem IV.9).
///
/// The run keeps the ring X of cp-disks (§II.B–C), the corners of the neighbour-infeasible
/// region R (§II.D–E) as the query set Q and its subset Q* (§II.F), and
/// - probes one point of ∂D, then, in **Phase 1**, points of Q* (else Q), most recent first,
///   until an edge is confirmed;
/// - in **Phase 2** walks the edges (counterclockwise here, the paper's clockwise mirrored): with
///   e_{t−1} confirmed it probes ρ(l, R̄), the last point of the confirmed line in the closure of
///   the feasible region (case b), or, when that point is on an nf-arc ζ(i), the other end of
///   ζ(i) ∩ ∂R (case c); at a confirmed vertex it runs *Next Edge* (case a), probing the far end
///   of the last condensed line at the vertex; a vertex confirmed by a line and two p-disks, or
///   by two lines and one p-disk (§II.F), is placed without a probe;
/// - after every probe condenses it with its two neighbours in X, and confirms contacts,
///   vertices and edges from the entries next to it (§II.F): a line tangent to three p-disks is
///   an edge, a disk tangent to a confirmed line touches P there, a disk whose feasible arc
///   has closed to one point (three p-disks, or lines of ∂R and p-disks, through it) touches P
///   at a vertex there, a point of ∂P with two supporting lines is a vertex.
///
/// Each probe's choice and update touches O(1) entries, so a run is O(n) after Phase 1; the
/// Phase 1 query stack is amortised O(1).
///
/// Decisions where the paper is exact and we are not: see [`super::Tolerances`]; every probe
/// point is pushed `nudge` into R so that a vertex computed on ∂P does not read −1. A reading
/// of −1 (only possible with noise) stops the run with [`ProbingError::ProbeInside`]; readings
/// that contradict each other with [`ProbingError::Inconsistent`]; the probe budget with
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
    reconstruct_traced(oracle, disk, opts).map_err(|f| f.error)
}

/// Why [`reconstruct_traced`] stopped without an answer, and where it was then.
#[derive(Clone, Debug)]
pub struct Failure {
    /// What went wrong.
    pub error: ProbingError,
    /// Every probe taken, in order (the last one may be the probe that read −1).
    pub probes: Vec<ProbeRecord>,
    /// The cp-disks, ∂R and query points when the run stopped, for a figure; `None` when it
    /// stopped before its first probe (a bad disk or option).
    pub figure: Option<FigureState>,
}

/// [`reconstruct`], keeping on failure the probes taken and the state of the run when it
/// stopped, so that a failed run can be drawn and traced (`tabletop sense probe --svg`).
///
/// ```
/// use tabletop::geometry::{pt, Polygon};
/// use tabletop::sensing::probing::{reconstruct_traced, Disk, PolygonOracle, ProbeOptions};
/// let tri = Polygon::new(vec![pt(0.0, 0.0), pt(2.0, 0.0), pt(0.5, 1.5)]).unwrap();
/// let opts = ProbeOptions { max_probes: 5, ..Default::default() };
/// let f = reconstruct_traced(&mut PolygonOracle::new(tri), Disk::new(pt(0.8, 0.5), 3.0).unwrap(), &opts)
///     .unwrap_err();
/// assert_eq!(f.probes.len(), 5);
/// assert!(f.figure.is_some_and(|fig| fig.after_probes == 5 && !fig.open_disks.is_empty()));
/// ```
pub fn reconstruct_traced(
    oracle: &mut dyn ProbeOracle,
    disk: Disk,
    opts: &ProbeOptions,
) -> Result<Reconstruction, Box<Failure>> {
    let early = |error: ProbingError| {
        Box::new(Failure {
            error,
            probes: Vec::new(),
            figure: None,
        })
    };
    let disk = Disk::new(disk.center, disk.radius).map_err(early)?;
    if opts.max_probes < 2 {
        return Err(early(ProbingError::BadOption(format!(
            "max_probes = {}: at least 2 are needed",
            opts.max_probes
        ))));
    }
    if !opts.start_angle.is_finite() {
        return Err(early(ProbingError::BadOption(
            "start_angle is not finite".into(),
        )));
    }
    // The ring gains at most one entry a probe (and one a vertex placed without a probe):
    // reserve for the budget, up to 4096 entries, so that the ring and its memos do not grow
    // by copying in a run of a few thousand probes; the list of probes likewise, up to the
    // budget. Reserved pages that are never touched cost nothing.
    let cap = opts.max_probes.saturating_mul(2).min(1 << 12);
    let scratch = Scratch::take(cap);
    let mut run = Run {
        oracle,
        probes: Vec::with_capacity(cap.min(opts.max_probes)),
        disk,
        tol: opts.tolerances.scaled(disk.radius),
        budget: opts.max_probes,
        e: scratch.e,
        len: 0,
        first_run: None,
        stack: Vec::new(),
        phase1: 0,
        baseline: opts.strategy == Strategy::QueryOnly,
        debug: std::env::var_os("PROBE_DEBUG").is_some(),
        dump_from: std::env::var("PROBE_DUMP_FROM")
            .ok()
            .and_then(|v| v.parse().ok()),
        figure_at: opts.figure_at,
        snapshot: None,
        chains: std::cell::RefCell::new(scratch.chains),
        generations: std::cell::Cell::new(0),
        corners: std::cell::RefCell::new(scratch.corners),
        d_entries: std::cell::RefCell::new(scratch.d_entries),
        trig: TrigMemo::new(MEMO_MIN_BITS),
        run_buf: Vec::new(),
        work_buf: Vec::new(),
        ts_buf: std::cell::RefCell::new(Vec::new()),
        tangents: tangent_memo(MEMO_MIN_BITS),
        epoch: 0,
        answer: Default::default(),
        audit: opts.audit,
        audit_probes: 0,
        refit: opts.refit,
        refit_edges: 0,
        unrefitted: None,
        read_before: std::collections::HashMap::with_capacity_and_hasher(
            cap.min(opts.max_probes),
            BitsHash,
        ),
        rereads: 0,
        last_read: 0.0,
        asked: arrayvec::ArrayVec::new(),
        last_confirmed: 0,
        #[cfg(test)]
        rules_off: RULES_OFF.with(|c| c.get()),
    };
    let outcome = run.go(opts.start_angle).and_then(|v| {
        if !opts.verify {
            return Ok(v);
        }
        match run.check_against_readings(&v) {
            Ok(()) => Ok(v),
            // The refit's answer misses a reading that the walk's own answer explains: the
            // walk's answer stands (`Rule::RefitChecked`).
            Err(e) => match run.unrefitted.take() {
                Some(w)
                    if run.rule(Rule::RefitChecked) && run.check_against_readings(&w).is_ok() =>
                {
                    run.refit_edges = 0;
                    Ok(w)
                }
                _ => Err(e),
            },
        }
    });
    let vertices = match outcome {
        Ok(v) => v,
        Err(error) => {
            return Err(Box::new(Failure {
                error,
                figure: Some(run.figure()),
                probes: std::mem::take(&mut run.probes),
            }))
        }
    };
    let acute = acute_angles(&vertices);
    Ok(Reconstruction {
        bound: probe_bound(vertices.len(), acute),
        acute,
        phase1_probes: run.phase1,
        audit_probes: run.audit_probes,
        refit_edges: run.refit_edges,
        figure: run.snapshot.take().unwrap_or_else(|| run.figure()),
        probes: std::mem::take(&mut run.probes),
        vertices,
    })
}

/// The run's largest buffers: the ring and its per-entry memos, a few hundred bytes an entry.
/// A finished run leaves them, emptied, to the next run on its thread, so that a caller who
/// reconstructs many parts does not pay for fresh pages (page faults were an eighth of a
/// 1000-gon's run) each time. Buffers that grew past [`Scratch::KEEP`] entries are dropped.
#[derive(Default)]
struct Scratch {
    e: Vec<Entry>,
    chains: Vec<Option<(ChainKey, Chain, u64)>>,
    corners: Vec<Option<CornerMemo>>,
    d_entries: Vec<Option<(u64, f64)>>,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Option<Scratch>> = const { std::cell::RefCell::new(None) };
}

impl Scratch {
    const KEEP: usize = 1 << 13;

    /// The thread's buffers (or new ones), empty, with room for `cap` entries.
    fn take(cap: usize) -> Scratch {
        let mut s = SCRATCH
            .with(|cell| cell.borrow_mut().take())
            .unwrap_or_default();
        s.e.reserve(cap);
        s.chains.reserve(cap);
        s.corners.reserve(cap);
        s.d_entries.reserve(cap);
        s
    }

    /// Leaves the buffers, emptied, for the thread's next run.
    fn give_back(mut self) {
        if self.e.capacity() > Self::KEEP {
            return;
        }
        self.e.clear();
        self.chains.clear();
        self.corners.clear();
        self.d_entries.clear();
        SCRATCH.with(|cell| *cell.borrow_mut() = Some(self));
    }
}

impl Drop for Run<'_> {
    fn drop(&mut self) {
        Scratch {
            e: std::mem::take(&mut self.e),
            chains: std::mem::take(self.chains.get_mut()),
            corners: std::mem::take(self.corners.get_mut()),
            d_entries: std::mem::take(self.d_entries.get_mut()),
        }
        .give_back();
    }
}

const NIL: usize = usize::MAX;

/// chain(i) in the chain memo, once [`Run::generation`] has made it current.
fn chain_in(memo: &[Option<(ChainKey, Chain, u64)>], i: usize) -> &Chain {
    match memo.get(i) {
        Some(Some((_, ch, _))) => ch,
        _ => unreachable!("generation() stores chain({i}) before it is read"),
    }
}

/// Where a chain meets a line or a circle: at most two points on each of its three pieces.
type Hits<T> = arrayvec::ArrayVec<T, 6>;
/// Entries to revisit after a change.
type Revisit = arrayvec::ArrayVec<usize, 3>;
/// Two normals closer than this (radians) are one supporting line.
const SAME_NORMAL: f64 = 1e-7;
/// A vertex placed from two p-disks and a line is placed where the two circles cross if they
/// cross at an angle whose sine is at least this; at shallower crossings a circle that passes
/// the vertex within the point tolerance moves the crossing by that tolerance over the sine.
const CROSSING_MIN_SIN: f64 = 0.1;
/// A disk through a known point gives the point its tangent there as a supporting line only
/// if it fixes that tangent to this many radians, √(2·zero/r) (r ≥ 2.4e-9 R): a tinier disk's
/// tangent may be any of the lines through the point within a radian or so, and the point's
/// chain would leave on it (docs/probing.md, Decisions).
const POINT_LINE_TURN: f64 = 0.1;
/// How far the walk's halfway probe stands off the line it is placed on, as a fraction of its
/// distance from the line's known point (`Run::probe_off_line`): a line off by up to this many
/// radians (a condensed disk's tangent from r ≥ 2.4e-7 R, √(2·zero/r) ≤ 1e-2) still leaves the
/// probe outside P.
const OFF_LINE: f64 = 1e-2;
/// How far (in `zero`) a known point may lie inside a probe disk before the two contradict
/// each other. A zero reading's point is the probed corner itself, while the reading only says
/// ∂P passes within `zero` of the probe pushed a nudge off it; a point found by a probe off its
/// line is within two `zero` (`probe_off_line`). At one `zero`, a point 1.27 `zero` inside a
/// disk ended trial 3427 (near-flat, n = 4) with an error while readings were rounded at the
/// coordinates' precision; with exact readings it is noisy runs that need the slack.
const INSIDE_SLACK: f64 = 3.0;
/// A feasible arc is closed when its two ends are computed this fraction of `zero` apart or
/// less (about 1e-14 of D's radius, rounding): an arc that is merely short leaves the contact
/// anywhere on it. Measured: 1e-3 of `zero` 285 failures of the 10 000, `zero` itself 298.
const CLOSED_ARC: f64 = 1e-3;
/// A tangent normal of a condensed disk matches a line's normal within this (radians).
const TN_MATCH: f64 = 1e-9;
/// A confirmed line is refitted through its run's extreme members if it turns by at most this.
const REFIT: f64 = 1e-6;
/// Edges whose fitted lines turn by less than this (radians) are one edge.
const MERGE_TURN: f64 = 1e-5;
/// ... unless a point between lies farther than this many zero tolerances off the merged
/// edge's line: then the break is a vertex turning by that little (trial 1774, 9.8e-6 rad).
const MERGE_FIT: f64 = 100.0;
/// An edge's line is the chord of its extreme members when they are this far apart (× R).
const CHORD_MIN: f64 = 1e-6;
/// At the end of a confirmed line a reading up to this many zero tolerances is the vertex.
const LINE_END_ZERO: f64 = 3.0;
/// The largest error (× R) a vertex hidden between the members of a confirmed line may cause.
const LINE_ERROR: f64 = 1e-7;
/// A corner of ∂R this many zero tolerances from a vertex, along the line leaving it, is the
/// vertex itself to the readings' precision (`Run::crowds_vertex`).
const CROWD_ZERO: f64 = 10.0;
/// How many readings in a row the walk may take from points it has already probed before the
/// run stops as repeating itself.
const REREADS: usize = 64;
/// How many probes the walk may take without confirming an edge before the run stops as
/// creeping (`ProbingError::NoProgress`). Of the 29 966 answers over the 30 000 polygons of
/// `ten_thousand_random_polygons` (every family, n up to 120), none took more than 32 probes
/// between two confirmations, Phase 1's first included.
const NO_PROGRESS: usize = 200;
/// ... and at least this many tangency tolerances apart.
const SEPARATE: f64 = 1000.0;
/// A disk between members, smaller than its distance to them, forces its contact onto the
/// line only if they are at least this many tangency tolerances away: a vertex at distance d
/// from the nearer one can turn by up to τ/d unseen, and 1/20 000 = 5e-5 rad is below the
/// smallest turn of the near-flat family (2e-4) and of short-edges (5e-5: half the 1e-4 rad
/// between a doubled pair).
const TINY_MIDDLE: f64 = 2e4;
/// A condensed disk's tangent confirms edges only if known to this (radians): below the
/// smallest turn the near-flat family has (2e-4).
const ANCHOR_TURN: f64 = 1e-4;
/// A point's p-disk stands in for it in the final fit when tangent to the chord within this
/// many zero tolerances.
const SRC_FIT: f64 = 4.0;
/// Two measured points of a line are distinct when this many nudges apart.
const PAIR: f64 = 100.0;
/// How far (× R) past a measured point a tangent point may lie and still be taken for it.
const SLIDE: f64 = 1e-5;
/// How far past k the probe after a vertex placed without a probe goes, as a fraction of the
/// distance to k's corner ([`Run::past_k_probe`]): at the whole distance the probe lands past
/// the next vertex often enough to confirm lines across it (docs/probing.md, Decisions).
const PAST_K: f64 = 0.5;
/// How many entries away from a known point [`Run::stray_through`] looks for a disk through it.
const STRAY_REACH: usize = 4;
/// Two confirmed lines of one normal whose offsets differ by at most this many `zero` are one
/// edge ([`Run::come_round`]).
const COME_ROUND_OFFSET: f64 = 1000.0;
/// The audit (`audit.rs`) tests the edges whose longest stretch without a member is more than
/// this fraction of the edge ...
const AUDIT_GAP: f64 = 0.5;
/// ... from a point this fraction of the stretch out from its middle ...
const AUDIT_STANDOFF: f64 = 0.25;
/// ... where a reading short of the answer's distance by more than this many `zero` finds a
/// hidden vertex. The answer's own line is a fit, tilted by up to `tangent` over the members'
/// spread, so a reading in the middle of a long stretch can fall short by 2e-11 with nothing
/// hidden (the regular 1000-gon); one `zero` took that for a vertex ...
const AUDIT_SHORT: f64 = 4.0;
/// ... and the repaired polygon must explain every reading to this many `zero`.
const AUDIT_FIT: f64 = 4.0;
/// A reading within this many times the finding threshold of its distance to the known line
/// all but touches the line: placing the vertex from it is ill-conditioned, so it narrows the
/// stretch instead.
const AUDIT_TANGENT: f64 = 10.0;
/// Suspects are ranked by their *reach*: how far (× R) from the known point taken for a
/// vertex a vertex hidden in the stretch could lie, the tilt the members allow over the turn
/// at that point. Below this reach, no probe.
const AUDIT_MIN_REACH: f64 = 3e-8;

/// The normal (radians) of the common tangent of two disks, the second d from the first and
/// dr larger, with both disks on its outer side: d's angle turned back by acos(dr/|d|).
fn tangent_normal(d: Vector, dr: f64) -> f64 {
    ang(d) - (dr / d.norm()).clamp(-1.0, 1.0).acos()
}

fn u(a: f64) -> Vector {
    Vector::new(a.cos(), a.sin())
}

fn ang(v: Vector) -> f64 {
    v.y.atan2(v.x)
}

/// x.rem_euclid(2π), without the division where |x| < 2π (the same value: there x % 2π is x).
fn wrap_tau(x: f64) -> f64 {
    if (0.0..TAU).contains(&x) {
        x
    } else if x < 0.0 && x > -TAU {
        x + TAU
    } else {
        x.rem_euclid(TAU)
    }
}

/// b − a wrapped to (−π, π].
fn turn(a: f64, b: f64) -> f64 {
    let d = wrap_tau(b - a);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

/// One element of X.
#[derive(Clone, Debug)]
struct Entry {
    /// Centre (a disk) or the point itself.
    c: Point,
    /// Radius; 0 for a point.
    r: f64,
    /// For a point: the normal cone [lo, hi] of the supporting lines known there.
    lines: Option<(f64, f64)>,
    /// Zero readings at this point (a probe that read 0 here), or 1 for the contact of a disk
    /// whose feasible arc closed to a point (`closed_after_line`), known as well: a measured
    /// point of ∂P.
    zero: u32,
    /// Normals of the tangent lines of the real p-disks condensed into this point, each with
    /// how well it is known: √(2·zero/r) for a disk of radius r through a known point
    /// (`tangent_error`), 0 for a disk made its tangent point on a confirmed line.
    tn: smallvec::SmallVec<[(f64, f64); 2]>,
    /// Confirmed vertex.
    vertex: bool,
    /// For a point: how far off its supporting lines may be, where one is the tangent of a
    /// disk through it too small to fix it well (`POINT_LINE_TURN`): up to √(2·zero/r). 0
    /// where every line is exact to rounding.
    rough: f64,
    /// For a point: the p-disk (centre, radius) that put it there, when there was one: the
    /// probe that read 0 at it (pushed off ∂P by the nudge, radius its reading), or the disk
    /// whose contact it is. The disk's distance to an edge through the point is exact where
    /// the point's own position is known only to the nudge; `vertices` fits edges to them.
    src: Option<(Point, f64)>,
    /// The link to the next entry lies on a confirmed edge: its line u(n)·x = h.
    joined: Option<(f64, f64)>,
    prev: usize,
    next: usize,
    alive: bool,
    /// The settle epoch ([`Run::epoch`]) at which the link to the next entry was last found
    /// to condense nothing, and to confirm nothing: within one epoch the ring has not changed,
    /// so the same test would find the same.
    no_condense: u64,
    no_line: u64,
    /// Likewise for [`Run::pinch`] of this entry.
    no_pinch: u64,
}

impl Entry {
    fn disk(c: Point, r: f64) -> Entry {
        Entry {
            c,
            r,
            lines: None,
            zero: 0,
            tn: smallvec::SmallVec::new(),
            vertex: false,
            rough: 0.0,
            src: None,
            joined: None,
            prev: NIL,
            next: NIL,
            alive: true,
            no_condense: 0,
            no_line: 0,
            no_pinch: 0,
        }
    }

    fn is_point(&self) -> bool {
        self.r == 0.0
    }
}

/// A direct-mapped memo of the unit vectors u(ν) the run asks for again and again (the normals
/// of supporting and confirmed lines), keyed by the angle's bits: a hit returns exactly what
/// `cos` and `sin` return.
struct TrigMemo {
    slots: Box<[std::cell::Cell<(u64, f64, f64)>]>,
    /// 64 − log2(the number of slots).
    shift: u32,
}

/// The run's direct-mapped memos start with 2^MEMO_MIN_BITS slots and double, emptied, while
/// the ring has more than half as many entries, up to 2^MEMO_MAX_BITS: a short run does not pay
/// for a table sized for a long one.
const MEMO_MIN_BITS: u32 = 6;
const MEMO_MAX_BITS: u32 = 10;

fn tangent_memo(bits: u32) -> Box<[std::cell::Cell<TangentMemo>]> {
    (0..1usize << bits)
        .map(|_| std::cell::Cell::new((NIL, NIL, [0; 6], 0.0, Vector::zeros())))
        .collect()
}

impl TrigMemo {
    fn new(bits: u32) -> TrigMemo {
        // Every slot starts as the true entry for the angle 0.
        TrigMemo {
            slots: (0..1usize << bits)
                .map(|_| std::cell::Cell::new((0, 1.0, 0.0)))
                .collect(),
            shift: 64 - bits,
        }
    }

    fn u(&self, a: f64) -> Vector {
        let bits = a.to_bits();
        let slot = &self.slots[(bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> self.shift) as usize];
        let (b, c, s) = slot.get();
        if b == bits {
            return Vector::new(c, s);
        }
        let v = u(a);
        slot.set((bits, v.x, v.y));
        v
    }

    fn w(&self, a: f64) -> Vector {
        let v = self.u(a);
        Vector::new(-v.y, v.x)
    }
}

/// The inputs of chain(i), bit for bit ([`Run::chain_key`]).
#[derive(Clone, Copy, Debug)]
struct ChainKey([u64; 10]);

impl PartialEq for ChainKey {
    fn eq(&self, o: &ChainKey) -> bool {
        same_bits(&self.0, &o.0)
    }
}

/// Whether two arrays of bits are equal, compared whole (no early exit, no call to memcmp:
/// these compare in the innermost loop).
fn same_bits<const N: usize>(a: &[u64; N], b: &[u64; N]) -> bool {
    a.iter().zip(b).fold(0, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// A common-tangent normal as last computed: the pair (j, k), the bits of their centres and
/// radii, and the normal.
type TangentMemo = (usize, usize, [u64; 6], f64, Vector);

/// A corner as last computed, with what it was computed from: the generations of the two
/// chains ([`Run::generation`]) and the bits of smin.
#[derive(Clone, Copy, Debug)]
struct CornerMemo {
    gi: u64,
    gk: u64,
    smin: u64,
    corner: Corner,
}

/// chain(i): the piece of ∂S(i) that can be on ∂R, by arc length s.
#[derive(Clone, Copy, Debug)]
struct Chain {
    c: Point,
    r: f64,
    /// Normal of the arriving line (s ≤ 0) and of the leaving line (s ≥ arclen).
    nin: f64,
    nout: f64,
    /// Start and end of the arc.
    a: Point,
    b: Point,
    /// w(nin) and w(nout): the directions of the arriving and leaving lines.
    din: Vector,
    dout: Vector,
    arclen: f64,
    /// A point with one supporting line: S(i) is a half-plane, the whole line is its boundary.
    full: bool,
}

impl Chain {
    fn at(&self, s: f64) -> (Point, f64) {
        if s <= 0.0 {
            (self.a + s * self.din, self.nin)
        } else if s <= self.arclen {
            let phi = self.nin - s / self.r;
            (self.c - self.r * u(phi), phi)
        } else {
            (self.b + (s - self.arclen) * self.dout, self.nout)
        }
    }

    /// The direction of travel at arc length s, x being the chain's point there: the lines'
    /// directions, or on the arc the tangent (c − x)/r turned a quarter, without trigonometry.
    fn dir_at(&self, s: f64, x: Point) -> Vector {
        if s <= 0.0 {
            self.din
        } else if s <= self.arclen && self.r > 0.0 {
            let v = (self.c - x) / self.r;
            Vector::new(-v.y, v.x)
        } else {
            self.dout
        }
    }

    fn piece(&self, s: f64) -> Piece {
        if s < 0.0 || (s == 0.0 && self.arclen == 0.0) {
            Piece::In
        } else if s <= self.arclen && self.r > 0.0 {
            Piece::Arc(self.nin - s / self.r)
        } else {
            Piece::Out
        }
    }

    /// Every point where the chain meets the line o + t·d, as (s, t).
    fn cross_line(&self, o: Point, d: Vector, out: &mut Hits<(f64, f64)>) {
        let line = |p0: Point, dir: Vector| -> Option<(f64, f64)> {
            let den = cross(&dir, &d);
            if den.abs() < 1e-14 {
                return None;
            }
            let q = o - p0;
            Some((cross(&q, &d) / den, cross(&q, &dir) / den))
        };
        if let Some((s, t)) = line(self.a, self.din) {
            if s <= 0.0 {
                out.push((s, t));
            }
        }
        if let Some((s, t)) = line(self.b, self.dout) {
            if s >= 0.0 {
                out.push((self.arclen + s, t));
            }
        }
        if self.arclen > 0.0 {
            for t in line_circle(o, d, self.c, self.r).into_iter().flatten() {
                let x = o + t * d;
                if let Some(s) = self.arc_param(x) {
                    out.push((s, t));
                }
            }
        }
    }

    /// Every point where the chain meets the circle (o, rho), as (s, point).
    fn cross_circle(&self, o: Point, rho: f64, out: &mut Hits<(f64, Point)>) {
        let mut line = |p0: Point, dir: Vector, lo: f64, hi: f64, base: f64| {
            for t in line_circle(p0, dir, o, rho).into_iter().flatten() {
                if t >= lo && t <= hi {
                    out.push((base + t, p0 + t * dir));
                }
            }
        };
        line(self.a, self.din, f64::NEG_INFINITY, 0.0, 0.0);
        line(self.b, self.dout, 0.0, f64::INFINITY, self.arclen);
        if self.arclen > 0.0 {
            for x in circle_circle(self.c, self.r, o, rho) {
                if let Some(s) = self.arc_param(x) {
                    out.push((s, x));
                }
            }
        }
    }

    /// The arc parameter of a point of the circle, if it is on the arc.
    fn arc_param(&self, x: Point) -> Option<f64> {
        self.arc_param_at(ang(self.c - x))
    }

    /// [`Self::arc_param`] of the point c − r·u(φ).
    fn arc_param_at(&self, phi: f64) -> Option<f64> {
        let s = wrap_tau(self.nin - phi) * self.r;
        let eps = 1e-12 * self.r.max(1.0);
        if s <= self.arclen + eps {
            Some(s.min(self.arclen))
        } else if TAU * self.r - s <= eps {
            Some(0.0)
        } else {
            None
        }
    }
}

/// The parameters t of the points o + t·d (d a unit vector) on the circle (c, r), the smaller
/// first; none if the line misses the circle.
///
/// The half-chord² is (r − h)(r + h), h the centre's distance from the line. The textbook
/// b² − (|o − c|² − r²) holds an error of about |o − c|²·1e-16, which for a line from 1 away
/// and a circle of radius 1e-8 is more than r² itself: real crossings were missed.
pub(super) fn line_circle(o: Point, d: Vector, c: Point, r: f64) -> Option<[f64; 2]> {
    let m = o - c;
    let b = m.dot(&d);
    let h = cross(&m, &d).abs();
    let disc = (r - h) * (r + h);
    if disc < 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    Some([-b - sq, -b + sq])
}

/// The intersection points of two circles (none, or two, possibly equal), computed from the
/// smaller circle ([`circle_chord`]).
fn circle_circle(c0: Point, r0: f64, c1: Point, r1: f64) -> arrayvec::ArrayVec<Point, 2> {
    // Most circles tested here miss: telling so from the distance alone, before the chord
    // (which takes it again), costs less than computing the chord first.
    let l = (c1 - c0).norm();
    if l > r0 + r1 || l < (r0 - r1).abs() {
        return arrayvec::ArrayVec::new();
    }
    let Some((m, perp, h2)) = circle_chord(c0, r0, c1, r1) else {
        return arrayvec::ArrayVec::new();
    };
    let h = h2.max(0.0).sqrt();
    [m - perp * h, m + perp * h].into()
}

/// Where a feasible arc ζ(i) ∩ ∂R has closed to one point: the corner where the piece before
/// enters C(i) (at x0, normal n0 there, the circle's a0) and the one where chain(i) leaves it
/// (x1, the circle's a1, normal n1 of what it enters) within `CLOSED_ARC` of `zero`, both
/// crossing the circle rather than grazing it. Returns the point.
fn closed_arc(
    x0: Point,
    n0: f64,
    a0: f64,
    x1: Point,
    a1: f64,
    n1: f64,
    zero: f64,
) -> Option<Point> {
    let closed = (x0 - x1).norm() <= CLOSED_ARC * zero
        && turn(n0, a0).abs() > SAME_NORMAL
        && turn(a1, n1).abs() > SAME_NORMAL;
    closed.then(|| x0 + (x1 - x0) * 0.5)
}

/// Where a chain is at a corner.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Piece {
    In,
    /// On the arc, at this normal.
    Arc(f64),
    Out,
}

/// The corner of ∂R between chain(i) and chain(next(i)).
#[derive(Clone, Copy, Debug)]
enum Corner {
    /// chain(i) enters S(k) at x (arc length si on chain(i), sk on chain(k)).
    Meet {
        x: Point,
        on_i: Piece,
        on_k: Piece,
        sk: f64,
        ni: f64,
        nk: f64,
    },
    /// chain(i) leaves D at `exit` before it enters S(k); chain(k) enters D at `entry`.
    Gap { exit: Point, ni: f64, sk: f64 },
}

impl Corner {
    fn sk(&self) -> f64 {
        match *self {
            Corner::Meet { sk, .. } | Corner::Gap { sk, .. } => sk,
        }
    }
}

/// The walk's rules for cases the paper's exact arithmetic never meets, each named after the
/// `Run` method or test that describes it. Every one is always on; the unit tests switch rules
/// off ([`RULES_OFF`]) to show that the trials they name need them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Rule {
    /// A case c end probed before is probed halfway instead (`phase2`).
    CaseCHalfway,
    /// The first run's line confirmed again ends the walk (`Run::come_round`).
    ComeRound,
    /// A run carrying on a confirmed run of the same edge takes one fit (`Run::refit_union`).
    RefitUnion,
    /// A corner crowding a vertex is probed halfway (`Run::crowds_vertex`).
    CrowdsVertex,
    /// A break below `MERGE_TURN` whose merged line misses a point stays a vertex.
    MergeFit,
    /// A tiny disk beside a known point is condensed into it (`condense_pair`).
    TinyDiskGivesWay,
    /// A known point within `INSIDE_SLACK` zero tolerances inside a disk is on its circle.
    InsideSlack,
    /// A tangent point past a vertex, inside the next disk, moves to the circles' crossing.
    TangentPointPastEnd,
    /// A vertex's rough line with a disk wholly beyond it turns (`Run::rough_line_beyond`).
    RoughLineBeyond,
    /// The same for a point's single rough line, both ways.
    RoughSingleLineBeyond,
    /// One line taken twice places no vertex (`Run::virtual_vertex_at`).
    OneLineTwice,
    /// Rough lines and a vertex mark give way to a confirmed edge (`Run::join`).
    RoughGivesWay,
    /// A stray disk through a known point is dropped (`Run::stray_through`).
    StrayThrough,
    /// A walk that confirms no line in `NO_PROGRESS` probes stops (`Run::progressing`).
    NoProgress,
    /// The answer's edges are refitted to every reading ([`ProbeOptions::refit`]).
    Refit,
    /// A refitted answer that misses a reading gives way to the walk's, if that explains
    /// every reading.
    RefitChecked,
    /// The walk's next point within `point` of the last probe is a stall only if it lies in
    /// that probe's disk.
    StallOutsideDisk,
}

#[cfg(test)]
impl Rule {
    /// Every rule, in the order declared above (a rule added there goes here too).
    pub(super) const ALL: [Rule; 17] = [
        Rule::CaseCHalfway,
        Rule::ComeRound,
        Rule::RefitUnion,
        Rule::CrowdsVertex,
        Rule::MergeFit,
        Rule::TinyDiskGivesWay,
        Rule::InsideSlack,
        Rule::TangentPointPastEnd,
        Rule::RoughLineBeyond,
        Rule::RoughSingleLineBeyond,
        Rule::OneLineTwice,
        Rule::RoughGivesWay,
        Rule::StrayThrough,
        Rule::NoProgress,
        Rule::Refit,
        Rule::RefitChecked,
        Rule::StallOutsideDisk,
    ];
}

#[cfg(test)]
thread_local! {
    /// The rules switched off for runs started on this thread, a bit per [`Rule`] (tests only).
    pub(super) static RULES_OFF: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

struct Run<'o> {
    oracle: &'o mut dyn ProbeOracle,
    probes: Vec<ProbeRecord>,
    disk: Disk,
    /// Tolerances in world units.
    tol: Tolerances,
    budget: usize,
    e: Vec<Entry>,
    len: usize,
    /// An entry of the first confirmed edge.
    first_run: Option<usize>,
    /// Phase 1 query stack: entries whose corner changed, most recent last.
    stack: Vec<usize>,
    phase1: usize,
    /// [`Strategy::QueryOnly`]: Phase 1's choice until every edge is confirmed.
    baseline: bool,
    debug: bool,
    /// `PROBE_DUMP_FROM`: with `debug`, print the ring after each probe past this many.
    dump_from: Option<usize>,
    /// [`ProbeOptions::figure_at`], and the figure taken then.
    figure_at: Option<usize>,
    snapshot: Option<FigureState>,
    /// chain(i) as last computed, with the inputs it was computed from ([`Run::chain_key`]).
    chains: std::cell::RefCell<Vec<Option<(ChainKey, Chain, u64)>>>,
    /// The last generation handed out by [`Run::generation`].
    generations: std::cell::Cell<u64>,
    /// corner_from(i, smin) as last computed, with its inputs: chain(i), chain(next(i)) (by
    /// generation) and smin (the disk D never changes).
    corners: std::cell::RefCell<Vec<Option<CornerMemo>>>,
    /// [`Run::enters_d`] as last computed: the chain's generation and the arc length.
    d_entries: std::cell::RefCell<Vec<Option<(u64, f64)>>>,
    trig: TrigMemo,
    /// [`Run::tnorm`] as last computed for a pair of entries (direct-mapped by the pair), with
    /// the centres and radii it was computed from.
    tangents: Box<[std::cell::Cell<TangentMemo>]>,
    /// Reused buffers: the run of entries on a candidate line ([`Run::try_confirm`]) and their
    /// places along it ([`Run::determines_line`]).
    run_buf: Vec<usize>,
    /// [`Run::settle`]'s list of entries to revisit.
    work_buf: Vec<usize>,
    ts_buf: std::cell::RefCell<Vec<f64>>,
    /// Bumped whenever [`Run::settle`] starts or changes the ring; see `Entry::no_line`.
    epoch: u64,
    /// The ring in order and the positions of the answer's vertices in it, as the last call
    /// of [`Run::vertices`] found them (for the audit).
    answer: std::cell::RefCell<(Vec<usize>, Vec<usize>)>,
    /// Whether to audit the answer ([`ProbeOptions::audit`]), and the probes it took.
    audit: bool,
    audit_probes: usize,
    /// Whether to refit the answer, and how many edges the refit fitted.
    refit: bool,
    refit_edges: usize,
    /// The answer before the refit moved it, if it did.
    unrefitted: Option<Vec<Point>>,
    /// Every point probed so far (by its bits) and its reading: the walk may ask for a point
    /// it has already probed, and the reading is then known without a probe.
    read_before: std::collections::HashMap<(u64, u64), f64, BitsHash>,
    /// Readings answered from `read_before` since the last real probe.
    rereads: usize,
    /// The reading [`Run::read`] returned last, probed or reread: after a reread the last
    /// probe taken is another point's.
    last_read: f64,
    /// The last few points asked for, probed or reread, latest last (Phase 1 skips them).
    asked: arrayvec::ArrayVec<Point, 4>,
    /// How many probes had been taken when a line was last confirmed (`NO_PROGRESS`).
    last_confirmed: usize,
    /// [`RULES_OFF`] when the run started.
    #[cfg(test)]
    rules_off: u32,
}

/// A point's key in [`Run::read_before`]: its coordinates' bits.
fn bits(x: Point) -> (u64, u64) {
    (x.x.to_bits(), x.y.to_bits())
}

/// A hasher for [`Run::read_before`]'s keys, two f64 bit patterns: a multiply-and-rotate per
/// word, as a probe point's low bits vary freely.
#[derive(Clone, Copy, Default)]
struct BitsHash;

impl std::hash::BuildHasher for BitsHash {
    type Hasher = BitsHasher;
    fn build_hasher(&self) -> BitsHasher {
        BitsHasher(0)
    }
}

struct BitsHasher(u64);

impl std::hash::Hasher for BitsHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for c in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..c.len()].copy_from_slice(c);
            self.write_u64(u64::from_le_bytes(w));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0 ^ x)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .rotate_left(29);
    }
}

impl Run<'_> {
    /// Whether `rule` is on: always, but in a unit test that switched it off.
    #[inline(always)]
    fn rule(&self, rule: Rule) -> bool {
        #[cfg(test)]
        return self.rules_off & (1 << rule as u32) == 0;
        #[cfg(not(test))]
        {
            let _ = rule;
            true
        }
    }

    fn bad(&self, what: impl Into<String>) -> ProbingError {
        ProbingError::Inconsistent {
            probes: self.probes.len(),
            what: what.into(),
        }
    }

    fn next(&self, i: usize) -> usize {
        self.e[i].next
    }

    fn prev(&self, i: usize) -> usize {
        self.e[i].prev
    }

    fn link_after(&mut self, after: usize, mut en: Entry) -> usize {
        let id = self.e.len();
        if after == NIL {
            en.prev = id;
            en.next = id;
        } else {
            let nx = self.e[after].next;
            en.prev = after;
            en.next = nx;
            self.e[after].next = id;
            self.e[nx].prev = id;
        }
        self.e.push(en);
        self.len += 1;
        let bits = self.tangents.len().trailing_zeros();
        if bits < MEMO_MAX_BITS && 2 * self.e.len() > self.tangents.len() {
            // Memos only: emptying them changes no result.
            self.tangents = tangent_memo(bits + 1);
            self.trig = TrigMemo::new(bits + 1);
        }
        id
    }

    fn unlink(&mut self, i: usize) {
        let (p, n) = (self.e[i].prev, self.e[i].next);
        self.e[p].next = n;
        self.e[n].prev = p;
        self.e[i].alive = false;
        self.len -= 1;
    }

    /// Probes x pushed `nudge` along `nrm` and returns the reading (0 within `zero`). A point
    /// probed before is read from `read_before` and costs no probe; more than `REREADS` such
    /// reads in a row stop the run (`ProbingError::Repeating`).
    fn read(&mut self, x: Point, nrm: Vector) -> Result<f64, ProbingError> {
        if self.asked.is_full() {
            self.asked.remove(0);
        }
        self.asked.push(x);
        let slot = match self.read_before.entry(bits(x)) {
            std::collections::hash_map::Entry::Occupied(o) => {
                // The same point again: its reading is known (a deterministic probe reads the
                // same), and costs no probe. The walk may ask again after the ring changed;
                // where it asks only for points it knows, round after round, it repeats
                // itself and cannot end.
                let f = *o.get();
                self.last_read = f;
                self.rereads += 1;
                if self.debug {
                    eprintln!("reread at ({:.12}, {:.12}) -> {f:e}", x.x, x.y);
                }
                if self.rereads > REREADS {
                    return Err(ProbingError::Repeating {
                        probes: self.probes.len(),
                        rereads: self.rereads,
                        point: x,
                    });
                }
                return Ok(f);
            }
            std::collections::hash_map::Entry::Vacant(v) => v,
        };
        if self.probes.len() >= self.budget {
            return Err(ProbingError::BudgetExceeded {
                budget: self.budget,
            });
        }
        self.rereads = 0;
        let index = self.probes.len();
        let f = self.oracle.probe(x);
        slot.insert(f);
        self.last_read = f;
        if self.debug {
            eprintln!(
                "probe {index} at ({:.12}, {:.12}) nrm {nrm:?} -> {f:e}",
                x.x, x.y
            );
        }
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
        Ok(f)
    }

    /// Probes the corner x (pushed into R along `nrm`), links the result after `after` and
    /// settles the ring. A zero reading is the corner itself, a confirmed vertex (§II.F).
    fn probe_at(&mut self, x: Point, nrm: Vector, after: usize) -> Result<usize, ProbingError> {
        self.probe_at_zero(x, nrm, after, self.tol.zero, true)
    }

    /// Where [`Self::probe_at_zero`] places the probe for the point x: pushed `nudge` along the
    /// unit `nrm` (and that unit normal).
    fn nudged(&self, x: Point, nrm: Vector) -> (Point, Vector) {
        let n = nrm.norm();
        let nrm = if n > 0.0 { nrm / n } else { nrm };
        (x + self.tol.nudge * nrm, nrm)
    }

    /// [`Self::probe_at`] with a given threshold for a zero reading. A zero reading is a vertex
    /// only where x is a corner of ∂R (`corner`); elsewhere it is a known point of ∂P.
    fn probe_at_zero(
        &mut self,
        x: Point,
        nrm: Vector,
        after: usize,
        zero: f64,
        corner: bool,
    ) -> Result<usize, ProbingError> {
        let (xp, nrm) = self.nudged(x, nrm);
        let f = self.read(xp, nrm)?;
        let en = if f <= zero {
            let mut en = Entry::disk(x, 0.0);
            en.zero = 1;
            en.vertex = corner;
            en.src = Some((xp, f));
            en
        } else {
            Entry::disk(xp, f)
        };
        self.add_probed(en, after, x)
    }

    /// Links a probed entry after `after` and settles the ring; takes the figure if it is due.
    fn add_probed(&mut self, en: Entry, after: usize, x: Point) -> Result<usize, ProbingError> {
        let id = self.link_after(after, en);
        self.settle(id)?;
        if self.debug && self.dump_from.is_some_and(|from| self.probes.len() > from) {
            self.dump(x);
        }
        if self.figure_at == Some(self.probes.len()) && self.snapshot.is_none() {
            self.snapshot = Some(self.figure());
        }
        Ok(id)
    }

    /// Probes `off` out from x, a point on a line of ∂R with unit normal u, and links the
    /// result after `after`. A reading of `off` (to within two `zero`) says ∂P passes through
    /// x along the line: the disk touches it at its foot x, which becomes a known point, as a
    /// zero reading at x would. The line may be a condensed disk's tangent, known only to
    /// √(2·zero/r); run out over a long link it can cut into P, where a probe on it would read
    /// −1. Standing off by `off` keeps the probe outside while the line is within
    /// off / |x − the line's known point| radians of the truth.
    fn probe_off_line(
        &mut self,
        x: Point,
        u: Vector,
        off: f64,
        after: usize,
    ) -> Result<usize, ProbingError> {
        let xp = x + (off + self.tol.nudge) * u;
        let f = self.read(xp, u)?;
        if self.debug {
            eprintln!(
                "off-line probe at ({:.12}, {:.12}), {off:e} out: {f:e}",
                x.x, x.y
            );
        }
        let en = if (f - off - self.tol.nudge).abs() <= 2.0 * self.tol.zero {
            let mut en = Entry::disk(xp - f * u, 0.0);
            en.zero = 1;
            en.src = Some((xp, f));
            en
        } else {
            Entry::disk(xp, f)
        };
        self.add_probed(en, after, x)
    }

    fn go(&mut self, start: f64) -> Result<Vec<Point>, ProbingError> {
        let d = self.disk;
        let x0 = d.center + d.radius * self.trig.u(start);
        let f0 = self.read(x0, Vector::zeros())?;
        if f0 <= self.tol.zero {
            return Err(ProbingError::NotInsideDisk {
                point: x0,
                reading: f0,
            });
        }
        let e0 = self.link_after(NIL, Entry::disk(x0, f0));
        let x1 = *circle_circle(x0, f0, d.center, d.radius)
            .first()
            .ok_or_else(|| self.bad("the first probe disk does not meet ∂D"))?;
        let nrm = (x1 - d.center) / d.radius + (x0 - x1) / f0;
        self.probe_at(x1, nrm, e0)?;
        self.stack = vec![e0, self.e[e0].next];
        self.phase1()?;
        self.phase1 = self.probes.len();
        if self.baseline {
            return self.vertices();
        }
        let vs = self.phase2()?;
        let vs = self.audit(vs)?;
        Ok(if self.refit && self.rule(Rule::Refit) {
            self.refit(vs)
        } else {
            vs
        })
    }

    /// The refit (`refit.rs`): each edge's line fitted to every reading that touches its
    /// interior, the vertices placed again where the lines cross. Kept only if the refitted
    /// lines explain those readings at least as well as the answer did.
    fn refit(&mut self, vs: Vec<Point>) -> Vec<Point> {
        let Some(lim) = refit::Limits::new(&self.tol, self.disk.radius) else {
            return vs;
        };
        match refit::refit(&vs, &self.probes, &lim) {
            Some(f)
                if f.after <= f.before.max(self.tol.zero) && audit::is_convex_ccw(&f.vertices) =>
            {
                if self.debug {
                    eprintln!(
                        "refit: {} edges, worst residual {:e} -> {:e}",
                        f.refitted, f.before, f.after
                    );
                    for (a, b) in vs.iter().zip(&f.vertices) {
                        eprintln!("  ({:.15}, {:.15}) moved {:e}", b.x, b.y, (a - b).norm());
                    }
                }
                self.refit_edges = f.refitted;
                self.unrefitted = Some(vs);
                f.vertices
            }
            _ => vs,
        }
    }

    /// The audit (`audit.rs`): with the probes left under 3.5n + k + 2 for the answer's n and
    /// k, tests the longest unseen stretches of the answer's edges, most at risk
    /// first, and places a vertex the walk hid there in place of the known point it took for
    /// that vertex. O(n) without a finding; each repair checks the new polygon against every
    /// reading.
    fn audit(&mut self, mut vs: Vec<Point>) -> Result<Vec<Point>, ProbingError> {
        let m = vs.len();
        // Never past the run's budget either. A repair moves a vertex, which may change the
        // acute count of the polygon returned (never its n): the bound is taken again after
        // each repair, and a repair that would leave the probes over it is refused.
        let mut bound = probe_bound(m, acute_angles(&vs)).min(self.budget as f64);
        // An answer that is not convex fails the check against the readings as it stands; an
        // audit would only spend probes on it.
        if !self.audit
            || m < 3
            || (self.probes.len() + 1) as f64 > bound
            || !audit::is_convex_ccw(&vs)
        {
            return Ok(vs);
        }
        let (ring, breaks) = std::mem::take(&mut *self.answer.borrow_mut());
        if breaks.len() != m {
            return Ok(vs);
        }
        let turn_at = |t: usize| audit::turn(vs[(t + m - 1) % m], vs[t], vs[(t + 1) % m]).abs();
        let mut suspects = Vec::new();
        let mut ts = Vec::new();
        for t in 0..m {
            let (a, b) = (vs[t], vs[(t + 1) % m]);
            let l = (b - a).norm();
            if l <= 0.0 {
                continue;
            }
            let dir = (b - a) / l;
            ts.clear();
            let (mut q, end) = (breaks[t], breaks[(t + 1) % m]);
            loop {
                ts.push(dir.dot(&(self.e[ring[q]].c - a)));
                if q == end {
                    break;
                }
                q = (q + 1) % ring.len();
            }
            let st = audit::unseen_stretch(&mut ts, l);
            if st.hi - st.lo > AUDIT_GAP * l {
                // The end with the thinner cluster of members is the known point taken for a
                // vertex; the hidden vertex lies back along its other edge's line.
                let spur_after = st.spread_after <= st.spread_before;
                let spur = if spur_after { (t + 1) % m } else { t };
                let reach = st.risk(self.tol.tangent) / (turn_at(spur) * self.disk.radius);
                if reach >= AUDIT_MIN_REACH {
                    suspects.push((reach, t, st, spur_after));
                }
            }
        }
        suspects.sort_by(|x, y| y.0.total_cmp(&x.0));
        let mut moved = Vec::new();
        'edges: for (_, t, st, spur_after) in suspects {
            let (ta, tb) = (t, (t + 1) % m);
            let (a, b) = (vs[ta], vs[tb]);
            let l = (b - a).norm();
            let dir = (b - a) / l;
            let out = Vector::new(dir.y, -dir.x);
            let (spur_i, fixed, back) = if spur_after {
                (tb, a, (b - vs[(tb + 1) % m]).normalize())
            } else {
                (ta, b, (a - vs[(ta + m - 1) % m]).normalize())
            };
            let spur = vs[spur_i];
            if moved.iter().any(|&v| v == ta || v == tb) {
                // Its stretch was measured from a vertex a repair has moved since.
                continue;
            }
            let (mut lo, mut hi) = (st.lo, st.hi);
            let mut found = false;
            loop {
                if (self.probes.len() + 1) as f64 > bound {
                    break 'edges;
                }
                let g = hi - lo;
                // Straight out from a point of the edge: the answer lies behind the edge's line,
                // so its distance from x is the stand-off.
                let expect = AUDIT_STANDOFF * g + self.tol.nudge;
                let x = a + (lo + 0.5 * g) * dir + expect * out;
                let f = self.read(x, out)?;
                self.audit_probes += 1;
                if self.debug {
                    eprintln!(
                        "audit edge {t}: stretch {g:e}, expected {expect:e}, read {f:e} ({:e} short)",
                        expect - f
                    );
                }
                if expect - f <= AUDIT_SHORT * self.tol.zero {
                    if !found {
                        // What the edge says there is true: nothing hides in the stretch.
                        continue 'edges;
                    }
                    // After a foot on the known line, where ∂P rose above the edge, it rises
                    // less here: ∂P climbs from the fixed end to the hidden vertex and falls
                    // from it to the foot, so this point is on the climb, before the vertex.
                    (lo, hi) = self.narrow_stretch(lo, hi, lo + 0.5 * g, spur_after, false)?;
                    continue;
                }
                found = true;
                let limit = (fixed - spur).norm();
                let tol = AUDIT_SHORT * self.tol.zero;
                match audit::hidden_vertex(x, f, fixed, spur, back, limit, tol, AUDIT_TANGENT * tol)
                {
                    hidden @ (audit::Hidden::Beyond { foot } | audit::Hidden::Toward { foot }) => {
                        // Narrow the stretch to the part between the fixed end and the foot
                        // (beyond it), or between the foot and the known point (toward it).
                        let beyond = matches!(hidden, audit::Hidden::Beyond { .. });
                        let sf = dir.dot(&(foot - a));
                        (lo, hi) = self.narrow_stretch(lo, hi, sf, spur_after, beyond)?;
                    }
                    audit::Hidden::At(w) => {
                        let mut cand = vs.clone();
                        cand[spur_i] = w;
                        self.explains_readings(
                            &cand,
                            AUDIT_FIT * self.tol.zero,
                            "the audit's repaired polygon is not convex",
                            "the audit's repaired polygon",
                        )?;
                        if self.debug {
                            eprintln!(
                                "audit: vertex {spur_i} moves {:e} to ({:.15}, {:.15})",
                                (w - spur).norm(),
                                w.x,
                                w.y
                            );
                        }
                        let after = probe_bound(m, acute_angles(&cand)).min(self.budget as f64);
                        if self.probes.len() as f64 > after {
                            return Err(self.bad(
                                "the audit's repair would leave the run over the bound of the polygon it returns",
                            ));
                        }
                        bound = after;
                        vs = cand;
                        moved.push(spur_i);
                        continue 'edges;
                    }
                    audit::Hidden::None => {
                        return Err(self.bad("an audit reading is explained by no hidden vertex"))
                    }
                }
            }
        }
        Ok(vs)
    }

    /// [`audit::narrow`] at the point tolerance; a stretch narrowed to nothing is a typed error.
    fn narrow_stretch(
        &self,
        lo: f64,
        hi: f64,
        s: f64,
        spur_after: bool,
        towards_fixed: bool,
    ) -> Result<(f64, f64), ProbingError> {
        audit::narrow(lo, hi, s, spur_after, towards_fixed, self.tol.point)
            .ok_or_else(|| self.bad("the audit could not place a hidden vertex"))
    }

    // ---------------------------------------------------------------- geometry of ∂R

    /// The normal ν of the common tangent of entries j and k (the line leaving j for k) and its
    /// unit vector u(ν), from the memo while both have the centres and radii it was computed from.
    fn tnorm(&self, j: usize, k: usize) -> Result<(f64, Vector), ProbingError> {
        let (a, b) = (&self.e[j], &self.e[k]);
        let key = [a.c.x, a.c.y, a.r, b.c.x, b.c.y, b.r].map(f64::to_bits);
        let h = (j as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (k as u64);
        let shift = 64 - self.tangents.len().trailing_zeros();
        let slot = &self.tangents[(h.wrapping_mul(0xC2B2_AE3D_27D4_EB4F) >> shift) as usize];
        let (sj, sk, skey, nu, un) = slot.get();
        if sj == j && sk == k && same_bits(&skey, &key) {
            return Ok((nu, un));
        }
        let d = b.c - a.c;
        let l = d.norm();
        if l <= 1e-15 * self.disk.radius {
            return Err(self.bad("two probe disks share a centre"));
        }
        if ((b.r - a.r) / l).abs() > 1.0 + 1e-9 {
            return Err(self.bad("a probe disk holds another without touching it"));
        }
        let nu = tangent_normal(d, b.r - a.r);
        let un = self.trig.u(nu);
        slot.set((j, k, key, nu, un));
        Ok((nu, un))
    }

    /// What chain(i) is computed from: i's centre and radius and, for a point with supporting
    /// lines, its normal cone; otherwise the centres and radii of its two neighbours.
    fn chain_key(&self, i: usize) -> ChainKey {
        let en = &self.e[i];
        let mut k = [0u64; 10];
        k[1] = en.c.x.to_bits();
        k[2] = en.c.y.to_bits();
        if let Some((lo, hi)) = en.lines {
            k[0] = 1;
            k[3] = lo.to_bits();
            k[4] = hi.to_bits();
        } else {
            let (p, n) = (&self.e[en.prev], &self.e[en.next]);
            k[3] = en.r.to_bits();
            for (o, nb) in [(4, n), (7, p)] {
                k[o] = nb.c.x.to_bits();
                k[o + 1] = nb.c.y.to_bits();
                k[o + 2] = nb.r.to_bits();
            }
        }
        ChainKey(k)
    }

    /// Stores entry i's value in one of the per-entry memos, growing it to the ring's size.
    fn remember<T: Clone>(&self, memo: &std::cell::RefCell<Vec<Option<T>>>, i: usize, value: T) {
        let mut memo = memo.borrow_mut();
        if memo.len() <= i {
            memo.resize(self.e.len().max(i + 1), None);
        }
        memo[i] = Some(value);
    }

    /// chain(i), from the cache while its inputs are those it was computed from.
    fn chain(&self, i: usize) -> Result<Chain, ProbingError> {
        self.generation(i)?;
        Ok(self.memo_chain(i))
    }

    /// The generation of chain(i): a number that changes exactly when chain(i) is computed
    /// from new inputs, unique over the run (so two chains of the same generation are equal).
    /// The chain is computed into the memo if its inputs changed; callers that only compare
    /// generations (the corner and D-entry memos) so copy no chain.
    fn generation(&self, i: usize) -> Result<u64, ProbingError> {
        let key = self.chain_key(i);
        if let Some(Some((at, _, generation))) = self.chains.borrow().get(i) {
            if *at == key {
                return Ok(*generation);
            }
        }
        let ch = self.chain_uncached(i)?;
        let generation = self.generations.get() + 1;
        self.generations.set(generation);
        self.remember(&self.chains, i, (key, ch, generation));
        Ok(generation)
    }

    /// chain(i) from the memo, right after [`Self::generation`] made it current.
    fn memo_chain(&self, i: usize) -> Chain {
        *chain_in(&self.chains.borrow(), i)
    }

    fn chain_uncached(&self, i: usize) -> Result<Chain, ProbingError> {
        let en = &self.e[i];
        if let Some((lo, hi)) = en.lines {
            return Ok(Chain {
                c: en.c,
                r: 0.0,
                nin: lo,
                nout: hi,
                a: en.c,
                b: en.c,
                din: self.trig.w(lo),
                dout: self.trig.w(hi),
                arclen: 0.0,
                full: turn(lo, hi).abs() <= 1e-12,
            });
        }
        let (nin, ui) = self.tnorm(i, en.next)?;
        let (nout, uo) = self.tnorm(en.prev, i)?;
        let mut span = wrap_tau(nin - nout);
        if span > TAU - 1e-6 {
            span -= TAU;
        }
        Ok(Chain {
            c: en.c,
            r: en.r,
            nin,
            nout,
            a: en.c - en.r * ui,
            b: en.c - en.r * uo,
            din: Vector::new(-ui.y, ui.x),
            dout: Vector::new(-uo.y, uo.x),
            arclen: en.r * span.max(0.0),
            full: false,
        })
    }

    /// The first point at or after `smin` where chain `ch` enters S(k) (chain `ck`):
    /// (s, point, piece of k, arc length on chain k).
    fn enter_s(&self, ch: &Chain, ck: &Chain, smin: f64) -> Option<(f64, Point, Piece, f64)> {
        let eps = 1e-9 * self.disk.radius;
        let mut best: Option<(f64, Point, Piece, f64)> = None;
        let wants = |best: &Option<(f64, Point, Piece, f64)>, s: f64| {
            s >= smin - eps && best.is_none_or(|b| s < b.0)
        };
        let take = |best: &mut Option<(f64, Point, Piece, f64)>, s, x, p, sk| {
            if wants(best, s) {
                *best = Some((s, x, p, sk));
            }
        };
        let mut hits = Hits::new();
        // k's arriving line (t ≤ 0) and leaving line (t ≥ 0; the whole line if full).
        for (o, d, arriving) in [(ck.a, ck.din, true), (ck.b, ck.dout, false)] {
            hits.clear();
            ch.cross_line(o, d, &mut hits);
            for &(s, t) in &hits {
                let ok = ck.full || if arriving { t <= eps } else { t >= -eps };
                if !ok {
                    continue;
                }
                let x = ch.at(s).0;
                if cross(&d, &ch.dir_at(s, x)) < -1e-12 {
                    let (p, sk) = if arriving {
                        (Piece::In, t.min(0.0))
                    } else {
                        (Piece::Out, ck.arclen + t.max(0.0))
                    };
                    take(&mut best, s, x, p, sk);
                }
            }
            if ck.full {
                break;
            }
        }
        // chain(i) leaving on a line that grazes C(k) (both tangent to one edge of P, within
        // the tangency tolerance): rounding may keep the line just clear of the circle, and
        // chain(i) would run on to ∂D; or dip it into the circle, and the crossing would be
        // found up to √(2·tangent·r) round from the point of tangency, with a normal as far
        // from the line's, so that ∂R seems to turn there (`is_sharp`) and a zero reading
        // there is taken for a vertex. It reaches S̄(k) at the point of tangency, which may be
        // the end b of k's arc (chain(i)'s line is then k's leaving line) to rounding.
        let mut grazes = false;
        if ck.r > 0.0 && ck.arclen > 0.0 {
            let m = ch.b - ck.c;
            let t = -m.dot(&ch.dout);
            let foot = ch.b + t * ch.dout;
            let off = (foot - ck.c).norm() - ck.r;
            grazes = t >= 0.0 && off.abs() <= self.tol.tangent;
            if grazes && wants(&best, ch.arclen + t) {
                // The point of tangency, where C(k)'s normal is the line's own (u(ν) is the
                // line's direction turned back a quarter) if k is on the line's side.
                let un = Vector::new(ch.dout.y, -ch.dout.x);
                let (phi, uc) = if (ck.c - foot).dot(&un) > 0.0 {
                    (ch.nout, un)
                } else {
                    let v = (ck.c - foot) / (ck.c - foot).norm();
                    (ang(v), v)
                };
                // Past the arc's end b it is b itself where chain(i)'s line is k's own leaving
                // line fitted twice (the disks before k and k all tangent to one edge): the
                // common tangent of two disks 1e-8 apart is known only to about 1e-7 rad (their
                // readings are exact to a few ulps of the coordinates), and its point of
                // tangency on a large C(k) can fall that far round past b.
                let x = ck.c - ck.r * uc;
                let (x, phi, sa) = match ck.arc_param_at(phi) {
                    Some(sa) => (x, phi, Some(sa)),
                    None if turn(ch.nout, ck.nout).abs() <= SAME_NORMAL => {
                        (ck.b, ck.nout, Some(ck.arclen))
                    }
                    None => {
                        let at_end = (x - ck.b).norm() <= self.tol.point;
                        (x, phi, at_end.then_some(ck.arclen))
                    }
                };
                if let Some(sa) = sa {
                    if self.debug {
                        eprintln!("grazing corner at ({:.12}, {:.12}), off {off:e}", x.x, x.y);
                    }
                    take(&mut best, ch.arclen + t, x, Piece::Arc(phi), sa);
                }
            }
        }
        if ck.r > 0.0 {
            let mut ch_hits = Hits::new();
            ch.cross_circle(ck.c, ck.r, &mut ch_hits);
            for &(s, x) in &ch_hits {
                // A grazing line meets C(k) at the point of tangency alone (above).
                if grazes && s > ch.arclen {
                    continue;
                }
                // The angle is needed only for a crossing that would be kept.
                if wants(&best, s) && ch.dir_at(s, x).dot(&(x - ck.c)) < 0.0 {
                    let phi = ang(ck.c - x);
                    let sa = (wrap_tau(ck.nin - phi) * ck.r).min(ck.arclen);
                    take(&mut best, s, x, Piece::Arc(phi), sa);
                }
            }
        }
        best
    }

    /// The first point at or after `smin` where the chain crosses ∂D outward (`out`) or inward.
    fn cross_d(&self, ch: &Chain, smin: f64, out: bool) -> Option<(f64, Point)> {
        let mut hits = Hits::new();
        ch.cross_circle(self.disk.center, self.disk.radius, &mut hits);
        let eps = 1e-9 * self.disk.radius;
        hits.iter()
            .copied()
            .filter(|&(s, x)| {
                let radial = ch.dir_at(s, x).dot(&(x - self.disk.center));
                s >= smin - eps && if out { radial > 0.0 } else { radial < 0.0 }
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// [`Self::corner_from_chains`], from the cache while chain(i), chain(next(i)) and smin are
    /// those it was computed from; `gi` is chain(i)'s generation. Returns the corner and the
    /// generation of chain(next(i)), which the corner after it starts from.
    fn corner_from(&self, i: usize, gi: u64, smin: f64) -> Result<(Corner, u64), ProbingError> {
        let k = self.next(i);
        let gk = self.generation(k)?;
        if let Some(Some(m)) = self.corners.borrow().get(i) {
            if m.smin == smin.to_bits() && m.gi == gi && m.gk == gk {
                return Ok((m.corner, gk));
            }
        }
        let corner = {
            // Read in place: nothing below computes a chain.
            let chains = self.chains.borrow();
            self.corner_from_chains(chain_in(&chains, i), chain_in(&chains, k), smin)?
        };
        self.remember(
            &self.corners,
            i,
            CornerMemo {
                gi,
                gk,
                smin: smin.to_bits(),
                corner,
            },
        );
        Ok((corner, gk))
    }

    /// The corner of ∂R between chains ci and ck = chain(next(i)) at or after smin on ci.
    fn corner_from_chains(
        &self,
        ci: &Chain,
        ck: &Chain,
        smin: f64,
    ) -> Result<Corner, ProbingError> {
        let meet = self.enter_s(ci, ck, smin);
        let exit = self.cross_d(ci, smin, true);
        match (meet, exit) {
            (Some(m), e) if e.is_none_or(|e| m.0 <= e.0) => {
                let (_, ni) = ci.at(m.0);
                let nk = match m.2 {
                    Piece::Arc(phi) => phi,
                    Piece::In => ck.nin,
                    Piece::Out => ck.nout,
                };
                Ok(Corner::Meet {
                    x: m.1,
                    on_i: ci.piece(m.0),
                    on_k: m.2,
                    sk: m.3,
                    ni,
                    nk,
                })
            }
            (_, Some((s, x))) => {
                if self.debug {
                    eprintln!("chain leaves D: {ci:?}\n  before entering {ck:?}");
                }
                let (sk, _) = self
                    .cross_d(ck, f64::NEG_INFINITY, false)
                    .ok_or_else(|| self.bad("a chain never enters D"))?;
                Ok(Corner::Gap {
                    exit: x,
                    ni: ci.at(s).1,
                    sk,
                })
            }
            _ => Err(self.bad("a chain ends neither in R nor outside D")),
        }
    }

    /// The arc length at which chain(i), of the given generation, first enters D, from the
    /// memo while chain(i) is of the generation it was computed for.
    fn enters_d(&self, i: usize, generation: u64) -> Result<f64, ProbingError> {
        if let Some(Some((g, s))) = self.d_entries.borrow().get(i) {
            if *g == generation {
                return Ok(*s);
            }
        }
        let s = self
            .cross_d(&self.memo_chain(i), f64::NEG_INFINITY, false)
            .map(|h| h.0)
            .ok_or_else(|| self.bad("a chain never enters D"))?;
        self.remember(&self.d_entries, i, (generation, s));
        Ok(s)
    }

    /// Where chain(i) starts on ∂R: where chain(prev(i)) enters S(i); and chain(i)'s
    /// generation.
    fn start_on(&self, i: usize, depth: u32) -> Result<(f64, u64), ProbingError> {
        let p = self.prev(i);
        let (smin, gp) = if depth == 0 {
            let gp = self.generation(p)?;
            (self.enters_d(p, gp)?, gp)
        } else {
            self.start_on(p, depth - 1)?
        };
        let (c, gi) = self.corner_from(p, gp, smin)?;
        Ok((c.sk(), gi))
    }

    fn corner(&self, i: usize) -> Result<Corner, ProbingError> {
        let (s, gi) = self.start_on(i, 1)?;
        Ok(self.corner_from(i, gi, s)?.0)
    }

    /// The probe point of a corner and the direction into R to push it.
    fn corner_probe(&self, c: &Corner) -> (Point, Vector) {
        match *c {
            Corner::Meet { x, ni, nk, .. } => {
                let v = self.trig.u(ni) + self.trig.u(nk);
                (x, if v.norm() > 1e-9 { v } else { self.trig.u(ni) })
            }
            Corner::Gap { exit, ni, .. } => (
                exit,
                self.trig.u(ni) + (exit - self.disk.center) / self.disk.radius,
            ),
        }
    }

    // ---------------------------------------------------------------- condense and confirm

    /// Adds a supporting line (normal ν) at a point: the cone widens to hold it, and two
    /// distinct supporting lines make the point a vertex.
    fn add_normal(&mut self, i: usize, nu: f64) {
        let en = &mut self.e[i];
        let (lo, hi) = match en.lines {
            None => (nu, nu),
            Some((lo, hi)) => {
                let width = turn(lo, hi).max(0.0);
                let d = turn(lo, nu);
                if d < 0.0 {
                    (nu, hi)
                } else if d > width {
                    (lo, nu)
                } else {
                    (lo, hi)
                }
            }
        };
        en.lines = Some((lo, hi));
        if turn(lo, hi) > SAME_NORMAL {
            en.vertex = true;
        }
    }

    /// Makes disk i the point of it touching the line of normal ν.
    fn make_tangent_point(&mut self, i: usize, nu: f64) {
        let en = &mut self.e[i];
        if en.r > 0.0 {
            en.src = Some((en.c, en.r));
            en.c -= en.r * self.trig.u(nu);
            en.r = 0.0;
            en.tn.push((nu, 0.0));
        }
    }

    /// Makes disk i the point x of ∂P where it touches P, with its tangent there (normal ν,
    /// pointing to the disk's centre) as a supporting line, counted `copies` times among the
    /// condensed tangents if the disk is large enough to fix it (`reliable_tangent`).
    fn make_contact_point(&mut self, i: usize, x: Point, nu: f64, copies: usize) {
        let reliable = self.reliable_tangent(self.e[i].r);
        let en = &mut self.e[i];
        en.src = Some((en.c, en.r));
        en.c = x;
        en.r = 0.0;
        en.tn.clear();
        if let Some(err) = reliable {
            for _ in 0..copies {
                en.tn.push((nu, err));
            }
        }
        en.lines = None;
        self.add_normal(i, nu);
    }

    /// Makes disk i the point x where it touches P ([`Self::make_contact_point`]), with
    /// `lines` as further supporting lines there.
    fn contact_with_lines(&mut self, i: usize, x: Point, lines: impl IntoIterator<Item = f64>) {
        self.make_contact_point(i, x, ang(self.e[i].c - x), 1);
        for nu in lines {
            self.add_normal(i, nu);
        }
    }

    /// Whether the link from i to next(i) lies on a confirmed edge of normal ν.
    fn joined_along(&self, i: usize, nu: f64) -> bool {
        self.e[i]
            .joined
            .is_some_and(|(n, _)| turn(n, nu).abs() <= SAME_NORMAL)
    }

    /// How well a disk of radius r through a known point fixes its tangent there, in radians:
    /// the point is within `zero` of the circle, so the disk's contact with P may be up to
    /// √(2·zero/r) round from it.
    fn tangent_error(&self, r: f64) -> f64 {
        (2.0 * self.tol.zero / r).sqrt()
    }

    /// The error of the tangent a disk of radius r fixes at a known point on it
    /// (`tangent_error`), if small enough for the tangent to serve as a supporting line that
    /// confirms an edge (the paper's condensed disk, counted as two p-disks): a line confirmed
    /// through a worse anchor can swallow a vertex that turns by less than that error
    /// (docs/probing.md, Decisions).
    fn reliable_tangent(&self, r: f64) -> Option<f64> {
        let err = self.tangent_error(r);
        (err <= ANCHOR_TURN).then_some(err)
    }

    /// The condense operation (§II.B) on j and k = next(j), and its point analogues. Returns
    /// the entries to revisit if anything changed.
    fn condense_pair(&mut self, j: usize, k: usize) -> Result<Option<Revisit>, ProbingError> {
        if j == k {
            return Ok(None);
        }
        // Only the geometry is read here; k's other knowledge moves to j if they merge.
        let ((ac, ar), (bc, br)) = ((self.e[j].c, self.e[j].r), (self.e[k].c, self.e[k].r));
        let tol = self.tol;
        match (ar == 0.0, br == 0.0) {
            (true, true) => {
                if (ac - bc).norm() > tol.point && !self.misplaced_tangent_point(j, k) {
                    return Ok(None);
                }
                // A measured point keeps its place (see `misplaced_tangent_point`).
                if self.e[k].zero > 0 && self.e[j].zero == 0 {
                    self.e[j].c = bc;
                    self.e[j].src = self.e[k].src;
                } else if self.e[j].src.is_none() {
                    self.e[j].src = self.e[k].src;
                }
                // One point of ∂P: j keeps the union of what both knew.
                let tn = std::mem::take(&mut self.e[k].tn);
                let (zero, vertex, lines, joined, rough) = {
                    let b = &self.e[k];
                    (b.zero, b.vertex, b.lines, b.joined, b.rough)
                };
                self.e[j].zero += zero;
                self.e[j].rough = self.e[j].rough.max(rough);
                self.e[j].tn.extend(tn);
                self.e[j].vertex |= vertex;
                if let Some((lo, hi)) = lines {
                    self.add_normal(j, lo);
                    self.add_normal(j, hi);
                }
                // The link j → k vanishes; k's link to its successor is now j's.
                self.e[j].joined = joined;
                self.unlink(k);
                Ok(Some([j, self.prev(j), self.next(j)].into()))
            }
            (true, false) | (false, true) => {
                let (p, d) = if ar == 0.0 { (j, k) } else { (k, j) };
                let (pc, dc, dr) = (self.e[p].c, self.e[d].c, self.e[d].r);
                let delta = (pc - dc).norm() - dr;
                let slack = if self.rule(Rule::InsideSlack) {
                    INSIDE_SLACK
                } else {
                    1.0
                };
                if delta < -slack * tol.zero {
                    if let Some(y) = self
                        .tangent_point_past_end(p, d)
                        .filter(|_| self.rule(Rule::TangentPointPastEnd))
                    {
                        if self.debug {
                            eprintln!(
                                "tangent point #{p} {:e} inside disk #{d}: moved {:e} to the crossing",
                                -delta,
                                (y - pc).norm()
                            );
                        }
                        self.e[p].c = y;
                        return Ok(Some([p, self.prev(p), self.next(p)].into()));
                    }
                    if self.debug {
                        eprintln!(
                            "point #{p} at ({:.12}, {:.12}) inside disk #{d} at ({:.12}, {:.12}) r {dr:e}",
                            pc.x, pc.y, dc.x, dc.y
                        );
                    }
                    return Err(self.bad(format!(
                        "a known point of the polygon is {:e} inside a probe disk",
                        -delta
                    )));
                }
                // A disk too small to fix its tangent at p (`POINT_LINE_TURN`) says only that
                // ∂P passes within r of its centre, and a known point within r of its circle
                // says as much: the disk is condensed into it. Left beside it, the walk probed
                // the disk's feasible arc again and read p once more (trial 8134).
                if delta > tol.zero
                    && (delta > dr
                        || self.tangent_error(dr) <= POINT_LINE_TURN
                        || !self.rule(Rule::TinyDiskGivesWay))
                {
                    if self.rough_line_beyond(p, d) {
                        return Ok(Some([p, self.prev(p), self.next(p)].into()));
                    }
                    return Ok(None);
                }
                let nu = ang(dc - pc);
                // The disk's tangent at p is a supporting line, if the disk fixes it at all
                // (`POINT_LINE_TURN`). Its direction is known only to within √(2·zero/r);
                // `vertices` refits every edge through its extreme members.
                let err = self.tangent_error(dr);
                if err <= POINT_LINE_TURN {
                    self.add_normal(p, nu);
                    self.e[p].rough = self.e[p].rough.max(err);
                }
                if let Some(err) = self.reliable_tangent(dr) {
                    self.e[p].tn.push((nu, err));
                }
                self.unlink(d);
                Ok(Some([p, self.prev(p), self.next(p)].into()))
            }
            (false, false) => {
                let l = (ac - bc).norm();
                let (small, big) = if ar <= br { (j, k) } else { (k, j) };
                let (sc, sr, bc, br) = (
                    self.e[small].c,
                    self.e[small].r,
                    self.e[big].c,
                    self.e[big].r,
                );
                if l + sr > br + tol.contain {
                    return Ok(None);
                }
                if l + sr < br - tol.zero || l <= 1e-15 * self.disk.radius {
                    if l <= tol.point && (br - sr).abs() <= tol.zero {
                        // The same disk twice.
                        self.unlink(small);
                        return Ok(Some([big, self.prev(big), self.next(big)].into()));
                    }
                    return Err(self.bad("a probe disk lies inside another without touching it"));
                }
                // C_small ⊂ C_big: both touch P where they touch each other (§II.B).
                let p = bc + (sc - bc) * (br / l);
                // Counted as two p-disks (§II.B).
                self.make_contact_point(small, p, ang(bc - p), 2);
                self.unlink(big);
                Ok(Some([small, self.prev(small), self.next(small)].into()))
            }
        }
    }

    /// A disk two to [`STRAY_REACH`] entries from the known point i whose circle passes
    /// within `zero` of it, with an entry between whose contact lies farther from i than the
    /// disk's can (√(2·r·zero), twice over). A p-disk meets P once, so such a disk touches P
    /// beside i and the ring holds it out of order: the walk linked later points of the edge
    /// before it (placed from a corner on its circle, or from a tangent known only roughly).
    /// Left there, its circle is the walk's next corner, back at i. It is dropped, not
    /// condensed into i: its contact may be a vertex beside i, whose tangent is no supporting
    /// line at i (docs/probing.md, Decisions).
    fn stray_through(&self, i: usize) -> Option<usize> {
        if self.len < 4 {
            return None;
        }
        let x = self.e[i].c;
        // How far from x an entry's contact lies at least.
        let away = |j: usize| (self.e[j].c - x).norm() - self.e[j].r;
        for forward in [true, false] {
            let step = |j: usize| if forward { self.next(j) } else { self.prev(j) };
            let mut j = step(i);
            for _ in 1..STRAY_REACH.min(self.len / 2) {
                j = step(j);
                let en = &self.e[j];
                if en.is_point() || away(j).abs() > self.tol.zero {
                    continue;
                }
                // The disk touches P within √(2·r·zero) of x: out of order only if an entry
                // between lies farther out.
                let reach = 2.0 * (2.0 * en.r * self.tol.zero).sqrt();
                let mut b = step(i);
                while b != j {
                    if away(b) > reach {
                        return Some(j);
                    }
                    b = step(b);
                }
            }
        }
        None
    }

    /// Three p-disks through one point, or a line of ∂R and two p-disks, or two lines and one
    /// p-disk (§II.F, rules 1, 3 and 4 to confirm a vertex): where chain(prev i) enters C(i)
    /// at the point where chain(i) enters S(next i), both crossing C(i) there, the feasible
    /// arc ζ(i) ∩ ∂R is that point alone, so disk i touches P there. A neighbour takes part
    /// by its circle if it is a disk, by its supporting line if it is a point (its leaving
    /// line for prev(i), its arriving line for next(i)). Disk i becomes that point of ∂P, with
    /// its own tangent and the neighbours' lines as supporting lines; settling it condenses
    /// neighbouring disks into it, and the two outermost normals make it a vertex. Only in a
    /// ring of five or more, so that three entries remain (docs/probing.md, Decisions).
    /// Returns the entries to revisit if it did.
    fn pinch(&mut self, i: usize) -> Result<Option<Revisit>, ProbingError> {
        let (p, n) = (self.prev(i), self.next(i));
        if self.len < 5 || self.e[i].is_point() {
            return Ok(None);
        }
        // A neighbour that is a point takes part by its supporting line (rules 3 and 4).
        let lined = |j: usize| self.e[j].is_point() && self.e[j].lines.is_some();
        let (pl, nl) = (lined(p), lined(n));
        if (self.e[p].is_point() && !pl) || (self.e[n].is_point() && !nl) {
            return Ok(None);
        }
        // Without a point where p's circle or leaving line meets C(i) on n's circle or arriving
        // line there is no such corner; this is cheap, the corners are not.
        let (ci, ri) = (self.e[i].c, self.e[i].r);
        let meets: arrayvec::ArrayVec<Point, 2> = match self.e[p].lines {
            Some((_, hi)) if pl => {
                let (a, d) = (self.e[p].c, self.trig.w(hi));
                let Some(ts) = line_circle(a, d, ci, ri) else {
                    return Ok(None);
                };
                ts.map(|t| a + t * d).into()
            }
            _ => circle_circle(self.e[p].c, self.e[p].r, ci, ri),
        };
        let (cn, rn) = (self.e[n].c, self.e[n].r);
        let on_n = |x: &Point| match self.e[n].lines {
            Some((lo, _)) if nl => self.trig.u(lo).dot(&(x - cn)).abs() <= self.tol.zero,
            _ => ((x - cn).norm() - rn).abs() <= self.tol.zero,
        };
        if !meets.iter().any(on_n) {
            return Ok(None);
        }
        // A corner that cannot be computed proves nothing here; the phases report it.
        let (Ok(before), Ok(after)) = (self.corner(p), self.corner(i)) else {
            return Ok(None);
        };
        let (
            Corner::Meet {
                x: x0,
                on_i: pi,
                on_k: Piece::Arc(a0),
                ni: np,
                ..
            },
            Corner::Meet {
                x: x1,
                on_i: Piece::Arc(a1),
                on_k: pk,
                nk: nn,
                ..
            },
        ) = (before, after)
        else {
            return Ok(None);
        };
        let ok_p = if pl {
            matches!(pi, Piece::Out)
        } else {
            matches!(pi, Piece::Arc(_))
        };
        let ok_n = if nl {
            matches!(pk, Piece::In)
        } else {
            matches!(pk, Piece::Arc(_))
        };
        if !ok_p || !ok_n {
            return Ok(None);
        }
        let Some(x) = closed_arc(x0, np, a0, x1, a1, nn, self.tol.zero) else {
            return Ok(None);
        };
        let lines = [pl.then_some(np), nl.then_some(nn)];
        self.contact_with_lines(i, x, lines.into_iter().flatten());
        if self.debug {
            eprintln!(
                "vertex where ζ(#{i}) closes: ({:.12}, {:.12}), lines {pl} {nl}, turns {:e} {:e}",
                x.x,
                x.y,
                turn(np, a0),
                turn(a1, nn)
            );
        }
        Ok(Some([i, p, n].into()))
    }

    /// Whether the rough supporting line of the known point p that faces its neighbour d
    /// turned to the common tangent of p and d. The line faces d if it is p's leaving line and
    /// d is next, or its arriving line and d is prev; a point with one line (not a vertex) has
    /// it both ways, and then both turn. Rough lines are tiny disks' tangents, known only to
    /// `rough`. The line turns where d lies wholly beyond it: d touches P, so the line cuts
    /// into P and supports nothing, and the chain from p along it passes between d and P and
    /// misses d (trial 5190, short edges: a tangent 3.8e-3 rad off a 1e-4 edge passed 2e-7
    /// inside the disk read halfway along it, and the walk went round ∂D again, rereading
    /// what it had read). A confirmed line stays, as does a point's single line where either
    /// of its links is confirmed, and a line farther than `rough` from the tangent.
    fn rough_line_beyond(&mut self, p: usize, d: usize) -> bool {
        let en = &self.e[p];
        let Some((lo, hi)) = en.lines else {
            return false;
        };
        if en.rough <= 0.0 {
            return false;
        }
        let single = turn(lo, hi).abs() <= SAME_NORMAL;
        if !self.rule(if single {
            Rule::RoughSingleLineBeyond
        } else {
            Rule::RoughLineBeyond
        }) {
            return false;
        }
        let leaving = self.next(p) == d;
        let confirmed = if leaving {
            en.joined.is_some()
        } else {
            self.e[d].joined.is_some()
        };
        // A point's single line is both its arriving and its leaving line.
        let other_confirmed = single
            && if leaving {
                self.e[self.prev(p)].joined.is_some()
            } else {
                en.joined.is_some()
            };
        if confirmed || other_confirmed || (!leaving && self.prev(p) != d) {
            return false;
        }
        let line = if leaving { hi } else { lo };
        let beyond = self.trig.u(line).dot(&(self.e[d].c - en.c)) - self.e[d].r;
        if beyond <= self.tol.tangent {
            return false;
        }
        let tangent = if leaving {
            self.tnorm(p, d)
        } else {
            self.tnorm(d, p)
        };
        let Ok((nu, _)) = tangent else {
            return false;
        };
        let rough = self.e[p].rough;
        // The cone stays a cone: the new line still turns the same way from the other.
        let keeps = single
            || if leaving {
                turn(lo, nu) > SAME_NORMAL
            } else {
                turn(nu, hi) > SAME_NORMAL
            };
        if turn(line, nu).abs() > rough || !keeps {
            return false;
        }
        if self.debug {
            eprintln!(
                "rough line {line} of #{p} turns to {nu}, the tangent to #{d} ({beyond:e} beyond)"
            );
        }
        self.e[p].lines = Some(if single {
            (nu, nu)
        } else if leaving {
            (lo, nu)
        } else {
            (nu, hi)
        });
        true
    }

    /// Where the tangent point p should be if it lies inside disk d: a disk that touches P at
    /// the vertex ending a confirmed edge is within the tangency tolerance τ of the edge's line,
    /// but its point of tangency with the line lies up to √(2τr) past the vertex, where the
    /// next disk may hold it ([`Self::misplaced_tangent_point`] is the same with a measured
    /// point). The disk's contact is on its circle outside d: the crossing of the two circles
    /// nearest p, if it is within twice that reach. `None` for a measured point, or one not on
    /// the circle of the disk it came from.
    fn tangent_point_past_end(&self, p: usize, d: usize) -> Option<Point> {
        let en = &self.e[p];
        let (sc, sr) = en.src?;
        if en.zero > 0 || sr <= self.tol.zero || ((en.c - sc).norm() - sr).abs() > self.tol.zero {
            return None;
        }
        let reach = 2.0 * (2.0 * sr * self.tol.tangent).sqrt();
        circle_circle(sc, sr, self.e[d].c, self.e[d].r)
            .into_iter()
            .filter(|y| (y - en.c).norm() <= reach)
            .min_by(|a, b| (a - en.c).norm().total_cmp(&(b - en.c).norm()))
    }

    /// Whether one of the points j and k = next(j) is a tangent point placed past the other, a
    /// measured point of ∂P: a disk that touches P at the vertex ending a confirmed edge is
    /// within the tangency tolerance τ of the edge's line, but its point of tangency with the
    /// line lies up to √(2τr) past the vertex. Taken as a point of ∂P, it then comes after a
    /// later zero reading at the vertex itself, out of order. Both are then the vertex.
    fn misplaced_tangent_point(&self, j: usize, k: usize) -> bool {
        let (a, b) = (&self.e[j], &self.e[k]);
        if (a.zero > 0) == (b.zero > 0) || (a.c - b.c).norm() > SLIDE * self.disk.radius {
            return false;
        }
        // The line the tangent point lies on: j's leaving line or k's arriving one.
        let nu = if a.zero == 0 {
            a.lines.map(|(_, hi)| hi)
        } else {
            b.lines.map(|(lo, _)| lo)
        };
        nu.is_some_and(|nu| self.trig.w(nu).dot(&(b.c - a.c)) < 0.0)
    }

    /// Whether the run of entries touching the line of normal ν proves it an edge (§II.F, "a
    /// line tangent to three p-disks"): some member's contact is forced onto the line and the
    /// line is a supporting line there, and a second contact lies on it. Forced are
    /// - a disk with members on both sides of it along the line: its feasible arc is its tangent
    ///   point alone (the paper's three p-disks); a disk smaller than its distance to them
    ///   needs them `TINY_MIDDLE` tangency tolerances away;
    /// - a known point of ∂P between two known points: a boundary point inside a segment of a
    ///   convex set has the segment on its supporting line (a zero-disk between two disks
    ///   forces nothing: the disks may touch P off the line);
    /// - a point where a condensed disk's tangent line is this line, unless that tangent alone
    ///   fixes the line over too long a lever ([`Self::tilts_alone`]);
    /// - two measured points of ∂P and a third member ([`Self::measured_pair_and_another`]).
    ///
    /// With tolerances the tests are taken at a distance: the members on either side must be
    /// at least `SPREAD` of the run's length (and `SEPARATE` × R) away, so that a vertex hidden
    /// between members cannot tilt the line by more than the tangency tolerance over SPREAD.
    fn determines_line(&self, run: &[usize], nu: f64) -> bool {
        // Every rule below needs three members, except a condensed tangent with one more.
        if run.len() < 3 && run.iter().all(|&m| self.e[m].tn.is_empty()) {
            return false;
        }
        let (d, un) = (self.trig.w(nu), self.trig.u(nu));
        let mut ts = self.ts_buf.borrow_mut();
        ts.clear();
        ts.extend(run.iter().map(|&m| d.dot(&self.touch(m, un).coords)));
        let span = ts[ts.len() - 1] - ts[0];
        let sep = SEPARATE * self.tol.tangent;
        let gap = self.member_gap(span);
        if self.measured_pair_and_another(run, &ts, gap) {
            return true;
        }
        run.iter().enumerate().any(|(idx, &m)| {
            let tm = ts[idx];
            let en = &self.e[m];
            if !en.is_point() {
                let before = ts[..idx].iter().map(|&t| tm - t).fold(0.0, f64::max);
                let after = ts[idx + 1..].iter().map(|&t| t - tm).fold(0.0, f64::max);
                let gap = if en.r < before.min(after) {
                    gap.max(TINY_MIDDLE * self.tol.tangent)
                } else {
                    gap
                };
                before >= gap && after >= gap
            } else if (0..idx).any(|b| self.e[run[b]].is_point() && tm - ts[b] >= gap)
                && (idx + 1..run.len()).any(|a| self.e[run[a]].is_point() && ts[a] - tm >= gap)
            {
                // A known point inside a segment of known points: the segment is in ∂P.
                true
            } else if en.tn.iter().any(|&(t, err)| {
                turn(t, nu).abs() <= TN_MATCH && !self.tilts_alone(run, m, err, &ts, tm)
            }) {
                ts.iter().any(|&t| (t - tm).abs() >= sep)
            } else {
                false
            }
        })
    }

    /// How far a middle member of a run of length `span` must be from the members on either
    /// side for [`Self::determines_line`]: a vertex hidden between members at distances a and
    /// b from a middle one, over a run of length L, tilts the line unseen by up to
    /// tangent·L/min(a, b), kept below LINE_ERROR × R; and at least `SEPARATE` τ.
    fn member_gap(&self, span: f64) -> f64 {
        let spread = self.tol.tangent / (LINE_ERROR * self.disk.radius);
        (spread * span).max(SEPARATE * self.tol.tangent)
    }

    /// Whether a line resting on m's condensed tangent (error `err`, m at `tm` along the line)
    /// could hide a vertex that tilts it by more than `LINE_ERROR` × R: with one more member
    /// only, and that one not a measured point of ∂P, the tangent alone fixes the line's
    /// direction, so over the lever to that member it may be off by err × lever. Trial 637 (a
    /// near-flat 15-gon): a zero reading at the tangent point of the line from a point of the
    /// last edge to a disk of radius 0.0117 has that disk's tangent (err 8e-5) along the line
    /// by construction, and a vertex 0.015 past the point, turning by 4.6e-4, hides under the
    /// 0.23 lever.
    fn tilts_alone(&self, run: &[usize], m: usize, err: f64, ts: &[f64], tm: f64) -> bool {
        if run.len() != 2 || run.iter().any(|&o| o != m && self.e[o].zero > 0) {
            return false;
        }
        let lever = ts.iter().map(|&t| (t - tm).abs()).fold(0.0, f64::max);
        err * lever > LINE_ERROR * self.disk.radius
    }

    /// Two measured points of ∂P (zero readings) on the line, at least `PAIR` nudges apart,
    /// and a third member at least `gap` from both. The segment between the two points lies in
    /// P, so a disk tangent to the line between them would meet P unless the line supports P;
    /// and a member beyond them, its contact later (or earlier) along ∂P than both, could only
    /// be reached by a boundary that crossed the line a third time. Either way the line
    /// supports P and holds an edge: the paper's "three p-disks", with the two points as
    /// p-disks of radius 0.
    ///
    /// With tolerances this is weaker than it reads: two points a apart fix the line's
    /// direction only to 2(τ + nudge)/a, and a third member at distance D lets it turn by up to
    /// τ/D more. Near a vertex the pair is typically 1e-8 apart (the walk's last probes before
    /// the vertex) and the third member 1e-3 away; a line through the vertex tangent to a disk
    /// that touches P just past the *next* vertex can then pass for the edge (docs/probing.md,
    /// Decisions). Requiring the pair to be `gap` apart, as the other rules require of their
    /// members, makes the regular 900- and 1000-gons creep past their budget again.
    fn measured_pair_and_another(&self, run: &[usize], ts: &[f64], gap: f64) -> bool {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (idx, &m) in run.iter().enumerate() {
            let en = &self.e[m];
            if en.is_point() && en.zero > 0 {
                lo = lo.min(ts[idx]);
                hi = hi.max(ts[idx]);
            }
        }
        hi - lo >= PAIR * self.tol.nudge && ts.iter().any(|&t| t <= lo - gap || t >= hi + gap)
    }

    /// Whether entry i touches the line un·x = h (a disk tangent to it, a point on it), with
    /// `un` = u(ν) the line's unit normal.
    fn on_line(&self, i: usize, un: Vector, h: f64) -> bool {
        let en = &self.e[i];
        let off = un.dot(&en.c.coords) - en.r - h;
        off.abs() <= self.tol.tangent
    }

    /// Where entry i touches the line of unit normal `un` = u(ν).
    fn touch(&self, i: usize, un: Vector) -> Point {
        let en = &self.e[i];
        en.c - en.r * un
    }

    /// Joins k onto the confirmed line through j (u(ν)·x = h): a disk tangent to a confirmed
    /// line touches P there.
    fn join(&mut self, j: usize, k: usize, nu: f64, h: f64) {
        // A line confirmed again next to itself is the same edge: keep the first fit.
        let (nu, h) = match self.e[self.prev(j)].joined {
            Some((n0, h0)) if turn(n0, nu).abs() <= SAME_NORMAL => (n0, h0),
            _ => (nu, h),
        };
        self.make_tangent_point(j, nu);
        self.make_tangent_point(k, nu);
        // A point whose only lines are rough tangents within their error of the confirmed
        // line (`rough`) has the line instead: unioned with it, a tangent 3.3e-5 rad off made
        // a point of an edge a vertex (trial 2428, whose walk then cycled). A vertex mark
        // goes with them: a zero reading at a corner of ∂R that was sharp only by the rough
        // tangent is no better evidence of a vertex than the tangent (trial 6901).
        let give_way = self.rule(Rule::RoughGivesWay);
        for i in [j, k] {
            let en = &mut self.e[i];
            let within = |a: f64| turn(nu, a).abs() <= en.rough;
            if give_way
                && en.rough > 0.0
                && en.lines.is_some_and(|(lo, hi)| within(lo) && within(hi))
            {
                en.lines = None;
                en.rough = 0.0;
                en.vertex = false;
            }
        }
        self.add_normal(j, nu);
        self.add_normal(k, nu);
        // A point on the line that is not a vertex has the line as its supporting line: the
        // tangents of the disks condensed into it agree with it to within SAME_NORMAL (a wider
        // cone makes it a vertex, `add_normal`) but are known only to √(2·zero/r), and where
        // its leaving line crosses the next circle at a shallow angle, such a difference moves
        // the corner far enough along the circle that the next chain seems to start inside
        // S(next) (a walk that probes one point forever).
        for i in [j, k] {
            if !self.e[i].vertex {
                self.e[i].lines = Some((nu, nu));
            }
        }
        self.e[j].joined = Some((nu, h));
    }

    /// The line for a run from f to l, confirmed on (ν, h): where the link behind f is
    /// already confirmed on a line of the same normal (the same edge, confirmed again ahead of
    /// its first run), the line through the extreme members of both runs, if it agrees with ν
    /// to REFIT; the run behind takes it too, its links and its points' cones. The first fit
    /// may rest on members 4e-8 apart, its direction 1.3e-8 rad off: run out to the edge's
    /// far end it crossed the line of the next known point inside P (trial 8920).
    fn refit_union(&mut self, f: usize, l: usize, nu: f64, h: f64) -> (f64, f64) {
        let p = self.prev(f);
        let Some((n0, _)) = self.e[p].joined else {
            return (nu, h);
        };
        if turn(n0, nu).abs() > SAME_NORMAL {
            return (nu, h);
        }
        let mut s = p;
        for _ in 0..self.len {
            let b = self.prev(s);
            match self.e[b].joined {
                Some((n1, _)) if b != l && turn(n1, n0).abs() <= SAME_NORMAL => s = b,
                _ => break,
            }
        }
        let Ok((nu2, u2)) = self.tnorm(s, l) else {
            return (nu, h);
        };
        if turn(nu, nu2).abs() > REFIT {
            return (nu, h);
        }
        let h2 = u2.dot(&self.e[s].c.coords) - self.e[s].r;
        // The run behind, s to f: its links take the line, its points' cones the normal.
        let swap = |a: f64| {
            if turn(a, n0).abs() <= SAME_NORMAL {
                nu2
            } else {
                a
            }
        };
        let mut q = s;
        loop {
            if q != f {
                self.e[q].joined = Some((nu2, h2));
            }
            if let Some((lo, hi)) = self.e[q].lines {
                self.e[q].lines = Some((swap(lo), swap(hi)));
            }
            if q == f {
                break;
            }
            q = self.next(q);
        }
        if self.debug {
            eprintln!("union refit from #{s}: ν {n0:.12} -> {nu2:.12}");
        }
        (nu2, h2)
    }

    /// Confirms edges around entry i; adds the entries to revisit to `work`.
    fn confirm_edges(&mut self, i: usize, work: &mut Vec<usize>) -> Result<(), ProbingError> {
        let p = self.prev(i);
        let pp = self.prev(p);
        let n = self.next(i);
        for j in [pp, p, i, n] {
            if !self.e[j].alive {
                continue;
            }
            let k = self.next(j);
            if j == k || self.e[j].joined.is_some() || self.e[j].no_line == self.epoch {
                continue;
            }
            if let Some(v) = self.extend_line(j, k) {
                self.epoch += 1;
                work.extend(v);
                continue;
            }
            if self.try_confirm(j, k, work)? {
                self.epoch += 1;
            } else {
                self.e[j].no_line = self.epoch;
            }
        }
        Ok(())
    }

    /// A disk or point tangent to the confirmed line of its neighbour, ahead of it, is on it.
    fn extend_line(&mut self, j: usize, k: usize) -> Option<Revisit> {
        let slack = 1e-7 * self.disk.radius;
        let pj = self.prev(j);
        if let Some((nu, h)) = self.e[pj].joined {
            let (un, wn) = (self.trig.u(nu), self.trig.w(nu));
            if pj != k
                && self.on_line(k, un, h)
                && wn.dot(&(self.touch(k, un) - self.e[j].c)) > -slack
            {
                self.join(j, k, nu, h);
                return Some([j, k, self.next(k)].into());
            }
        }
        if let Some((nu, h)) = self.e[k].joined {
            let nk = self.next(k);
            let (un, wn) = (self.trig.u(nu), self.trig.w(nu));
            if nk != j
                && self.on_line(j, un, h)
                && wn.dot(&(self.e[k].c - self.touch(j, un))) > -slack
            {
                self.join(j, k, nu, h);
                return Some([self.prev(j), j, k].into());
            }
        }
        None
    }

    /// A line tangent to three p-disks is an edge (§II.F). Candidates through the pair (j, k):
    /// their common tangent and the known supporting lines of either. Adds the entries to
    /// revisit to `work` and tells whether it confirmed a line.
    fn try_confirm(
        &mut self,
        j: usize,
        k: usize,
        work: &mut Vec<usize>,
    ) -> Result<bool, ProbingError> {
        // (ν, h, u(ν)): each normal's sine and cosine are taken once.
        let mut cands = arrayvec::ArrayVec::<_, 3>::new();
        if let Ok((nu, un)) = self.tnorm(j, k) {
            let en = &self.e[j];
            cands.push((nu, un.dot(&en.c.coords) - en.r, un));
        }
        if let Some((_, hi)) = self.e[j].lines {
            let un = self.trig.u(hi);
            cands.push((hi, un.dot(&self.e[j].c.coords), un));
        }
        if let Some((lo, _)) = self.e[k].lines {
            let un = self.trig.u(lo);
            cands.push((lo, un.dot(&self.e[k].c.coords), un));
        }
        let slack = 1e-7 * self.disk.radius;
        for &(nu, h, un) in &cands {
            let wn = Vector::new(-un.y, un.x);
            if !(self.on_line(j, un, h) && self.on_line(k, un, h)) {
                continue;
            }
            if wn.dot(&(self.touch(k, un) - self.touch(j, un))) < -slack {
                continue;
            }
            // The run of consecutive entries on the line, each ahead of the one before. It is
            // contiguous in the ring, so it holds its neighbour only once it holds the whole
            // ring, and then the neighbour is its other end.
            let (mut f, mut l) = (j, k);
            loop {
                let b = self.prev(f);
                if b == l
                    || self.e[b].joined.is_some()
                    || !self.on_line(b, un, h)
                    || wn.dot(&(self.touch(f, un) - self.touch(b, un))) < -slack
                {
                    break;
                }
                f = b;
            }
            loop {
                let a = self.next(l);
                if a == f
                    || self.e[l].joined.is_some()
                    || !self.on_line(a, un, h)
                    || wn.dot(&(self.touch(a, un) - self.touch(l, un))) < -slack
                {
                    break;
                }
                l = a;
            }
            let mut run = std::mem::take(&mut self.run_buf);
            run.clear();
            let mut m = f;
            run.push(m);
            while m != l {
                m = self.next(m);
                run.push(m);
            }
            if !self.determines_line(&run, nu) {
                self.run_buf = run;
                continue;
            }
            let count = run.len();
            // Refit through the extreme members, where the line is best determined.
            let (f, l) = (run[0], run[run.len() - 1]);
            let (mut nu, mut h) = (nu, h);
            if let Ok((nu2, u2)) = self.tnorm(f, l) {
                if turn(nu, nu2).abs() <= REFIT {
                    let en = &self.e[f];
                    nu = nu2;
                    h = u2.dot(&en.c.coords) - en.r;
                }
            }
            self.last_confirmed = self.probes.len();
            if self.debug {
                eprintln!(
                    "confirm line ν={nu:.12} h={h:.12} over {} entries ({count} members)",
                    run.len()
                );
                for &m in &run {
                    let en = &self.e[m];
                    eprintln!(
                        "   #{m} c=({:.12},{:.12}) r={:e} lines={:?} zero={} tn={:?} joined={:?}",
                        en.c.x, en.c.y, en.r, en.lines, en.zero, en.tn, en.joined
                    );
                }
            }
            // A run that carries on a confirmed run of the same edge: both on one fit.
            if self.rule(Rule::RefitUnion) {
                (nu, h) = self.refit_union(run[0], l, nu, h);
            }
            for idx in 0..run.len() - 1 {
                self.join(run[idx], run[idx + 1], nu, h);
            }
            if self.first_run.is_none() {
                self.first_run = Some(run[0]);
            }
            work.extend(run.iter().copied());
            work.push(self.prev(f));
            work.push(self.next(l));
            self.run_buf = run;
            return Ok(true);
        }
        Ok(false)
    }

    fn settle(&mut self, id: usize) -> Result<(), ProbingError> {
        let mut work = std::mem::take(&mut self.work_buf);
        work.clear();
        work.push(id);
        // Anything may have changed since the last settle.
        self.epoch += 1;
        let mut guard = 0;
        while let Some(i) = work.pop() {
            guard += 1;
            if guard > 200 {
                return Err(self.bad("settling the ring did not end"));
            }
            if !self.e[i].alive {
                continue;
            }
            let p = self.prev(i);
            if self.first_run.is_none() || self.baseline {
                self.stack.push(p);
                self.stack.push(i);
            }
            let n = self.next(i);
            let mut did = None;
            for (a, b) in [(p, i), (i, n)] {
                if self.e[a].no_condense == self.epoch {
                    continue;
                }
                if let Some(v) = self.condense_pair(a, b)? {
                    did = Some(v);
                    break;
                }
                self.e[a].no_condense = self.epoch;
            }
            // Then a feasible arc closed to a point (rules 1, 3 and 4 of §II.F).
            for j in [p, i, n] {
                if did.is_some() {
                    break;
                }
                if self.e[j].no_pinch != self.epoch {
                    did = self.pinch(j)?;
                    self.e[j].no_pinch = self.epoch;
                }
            }
            // A new known point only: a point's neighbourhood changes little when it is
            // revisited.
            if did.is_none() && i == id && self.e[i].is_point() && self.rule(Rule::StrayThrough) {
                if let Some(d) = self.stray_through(i) {
                    let (dp, dn) = (self.prev(d), self.next(d));
                    if self.debug {
                        eprintln!("stray disk #{d} through point #{i}");
                    }
                    self.unlink(d);
                    did = Some([i, dp, dn].into());
                }
            }
            if let Some(v) = did {
                self.epoch += 1;
                work.extend(v);
                continue;
            }
            self.confirm_edges(i, &mut work)?;
        }
        self.work_buf = work;
        Ok(())
    }

    // ---------------------------------------------------------------- the two phases

    /// Whether ∂R turns at the corner: the two chains meet there with different normals, or
    /// one leaves D. Where chain(i) only grazes C(next i) (both tangent to one edge of P), ∂R
    /// runs straight through, and a zero reading there is a point of an edge, not a vertex.
    fn is_sharp(c: &Corner) -> bool {
        match *c {
            Corner::Meet { ni, nk, .. } => turn(ni, nk).abs() > SAME_NORMAL,
            Corner::Gap { .. } => true,
        }
    }

    fn is_q_star(c: &Corner) -> bool {
        !matches!(
            c,
            Corner::Meet {
                on_i: Piece::Arc(_),
                on_k: Piece::Arc(_),
                ..
            }
        )
    }

    fn phase1(&mut self) -> Result<(), ProbingError> {
        let mut guard = 0;
        while if self.baseline {
            !self.all_joined()
        } else {
            self.first_run.is_none()
        } {
            guard += 1;
            if guard > self.budget + 10 {
                return Err(ProbingError::BudgetExceeded {
                    budget: self.budget,
                });
            }
            self.progressing()?;
            // Q* before Q (§III.A step 1), the most recently changed corners first.
            let rank = |c: &Corner| if Self::is_q_star(c) { 0 } else { 2 };
            self.stack
                .retain(|&i| self.e[i].alive && self.e[i].joined.is_none());
            self.stack.dedup();
            let mut order: Vec<usize> = self.stack.iter().rev().copied().collect();
            let start = self.e.iter().position(|e| e.alive).unwrap_or(0);
            let mut i = start;
            for _ in 0..self.len {
                if self.e[i].joined.is_none() {
                    order.push(i);
                }
                i = self.next(i);
            }
            let mut pick: Option<(usize, Corner, u8)> = None;
            // A corner asked for among the last few probes would read what it read then.
            for &i in &order {
                let c = self.corner(i)?;
                let (y, _) = self.corner_probe(&c);
                if self
                    .asked
                    .iter()
                    .any(|p| (p - y).norm() <= 2.0 * self.tol.nudge + self.tol.point)
                {
                    continue;
                }
                let r = rank(&c);
                if pick.as_ref().is_none_or(|p| r < p.2) {
                    pick = Some((i, c, r));
                    if r == 0 {
                        break;
                    }
                }
            }
            let pick = pick.map(|(i, c, _)| (i, c));
            let (i, c) = pick.ok_or_else(|| self.bad("the query set is empty"))?;
            let (x, nrm) = self.corner_probe(&c);
            self.probe_at_zero(x, nrm, i, self.tol.zero, Self::is_sharp(&c))?;
        }
        Ok(())
    }

    /// `NoProgress` once the walk has gone `NO_PROGRESS` probes without confirming a line.
    fn progressing(&self) -> Result<(), ProbingError> {
        let since = self.probes.len() - self.last_confirmed;
        if since >= NO_PROGRESS && self.rule(Rule::NoProgress) {
            return Err(ProbingError::NoProgress {
                probes: self.probes.len(),
                since,
            });
        }
        Ok(())
    }

    fn all_joined(&self) -> bool {
        self.len >= 3 && self.e.iter().all(|e| !e.alive || e.joined.is_some())
    }

    fn any_joined(&self) -> Option<usize> {
        (0..self.e.len()).find(|&i| self.e[i].alive && self.e[i].joined.is_some())
    }

    fn phase2(&mut self) -> Result<Vec<Point>, ProbingError> {
        let mut anchor = self
            .first_run
            .filter(|&i| self.e[i].alive && self.e[i].joined.is_some())
            .or_else(|| self.any_joined())
            .ok_or_else(|| self.bad("the confirmed edge was lost"))?;
        let mut cur = anchor;
        // The last point probed (or known without a probe) and its reading (0 then).
        let mut last: Option<(Point, f64)> = None;
        let mut stalls = 0;
        // Whether the walk has confirmed a line other than the anchor's since it started.
        let mut left_first = false;
        for _ in 0..(4 * self.budget + 16) {
            self.progressing()?;
            if !self.e[anchor].alive || self.e[anchor].joined.is_none() {
                anchor = self
                    .any_joined()
                    .ok_or_else(|| self.bad("the confirmed edges were lost"))?;
                cur = anchor;
                left_first = false;
            }
            if !self.e[cur].alive {
                cur = anchor;
            }
            // Walk over confirmed links.
            let mut walked = 0;
            while self.e[cur].joined.is_some() {
                cur = self.next(cur);
                walked += 1;
                if cur == anchor {
                    return self.vertices();
                }
                if walked > self.len {
                    return Err(self.bad("the ring of confirmed edges does not close"));
                }
            }
            let j = cur;
            if let Some((nu, h)) = self.e[self.prev(j)].joined {
                let first = self.e[anchor].joined.map_or(nu, |(n, _)| n);
                if turn(nu, first).abs() > SAME_NORMAL {
                    left_first = true;
                } else if left_first
                    && self.rule(Rule::ComeRound)
                    && self.come_round(j, anchor, nu, h)?
                {
                    continue;
                }
            }
            let k = self.next(j);
            let c = self.corner(j)?;
            // (point, push, link after, zero threshold, whether the point is a corner of ∂R)
            // How far the probe stands off its line (`probe_off_line`), if it does.
            let mut off = None;
            // Which step of the walk chose the probe, for the debug trace.
            let mut step = "corner";
            let (x, nrm, after, zero, at_corner) = match c {
                Corner::Meet {
                    on_k: Piece::Arc(_),
                    ..
                } if let Some((y, hi, lo)) = self.two_edges_vertex(k) => {
                    self.contact_with_lines(k, y, [hi, lo]);
                    if self.debug {
                        eprintln!("vertex of two edges at ({:.12}, {:.12})", y.x, y.y);
                    }
                    self.settle(k)?;
                    continue;
                }
                Corner::Meet {
                    x,
                    on_i,
                    on_k: Piece::Arc(_),
                    ni,
                    ..
                } if matches!(on_i, Piece::In | Piece::Out)
                    && self.e[j].is_point()
                    && self.virtual_vertex_at(k, x, ni) =>
                {
                    // A line and two p-disks, or two lines and a p-disk, through x: a vertex
                    // (§II.F), placed without a probe. With two p-disks it is placed where
                    // their circles cross (if they cross at a fair angle): two readings fix it
                    // there, while the line may have been run out far past the members that
                    // determined it.
                    let k2 = self.next(k);
                    let x = if self.e[k2].r > 0.0 {
                        circle_circle(self.e[k].c, self.e[k].r, self.e[k2].c, self.e[k2].r)
                            .into_iter()
                            .min_by(|a, b| (a - x).norm().total_cmp(&(b - x).norm()))
                            .filter(|y| {
                                let (a, b) = (
                                    (y - self.e[k].c).normalize(),
                                    (y - self.e[k2].c).normalize(),
                                );
                                cross(&a, &b).abs() >= CROSSING_MIN_SIN
                            })
                            .unwrap_or(x)
                    } else {
                        x
                    };
                    let mut en = Entry::disk(x, 0.0);
                    en.vertex = true;
                    let (_, ni) = match c {
                        Corner::Meet { ni, .. } => ((), ni),
                        _ => unreachable!(),
                    };
                    let v = self.link_after(j, en);
                    self.add_normal(v, ni);
                    if self.debug {
                        eprintln!("virtual vertex at ({:.12}, {:.12})", x.x, x.y);
                    }
                    self.settle(v)?;
                    continue;
                }
                Corner::Meet { on_k, x, .. }
                    if !self.e[k].is_point()
                        && ((!self.e[j].vertex && matches!(on_k, Piece::Arc(_)))
                            || (x - self.e[j].c).norm() <= self.tol.point) =>
                {
                    // Case c: the other end of ζ(k) ∩ ∂R. Also where the corner is the point j
                    // itself, already known to read 0: the line through it is not yet
                    // determined and probing it again would tell nothing.
                    let ck = self.corner(k)?;
                    if let Some((y, nu)) = self.closed_after_line(j, &c, &ck) {
                        // ζ(k) ∩ ∂R is one point: C(k) touches P there, on j's line, and
                        // probing it would only read 0.
                        self.contact_with_lines(k, y, [nu]);
                        // Known to rounding, as a zero reading there would know it.
                        self.e[k].zero = 1;
                        // As a probe there would have been: the walk's next point is judged
                        // a stall against this one.
                        last = Some((y, 0.0));
                        if self.debug {
                            eprintln!("ζ(#{k}) closed after a line at ({:.12}, {:.12})", y.x, y.y);
                        }
                        self.settle(k)?;
                        continue;
                    }
                    let chk = self.chain(k)?;
                    let (x, n, q) = match ck {
                        Corner::Meet {
                            x,
                            on_i: Piece::Arc(phi),
                            nk,
                            ..
                        } => (x, self.trig.u(phi) + self.trig.u(nk), true),
                        _ => (chk.b, self.trig.u(chk.nout), false),
                    };
                    step = "case c";
                    // Where that end was probed before, its disk is in the ring, yet the end
                    // did not move (it comes from k's tangent with j alone) and k's corner
                    // stayed a gap (trials 1456, 3849 and 5883). Probing it again would read the
                    // same, round after round (`Repeating`). Probe ∂S(k) halfway between j
                    // and k instead, as where the corner is a known point, standing off the
                    // line.
                    if self.rule(Rule::CaseCHalfway)
                        && self.read_before.contains_key(&bits(self.nudged(x, n).0))
                    {
                        let (y, u, stand) = self.halfway_probe(j, k)?;
                        off = Some(stand);
                        step = "case c known, halfway";
                        (y, u, j, self.tol.zero, false)
                    } else {
                        (x, n, k, self.tol.zero, q)
                    }
                }
                Corner::Meet {
                    x,
                    on_i: Piece::Out,
                    on_k: Piece::In,
                    ni,
                    nk,
                    ..
                } if let Some(v) = self.two_lines_vertex(j, k, x, ni, nk) => {
                    // The two normals turn by more than SAME_NORMAL: add_normal makes v a vertex.
                    self.e[v].c = x;
                    self.add_normal(v, ni);
                    self.add_normal(v, nk);
                    if self.debug {
                        eprintln!("vertex of two lines at ({:.12}, {:.12}), #{v}", x.x, x.y);
                    }
                    self.settle(v)?;
                    continue;
                }
                Corner::Meet {
                    x, on_i, on_k, nk, ..
                } if (x - self.e[j].c).norm() <= self.tol.point
                    || (self.e[k].is_point() && (x - self.e[k].c).norm() <= self.tol.point)
                    || (matches!((on_i, on_k), (Piece::Out, Piece::In))
                        && self.rule(Rule::CrowdsVertex)
                        && self.crowds_vertex(j, k, x, nk)?) =>
                {
                    // The corner is a known point: probing it tells nothing (or it lies so
                    // close to the vertex j that a disk there could confirm no line from j,
                    // `crowds_vertex`). Probe ∂S(k) halfway between j and k instead, on k's
                    // arriving line: a disk there touches ∂P between the two, away from both.
                    // A point k with no supporting
                    // line arrives on the chord from j, which may cross P: then take j's leaving
                    // line, a supporting line, if j has one. The probe stands off the line
                    // (`probe_off_line`): the line may be a tangent known only roughly.
                    if let Some((y, u, off)) = self
                        .past_k_probe(j, k)?
                        .filter(|p| !last.is_some_and(|(l, _)| (l - p.0).norm() <= self.tol.point))
                    {
                        if self.debug {
                            eprintln!("probe past k at ({:.12}, {:.12})", y.x, y.y);
                        }
                        self.probe_off_line(y, u, off, k)?;
                        last = Some((y, self.last_read));
                        continue;
                    }
                    let (x, u, stand) = self.halfway_probe(j, k)?;
                    off = Some(stand);
                    step = "halfway";
                    (x, u, j, self.tol.zero, false)
                }
                Corner::Meet {
                    on_i: Piece::In | Piece::Out,
                    ni,
                    ..
                } if self.joined_along(self.prev(j), ni) => {
                    // Case b: the end of the confirmed line in the closure of the feasible
                    // region. A reading within a few nudges there is the vertex ending the
                    // edge (the corner is on ∂P and the edge cannot run past it).
                    let (x, n) = self.corner_probe(&c);
                    step = "case b";
                    (x, n, j, LINE_END_ZERO * self.tol.zero, Self::is_sharp(&c))
                }
                _ => {
                    let (x, n) = self.corner_probe(&c);
                    (x, n, j, self.tol.zero, Self::is_sharp(&c))
                }
            };
            let (mut x, mut nrm, mut after, mut zero, mut at_corner) =
                (x, nrm, after, zero, at_corner);
            // A point outside the last probe's disk reads something new, however near.
            let stall = last.is_some_and(|(l, last_reading)| {
                let d = (l - x).norm();
                d <= self.tol.point
                    && (d <= last_reading + self.tol.zero || !self.rule(Rule::StallOutsideDisk))
            });
            if stall {
                // The same point again would read the same: take the next corner along ∂R
                // that is somewhere else (still a point of Q).
                stalls += 1;
                if stalls > 2 {
                    return Err(self.bad(format!("stalled at ({:.9}, {:.9})", x.x, x.y)));
                }
                let mut i = k;
                let mut found = false;
                for _ in 0..self.len {
                    if self.e[i].joined.is_none() {
                        if let Ok(c) = self.corner(i) {
                            let (y, n) = self.corner_probe(&c);
                            if (y - x).norm() > self.tol.point {
                                off = None;
                                (x, nrm, after, zero, at_corner) =
                                    (y, n, i, self.tol.zero, Self::is_sharp(&c));
                                step = "stall, elsewhere";
                                found = true;
                                break;
                            }
                        }
                    }
                    i = self.next(i);
                }
                if self.debug {
                    eprintln!(
                        "stall at j=#{j}: {}",
                        if found {
                            "probing elsewhere"
                        } else {
                            "nowhere else"
                        }
                    );
                }
            } else {
                stalls = 0;
            }
            if self.debug {
                eprintln!("walk: {step} at j=#{j}, k=#{k}");
            }
            match off {
                Some(off) => self.probe_off_line(x, nrm, off, after)?,
                None => self.probe_at_zero(x, nrm, after, zero, at_corner)?,
            };
            last = Some((x, self.last_read));
        }
        Err(ProbingError::BudgetExceeded {
            budget: self.budget,
        })
    }

    /// The walk's front j ends a confirmed run along the line (ν, h) that the anchor's run
    /// follows too, after the walk has confirmed other lines: it has come round to the first
    /// edge (a convex polygon has one edge of each normal). The entries between j and the
    /// point of the anchor's run at or past j are out of date (probes of Phase 1, disks linked
    /// out of order, or a confirmed copy of edges already walked where the ring wound round
    /// twice) and go; j then merges with that point or is joined to it along the line.
    /// Returns whether it closed.
    fn come_round(
        &mut self,
        j: usize,
        anchor: usize,
        nu: f64,
        h: f64,
    ) -> Result<bool, ProbingError> {
        let Some((_, ha)) = self.e[anchor].joined else {
            return Ok(false);
        };
        if !self.e[j].is_point() || (h - ha).abs() > COME_ROUND_OFFSET * self.tol.zero {
            return Ok(false);
        }
        // The first point of the anchor's run at or past j along the line.
        let w = self.trig.w(nu);
        let tj = self.e[j].c.coords.dot(&w);
        let mut a = anchor;
        let target = loop {
            let en = &self.e[a];
            if (en.c - self.e[j].c).norm() <= self.tol.point {
                break Some((a, true));
            }
            if en.c.coords.dot(&w) > tj + self.tol.point {
                break Some((a, false));
            }
            if !self.joined_along(a, nu) {
                break None;
            }
            a = self.next(a);
            if a == j {
                break None;
            }
        };
        let Some((a, same)) = target else {
            return Ok(false);
        };
        // Whatever lies between is on the same edge by the ring's order, or a copy of edges
        // already walked (a ring that wound round twice).
        let mut i = self.next(j);
        while i != a {
            let n = self.next(i);
            self.unlink(i);
            i = n;
        }
        if self.debug {
            eprintln!("come round: #{j} onto #{a}");
        }
        if !same {
            self.join(j, a, nu, h);
        }
        self.epoch += 1;
        self.settle(j)?;
        Ok(true)
    }

    /// Whether x, on the arc of disk k where the line of normal `ni` enters it, is also on the
    /// circle of next(k) or on the arriving line of a point next(k), to within `zero` (as in
    /// [`Run::pinch`]): `point` is far wider than the disks probed next to a vertex, whose
    /// radii come down to the `point` scale there, and took a small disk that touches the edge
    /// beside the vertex for one through it. The arriving line must be another line than
    /// `ni`'s: one line twice is no vertex (trial 9330, short edges: two zero readings 5.6e-7
    /// apart on a 1e-4 edge, linked out of order about a far disk, put a vertex 0.8 out along
    /// the edge's line, where that disk crossed it).
    fn virtual_vertex_at(&self, k: usize, x: Point, ni: f64) -> bool {
        let k2 = self.next(k);
        let en = &self.e[k2];
        if en.r > 0.0 {
            ((x - en.c).norm() - en.r).abs() <= self.tol.zero
        } else if let Some((lo, _)) = en.lines {
            (self.trig.u(lo).dot(&(x - en.c))).abs() <= self.tol.zero
                && (x - en.c).norm() > self.tol.point
                && (turn(ni, lo).abs() > SAME_NORMAL || !self.rule(Rule::OneLineTwice))
        } else {
            false
        }
    }

    /// Where the walk's corner c, j's line entering C(k), is also where chain(k) leaves C(k)
    /// (corner `ck`), both crossing the circle: ζ(k) ∩ ∂R is that point alone, so C(k) touches
    /// P there (§II.F: the feasible arc of a cp-disk holds its contact; rule 4 with the line
    /// chain(k) leaves on as the second line). Returns the point and j's line's normal. Case c
    /// would probe the arc's other end, this same point, and read 0 there, learning nothing
    /// more: with a disk of Phase 1 through the vertex ending a confirmed edge, that zero
    /// reading is the probe Table I (case 1, ω(v) = 1) does not count. Only j's line and C(k)'s
    /// tangent are supporting lines there: the line chain(k) leaves on is a common tangent of
    /// two disks, which need not touch one edge, so it does not join the point's cone.
    fn closed_after_line(&self, j: usize, c: &Corner, ck: &Corner) -> Option<(Point, f64)> {
        if !self.e[j].is_point() || self.e[j].lines.is_none() {
            return None;
        }
        let (
            Corner::Meet {
                x: x0,
                on_i: Piece::In | Piece::Out,
                on_k: Piece::Arc(a0),
                ni,
                ..
            },
            Corner::Meet {
                x: x1,
                on_i: Piece::Arc(a1),
                nk,
                ..
            },
        ) = (*c, *ck)
        else {
            return None;
        };
        closed_arc(x0, ni, a0, x1, a1, nk, self.tol.zero).map(|x| (x, ni))
    }

    /// Whether the corner x, where vertex j's leaving line enters disk k's shadow by k's
    /// arriving line, lies too close to j for a disk probed there to help confirm the next
    /// edge. Such a disk touches ∂P about as far from j along the line as x is, and as the
    /// middle member of a run from j to k's tangent point it would have to be
    /// `member_gap` from j: closer, it confirms nothing, and the walk probes again beside it
    /// (trial 43 of the 10 000, a near-flat pentagon: three probes within 3e-5 of v0 where the
    /// leaving line, a Phase 1 disk's tangent, met the line from a point past the near-flat v1
    /// to the next disk 1.9e-5 outside P). The walk then probes halfway to k instead, as where
    /// the corner is a known point. Not where x is within 10 `zero` of j (along the line), as
    /// a probe at x would read j itself, nor where k's tangent point is within four gaps.
    fn crowds_vertex(&self, j: usize, k: usize, x: Point, nk: f64) -> Result<bool, ProbingError> {
        let (ej, ek) = (&self.e[j], &self.e[k]);
        if !(ej.is_point() && ej.vertex && !ek.is_point()) {
            return Ok(false);
        }
        let along = self.trig.w(nk).dot(&(x - ej.c)).abs();
        if along <= CROWD_ZERO * self.tol.zero {
            return Ok(false);
        }
        let span = (self.chain(k)?.a - ej.c).norm();
        let gap = self.member_gap(span);
        let crowds = along < gap && span > 4.0 * gap;
        if crowds && self.debug {
            eprintln!("corner {along:e} from vertex #{j}, within the gap {gap:e}: halfway to #{k}");
        }
        Ok(crowds)
    }

    /// The walk's probe of ∂S(k) halfway between j and k: the point on k's arriving line half
    /// as far from its start as j is (for a point k with no supporting line, whose arriving
    /// line is the chord from j and may cross P, on j's leaving line instead, if j has one),
    /// the line's outward unit normal, and how far to stand off it (`probe_off_line`).
    fn halfway_probe(&self, j: usize, k: usize) -> Result<(Point, Vector, f64), ProbingError> {
        let half = 0.5 * (self.e[k].c - self.e[j].c).norm();
        let (x, n) = match (
            self.e[k].is_point() && self.e[k].lines.is_none(),
            self.e[j].lines,
        ) {
            (true, Some((_, hi))) => (self.e[j].c + half * self.trig.w(hi), hi),
            _ => {
                let ch = self.chain(k)?;
                ch.at(-0.5 * (ch.a - self.e[j].c).norm())
            }
        };
        Ok((x, self.trig.u(n), (OFF_LINE * half).max(self.tol.nudge)))
    }

    /// The known-point case's probe where j is a vertex and k a measured point just past it
    /// on the next edge: instead of halfway between them, a point past k on the chord from j
    /// through k, `PAST_K` of the way to k's own corner, standing off the chord by 4·zero
    /// times that distance over |jk| (the chord's direction is known to zero / |jk|). Beyond
    /// k the chord cannot enter P (j and k are points of ∂P and P is convex), and a reading
    /// of the stand-off puts a third point of ∂P on the chord over a long lever, where the
    /// halfway probe's point would be as close to j as k is. Only where the chord fixes its
    /// direction to 1e-5 rad (|jk| ≥ 1e5·zero), the point is at least 1e-3 R past k and four
    /// times |jk|, and it is not the point probed last. Returns the point on the chord, the
    /// outward unit normal and the stand-off.
    fn past_k_probe(
        &self,
        j: usize,
        k: usize,
    ) -> Result<Option<(Point, Vector, f64)>, ProbingError> {
        let (ej, ek) = (&self.e[j], &self.e[k]);
        if !(ej.is_point() && ej.vertex && ek.is_point() && ek.zero > 0) {
            return Ok(None);
        }
        let Some((lo, _)) = ek.lines else {
            return Ok(None);
        };
        let d = ek.c - ej.c;
        let l = d.norm();
        // The cheap test first: k's corner is computed only for a chord long enough.
        if l < 1e5 * self.tol.zero {
            return Ok(None);
        }
        let dir = d / l;
        let Corner::Meet { x: y0, .. } = self.corner(k)? else {
            return Ok(None);
        };
        let far = PAST_K * (y0 - ek.c).norm();
        if far <= 4.0 * l || far < 1e-3 * self.disk.radius {
            return Ok(None);
        }
        let mut u = Vector::new(dir.y, -dir.x);
        if u.dot(&self.trig.u(lo)) < 0.0 {
            u = -u;
        }
        let off = (4.0 * self.tol.zero * far / l).max(self.tol.nudge);
        Ok(Some((ek.c + far * dir, u, off)))
    }

    /// Where the corner x of points j and k = next(j), j's leaving line ν_i meeting k's arriving
    /// line ν_k, is a vertex of P: both lines are confirmed edges (joined before j and after
    /// k), they turn there, and x is within `point` of j or of k, so an edge between the two
    /// would have to fit between x and that known point. Returns the nearer of j and k, which
    /// becomes the vertex at x. The known-point case would probe halfway along a line instead,
    /// read a disk tangent to the other line, take its contact for the next j, and creep
    /// towards x by halves (trial 1492 of the 10 000: 23 probes, each half as far from x).
    fn two_lines_vertex(&self, j: usize, k: usize, x: Point, ni: f64, nk: f64) -> Option<usize> {
        let (ej, ek) = (&self.e[j], &self.e[k]);
        if !(ej.is_point()
            && ek.is_point()
            && turn(ni, nk).abs() > SAME_NORMAL
            && self.joined_along(self.prev(j), ni)
            && self.joined_along(k, nk))
        {
            return None;
        }
        let (dj, dk) = ((x - ej.c).norm(), (x - ek.c).norm());
        let v = if dj <= dk { j } else { k };
        (dj.min(dk) <= self.tol.point).then_some(v)
    }

    /// Two confirmed edges and a p-disk k between them whose centre lies in the normal cone
    /// of the edges' crossing y: the disk meets the wedge of the two half-planes, which holds
    /// P, at y alone (for q in the wedge, (q − y)·(c − y) ≤ 0, so |q − c| ≥ r), and it touches
    /// P, so y is a point of P on both edges, the vertex between them (§II.F, rule 4).
    /// Returns y and the two edges' normals. The corner of j = prev(k) on C(k), which
    /// [`Self::virtual_vertex_at`] tests, is found only to j's line's offset over the sine of
    /// the line's angle with the circle, and a line confirmed over a short stretch may be run
    /// out far: in trial 3829 of the 10 000 a line fixed over 1.5e-6 was run out 0.2 and was
    /// 7.8e-11 off at the vertex, where it crossed C(k) at 0.0054 rad, while the two lines
    /// cross there at 0.2 rad. So the lines' own crossing is tested, to the tolerance of one
    /// point.
    fn two_edges_vertex(&self, k: usize) -> Option<(Point, f64, f64)> {
        let (j, k2) = (self.prev(k), self.next(k));
        let (en, ej) = (&self.e[k2], &self.e[j]);
        if !en.is_point() || !ej.is_point() || self.e[k].is_point() {
            return None;
        }
        let ((lo, _), (_, hi)) = (en.lines?, ej.lines?);
        if !self.joined_along(self.prev(j), hi) || !self.joined_along(k2, lo) {
            return None;
        }
        let (un, d) = (self.trig.u(lo), self.trig.w(hi));
        let den = un.dot(&d);
        if den.abs() < CROSSING_MIN_SIN {
            return None;
        }
        let y = ej.c + d * (un.dot(&(en.c - ej.c)) / den);
        let (ck, rk) = (self.e[k].c, self.e[k].r);
        let phi = ang(ck - y);
        let in_cone = turn(hi, phi) > 0.0 && turn(hi, phi) < turn(hi, lo);
        let on_k = ((y - ck).norm() - rk).abs() <= self.tol.point;
        let apart = (y - en.c).norm() > self.tol.point && (y - ej.c).norm() > self.tol.point;
        (in_cone && on_k && apart).then_some((y, hi, lo))
    }

    /// The confirmed vertices, counterclockwise, once every link of X lies on a confirmed line.
    ///
    /// Each edge's line is refitted: the common tangent of the p-disks behind its first and last
    /// members that are not vertices, where those fit the chord of its two vertices, else that
    /// chord; consecutive edges whose refitted lines turn
    /// by less than `MERGE_TURN` are one edge (the same edge confirmed twice, its fits differing
    /// by rounding) if the merged edge's line passes within `MERGE_FIT` zero tolerances of every
    /// point between; a vertex is the intersection of the lines of its two edges.
    fn vertices(&self) -> Result<Vec<Point>, ProbingError> {
        let start = self
            .any_joined()
            .ok_or_else(|| self.bad("no confirmed edge"))?;
        // The ring in order, from a place where the stored lines turn.
        let mut ring = Vec::with_capacity(self.len);
        let mut i = start;
        for _ in 0..self.len {
            if self.e[i].joined.is_none() {
                return Err(self.bad("an edge is not confirmed"));
            }
            ring.push(i);
            i = self.next(i);
        }
        let m = ring.len();
        let line_of = |k: usize| self.e[ring[k]].joined.expect("joined");
        let mut breaks: Vec<usize> = (0..m)
            .filter(|&k| {
                let (n1, _) = line_of((k + m - 1) % m);
                let (n2, _) = line_of(k);
                turn(n1, n2).abs() > SAME_NORMAL
            })
            .collect();
        // The line of the run from break a to break b (ring positions), from the chord of its
        // two vertices (the stored fit if they are too close to fix its direction).
        // (ν, h, u(ν)).
        let fit = |a: usize, b: usize| -> (f64, f64, Vector) {
            let (p, q) = (self.e[ring[a]].c, self.e[ring[b]].c);
            if (q - p).norm() < CHORD_MIN * self.disk.radius {
                let (nu, h) = line_of((b + m - 1) % m);
                return (nu, h, self.trig.u(nu));
            }
            let nu = ang(q - p) - PI / 2.0;
            let un = self.trig.u(nu);
            let h = un.dot(&p.coords);
            // Better than the chord of the two vertices, whose places are known to the nudge:
            // the common tangent of the p-disks behind the first and last members between
            // them (`Entry::src`) whose disks are tangent to the chord to within what the
            // points' own places are known to, and are not vertices (a disk behind a vertex
            // may touch the next edge; a zero reading at a vertex is its distance to the
            // vertex, not to the line).
            let exact = |k: usize| -> Option<(Point, f64)> {
                let en = &self.e[ring[k % m]];
                match en.src {
                    Some((c, r))
                        if !en.vertex
                            && (un.dot(&c.coords) - r - h).abs() <= SRC_FIT * self.tol.zero =>
                    {
                        Some((c, r))
                    }
                    _ => None,
                }
            };
            let len = (b + m - a) % m;
            let first = (1..len).find_map(|o| exact(a + o).map(|d| (o, d)));
            let last = (1..len).rev().find_map(|o| exact(a + o).map(|d| (o, d)));
            if let (Some((o1, (pa, ra))), Some((o2, (pb, rb)))) = (first, last) {
                let d = pb - pa;
                let l = d.norm();
                if o2 > o1 && l >= CHORD_MIN * self.disk.radius && ((rb - ra) / l).abs() < 1.0 {
                    let nt = tangent_normal(d, rb - ra);
                    if turn(nt, nu).abs() <= REFIT {
                        let ut = self.trig.u(nt);
                        return (nt, ut.dot(&pa.coords) - ra, ut);
                    }
                }
            }
            (nu, h, un)
        };
        // Breaks whose merge was refused.
        let mut kept: Vec<usize> = Vec::new();
        let fits = |breaks: &[usize]| -> Vec<(f64, f64, Vector)> {
            let nb = breaks.len();
            (0..nb)
                .map(|t| fit(breaks[t], breaks[(t + 1) % nb]))
                .collect()
        };
        let mut lines = fits(&breaks);
        loop {
            let nb = breaks.len();
            if nb < 3 {
                return Err(self.bad(format!("only {nb} vertices were confirmed")));
            }
            // Drop the break of the flattest turn below MERGE_TURN, then refit, unless the
            // line of the merged edge misses a point between (a vertex turning that little).
            let flat = (0..nb)
                .map(|t| (t, turn(lines[(t + nb - 1) % nb].0, lines[t].0).abs()))
                .filter(|&(t, a)| a < MERGE_TURN && !kept.contains(&breaks[t]))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((t, _)) = flat {
                let (a, b) = (breaks[(t + nb - 1) % nb], breaks[(t + 1) % nb]);
                let (_, h, un) = fit(a, b);
                let len = (b + m - a) % m;
                let misses = self.rule(Rule::MergeFit)
                    && (1..len).any(|o| {
                        let c = self.e[ring[(a + o) % m]].c;
                        (un.dot(&c.coords) - h).abs() > MERGE_FIT * self.tol.zero
                    });
                if misses {
                    kept.push(breaks[t]);
                } else {
                    breaks.remove(t);
                    lines = fits(&breaks);
                }
                continue;
            }
            let mut vs = Vec::with_capacity(nb);
            for t in 0..nb {
                let (n1, h1, a) = lines[(t + nb - 1) % nb];
                let (n2, h2, b) = lines[t];
                if turn(n1, n2) < 0.0 {
                    return Err(self.bad("the confirmed edges turn the wrong way"));
                }
                let det = a.x * b.y - a.y * b.x;
                let c = self.e[ring[breaks[t]]].c;
                let mut v = c;
                if det.abs() > 1e-12 {
                    let x = Point::new((h1 * b.y - a.y * h2) / det, (a.x * h2 - h1 * b.x) / det);
                    if (x - c).norm() <= 1e-6 * self.disk.radius {
                        v = x;
                    }
                }
                vs.push(v);
            }
            *self.answer.borrow_mut() = (ring, breaks);
            return Ok(vs);
        }
    }

    /// A posteriori check: the reconstructed polygon must be convex and explain every reading
    /// (to `inconsistent`); otherwise the run reports [`ProbingError::Inconsistent`] instead of
    /// a wrong polygon. O(n) per probe.
    fn check_against_readings(&self, vs: &[Point]) -> Result<(), ProbingError> {
        self.explains_readings(
            vs,
            self.tol.inconsistent,
            "the confirmed vertices do not form a convex polygon",
            "the reconstructed polygon",
        )
    }

    /// Whether `vs` is convex and explains every reading to within `tol`; else
    /// [`ProbingError::Inconsistent`], saying `not_convex` or naming the polygon as `subject`.
    fn explains_readings(
        &self,
        vs: &[Point],
        tol: f64,
        not_convex: &str,
        subject: &str,
    ) -> Result<(), ProbingError> {
        let poly = ConvexPolygon::new(vs.to_vec()).map_err(|e| ProbingError::Inconsistent {
            probes: self.probes.len(),
            what: format!("{not_convex} ({e})"),
        })?;
        for pr in &self.probes {
            // Signed distance, so that a probe rounding onto the wrong side of ∂P compares well.
            let b = poly.boundary_distance(&pr.point);
            let d = if poly.containment(&pr.point) == Containment::Inside {
                -b
            } else {
                b
            };
            if (d - pr.reading).abs() > tol {
                return Err(ProbingError::Inconsistent {
                    probes: self.probes.len(),
                    what: format!(
                        "{subject} is at {d} from probe {} but it read {}",
                        pr.index, pr.reading
                    ),
                });
            }
        }
        Ok(())
    }

    /// Prints the entries of the ring within 5 % of R of `near`, each with its corner
    /// (`PROBE_DEBUG` with `PROBE_DUMP_FROM`; every entry with `PROBE_DUMP_ALL`).
    fn dump(&self, near: Point) {
        let Some(start) = self.e.iter().position(|e| e.alive) else {
            return;
        };
        let all = std::env::var_os("PROBE_DUMP_ALL").is_some();
        let mut i = start;
        for _ in 0..self.len {
            let en = &self.e[i];
            if !all && (en.c - near).norm() > en.r + 0.05 * self.disk.radius {
                i = self.next(i);
                continue;
            }
            let corner = if en.joined.is_none() {
                match self.corner(i) {
                    Ok(c) => format!("{c:?}"),
                    Err(e) => format!("{e}"),
                }
            } else {
                String::new()
            };
            eprintln!(
                "   ring #{i} c=({:.12},{:.12}) r={:e} lines={:?} v={} tn={} joined={} {corner}",
                en.c.x,
                en.c.y,
                en.r,
                en.lines,
                en.vertex,
                en.tn.len(),
                en.joined.is_some()
            );
            i = self.next(i);
        }
    }

    fn figure(&self) -> FigureState {
        let mut f = FigureState {
            disk: Some(self.disk),
            after_probes: self.probes.len(),
            ..Default::default()
        };
        let Some(start) = self.e.iter().position(|e| e.alive) else {
            return f;
        };
        let mut i = start;
        // Whether the last polyline of `region` is a run of confirmed edges ending at entry i.
        let mut on_edges = false;
        for _ in 0..self.len {
            let en = &self.e[i];
            match en.lines {
                Some((lo, hi)) if en.is_point() => {
                    f.condensed.push((en.c, self.trig.w(lo)));
                    if turn(lo, hi) > SAME_NORMAL {
                        f.condensed.push((en.c, self.trig.w(hi)));
                    }
                }
                _ if en.r > 0.0 => f.open_disks.push(Disk {
                    center: en.c,
                    radius: en.r,
                }),
                _ => {}
            }
            if en.joined.is_none() && self.len >= 2 {
                if let Ok(c) = self.corner(i) {
                    let (x, _) = self.corner_probe(&c);
                    f.query.push((x, Self::is_q_star(&c)));
                }
            }
            if self.len >= 2 {
                if let Some(piece) = self.region_piece(i) {
                    f.region.push(piece);
                    on_edges = false;
                }
                // A confirmed edge: ∂R runs along it between the two points. Consecutive
                // edges make one polyline.
                if en.joined.is_some() {
                    let to = self.e[self.next(i)].c;
                    match f.region.last_mut() {
                        Some(line) if on_edges => line.push(to),
                        _ => f.region.push(vec![en.c, to]),
                    }
                    on_edges = true;
                } else {
                    on_edges = false;
                }
            }
            i = self.next(i);
        }
        f
    }

    /// Entry k's piece of ∂R: chain(k) from where chain(prev k) enters S(k) to where chain(k)
    /// enters S(next k) or leaves D, sampled along its arc. A link on a confirmed edge ends the
    /// piece at the entry itself (`figure` draws confirmed edges as polylines of their points).
    fn region_piece(&self, k: usize) -> Option<Vec<Point>> {
        if self.e[k].is_point()
            && self.e[k].joined.is_some()
            && self.e[self.prev(k)].joined.is_some()
        {
            // A point between two confirmed edges (every entry, at the end): its chain has no
            // arc, and the edges on either side are drawn by `figure`.
            return None;
        }
        let ch = self.chain(k).ok()?;
        let s0 = if self.e[self.prev(k)].joined.is_some() {
            0.0
        } else {
            self.corner(self.prev(k)).ok()?.sk()
        };
        let s1 = if self.e[k].joined.is_some() {
            ch.arclen
        } else {
            let end = match self.corner(k).ok()? {
                Corner::Meet { x, .. } => x,
                Corner::Gap { exit, .. } => exit,
            };
            self.param_on(&ch, end)
        };
        if !(s1 > s0 && (s1 - s0).is_finite()) {
            return None;
        }
        let n = if ch.arclen > 0.0 { 32 } else { 0 };
        let mut ss: Vec<f64> = (0..=n)
            .map(|j| ch.arclen * j as f64 / n.max(1) as f64)
            .filter(|&s| s > s0 && s < s1)
            .collect();
        ss.push(s0);
        ss.push(s1);
        ss.sort_by(f64::total_cmp);
        Some(ss.into_iter().map(|s| ch.at(s).0).collect())
    }

    /// Arc length of a point of chain `ch` (for ordering the samples of a piece).
    fn param_on(&self, ch: &Chain, x: Point) -> f64 {
        let on_in = (x - ch.a).dot(&ch.din);
        if on_in <= 0.0 && (ch.a + on_in * ch.din - x).norm() <= 1e-9 * self.disk.radius {
            return on_in;
        }
        if let Some(s) = ch.arc_param(x) {
            return s;
        }
        ch.arclen + (x - ch.b).dot(&ch.dout).max(0.0)
    }
}
