//! One file per sensing or manipulation action of the timeline; each adds methods to the runner.

mod cage;
mod cones;
mod points;
mod probe;
mod vibrate;

pub use cage::{
    cage_schema, disturbance_schema, CageFrame, CageTrace, CAGE_TOPIC, DISTURBANCE_TOPIC,
};
pub(super) use cage::{CageCheck, CageRun, DisturbRun};
pub use probe::{PROBES_TOPIC, PROBE_SCHEMA};
