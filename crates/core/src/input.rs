//! Input files read with a bound: a scenario, a sweep manifest, a partial sweep, a shard's table, a recording.
//! A path that names a directory, a FIFO or a device (`/dev/zero`), or a file far larger than any this tool
//! writes, is refused with a reason instead of waiting or filling memory; text that is not UTF-8 is refused
//! naming the line.

use std::io::{BufRead, Read};
use std::path::Path;

/// Most bytes of a scenario file (the built-ins are 1–3 KiB).
pub const SCENARIO_LIMIT_BYTES: u64 = 1 << 20;
/// Most bytes of a sweep manifest (it holds the scenario's text and a few lines more).
pub const MANIFEST_LIMIT_BYTES: u64 = 4 << 20;
/// Most bytes of one line of a sweep table (a row is about 1 KiB).
pub const TABLE_LINE_LIMIT_BYTES: usize = 1 << 16;

/// Why an input file could not be read. The path is named by the error that carries this one.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The operating system refused: no such file, permission denied, …
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A directory where a file was expected.
    #[error("is a directory, not a file")]
    Directory,
    /// A FIFO, device or socket where a file was expected (refused before reading: it may never end).
    #[error("is {what}, not a regular file; give a file")]
    Special {
        /// What it is ("a FIFO", "a character device", …).
        what: &'static str,
    },
    /// More bytes than any file of this kind holds.
    #[error("is larger than {} bytes, more than any {what} holds", limit_bytes)]
    TooLarge {
        /// The bound.
        limit_bytes: u64,
        /// What the file should have been.
        what: &'static str,
    },
    /// Bytes that are not UTF-8 text.
    #[error("is not UTF-8 text (line {line})")]
    NotUtf8 {
        /// The first bad line, from 1.
        line: usize,
    },
    /// One line longer than any this tool writes.
    #[error("line {line} is longer than {limit_bytes} bytes")]
    LineTooLong {
        /// The line, from 1.
        line: usize,
        /// The bound.
        limit_bytes: usize,
    },
}

/// Opens `path` for reading when it is a regular file (a link is followed): a directory, FIFO, device or
/// socket is refused before a byte is read, and opening a FIFO does not wait for a writer.
///
/// # Errors
/// [`InputError::Io`] when it cannot be opened; [`InputError::Directory`], [`InputError::Special`].
pub fn open_regular(path: &Path) -> Result<std::fs::File, InputError> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(all(unix, not(target_arch = "wasm32")))]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(rustix::fs::OFlags::NONBLOCK.bits() as i32);
    }
    let file = options.open(path)?;
    check_regular(&file.metadata()?)?;
    Ok(file)
}

/// Refuses what is not a regular file, naming what it is.
///
/// # Errors
/// [`InputError::Directory`], [`InputError::Special`].
pub fn check_regular(meta: &std::fs::Metadata) -> Result<(), InputError> {
    let kind = meta.file_type();
    if kind.is_dir() {
        return Err(InputError::Directory);
    }
    if kind.is_file() {
        return Ok(());
    }
    #[cfg(unix)]
    let what = {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            "a FIFO"
        } else if kind.is_char_device() {
            "a character device"
        } else if kind.is_block_device() {
            "a block device"
        } else if kind.is_socket() {
            "a socket"
        } else {
            "not a regular file"
        }
    };
    #[cfg(not(unix))]
    let what = "not a regular file";
    Err(InputError::Special { what })
}

fn open(path: &Path) -> Result<std::fs::File, InputError> {
    open_regular(path)
}

/// The whole text of `path`, at most `limit_bytes` long (`what` names the kind of file, for the message).
///
/// # Errors
/// [`InputError`]: missing, a directory, too large, not UTF-8, or any read error.
pub fn read_text(path: &Path, limit_bytes: u64, what: &'static str) -> Result<String, InputError> {
    let file = open(path)?;
    let mut bytes = Vec::new();
    file.take(limit_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit_bytes {
        return Err(InputError::TooLarge { limit_bytes, what });
    }
    String::from_utf8(bytes).map_err(|e| InputError::NotUtf8 {
        line: line_of(&e.into_bytes(), 0),
    })
}

/// The line (from 1) of the first byte of `bytes` that is not valid UTF-8, counted from `first_line`.
fn line_of(bytes: &[u8], first_line: usize) -> usize {
    let valid = match std::str::from_utf8(bytes) {
        Ok(_) => bytes.len(),
        Err(e) => e.valid_up_to(),
    };
    first_line + 1 + bytes[..valid].iter().filter(|b| **b == b'\n').count()
}

/// One line of a table as read: its number (from 1), its text without the line break, and whether it ended
/// with one (the last line of a file cut short does not).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Line {
    /// From 1.
    pub number: usize,
    /// The text, without `\n` (a `\r` before it is kept, so that CRLF files are seen as such); `None` when
    /// the line is not UTF-8.
    pub text: Option<String>,
    /// Whether a `\n` ended it.
    pub terminated: bool,
}

/// Reads `path` line by line without holding more than one line at a time: `each` gets every line in order.
/// A line that is not UTF-8 comes with no text, so a caller can distrust it alone.
///
/// # Errors
/// The file cannot be opened or read, or a line is longer than [`TABLE_LINE_LIMIT_BYTES`]; or `each`'s error.
pub fn for_each_line<E: From<InputError>>(
    path: &Path,
    each: impl FnMut(Line) -> Result<(), E>,
) -> Result<(), E> {
    for_each_line_of(open(path)?, each)
}

/// As [`for_each_line`], from an open file (or any reader).
///
/// # Errors
/// As [`for_each_line`].
pub fn for_each_line_of<E: From<InputError>>(
    reader: impl Read,
    mut each: impl FnMut(Line) -> Result<(), E>,
) -> Result<(), E> {
    let mut reader = std::io::BufReader::new(reader);
    let mut buffer = Vec::new();
    let mut number = 0;
    loop {
        buffer.clear();
        let limit = TABLE_LINE_LIMIT_BYTES as u64 + 1;
        let read = (&mut reader)
            .take(limit)
            .read_until(b'\n', &mut buffer)
            .map_err(InputError::Io)?;
        if read == 0 {
            return Ok(());
        }
        number += 1;
        let terminated = buffer.last() == Some(&b'\n');
        if !terminated && buffer.len() as u64 >= limit {
            return Err(InputError::LineTooLong {
                line: number,
                limit_bytes: TABLE_LINE_LIMIT_BYTES,
            }
            .into());
        }
        if terminated {
            buffer.pop();
        }
        each(Line {
            number,
            text: String::from_utf8(std::mem::take(&mut buffer)).ok(),
            terminated,
        })?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_directories_and_large_files_are_refused_with_a_reason() {
        let err = read_text(Path::new("/dev/zero"), 1000, "scenario file").expect_err("endless");
        assert_eq!(
            err.to_string(),
            "is a character device, not a regular file; give a file"
        );
        let dir = tempfile::tempdir().expect("dir");
        let err = read_text(dir.path(), 1000, "scenario file").expect_err("a directory");
        assert!(matches!(err, InputError::Directory), "{err}");
        let exact = dir.path().join("exact");
        std::fs::write(&exact, vec![b'a'; 1000]).expect("write");
        assert_eq!(
            read_text(&exact, 1000, "x").expect("at the bound").len(),
            1000
        );
        let bad = dir.path().join("bad");
        std::fs::write(&bad, b"ok\nok\n\xff\n").expect("write");
        let err = read_text(&bad, 1000, "x").expect_err("not UTF-8");
        assert_eq!(err.to_string(), "is not UTF-8 text (line 3)");
    }

    #[test]
    fn lines_keep_their_numbers_crlf_and_a_cut_last_line() {
        let dir = tempfile::tempdir().expect("dir");
        let path = dir.path().join("t.csv");
        std::fs::write(&path, b"a,b\r\n\xfe\nlast").expect("write");
        let mut seen = Vec::new();
        for_each_line::<InputError>(&path, |l| {
            seen.push(l);
            Ok(())
        })
        .expect("reads");
        assert_eq!(
            seen,
            [
                Line {
                    number: 1,
                    text: Some("a,b\r".into()),
                    terminated: true
                },
                Line {
                    number: 2,
                    text: None,
                    terminated: true
                },
                Line {
                    number: 3,
                    text: Some("last".into()),
                    terminated: false
                },
            ]
        );
        std::fs::write(&path, vec![b'x'; TABLE_LINE_LIMIT_BYTES + 10]).expect("write");
        let err = for_each_line::<InputError>(&path, |_| Ok(())).expect_err("too long");
        assert!(
            matches!(err, InputError::LineTooLong { line: 1, .. }),
            "{err}"
        );
    }
}
