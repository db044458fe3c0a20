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

/// Creates `path` with its missing parents, unless it exists.
fn create(label: &str, path: &Path) -> Result<(), OutputError> {
    match std::fs::metadata(path) {
        Ok(_) => Ok(()),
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
        }),
    }
}

/// A locked output directory; the lock is released when this is dropped (or the process ends, however).
#[derive(Debug)]
pub struct OutputDir {
    path: PathBuf,
    _lock: File,
}

/// How a run holds its output directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hold {
    /// Alone: every other claim is refused (render, figures, a whole sweep, a merge).
    Exclusive,
    /// Beside other shared holders, refused beside an exclusive one (the shards of one sweep, which lock the
    /// files they write themselves).
    Shared,
}

impl OutputDir {
    /// Creates (with missing parents), locks and checks the directory `path` named by option `label`, and
    /// removes the temporary files killed runs left in it.
    ///
    /// # Errors
    /// [`OutputError::Unusable`] when the path or one of its parents is not a directory,
    /// [`OutputError::Locked`] when another process holds it, [`OutputError::NotEmpty`] per `contents`,
    /// [`OutputError::Io`] when it cannot be created, opened or listed.
    pub fn claim(label: &str, path: &Path, contents: Contents) -> Result<Self, OutputError> {
        create(label, path)?;
        Self::hold(label, path, contents, Hold::Exclusive)
    }

    /// As [`OutputDir::claim`] for a directory that must exist already (what `sweep-merge` reads).
    ///
    /// # Errors
    /// As [`OutputDir::claim`], and [`OutputError::Unusable`] when it does not exist.
    pub fn claim_existing(label: &str, path: &Path) -> Result<Self, OutputError> {
        match std::fs::metadata(path) {
            Err(_) => Err(OutputError::unusable(label, path, "no such directory")),
            Ok(meta) if !meta.is_dir() => Err(OutputError::unusable(
                label,
                path,
                "is a file, not a directory; give the directory the shards were written into",
            )),
            Ok(_) => Self::hold(label, path, Contents::Any, Hold::Exclusive),
        }
    }

    /// Creates and holds `path` beside other shared holders (but no exclusive one). Temporary files are not
    /// removed: the holder removes those of the files it writes, which only it may write.
    ///
    /// # Errors
    /// As [`OutputDir::claim`].
    pub fn claim_shared(label: &str, path: &Path) -> Result<Self, OutputError> {
        create(label, path)?;
        Self::hold(label, path, Contents::Any, Hold::Shared)
    }

    fn hold(label: &str, path: &Path, contents: Contents, hold: Hold) -> Result<Self, OutputError> {
        if !std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
            return Err(OutputError::unusable(
                label,
                path,
                "is a file, not a directory; give a directory (it is created if missing)",
            ));
        }
        let lock = File::open(path).map_err(|e| OutputError::io(path, e))?;
        let locked = match hold {
            Hold::Exclusive => lock.try_lock(),
            Hold::Shared => lock.try_lock_shared(),
        };
        match locked {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(OutputError::Locked {
                    label: label.to_string(),
                    path: path.to_path_buf(),
                });
            }
            // A file system that cannot lock a directory (NFS emulates flock with byte-range locks, which a
            // directory cannot take): a shard goes on, protected by its own files' locks.
            Err(std::fs::TryLockError::Error(e)) if hold == Hold::Shared => {
                log::debug!("{}: no shared lock on the directory ({e})", path.display());
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(OutputError::io(path, e)),
        }
        if hold == Hold::Exclusive {
            atomic::remove_stale_temporaries(path)?;
        }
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
    fn shared_claims_coexist_and_refuse_an_exclusive_one_and_the_reverse() {
        let dir = tempfile::tempdir().expect("dir");
        let out = dir.path().join("shards");
        let a = OutputDir::claim_shared("--out", &out).expect("a");
        let b = OutputDir::claim_shared("--out", &out).expect("b beside a");
        let err = OutputDir::claim("--out", &out, Contents::Any).expect_err("beside shards");
        assert!(matches!(err, OutputError::Locked { .. }), "{err}");
        drop((a, b));
        let whole = OutputDir::claim("--out", &out, Contents::Any).expect("alone now");
        let err = OutputDir::claim_shared("--out", &out).expect_err("beside a whole sweep");
        assert!(matches!(err, OutputError::Locked { .. }), "{err}");
        drop(whole);
    }

    #[test]
    fn claim_existing_does_not_create_the_directory() {
        let dir = tempfile::tempdir().expect("dir");
        let absent = dir.path().join("absent");
        let err = OutputDir::claim_existing("DIR", &absent).expect_err("missing");
        assert!(
            err.is_usage() && err.to_string().contains("no such directory"),
            "{err}"
        );
        assert!(!absent.exists());
        OutputDir::claim_existing("DIR", dir.path()).expect("exists");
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
