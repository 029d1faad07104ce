//! Loading a log into memory and reading its header and summary through the `mcap` crate's
//! reader — the readers' common first step, independent of [`LogWriter`](super::LogWriter).

use super::crc32::crc32;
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

    /// Checks the data-section CRC (in the data end record) and the summary CRC (in the footer),
    /// which the `mcap` crate's readers do not verify. A zero CRC means "not computed" (MCAP
    /// spec) and is accepted; tabletop's writer always computes both.
    pub fn verify_crcs(&self) -> Result<(), LogError> {
        let b = &self.bytes;
        let footer = mcap::read::footer(b).map_err(|e| self.mcap_error("read the footer", e))?;
        // Data end record: opcode 0x0F, u64 length 4, u32 CRC; it ends where the summary
        // starts, or where the footer record starts if there is no summary.
        const DATA_END_LEN: usize = 1 + 8 + 4;
        const FOOTER_RECORD_LEN: usize = 1 + 8 + 8 + 8 + 4;
        let magic = mcap::MAGIC.len();
        let footer_start = b.len() - magic - FOOTER_RECORD_LEN;
        let data_end_stop = match footer.summary_start {
            0 => footer_start,
            s => usize::try_from(s)
                .ok()
                .filter(|&s| s <= footer_start)
                .ok_or_else(|| self.malformed("its footer points past the end of the file"))?,
        };
        let at = data_end_stop
            .checked_sub(DATA_END_LEN)
            .filter(|&at| at >= magic && b[at] == 0x0F && b[at + 1..at + 9] == 4u64.to_le_bytes())
            .ok_or_else(|| self.malformed("has no data end record before its summary"))?;
        let stored = u32::from_le_bytes([b[at + 9], b[at + 10], b[at + 11], b[at + 12]]);
        if stored != 0 && stored != crc32(&b[..at]) {
            return Err(self.malformed("fails its data-section checksum (the data is corrupt)"));
        }
        if footer.summary_start != 0 && footer.summary_crc != 0 {
            let end = b.len() - magic - 4;
            if footer.summary_crc != crc32(&b[data_end_stop..end]) {
                return Err(self.malformed("fails its summary checksum (the summary is corrupt)"));
            }
        }
        Ok(())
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
