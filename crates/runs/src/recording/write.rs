//! The recording being written: one Foxglove context of its own (so that two recordings in one process never
//! share channels), its channels, and the MCAP file streamed to disk chunk by chunk (about 1 MiB held at a
//! time), so that memory does not grow with the run's duration.

use super::sample::RobotSample;
use super::scene::{self, RobotFrames};
use super::topics;
use foxglove::schemas::{FrameTransforms, Log, SceneUpdate, log};
use foxglove::{Channel, Context, McapAttachment, McapCompression, McapWriteOptions};
use mecanum_core::csv;
use mecanum_core::sim::{Simulation, Snapshot};
use std::borrow::Cow;
use std::collections::{BTreeMap, VecDeque};
use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::sync::{Arc, Mutex, PoisonError};

/// Why a recording could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The MCAP writer refused (not expected: every message is this program's own).
    #[error("writing the MCAP recording failed")]
    Writer(#[source] foxglove::FoxgloveError),
    /// Writing the file failed (disk full, …); the caller names the file.
    #[error(transparent)]
    Io(std::io::Error),
}

impl mecanum_core::exit::Classify for RecordingError {
    /// The writer's own failure (a write error reaches the command as the output's, with its path).
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        mecanum_core::exit::ExitClass::Failure
    }
}

/// The file under the MCAP writer: buffered, counting its position (the writer asks for nothing but that,
/// since it buffers each chunk itself), and keeping the first write error, which the Foxglove SDK's logging
/// calls do not return, for [`Recorder::finish`] to report.
struct FileSink {
    file: BufWriter<File>,
    position: u64,
    failed: Arc<Mutex<Option<std::io::Error>>>,
}

impl FileSink {
    fn fail(&self, e: &std::io::Error) -> std::io::Error {
        let mut failed = self.failed.lock().unwrap_or_else(PoisonError::into_inner);
        if failed.is_none() {
            *failed = Some(std::io::Error::new(e.kind(), e.to_string()));
        }
        std::io::Error::new(e.kind(), e.to_string())
    }

    fn check(&self) -> std::io::Result<()> {
        match &*self.failed.lock().unwrap_or_else(PoisonError::into_inner) {
            Some(e) => Err(std::io::Error::new(e.kind(), e.to_string())),
            None => Ok(()),
        }
    }
}

impl Write for FileSink {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.check()?;
        match self.file.write(bytes) {
            Ok(n) => {
                self.position += n as u64;
                Ok(n)
            }
            Err(e) => Err(self.fail(&e)),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.check()?;
        self.file.flush().map_err(|e| self.fail(&e))
    }
}

impl Seek for FileSink {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        match to {
            SeekFrom::Current(0) => Ok(self.position),
            _ => Err(std::io::Error::new(
                std::io::ErrorKind::Unsupported,
                "the recording is written front to back",
            )),
        }
    }
}

type Handle = foxglove::McapWriterHandle<FileSink>;

/// An MCAP recording of one run (and its comparison robot's), streamed into a file; [`Recorder::finish`]
/// closes it (summary, indexes, footer) and reports the first write error, if any.
pub struct Recorder {
    context: Arc<Context>,
    handle: Handle,
    events: Arc<Channel<Log>>,
    failed: Arc<Mutex<Option<std::io::Error>>>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder").finish_non_exhaustive()
    }
}

impl Recorder {
    /// An empty recording written into `file` from its current position, zstd-compressed in chunks of
    /// about 1 MiB, each buffered until it is whole.
    ///
    /// # Errors
    /// [`RecordingError`] if the writer cannot start (its header cannot be written).
    pub fn new(file: File) -> Result<Self, RecordingError> {
        let context = Context::new();
        let options = McapWriteOptions::new()
            .compression(Some(McapCompression::Zstd))
            .disable_seeking(true);
        let failed = Arc::new(Mutex::new(None));
        let sink = FileSink {
            file: BufWriter::with_capacity(1 << 16, file),
            position: 0,
            failed: Arc::clone(&failed),
        };
        let handle = context
            .mcap_writer_with_options(options)
            .create(sink)
            .map_err(RecordingError::Writer)?;
        let events = Arc::new(context.channel_builder(topics::EVENTS).build::<Log>());
        let recorder = Self {
            context,
            handle,
            events,
            failed,
        };
        recorder.check()?;
        Ok(recorder)
    }

    /// The first write error so far, if any (the SDK's logging calls do not return one).
    ///
    /// # Errors
    /// [`RecordingError::Io`]: that error.
    pub fn check(&self) -> Result<(), RecordingError> {
        match &*self.failed.lock().unwrap_or_else(PoisonError::into_inner) {
            Some(e) => Err(RecordingError::Io(std::io::Error::new(
                e.kind(),
                e.to_string(),
            ))),
            None => Ok(()),
        }
    }

    /// Logs the scene that does not move, at t = 0.
    pub fn static_scene(&self, update: &SceneUpdate) {
        let channel = self
            .context
            .channel_builder(topics::STATIC_SCENE)
            .build::<SceneUpdate>();
        channel.log_with_time(update, 0u64);
    }

    /// The channels of one robot; `frames` name its frames and topics.
    pub fn track(&self, frames: RobotFrames, force_scale_n_per_m: f64) -> Track {
        let topic = |leaf: &str| format!("/{}/{leaf}", frames.prefix);
        let deck = if frames == scene::COMPARE {
            scene::DECK_COLORS[1]
        } else {
            scene::DECK_COLORS[0]
        };
        Track {
            frames,
            force_scale_n_per_m,
            deck,
            transforms: self
                .context
                .channel_builder(topic(topics::TRANSFORMS))
                .build(),
            scene: self.context.channel_builder(topic(topics::SCENE)).build(),
            trail: self.context.channel_builder(topic(topics::TRAIL)).build(),
            sample: self.context.channel_builder(topic(topics::SAMPLE)).build(),
            events: Arc::clone(&self.events),
            trail_line: TrailLine::default(),
            trail_due_s: 0.0,
            trail_pending: None,
            events_logged: 0,
        }
    }

    /// Logs a message on the events channel at `t_s`.
    pub fn log(&self, t_s: f64, level: log::Level, name: &str, message: String) {
        self.events
            .log_with_time(&log_message(t_s, level, name, message), scene::time_ns(t_s));
    }

    /// Adds a file to the recording (log and create time 0: two runs give the same bytes).
    ///
    /// # Errors
    /// [`RecordingError`] from the writer.
    pub fn attach(&self, name: &str, media_type: &str, data: &[u8]) -> Result<(), RecordingError> {
        self.handle
            .attach(&McapAttachment {
                log_time: 0,
                create_time: 0,
                name: name.into(),
                media_type: media_type.into(),
                data: Cow::Borrowed(data),
            })
            .map_err(|e| self.writer_error(e))
    }

    /// A writer error, or the write error beneath it.
    fn writer_error(&self, e: foxglove::FoxgloveError) -> RecordingError {
        match self.check() {
            Err(io) => io,
            Ok(()) => RecordingError::Writer(e),
        }
    }

    /// Adds a metadata record.
    ///
    /// # Errors
    /// [`RecordingError`] from the writer.
    pub fn metadata(
        &self,
        name: &str,
        values: BTreeMap<String, String>,
    ) -> Result<(), RecordingError> {
        self.handle
            .write_metadata(name, values)
            .map_err(|e| self.writer_error(e))
    }

    /// Ends the recording (summary, indexes, footer) and flushes the file.
    ///
    /// # Errors
    /// [`RecordingError`]: the first write error of the whole recording, or the writer's.
    pub fn finish(self) -> Result<(), RecordingError> {
        self.check()?;
        let Self {
            context,
            handle,
            events,
            failed,
        } = self;
        drop(events);
        let closed = handle.close();
        drop(context);
        let io_error = || {
            failed
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .take()
                .map(RecordingError::Io)
        };
        let mut sink = match closed {
            Ok(sink) => sink,
            Err(e) => return Err(io_error().unwrap_or(RecordingError::Writer(e))),
        };
        sink.flush().map_err(RecordingError::Io)?;
        io_error().map_or(Ok(()), Err)
    }
}

fn log_message(t_s: f64, level: log::Level, name: &str, message: String) -> Log {
    Log {
        timestamp: Some(scene::timestamp(t_s)),
        level: level as i32,
        message,
        name: name.into(),
        file: String::new(),
        line: 0,
    }
}

/// The channels of one robot and what its trail has travelled.
pub struct Track {
    frames: RobotFrames,
    force_scale_n_per_m: f64,
    deck: (u8, u8, u8),
    transforms: Channel<FrameTransforms>,
    scene: Channel<SceneUpdate>,
    trail: Channel<SceneUpdate>,
    sample: Channel<RobotSample>,
    events: Arc<Channel<Log>>,
    trail_line: TrailLine,
    /// The simulated time from which the next trail message is due.
    trail_due_s: f64,
    /// The time of the last sample when its trail has not been logged.
    trail_pending: Option<f64>,
    events_logged: usize,
}

impl std::fmt::Debug for Track {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Track")
            .field("frames", &self.frames)
            .finish_non_exhaustive()
    }
}

/// Most trail messages per simulated second (each carries the trail, so any one of them is a complete scene).
const TRAIL_HZ: f64 = 10.0;
/// Most bytes of trail points per simulated second, on average: a long trail is sent less often, so that the
/// recording grows linearly with the run (each message holds at most [`TRAIL_MAX_POINTS`]).
pub const TRAIL_POINT_BYTES_PER_S: f64 = 16_384.0;
/// Most bytes one trail point takes in a message (a `foxglove.Point3` of three doubles, with its key and length).
pub const TRAIL_POINT_BYTES: f64 = 30.0;
/// Most points of a trail message: the newest ones of the trail simplified to 2 mm.
pub const TRAIL_MAX_POINTS: usize = 2000;

impl Track {
    /// Logs one sample at its simulated time: frames, scene, the CSV row, the trail (10 times a second) and
    /// the events that fired since the last sample, each at its own instant.
    pub fn sample(&mut self, sim: &Simulation, s: &Snapshot) {
        let t_ns = scene::time_ns(s.t_s);
        let plant = sim.model().params();
        self.transforms
            .log_with_time(&scene::transforms(self.frames, s, plant), t_ns);
        self.scene.log_with_time(
            &scene::robot_scene(self.frames, s, plant, self.force_scale_n_per_m, self.deck),
            t_ns,
        );
        self.sample
            .log_with_time(&RobotSample::from_values(&csv::row_values(s)), t_ns);
        self.trail_line.push([s.pose.x, s.pose.y]);
        if s.t_s + 1e-9 >= self.trail_due_s {
            self.log_trail(s.t_s);
        } else {
            self.trail_pending = Some(s.t_s);
        }
        if let Some(last) = sim.last_event() {
            let events = sim.events();
            let dt_s = sim.dt_s();
            while self.events_logged <= last && self.events_logged < events.len() {
                let i = self.events_logged;
                let t_s = events[i].step as f64 * dt_s;
                let message =
                    log_message(t_s, log::Level::Info, self.frames.prefix, events[i].name(i));
                self.events.log_with_time(&message, scene::time_ns(t_s));
                self.events_logged += 1;
            }
        }
    }

    /// Logs the trail up to the last sample if its message is still due.
    pub fn finish(&mut self) {
        if let Some(t_s) = self.trail_pending.take() {
            self.log_trail(t_s);
        }
    }

    fn log_trail(&mut self, t_s: f64) {
        self.trail_pending = None;
        let points = self.trail_line.points();
        // Due again in a tenth of a second, or later for a long trail: at most TRAIL_POINT_BYTES_PER_S.
        let wait_s =
            (points.len() as f64 * TRAIL_POINT_BYTES / TRAIL_POINT_BYTES_PER_S).max(1.0 / TRAIL_HZ);
        self.trail_due_s = t_s + wait_s;
        self.trail.log_with_time(
            &scene::trail_scene(self.frames, t_s, &points),
            scene::time_ns(t_s),
        );
    }
}

/// A trail simplified as it grows, by the same greedy rule as [`mecanum_scene::polyline::simplify`] (a point is left
/// out while every point since the last kept one lies within 2 mm of the chord, up to 64 ahead), at O(64)
/// per point; the oldest kept points go beyond [`TRAIL_MAX_POINTS`].
#[derive(Debug, Default)]
struct TrailLine {
    kept: VecDeque<[f64; 2]>,
    /// Points after the last kept one.
    tail: Vec<[f64; 2]>,
}

const TRAIL_TOLERANCE_M: f64 = 0.002;
const TRAIL_LOOKAHEAD: usize = 64;

impl TrailLine {
    fn push(&mut self, p: [f64; 2]) {
        let Some(&anchor) = self.kept.back() else {
            self.kept.push_back(p);
            return;
        };
        let fits = self.tail.len() < TRAIL_LOOKAHEAD
            && self.tail.iter().all(|&q| {
                mecanum_scene::polyline::segment_distance(q, anchor, p) <= TRAIL_TOLERANCE_M
            });
        if !fits && let Some(&last) = self.tail.last() {
            self.kept.push_back(last);
            self.tail.clear();
            // Room for the newest point beside them.
            while self.kept.len() >= TRAIL_MAX_POINTS {
                self.kept.pop_front();
            }
        }
        self.tail.push(p);
    }

    /// The line so far: the kept points and the newest one (at most [`TRAIL_MAX_POINTS`]).
    fn points(&self) -> Vec<[f64; 2]> {
        let mut points: Vec<[f64; 2]> = self.kept.iter().copied().collect();
        points.extend(self.tail.last());
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_trail_keeps_its_ends_and_a_corner() {
        let mut line = TrailLine::default();
        for k in 0..=50 {
            line.push([f64::from(k) * 0.01, 0.0]);
        }
        for k in 1..=50 {
            line.push([0.5, f64::from(k) * 0.01]);
        }
        let points = line.points();
        assert_eq!(points.first(), Some(&[0.0, 0.0]));
        assert_eq!(points.last(), Some(&[0.5, 0.5]));
        assert!(points.contains(&[0.5, 0.0]), "{points:?}");
        assert!(points.len() <= 4, "{points:?}");
    }

    #[test]
    fn every_point_given_stays_within_the_tolerance_of_the_line() {
        let mut line = TrailLine::default();
        let given: Vec<[f64; 2]> = (0..2000)
            .map(|k| {
                let a = f64::from(k) * 0.003;
                [a.cos() * 2.0, a.sin() * 2.0]
            })
            .collect();
        for &p in &given {
            line.push(p);
        }
        let points = line.points();
        assert!(points.len() < given.len() / 10, "{}", points.len());
        for p in given {
            let nearest = points
                .windows(2)
                .map(|w| mecanum_scene::polyline::segment_distance(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest <= TRAIL_TOLERANCE_M + 1e-12, "{p:?}: {nearest}");
        }
    }
}
