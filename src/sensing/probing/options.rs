//! Options and numerical tolerances of the probing algorithms.

/// The numerical tolerances that replace the paper's exact tests (Adler et al. assume exact
/// positions and readings, §II). Each is a length **relative to the known disk's radius R**
/// (multiply by R to get world units).
///
/// Decisions (see `reconstruct.rs` for where each is used):
/// - `point`: two known points of P closer than this are one point; a corner of ∂R this close
///   to a known point is that point (probing it again would tell nothing).
/// - `tangent`: a disk within this of tangency to a line touches it; a known point within this
///   of a line lies on it. It also sets how far apart the members of a confirmed line must be:
///   a vertex hidden between members at distances a and b from a middle one, on a run of
///   length L, can tilt the line unseen by up to `tangent`·L/min(a, b), which is kept below
///   1e-7 × R.
/// - `contain`: the condense test C_a ⊂ C_b is `|x_a − x_b| + r_a ≤ r_b + contain`. Kept tiny:
///   a false positive would assert a wrong contact point.
/// - `zero`: a reading ≤ this is 0 (the probe point is on ∂P: a vertex, rule 2 of §II.F), and
///   a known point within this of a circle is that disk's contact. It is just above `nudge`:
///   a probe at a point of ∂P reads about `nudge`, while a point off ∂P by δ that reads
///   within `zero` would fix a tangent only to √(2δ/r). At the end of a confirmed line
///   (Phase 2 case b) three times `zero` counts as 0.
/// - `nudge`: every probe point is pushed this far into the infeasible region R, so a point
///   computed on ∂P does not round into P's interior (which would read −1).
/// - `inconsistent`: the returned polygon must explain every reading to within this.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Same point.
    pub point: f64,
    /// Tangency of a disk to a line, a point on a line.
    pub tangent: f64,
    /// Disk containment for the condense operation.
    pub contain: f64,
    /// Zero reading; known point on a circle.
    pub zero: f64,
    /// Outward push of probe points.
    pub nudge: f64,
    /// A reading the result misses by more than this is a contradiction.
    pub inconsistent: f64,
}

impl Default for Tolerances {
    /// Tolerances for exact readings (rounding only): `point` 1e-9, `tangent` 2e-11, `contain`
    /// 1e-12, `zero` 1.2e-11, `nudge` 1e-11, `inconsistent` 1e-9 (all × R).
    fn default() -> Self {
        Tolerances {
            point: 1e-9,
            tangent: 2e-11,
            contain: 1e-12,
            zero: 1.2e-11,
            nudge: 1e-11,
            inconsistent: 1e-9,
        }
    }
}

impl Tolerances {
    /// Tolerances for readings with a bounded error ±`eps` (world units) inside a known disk of
    /// radius `radius`: every test is widened to a few times ε/R, never below the defaults.
    pub fn for_noise(eps: f64, radius: f64) -> Tolerances {
        let d = Tolerances::default();
        let e = (eps.abs() / radius).max(0.0);
        Tolerances {
            point: d.point.max(8.0 * e),
            tangent: d.tangent.max(4.0 * e),
            contain: d.contain.max(2.0 * e),
            zero: d.zero.max(5.0 * e),
            nudge: d.nudge.max(3.0 * e),
            inconsistent: d.inconsistent.max(100.0 * e),
        }
    }

    pub(crate) fn scaled(&self, r: f64) -> Tolerances {
        Tolerances {
            point: self.point * r,
            tangent: self.tangent * r,
            contain: self.contain * r,
            zero: self.zero * r,
            nudge: self.nudge * r,
            inconsistent: self.inconsistent * r,
        }
    }
}

/// Options of [`super::reconstruct`] and [`super::identify`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeOptions {
    /// Numerical tolerances (relative to the known disk's radius).
    pub tolerances: Tolerances,
    /// Hard cap on probes; the run returns [`super::ProbingError::BudgetExceeded`] beyond it.
    pub max_probes: usize,
    /// Where on ∂D the first probe goes (angle about D's centre, radians).
    pub start_angle: f64,
    /// Check the result against every reading before returning it (O(n) per probe); a
    /// mismatch is reported as [`super::ProbingError::Inconsistent`] instead of a wrong polygon.
    pub verify: bool,
    /// How Algorithm 1 chooses its probes.
    pub strategy: Strategy,
    /// Take [`super::Reconstruction::figure`] once this many probes have been taken and the
    /// ring has settled, instead of at the end (`None`), for a picture of the run under way:
    /// at the end ∂R is the polygon itself and Q its vertices.
    pub figure_at: Option<usize>,
    /// Audit Algorithm 1's answer with the probes left under 3.5n + k + 2 (default on): test
    /// the longest stretches of edges that no member saw, and place a vertex
    /// hidden there (docs/probing.md, Decisions). Off, a run stops when the walk answers.
    pub audit: bool,
    /// Refit the answer (default on): fit each edge's line to every reading that touches its
    /// interior, and place the vertices again where the lines cross (docs/probing.md,
    /// Decisions). Takes no probe. Skipped when the tolerances are widened for noise.
    pub refit: bool,
}

/// How [`super::reconstruct`] chooses its probes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Strategy {
    /// The paper's: Phase 1 on the query set until an edge is confirmed, then the Phase 2
    /// walk along the edges (cases a, b, c).
    #[default]
    Paper,
    /// A baseline without the walk: Phase 1's choice (a point of Q*, else Q, the most recently
    /// changed first) until every edge is confirmed. Same updates and confirmations.
    QueryOnly,
}

impl Default for ProbeOptions {
    /// Exact tolerances, a budget of 100 000 probes, the first probe at angle 0, verification
    /// on, the paper's strategy, the figure taken at the end.
    fn default() -> Self {
        ProbeOptions {
            tolerances: Tolerances::default(),
            max_probes: 100_000,
            start_angle: 0.0,
            verify: true,
            strategy: Strategy::Paper,
            figure_at: None,
            audit: true,
            refit: true,
        }
    }
}
