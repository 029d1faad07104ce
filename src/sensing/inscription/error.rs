//! Typed errors of the inscription algorithms.

/// Why an inscription problem could not be posed. Every message names the bad input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InscriptionError {
    /// A number in a cone or half-plane is NaN or infinite.
    #[error("{what} has a non-finite coordinate")]
    NonFinite {
        /// What held it (e.g. "cone 1 apex").
        what: String,
    },
    /// A cone's rays are zero, or its opening angle is not in (0, π) with `left`
    /// counterclockwise of `right`.
    #[error("cone {cone}: {reason}")]
    BadCone {
        /// Index of the cone.
        cone: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// Fewer cones (or half-planes) than the problem needs.
    #[error("need at least {need} {what}, got {got}")]
    TooFew {
        /// What was counted.
        what: &'static str,
        /// How many are needed.
        need: usize,
        /// How many were given.
        got: usize,
    },
    /// Two cones share their vertex (Jia & Erdmann 1994, §2.2.3: the two-cone problem then has a
    /// continuum of solutions or none).
    #[error("cones {a} and {b} have the same apex: their vertices must be distinct")]
    CoincidentApexes {
        /// First cone.
        a: usize,
        /// Second cone.
        b: usize,
    },
    /// A half-plane's normal is zero or non-finite.
    #[error("half-plane {index} has a zero normal")]
    BadHalfPlane {
        /// Index of the half-plane.
        index: usize,
    },
    /// The bounding lines of the half-planes pass through one point, or are all parallel
    /// (Theorem 1 needs non-concurrent, not all parallel lines).
    #[error(
        "the bounding lines of the three half-planes are {0}: the poses are not finite in number"
    )]
    DegenerateLines(&'static str),
    /// A tolerance was negative or not finite.
    #[error("tolerance: {0}")]
    BadTolerance(String),
}
