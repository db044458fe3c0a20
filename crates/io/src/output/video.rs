//! Videos: raw RGB frames piped into `ffmpeg`, which writes MP4 (H.264, yuv420p), WebM (VP9) or GIF, chosen
//! by the file's extension. The file is written under a temporary name and renamed only when `ffmpeg` has
//! finished and `ffprobe` reads every frame back; an ffmpeg that fails, stops reading or goes silent is
//! reported within [`silence_limit`].

use super::atomic::AtomicFile;
use super::error::OutputError;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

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
    /// `ffmpeg` or `ffprobe` is not installed (or not on PATH), or does not answer.
    #[error(
        "{label}: writing a video needs ffmpeg and ffprobe; {why}; install them with `apt-get install ffmpeg`"
    )]
    NoFfmpeg {
        /// The option.
        label: String,
        /// Which program, and what happened.
        why: String,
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
    /// `ffmpeg` stopped taking frames before the last, or exited without an error but did not take them all.
    #[error(
        "ffmpeg stopped taking frames for `{}` after {taken} of them ({status}): {tail}", path.display()
    )]
    Stopped {
        /// The video.
        path: PathBuf,
        /// Frames it took.
        taken: u64,
        /// Its exit status.
        status: String,
        /// The last lines of its messages.
        tail: String,
    },
    /// `ffmpeg` neither took a frame nor printed anything for too long; it was stopped.
    #[error(
        "ffmpeg gave no sign of work on `{}` for {} s (neither reading frames nor printing progress) and was \
         stopped", path.display(), silence.as_secs()
    )]
    Silent {
        /// The video.
        path: PathBuf,
        /// How long it was silent.
        silence: Duration,
    },
    /// `ffmpeg` said it succeeded but the file is not a whole video (a full disk, a damaged trailer).
    #[error(
        "ffmpeg finished `{}`, but the file is not a whole video ({why}); it was removed (is the disk full?)",
        path.display()
    )]
    Unverified {
        /// The video.
        path: PathBuf,
        /// What `ffprobe` found.
        why: String,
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

/// How long ffmpeg (or ffprobe) may go without reading a byte or printing a line while this process waits on
/// it: `MECANUM_FFMPEG_SILENCE_S` seconds, else 20.
pub fn silence_limit() -> Duration {
    std::env::var("MECANUM_FFMPEG_SILENCE_S")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .map_or(Duration::from_secs(20), Duration::from_secs_f64)
}

/// Puts the program in a process group of its own: a terminal's Ctrl-C or hang-up reaches this process,
/// which then ends the program itself, instead of both at once (which would look like ffmpeg failing).
fn own_group(command: &mut Command) {
    #[cfg(unix)]
    std::os::unix::process::CommandExt::process_group(command, 0);
}

/// Why a helper program (ffmpeg's `-version`, ffprobe) gave no answer: the message.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
struct NoAnswer(String);

/// Runs `program` with `args` to its end and returns its standard output, or why not: it could not start,
/// failed, or ran longer than [`silence_limit`] (it is then killed).
fn run_briefly(program: &str, args: &[&str]) -> Result<String, NoAnswer> {
    let mut command = Command::new(program);
    command
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    own_group(&mut command);
    let mut child = command
        .spawn()
        .map_err(|e| NoAnswer(format!("{program} cannot be started ({e})")))?;
    let stdout = child.stdout.take();
    let stderr = child.stderr.take();
    let out = std::thread::spawn(move || read_all(stdout));
    let err = std::thread::spawn(move || read_all(stderr));
    let started = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if started.elapsed() > silence_limit() => {
                kill_group(&mut child);
                let _ = child.wait();
                return Err(NoAnswer(format!(
                    "{program} did not answer within {} s and was stopped",
                    silence_limit().as_secs()
                )));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => return Err(NoAnswer(format!("{program}: {e}"))),
        }
    };
    let out = out.join().unwrap_or_default();
    let err = err.join().unwrap_or_default();
    if status.success() {
        Ok(out)
    } else {
        Err(NoAnswer(format!(
            "{program} failed ({status}): {}",
            last_lines(&err)
        )))
    }
}

fn read_all(pipe: Option<impl Read>) -> String {
    let mut text = String::new();
    if let Some(mut pipe) = pipe {
        // What was read before an error is kept: it is only for messages and counts.
        let _ = pipe.read_to_string(&mut text);
    }
    text
}

/// The last three lines of ffmpeg's messages that are not its progress report (`key=value`), joined.
fn last_lines(messages: &str) -> String {
    let progress = |l: &str| {
        l.split_once('=').is_some_and(|(k, v)| {
            !k.is_empty()
                && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                && !v.contains(' ')
        })
    };
    // `[mov,mp4,m4a @ 0x55d0c1a2b3c0] moov atom not found`: the context and its address say nothing to a user.
    let unprefixed = |l: &str| -> String {
        match (l.starts_with('['), l.find("] ")) {
            (true, Some(end)) if l[..end].contains(" @ 0x") => l[end + 2..].to_string(),
            _ => l.to_string(),
        }
    };
    let lines: Vec<String> = messages
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !progress(l))
        .map(unprefixed)
        .collect();
    let tail = lines[lines.len().saturating_sub(3)..].join(" / ");
    if tail.is_empty() {
        "it printed nothing".to_string()
    } else {
        tail
    }
}

/// Checks, before any work, that `ffmpeg` and `ffprobe` can be started and answer.
///
/// # Errors
/// [`VideoError::NoFfmpeg`].
pub fn check_ffmpeg(label: &str) -> Result<(), VideoError> {
    for program in ["ffmpeg", "ffprobe"] {
        run_briefly(program, &["-version"]).map_err(|why| VideoError::NoFfmpeg {
            label: label.to_string(),
            why: why.to_string(),
        })?;
    }
    Ok(())
}

/// Signs that ffmpeg is working, shared with the thread that reads its messages and the watchdog.
#[derive(Debug)]
struct Liveness {
    started: Instant,
    /// Milliseconds after `started` of the last byte ffmpeg took or printed.
    last_sign_ms: AtomicU64,
    /// Whether this process is waiting on ffmpeg now (writing a frame, or waiting for it to end).
    waiting: AtomicBool,
    /// The watchdog killed it.
    killed: AtomicBool,
    /// The writer is gone: the watchdog ends.
    closed: AtomicBool,
}

impl Liveness {
    fn sign(&self) {
        let ms = self.started.elapsed().as_millis() as u64;
        self.last_sign_ms.store(ms, Ordering::Relaxed);
    }

    fn silent_for(&self) -> Duration {
        let now = self.started.elapsed().as_millis() as u64;
        Duration::from_millis(now.saturating_sub(self.last_sign_ms.load(Ordering::Relaxed)))
    }
}

/// Kills ffmpeg when it has been silent for [`silence_limit`] while this process waits on it.
fn watch(child: Arc<Mutex<Child>>, live: Arc<Liveness>, limit: Duration) {
    while !live.closed.load(Ordering::Relaxed) {
        if live.waiting.load(Ordering::Relaxed) && live.silent_for() > limit {
            live.killed.store(true, Ordering::Relaxed);
            let mut child = child
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            kill_group(&mut child);
            return;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Kills `child` and every process in its group (a wrapper's children hold its pipes open too). Already gone
/// is fine: the wait that follows tells.
fn kill_group(child: &mut Child) {
    #[cfg(unix)]
    if let Some(pid) = i32::try_from(child.id())
        .ok()
        .and_then(rustix::process::Pid::from_raw)
    {
        let _ = rustix::process::kill_process_group(pid, rustix::process::Signal::KILL);
    }
    let _ = child.kill();
}

/// Bytes handed to ffmpeg in one write, so that a slow but steady reader counts as alive.
const CHUNK_BYTES: usize = 1 << 16;

/// A video being written: frames go into `ffmpeg`'s standard input, in its own process group (so a terminal's
/// Ctrl-C or hang-up reaches this process, which ends ffmpeg itself). ffmpeg writes into this process's open
/// temporary file through `/proc/PID/fd/N`, so it never creates a file of its own name: if this process is
/// killed, nothing ffmpeg writes can outlive the temporary file, which the next run removes. The video is put
/// in place only when `ffprobe` reads back every frame at the right size.
pub struct VideoWriter {
    path: PathBuf,
    file: Option<AtomicFile>,
    /// What ffmpeg writes (and ffprobe reads): the temporary file, or a device, FIFO or standard output.
    destination: PathBuf,
    child: Arc<Mutex<Child>>,
    stdin: Option<ChildStdin>,
    stderr: Option<std::thread::JoinHandle<String>>,
    live: Arc<Liveness>,
    frames: u64,
    size: (u32, u32),
    /// The size the video has (an odd side is padded by one pixel for H.264 and VP9).
    pub video_size: (u32, u32),
}

/// The path by which another process reaches the open file `file` of this one, where the system has one.
#[cfg(target_os = "linux")]
fn held_path(file: &std::fs::File) -> Option<PathBuf> {
    use std::os::fd::AsRawFd;
    let path = PathBuf::from(format!(
        "/proc/{}/fd/{}",
        std::process::id(),
        file.as_raw_fd()
    ));
    path.exists().then_some(path)
}

#[cfg(not(target_os = "linux"))]
fn held_path(_file: &std::fs::File) -> Option<PathBuf> {
    None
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
        let destination = match (
            file.temporary_file().and_then(held_path),
            file.temporary_path(),
        ) {
            (Some(held), _) => held,
            (None, Some(temp)) => temp.to_path_buf(),
            (None, None) => file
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
            .args(["-progress", "pipe:2", "-stats_period", "0.5"])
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
        own_group(&mut command);
        let mut child = command.spawn().map_err(|e| VideoError::NoFfmpeg {
            label: label.to_string(),
            why: format!("ffmpeg cannot be started ({e})"),
        })?;
        let stdin = child.stdin.take();
        let live = Arc::new(Liveness {
            started: Instant::now(),
            last_sign_ms: AtomicU64::new(0),
            waiting: AtomicBool::new(false),
            killed: AtomicBool::new(false),
            closed: AtomicBool::new(false),
        });
        let mut stderr = child.stderr.take();
        let reader_live = live.clone();
        let stderr = Some(std::thread::spawn(move || {
            let mut text = Vec::new();
            let mut buffer = [0_u8; 4096];
            if let Some(pipe) = stderr.as_mut() {
                // Each read is a sign of life; a read error ends the messages with what was read.
                while let Ok(n) = pipe.read(&mut buffer) {
                    if n == 0 {
                        break;
                    }
                    reader_live.sign();
                    text.extend_from_slice(&buffer[..n]);
                }
            }
            String::from_utf8_lossy(&text).into_owned()
        }));
        let child = Arc::new(Mutex::new(child));
        let (watched, watch_live, limit) = (child.clone(), live.clone(), silence_limit());
        std::thread::spawn(move || watch(watched, watch_live, limit));
        Ok(Self {
            path: path.to_path_buf(),
            file: Some(file),
            destination,
            child,
            stdin,
            stderr,
            live,
            frames: 0,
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
    /// ffmpeg stopped taking frames (see [`VideoWriter::explain`] for why).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), VideoError> {
        debug_assert_eq!(rgb.len(), self.size.0 as usize * self.size.1 as usize * 3);
        let Some(stdin) = self.stdin.as_mut() else {
            return Ok(());
        };
        self.live.sign();
        self.live.waiting.store(true, Ordering::Relaxed);
        let mut result = Ok(());
        for chunk in rgb.chunks(CHUNK_BYTES) {
            if let Err(source) = stdin.write_all(chunk) {
                result = Err(VideoError::Pipe {
                    path: self.path.clone(),
                    source,
                });
                break;
            }
            self.live.sign();
        }
        self.live.waiting.store(false, Ordering::Relaxed);
        result?;
        self.frames += 1;
        Ok(())
    }

    /// Waits for ffmpeg to end (the watchdog ends a silent one) and returns its status.
    fn wait(&mut self) -> Result<std::process::ExitStatus, VideoError> {
        self.live.sign();
        self.live.waiting.store(true, Ordering::Relaxed);
        let status = loop {
            let polled = self
                .child
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .try_wait();
            match polled {
                Ok(Some(status)) => break Ok(status),
                Ok(None) => std::thread::sleep(Duration::from_millis(10)),
                Err(source) => {
                    break Err(VideoError::Pipe {
                        path: self.path.clone(),
                        source,
                    });
                }
            }
        };
        self.live.waiting.store(false, Ordering::Relaxed);
        status
    }

    fn silent(&self) -> Option<VideoError> {
        self.live
            .killed
            .load(Ordering::Relaxed)
            .then(|| VideoError::Silent {
                path: self.path.clone(),
                silence: silence_limit(),
            })
    }

    /// Closes the input, waits for ffmpeg, checks the video with `ffprobe` and puts it in place.
    ///
    /// # Errors
    /// ffmpeg's failure with the end of its messages, its silence, a video that is not whole, or the rename.
    pub fn finish(mut self) -> Result<(), VideoError> {
        drop(self.stdin.take());
        let status = self.wait()?;
        let messages = self.messages();
        if let Some(e) = self.silent() {
            return Err(e);
        }
        if !status.success() {
            return Err(VideoError::Ffmpeg {
                path: self.path.clone(),
                status: status.to_string(),
                tail: last_lines(&messages),
            });
        }
        if self
            .file
            .as_ref()
            .is_some_and(|f| f.temporary_path().is_some())
        {
            self.verify()?;
        }
        if let Some(file) = self.file.take() {
            file.commit()?;
        }
        Ok(())
    }

    /// Reads the written video back with `ffprobe`: every frame pushed, at the video's size.
    fn verify(&self) -> Result<(), VideoError> {
        let unverified = |why: String| VideoError::Unverified {
            path: self.path.clone(),
            why,
        };
        let destination = self.destination.to_string_lossy().into_owned();
        let out = run_briefly(
            "ffprobe",
            &[
                "-v",
                "error",
                "-count_packets",
                "-select_streams",
                "v:0",
                "-show_entries",
                "stream=nb_read_packets,width,height",
                "-of",
                "default=noprint_wrappers=1",
                &destination,
            ],
        )
        .map_err(|why| unverified(why.to_string().replace(&destination, "the file")))?;
        let field = |name: &str| {
            out.lines()
                .find_map(|l| l.strip_prefix(&format!("{name}=")))
                .and_then(|v| v.trim().parse::<u64>().ok())
        };
        let frames = field("nb_read_packets");
        let size = field("width").zip(field("height"));
        let expected = (u64::from(self.video_size.0), u64::from(self.video_size.1));
        match (frames, size) {
            (Some(n), Some(s)) if n == self.frames && s == expected => Ok(()),
            (Some(n), Some((w, h))) => Err(unverified(format!(
                "ffprobe reads {n} frames of {w}x{h}, not the {} frames of {}x{} sent",
                self.frames, expected.0, expected.1
            ))),
            _ => Err(unverified(
                "ffprobe finds no video stream in it".to_string(),
            )),
        }
    }

    /// What ffmpeg printed (once it has exited).
    fn messages(&mut self) -> String {
        self.stderr
            .take()
            .and_then(|thread| thread.join().ok())
            .unwrap_or_default()
    }

    /// Turns a broken pipe into why ffmpeg stopped reading: its failure, its silence, or its early exit.
    pub fn explain(mut self, error: VideoError) -> VideoError {
        if !matches!(error, VideoError::Pipe { .. }) {
            return error;
        }
        drop(self.stdin.take());
        let status = match self.wait() {
            Ok(status) => status,
            Err(e) => return e,
        };
        let messages = self.messages();
        if let Some(e) = self.silent() {
            return e;
        }
        VideoError::Stopped {
            path: self.path.clone(),
            taken: self.frames,
            status: status.to_string(),
            tail: last_lines(&messages),
        }
    }
}

impl Drop for VideoWriter {
    fn drop(&mut self) {
        self.live.closed.store(true, Ordering::Relaxed);
        // An abandoned video: stop ffmpeg before its temporary file goes with `file`.
        if self.stdin.take().is_some() || self.file.is_some() {
            let mut child = self
                .child
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            kill_group(&mut child);
            let _ = child.wait();
        }
    }
}
impl mecanum_core::exit::Classify for VideoError {
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        use mecanum_core::exit::ExitClass;
        match self {
            Self::Output(o) => o.exit_class(),
            e if e.is_usage() => ExitClass::Invalid,
            _ => ExitClass::Failure,
        }
    }
}
