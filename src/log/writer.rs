//! [`LogWriter`]: the only writer of MCAP files in tabletop.

use super::json_schema::{
    any_schema, expectation_schema, Expectation, ANY_SCHEMA, EXPECTATIONS_TOPIC, EXPECTATION_SCHEMA,
};
use super::time::{seconds_to_nanos, timestamp};
use super::{Level, LogError, SceneEntity};
use crate::geometry::Pose;
use foxglove::messages as fg;
use foxglove::Encode;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The topic of scene updates (`foxglove.SceneUpdate`).
pub const SCENE_TOPIC: &str = "/scene";
/// The topic of part poses (`foxglove.PosesInFrame`).
pub const POSES_TOPIC: &str = "/poses";
/// The topic of part frames (`foxglove.FrameTransforms`).
pub const TF_TOPIC: &str = "/tf";
/// The topic of events (`foxglove.Log`).
pub const EVENTS_TOPIC: &str = "/events";

/// The library string in every log's header. It names the crate version and nothing that
/// changes between runs, so two runs of the same scenario give the same bytes.
pub const LIBRARY: &str = concat!("tabletop ", env!("CARGO_PKG_VERSION"));

/// Writes one MCAP log of a run (DESIGN.md, "MCAP").
///
/// Messages go to a temporary file `.<name>.<pid>-<k>.partial` beside the final path; [`finish`]
/// writes the summary (schemas, channels, statistics, chunk indexes; message indexes follow
/// each chunk) and renames the file into place, so the final path only ever holds a complete
/// log. A writer dropped without `finish`, or [`abort`]ed, removes its temporary file and
/// leaves the final path as it was.
///
/// Every time is a simulation time in seconds, converted to nanoseconds for the MCAP log and
/// publish times and for the messages' own stamps. Nothing reads the wall clock: the header's
/// library is [`LIBRARY`], channels and schemas are registered in the order topics are first
/// written, and chunks are lz4-compressed with fixed settings, so the same calls give the same
/// bytes.
///
/// [`finish`]: LogWriter::finish
/// [`abort`]: LogWriter::abort
///
/// ```
/// use tabletop::geometry::{pt, Pose};
/// use tabletop::log::{summarize, Level, LogWriter, Polyline, Rgba, SceneEntity};
///
/// let dir = std::env::temp_dir().join(format!("tabletop-doc-{}", std::process::id()));
/// let path = dir.join("demo.mcap");
/// let mut log = LogWriter::create(&path)?;
/// let part = SceneEntity::new("square", "square").polyline(Polyline {
///     points: vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, 10.0), pt(0.0, 10.0)],
///     closed: true,
///     colour: Rgba::rgb(0.9, 0.6, 0.1),
///     thickness: 0.5,
/// });
/// log.scene(0.0, &[part])?;
/// log.poses(0.0, "world", &[("square".to_string(), Pose::new(20.0, 5.0, 0.3))])?;
/// log.event(0.5, Level::Info, "settle", "square settled")?;
/// assert!(!path.exists()); // not before finish
/// log.finish()?;
/// let summary = summarize(&path)?;
/// assert_eq!(summary.end, Some(0.5));
/// # std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), tabletop::log::LogError>(())
/// ```
pub struct LogWriter {
    final_path: PathBuf,
    temp_path: PathBuf,
    mcap: Option<mcap::Writer<BufWriter<File>>>,
    channels: BTreeMap<String, Channel>,
    /// Set once the temporary file has been renamed into place (nothing left to clean up).
    renamed: bool,
}

struct Channel {
    id: u16,
    /// `protobuf` (a foxglove schema) or `json`.
    message_encoding: &'static str,
    schema_name: String,
    /// JSON schema data (for idempotent re-registration); empty for protobuf.
    schema_data: Vec<u8>,
    next_sequence: u32,
}

impl LogWriter {
    /// Starts a log that will appear at `final_path` when [`finish`](LogWriter::finish)ed.
    /// Creates the parent directory if needed. An existing file at `final_path` stays as it is
    /// until the new log replaces it.
    pub fn create(final_path: &Path) -> Result<LogWriter, LogError> {
        let name = final_path.file_name().ok_or_else(|| LogError::Malformed {
            path: final_path.to_path_buf(),
            problem: "a log path must end in a file name".into(),
        })?;
        // Unique per writer (process id and a process-wide count), so two runs writing the same
        // log at once cannot interleave in one temporary file; the renames are atomic and the
        // last one wins with a complete log. The name never reaches the log's contents.
        static WRITERS: AtomicU64 = AtomicU64::new(0);
        let k = WRITERS.fetch_add(1, Ordering::Relaxed);
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(".{}-{k}.partial", std::process::id()));
        let temp_path = final_path.with_file_name(temp_name);
        if let Some(dir) = final_path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| LogError::Io {
                path: dir.to_path_buf(),
                action: "create the log directory",
                source,
            })?;
        }
        let file = File::create(&temp_path).map_err(|source| LogError::Io {
            path: temp_path.clone(),
            action: "create the temporary log file",
            source,
        })?;
        let options = mcap::WriteOptions::new()
            .library(LIBRARY)
            .profile("")
            .compression(Some(mcap::Compression::Lz4))
            .use_chunks(true);
        let mut writer = LogWriter {
            final_path: final_path.to_path_buf(),
            temp_path,
            mcap: None,
            channels: BTreeMap::new(),
            renamed: false,
        };
        // From here on, Drop removes the temporary file if anything fails.
        let mcap = options
            .create(BufWriter::new(file))
            .map_err(|e| writer.mcap_error("write the MCAP header", e))?;
        writer.mcap = Some(mcap);
        Ok(writer)
    }

    /// The path the log will have once finished.
    pub fn final_path(&self) -> &Path {
        &self.final_path
    }

    /// The temporary file being written.
    pub fn temp_path(&self) -> &Path {
        &self.temp_path
    }

    /// Writes one `foxglove.SceneUpdate` on `/scene` adding or replacing `entities`.
    pub fn scene(&mut self, t: f64, entities: &[SceneEntity]) -> Result<(), LogError> {
        self.scene_update(t, &[], entities)
    }

    /// Writes one `foxglove.SceneUpdate` on `/scene` that first deletes the entities whose ids
    /// are in `deletions`, then adds or replaces `entities`.
    pub fn scene_update(
        &mut self,
        t: f64,
        deletions: &[&str],
        entities: &[SceneEntity],
    ) -> Result<(), LogError> {
        let ns = self.nanos(t)?;
        let ts = timestamp(ns);
        let msg = fg::SceneUpdate {
            deletions: deletions
                .iter()
                .map(|id| fg::SceneEntityDeletion {
                    timestamp: Some(ts),
                    r#type: fg::scene_entity_deletion::Type::MatchingId as i32,
                    id: id.to_string(),
                })
                .collect(),
            entities: entities.iter().map(|e| e.to_foxglove(ts)).collect(),
        };
        self.write_protobuf(SCENE_TOPIC, ns, &msg)
    }

    /// Writes one `foxglove.SceneUpdate` on `/scene` that deletes every entity.
    pub fn clear_scene(&mut self, t: f64) -> Result<(), LogError> {
        let ns = self.nanos(t)?;
        let msg = fg::SceneUpdate {
            deletions: vec![fg::SceneEntityDeletion {
                timestamp: Some(timestamp(ns)),
                r#type: fg::scene_entity_deletion::Type::All as i32,
                id: String::new(),
            }],
            entities: Vec::new(),
        };
        self.write_protobuf(SCENE_TOPIC, ns, &msg)
    }

    /// Writes the parts' poses: one `foxglove.PosesInFrame` on `/poses` (in the order given)
    /// and one `foxglove.FrameTransforms` on `/tf` with a transform from `frame` (normally
    /// `world`) to each part's frame, named by the part. A pose `(x, y, θ)` becomes the
    /// translation `(x, y, 0)` and the rotation by θ about z, the quaternion
    /// `(0, 0, sin θ/2, cos θ/2)`.
    ///
    /// A non-finite pose is refused with [`LogError::Encode`] naming the part.
    pub fn poses(&mut self, t: f64, frame: &str, poses: &[(String, Pose)]) -> Result<(), LogError> {
        let ns = self.nanos(t)?;
        if let Some((name, p)) = poses
            .iter()
            .find(|(_, p)| !(p.x.is_finite() && p.y.is_finite() && p.theta.is_finite()))
        {
            return Err(LogError::Encode {
                path: self.final_path.clone(),
                topic: POSES_TOPIC.into(),
                reason: format!("pose of `{name}` is not finite: {p:?}"),
            });
        }
        let ts = timestamp(ns);
        let in_frame = fg::PosesInFrame {
            timestamp: Some(ts),
            frame_id: frame.to_string(),
            poses: poses.iter().map(|(_, p)| pose(p)).collect(),
        };
        let tf = fg::FrameTransforms {
            transforms: poses
                .iter()
                .map(|(name, p)| {
                    let fp = pose(p);
                    fg::FrameTransform {
                        timestamp: Some(ts),
                        parent_frame_id: frame.to_string(),
                        child_frame_id: name.clone(),
                        translation: fp.position,
                        rotation: fp.orientation,
                    }
                })
                .collect(),
        };
        self.write_protobuf(POSES_TOPIC, ns, &in_frame)?;
        self.write_protobuf(TF_TOPIC, ns, &tf)
    }

    /// Writes one `foxglove.Log` on `/events`: `name` says who speaks (an action, a sensor, the
    /// runner), `message` what happened.
    pub fn event(
        &mut self,
        t: f64,
        level: Level,
        name: &str,
        message: &str,
    ) -> Result<(), LogError> {
        let ns = self.nanos(t)?;
        let msg = fg::Log {
            timestamp: Some(timestamp(ns)),
            level: level.to_foxglove() as i32,
            message: message.to_string(),
            name: name.to_string(),
            file: String::new(),
            line: 0,
        };
        self.write_protobuf(EVENTS_TOPIC, ns, &msg)
    }

    /// Registers a JSON topic with its JSON schema (`schema_name`, e.g. `tabletop.Expectation`).
    /// Registering the same topic again with the same schema does nothing; with another schema,
    /// or on a topic already written, it is a [`LogError::Topic`].
    pub fn register_json(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &serde_json::Value,
    ) -> Result<(), LogError> {
        let data = serde_json::to_vec(schema).map_err(|e| LogError::Encode {
            path: self.final_path.clone(),
            topic: topic.into(),
            reason: e.to_string(),
        })?;
        if let Some(c) = self.channels.get(topic) {
            if c.message_encoding == "json" && c.schema_name == schema_name && c.schema_data == data
            {
                return Ok(());
            }
            return Err(self.topic_error(
                topic,
                format!(
                    "already has schema `{}` ({}); cannot register `{schema_name}`",
                    c.schema_name, c.message_encoding
                ),
            ));
        }
        self.add_channel(topic, "json", schema_name, "jsonschema", data)
            .map(|_| ())
    }

    /// Writes a JSON message on `topic` at time `t`. A topic written without
    /// [`register_json`](LogWriter::register_json) gets the permissive schema `tabletop.Any`.
    /// Writing JSON on a protobuf topic (`/scene`, `/poses`, `/tf`, `/events`) is a
    /// [`LogError::Topic`].
    pub fn json(&mut self, topic: &str, t: f64, value: &serde_json::Value) -> Result<(), LogError> {
        let ns = self.nanos(t)?;
        if !self.channels.contains_key(topic) {
            self.register_json(topic, ANY_SCHEMA, &any_schema())?;
        }
        let c = &self.channels[topic];
        if c.message_encoding != "json" {
            return Err(self.topic_error(
                topic,
                format!(
                    "carries `{}` ({}), not JSON",
                    c.schema_name, c.message_encoding
                ),
            ));
        }
        let data = serde_json::to_vec(value).map_err(|e| LogError::Encode {
            path: self.final_path.clone(),
            topic: topic.into(),
            reason: e.to_string(),
        })?;
        self.write_raw(topic, ns, &data)
    }

    /// Writes an expectation outcome on `/expectations` (schema `tabletop.Expectation`,
    /// registered on first use).
    pub fn expectation(&mut self, t: f64, e: &Expectation) -> Result<(), LogError> {
        self.register_json(
            EXPECTATIONS_TOPIC,
            EXPECTATION_SCHEMA,
            &expectation_schema(),
        )?;
        let value = serde_json::to_value(e).map_err(|err| LogError::Encode {
            path: self.final_path.clone(),
            topic: EXPECTATIONS_TOPIC.into(),
            reason: err.to_string(),
        })?;
        self.json(EXPECTATIONS_TOPIC, t, &value)
    }

    /// Writes the summary section and indexes, syncs the file and renames it to its final path,
    /// which it returns.
    pub fn finish(mut self) -> Result<PathBuf, LogError> {
        let mut mcap = self.mcap.take().ok_or_else(|| LogError::Malformed {
            path: self.temp_path.clone(),
            problem: "the log writer has already failed".into(),
        })?;
        mcap.finish()
            .map_err(|e| self.mcap_error("write the summary", e))?;
        let file = mcap.into_inner().into_inner().map_err(|e| LogError::Io {
            path: self.temp_path.clone(),
            action: "flush the log",
            source: e.into_error(),
        })?;
        file.sync_all().map_err(|source| LogError::Io {
            path: self.temp_path.clone(),
            action: "sync the log to disk",
            source,
        })?;
        drop(file);
        std::fs::rename(&self.temp_path, &self.final_path).map_err(|source| LogError::Io {
            path: self.final_path.clone(),
            action: "rename the finished log into place",
            source,
        })?;
        self.renamed = true;
        Ok(self.final_path.clone())
    }

    /// Abandons the log: removes the temporary file and leaves the final path untouched.
    pub fn abort(self) {
        drop(self);
    }

    fn nanos(&self, t: f64) -> Result<u64, LogError> {
        seconds_to_nanos(t).ok_or_else(|| LogError::BadTime {
            path: self.final_path.clone(),
            t,
        })
    }

    fn write_protobuf<M: Encode>(&mut self, topic: &str, ns: u64, msg: &M) -> Result<(), LogError> {
        if !self.channels.contains_key(topic) {
            let schema =
                M::get_schema().ok_or_else(|| self.topic_error(topic, "no schema".into()))?;
            self.add_channel(
                topic,
                "protobuf",
                &schema.name,
                &schema.encoding,
                schema.data.into_owned(),
            )?;
        }
        let mut data = Vec::with_capacity(msg.encoded_len().unwrap_or(64));
        msg.encode(&mut data).map_err(|e| LogError::Encode {
            path: self.final_path.clone(),
            topic: topic.into(),
            reason: e.to_string(),
        })?;
        self.write_raw(topic, ns, &data)
    }

    fn add_channel(
        &mut self,
        topic: &str,
        message_encoding: &'static str,
        schema_name: &str,
        schema_encoding: &str,
        schema_data: Vec<u8>,
    ) -> Result<u16, LogError> {
        if topic.is_empty() {
            return Err(self.topic_error(topic, "a topic name cannot be empty".into()));
        }
        let action = format!("register topic {topic}");
        let mcap = self.mcap_mut()?;
        let result = mcap
            .add_schema(schema_name, schema_encoding, &schema_data)
            .and_then(|schema_id| {
                mcap.add_channel(schema_id, topic, message_encoding, &BTreeMap::new())
            });
        let id = result.map_err(|e| self.mcap_error(&action, e))?;
        self.channels.insert(
            topic.to_string(),
            Channel {
                id,
                message_encoding,
                schema_name: schema_name.to_string(),
                schema_data: if message_encoding == "json" {
                    schema_data
                } else {
                    Vec::new()
                },
                next_sequence: 1,
            },
        );
        Ok(id)
    }

    fn write_raw(&mut self, topic: &str, ns: u64, data: &[u8]) -> Result<(), LogError> {
        let c = self
            .channels
            .get_mut(topic)
            .expect("write_raw is called only after the channel is added");
        let header = mcap::records::MessageHeader {
            channel_id: c.id,
            sequence: c.next_sequence,
            log_time: ns,
            publish_time: ns,
        };
        c.next_sequence = c.next_sequence.wrapping_add(1);
        let result = self.mcap_mut()?.write_to_known_channel(&header, data);
        result.map_err(|e| self.mcap_error(&format!("write a message on {topic}"), e))
    }

    fn mcap_mut(&mut self) -> Result<&mut mcap::Writer<BufWriter<File>>, LogError> {
        match self.mcap.as_mut() {
            Some(m) => Ok(m),
            None => Err(LogError::Malformed {
                path: self.temp_path.clone(),
                problem: "the log writer has already failed".into(),
            }),
        }
    }

    fn mcap_error(&self, action: &str, source: mcap::McapError) -> LogError {
        LogError::Mcap {
            path: self.temp_path.clone(),
            action: action.to_string(),
            source,
        }
    }

    fn topic_error(&self, topic: &str, problem: String) -> LogError {
        LogError::Topic {
            path: self.final_path.clone(),
            topic: topic.to_string(),
            problem,
        }
    }
}

impl Drop for LogWriter {
    fn drop(&mut self) {
        if self.renamed {
            return;
        }
        if let Some(mcap) = self.mcap.take() {
            // into_inner skips the summary a plain drop would write; into_parts skips the
            // flush. The file is closed before it is removed (Windows needs that).
            let (file, _) = mcap.into_inner().into_parts();
            drop(file);
        }
        let _ = std::fs::remove_file(&self.temp_path);
    }
}

fn pose(p: &Pose) -> fg::Pose {
    let (s, c) = (0.5 * p.theta).sin_cos();
    fg::Pose {
        position: Some(fg::Vector3 {
            x: p.x,
            y: p.y,
            z: 0.0,
        }),
        orientation: Some(fg::Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// A log path in a fresh directory (the writer creates it); callers remove it.
    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("tabletop-log-unit-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir.join("log.mcap")
    }

    fn cleanup(path: &Path) {
        if let Some(dir) = path.parent() {
            let _ = std::fs::remove_dir_all(dir);
        }
    }

    #[test]
    fn topics_keep_one_encoding_and_one_schema() {
        let path = scratch("topics");
        let mut log = LogWriter::create(&path).unwrap();
        log.event(0.0, Level::Info, "a", "b").unwrap();
        let e = log.json(EVENTS_TOPIC, 0.0, &json!({})).unwrap_err();
        assert!(matches!(e, LogError::Topic { .. }), "{e}");
        assert!(e.to_string().contains("/events") && e.to_string().contains("foxglove.Log"));

        let schema = json!({"type": "object"});
        log.register_json("/cage", "tabletop.Cage", &schema)
            .unwrap();
        // Same registration again is harmless; a different one is refused.
        log.register_json("/cage", "tabletop.Cage", &schema)
            .unwrap();
        let e = log
            .register_json("/cage", "tabletop.Other", &schema)
            .unwrap_err();
        assert!(e.to_string().contains("tabletop.Cage"), "{e}");
        let e = log
            .register_json("/cage", "tabletop.Cage", &json!({"type": "array"}))
            .unwrap_err();
        assert!(matches!(e, LogError::Topic { .. }));
        // An unregistered topic takes the permissive schema, and is then fixed.
        log.json("/free", 0.0, &json!([1, 2])).unwrap();
        assert!(log
            .register_json("/free", "tabletop.Free", &schema)
            .is_err());
        assert!(log.json("", 0.0, &json!(1)).is_err());
        cleanup(&log.finish().unwrap());
    }

    #[test]
    fn bad_times_and_poses_name_what_is_wrong() {
        let path = scratch("bad");
        let mut log = LogWriter::create(&path).unwrap();
        for t in [-0.5, f64::NAN, f64::INFINITY, 5e9] {
            let e = log.scene(t, &[]).unwrap_err();
            assert!(matches!(e, LogError::BadTime { .. }), "{e}");
            assert!(e.to_string().starts_with(&path.display().to_string()));
        }
        let e = log
            .poses(
                1.0,
                "world",
                &[
                    ("good".into(), Pose::new(0.0, 0.0, 0.0)),
                    ("wild".into(), Pose::new(f64::NAN, 0.0, 0.0)),
                ],
            )
            .unwrap_err();
        assert!(e.to_string().contains("`wild`"), "{e}");
        // Nothing was written by the refused calls.
        let path = log.finish().unwrap();
        let s = crate::log::summarize(&path).unwrap();
        assert_eq!(s.messages, 0);
        assert_eq!((s.start, s.end), (None, None));
        cleanup(&path);
    }

    #[test]
    fn a_path_without_a_file_name_is_refused() {
        assert!(matches!(
            LogWriter::create(Path::new("/")),
            Err(LogError::Malformed { .. })
        ));
    }
}
