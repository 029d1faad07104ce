//! The one error type of the log module; every variant names the file it concerns.

use std::path::PathBuf;

/// Why writing or reading an MCAP log failed. Every message starts with the log's path.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file system refused: creating, writing, syncing, renaming, removing or reading.
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// What was being done ("create the temporary log file", "read the log", ...).
        action: &'static str,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The `mcap` crate rejected a write or found the file malformed while reading it.
    #[error("{}: {action}: {source}", path.display())]
    Mcap {
        /// The file concerned.
        path: PathBuf,
        /// What was being done ("write a message on /scene", "read the summary", ...).
        action: String,
        /// The `mcap` crate's error.
        #[source]
        source: mcap::McapError,
    },
    /// A simulation time that cannot be a log time: negative, not finite, or beyond the
    /// foxglove `Timestamp` range (2³² s).
    #[error("{}: time {t} s is not a log time (it must be finite, ≥ 0 and < 2^32 s)", path.display())]
    BadTime {
        /// The file concerned.
        path: PathBuf,
        /// The offending time in seconds.
        t: f64,
    },
    /// A topic used in a way that conflicts with its channel: JSON on a protobuf topic, a
    /// second registration with a different schema, an empty topic name.
    #[error("{}: topic `{topic}`: {problem}", path.display())]
    Topic {
        /// The file concerned.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// What is wrong.
        problem: String,
    },
    /// A message could not be encoded (protobuf or JSON).
    #[error("{}: cannot encode a message on `{topic}`: {reason}", path.display())]
    Encode {
        /// The file concerned.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The encoder's error.
        reason: String,
    },
    /// A message in a log does not decode as its channel's schema says.
    #[error(
        "{}: message {index} on `{topic}` (log time {log_time_ns} ns) does not decode as `{schema}`: {reason}",
        path.display()
    )]
    Decode {
        /// The file concerned.
        path: PathBuf,
        /// The message's position in the file (0-based, file order).
        index: usize,
        /// Its topic.
        topic: String,
        /// Its schema name (or `(none)`).
        schema: String,
        /// Its log time in nanoseconds.
        log_time_ns: u64,
        /// Why decoding failed.
        reason: String,
    },
    /// The file is not a complete tabletop log: no summary, no header, a missing record.
    #[error("{}: {problem}", path.display())]
    Malformed {
        /// The file concerned.
        path: PathBuf,
        /// What is missing or wrong.
        problem: String,
    },
}
