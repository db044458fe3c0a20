//! Files that appear whole or not at all: written to a temporary file in the target directory, flushed, then
//! renamed into place. An interrupted or failed write leaves no partial file under the final name.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The directory to write into does not exist.
    #[error("output directory `{}` does not exist (create it first)", .0.display())]
    MissingDirectory(PathBuf),
    /// The output path names a directory, not a file.
    #[error("output path `{}` is a directory; give a file name", .0.display())]
    IsDirectory(PathBuf),
    /// An I/O failure (disk full, permission denied, ...).
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The final path being written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// The directory a file path lives in ("." for a bare file name).
fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Checks that `path` can be created: its directory exists and it is not itself a directory.
///
/// # Errors
/// [`OutputError::MissingDirectory`] or [`OutputError::IsDirectory`].
pub fn check_target(path: &Path) -> Result<(), OutputError> {
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(OutputError::MissingDirectory(dir));
    }
    if path.is_dir() {
        return Err(OutputError::IsDirectory(path.to_path_buf()));
    }
    Ok(())
}

/// A file being written under a temporary name; [`AtomicFile::commit`] renames it into place.
/// Dropping it without committing deletes the temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    writer: BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// Starts writing `path`.
    ///
    /// # Errors
    /// A missing directory, a directory in place of the file, or an I/O error creating the temporary file.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        check_target(path)?;
        let dir = parent_dir(path);
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let temp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".partial")
            .tempfile_in(&dir)
            .map_err(|source| OutputError::Io {
                path: path.to_path_buf(),
                source,
            })?;
        Ok(Self {
            path: path.to_path_buf(),
            writer: BufWriter::with_capacity(1 << 16, temp),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The writer for the contents.
    pub fn writer(&mut self) -> &mut impl Write {
        &mut self.writer
    }

    /// Wraps an I/O error with this file's path.
    pub fn io_error(&self, source: std::io::Error) -> OutputError {
        OutputError::Io {
            path: self.path.clone(),
            source,
        }
    }

    /// Flushes, syncs and renames the file into place.
    ///
    /// # Errors
    /// Any I/O error on the way (disk full shows up here at the latest); the temporary file is then removed.
    pub fn commit(self) -> Result<(), OutputError> {
        let path = self.path;
        let io = |source| OutputError::Io {
            path: path.clone(),
            source,
        };
        let temp = self.writer.into_inner().map_err(|e| io(e.into_error()))?;
        temp.as_file().sync_all().map_err(io)?;
        // Temporary files are created private (0600); a result is an ordinary file.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            temp.as_file()
                .set_permissions(std::fs::Permissions::from_mode(0o644))
                .map_err(io)?;
        }
        temp.persist(&path).map_err(|e| io(e.error))?;
        Ok(())
    }
}

/// Writes `bytes` to `path` atomically.
///
/// # Errors
/// As [`AtomicFile::create`] and [`AtomicFile::commit`].
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut file = AtomicFile::create(path)?;
    file.writer()
        .write_all(bytes)
        .map_err(|e| OutputError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_file_leaves_nothing_behind() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("out.csv");
        {
            let mut file = AtomicFile::create(&path).expect("create");
            file.writer().write_all(b"half a row").expect("write");
            // Dropped without commit, as when a run is interrupted.
        }
        assert!(!path.exists());
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).expect("list").collect();
        assert!(
            leftovers.is_empty(),
            "temporary file left behind: {leftovers:?}"
        );
    }

    #[test]
    fn committed_file_has_the_contents() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("out.json");
        write_bytes(&path, b"{}").expect("write");
        assert_eq!(std::fs::read(&path).expect("read"), b"{}");
    }

    #[test]
    fn missing_directory_is_named() {
        let err = AtomicFile::create(Path::new("/nonexistent-dir-for-test/out.csv"))
            .expect_err("must fail");
        assert!(
            err.to_string().contains("/nonexistent-dir-for-test"),
            "{err}"
        );
    }
}
