//! Proximity probing (Adler, Panahi, van der Stappen & Goldberg, "Efficient Proximity Probing
//! Algorithms for Metrology"): a probe at a point returns the distance to the nearest object
//! boundary (−1 inside). [`reconstruct`] determines an unknown convex polygon inside a known disk
//! (Algorithm 1, at most 3.5n + k + 2 probes); [`identify`] tells which member of a known set it
//! is (Algorithm 2, at most 2n + 2 probes).
//!
//! Readings come through [`ProbeOracle`], so the same code probes a plain polygon
//! ([`PolygonOracle`]) and the live simulator.

mod audit;
mod disk;
mod error;
mod families;
mod identify;
mod kit;
mod options;
mod oracle;
mod reconstruct;
mod refit;

pub use disk::Disk;
pub use error::ProbingError;
pub use families::{identify_case, Family, IdentifyCase};
pub use identify::{identify, Identification};
pub use options::{ProbeOptions, Strategy, Tolerances};
pub use oracle::{
    NoisyOracle, PolygonOracle, ProbeOracle, ProbeRecord, RecordingOracle, ReplayOracle,
};
pub(crate) use reconstruct::vertex_mismatch;
pub use reconstruct::{
    acute_angles, probe_bound, reconstruct, reconstruct_traced, Failure, FigureState,
    Reconstruction,
};

#[cfg(test)]
mod tests;
