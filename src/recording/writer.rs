//! The recording being written: one Foxglove context of its own (so that two recordings in one process never
//! share channels), its channels, and the MCAP file held in memory until it is finished.

use super::sample::RobotSample;
use super::scene::{self, RobotFrames};
use super::topics;
use crate::output::csv;
use crate::sim::{Simulation, Snapshot};
use foxglove::schemas::{FrameTransforms, Log, SceneUpdate, log};
use foxglove::{Channel, Context, McapAttachment, McapCompression, McapWriteOptions};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Cursor;
use std::sync::Arc;

/// Why a recording could not be made.
#[derive(Debug, thiserror::Error)]
#[error("writing the MCAP recording failed")]
pub struct RecordingError(#[source] foxglove::FoxgloveError);

type Handle = foxglove::McapWriterHandle<Cursor<Vec<u8>>>;

/// An MCAP recording of one run (and its comparison robot's), built in memory; [`Recorder::finish`] hands the
/// file's bytes over, so that they go to disk the way every other output does (atomically).
pub struct Recorder {
    context: Arc<Context>,
    handle: Handle,
    events: Arc<Channel<Log>>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder").finish_non_exhaustive()
    }
}

impl Recorder {
    /// An empty recording, zstd-compressed in chunks.
    ///
    /// # Errors
    /// [`RecordingError`] if the writer cannot start (not expected: it writes into memory).
    pub fn new() -> Result<Self, RecordingError> {
        let context = Context::new();
        let options = McapWriteOptions::new().compression(Some(McapCompression::Zstd));
        let handle = context
            .mcap_writer_with_options(options)
            .create(Cursor::new(Vec::new()))
            .map_err(RecordingError)?;
        let events = Arc::new(context.channel_builder(topics::EVENTS).build::<Log>());
        Ok(Self {
            context,
            handle,
            events,
        })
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
            trail_tick: None,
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
            .map_err(RecordingError)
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
            .map_err(RecordingError)
    }

    /// Ends the recording (summary, indexes, footer) and returns the file.
    ///
    /// # Errors
    /// [`RecordingError`] from the writer.
    pub fn finish(self) -> Result<Vec<u8>, RecordingError> {
        let Self {
            context,
            handle,
            events,
        } = self;
        drop(events);
        let bytes = handle.close().map_err(RecordingError)?.into_inner();
        drop(context);
        Ok(bytes)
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
    /// The tenth of a second of the last trail message.
    trail_tick: Option<u64>,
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

/// Trail messages per simulated second (each carries the whole trail, so any one of them is a complete scene).
const TRAIL_HZ: f64 = 10.0;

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
        let tick = (s.t_s * TRAIL_HZ + 1e-6).floor() as u64;
        if self.trail_tick != Some(tick) {
            self.trail_tick = Some(tick);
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
        self.trail.log_with_time(
            &scene::trail_scene(self.frames, t_s, &points),
            scene::time_ns(t_s),
        );
    }
}

/// A trail simplified as it grows, by the same greedy rule as [`crate::polyline::simplify`] (a point is left
/// out while every point since the last kept one lies within 2 mm of the chord, up to 64 ahead), at O(64)
/// per point.
#[derive(Debug, Default)]
struct TrailLine {
    kept: Vec<[f64; 2]>,
    /// Points after the last kept one.
    tail: Vec<[f64; 2]>,
}

const TRAIL_TOLERANCE_M: f64 = 0.002;
const TRAIL_LOOKAHEAD: usize = 64;

impl TrailLine {
    fn push(&mut self, p: [f64; 2]) {
        let Some(&anchor) = self.kept.last() else {
            self.kept.push(p);
            return;
        };
        let fits = self.tail.len() < TRAIL_LOOKAHEAD
            && self
                .tail
                .iter()
                .all(|&q| crate::polyline::segment_distance(q, anchor, p) <= TRAIL_TOLERANCE_M);
        if !fits && let Some(&last) = self.tail.last() {
            self.kept.push(last);
            self.tail.clear();
        }
        self.tail.push(p);
    }

    /// The line so far: the kept points and the newest one.
    fn points(&self) -> Vec<[f64; 2]> {
        let mut points = self.kept.clone();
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
                .map(|w| crate::polyline::segment_distance(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest <= TRAIL_TOLERANCE_M + 1e-12, "{p:?}: {nearest}");
        }
    }
}
