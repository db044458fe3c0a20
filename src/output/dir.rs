//! An output directory held by one run: created with its missing parents, locked against a second process
//! (an exclusive `flock` on the directory itself, so no lock file is left behind), and cleared of the
//! temporary files a killed run left there.

use super::atomic;
use super::error::OutputError;
use std::fs::File;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};

/// What a run expects to find in its output directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contents {
    /// Anything: files of other names are left alone (`figures`).
    Any,
    /// Nothing, unless `overwrite` (`render`).
    EmptyUnless {
        /// Write into a non-empty directory.
        overwrite: bool,
    },
}

/// A locked output directory; the lock is released when this is dropped (or the process ends, however).
#[derive(Debug)]
pub struct OutputDir {
    path: PathBuf,
    _lock: File,
}

impl OutputDir {
    /// Creates (with missing parents), locks and checks the directory `path` named by option `label`.
    ///
    /// # Errors
    /// [`OutputError::Unusable`] when the path or one of its parents is not a directory,
    /// [`OutputError::Locked`] when another process holds it, [`OutputError::NotEmpty`] per `contents`,
    /// [`OutputError::Io`] when it cannot be created, opened or listed.
    pub fn claim(label: &str, path: &Path, contents: Contents) -> Result<Self, OutputError> {
        match std::fs::metadata(path) {
            Ok(meta) if !meta.is_dir() => {
                return Err(OutputError::unusable(
                    label,
                    path,
                    "is a file, not a directory; give a directory (it is created if missing)",
                ));
            }
            Ok(_) => {}
            Err(_) => std::fs::create_dir_all(path).map_err(|e| {
                if e.kind() == ErrorKind::NotADirectory || e.kind() == ErrorKind::AlreadyExists {
                    OutputError::unusable(
                        label,
                        path,
                        "a part of this path is a file, not a directory",
                    )
                } else {
                    OutputError::io(path, e)
                }
            })?,
        }
        let lock = File::open(path).map_err(|e| OutputError::io(path, e))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(OutputError::Locked {
                    label: label.to_string(),
                    path: path.to_path_buf(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(OutputError::io(path, e)),
        }
        atomic::remove_stale_temporaries(path)?;
        if let Contents::EmptyUnless { overwrite: false } = contents {
            let mut entries = std::fs::read_dir(path).map_err(|e| OutputError::io(path, e))?;
            if entries.next().is_some() {
                return Err(OutputError::NotEmpty {
                    label: label.to_string(),
                    path: path.to_path_buf(),
                });
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            _lock: lock,
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `path` joined with `name`.
    pub fn join(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_claim_on_one_directory_is_refused_until_the_first_ends() {
        let dir = tempfile::tempdir().expect("dir");
        let out = dir.path().join("a/b");
        let first = OutputDir::claim("--out", &out, Contents::Any).expect("first");
        let second = OutputDir::claim("--out", &out, Contents::Any).expect_err("locked");
        assert!(matches!(second, OutputError::Locked { .. }), "{second}");
        drop(first);
        OutputDir::claim("--out", &out, Contents::Any).expect("free again");
    }

    #[test]
    fn files_and_non_empty_directories_are_refused() {
        let dir = tempfile::tempdir().expect("dir");
        let file = dir.path().join("f");
        std::fs::write(&file, "x").expect("write");
        let err = OutputDir::claim("--out", &file, Contents::Any).expect_err("file");
        assert!(
            err.is_usage() && err.to_string().contains("is a file"),
            "{err}"
        );
        let err =
            OutputDir::claim("--out", &file.join("sub"), Contents::Any).expect_err("under a file");
        assert!(err.is_usage(), "{err}");
        let err = OutputDir::claim(
            "--out",
            dir.path(),
            Contents::EmptyUnless { overwrite: false },
        )
        .expect_err("not empty");
        assert!(matches!(err, OutputError::NotEmpty { .. }), "{err}");
        OutputDir::claim(
            "--out",
            dir.path(),
            Contents::EmptyUnless { overwrite: true },
        )
        .expect("overwrite");
    }
}
