//! What an output path names, and so how it is written: a regular file (or nothing yet) is replaced through a
//! temporary file and a rename; a character device or FIFO is written in place, as a shell redirection would;
//! `-` and `/dev/stdout` are standard output; a symbolic link is followed and its target replaced.

use super::error::OutputError;
use std::io::ErrorKind;
use std::path::{Component, Path, PathBuf};

/// Most symbolic links followed before a path is refused as a loop (the kernel's own limit).
const MAX_LINKS: usize = 40;

/// Where the bytes of one output go.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// Standard output (`-` or `/dev/stdout`).
    Stdout,
    /// A regular file or a path that does not exist yet (its missing parent directories are created): written
    /// under a temporary name beside it, then renamed over it. When the user named a symbolic link this is the
    /// link's final target, so the link stays.
    Replace(PathBuf),
    /// A character device (`/dev/null`) or a FIFO: opened for writing and written in place.
    InPlace(PathBuf),
}

/// The directory `path` lives in ("." for a bare file name).
pub fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Decides how the output `path` (named by option `label`) is written. Nothing is created.
///
/// # Errors
/// [`OutputError::Unusable`] for a directory, a block device, a socket, a link loop, or a parent that is a
/// file; [`OutputError::Io`] when the path cannot be examined.
pub fn resolve(label: &str, path: &Path) -> Result<Target, OutputError> {
    if path.as_os_str() == "-" || path == Path::new("/dev/stdout") {
        return Ok(Target::Stdout);
    }
    if path.as_os_str().is_empty() {
        return Err(OutputError::unusable(
            label,
            path,
            "is empty; give a file name",
        ));
    }
    let text = path.as_os_str().as_encoded_bytes();
    if text.ends_with(b"/") || path.file_name().is_none() {
        return Err(OutputError::unusable(
            label,
            path,
            "names a directory (it ends with `/`, `.` or `..`); give a file name",
        ));
    }
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        let meta = match std::fs::symlink_metadata(&current) {
            Ok(meta) => meta,
            Err(e) if matches!(e.kind(), ErrorKind::NotFound | ErrorKind::NotADirectory) => {
                check_missing_parents(label, path, &current)?;
                return Ok(Target::Replace(current));
            }
            Err(e) => return Err(OutputError::io(path, e)),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let link = std::fs::read_link(&current).map_err(|e| OutputError::io(path, e))?;
            current = if link.is_absolute() {
                link
            } else {
                parent_dir(&current).join(link)
            };
            continue;
        }
        if kind.is_file() {
            return Ok(Target::Replace(current));
        }
        if kind.is_dir() {
            return Err(OutputError::unusable(
                label,
                path,
                "is a directory; give a file name",
            ));
        }
        return special(label, path, current, kind);
    }
    Err(OutputError::unusable(
        label,
        path,
        format!("more than {MAX_LINKS} symbolic links to follow (a loop?)"),
    ))
}

#[cfg(unix)]
fn special(
    label: &str,
    path: &Path,
    current: PathBuf,
    kind: std::fs::FileType,
) -> Result<Target, OutputError> {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_char_device() || kind.is_fifo() {
        return Ok(Target::InPlace(current));
    }
    let what = if kind.is_block_device() {
        "a block device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    };
    Err(OutputError::unusable(
        label,
        path,
        format!("is {what}; give a regular file, a character device, a FIFO or `-`"),
    ))
}

#[cfg(not(unix))]
fn special(
    label: &str,
    path: &Path,
    _current: PathBuf,
    _kind: std::fs::FileType,
) -> Result<Target, OutputError> {
    Err(OutputError::unusable(label, path, "is not a regular file"))
}

/// For a path that does not exist: its nearest existing ancestor must be a directory (the rest is created).
fn check_missing_parents(label: &str, named: &Path, missing: &Path) -> Result<(), OutputError> {
    let mut ancestor = parent_dir(missing);
    loop {
        match std::fs::metadata(&ancestor) {
            Ok(meta) if meta.is_dir() => return Ok(()),
            Ok(_) => {
                return Err(OutputError::unusable(
                    label,
                    named,
                    format!("`{}` is a file, not a directory", ancestor.display()),
                ));
            }
            Err(e) if matches!(e.kind(), ErrorKind::NotFound | ErrorKind::NotADirectory) => {
                match ancestor.parent() {
                    Some(up) if !up.as_os_str().is_empty() => ancestor = up.to_path_buf(),
                    _ => return Ok(()),
                }
            }
            Err(e) => return Err(OutputError::io(named, e)),
        }
    }
}

/// A key equal for two targets exactly when they are the same file: device and inode where the file exists,
/// else the absolute path with `.`, `..` and the existing part's links resolved.
fn identity(target: &Target) -> Option<(u64, u64, PathBuf)> {
    let path = match target {
        Target::Stdout => return Some((0, 0, PathBuf::from("/dev/stdout"))),
        Target::Replace(p) | Target::InPlace(p) => p,
    };
    #[cfg(unix)]
    if let Ok(meta) = std::fs::metadata(path) {
        use std::os::unix::fs::MetadataExt;
        return Some((meta.dev(), meta.ino(), PathBuf::new()));
    }
    let absolute = std::path::absolute(path).ok()?;
    let mut existing = absolute.clone();
    let mut rest = Vec::new();
    while std::fs::metadata(&existing).is_err() {
        rest.push(existing.file_name()?.to_owned());
        existing = existing.parent()?.to_path_buf();
    }
    let mut key = std::fs::canonicalize(&existing).ok()?;
    for part in rest.iter().rev() {
        match Path::new(part).components().next() {
            Some(Component::ParentDir) => {
                key.pop();
            }
            Some(Component::CurDir) | None => {}
            Some(_) => key.push(part),
        }
    }
    Some((0, 0, key))
}

/// True when two targets are the same file (or both standard output).
pub fn same_file(a: &Target, b: &Target) -> bool {
    match (identity(a), identity(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_of_path() {
        let dir = tempfile::tempdir().expect("dir");
        let file = dir.path().join("f.csv");
        std::fs::write(&file, "x").expect("write");
        assert_eq!(
            resolve("--out", &file).expect("file"),
            Target::Replace(file.clone())
        );
        let missing = dir.path().join("a/b/c.csv");
        assert_eq!(
            resolve("--out", &missing).expect("missing"),
            Target::Replace(missing.clone())
        );
        assert!(resolve("--out", dir.path()).expect_err("dir").is_usage());
        let under_file = file.join("x.csv");
        let err = resolve("--out", &under_file).expect_err("parent is a file");
        assert!(
            err.to_string().contains("is a file, not a directory"),
            "{err}"
        );
        assert_eq!(resolve("--out", Path::new("-")).expect("-"), Target::Stdout);
        assert_eq!(
            resolve("--out", Path::new("/dev/stdout")).expect("stdout"),
            Target::Stdout
        );
        assert_eq!(
            resolve("--out", Path::new("/dev/null")).expect("null"),
            Target::InPlace(PathBuf::from("/dev/null"))
        );
    }

    #[cfg(unix)]
    #[test]
    fn links_are_followed_and_loops_refused() {
        let dir = tempfile::tempdir().expect("dir");
        let real = dir.path().join("real.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("real.csv", &link).expect("link");
        assert_eq!(
            resolve("--out", &link).expect("dangling link"),
            Target::Replace(dir.path().join("real.csv"))
        );
        assert!(same_file(
            &resolve("--out", &link).expect("link"),
            &Target::Replace(real)
        ));
        let a = dir.path().join("a");
        std::os::unix::fs::symlink("b", &a).expect("a");
        std::os::unix::fs::symlink("a", dir.path().join("b")).expect("b");
        let err = resolve("--out", &a).expect_err("loop");
        assert!(err.to_string().contains("symbolic links"), "{err}");
    }

    #[test]
    fn one_file_under_two_spellings_is_the_same() {
        let dir = tempfile::tempdir().expect("dir");
        let a = Target::Replace(dir.path().join("m.json"));
        let b = Target::Replace(dir.path().join("sub/../m.json"));
        std::fs::create_dir(dir.path().join("sub")).expect("sub");
        assert!(same_file(&a, &b));
        assert!(!same_file(&a, &Target::Replace(dir.path().join("n.json"))));
    }
}
