//! Videos: raw RGB frames piped into `ffmpeg`, which writes MP4 (H.264, yuv420p), WebM (VP9) or GIF, chosen
//! by the file's extension. The file is written under a temporary name and renamed when `ffmpeg` has finished,
//! like every other output.

use super::atomic::AtomicFile;
use super::error::OutputError;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

/// A container and codec, from the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VideoFormat {
    /// `.mp4`: H.264 in yuv420p, which every player takes.
    Mp4,
    /// `.webm`: VP9.
    Webm,
    /// `.gif`: a palette built from the frames.
    Gif,
}

impl VideoFormat {
    /// The format for `path`, by its extension.
    ///
    /// # Errors
    /// [`VideoError::Extension`] for any other extension.
    pub fn of(label: &str, path: &Path) -> Result<Self, VideoError> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        match extension.as_str() {
            "mp4" => Ok(Self::Mp4),
            "webm" => Ok(Self::Webm),
            "gif" => Ok(Self::Gif),
            _ => Err(VideoError::Extension {
                label: label.to_string(),
                path: path.to_path_buf(),
            }),
        }
    }

    /// Whether the codec needs even width and height (H.264 in yuv420p).
    pub fn needs_even_size(self) -> bool {
        matches!(self, Self::Mp4 | Self::Webm)
    }

    fn arguments(self) -> &'static [&'static str] {
        match self {
            Self::Mp4 => &[
                "-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", "veryfast", "-crf", "20",
                "-f", "mp4",
            ],
            Self::Webm => &[
                "-c:v",
                "libvpx-vp9",
                "-pix_fmt",
                "yuv420p",
                "-b:v",
                "0",
                "-crf",
                "32",
                "-deadline",
                "realtime",
                "-f",
                "webm",
            ],
            Self::Gif => &[
                "-vf",
                "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer",
                "-f",
                "gif",
            ],
        }
    }
}

/// Why a video could not be written.
#[derive(Debug, thiserror::Error)]
pub enum VideoError {
    /// The extension names no format this tool writes.
    #[error("{label} {}: the extension must be .mp4, .webm or .gif", path.display())]
    Extension {
        /// The option.
        label: String,
        /// The path.
        path: PathBuf,
    },
    /// `ffmpeg` is not installed (or not on PATH).
    #[error(
        "{label}: writing a video needs ffmpeg, which is not installed or not on PATH; install it with \
         `apt-get install ffmpeg`"
    )]
    NoFfmpeg {
        /// The option.
        label: String,
    },
    /// The output file.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// `ffmpeg` failed: its exit and the end of what it printed.
    #[error("ffmpeg failed writing `{}` ({status}): {tail}", path.display())]
    Ffmpeg {
        /// The video.
        path: PathBuf,
        /// Its exit status.
        status: String,
        /// The last lines of its messages.
        tail: String,
    },
    /// The frames could not be handed to `ffmpeg`.
    #[error("handing frames to ffmpeg for `{}` failed", path.display())]
    Pipe {
        /// The video.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
}

impl VideoError {
    /// True when the user can correct it (exit status 2): an extension, a missing ffmpeg, a path of the
    /// wrong kind.
    pub fn is_usage(&self) -> bool {
        match self {
            Self::Extension { .. } | Self::NoFfmpeg { .. } => true,
            Self::Output(e) => e.is_usage(),
            _ => false,
        }
    }
}

/// Checks, before any work, that `ffmpeg` can be started.
///
/// # Errors
/// [`VideoError::NoFfmpeg`].
pub fn check_ffmpeg(label: &str) -> Result<(), VideoError> {
    let started = Command::new("ffmpeg")
        .arg("-version")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
    match started {
        Ok(status) if status.success() => Ok(()),
        _ => Err(VideoError::NoFfmpeg {
            label: label.to_string(),
        }),
    }
}

/// A video being written: frames go into `ffmpeg`'s standard input.
pub struct VideoWriter {
    path: PathBuf,
    file: Option<AtomicFile>,
    child: Child,
    stdin: Option<ChildStdin>,
    stderr: Option<std::thread::JoinHandle<String>>,
    size: (u32, u32),
    /// The size the video has (an odd side is padded by one pixel for H.264 and VP9).
    pub video_size: (u32, u32),
}

impl VideoWriter {
    /// Starts `ffmpeg` writing a `size` video at `fps` frames per second to `path` (named by `label`).
    ///
    /// # Errors
    /// The extension, a missing ffmpeg, the output path, or ffmpeg not starting.
    pub fn start(label: &str, path: &Path, size: (u32, u32), fps: f64) -> Result<Self, VideoError> {
        let format = VideoFormat::of(label, path)?;
        check_ffmpeg(label)?;
        let file = AtomicFile::create(label, path)?;
        let destination = match file.temporary_path() {
            Some(temp) => temp.to_path_buf(),
            None => file
                .in_place_path()
                .unwrap_or_else(|| PathBuf::from("pipe:1")),
        };
        let (w, h) = size;
        let video_size = if format.needs_even_size() {
            (w + w % 2, h + h % 2)
        } else {
            size
        };
        let mut command = Command::new("ffmpeg");
        command
            .args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y"])
            .args(["-f", "rawvideo", "-pix_fmt", "rgb24"])
            .args(["-s", &format!("{w}x{h}"), "-r", &format!("{fps}")])
            .args(["-i", "pipe:0"]);
        if video_size != size {
            command.args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"]);
        }
        command
            .args(format.arguments())
            .arg(&destination)
            .stdin(Stdio::piped())
            .stdout(if destination == Path::new("pipe:1") {
                Stdio::inherit()
            } else {
                Stdio::null()
            })
            .stderr(Stdio::piped());
        let mut child = command.spawn().map_err(|_| VideoError::NoFfmpeg {
            label: label.to_string(),
        })?;
        let stdin = child.stdin.take();
        let mut stderr = child.stderr.take();
        let stderr = Some(std::thread::spawn(move || {
            let mut text = String::new();
            if let Some(pipe) = stderr.as_mut() {
                // Whatever ffmpeg printed, for the message; a read error leaves what was read.
                let _ = pipe.read_to_string(&mut text);
            }
            text
        }));
        Ok(Self {
            path: path.to_path_buf(),
            file: Some(file),
            child,
            stdin,
            stderr,
            size,
            video_size,
        })
    }

    /// The size of the frames it takes, pixels.
    pub fn frame_size(&self) -> (u32, u32) {
        self.size
    }

    /// Adds one frame: `size.0 × size.1` RGB8 pixels, top row first.
    ///
    /// # Errors
    /// ffmpeg stopped taking frames (it failed: see [`VideoWriter::finish`] for its message).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), VideoError> {
        debug_assert_eq!(rgb.len(), self.size.0 as usize * self.size.1 as usize * 3);
        let Some(stdin) = self.stdin.as_mut() else {
            return Ok(());
        };
        stdin.write_all(rgb).map_err(|source| VideoError::Pipe {
            path: self.path.clone(),
            source,
        })
    }

    /// Closes the input, waits for ffmpeg and puts the video in place.
    ///
    /// # Errors
    /// ffmpeg's failure with the end of its messages, or the rename.
    pub fn finish(mut self) -> Result<(), VideoError> {
        drop(self.stdin.take());
        let status = self.child.wait().map_err(|source| VideoError::Pipe {
            path: self.path.clone(),
            source,
        })?;
        let messages = self.messages();
        if !status.success() {
            return Err(self.failure(status.to_string(), &messages));
        }
        if let Some(file) = self.file.take() {
            file.commit()?;
        }
        Ok(())
    }

    /// What ffmpeg printed (once it has exited).
    fn messages(&mut self) -> String {
        self.stderr
            .take()
            .and_then(|thread| thread.join().ok())
            .unwrap_or_default()
    }

    fn failure(&self, status: String, messages: &str) -> VideoError {
        let lines: Vec<&str> = messages.lines().filter(|l| !l.trim().is_empty()).collect();
        let tail = lines[lines.len().saturating_sub(3)..].join(" / ");
        VideoError::Ffmpeg {
            path: self.path.clone(),
            status,
            tail: if tail.is_empty() {
                "it printed nothing".to_string()
            } else {
                tail
            },
        }
    }

    /// Turns a broken pipe into ffmpeg's own message (it stopped reading because it failed).
    pub fn explain(mut self, error: VideoError) -> VideoError {
        if !matches!(error, VideoError::Pipe { .. }) {
            return error;
        }
        drop(self.stdin.take());
        match self.child.wait() {
            Ok(status) if !status.success() => {
                let messages = self.messages();
                self.failure(status.to_string(), &messages)
            }
            _ => error,
        }
    }
}

impl Drop for VideoWriter {
    fn drop(&mut self) {
        // An abandoned video: stop ffmpeg; the temporary file goes with `file`.
        if self.stdin.take().is_some() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}
