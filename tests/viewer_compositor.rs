//! The viewer's frame compositor with damage tracking against the same compositor painting every frame whole,
//! offscreen on the software adapters CI installs (each backend in `MECANUM_RENDER_BACKENDS`, default
//! `vulkan,gl`; a missing adapter fails the test). While the simulation runs, plots fill, the help window opens
//! and closes, the pointer hovers a plot and a plot panel is hidden, both must show the same pixels every frame;
//! and a frame in which only the time (label, timeline, scene) changed must paint far less than the whole window.
//! The scene legend is UI drawn over the scene, so it is painted again with every scene frame: the savings are
//! checked without it (what the panels cost) and, looser, with it (the default). Paused, the same script must
//! keep what is drawn over the still scene.

mod common;

use egui::{Event, Pos2, RawInput, Rect, pos2, vec2};
use mecanum_mrac::render::context::{BackendChoice, GpuContext};
use mecanum_mrac::viewer::compositor::{Compositor, FrameStats, UiFrame, scene_pixels};
use mecanum_mrac::viewer::state::ViewerState;
use mecanum_mrac::viewer::style::apply_style;
use std::path::PathBuf;
use std::time::Duration;

const FRAMES: usize = 36;
/// The frame at which the script opens the help window.
const HELP_OPENS: usize = 6;
/// The last frame the script does anything in.
const LAST_SCRIPTED: usize = 20;
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What the user does before frame `frame`: the input events to send, and changes made as the UI would.
fn script(frame: usize, state: &mut ViewerState, size_points: egui::Vec2) -> Vec<Event> {
    match frame {
        HELP_OPENS => {
            state.panes.show_help = true;
            Vec::new()
        }
        // Over the first plot (bottom left of the central area): a hover crosshair and its label.
        12 => vec![Event::PointerMoved(pos2(
            size_points.x * 0.36,
            size_points.y * 0.85,
        ))],
        16 => {
            state.panes.show_help = false;
            vec![Event::PointerMoved(pos2(
                size_points.x * 0.38,
                size_points.y * 0.83,
            ))]
        }
        20 => {
            state.features.view.panels.forces = false;
            vec![Event::PointerGone]
        }
        _ => Vec::new(),
    }
}

fn read_window(gpu: &GpuContext, compositor: &Compositor) -> Vec<u8> {
    let window = compositor.window_image().expect("a frame was recorded");
    window.read_rgb(gpu).expect("readback")
}

fn write_png(path: &PathBuf, rgb: &[u8], size_px: [u32; 2]) {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).expect("output dir");
    }
    image::save_buffer(path, rgb, size_px[0], size_px[1], image::ColorType::Rgb8).expect("png");
}

/// One frame of the damage-tracked compositor.
struct Tracked {
    stats: FrameStats,
    /// Nothing but the simulated time changed: past the script, no plot sample arrived, no new glyph was
    /// rasterised (a font-atlas upload repaints the whole window by design).
    quiet: bool,
    /// Pixels of the timeline strip along the bottom, whose slider and time follow the simulation.
    timeline_px: u64,
    /// Pixels of the central (scene) area.
    scene_px: u64,
}

/// Runs the script at `pixels_per_point` and returns the damage-tracked compositor's frames; panics
/// (writing both frames as PNGs) at the first frame whose pixels differ from the whole-frame compositor's. It runs
/// on the test process's one GPU thread ([`common::on_gpu_thread`]).
fn compare(
    backend: BackendChoice,
    size_px: [u32; 2],
    pixels_per_point: f32,
    legend: bool,
    play: bool,
) -> Vec<Tracked> {
    common::on_gpu_thread(move || compare_here(backend, size_px, pixels_per_point, legend, play))
}

/// [`compare`] on the calling thread.
fn compare_here(
    backend: BackendChoice,
    size_px: [u32; 2],
    pixels_per_point: f32,
    legend: bool,
    play: bool,
) -> Vec<Tracked> {
    let gpu = GpuContext::headless(backend).unwrap_or_else(|e| panic!("backend {backend}: {e}"));
    let egui_ctx = egui::Context::default();
    apply_style(&egui_ctx);
    let background = egui_ctx.global_style().visuals.panel_fill;
    let mut tracked = Compositor::new(&gpu.device, &gpu.queue, FORMAT, 1, background);
    let mut whole = Compositor::new(&gpu.device, &gpu.queue, FORMAT, 1, background);
    whole.set_damage_tracking(false);
    let mut state = ViewerState::new(common::scenario("paper-slope", &[]), play).expect("state");
    state.panes.legend = legend;
    let size_points = vec2(size_px[0] as f32, size_px[1] as f32) / pixels_per_point;
    let mut stats = Vec::new();
    for frame in 0..FRAMES {
        let last_sample_s = state.session.plots.samples().back().map(|s| s.t_s);
        // A fixed 60 frames/s clock, so the run is the same every time.
        state.advance(1.0 / 60.0, Duration::from_secs(5));
        let events = script(frame, &mut state, size_points);
        let mut input = RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, size_points)),
            events,
            ..Default::default()
        };
        input
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(pixels_per_point);
        let mut output = egui_ctx.run_ui(input, |ui| {
            for action in state.ui(ui) {
                state.apply(action);
            }
        });
        assert_eq!(output.pixels_per_point, pixels_per_point);
        let scene = state.frame_scene();
        let scene_px = state
            .scene_view
            .rect
            .and_then(|rect| scene_pixels(rect, pixels_per_point, size_px));
        let atlas_changed = !output.textures_delta.set.is_empty();
        let ui = UiFrame {
            shapes: std::mem::take(&mut output.shapes),
            textures_delta: std::mem::take(&mut output.textures_delta),
            pixels_per_point,
        };
        let mut frames = Vec::new();
        for (compositor, ui) in [(&mut tracked, ui.clone()), (&mut whole, ui)] {
            let scene = scene.clone();
            let mut encoder = gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
            let frame_stats = compositor
                .record(&mut encoder, &egui_ctx, size_px, scene_px, scene, ui)
                .expect("record");
            gpu.queue.submit([encoder.finish()]);
            frames.push((read_window(&gpu, compositor), frame_stats));
        }
        let (tracked_rgb, tracked_stats) = &frames[0];
        let (whole_rgb, whole_stats) = &frames[1];
        assert!(whole_stats.full);
        let differing = tracked_rgb
            .chunks_exact(3)
            .zip(whole_rgb.chunks_exact(3))
            .filter(|(a, b)| a != b)
            .count();
        if differing > 0 {
            let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
                .join(format!("compositor-{backend}-{pixels_per_point}x"));
            write_png(
                &dir.join(format!("frame{frame}-actual.png")),
                tracked_rgb,
                size_px,
            );
            write_png(
                &dir.join(format!("frame{frame}-expected.png")),
                whole_rgb,
                size_px,
            );
            panic!(
                "{backend}, {pixels_per_point}×, frame {frame}: {differing} pixels differ from painting the \
                 whole frame ({tracked_stats:?}); written to {}",
                dir.display()
            );
        }
        stats.push(Tracked {
            stats: *tracked_stats,
            quiet: frame > LAST_SCRIPTED
                && !atlas_changed
                && state.session.plots.samples().back().map(|s| s.t_s) == last_sample_s,
            scene_px: scene_px.map_or(0, |r| r.area()),
            // One row of buttons and the slider, at most 32 points tall, across the window.
            timeline_px: u64::from(size_px[0]) * (32.0 * pixels_per_point) as u64,
        });
    }
    stats
}

/// Checks the quiet frames' repainted pixels (the scene, the timeline strip, the time label); returns the UI
/// triangles of a whole frame (the most of the frames painted whole before the script opens the help window:
/// egui shows a new area only from its second frame) and the most any quiet frame painted.
fn check_savings(backend: BackendChoice, frames: &[Tracked]) -> (usize, usize) {
    assert!(frames[0].stats.full, "the first frame is painted whole");
    let whole_triangles = frames[..HELP_OPENS]
        .iter()
        .filter(|f| f.stats.full)
        .map(|f| f.stats.ui_triangles)
        .max()
        .unwrap_or(0);
    let quiet: Vec<&Tracked> = frames.iter().filter(|f| f.quiet).collect();
    assert!(
        quiet.len() >= 6,
        "{backend}: only {} quiet frames",
        quiet.len()
    );
    for f in &quiet {
        let s = &f.stats;
        // The scene area, the timeline strip, plus the time label (well under 1% of the window).
        assert!(
            !s.full && s.repainted_px <= f.scene_px + f.timeline_px + s.window_px / 100,
            "{backend}: a frame in which only the time changed repainted {} px (scene {} px, window {} px)",
            s.repainted_px,
            f.scene_px,
            s.window_px
        );
    }
    let most = quiet
        .iter()
        .map(|f| f.stats.ui_triangles)
        .max()
        .unwrap_or(0);
    (whole_triangles, most)
}

#[test]
fn damage_tracked_frames_match_whole_frames_and_paint_less() {
    for backend in common::backends() {
        let (whole, quiet) =
            check_savings(backend, &compare(backend, [1280, 800], 1.0, false, true));
        assert!(
            quiet * 5 < whole,
            "{backend}: a quiet frame painted {quiet} of the whole frame's {whole} UI triangles"
        );
        // The legend over the scene is painted again with it, and nothing else is.
        let (whole_legend, quiet_legend) =
            check_savings(backend, &compare(backend, [1280, 800], 1.0, true, true));
        let legend = whole_legend.saturating_sub(whole);
        assert!(legend > 0, "{backend}: the legend drew nothing");
        assert!(
            quiet_legend <= quiet + legend + legend / 20,
            "{backend}: with the legend a quiet frame painted {quiet_legend} UI triangles, more than \
             {quiet} without it plus the legend's {legend}"
        );
    }
}

#[test]
fn damage_tracking_holds_at_a_hidpi_scale() {
    for backend in common::backends() {
        // 880×550 points: the desktop layout (below 800 points wide it is the phone's).
        let (whole, quiet) =
            check_savings(backend, &compare(backend, [1760, 1100], 2.0, false, true));
        assert!(
            quiet * 5 < whole,
            "{backend}: a quiet frame painted {quiet} of the whole frame's {whole} UI triangles"
        );
    }
}

/// Paused, the scene is not drawn again, yet the help window and the hover repaint regions that reach into it:
/// only those regions' part of the scene may be copied back, or the labels drawn over the rest of the scene
/// (the uphill label, the α label) vanish until the next scene frame.
#[test]
fn a_paused_scene_keeps_what_is_drawn_over_it() {
    for backend in common::backends() {
        let frames = compare(backend, [1280, 800], 1.0, true, false);
        assert!(
            frames[HELP_OPENS + 2..]
                .iter()
                .any(|f| !f.stats.full && f.stats.regions > 0),
            "{backend}: no frame repainted part of the window"
        );
    }
}
