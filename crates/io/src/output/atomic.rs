//! Files that appear whole or not at all: written to a temporary file beside the target, synced, then renamed
//! into place ([`commit_all`] renames several only once all are written). Every temporary file of this process
//! is registered, so an interrupt can remove them all ([`remove_temporaries_and_exit`]); a temporary file left
//! by a killed process carries its process id and is removed by the next run ([`remove_stale_temporaries`]).

use super::error::OutputError;
use super::target::{self, Target};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The marker in every temporary file's name: `.NAME.mecanum-mrac-PID-N.partial`.
const TEMP_MARKER: &str = ".mecanum-mrac-";
const TEMP_SUFFIX: &str = ".partial";

use super::registry::live;
pub use super::registry::remove_temporaries_and_exit;

/// Checks, without creating anything, that `path` can take an output named by option `label`.
///
/// # Errors
/// As [`target::resolve`].
pub fn check_target(label: &str, path: &Path) -> Result<Target, OutputError> {
    target::resolve(label, path)
}

enum Sink {
    Temporary {
        final_path: PathBuf,
        temp_path: PathBuf,
        writer: BufWriter<File>,
    },
    InPlace(BufWriter<File>),
    Stdout(BufWriter<std::io::Stdout>),
}

/// One output being written; [`AtomicFile::commit`] (or [`commit_all`]) puts it in place. Dropped without a
/// commit, a temporary file is removed.
pub struct AtomicFile {
    /// The path as the user gave it (for messages).
    path: PathBuf,
    sink: Option<Sink>,
}

impl std::fmt::Debug for AtomicFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AtomicFile")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

/// Creates `.NAME.mecanum-mrac-PID-N.partial` beside `final_path` (private, 0600) and registers it.
fn temporary_in(final_path: &Path) -> Result<(File, PathBuf), std::io::Error> {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let dir = target::parent_dir(final_path);
    let name = final_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut registry = live();
    loop {
        let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let temp_path = dir.join(format!(
            ".{name}{TEMP_MARKER}{}-{n}{TEMP_SUFFIX}",
            std::process::id()
        ));
        let mut options = std::fs::OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
        match options.open(&temp_path) {
            Ok(file) => {
                registry.insert(temp_path.clone());
                return Ok((file, temp_path));
            }
            // Left by an earlier process with the same id: take the next number.
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

impl AtomicFile {
    /// Starts writing the output `path` named by option `label`, creating its missing parent directories.
    ///
    /// # Errors
    /// [`OutputError::Unusable`] for a path that cannot take a file (a directory, a block device, ...);
    /// [`OutputError::Io`] when a directory or the temporary file cannot be created.
    pub fn create(label: &str, path: &Path) -> Result<Self, OutputError> {
        let sink = match target::resolve(label, path)? {
            Target::Stdout => Sink::Stdout(BufWriter::with_capacity(1 << 16, std::io::stdout())),
            Target::InPlace(device) => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&device)
                    .map_err(|e| OutputError::io(path, e))?;
                Sink::InPlace(BufWriter::with_capacity(1 << 16, file))
            }
            Target::Replace(final_path) => {
                std::fs::create_dir_all(target::parent_dir(&final_path))
                    .map_err(|e| OutputError::io(path, e))?;
                let (file, temp_path) =
                    temporary_in(&final_path).map_err(|e| OutputError::io(path, e))?;
                Sink::Temporary {
                    final_path,
                    temp_path,
                    writer: BufWriter::with_capacity(1 << 16, file),
                }
            }
        };
        Ok(Self {
            path: path.to_path_buf(),
            sink: Some(sink),
        })
    }

    /// The path as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file being written, when the output is a regular file (another process, such as
    /// `ffmpeg`, may write it; [`AtomicFile::commit`] then puts it in place).
    pub fn temporary_path(&self) -> Option<&Path> {
        match &self.sink {
            Some(Sink::Temporary { temp_path, .. }) => Some(temp_path),
            _ => None,
        }
    }

    /// The open temporary file, when the output is a regular file (for handing to another process).
    pub fn temporary_file(&self) -> Option<&File> {
        match &self.sink {
            Some(Sink::Temporary { writer, .. }) => Some(writer.get_ref()),
            _ => None,
        }
    }

    /// A second handle on the file being written (the temporary file, or a device or FIFO written in place),
    /// for a writer that must own its file; nothing may be written through this one meanwhile.
    ///
    /// # Errors
    /// Standard output (it has no file to hand over), or the handle cannot be duplicated.
    pub fn file_handle(&self) -> Result<File, OutputError> {
        let file = match &self.sink {
            Some(Sink::Temporary { writer, .. } | Sink::InPlace(writer)) => writer.get_ref(),
            _ => {
                return Err(OutputError::unusable(
                    "--out",
                    &self.path,
                    "is standard output; this output needs a file",
                ));
            }
        };
        file.try_clone().map_err(|e| self.io_error(e))
    }

    /// The device or FIFO written in place, when the output is one.
    pub fn in_place_path(&self) -> Option<PathBuf> {
        match &self.sink {
            Some(Sink::InPlace(_)) => Some(self.path.clone()),
            _ => None,
        }
    }

    /// Wraps an I/O error with this file's path.
    pub fn io_error(&self, source: std::io::Error) -> OutputError {
        OutputError::io(&self.path, source)
    }

    /// Writes all of `bytes`.
    ///
    /// # Errors
    /// Any I/O error, with this file's path.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        let result = match self.sink.as_mut() {
            Some(Sink::Temporary { writer, .. }) => writer.write_all(bytes),
            Some(Sink::InPlace(writer)) => writer.write_all(bytes),
            Some(Sink::Stdout(writer)) => writer.write_all(bytes),
            None => Ok(()),
        };
        result.map_err(|e| self.io_error(e))
    }

    /// The writer for the contents (errors carry no path: wrap them with [`AtomicFile::io_error`]).
    pub fn writer(&mut self) -> &mut dyn Write {
        match self.sink.as_mut() {
            Some(Sink::Temporary { writer, .. }) => writer,
            Some(Sink::InPlace(writer)) => writer,
            Some(Sink::Stdout(writer)) => writer,
            None => unreachable_sink(),
        }
    }

    /// Flushes and syncs the contents; a temporary file is made an ordinary 0644 file, ready to rename.
    fn finish(&mut self) -> Result<(), OutputError> {
        let path = self.path.clone();
        let io = |e| OutputError::io(&path, e);
        match self.sink.as_mut() {
            Some(Sink::Temporary { writer, .. }) => {
                writer.flush().map_err(io)?;
                writer.get_ref().sync_all().map_err(io)?;
                // Temporary files are created private (0600); a result is an ordinary file.
                #[cfg(unix)]
                {
                    use std::os::unix::fs::PermissionsExt;
                    writer
                        .get_ref()
                        .set_permissions(std::fs::Permissions::from_mode(0o644))
                        .map_err(io)?;
                }
                Ok(())
            }
            Some(Sink::InPlace(writer)) => writer.flush().map_err(io),
            Some(Sink::Stdout(writer)) => writer.flush().map_err(io),
            None => Ok(()),
        }
    }

    /// Renames a finished temporary file into place.
    fn rename(&mut self) -> Result<(), OutputError> {
        if let Some(Sink::Temporary {
            final_path,
            temp_path,
            ..
        }) = &self.sink
        {
            let mut registry = live();
            std::fs::rename(temp_path, final_path).map_err(|e| self.io_error(e))?;
            registry.remove(temp_path);
        }
        self.sink = None;
        Ok(())
    }

    /// Flushes, syncs and renames the file into place.
    ///
    /// # Errors
    /// Any I/O error on the way (disk full shows up here at the latest); the temporary file is then removed.
    pub fn commit(self) -> Result<(), OutputError> {
        commit_all(vec![self])
    }
}

fn unreachable_sink() -> ! {
    unreachable!("an AtomicFile's sink is only taken by commit, which consumes it")
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(Sink::Temporary { temp_path, .. }) = self.sink.take() {
            let mut registry = live();
            // Nothing to report to: the output is being abandoned because of an earlier error.
            let _ = std::fs::remove_file(&temp_path);
            registry.remove(&temp_path);
        }
    }
}

/// Puts several outputs in place together: every one is flushed and synced first, and only when all of them
/// are whole is any renamed. On an error none is renamed and every temporary file is removed.
///
/// # Errors
/// The first I/O error.
pub fn commit_all(mut files: Vec<AtomicFile>) -> Result<(), OutputError> {
    for file in &mut files {
        file.finish()?;
    }
    for file in &mut files {
        file.rename()?;
    }
    Ok(())
}

/// Writes `bytes` to the output `path` (named by option `label`) atomically (a file in a locked output
/// directory: a frame, a manifest).
///
/// # Errors
/// As [`AtomicFile::create`] and [`AtomicFile::commit`].
pub fn write_bytes(label: &str, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut file = AtomicFile::create(label, path)?;
    file.write_all(bytes)?;
    file.commit()
}

/// As [`write_bytes`] for a file of its own (a screenshot, saved settings), refused while another process
/// writes it.
///
/// # Errors
/// As [`write_bytes`]; [`OutputError::InUse`].
pub fn write_bytes_held(label: &str, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let _held = super::lock::OutputLocks::take(&[(label, path)])?;
    write_bytes(label, path, bytes)
}

/// Removes the temporary files that a process of this tool left in `dir` when it was killed (its process id
/// is in the name and it no longer runs), and the output lock files no process holds. Returns how many were
/// removed.
///
/// # Errors
/// The directory cannot be listed, or a stale file cannot be removed.
pub fn remove_stale_temporaries(dir: &Path) -> Result<usize, OutputError> {
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(OutputError::io(dir, e)),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.map_err(|e| OutputError::io(dir, e))?;
        let name = entry.file_name();
        if super::lock::is_lock_file_name(&name.to_string_lossy()) {
            removed += usize::from(super::lock::remove_if_unheld(&entry.path()));
            continue;
        }
        let Some(pid) = temporary_owner(&name.to_string_lossy()) else {
            continue;
        };
        if pid != std::process::id() && !process_runs(pid) {
            std::fs::remove_file(entry.path()).map_err(|e| OutputError::io(&entry.path(), e))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Removes the temporary files of the outputs `names` in `dir` that are not this process's, whoever left them:
/// for a run that holds the only right to write those names (a shard under its lock), any other is stale,
/// even one whose process id is alive on another machine of a shared file system. Returns how many.
///
/// # Errors
/// The directory cannot be listed, or a stale file cannot be removed.
pub fn remove_temporaries_of(dir: &Path, names: &[&str]) -> Result<usize, OutputError> {
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(OutputError::io(dir, e)),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.map_err(|e| OutputError::io(dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_owner(&name) else {
            continue;
        };
        let of_ours = names
            .iter()
            .any(|n| name.starts_with(&format!(".{n}{TEMP_MARKER}")));
        if of_ours && pid != std::process::id() {
            std::fs::remove_file(entry.path()).map_err(|e| OutputError::io(&entry.path(), e))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// The process id in a temporary file name of this tool, or `None` for any other name.
fn temporary_owner(name: &str) -> Option<u32> {
    if !name.starts_with('.') || !name.ends_with(TEMP_SUFFIX) {
        return None;
    }
    let (_, after) = name.rsplit_once(TEMP_MARKER)?;
    let (pid, _) = after.split_once('-')?;
    pid.parse().ok()
}

/// Whether process `pid` exists. Without a `/proc` to ask, every process is assumed to run, so nothing of a
/// possibly live run is removed.
fn process_runs(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn uncommitted_file_leaves_nothing_behind() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("out.csv");
        {
            let mut file = AtomicFile::create("--out", &path).expect("create");
            file.write_all(b"half a row").expect("write");
            assert_eq!(names(dir.path()).len(), 1, "a temporary file while writing");
            // Dropped without commit, as when a run is interrupted.
        }
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
    }

    #[test]
    fn committed_file_has_the_contents_and_missing_parents_are_made() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("a/b/out.json");
        write_bytes("--metrics", &path, b"{}").expect("write");
        assert_eq!(std::fs::read(&path).expect("read"), b"{}");
        assert_eq!(names(&dir.path().join("a/b")), ["out.json"]);
    }

    #[test]
    fn symlink_target_is_replaced_and_the_link_kept() {
        let dir = tempfile::tempdir().expect("temp dir");
        let real = dir.path().join("real.csv");
        std::fs::write(&real, "old").expect("old");
        let link = dir.path().join("link.csv");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&real, &link).expect("link");
            write_bytes("--out", &link, b"new").expect("write");
            assert!(
                std::fs::symlink_metadata(&link)
                    .expect("link")
                    .file_type()
                    .is_symlink()
            );
            assert_eq!(std::fs::read(&real).expect("real"), b"new");
        }
    }

    #[test]
    fn stale_temporaries_of_dead_processes_only_are_removed() {
        let dir = tempfile::tempdir().expect("temp dir");
        // pid 4194305 is above Linux's largest possible pid, so it cannot be running.
        let stale = dir
            .path()
            .join(".run.csv.mecanum-mrac-4194305-abc123.partial");
        let mine = dir.path().join(format!(
            ".run.csv.mecanum-mrac-{}-x.partial",
            std::process::id()
        ));
        let foreign = dir.path().join(".run.csv.abc.partial");
        for p in [&stale, &mine, &foreign] {
            std::fs::write(p, "x").expect("write");
        }
        let removed = remove_stale_temporaries(dir.path()).expect("clean");
        assert_eq!(removed, 1);
        assert!(!stale.exists() && mine.exists() && foreign.exists());
    }

    #[test]
    fn temporary_names_carry_the_process_id() {
        assert_eq!(
            temporary_owner(".frame_000001.png.mecanum-mrac-1234-Ab9x.partial"),
            Some(1234)
        );
        assert_eq!(temporary_owner("frame_000001.png"), None);
        assert_eq!(temporary_owner(".x.mecanum-mrac-notapid-1.partial"), None);
    }
}
