//! Severity of an event on `/events`.

use foxglove::messages::log::Level as FgLevel;

/// The severity of an event, as Foxglove's `foxglove.Log` levels (its `UNKNOWN` is never
/// written).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// Detail for debugging a run.
    Debug,
    /// A step of the timeline: placed, pushed, settled, sensed.
    Info,
    /// Something a reader should notice: a settle that timed out, a sensing task undecided.
    Warning,
    /// A failed expectation or action.
    Error,
    /// The run could not go on.
    Fatal,
}

impl Level {
    pub(crate) fn to_foxglove(self) -> FgLevel {
        match self {
            Level::Debug => FgLevel::Debug,
            Level::Info => FgLevel::Info,
            Level::Warning => FgLevel::Warning,
            Level::Error => FgLevel::Error,
            Level::Fatal => FgLevel::Fatal,
        }
    }
}
