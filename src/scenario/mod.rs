//! World and scenario files: serde types, loading and validation with precise errors (file,
//! line, column, key), the timeline runner and expectations.

mod actions;
mod draw;
mod run;
mod scenario_file;
mod source;
mod values;
mod world;

pub use actions::{
    cage_schema, cone_reading_schema, detector_set_schema, disturbance_schema, estimate_schema,
    CageFrame, CageTrace, CAGE_TOPIC, CONES_TOPIC, CONE_READING_SCHEMA, DETECTOR_SET_SCHEMA,
    DETECTOR_SET_TOPIC, DISTURBANCE_TOPIC, ESTIMATES_TOPIC, ESTIMATE_SCHEMA, PROBES_TOPIC,
    PROBE_SCHEMA,
};
pub use run::{
    angle_error, build_world, log_path, polygon_segment_distance, run_scenario, RunError,
    RunOptions, RunReport, CHECKPOINTS_TOPIC, CHECKPOINT_SCHEMA, SETTLE_SCHEMA, SETTLE_TOPIC,
};
pub use scenario_file::{
    load_scenario, scenario_from_source, Action, Expectation, Placement, PoseSpec, Scenario,
};
pub use source::{FileError, Source};
pub use values::{Angle, PoseValue};
pub use world::{
    load_world, world_from_source, Combine, ConeSensorDef, ConveyorDef, DetectorDef, FenceDef,
    PartDef, ProbeDef, PusherDef, RobotsDef, TableDef, World,
};
