//! Why a probing run could not determine or identify the polygon.

use crate::geometry::Point;

/// Why [`super::reconstruct`] or [`super::identify`] stopped without an answer.
///
/// With exact arithmetic and exact readings none but the input errors (`BadDisk`, `BadOption`,
/// `BadReading`, `NotInsideDisk`, `BadKnownSet`) would occur for a convex polygon strictly
/// inside the known disk. In floating point a few near-degenerate polygons still end in
/// `Inconsistent`, `ProbeInside`, `Repeating`, `NoProgress` or `BudgetExceeded` (docs/probing.md,
/// Status);
/// with noisy readings ([`super::NoisyOracle`]) these are the documented ways the algorithms
/// report that the readings cannot be reconciled.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProbingError {
    /// The known disk is not a finite disk of positive radius.
    #[error("the known disk (centre ({x}, {y}), radius {radius}) must have a finite centre and a positive finite radius")]
    BadDisk {
        /// Centre x.
        x: f64,
        /// Centre y.
        y: f64,
        /// Radius.
        radius: f64,
    },
    /// An option is out of range; the message names it.
    #[error("bad option: {0}")]
    BadOption(String),
    /// A reading is not a finite number ≥ 0 (or exactly −1 for inside).
    #[error("probe {index} at ({}, {}) returned {reading}, which is neither a distance ≥ 0 nor −1", point.x, point.y)]
    BadReading {
        /// The probe's index.
        index: usize,
        /// Where it was placed.
        point: Point,
        /// What it returned.
        reading: f64,
    },
    /// The first probe, on the known disk's boundary, touched or entered the polygon: the polygon
    /// is not strictly inside the known disk.
    #[error("the first probe at ({}, {}) read {reading}: the polygon is not strictly inside the known disk", point.x, point.y)]
    NotInsideDisk {
        /// Where it was placed.
        point: Point,
        /// What it returned.
        reading: f64,
    },
    /// A probe chosen outside the feasible region's interior read −1 (inside the polygon): the
    /// readings so far contradict a convex polygon (noise larger than the tolerances).
    #[error("probe {index} at ({}, {}) landed inside the polygon: earlier readings are inconsistent (noisy?)", point.x, point.y)]
    ProbeInside {
        /// The probe's index.
        index: usize,
        /// Where it was placed.
        point: Point,
    },
    /// The readings contradict each other (an empty feasible arc, a disk order that cannot be).
    #[error("inconsistent readings after {probes} probes: {what}")]
    Inconsistent {
        /// Probes used so far.
        probes: usize,
        /// What contradicted what.
        what: String,
    },
    /// The probe budget ran out before the polygon was determined.
    #[error("no answer within the budget of {budget} probes")]
    BudgetExceeded {
        /// The budget.
        budget: usize,
    },
    /// The walk kept asking for points it had already probed, whose readings it knew, without
    /// a new probe in between: it repeats itself and would never end. Reported after
    /// a fixed number of such rereads in a row, without spending the budget.
    #[error("the walk repeats itself after {probes} probes: it asked {rereads} times in a row for points already probed, the last at ({}, {})", point.x, point.y)]
    Repeating {
        /// Probes used.
        probes: usize,
        /// Rereads in a row when it stopped.
        rereads: usize,
        /// The last point asked for.
        point: Point,
    },
    /// The walk confirmed no edge over more probes than any run that answers needs between
    /// two confirmations: it creeps, probing new points that settle nothing, and would spend
    /// the whole budget. Reported without spending it.
    #[error("the walk confirmed no edge in its last {since} probes (after {probes}): it creeps without closing in")]
    NoProgress {
        /// Probes used.
        probes: usize,
        /// Probes since the last edge was confirmed.
        since: usize,
    },
    /// The known set Γ is empty or holds an unusable polygon; the message names it.
    #[error("known set: {0}")]
    BadKnownSet(String),
    /// The readings match no member of Γ, or the walk could not tell the members apart.
    #[error("not identified after {probes} probes: {what}")]
    NotIdentified {
        /// Probes used.
        probes: usize,
        /// Why.
        what: String,
    },
}
