//! `tabletop stable poses` (being built: see the module's issue).

use super::{CliError, Globals, Outcome, PartArgs};
use clap::Args;

/// Arguments.
#[derive(Debug, Args)]
pub struct StablePosesArgs {
    #[command(flatten)]
    part: PartArgs,
}

pub fn run(_a: &StablePosesArgs, _g: &Globals) -> Result<Outcome, CliError> {
    Err(CliError::Internal("not built yet".into()))
}
