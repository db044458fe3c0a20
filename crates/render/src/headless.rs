//! Headless `render`: runs the simulation and writes a PNG frame sequence with no window.
//!
//! Simulation and drawing run on the calling thread; PNG encoding and the atomic file writes run on worker
//! threads fed through a bounded queue, so memory stays flat however many frames are written.

use crate::context::{BackendChoice, ContextError, GpuContext};
use crate::limits::FrameLimits;
use crate::offscreen::{OFFSCREEN_FORMAT, OffscreenError, OffscreenTarget};
use crate::renderer::{DEPTH_FORMAT, Renderer};
use mecanum_core::exit::{Classify, ExitClass};
use mecanum_core::scenario::Scenario;
use mecanum_core::scenario::compare::Comparison;
use mecanum_core::sim::{Divergence, ParamError, Simulation, Snapshot};
use mecanum_io::interrupt::{self, Interrupted};
use mecanum_io::output::OutputError;
use mecanum_io::output::atomic;
use mecanum_io::output::dir::{Contents, OutputDir};
use mecanum_scene::camera::{Camera, CameraPreset, CameraRig};
use mecanum_scene::scene::{FrameScene, SceneOptions};
use mecanum_scene::world::{Horizon, World};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};

/// Everything `render` is asked to do.
#[derive(Debug, Clone)]
pub struct RenderOptions {
    /// Directory for the PNG frames and the manifest (none: no frames, only the video).
    pub out_dir: Option<PathBuf>,
    /// A video of the frames (MP4, WebM or GIF by extension).
    pub video: Option<PathBuf>,
    /// Frame size in pixels.
    pub size: (u32, u32),
    /// Frames per simulated second.
    pub fps: f64,
    /// First frame's time, s.
    pub start_s: f64,
    /// Last frame's time limit, s (`None`: the scenario's duration).
    pub end_s: Option<f64>,
    /// Camera.
    pub camera: CameraPreset,
    /// MSAA samples, 1 or 4.
    pub msaa: u32,
    /// Draw the HUD overlay.
    pub hud: bool,
    /// Backend choice.
    pub backend: BackendChoice,
    /// Allow writing into a non-empty directory.
    pub overwrite: bool,
    /// Scene drawing options.
    pub scene: SceneOptions,
    /// A second robot drawn beside the first.
    pub compare: Option<Comparison>,
}

/// Why rendering failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// An option is out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// No adapter or device.
    #[error(transparent)]
    Context(#[from] ContextError),
    /// Offscreen target or readback.
    #[error(transparent)]
    Offscreen(#[from] OffscreenError),
    /// The device refused to create the frame's resources (out of memory, or a limit not checked above), or
    /// reported an error while drawing.
    #[error("the graphics device refused the frame")]
    Device(#[source] wgpu::Error),
    /// A PNG worker thread ended without a result.
    #[error("a PNG worker thread stopped unexpectedly")]
    Worker,
    /// A signal ended the run.
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
    /// The video could not be written.
    #[error(transparent)]
    Video(#[from] mecanum_io::output::video::VideoError),
    /// Writing a frame or the manifest failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// PNG encoding of a frame failed.
    #[error("encoding {} failed", path.display())]
    Encode {
        /// The frame being encoded.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: mecanum_io::output::png::PngError,
    },
    /// The manifest could not be serialised.
    #[error("writing the manifest failed")]
    Manifest(#[source] serde_json::Error),
    /// The simulation diverged before the last frame.
    #[error("{0}; the frames before it were written")]
    Diverged(Divergence),
}

impl Classify for RenderError {
    fn exit_class(&self) -> ExitClass {
        match self {
            Self::Param(_) => ExitClass::Invalid,
            Self::Output(o) => o.exit_class(),
            Self::Video(v) => v.exit_class(),
            Self::Diverged(_) => ExitClass::Diverged,
            Self::Interrupted(i) => i.exit_class(),
            _ => ExitClass::Failure,
        }
    }
}

/// The version of `manifest.json`'s schema, its first field: CHANGELOG.md names every change of it.
pub const MANIFEST_SCHEMA_VERSION: u32 = 1;

/// What `render` writes beside its frames (`manifest.json`): the scenario as run, the frames' timing and look,
/// and the adapter that drew them.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RenderManifest {
    /// [`MANIFEST_SCHEMA_VERSION`] when written; 0 for a manifest written before the field existed.
    #[serde(default)]
    pub schema_version: u32,
    /// The scenario's short name.
    pub scenario: String,
    /// Its title.
    pub name: String,
    /// The scenario as run, every field.
    pub parameters: mecanum_core::scenario::schema::ScenarioFile,
    /// The projection box θ̂ is kept in.
    pub projection_box: ProjectionBox,
    /// Width and height, px.
    pub size: [u32; 2],
    /// Frames per simulated second.
    pub fps: f64,
    /// The first frame's time, s.
    pub start_s: f64,
    /// The last frame's time, s.
    pub end_s: f64,
    /// Frames written.
    pub frame_count: u64,
    /// Which simulated instant a frame shows.
    pub frame_time_rule: String,
    /// The camera preset.
    pub camera: String,
    /// Samples per pixel.
    pub msaa: u32,
    /// Whether the HUD is drawn.
    pub hud: bool,
    /// The second robot, when there is one.
    pub compare: Option<CompareManifest>,
    /// The adapter's name.
    pub adapter: String,
    /// The backend (Vulkan, GL).
    pub backend: String,
    /// This program's version.
    pub crate_version: String,
}

/// The corners of the projection box, one entry per θ̂ᵢ.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProjectionBox {
    /// Lower corner.
    pub theta_min: Vec<f64>,
    /// Upper corner.
    pub theta_max: Vec<f64>,
}

/// The second robot of a render.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CompareManifest {
    /// What it is.
    pub label: String,
    /// Its scenario, every field.
    pub parameters: mecanum_core::scenario::schema::ScenarioFile,
}

impl RenderManifest {
    /// The file's bytes: pretty JSON and a line break.
    ///
    /// # Errors
    /// Serialisation (not expected).
    pub fn to_bytes(&self) -> Result<Vec<u8>, serde_json::Error> {
        let mut bytes = serde_json::to_vec_pretty(self)?;
        bytes.push(b'\n');
        Ok(bytes)
    }
}

/// The most frames one render writes.
pub const MAX_FRAMES: u64 = 1_000_000;

/// What a finished render reports.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSummary {
    /// Frames written.
    pub frames: u64,
    /// Adapter name and backend.
    pub adapter: String,
    /// Wall-clock seconds for the whole render.
    pub wall_s: f64,
}

/// The frame times: frame k at T0 + k/fps, up to T1 inclusive.
///
/// # Errors
/// fps not positive, T0 negative, T1 < T0, or T1 beyond the duration.
pub fn frame_count(fps: f64, start_s: f64, end_s: f64, duration_s: f64) -> Result<u64, ParamError> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(ParamError::new(
            "--fps",
            fps,
            "must be a positive number of frames per simulated second",
        ));
    }
    if !(start_s.is_finite() && (0.0..=duration_s).contains(&start_s)) {
        return Err(ParamError::new(
            "--start",
            start_s,
            format!("must lie between 0 and the scenario's duration {duration_s} s"),
        ));
    }
    if !(end_s.is_finite() && end_s >= start_s && end_s <= duration_s) {
        return Err(ParamError::new(
            "--end",
            end_s,
            format!(
                "must lie between --start = {start_s} s and the scenario's duration {duration_s} s"
            ),
        ));
    }
    let frames = ((end_s - start_s) * fps + 1e-9).floor() + 1.0;
    if !(frames.is_finite() && frames <= MAX_FRAMES as f64) {
        let span_s = end_s - start_s;
        let largest = if span_s > 0.0 {
            format!(
                "; from --start {} s to --end {} s the largest --fps is {}",
                mecanum_core::text::number(start_s),
                mecanum_core::text::number(end_s),
                mecanum_core::text::number(((MAX_FRAMES - 1) as f64 / span_s).floor())
            )
        } else {
            String::new()
        };
        return Err(ParamError::new(
            "--fps",
            fps,
            format!("gives more than {MAX_FRAMES} frames{largest}"),
        ));
    }
    Ok(frames as u64)
}

/// A GPU, a renderer, an offscreen target and (optionally) the HUD: draws [`FrameScene`]s to RGB8 buffers.
pub struct FrameRenderer {
    gpu: GpuContext,
    renderer: Renderer,
    target: OffscreenTarget,
    hud: Option<crate::hud::Hud>,
}

impl FrameRenderer {
    /// Creates the context and target.
    ///
    /// # Errors
    /// No adapter, or a size beyond the adapter's limit.
    pub fn new(
        backend: BackendChoice,
        size: (u32, u32),
        msaa: u32,
        hud: bool,
    ) -> Result<Self, RenderError> {
        let gpu = GpuContext::headless(backend)?;
        FrameLimits::of(&gpu.adapter, &gpu.device, OFFSCREEN_FORMAT, DEPTH_FORMAT)
            .check(size, msaa)?;
        let out_of_memory = gpu.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let invalid = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let target = OffscreenTarget::new(&gpu.device, size.0, size.1)?;
        let renderer = Renderer::new(&gpu.device, &gpu.queue, OFFSCREEN_FORMAT, msaa);
        let hud = hud.then(|| crate::hud::Hud::new(&gpu.device, &gpu.queue, OFFSCREEN_FORMAT));
        let refused =
            pollster::block_on(invalid.pop()).or_else(|| pollster::block_on(out_of_memory.pop()));
        if let Some(error) = refused {
            return Err(RenderError::Device(error));
        }
        Ok(Self {
            gpu,
            renderer,
            target,
            hud,
        })
    }

    /// The GPU context.
    pub fn gpu(&self) -> &GpuContext {
        &self.gpu
    }

    /// Frame size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.target.size()
    }

    /// Draws `scene` (and the HUD, if enabled) and reads it back as RGB8 rows, top first.
    ///
    /// # Errors
    /// A failed readback, or an error the device reported while drawing.
    pub fn draw(&mut self, scene: &FrameScene) -> Result<Vec<u8>, RenderError> {
        let device = &self.gpu.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        self.renderer
            .render(&mut encoder, self.target.view(), self.target.size(), scene);
        if let Some(hud) = self.hud.as_mut() {
            hud.render(&mut encoder, self.target.view(), self.target.size(), scene);
        }
        self.target.record_copy(&mut encoder);
        self.gpu.queue.submit([encoder.finish()]);
        let rgb = self.target.read_rgb(device)?;
        match self.gpu.take_error() {
            Some(error) => Err(RenderError::Device(error)),
            None => Ok(rgb),
        }
    }
}

/// Runs the simulation forward to frame times and builds each frame's scene (trail, wheel spin, camera).
pub struct SceneRunner {
    sim: Simulation,
    /// The second robot's simulation and name.
    second: Option<(Simulation, String)>,
    world: World,
    rig: CameraRig,
    last_frame_t: Option<f64>,
}

impl SceneRunner {
    /// Starts at t = 0.
    ///
    /// # Errors
    /// An invalid scenario configuration.
    pub fn new(
        scenario: &Scenario,
        camera: CameraPreset,
        options: SceneOptions,
        compare: Option<&Comparison>,
    ) -> Result<Self, ParamError> {
        let sim = Simulation::new(scenario.config.clone())?;
        let mut world = World::new(scenario, options, Horizon::Scenario);
        world.record(&sim.snapshot(), scenario.config.plant.wheel_radius_m);
        let second = match compare {
            Some(c) => {
                let second = Simulation::new(c.scenario.config.clone())?;
                world.record_second(&second.snapshot(), c.scenario.config.plant.wheel_radius_m);
                Some((second, c.label.clone()))
            }
            None => None,
        };
        Ok(Self {
            sim,
            second,
            world,
            rig: CameraRig::new(camera),
            last_frame_t: None,
        })
    }

    /// Steps to the step nearest `t_s` (never backwards), recording the world at every step.
    ///
    /// # Errors
    /// [`Divergence`] if the state blows up on the way.
    pub fn advance_to(&mut self, t_s: f64) -> Result<Snapshot, Divergence> {
        let step = (t_s / self.sim.dt_s()).round().max(0.0) as u64;
        let radius = self.sim.model().params().wheel_radius_m;
        while self.sim.step_count() < step {
            let before = self.sim.last_event();
            self.sim.step()?;
            let snapshot = self.sim.snapshot();
            self.world.record(&snapshot, radius);
            if let Some(i) = self.sim.last_event()
                && before != Some(i)
            {
                let event = &self.sim.events()[i];
                self.world.mark_event(&snapshot, event, event.name(i));
            }
        }
        if let Some((second, _)) = &mut self.second {
            let radius = second.model().params().wheel_radius_m;
            // The second robot stops where it diverges; the first goes on.
            while second.step_count() < step && second.step().is_ok() {
                self.world.record_second(&second.snapshot(), radius);
            }
        }
        Ok(self.sim.snapshot())
    }

    /// The scene for `snapshot`, with the camera rig advanced to its time (or `camera` if given).
    pub fn scene(&mut self, snapshot: &Snapshot, camera: Option<Camera>) -> FrameScene {
        let plant = self.sim.model().params().clone();
        let (target_point, heading) = self.world.camera_target(snapshot, plant.slope_rad);
        let frame_dt = self
            .last_frame_t
            .map_or(0.0, |last| (snapshot.t_s - last) as f32);
        self.last_frame_t = Some(snapshot.t_s);
        let rig_camera = self.rig.update(target_point, heading, frame_dt);
        let second = self
            .second
            .as_ref()
            .map(|(sim, label)| (sim.snapshot(), sim.model().params().clone(), label.as_str()));
        let last_event = snapshot.last_event.map(|i| {
            let event = &self.sim.events()[i];
            (event.name(i), event.step as f64 * self.sim.dt_s())
        });
        self.world.frame(
            snapshot,
            &plant,
            camera.unwrap_or(rig_camera),
            second.as_ref().map(|(s, p, l)| (s, p, *l)),
            last_event.as_ref().map(|(name, t)| (name.as_str(), *t)),
        )
    }
}

struct EncodeJob {
    path: PathBuf,
    rgb: Vec<u8>,
    size: (u32, u32),
}

/// Encodes and writes frames until the queue closes or `stop` is set; on an error it sets `stop`, so the
/// other worker and the frame loop end too.
fn encode_worker(
    jobs: Arc<Mutex<mpsc::Receiver<EncodeJob>>>,
    stop: Arc<AtomicBool>,
) -> Result<(), RenderError> {
    loop {
        let job = {
            let guard = jobs
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            guard.recv()
        };
        let Ok(job) = job else {
            return Ok(());
        };
        if stop.load(Ordering::Relaxed) {
            return Ok(());
        }
        let written = mecanum_io::output::png::encode_rgb(&job.rgb, job.size.0, job.size.1)
            .map_err(|source| RenderError::Encode {
                path: job.path.clone(),
                source,
            })
            .and_then(|png| Ok(atomic::write_bytes("--out", &job.path, &png)?));
        if let Err(e) = written {
            stop.store(true, Ordering::Relaxed);
            return Err(e);
        }
    }
}

/// `frame_NNNNNN.png`'s number, for any file name this tool writes frames under.
fn frame_number(name: &str) -> Option<u64> {
    let digits = name.strip_prefix("frame_")?.strip_suffix(".png")?;
    if digits.len() >= 6 && digits.bytes().all(|b| b.is_ascii_digit()) {
        digits.parse().ok()
    } else {
        None
    }
}

/// Before a run into a directory that may hold an earlier one: its manifest goes first (the directory no longer
/// claims to be a finished render), then every frame this run will not write, so that when the new manifest is
/// written the directory holds exactly its frames.
fn remove_previous_render(dir: &OutputDir, frames: u64) -> Result<(), OutputError> {
    let manifest = dir.join("manifest.json");
    match std::fs::remove_file(&manifest) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(OutputError::io(&manifest, e)),
    }
    let entries = std::fs::read_dir(dir.path()).map_err(|e| OutputError::io(dir.path(), e))?;
    for entry in entries {
        let entry = entry.map_err(|e| OutputError::io(dir.path(), e))?;
        let stale = frame_number(&entry.file_name().to_string_lossy()).is_some_and(|k| k >= frames);
        if stale {
            std::fs::remove_file(entry.path()).map_err(|e| OutputError::io(&entry.path(), e))?;
        }
    }
    Ok(())
}

/// Renders the frames and the manifest. `progress(done, total)` is called after each frame is queued.
///
/// Everything the user can get wrong (options, frame size against the adapter's limits, the output directory
/// and its lock) is checked before the first frame is drawn.
///
/// # Errors
/// Any [`RenderError`]; frames already written stay (each is whole), the manifest is written only on success.
pub fn render(
    scenario: &Scenario,
    options: &RenderOptions,
    mut progress: impl FnMut(u64, u64),
) -> Result<RenderSummary, RenderError> {
    let started = std::time::Instant::now();
    let end_s = options.end_s.unwrap_or(scenario.duration_s);
    let frames = frame_count(options.fps, options.start_s, end_s, scenario.duration_s)?;
    crate::limits::check_msaa(options.msaa)?;
    if options.size.0 == 0 || options.size.1 == 0 {
        return Err(ParamError::new(
            "--size",
            format!("{}x{}", options.size.0, options.size.1),
            "width and height must be positive",
        )
        .into());
    }
    if let Some(video) = &options.video {
        mecanum_io::output::video::VideoFormat::of("--video", video)?;
        mecanum_io::output::video::check_ffmpeg("--video")?;
        if let mecanum_io::output::target::Target::Replace(path) =
            atomic::check_target("--video", video)?
        {
            // What a killed render left beside the video (its temporary file) goes now.
            atomic::remove_stale_temporaries(&mecanum_io::output::target::parent_dir(&path))?;
        }
    }
    // The video is held from here to the end of the run: a second render naming it is refused at once.
    let _video_held = match &options.video {
        Some(video) => {
            mecanum_io::output::lock::OutputLocks::take(&[("--video", video.as_path())])?
        }
        None => mecanum_io::output::lock::OutputLocks::default(),
    };
    let mut frame_renderer =
        FrameRenderer::new(options.backend, options.size, options.msaa, options.hud)?;
    let dir = match &options.out_dir {
        Some(out_dir) => {
            let dir = OutputDir::claim(
                "--out",
                out_dir,
                Contents::EmptyUnless {
                    overwrite: options.overwrite,
                },
            )?;
            remove_previous_render(&dir, frames)?;
            Some(dir)
        }
        None => None,
    };
    let mut video = match &options.video {
        Some(path) => {
            let writer = mecanum_io::output::video::VideoWriter::start(
                "--video",
                path,
                options.size,
                options.fps,
            )?;
            if writer.video_size != options.size {
                log::info!(
                    "--video: {}x{} padded to {}x{} (H.264 and VP9 need even sides)",
                    options.size.0,
                    options.size.1,
                    writer.video_size.0,
                    writer.video_size.1
                );
            }
            Some(writer)
        }
        None => None,
    };
    let mut runner = SceneRunner::new(
        scenario,
        options.camera,
        options.scene,
        options.compare.as_ref(),
    )?;

    let stop = Arc::new(AtomicBool::new(false));
    let (sender, receiver) = mpsc::sync_channel::<EncodeJob>(3);
    let receiver = Arc::new(Mutex::new(receiver));
    let workers: Vec<_> = (0..2)
        .map(|_| {
            let jobs = receiver.clone();
            let stop = stop.clone();
            std::thread::spawn(move || encode_worker(jobs, stop))
        })
        .collect();
    // Only the workers hold the receiver: when both have stopped, a send fails instead of blocking.
    drop(receiver);
    let mut failure: Option<RenderError> = None;
    for k in 0..frames {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        if let Err(e) = interrupt::check() {
            failure = Some(e.into());
            break;
        }
        let t = options.start_s + k as f64 / options.fps;
        let snapshot = match runner.advance_to(t) {
            Ok(snapshot) => snapshot,
            Err(d) => {
                failure = Some(RenderError::Diverged(d));
                break;
            }
        };
        let scene = runner.scene(&snapshot, None);
        let rgb = match frame_renderer.draw(&scene) {
            Ok(rgb) => rgb,
            Err(e) => {
                failure = Some(e);
                break;
            }
        };
        if let Some(writer) = video.as_mut()
            && let Err(e) = writer.push(&rgb)
        {
            failure = video.take().map(|w| RenderError::Video(w.explain(e)));
            break;
        }
        if let Some(dir) = &dir {
            let job = EncodeJob {
                path: dir.join(&format!("frame_{k:06}.png")),
                rgb,
                size: frame_renderer.size(),
            };
            if sender.send(job).is_err() {
                // Both workers stopped on an error; collect it below.
                break;
            }
        }
        progress(k + 1, frames);
    }
    if failure.is_some() {
        stop.store(true, Ordering::Relaxed);
    }
    drop(sender);
    let mut worker_failure = None;
    for worker in workers {
        match worker.join() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => worker_failure = worker_failure.or(Some(e)),
            Err(_) => worker_failure = worker_failure.or(Some(RenderError::Worker)),
        }
    }
    // A write error explains a stop better than the interrupt or divergence noticed after it.
    if let Some(e) = worker_failure.or(failure) {
        return Err(e);
    }
    interrupt::check()?;
    if let Some(writer) = video.take() {
        writer.finish()?;
    }
    let Some(dir) = dir else {
        return Ok(RenderSummary {
            frames,
            adapter: frame_renderer.gpu().adapter_description(),
            wall_s: started.elapsed().as_secs_f64(),
        });
    };
    let manifest = RenderManifest {
        schema_version: MANIFEST_SCHEMA_VERSION,
        scenario: scenario.slug.clone(),
        name: scenario.file.name.clone(),
        parameters: scenario.file.clone(),
        projection_box: ProjectionBox {
            theta_min: scenario.config.controller.theta_min.as_slice().to_vec(),
            theta_max: scenario.config.controller.theta_max.as_slice().to_vec(),
        },
        size: [options.size.0, options.size.1],
        fps: options.fps,
        start_s: options.start_s,
        end_s,
        frame_count: frames,
        frame_time_rule:
            "frame k shows the simulation at T0 + k/fps, rounded to the nearest step of sim.dt"
                .to_string(),
        camera: format!("{:?}", options.camera),
        msaa: options.msaa,
        hud: options.hud,
        compare: options.compare.as_ref().map(|c| CompareManifest {
            label: c.label.clone(),
            parameters: c.scenario.file.clone(),
        }),
        adapter: frame_renderer.gpu().adapter.get_info().name,
        backend: frame_renderer.gpu().backend_name(),
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
    };
    let manifest_path = dir.join("manifest.json");
    let bytes = manifest.to_bytes().map_err(RenderError::Manifest)?;
    atomic::write_bytes("--out", &manifest_path, &bytes)?;
    Ok(RenderSummary {
        frames,
        adapter: frame_renderer.gpu().adapter_description(),
        wall_s: started.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_numbers_are_read_from_this_tools_names_only() {
        assert_eq!(frame_number("frame_000012.png"), Some(12));
        assert_eq!(frame_number("frame_1234567.png"), Some(1_234_567));
        assert_eq!(frame_number("frame_12.png"), None);
        assert_eq!(frame_number("frame_00001x.png"), None);
        assert_eq!(frame_number("notes.txt"), None);
    }

    #[test]
    fn frame_count_is_capped() {
        assert_eq!(frame_count(30.0, 0.0, 1.0, 40.0).expect("ok"), 31);
        assert_eq!(frame_count(1e300, 1.0, 1.0, 40.0).expect("one frame"), 1);
        for fps in [1e300, 1e19, 25_000.0] {
            let err = frame_count(fps, 0.0, 40.0, 40.0).expect_err("too many");
            assert!(err.to_string().contains("1000000 frames"), "{err}");
            assert!(err.to_string().contains("largest --fps is 24999"), "{err}");
        }
    }
}
