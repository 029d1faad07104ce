//! [`summarize`]: what `tabletop inspect` reports about a log — topics, schemas, message counts,
//! time span, header, expectation outcomes.

use super::decode::expectation;
use super::read_file::LogBytes;
use super::time::nanos_to_seconds;
use super::{Expectation, LogError, EXPECTATIONS_TOPIC};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One channel of a log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TopicSummary {
    /// The topic.
    pub name: String,
    /// Its schema's name (empty if the channel has none).
    pub schema: String,
    /// The schema's encoding (`protobuf`, `jsonschema`).
    pub schema_encoding: String,
    /// The messages' encoding (`protobuf`, `json`).
    pub message_encoding: String,
    /// How many messages it carries.
    pub messages: u64,
}

/// A log at a glance.
#[derive(Clone, Debug, PartialEq)]
pub struct LogSummary {
    /// The file.
    pub path: PathBuf,
    /// The header's library (`tabletop 0.1.0`).
    pub library: String,
    /// The header's profile (empty for tabletop logs).
    pub profile: String,
    /// The channels, in the order they were registered.
    pub topics: Vec<TopicSummary>,
    /// Log time of the first message, seconds of simulation time (`None` without messages).
    pub start: Option<f64>,
    /// Log time of the last message (`None` without messages).
    pub end: Option<f64>,
    /// All messages.
    pub messages: u64,
    /// Compressed chunks in the data section.
    pub chunks: u32,
    /// The outcomes on `/expectations`, in log order.
    pub expectations: Vec<Expectation>,
}

impl LogSummary {
    /// Whether every expectation held (true when there are none).
    pub fn passed(&self) -> bool {
        self.expectations.iter().all(|e| e.passed)
    }
}

/// Reads the summary of the log at `path` with the `mcap` crate's reader.
///
/// The counts and time span come from the summary's statistics record, and are checked against
/// a full pass over the messages (chunk CRCs verified), which also decodes `/expectations`. A
/// missing file, a file that is not MCAP, a truncated or unfinished log (no summary), a count
/// that disagrees with the data, or an expectation that does not decode is an error naming the
/// file.
pub fn summarize(path: &Path) -> Result<LogSummary, LogError> {
    let log = LogBytes::read(path)?;
    log.verify_crcs()?;
    let (profile, library) = log.header()?;
    let summary = log.summary()?;
    let stats = summary
        .stats
        .as_ref()
        .ok_or_else(|| log.malformed("has no statistics record in its summary"))?;

    let mut counted: BTreeMap<u16, u64> = BTreeMap::new();
    let mut expectations = Vec::new();
    for (index, m) in log.messages()?.enumerate() {
        let m = m.map_err(|e| log.mcap_error(&format!("read message {index}"), e))?;
        *counted.entry(m.channel.id).or_insert(0) += 1;
        if m.channel.topic == EXPECTATIONS_TOPIC {
            let decoded = serde_json::from_slice(&m.data)
                .map_err(|e| e.to_string())
                .and_then(|v| expectation(&v));
            let e = decoded.map_err(|reason| LogError::Decode {
                path: path.to_path_buf(),
                index,
                topic: m.channel.topic.clone(),
                schema: m
                    .channel
                    .schema
                    .as_ref()
                    .map(|s| s.name.clone())
                    .unwrap_or_default(),
                log_time_ns: m.log_time,
                reason,
            })?;
            expectations.push(e);
        }
    }
    let stated: BTreeMap<u16, u64> = stats
        .channel_message_counts
        .iter()
        .filter(|(_, &n)| n > 0)
        .map(|(&k, &n)| (k, n))
        .collect();
    if stated != counted {
        return Err(log.malformed(&format!(
            "its statistics count messages per channel as {stated:?} but the data holds {counted:?}"
        )));
    }

    let mut ids: Vec<u16> = summary.channels.keys().copied().collect();
    ids.sort_unstable();
    let topics = ids
        .iter()
        .map(|id| {
            let c = &summary.channels[id];
            TopicSummary {
                name: c.topic.clone(),
                schema: c
                    .schema
                    .as_ref()
                    .map(|s| s.name.clone())
                    .unwrap_or_default(),
                schema_encoding: c
                    .schema
                    .as_ref()
                    .map(|s| s.encoding.clone())
                    .unwrap_or_default(),
                message_encoding: c.message_encoding.clone(),
                messages: counted.get(id).copied().unwrap_or(0),
            }
        })
        .collect();
    let any = stats.message_count > 0;
    Ok(LogSummary {
        path: path.to_path_buf(),
        library,
        profile,
        topics,
        start: any.then(|| nanos_to_seconds(stats.message_start_time)),
        end: any.then(|| nanos_to_seconds(stats.message_end_time)),
        messages: stats.message_count,
        chunks: stats.chunk_count,
        expectations,
    })
}
