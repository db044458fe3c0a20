//! `render` and `video`: frames from the headless renderer `render` uses (its scene runner and frame
//! renderer, Mesa's software adapters where there is no GPU), and videos through `render --video`'s path.

use crate::detach::detached;
use crate::errors;
use crate::scenario::PyScenario;
use mecanum_core::scenario::compare::Comparison;
use mecanum_io::interrupt;
use mecanum_render::context::BackendChoice;
use mecanum_render::headless::{self, FrameRenderer, RenderError, RenderOptions, SceneRunner};
use mecanum_scene::camera::CameraPreset;
use mecanum_scene::scene::SceneOptions;
use numpy::{PyArray1, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use std::path::PathBuf;

/// The choices `render` parses from its flags, parsed the same way.
struct Look {
    camera: CameraPreset,
    backend: BackendChoice,
    msaa: u32,
    compare: Option<Comparison>,
}

fn look(
    scenario: &PyScenario,
    camera: &str,
    backend: &str,
    msaa: u32,
    compare: Option<Vec<String>>,
) -> PyResult<Look> {
    let camera = CameraPreset::parse(camera).map_err(|e| errors::param(&e))?;
    let backend = BackendChoice::parse(backend).map_err(|e| errors::param(&e))?;
    if msaa != 1 && msaa != 4 {
        return Err(errors::ParamError::new_err(format!(
            "msaa = {msaa}: must be 1 or 4"
        )));
    }
    let compare = compare
        .map(|sets| {
            let settings = sets
                .iter()
                .map(|s| mecanum_core::scenario::Setting::parse("compare", s))
                .collect::<Result<Vec<_>, _>>()?;
            scenario.scenario.comparison(&settings)
        })
        .transpose()
        .map_err(|e| errors::scenario(&e))?;
    Ok(Look {
        camera,
        backend,
        msaa,
        compare,
    })
}

/// Frames of `scenario` at `times_s` (s, non-decreasing, within the scenario), each a `uint8` array of shape
/// (height, width, 4), RGBA with alpha 255, top row first. The camera follows the robot from frame to frame
/// as in `render` (so the same times give the same pictures as `render --fps`).
#[pyfunction]
#[pyo3(signature = (scenario, times_s, size = (1280, 720), hud = false, camera = "default", compare = None, msaa = 4, backend = "auto"))]
#[allow(clippy::too_many_arguments)]
pub fn render<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    times_s: Vec<f64>,
    size: (u32, u32),
    hud: bool,
    camera: &str,
    compare: Option<Vec<String>>,
    msaa: u32,
    backend: &str,
) -> PyResult<Vec<Bound<'py, PyArray3<u8>>>> {
    let look = look(scenario, camera, backend, msaa, compare)?;
    let duration_s = scenario.scenario.duration_s;
    let mut last = 0.0_f64;
    for (i, &t) in times_s.iter().enumerate() {
        if !(t.is_finite() && (0.0..=duration_s).contains(&t) && t >= last) {
            return Err(errors::ParamError::new_err(format!(
                "times_s[{i}] = {t}: must be between 0 and the scenario's duration {duration_s} s and not before \
                 the time before it"
            )));
        }
        last = t;
    }
    if size.0 == 0 || size.1 == 0 {
        return Err(errors::ParamError::new_err(format!(
            "size = ({}, {}): both sides must be at least 1 pixel",
            size.0, size.1
        )));
    }
    let scenario = &scenario.scenario;
    let frames = detached(py, || -> Result<Vec<Vec<u8>>, RenderError> {
        let mut frame_renderer = FrameRenderer::new(look.backend, size, look.msaa, hud)?;
        let options = SceneOptions::default();
        let mut runner = SceneRunner::new(scenario, look.camera, options, look.compare.as_ref())?;
        let mut frames = Vec::with_capacity(times_s.len());
        for &t in &times_s {
            interrupt::check()?;
            let snapshot = runner.advance_to(t).map_err(RenderError::Diverged)?;
            let scene = runner.scene(&snapshot, None);
            let rgb = frame_renderer.draw(&scene)?;
            let rgba: Vec<u8> = rgb
                .chunks_exact(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect();
            frames.push(rgba);
        }
        Ok(frames)
    })?
    .map_err(|e| errors::render(&e))?;
    let (width, height) = (size.0 as usize, size.1 as usize);
    frames
        .into_iter()
        .map(|rgba| PyArray1::from_vec(py, rgba).reshape([height, width, 4]))
        .collect()
}

/// Writes a video of `scenario` to `path` (MP4, WebM or GIF by its extension) through `render --video`'s
/// path: frames at `start_s + k / fps` up to `end_s` (None: the scenario's end), encoded by ffmpeg; the file
/// appears whole or not at all. Returns the number of frames.
#[pyfunction]
#[pyo3(signature = (scenario, path, fps = 30.0, start_s = 0.0, end_s = None, size = (1280, 720), hud = false, camera = "default", compare = None, msaa = 4, backend = "auto"))]
#[allow(clippy::too_many_arguments)]
pub fn video(
    py: Python<'_>,
    scenario: &PyScenario,
    path: PathBuf,
    fps: f64,
    start_s: f64,
    end_s: Option<f64>,
    size: (u32, u32),
    hud: bool,
    camera: &str,
    compare: Option<Vec<String>>,
    msaa: u32,
    backend: &str,
) -> PyResult<u64> {
    let look = look(scenario, camera, backend, msaa, compare)?;
    let options = RenderOptions {
        out_dir: None,
        video: Some(path),
        size,
        fps,
        start_s,
        end_s,
        camera: look.camera,
        msaa: look.msaa,
        hud,
        backend: look.backend,
        overwrite: false,
        scene: SceneOptions::default(),
        compare: look.compare,
    };
    let scenario = &scenario.scenario;
    let summary = detached(py, || headless::render(scenario, &options, |_, _| {}))?
        .map_err(|e| errors::render(&e))?;
    Ok(summary.frames)
}
