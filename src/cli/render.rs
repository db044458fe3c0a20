//! `mecanum-mrac render`: the 3D scene as PNG frames and/or a video, without a window.

use super::{CompareArgs, Outcome, ScenarioArgs, display, parse_msaa, parse_size};
use clap::Args;
use mecanum_mrac::headless::{self, RenderOptions};
use mecanum_mrac::render::camera::CameraPreset;
use mecanum_mrac::render::context::BackendChoice;
use mecanum_mrac::render::scene::SceneOptions;
use mecanum_mrac::sim::ParamError;
use std::path::PathBuf;

/// `--force-scale`, N per m of arrow: from 1 m of arrow per 0.01 N to 1 cm per 10 kN.
const FORCE_SCALE_RANGE: std::ops::RangeInclusive<f64> = 0.01..=1e6;

/// `render`'s arguments.
#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    compare: CompareArgs,
    /// Directory for frame_000000.png, … and manifest.json (created with its parents if missing; must be empty
    /// unless --overwrite; locked while the render runs). Optional with --video.
    #[arg(long, short = 'o', required_unless_present = "video")]
    out: Option<PathBuf>,
    /// Also (or only) write the frames as a video: .mp4 (H.264), .webm (VP9) or .gif, through ffmpeg.
    #[arg(long)]
    video: Option<PathBuf>,
    /// Frame size WIDTHxHEIGHT in pixels.
    #[arg(long, default_value = "1280x720", allow_hyphen_values = true)]
    size: String,
    /// Frames per simulated second: frame k shows t = start + k/fps (at most 1,000,000 frames).
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    fps: f64,
    /// Time of the first frame, s.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    start: f64,
    /// Time of the last frame at most, s (default: the scenario's duration).
    #[arg(long, allow_negative_numbers = true)]
    end: Option<f64>,
    /// Camera: default, chase, top, side, or AZIMUTH_DEG,ELEVATION_DEG,DISTANCE_M.
    #[arg(long, default_value = "default", allow_hyphen_values = true)]
    camera: String,
    /// Multisample anti-aliasing: 1 or 4.
    #[arg(long, default_value = "4", allow_hyphen_values = true)]
    msaa: String,
    /// Draw the HUD (time, slope, CoG true and estimated, errors, arrow legend).
    #[arg(long)]
    hud: bool,
    /// Graphics backend: auto (WGPU_BACKEND, else Vulkan, then GL), vulkan or gl.
    #[arg(long, default_value = "auto")]
    backend: String,
    /// Write into a non-empty output directory (frames of an earlier render beyond this one's are removed).
    #[arg(long)]
    overwrite: bool,
    /// Force arrow scale, newtons per metre of arrow (27: paper-slope's largest steady force is 0.5 m).
    #[arg(long, default_value_t = f64::from(mecanum_mrac::render::scene::DEFAULT_FORCE_SCALE_N_PER_M), allow_negative_numbers = true)]
    force_scale: f64,
    /// Also draw the downhill gravity component m·g·sin α at the CoG.
    #[arg(long)]
    gravity_arrow: bool,
}

/// Runs `render`.
///
/// # Errors
/// Bad input, no adapter, a file error, ffmpeg, a signal, a divergence.
pub fn exec(args: &RenderArgs) -> Outcome {
    let scenario = args.scenario.load()?;
    let compare = args.compare.resolve(&scenario)?;
    let size = parse_size(&args.size)?;
    let camera = CameraPreset::parse(&args.camera)?;
    let backend = BackendChoice::parse(&args.backend)?;
    let msaa = parse_msaa(&args.msaa, false)?.unwrap_or(4);
    // Checked as typed (f64), before the renderer's f32 could turn 1e-300 into 0 or 1e300 into inf.
    if !(FORCE_SCALE_RANGE.contains(&args.force_scale)) {
        return Err(ParamError::new(
            "--force-scale",
            args.force_scale,
            format!(
                "must be between {} and {} N per m of arrow",
                FORCE_SCALE_RANGE.start(),
                FORCE_SCALE_RANGE.end()
            ),
        )
        .into());
    }
    let options = RenderOptions {
        out_dir: args.out.clone(),
        video: args.video.clone(),
        size,
        fps: args.fps,
        start_s: args.start,
        end_s: args.end,
        camera,
        msaa,
        hud: args.hud,
        backend,
        overwrite: args.overwrite,
        scene: SceneOptions {
            force_scale_n_per_m: args.force_scale as f32,
            show_gravity: args.gravity_arrow,
            ..SceneOptions::default()
        },
        compare,
    };
    let bar = super::progress_bar("frames", 40);
    let result = headless::render(&scenario, &options, |done, total| {
        if let Some(bar) = &bar {
            bar.set_length(total);
            bar.set_position(done);
        }
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let summary = result?;
    let wrote: Vec<String> = args
        .out
        .iter()
        .chain(&args.video)
        .map(|p| display(p))
        .collect();
    eprintln!(
        "wrote {} frames to {} in {:.2} s ({:.1} frames/s) on {}",
        summary.frames,
        wrote.join(" and "),
        summary.wall_s,
        summary.frames as f64 / summary.wall_s.max(1e-9),
        summary.adapter
    );
    Ok(())
}
