//! Experiments of this area (see the module's `experiments()` list).

use super::ExperimentSpec;

/// This area's experiments.
pub fn experiments() -> Vec<ExperimentSpec> {
    vec![]
}
