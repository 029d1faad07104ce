//! The command line: clap definitions, one file a command. Each command returns an [`Outcome`]
//! (a JSON document, text for people and an exit code) or a [`CliError`]; `main` prints and exits.

mod args;
mod check;
mod coverage;
mod experiment;
mod inspect;
mod merge;
mod render;
mod run;
mod sense_cones;
mod sense_points;
mod sense_probe;
mod stable_poses;

pub use args::{AngleArg, JobsArgs, PartArgs, PointArg, PoseArg};
pub use run::INTERRUPTED;

use clap::{Parser, Subcommand};

/// tabletop: push planar parts into stable poses in Rapier 2D, sense them with cones, point
/// detectors and proximity probes, carry them in cages of disc robots, and log it all to MCAP.
///
/// Lengths are in world units (examples use millimetres); angles are radians, or degrees with a
/// `deg` suffix (`--push-angle 45deg`). Exit codes: 0 success; 1 expectations failed or a sensing
/// task could not decide; 2 bad input or usage; 3 internal error.
#[derive(Debug, Parser)]
#[command(
    name = "tabletop",
    version,
    propagate_version = true,
    max_term_width = 100
)]
pub struct Cli {
    /// Print exactly one JSON document on stdout; messages for people go to stderr.
    #[arg(long, global = true)]
    pub json: bool,
    /// Print nothing but errors and the result.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run scenario files headless, write one MCAP log each, check their expectations.
    Run(run::RunArgs),
    /// Validate world and scenario files without running them.
    Check(check::CheckArgs),
    /// Analytic stable poses of a part in the fence corner or against one fence.
    StablePoses(stable_poses::StablePosesArgs),
    /// Sense a part: cone views, point detectors or proximity probes.
    #[command(subcommand)]
    Sense(SenseCommand),
    /// Coverage diameter of a part (the largest gap it cannot pass through).
    Coverage(coverage::CoverageArgs),
    /// Reproduce a paper's table or run a sweep.
    Experiment(experiment::ExperimentArgs),
    /// Draw an SVG picture of a world, a scenario or a log.
    Render(render::RenderArgs),
    /// Summarise an MCAP log: topics, schemas, message counts, time span, expectation results.
    Inspect(inspect::InspectArgs),
    /// Join the `--json` outputs of the shards of one experiment or run (`--shard K/N`).
    Merge(merge::MergeArgs),
}

/// `tabletop sense ...`.
#[derive(Debug, Subcommand)]
pub enum SenseCommand {
    /// Cone views of a part from exterior sites, then every pose consistent with them.
    Cones(sense_cones::SenseConesArgs),
    /// Sample points that tell a set of poses apart.
    Points(sense_points::SensePointsArgs),
    /// Proximity-probe a part and reconstruct it, or identify it among known parts.
    Probe(sense_probe::SenseProbeArgs),
}

/// Options every command sees.
#[derive(Clone, Copy, Debug, Default)]
pub struct Globals {
    /// `--json` was given.
    pub json: bool,
    /// `--quiet` was given.
    pub quiet: bool,
}

/// What a command produced.
#[derive(Debug)]
pub struct Outcome {
    /// The JSON document (printed with `--json`).
    pub json: serde_json::Value,
    /// Text for people (printed without `--json`).
    pub text: String,
    /// The process exit code: 0 success, 1 expectations failed or undecided.
    pub code: u8,
}

impl Outcome {
    /// A successful outcome.
    pub fn ok(json: serde_json::Value, text: String) -> Self {
        Outcome {
            json,
            text,
            code: 0,
        }
    }
}

/// A command's failure; its exit code is 2 for input and usage, 3 for internal errors.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: a file, a flag, a value. The message names the place.
    #[error("{0}")]
    Input(String),
    /// Something that should not happen.
    #[error("internal error: {0}")]
    Internal(String),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Internal(_) => 3,
        }
    }
}

/// Runs a parsed command line.
pub fn dispatch(cli: &Cli) -> Result<Outcome, CliError> {
    let g = Globals {
        json: cli.json,
        quiet: cli.quiet,
    };
    match &cli.command {
        Command::Run(a) => run::run(a, &g),
        Command::Check(a) => check::run(a, &g),
        Command::StablePoses(a) => stable_poses::run(a, &g),
        Command::Sense(SenseCommand::Cones(a)) => sense_cones::run(a, &g),
        Command::Sense(SenseCommand::Points(a)) => sense_points::run(a, &g),
        Command::Sense(SenseCommand::Probe(a)) => sense_probe::run(a, &g),
        Command::Coverage(a) => coverage::run(a, &g),
        Command::Experiment(a) => experiment::run(a, &g),
        Command::Render(a) => render::run(a, &g),
        Command::Inspect(a) => inspect::run(a, &g),
        Command::Merge(a) => merge::run(a, &g),
    }
}
