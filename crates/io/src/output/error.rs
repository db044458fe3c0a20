//! Why an output could not be written, split the way the exit status is: a path the user named that cannot
//! take this output (exit 2, found before any work) or a file-system operation that failed (exit 1).

use std::path::{Path, PathBuf};

/// Why an output file or directory could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The path names something that cannot hold this output: a directory where a file goes, a file where a
    /// directory goes, a block device, a symbolic-link loop.
    #[error("{label} {}: {reason}", path.display())]
    Unusable {
        /// The option that named it (`--out`, `--metrics`).
        label: String,
        /// The path as given.
        path: PathBuf,
        /// What is wrong with it, and what would do instead.
        reason: String,
    },
    /// Two outputs of one run name the same file.
    #[error("{first} and {second} both name `{}`; give each output its own file", path.display())]
    SameFile {
        /// The first option.
        first: String,
        /// The second option.
        second: String,
        /// The path (as the second option gave it).
        path: PathBuf,
    },
    /// Another process holds the output directory's lock.
    #[error(
        "{label} {}: another mecanum-mrac process is writing into this directory; wait for it to finish or \
         choose another directory", path.display()
    )]
    Locked {
        /// The option that named it.
        label: String,
        /// The directory.
        path: PathBuf,
    },
    /// Another process is writing this output file.
    #[error(
        "{label} {}: another mecanum-mrac process is writing this file; wait for it to finish or choose \
         another name", path.display()
    )]
    InUse {
        /// The option that named it.
        label: String,
        /// The path as given.
        path: PathBuf,
    },
    /// The output directory already holds files and overwriting was not asked for.
    #[error("{label} {}: the directory is not empty; pass --overwrite to write into it", path.display())]
    NotEmpty {
        /// The option that named it.
        label: String,
        /// The directory.
        path: PathBuf,
    },
    /// A file this run must read (a shard's table, a partial sweep) is missing, unreadable or not what this
    /// tool writes.
    #[error("cannot read `{}`: {source}", path.display())]
    Read {
        /// The path.
        path: PathBuf,
        /// Why.
        #[source]
        source: mecanum_core::input::InputError,
    },
    /// A file-system operation failed: disk full, permission denied, read-only file system, ...
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The path being written (the final name, not the temporary one).
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}

impl OutputError {
    /// True when this is a write to standard output whose reader went away (`| head`).
    pub fn is_closed_stdout(&self) -> bool {
        match self {
            Self::Io { path, source } => {
                source.kind() == std::io::ErrorKind::BrokenPipe
                    && (path.as_os_str() == "-" || path == Path::new("/dev/stdout"))
            }
            _ => false,
        }
    }

    /// An [`OutputError::Read`] for `path`.
    pub fn read(path: &Path, source: mecanum_core::input::InputError) -> Self {
        Self::Read {
            path: path.to_path_buf(),
            source,
        }
    }

    /// True when the user named something unusable, or an input that is missing or not this tool's (exit
    /// status 2, found before any work), rather than an operation failing (1).
    pub fn is_usage(&self) -> bool {
        !matches!(self, Self::Io { .. })
    }

    /// An [`OutputError::Unusable`].
    pub fn unusable(label: &str, path: &Path, reason: impl Into<String>) -> Self {
        Self::Unusable {
            label: label.to_string(),
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }

    /// An [`OutputError::Io`] for `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

impl mecanum_core::exit::Classify for OutputError {
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        use mecanum_core::exit::ExitClass;
        if self.is_closed_stdout() {
            ExitClass::ClosedStdout
        } else if self.is_usage() {
            ExitClass::Invalid
        } else {
            ExitClass::Failure
        }
    }
}
