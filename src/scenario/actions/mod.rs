//! One file per sensing or manipulation action of the timeline; each adds methods to the runner.

mod cones;
mod points;
