//! Shared flag types: how a part and a pose are named on the command line.

use super::CliError;
use crate::geometry::{Polygon, Pose};
use crate::units;
use clap::Args;

/// A part, named by `--polygon "x,y x,y x,y ..."` or by `--part FILE#NAME`.
#[derive(Clone, Debug, Args)]
pub struct PartArgs {
    /// The part's vertices, "x,y x,y x,y ..." (either orientation).
    #[arg(
        long,
        value_name = "VERTICES",
        conflicts_with = "part",
        allow_hyphen_values = true
    )]
    pub polygon: Option<String>,
    /// A part in a world file: FILE#NAME (e.g. worlds/parts.toml#l_bracket).
    #[arg(long, value_name = "FILE#NAME")]
    pub part: Option<String>,
}

impl PartArgs {
    /// Resolves the flags to a validated polygon in the part's own frame.
    pub fn resolve(&self) -> Result<Polygon, CliError> {
        match (&self.polygon, &self.part) {
            (Some(s), None) => {
                let pts = units::parse_vertices(s)
                    .map_err(|e| CliError::Input(format!("--polygon: {e}")))?;
                Polygon::new(pts).map_err(|e| CliError::Input(format!("--polygon: {e}")))
            }
            (None, Some(spec)) => {
                let (file, name) = spec.rsplit_once('#').ok_or_else(|| {
                    CliError::Input(format!("--part `{spec}`: expected FILE#NAME"))
                })?;
                let world = crate::scenario::load_world(std::path::Path::new(file))
                    .map_err(|e| CliError::Input(format!("--part: {e}")))?;
                world.part(name).map(|p| p.polygon.clone()).ok_or_else(|| {
                    let names: Vec<&str> = world.parts.iter().map(|p| p.name.as_str()).collect();
                    CliError::Input(format!(
                        "--part: {file} has no part `{name}` (it has: {})",
                        names.join(", ")
                    ))
                })
            }
            _ => Err(CliError::Input(
                "name a part with --polygon \"x,y x,y ...\" or --part FILE#NAME".into(),
            )),
        }
    }
}

/// A pose `X,Y,THETA` as a clap value.
#[derive(Clone, Copy, Debug)]
pub struct PoseArg(pub Pose);

impl std::str::FromStr for PoseArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        units::parse_pose(s).map(PoseArg)
    }
}

/// An angle (radians or `deg`) as a clap value.
#[derive(Clone, Copy, Debug)]
pub struct AngleArg(pub f64);

impl std::str::FromStr for AngleArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        units::parse_angle(s).map(AngleArg)
    }
}

/// A point `X,Y` as a clap value.
#[derive(Clone, Copy, Debug)]
pub struct PointArg(pub crate::geometry::Point);

impl std::str::FromStr for PointArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        units::parse_point(s).map(PointArg)
    }
}

/// `--jobs N`: how many threads run trials or scenarios.
#[derive(Clone, Copy, Debug, Args)]
pub struct JobsArgs {
    /// Threads for trials or scenarios (default: every core; 1 runs them one after another).
    /// Results and their order do not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    pub jobs: Option<usize>,
}

fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1 (leave it out to use every core)".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{s}` is not a whole number")),
    }
}

impl JobsArgs {
    /// A thread pool of the requested size.
    pub fn pool(&self) -> Result<rayon::ThreadPool, CliError> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(self.jobs.unwrap_or(0))
            .build()
            .map_err(|e| CliError::Internal(format!("cannot start {:?} threads: {e}", self.jobs)))
    }
}
