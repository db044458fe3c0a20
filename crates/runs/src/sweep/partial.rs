//! `NAME.inprogress`: the rows of a sweep (or of one shard) finished so far, appended as they finish so that
//! `--resume` can skip them. Each row carries a check of its own text and of the sweep it belongs to, and
//! `--resume` keeps a row only when the check and [`RowCheck`] both pass: a row cut by a kill or a full disk,
//! edited by hand, copied from another sweep or glued to the next is computed again, never kept.
//!
//! The file is locked (`flock`, exclusive) while a run appends to it, so that two runs of one shard refuse
//! each other while runs of different shards share the directory.

use mecanum_core::exit::{Classify, ExitClass};
use mecanum_core::input::{self, InputError, Line};
use mecanum_core::sweep::fnv1a64;
use mecanum_core::sweep::rows::SweepRow;
use mecanum_core::sweep::table;
use mecanum_core::sweep::verify::RowCheck;
use mecanum_io::output::OutputError;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The first words of the first line; the spec hash follows.
const FORMAT: &str = "# sweep partial v2, spec";

/// Why the partial file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum PartialError {
    /// Another process appends to it.
    #[error(
        "another mecanum-mrac process is computing these points (it holds `{}`); wait for it to finish, or \
         give this run its own --out or --shard", path.display()
    )]
    Locked {
        /// The partial file.
        path: PathBuf,
    },
    /// Points are done and `--resume` was not given.
    #[error(
        "`{}` holds a partial sweep ({done} points done): add --resume to continue it, or remove the file",
        path.display()
    )]
    NotResumed {
        /// The partial file.
        path: PathBuf,
        /// Rows it holds that would be kept.
        done: usize,
    },
    /// It belongs to another sweep.
    #[error(
        "`{}` belongs to a different sweep (spec hash {found}, this sweep's is {expected}: another scenario, \
         --set, --vary, --random or version): remove it, or run that sweep with --resume",
        path.display()
    )]
    OtherSweep {
        /// The partial file.
        path: PathBuf,
        /// Its hash.
        found: String,
        /// This sweep's.
        expected: String,
    },
    /// Its first line is not this tool's.
    #[error(
        "`{}` is not a partial sweep of this tool (line 1 is `{line}`): remove it or choose another --out",
        path.display()
    )]
    Foreign {
        /// The partial file.
        path: PathBuf,
        /// Its first line, clipped.
        line: String,
    },
    /// It cannot be opened, read or written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl Classify for PartialError {
    /// What the user must resolve (another run, `--resume`, a file not this sweep's) is invalid input; a file
    /// that cannot be written is the output's class.
    fn exit_class(&self) -> ExitClass {
        match self {
            Self::Output(o) => o.exit_class(),
            _ => ExitClass::Invalid,
        }
    }
}

/// An open, locked partial file.
#[derive(Debug)]
pub struct Partial {
    path: PathBuf,
    file: Mutex<File>,
    spec_hash: String,
    /// Rows an earlier run finished that passed every check, by point.
    pub done: BTreeMap<u64, SweepRow>,
    /// Lines that did not, with why (their points are computed again unless another line has them).
    pub distrusted: Vec<(usize, String)>,
}

/// The check cell of a row: FNV-1a of the spec hash and the row's text.
fn check_of(spec_hash: &str, body: &str) -> String {
    let mut bytes = Vec::with_capacity(spec_hash.len() + 1 + body.len());
    bytes.extend_from_slice(spec_hash.as_bytes());
    bytes.push(b'\n');
    bytes.extend_from_slice(body.as_bytes());
    format!("{:016x}", fnv1a64(&bytes))
}

/// Opens `path` for appending and takes its lock, making sure the locked file is the one at `path` (a run
/// finishing removes it, and a file removed between opening and locking is not the one to write).
fn open_locked(path: &Path) -> Result<File, PartialError> {
    if std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
        return Err(OutputError::unusable(
            "--out",
            path,
            "is a directory; remove it (the sweep keeps its partial results in this file)",
        )
        .into());
    }
    for _ in 0..20 {
        let file = std::fs::OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(path)
            .map_err(|e| OutputError::io(path, e))?;
        // A FIFO or device named like the partial file would never end a read.
        if let Err(e) = file
            .metadata()
            .map_err(input::InputError::Io)
            .and_then(|m| input::check_regular(&m))
        {
            return Err(OutputError::read(path, e).into());
        }
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(PartialError::Locked {
                    path: path.to_path_buf(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(OutputError::io(path, e).into()),
        }
        if mecanum_io::output::lock::same_file(&file, path) {
            return Ok(file);
        }
    }
    Err(PartialError::Locked {
        path: path.to_path_buf(),
    })
}

/// What the lines of an existing file told.
struct Reading {
    /// Line 1, if any, and whether it ended with a line break.
    first: Option<(String, bool)>,
    /// Whether there was a line 2.
    has_header: bool,
    /// Whether the last byte is a line break (or the file is empty).
    ends_with_newline: bool,
    done: BTreeMap<u64, SweepRow>,
    first_line_of: BTreeMap<u64, usize>,
    distrusted: Vec<(usize, String)>,
}

impl Partial {
    /// Opens (creating) and locks `path`, and reads the rows an earlier run of this sweep left there.
    ///
    /// # Errors
    /// Another process holds it; it holds rows but `resume` is off; it belongs to another sweep or is not
    /// this tool's; it cannot be read or written.
    pub fn open(
        path: &Path,
        spec_hash: &str,
        header: &[String],
        rows: &RowCheck<'_>,
        resume: bool,
    ) -> Result<Self, PartialError> {
        let mut file = open_locked(path)?;
        let spec_line = format!("{FORMAT} {spec_hash}");
        let reading = read(&file, path, spec_hash, rows)?;
        let fresh = match &reading.first {
            None => true,
            Some((line, terminated)) if line.trim_end_matches('\r') == spec_line && *terminated => {
                false
            }
            // Cut while the first line was written: nothing was done.
            Some((line, false)) if spec_line.starts_with(line.as_str()) && !reading.has_header => {
                true
            }
            Some((line, _)) => {
                if let Some(found) = line.strip_prefix(FORMAT) {
                    return Err(PartialError::OtherSweep {
                        path: path.to_path_buf(),
                        found: found.trim().to_string(),
                        expected: spec_hash.to_string(),
                    });
                }
                return Err(PartialError::Foreign {
                    path: path.to_path_buf(),
                    line: mecanum_core::text::clip(line),
                });
            }
        };
        let io = |e| OutputError::io(path, e);
        let mut header_line = table::line(header);
        header_line.push_str(",check");
        // Nothing worth keeping (an empty file, a cut header, only rows that fail their checks): start over.
        if fresh || reading.done.is_empty() {
            file.set_len(0).map_err(io)?;
            file.seek(SeekFrom::Start(0)).map_err(io)?;
            file.write_all(format!("{spec_line}\n{header_line}\n").as_bytes())
                .map_err(io)?;
            return Ok(Self {
                path: path.to_path_buf(),
                file: Mutex::new(file),
                spec_hash: spec_hash.to_string(),
                done: BTreeMap::new(),
                distrusted: Vec::new(),
            });
        }
        if !resume {
            return Err(PartialError::NotResumed {
                path: path.to_path_buf(),
                done: reading.done.len(),
            });
        }
        // A last line cut short must not be glued to the next row written.
        if !reading.ends_with_newline {
            file.write_all(b"\n").map_err(io)?;
        }
        if !reading.has_header {
            file.write_all(format!("{header_line}\n").as_bytes())
                .map_err(io)?;
        }
        Ok(Self {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            spec_hash: spec_hash.to_string(),
            done: reading.done,
            distrusted: reading.distrusted,
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one finished row, with its check, in one write.
    ///
    /// # Errors
    /// The write fails (a full disk: the row is then cut, and computed again by `--resume`).
    pub fn append(&self, row: &SweepRow) -> Result<(), OutputError> {
        let body = table::line(&row.cells());
        let line = format!("{body},{}\n", check_of(&self.spec_hash, &body));
        let mut file = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        file.write_all(line.as_bytes())
            .map_err(|e| OutputError::io(&self.path, e))
    }

    /// Removes the file (once the table it was building is in place); the lock goes with it.
    ///
    /// # Errors
    /// It cannot be removed.
    pub fn remove(self) -> Result<(), OutputError> {
        std::fs::remove_file(&self.path).map_err(|e| OutputError::io(&self.path, e))
    }
}

/// Reads every line of `file` from its start.
fn read(
    file: &File,
    path: &Path,
    spec_hash: &str,
    rows: &RowCheck<'_>,
) -> Result<Reading, PartialError> {
    let mut reading = Reading {
        first: None,
        has_header: false,
        ends_with_newline: true,
        done: BTreeMap::new(),
        first_line_of: BTreeMap::new(),
        distrusted: Vec::new(),
    };
    let mut reader = file;
    reader
        .seek(SeekFrom::Start(0))
        .map_err(|e| OutputError::io(path, e))?;
    let result = input::for_each_line_of(reader, |line: Line| {
        reading.ends_with_newline = line.terminated;
        let number = line.number;
        match (number, line.text) {
            (1, text) => {
                let text = text.unwrap_or_else(|| "(not UTF-8)".to_string());
                reading.first = Some((text, line.terminated));
            }
            (2, _) => reading.has_header = true,
            (_, None) => reading
                .distrusted
                .push((number, "not UTF-8 text".to_string())),
            // A file that went through a CRLF conversion keeps its rows: the line end is not the row.
            (_, Some(text)) => match trusted(spec_hash, text.trim_end_matches('\r'), rows) {
                Ok(row) => {
                    let index = row.point;
                    if let Some(first) = reading.first_line_of.get(&index) {
                        reading.distrusted.push((
                            number,
                            format!("point {index} again (first on line {first})"),
                        ));
                    } else if !line.terminated {
                        reading
                            .distrusted
                            .push((number, "the last line, cut before its end".to_string()));
                    } else {
                        reading.first_line_of.insert(index, number);
                        reading.done.insert(index, row);
                    }
                }
                Err(why) => reading.distrusted.push((number, why.to_string())),
            },
        }
        Ok::<(), InputError>(())
    });
    match result {
        Ok(()) => Ok(reading),
        // A line far longer than any row: the file is not ours to continue.
        Err(InputError::LineTooLong { line, .. }) => Err(PartialError::Foreign {
            path: path.to_path_buf(),
            line: format!("(line {line} is longer than any row)"),
        }),
        Err(e) => Err(OutputError::read(path, e).into()),
    }
}

/// Why a line of the partial file is not kept.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
enum Distrust {
    #[error("no check cell")]
    NoCheck,
    #[error("its check does not match its text (cut, edited, or from another sweep)")]
    Check,
    #[error(transparent)]
    Row(#[from] mecanum_core::sweep::verify::RowProblem),
}

/// A row line's row, when its check and the row checks pass.
fn trusted(spec_hash: &str, text: &str, rows: &RowCheck<'_>) -> Result<SweepRow, Distrust> {
    let Some((body, check)) = text.rsplit_once(',') else {
        return Err(Distrust::NoCheck);
    };
    if check != check_of(spec_hash, body) {
        return Err(Distrust::Check);
    }
    Ok(rows.row(&table::split(body))?)
}
