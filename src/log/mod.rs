//! MCAP logs (DESIGN.md, "MCAP"): [`LogWriter`] is the only writer of MCAP files; [`summarize`]
//! and [`decode_all`] read them back through the `mcap` crate's reader, independently of the
//! writer.
//!
//! | topic | schema | what |
//! | --- | --- | --- |
//! | `/scene` | `foxglove.SceneUpdate` | parts, fences, robots, sensor rays ([`SceneEntity`]) |
//! | `/poses` | `foxglove.PosesInFrame` | part poses in the `world` frame |
//! | `/tf` | `foxglove.FrameTransforms` | one frame per part, child of `world` |
//! | `/events` | `foxglove.Log` | timeline steps, faults, verdicts ([`Level`]) |
//! | `/expectations` | `tabletop.Expectation` (JSON) | [`Expectation`] outcomes |
//! | `/sensors/*`, `/estimates`, `/cage`, `/settle` | JSON schemas | readings and decisions |
//!
//! Protobuf schemas carry the foxglove crate's encoded `FileDescriptorSet`, so Foxglove and
//! Lichtblick open a log with no set-up (File > Open local file). Guarantees:
//! - log and publish times are simulation times in nanoseconds ([`seconds_to_nanos`]);
//! - a log appears at its final path only once complete (summary, statistics, chunk and message
//!   indexes; lz4 chunks);
//! - the same calls give the same bytes: no wall clock, a fixed header library ([`LIBRARY`]),
//!   channels in order of first use. Unlike the foxglove crate's own MCAP writer (which stamps
//!   its library name and the wall clock), we write through the `mcap` crate directly.

mod crc32;
mod decode;
mod error;
mod json_schema;
mod level;
mod read_file;
mod scene;
mod summary;
mod time;
mod writer;

pub use decode::{decode_all, read_messages, Body, DecodedMessage, LogMessage};
pub use error::LogError;
pub use json_schema::{
    any_schema, expectation_schema, Expectation, ANY_SCHEMA, EXPECTATIONS_TOPIC, EXPECTATION_SCHEMA,
};
pub use level::Level;
pub use scene::{Disc, Fill, Label, Polyline, Rgba, SceneEntity};
pub use summary::{summarize, LogSummary, TopicSummary};
pub use time::{nanos_to_seconds, seconds_to_nanos, MAX_SECONDS};
pub use writer::{LogWriter, EVENTS_TOPIC, LIBRARY, POSES_TOPIC, SCENE_TOPIC, TF_TOPIC};
