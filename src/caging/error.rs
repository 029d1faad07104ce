//! Errors of the caging module.

use thiserror::Error;

/// Why a coverage diameter, a cage or a cage check could not be computed. Each message names the
/// bad quantity.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum CagingError {
    /// The polygon has more vertices than the state graph can hold in memory.
    #[error(
        "the polygon has {n} vertices; the coverage search handles at most {max} \
         (its state graph has 2n² nodes)"
    )]
    TooManyVertices {
        /// Vertices of the polygon.
        n: usize,
        /// The largest supported count.
        max: usize,
    },
    /// The robot radius is zero, negative or not finite.
    #[error("robot radius r = {r} must be a positive finite number")]
    BadRadius {
        /// The radius given.
        r: f64,
    },
    /// The margin is zero, negative or not finite.
    #[error("margin = {margin} must be a positive finite number")]
    BadMargin {
        /// The margin given.
        margin: f64,
    },
    /// A pose or point has a non-finite coordinate.
    #[error("{what} has a non-finite coordinate")]
    NonFinite {
        /// What was given (e.g. "pose", "robot centre 3").
        what: String,
    },
    /// The margin leaves no admissible gap: the gap bound `phi_cov − margin` is not positive.
    #[error(
        "no cage possible: margin {margin} ≥ coverage diameter {phi_cov} leaves no admissible gap"
    )]
    NoCagePossible {
        /// The margin given.
        margin: f64,
        /// The part's coverage diameter.
        phi_cov: f64,
    },
    /// The sampling step of the discretised oracle is not a positive finite number.
    #[error("sampling step {step} must be a positive finite number")]
    BadStep {
        /// The step given.
        step: f64,
    },
    /// The discretised oracle would need more samples than it allows.
    #[error("sampling step {step} needs {samples} boundary samples (at most {max})")]
    TooManySamples {
        /// The step given.
        step: f64,
        /// Samples it would need.
        samples: usize,
        /// The largest supported count.
        max: usize,
    },
    /// No ring of the placement family met the constraints up to the robot-count cap.
    #[error("no cage of at most {max_robots} robots meets the gap bound {gap_bound} (r = {r})")]
    NoPlacement {
        /// The cap on the robot count that was reached.
        max_robots: usize,
        /// The gap bound `phi_cov − margin`.
        gap_bound: f64,
        /// The robot radius.
        r: f64,
    },
}
