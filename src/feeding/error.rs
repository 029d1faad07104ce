//! Why a feeding computation cannot run.

use thiserror::Error;

/// A bad argument to a feeding algorithm. The polygon itself is already validated by
/// [`crate::geometry::Polygon`]; these are the other inputs.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FeedingError {
    /// The corner push angle β must lie strictly inside (0, π/2).
    #[error("push angle β = {beta} rad is outside the open interval (0, π/2) of the fence corner")]
    CornerPushAngle {
        /// The rejected angle (radians).
        beta: f64,
    },
    /// An angle is NaN or infinite.
    #[error("{what} is not a finite angle ({value})")]
    NonFiniteAngle {
        /// Which angle.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A fence-feeder parameter is out of range; the message names it.
    #[error("fence feeder: {0}")]
    FeederParameter(String),
    /// No fence sequence of at most `max_fences` fences collapses the orientations to one.
    #[error(
        "no fence sequence of at most {max_fences} fences (angles {alpha_min_deg}°–{alpha_max_deg}° \
         in steps of {step_deg}°) leaves the part in one orientation; {best} orientation classes remain \
         at best"
    )]
    NoFencePlan {
        /// The search depth limit.
        max_fences: usize,
        /// Smallest fence angle searched (degrees).
        alpha_min_deg: f64,
        /// Largest fence angle searched (degrees).
        alpha_max_deg: f64,
        /// Grid step (degrees).
        step_deg: f64,
        /// The fewest orientation classes any searched sequence reached.
        best: usize,
    },
}
