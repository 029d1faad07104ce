//! Reading a TOML file and turning every failure into an error that names file, line, column
//! and key.

use serde::de::DeserializeOwned;
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// An error in a world or scenario file, located at a line and column (1-based).
#[derive(Clone, Debug, PartialEq)]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// Line (1-based; 0 when the error concerns the whole file).
    pub line: usize,
    /// Column (1-based, in characters).
    pub column: usize,
    /// What is wrong, naming the key.
    pub message: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.path.display(), self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: {}",
                self.path.display(),
                self.line,
                self.column,
                self.message
            )
        }
    }
}

impl std::error::Error for FileError {}

/// A file's text, kept to locate spans.
#[derive(Clone, Debug)]
pub struct Source {
    /// The file's path as given.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
}

impl Source {
    /// Reads a file as UTF-8. Non-UTF-8 bytes are an error naming the line and column of the
    /// first bad byte.
    pub fn read(path: &Path) -> Result<Source, FileError> {
        let bytes = std::fs::read(path).map_err(|e| FileError {
            path: path.to_path_buf(),
            line: 0,
            column: 0,
            message: format!("cannot read: {e}"),
        })?;
        match String::from_utf8(bytes) {
            Ok(text) => Ok(Source {
                path: path.to_path_buf(),
                text,
            }),
            Err(e) => {
                let good = e.utf8_error().valid_up_to();
                let bytes = e.into_bytes();
                let prefix = String::from_utf8_lossy(&bytes[..good]).into_owned();
                let src = Source {
                    path: path.to_path_buf(),
                    text: prefix,
                };
                let (line, column) = src.line_col(good);
                Err(FileError {
                    path: path.to_path_buf(),
                    line,
                    column,
                    message: "the file is not valid UTF-8".into(),
                })
            }
        }
    }

    /// A source from text (for tests and generated files).
    pub fn from_text(path: impl Into<PathBuf>, text: impl Into<String>) -> Source {
        Source {
            path: path.into(),
            text: text.into(),
        }
    }

    /// 1-based line and column of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..floor_char_boundary(&self.text, offset)];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, col)
    }

    /// An error at a span.
    pub fn error(&self, span: Range<usize>, message: impl Into<String>) -> FileError {
        let (line, column) = self.line_col(span.start);
        FileError {
            path: self.path.clone(),
            line,
            column,
            message: message.into(),
        }
    }

    /// An error about the whole file.
    pub fn file_error(&self, message: impl Into<String>) -> FileError {
        FileError {
            path: self.path.clone(),
            line: 0,
            column: 0,
            message: message.into(),
        }
    }

    /// Parses the text as `T`, with `deny_unknown_fields` types; errors name the key path.
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, FileError> {
        let de = toml::Deserializer::parse(&self.text).map_err(|e| {
            let key = e.span().and_then(|s| self.key_near(s.start));
            self.toml_error(&e, key.map(|k| format!("near key `{k}`")))
        })?;
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e
                .path()
                .to_string()
                .replace(".$__serde_spanned_private_value", "");
            self.toml_error(e.inner(), Some(format!("key `{path}`")))
        })
    }

    fn toml_error(&self, e: &toml::de::Error, key: Option<String>) -> FileError {
        let msg = e.message().trim().replace('\n', " ");
        let msg = match key {
            Some(k) if k != "key `.`" && !k.is_empty() => format!("{k}: {msg}"),
            _ => msg,
        };
        match e.span() {
            Some(span) => self.error(span, msg),
            None => self.file_error(msg),
        }
    }
}

impl Source {
    /// The key of the `key = value` line at or above byte `offset` (for syntax errors, which
    /// carry no key path).
    fn key_near(&self, offset: usize) -> Option<String> {
        let (line, _) = self.line_col(offset);
        let lines: Vec<&str> = self.text.lines().collect();
        for l in (0..line.min(lines.len())).rev().take(50) {
            let t = lines[l].trim_start();
            if let Some((k, _)) = t.split_once('=') {
                let k = k.trim();
                if !k.is_empty()
                    && k.chars()
                        .all(|c| c.is_alphanumeric() || "_-.\"".contains(c))
                {
                    return Some(k.to_string());
                }
            }
        }
        None
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct T {
        a: f64,
        b: Vec<Inner>,
    }
    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        c: String,
    }

    #[test]
    fn errors_name_line_column_and_key() {
        let s = Source::from_text("x.toml", "a = 1.0\n\n[[b]]\nc = 3\n");
        let e = s.parse::<T>().unwrap_err();
        assert_eq!((e.line, e.column), (4, 5), "{e}");
        assert!(e.message.contains("b[0].c"), "{e}");
        let s = Source::from_text("x.toml", "a = 1.0\nzz = 2\nb = []\n");
        let e = s.parse::<T>().unwrap_err();
        assert_eq!(e.line, 2, "{e}");
        assert!(e.message.contains("zz"), "{e}");
        let s = Source::from_text("x.toml", "a = [1.0\n");
        let e = s.parse::<T>().unwrap_err();
        assert!(e.line >= 1, "{e}");
    }

    #[test]
    fn line_col_counts_characters() {
        let s = Source::from_text("x", "ab\nçd\n");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(3), (2, 1));
        assert_eq!(s.line_col(5), (2, 2));
    }
}
