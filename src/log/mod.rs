//! MCAP logs (DESIGN.md, "MCAP"): [`LogWriter`] is the only writer of MCAP files; [`summarize`]
//! and [`decode_all`] read them back through the `mcap` crate's reader, independently of the
//! writer.
//!
//! Topics: `/scene` (`foxglove.SceneUpdate`), `/poses` (`foxglove.PosesInFrame`), `/tf`
//! (`foxglove.FrameTransforms`), `/events` (`foxglove.Log`), and JSON-schema topics for readings
//! and decisions, among them `/expectations` (`tabletop.Expectation`). Logs open in Foxglove and
//! Lichtblick with no set-up.

mod decode;
mod error;
mod json_schema;
mod level;
mod read_file;
mod scene;
mod summary;
mod time;
mod writer;

pub use decode::{decode_all, DecodedMessage};
pub use error::LogError;
pub use json_schema::{
    any_schema, expectation_schema, Expectation, ANY_SCHEMA, EXPECTATIONS_TOPIC, EXPECTATION_SCHEMA,
};
pub use level::Level;
pub use scene::{Disc, Fill, Label, Polyline, Rgba, SceneEntity};
pub use summary::{summarize, LogSummary, TopicSummary};
pub use time::{nanos_to_seconds, seconds_to_nanos, MAX_SECONDS};
pub use writer::{LogWriter, EVENTS_TOPIC, LIBRARY, POSES_TOPIC, SCENE_TOPIC, TF_TOPIC};
