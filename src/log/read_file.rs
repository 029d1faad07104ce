//! Loading a log into memory and reading its header and summary through the `mcap` crate's
//! reader — the readers' common first step, independent of [`LogWriter`](super::LogWriter).

use super::LogError;
use mcap::records::Record;
use std::path::Path;

/// The bytes of a log, with its path for error messages.
pub(crate) struct LogBytes<'p> {
    pub path: &'p Path,
    pub bytes: Vec<u8>,
}

impl<'p> LogBytes<'p> {
    /// Reads the whole file. A missing or unreadable file is [`LogError::Io`].
    pub fn read(path: &'p Path) -> Result<Self, LogError> {
        let bytes = std::fs::read(path).map_err(|source| LogError::Io {
            path: path.to_path_buf(),
            action: "read the log",
            source,
        })?;
        Ok(LogBytes { path, bytes })
    }

    /// The header record's (profile, library). The header is the first record after the magic.
    pub fn header(&self) -> Result<(String, String), LogError> {
        let mut records = mcap::read::LinearReader::new(&self.bytes)
            .map_err(|e| self.mcap_error("read the header", e))?;
        match records.next() {
            Some(Ok(Record::Header(h))) => Ok((h.profile, h.library)),
            Some(Ok(_)) | None => Err(self.malformed("does not start with an MCAP header record")),
            Some(Err(e)) => Err(self.mcap_error("read the header", e)),
        }
    }

    /// The summary section, which a finished log always has.
    pub fn summary(&self) -> Result<mcap::Summary, LogError> {
        mcap::Summary::read(&self.bytes)
            .map_err(|e| self.mcap_error("read the summary section", e))?
            .ok_or_else(|| {
                self.malformed("has no summary section (an unfinished or truncated log)")
            })
    }

    /// Every message in file order, chunk CRCs checked.
    pub fn messages(&self) -> Result<mcap::MessageStream<'_>, LogError> {
        mcap::MessageStream::new_with_options(
            &self.bytes,
            mcap::read::Options::ValidateChunkCrcs.into(),
        )
        .map_err(|e| self.mcap_error("read the messages", e))
    }

    pub fn mcap_error(&self, action: &str, source: mcap::McapError) -> LogError {
        LogError::Mcap {
            path: self.path.to_path_buf(),
            action: action.to_string(),
            source,
        }
    }

    pub fn malformed(&self, problem: &str) -> LogError {
        LogError::Malformed {
            path: self.path.to_path_buf(),
            problem: problem.to_string(),
        }
    }
}
