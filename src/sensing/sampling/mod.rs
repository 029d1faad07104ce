//! Sensing by point sampling: region basis, greedy hitting set and robust sample points that tell
//! a finite set of poses apart (Jia & Erdmann 1994, §3).
//!
//! - [`DiscriminatingSet`]: the instance of §3.1.2–3.2 built from an
//!   [`Arrangement`](crate::geometry::arrangement::Arrangement) of the poses;
//! - [`greedy_hitting_set`] (§3.4, bucket structure) and [`greedy_partition`] (the same greedy by
//!   partition refinement, for large instances); [`exact_minimum`] (branch and bound);
//! - [`sample_points`] / [`plan_sampling`]: the pipeline with robust sample points (§3.6), and
//!   [`identify`] to read a pose off point-detector readings;
//! - [`scenes`]: the random polygons and placements of §3.6.1; [`fig8_lower`], [`fig8_upper`]:
//!   the constructions of Fig. 8 that reach Lemma 1's bounds.

mod exact;
mod fig8;
mod greedy_bucket;
mod greedy_partition;
mod instance;
mod plan;
pub mod scenes;

pub use exact::{exact_minimum, ExactResult, EXACT_MAX_SUBSETS};
pub use fig8::{fig8_lower, fig8_upper};
pub use greedy_bucket::{greedy_hitting_set, GreedyOutcome};
pub use greedy_partition::greedy_partition;
pub use instance::{ceil_log2, check_lemma1, DiscriminatingSet};
pub use plan::{
    identify, plan_sampling, sample_points, GreedyMethod, SamplePlan, SamplingError,
    SamplingOptions, SamplingReport, BUCKET_LIMIT,
};

#[cfg(test)]
mod tests;
