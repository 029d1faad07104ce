//! `tabletop sense probe` (being built: see the module's issue).

use super::{CliError, Globals, Outcome, PartArgs};
use clap::Args;

/// Arguments.
#[derive(Debug, Args)]
pub struct SenseProbeArgs {
    #[command(flatten)]
    part: PartArgs,
}

pub fn run(_a: &SenseProbeArgs, _g: &Globals) -> Result<Outcome, CliError> {
    Err(CliError::Internal("not built yet".into()))
}
