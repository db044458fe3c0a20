//! Single-file outputs held by one run: a second process naming an output in use is refused at once, before
//! any work, so two runs never leave the CSV of one beside the JSON of the other. Each output regular file gets
//! an exclusive `flock` on `.NAME.mecanum-mrac.lock` beside it, taken in one order (sorted by path) for all of a
//! run's outputs and removed when the run ends (an interrupt removes it with the temporaries).

use super::error::OutputError;
use super::target::{self, Target};
use std::fs::File;
use std::path::{Path, PathBuf};

/// The lock file's name beside an output: `.NAME.mecanum-mrac.lock` (the name's bytes as they are).
fn lock_path_of(final_path: &Path) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(final_path.file_name().unwrap_or_default());
    name.push(LOCK_SUFFIX);
    target::parent_dir(final_path).join(name)
}

/// Whether `name` is an output's lock file (`.NAME.mecanum-mrac.lock`).
pub(super) fn is_lock_file_name(name: &str) -> bool {
    name.starts_with('.') && name.ends_with(LOCK_SUFFIX)
}

/// Removes the lock file at `path` if no process holds it (one a killed run left); whether it did. A process
/// that opened it meanwhile finds another file at the path once it holds the lock, and starts again.
pub(super) fn remove_if_unheld(path: &Path) -> bool {
    let Ok(file) = std::fs::OpenOptions::new().read(true).open(path) else {
        return false;
    };
    file.try_lock().is_ok() && same_file(&file, path) && std::fs::remove_file(path).is_ok()
}

const LOCK_SUFFIX: &str = ".mecanum-mrac.lock";

/// One held output: its lock file, removed (while still locked) when dropped.
#[derive(Debug)]
struct Held {
    lock_path: PathBuf,
    _file: File,
}

impl Drop for Held {
    fn drop(&mut self) {
        // Removed while locked, so a process that opened it meanwhile sees another file at the path and
        // starts again (see `take_one`).
        super::registry::release(&self.lock_path);
    }
}

/// The outputs of one run, held until this is dropped.
#[derive(Debug, Default)]
pub struct OutputLocks {
    held: Vec<Held>,
}

impl OutputLocks {
    /// Holds every regular-file output of `outputs` (option label, path as given); standard output and
    /// devices are not held (two runs may both write to `/dev/null`). Paths are taken in sorted order.
    ///
    /// # Errors
    /// [`OutputError::InUse`] naming the option and path another process holds; [`OutputError::Io`] when a
    /// lock file cannot be created; the errors of [`target::resolve`].
    pub fn take(outputs: &[(&str, &Path)]) -> Result<Self, OutputError> {
        let mut wanted: Vec<(PathBuf, &str, &Path)> = Vec::new();
        for (label, path) in outputs {
            if let Target::Replace(final_path) = target::resolve(label, path)? {
                let lock_path = lock_path_of(&final_path);
                if !wanted.iter().any(|(p, _, _)| *p == lock_path) {
                    wanted.push((lock_path, label, path));
                }
            }
        }
        wanted.sort_by(|a, b| a.0.cmp(&b.0));
        let mut locks = Self::default();
        for (lock_path, label, path) in wanted {
            locks.held.push(take_one(&lock_path, label, path)?);
        }
        Ok(locks)
    }
}

/// Creates (or opens) `lock_path` and locks it, making sure the locked file is still the one at that path (a
/// run ending removes its lock file, and a file removed between opening and locking locks nothing).
fn take_one(lock_path: &Path, label: &str, path: &Path) -> Result<Held, OutputError> {
    let in_use = || OutputError::InUse {
        label: label.to_string(),
        path: path.to_path_buf(),
    };
    if let Some(parent) = lock_path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| OutputError::io(path, e))?;
    }
    for _ in 0..20 {
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(lock_path)
            .map_err(|e| OutputError::io(path, e))?;
        // Another run's cleaning of the directory holds an unheld lock file for a moment (`remove_if_unheld`):
        // a holder that writes holds it for the whole run.
        let mut tries = 0;
        loop {
            match file.try_lock() {
                Ok(()) => break,
                Err(std::fs::TryLockError::WouldBlock) if tries < 10 => {
                    tries += 1;
                    std::thread::sleep(std::time::Duration::from_millis(5));
                }
                Err(std::fs::TryLockError::WouldBlock) => return Err(in_use()),
                Err(std::fs::TryLockError::Error(e)) => return Err(OutputError::io(path, e)),
            }
        }
        if same_file(&file, lock_path) {
            super::registry::remember(lock_path);
            return Ok(Held {
                lock_path: lock_path.to_path_buf(),
                _file: file,
            });
        }
    }
    Err(in_use())
}

/// Whether the open `file` is still the one at `path` (not removed or replaced since it was opened): what a
/// lock taken on it is worth.
#[cfg(unix)]
pub fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Whether the open file is still the one at `path` (without inode numbers: whether there is one).
#[cfg(not(unix))]
pub fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_of_any_output_is_refused_until_the_first_ends_and_nothing_is_left() {
        let dir = tempfile::tempdir().expect("dir");
        let csv = dir.path().join("run.csv");
        let json = dir.path().join("run.json");
        let first = OutputLocks::take(&[("--out", &csv), ("--metrics", &json)]).expect("first");
        // The second names only the JSON, under another option: still refused, naming it.
        let err = OutputLocks::take(&[
            ("--out", &dir.path().join("other.csv")),
            ("--metrics", &json),
        ])
        .expect_err("in use");
        assert!(
            matches!(&err, OutputError::InUse { label, path } if label == "--metrics" && *path == json),
            "{err}"
        );
        assert!(
            err.is_usage() && err.to_string().contains("run.json"),
            "{err}"
        );
        // The refused run held nothing: other.csv is free.
        drop(OutputLocks::take(&[("--out", &dir.path().join("other.csv"))]).expect("free"));
        drop(first);
        let names: Vec<_> = std::fs::read_dir(dir.path()).expect("list").collect();
        assert!(names.is_empty(), "{names:?}");
        drop(OutputLocks::take(&[("--out", &csv), ("--metrics", &json)]).expect("free again"));
    }

    #[test]
    fn standard_output_and_devices_are_not_held() {
        let a = OutputLocks::take(&[
            ("--out", Path::new("-")),
            ("--metrics", Path::new("/dev/null")),
        ])
        .expect("a");
        let b = OutputLocks::take(&[("--out", Path::new("/dev/null"))]).expect("b beside a");
        assert!(a.held.is_empty() && b.held.is_empty());
    }

    #[test]
    fn a_lock_file_left_by_a_killed_run_is_taken_and_removed() {
        let dir = tempfile::tempdir().expect("dir");
        let csv = dir.path().join("run.csv");
        std::fs::write(lock_path_of(&csv), b"").expect("stale");
        drop(OutputLocks::take(&[("--out", &csv)]).expect("not held by anyone"));
        assert!(!lock_path_of(&csv).exists());
        // Another run's cleaning of the directory removes one no one holds, and keeps one that is held.
        let json = dir.path().join("run.json");
        std::fs::write(lock_path_of(&csv), b"").expect("stale");
        let held = OutputLocks::take(&[("--metrics", &json)]).expect("held");
        assert!(lock_path_of(&json).exists());
        assert_eq!(
            super::super::atomic::remove_stale_temporaries(dir.path()).expect("cleans"),
            1
        );
        assert!(!lock_path_of(&csv).exists() && lock_path_of(&json).exists());
        drop(held);
    }
}
