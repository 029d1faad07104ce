//! `tabletop check` (being built).

use super::{CliError, Globals, Outcome};
use clap::Args;

/// Arguments.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Files.
    files: Vec<std::path::PathBuf>,
}

pub fn run(_a: &CheckArgs, _g: &Globals) -> Result<Outcome, CliError> {
    Err(CliError::Internal("not built yet".into()))
}
