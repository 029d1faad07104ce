//! Experiments that reproduce the papers' tables and run sweeps: the registry behind
//! `tabletop experiment NAME`. Each area registers its experiments in its own file; sweeps run
//! their trials through [`parallel::trials`], which spreads them over the cores and lets
//! `--shard K/N` and `tabletop merge` split them across machines.

mod caging;
mod caging_transport;
mod feeding;
pub mod feeding_corner;
mod inscription;
pub mod parallel;
mod probing;
mod sampling;

use serde_json::Value;

/// Parameters every experiment receives (from `tabletop experiment` flags).
#[derive(Clone, Debug)]
pub struct ExperimentParams {
    /// `--trials`: number of trials (or tests); `None` means the experiment's documented default.
    pub trials: Option<usize>,
    /// `--seed`: the seed of the portable generator.
    pub seed: u64,
    /// `--site-ratio`: ratio of the outer to the inner site region (inscription experiments).
    pub site_ratio: Option<f64>,
    /// `--part FILE#NAME` or a world file, where an experiment takes parts.
    pub parts_file: Option<std::path::PathBuf>,
    /// `--exact-budget`: node cap of the exact minimum search a scene (sampling experiments);
    /// `None` means the experiment's default, 0 skips the search.
    pub exact_budget: Option<u64>,
}

impl Default for ExperimentParams {
    /// Every parameter at the experiment's default, seed 1 (as `tabletop experiment` has it).
    fn default() -> Self {
        ExperimentParams {
            trials: None,
            seed: 1,
            site_ratio: None,
            parts_file: None,
            exact_budget: None,
        }
    }
}

/// What an experiment produced: rows with the paper's columns, plus notes for people.
#[derive(Clone, Debug, Default)]
pub struct ExperimentResult {
    /// One JSON object a row; keys are the columns, in order.
    pub rows: Vec<Value>,
    /// Remarks printed under the table (and kept in the JSON as `notes`).
    pub notes: Vec<String>,
}

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A parameter or input file is wrong; the message names it.
    #[error("{0}")]
    Input(String),
    /// Something failed that should not.
    #[error("{0}")]
    Internal(String),
    /// Not a failure: a shard's trials ran and were recorded (see [`parallel::run_shard`]); the
    /// rows come from `tabletop merge`. Experiments pass it on with `?`.
    #[error("this shard's trials are recorded; its rows come from `tabletop merge`")]
    Sharded,
}

/// One registered experiment.
#[derive(Clone, Copy)]
pub struct ExperimentSpec {
    /// The name typed after `tabletop experiment`.
    pub name: &'static str,
    /// One line saying what it reproduces.
    pub about: &'static str,
    /// The experiment itself.
    pub run: fn(&ExperimentParams) -> Result<ExperimentResult, ExperimentError>,
}

/// Every experiment, in a fixed order.
pub fn registry() -> Vec<ExperimentSpec> {
    let mut v = Vec::new();
    v.extend(feeding::experiments());
    v.extend(feeding_corner::experiments());
    v.extend(inscription::experiments());
    v.extend(sampling::experiments());
    v.extend(probing::experiments());
    v.extend(caging::experiments());
    v.extend(caging_transport::experiments());
    v
}

/// Finds an experiment by name.
pub fn find(name: &str) -> Option<ExperimentSpec> {
    registry().into_iter().find(|e| e.name == name)
}
