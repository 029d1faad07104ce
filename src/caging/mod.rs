//! Coverage diameters and caging with disc robots (Vongmasa & Sudsang, "Coverage Diameters of
//! Polygons"): the state graph and its minimax search, an independent sampled oracle, cage
//! formation, and the per-step caging and escape checks.

mod bucket_queue;
mod cage;
mod coverage;
mod error;
mod graph;
mod offset_curve;
mod sampled;
mod search_implicit;
mod search_reference;
mod state;
mod status;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_cage;

pub use cage::{form_cage, form_cage_with, verify_cage, Cage, CageDefect, CageOptions};
pub use coverage::{
    coverage_diameter, coverage_diameter_with, Coverage, CoverageStep, MAX_VERTICES,
};
pub use error::CagingError;
pub use graph::{edge_count, node_count, role, Formulation, Role, StateGraph};
pub use offset_curve::OffsetCurve;
pub use sampled::{coverage_diameter_sampled, SampledCoverage, MAX_SAMPLES};
pub use search_reference::{coverage_diameter_reference, MAX_REFERENCE_VERTICES};
pub use state::State;
pub use status::{cage_status, winding_number, CageStatus};
