//! One file per sensing or manipulation action of the timeline; each adds methods to the runner.

mod cage;
mod cones;
mod estimate;
mod points;
mod probe;
mod vibrate;

pub use cage::{
    cage_schema, disturbance_schema, CageFrame, CageTrace, CAGE_TOPIC, DISTURBANCE_TOPIC,
};
pub(super) use cage::{CageCheck, CageRun, DisturbRun};
pub use cones::{cone_reading_schema, CONES_TOPIC, CONE_READING_SCHEMA};
pub use estimate::{estimate_schema, ESTIMATES_TOPIC, ESTIMATE_SCHEMA};
pub use points::{detector_set_schema, DETECTOR_SET_SCHEMA, DETECTOR_SET_TOPIC};
pub use probe::{PROBES_TOPIC, PROBE_SCHEMA};
