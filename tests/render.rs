//! Renderer tests on real (software) adapters: golden images compared with NVIDIA FLIP, semantic checks that
//! catch a wrong transform rather than a changed pixel, determinism and bad input.
//!
//! Every test runs on each backend in `MECANUM_RENDER_BACKENDS` (default `vulkan,gl`) and FAILS when an adapter
//! is missing: CI installs Mesa's lavapipe (Vulkan) and llvmpipe (GL). Regenerate the golden images with
//! `MECANUM_BLESS=1 cargo test --test render golden`.

mod common;

use glam::Vec3;
use mecanum_mrac::headless::{self, FrameRenderer, RenderOptions, SceneRunner};
use mecanum_mrac::render::camera::{Camera, CameraPreset};
use mecanum_mrac::render::context::BackendChoice;
use mecanum_mrac::render::scene::{
    SceneOptions, WHEEL_FORCE_SIGNS, cog_marker_height_m, world_from_body,
};
use mecanum_mrac::scenario::Scenario;
use std::path::{Path, PathBuf};
use std::process::Command;

fn frame_renderer(backend: BackendChoice, size: (u32, u32), hud: bool) -> FrameRenderer {
    FrameRenderer::new(backend, size, 4, hud).unwrap_or_else(|e| panic!("backend {backend}: {e}"))
}

/// The RGB of pixel (x, y).
fn pixel(rgb: &[u8], width: u32, x: i32, y: i32) -> [u8; 3] {
    let i = (y as usize * width as usize + x as usize) * 3;
    [rgb[i], rgb[i + 1], rgb[i + 2]]
}

/// Whether any pixel within `radius` of (x, y) satisfies `pred`.
fn any_near(
    rgb: &[u8],
    size: (u32, u32),
    (x, y): (f32, f32),
    radius: i32,
    pred: impl Fn([u8; 3]) -> bool,
) -> bool {
    let (cx, cy) = (x.round() as i32, y.round() as i32);
    (-radius..=radius).any(|dy| {
        (-radius..=radius).any(|dx| {
            let (px, py) = (cx + dx, cy + dy);
            px >= 0
                && py >= 0
                && px < size.0 as i32
                && py < size.1 as i32
                && pred(pixel(rgb, size.0, px, py))
        })
    })
}

/// Saves a frame under target/render-debug/ for a person to look at when a check fails.
fn save_debug(name: &str, rgb: &[u8], size: (u32, u32)) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/render-debug");
    let _ = std::fs::create_dir_all(&dir);
    if let Some(img) = image::RgbImage::from_raw(size.0, size.1, rgb.to_vec()) {
        let _ = img.save(dir.join(format!("{name}.png")));
    }
}

fn is_yellow(p: [u8; 3]) -> bool {
    p[0] > 170 && p[1] > 130 && p[2] < 90
}
fn is_red(p: [u8; 3]) -> bool {
    p[0] > 150 && p[1] < 90 && p[2] < 90
}
fn is_green(p: [u8; 3]) -> bool {
    p[1] > 110 && p[1] > p[0] + 30 && p[1] > p[2] + 30
}

/// A fixed camera looking down at `target` from `height` m, slightly from the south so "up" is +Y.
fn look_down_at(target: Vec3, height: f32) -> Camera {
    Camera {
        eye: target + Vec3::new(0.0, -0.15 * height, height),
        target,
        fov_y_rad: 45_f32.to_radians(),
    }
}

#[test]
fn true_cog_marker_is_drawn_where_the_camera_projects_the_cog() {
    let scenario = common::scenario("paper-slope", &["robot.cog=[0.2, 0.25]"]);
    for backend in common::backends() {
        let size = (480, 360);
        let mut fr = frame_renderer(backend, size, false);
        let mut runner = SceneRunner::new(
            &scenario,
            CameraPreset::Default,
            SceneOptions::default(),
            None,
        )
        .expect("runner");
        let snap = runner.advance_to(1.0).expect("finite");
        let body = world_from_body(
            scenario.config.plant.slope_rad,
            [snap.pose.x, snap.pose.y, snap.pose.z],
        );
        let h = cog_marker_height_m(&scenario.config.plant);
        let cog = body.transform_point3(Vec3::new(0.2, 0.25, h));
        let mirrored = body.transform_point3(Vec3::new(-0.2, -0.25, h));
        let camera = look_down_at(body.transform_point3(Vec3::ZERO), 3.0);
        let rgb = fr.draw(&runner.scene(&snap, Some(camera))).expect("draw");
        save_debug(&format!("cog-{backend}"), &rgb, size);
        let at = camera
            .project_to_pixel(cog, size.0, size.1)
            .expect("in front");
        let wrong = camera
            .project_to_pixel(mirrored, size.0, size.1)
            .expect("in front");
        assert!(
            any_near(&rgb, size, at, 3, is_yellow),
            "{backend}: no CoG yellow at {at:?}"
        );
        assert!(
            !any_near(&rgb, size, wrong, 3, is_yellow),
            "{backend}: yellow at the mirrored CoG {wrong:?}"
        );
    }
}

/// Pixel where the camera sees the point `fraction` along wheel `i`'s force arrow.
fn arrow_point(
    scenario: &Scenario,
    snap: &mecanum_mrac::sim::Snapshot,
    i: usize,
    fraction: f32,
    scale: f32,
) -> Vec3 {
    let p = &scenario.config.plant;
    let body = world_from_body(p.slope_rad, [snap.pose.x, snap.pose.y, snap.pose.z]);
    let signs = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)][i];
    let contact = Vec3::new(
        signs.0 * p.half_width_m as f32,
        signs.1 * p.half_length_m as f32,
        0.03,
    );
    let e =
        Vec3::new(WHEEL_FORCE_SIGNS[i], 1.0, 0.0).normalize() * (snap.applied_n[i] as f32).signum();
    let length = snap.applied_n[i].abs() as f32 / scale;
    body.transform_point3(contact + e * length * fraction)
}

#[test]
fn saturated_wheel_arrow_is_red_and_light_loads_are_green() {
    let slope = common::scenario("paper-slope", &[]);
    let flat = common::scenario("paper-flat", &[]);
    for backend in common::backends() {
        let size = (480, 360);
        let mut fr = frame_renderer(backend, size, false);
        // paper-slope at t = 0: wheel 2 is saturated (|u2| = 45.25 N > μN2 = 44.28 N).
        let mut runner =
            SceneRunner::new(&slope, CameraPreset::Default, SceneOptions::default(), None)
                .expect("runner");
        let snap = runner.advance_to(0.0).expect("finite");
        assert!(snap.is_saturated(1));
        let tip = arrow_point(
            &slope,
            &snap,
            1,
            0.7,
            SceneOptions::default().force_scale_n_per_m,
        );
        let camera = look_down_at(tip, 3.5);
        let rgb = fr.draw(&runner.scene(&snap, Some(camera))).expect("draw");
        save_debug(&format!("arrow-red-{backend}"), &rgb, size);
        let at = camera
            .project_to_pixel(tip, size.0, size.1)
            .expect("in front");
        assert!(
            any_near(&rgb, size, at, 2, is_red),
            "{backend}: wheel 2 arrow not red at {at:?}"
        );
        // paper-flat later: all wheels far from their limits, arrows green. The forces are small (under 1 N),
        // so draw them at 2 N per metre to make the arrows long enough to sample.
        let options = SceneOptions {
            force_scale_n_per_m: 2.0,
            ..SceneOptions::default()
        };
        let mut runner =
            SceneRunner::new(&flat, CameraPreset::Default, options, None).expect("runner");
        let snap = runner.advance_to(20.0).expect("finite");
        for i in [1, 3] {
            assert!(snap.applied_n[i].abs() < 0.3 * snap.limits_n[i]);
            let tip = arrow_point(&flat, &snap, i, 0.8, options.force_scale_n_per_m);
            let camera = look_down_at(tip, 2.5);
            let rgb = fr.draw(&runner.scene(&snap, Some(camera))).expect("draw");
            save_debug(&format!("arrow-green-{}-{backend}", i + 1), &rgb, size);
            let at = camera
                .project_to_pixel(tip, size.0, size.1)
                .expect("in front");
            assert!(
                any_near(&rgb, size, at, 2, is_green),
                "{backend}: wheel {} arrow not green",
                i + 1
            );
            assert!(!any_near(&rgb, size, at, 2, is_red));
        }
    }
}

/// Row of the topmost pixel in column `x` that is not sky.
fn top_of_ground(rgb: &[u8], size: (u32, u32), x: i32) -> i32 {
    let sky = pixel(rgb, size.0, x, 0);
    (0..size.1 as i32)
        .find(|&y| {
            let p = pixel(rgb, size.0, x, y);
            p.iter().zip(sky.iter()).any(|(a, b)| a.abs_diff(*b) > 25)
        })
        .unwrap_or(size.1 as i32)
}

#[test]
fn a_steeper_slope_visibly_tilts_the_plane() {
    for backend in common::backends() {
        let size = (480, 270);
        let mut fr = frame_renderer(backend, size, false);
        let mut tilt = Vec::new();
        for slope in ["0.0", "0.35"] {
            let s = common::scenario("paper-flat", &[&format!("terrain.slope={slope}")]);
            let mut runner =
                SceneRunner::new(&s, CameraPreset::Side, SceneOptions::default(), None)
                    .expect("runner");
            let snap = runner.advance_to(0.0).expect("finite");
            // Far off on +X, level with the middle of the plane (y from -3 to 21 m), looking along -X.
            let camera = Camera {
                eye: Vec3::new(45.0, 9.0, 3.0),
                target: Vec3::new(0.0, 9.0, 0.5),
                fov_y_rad: 45_f32.to_radians(),
            };
            let rgb = fr.draw(&runner.scene(&snap, Some(camera))).expect("draw");
            save_debug(&format!("tilt-{slope}-{backend}"), &rgb, size);
            // Screen right is +Y (uphill): a tilted plane's silhouette is higher on the right.
            let left = top_of_ground(&rgb, size, (35 * size.0 / 100) as i32);
            let right = top_of_ground(&rgb, size, (65 * size.0 / 100) as i32);
            tilt.push(left - right);
        }
        assert!(
            tilt[0].abs() <= 2,
            "{backend}: flat plane silhouette should be level, rise {}",
            tilt[0]
        );
        assert!(
            tilt[1] > 30,
            "{backend}: 0.35 rad plane must rise to the right, rise {}",
            tilt[1]
        );
    }
}

#[test]
fn the_ghost_follows_the_desired_pose() {
    // A slow controller (K = 5) so the robot lags far behind and does not cover the ghost.
    let s = common::scenario("paper-flat", &["controller.k=[5, 5, 5]"]);
    for backend in common::backends() {
        let size = (480, 360);
        let mut fr = frame_renderer(backend, size, false);
        let mut runner = SceneRunner::new(&s, CameraPreset::Default, SceneOptions::default(), None)
            .expect("runner");
        let camera = look_down_at(Vec3::new(2.7, 2.7, 0.0), 7.0);
        let deck_centre = |snap: &mecanum_mrac::sim::Snapshot| {
            let d = snap.desired.pose;
            world_from_body(0.0, [d.x, d.y, d.z]).transform_point3(Vec3::new(0.0, 0.0, 0.3))
        };
        // The translucent light-blue ghost over the grey plane; the dashed path (R < 90) does not count.
        let ghostly = |p: [u8; 3]| p[2] > p[0] + 20 && p[0] > 140 && p[1] > 170;
        let first = runner.advance_to(0.0).expect("finite");
        let rgb0 = fr.draw(&runner.scene(&first, Some(camera))).expect("draw");
        let later = runner.advance_to(12.0).expect("finite");
        let rgb1 = fr.draw(&runner.scene(&later, Some(camera))).expect("draw");
        save_debug(&format!("ghost-0-{backend}"), &rgb0, size);
        save_debug(&format!("ghost-12-{backend}"), &rgb1, size);
        let (a, b) = (deck_centre(&first), deck_centre(&later));
        assert!(a.distance(b) > 1.5, "q_d must move between the frames");
        let pa = camera
            .project_to_pixel(a, size.0, size.1)
            .expect("in front");
        let pb = camera
            .project_to_pixel(b, size.0, size.1)
            .expect("in front");
        assert!(
            any_near(&rgb0, size, pa, 2, ghostly),
            "{backend}: ghost missing at q_d(0): {:?}",
            pixel(&rgb0, size.0, pa.0 as i32, pa.1 as i32)
        );
        assert!(
            !any_near(&rgb0, size, pb, 2, ghostly),
            "{backend}: ghost already at q_d(12) {pb:?}: {:?}",
            pixel(&rgb0, size.0, pb.0 as i32, pb.1 as i32)
        );
        assert!(
            any_near(&rgb1, size, pb, 2, ghostly),
            "{backend}: ghost did not move to q_d(12)"
        );
        assert!(
            !any_near(&rgb1, size, pa, 2, ghostly),
            "{backend}: ghost left behind at q_d(0)"
        );
    }
}

fn render_to(
    dir: &Path,
    backend: BackendChoice,
    t: f64,
    hud: bool,
    size: (u32, u32),
    frames_to: f64,
) {
    let scenario = common::scenario("paper-slope", &[]);
    let options = RenderOptions {
        out_dir: Some(dir.to_path_buf()),
        video: None,
        compare: None,
        size,
        fps: 10.0,
        start_s: t,
        end_s: Some(frames_to),
        camera: CameraPreset::Default,
        msaa: 4,
        hud,
        backend,
        overwrite: true,
        scene: SceneOptions::default(),
    };
    headless::render(&scenario, &options, |_, _| {}).unwrap_or_else(|e| panic!("{backend}: {e}"));
}

fn golden_dir(backend: BackendChoice) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(backend.to_string())
}

/// A pixel whose FLIP error exceeds this is drawn wrong, not merely shaded differently.
const BAD_FLIP: f32 = 0.1;
/// The gate, from what the goldens need: made on an Intel Xeon, they measure here (AMD EPYC, the same Mesa)
/// mean 0.0012–0.0016, p99 0.013–0.031, max 0.038, no pixel above 0.1 (docs/TESTING.md). The bounds leave
/// about three times that, and 40 of the 76,800 pixels (a short line or a few glyphs) may be wrong.
const MAX_MEAN_FLIP: f32 = 0.005;
const MAX_P99_FLIP: f32 = 0.06;
const MAX_BAD_PIXELS: usize = 40;

#[test]
fn golden_images_match_within_flip_tolerance() {
    let bless = std::env::var_os("MECANUM_BLESS").is_some();
    let failures_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/golden-failures");
    let mut failures = Vec::new();
    for backend in common::backends() {
        for (t, hud) in [
            (0.0, false),
            (2.0, false),
            (20.0, false),
            (0.0, true),
            (2.0, true),
            (20.0, true),
        ] {
            let name = format!("paper-slope-t{t:02}{}", if hud { "-hud" } else { "" });
            let dir = tempfile::tempdir().expect("dir");
            render_to(dir.path(), backend, t, hud, (320, 240), t);
            let actual = image::open(dir.path().join("frame_000000.png"))
                .expect("frame")
                .to_rgb8();
            let golden_path = golden_dir(backend).join(format!("{name}.png"));
            if bless {
                std::fs::create_dir_all(golden_dir(backend)).expect("mkdir");
                actual.save(&golden_path).expect("save golden");
                continue;
            }
            let golden = image::open(&golden_path)
                .unwrap_or_else(|e| {
                    panic!(
                        "{}: {e} (regenerate with MECANUM_BLESS=1)",
                        golden_path.display()
                    )
                })
                .to_rgb8();
            assert_eq!(golden.dimensions(), actual.dimensions());
            let (w, h) = actual.dimensions();
            let error = nv_flip::flip(
                nv_flip::FlipImageRgb8::with_data(w, h, golden.as_raw()),
                nv_flip::FlipImageRgb8::with_data(w, h, actual.as_raw()),
                nv_flip::DEFAULT_PIXELS_PER_DEGREE,
            );
            let mut pool = nv_flip::FlipPool::from_image(&error);
            let mean = pool.mean();
            let p99 = pool.get_percentile(0.99, true);
            let worst = error.to_vec().into_iter().fold(0.0_f32, f32::max);
            let bad = error.to_vec().iter().filter(|e| **e > BAD_FLIP).count();
            println!(
                "{backend}/{name}: FLIP mean {mean:.5}, p99 {p99:.4}, max {worst:.4}, {bad} pixels above {BAD_FLIP}"
            );
            if mean > MAX_MEAN_FLIP || p99 > MAX_P99_FLIP || bad > MAX_BAD_PIXELS {
                let out = failures_dir.join(backend.to_string());
                std::fs::create_dir_all(&out).expect("mkdir");
                actual
                    .save(out.join(format!("{name}-actual.png")))
                    .expect("save");
                let diff = error.apply_color_lut(&nv_flip::magma_lut());
                image::RgbImage::from_raw(w, h, diff.to_vec())
                    .expect("diff image")
                    .save(out.join(format!("{name}-difference.png")))
                    .expect("save");
                failures.push(format!(
                    "{backend}/{name}: FLIP mean {mean:.4}, p99 {p99:.4}, {bad} pixels above {BAD_FLIP}"
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "golden mismatches (see target/golden-failures): {failures:#?}"
    );
}

#[test]
fn renders_are_byte_identical_from_run_to_run() {
    for backend in common::backends() {
        let (a, b) = (
            tempfile::tempdir().expect("dir"),
            tempfile::tempdir().expect("dir"),
        );
        render_to(a.path(), backend, 1.0, true, (200, 150), 1.3);
        render_to(b.path(), backend, 1.0, true, (200, 150), 1.3);
        let names: Vec<_> = (0..4).map(|k| format!("frame_{k:06}.png")).collect();
        for name in &names {
            let (x, y) = (
                std::fs::read(a.path().join(name)).expect("a"),
                std::fs::read(b.path().join(name)).expect("b"),
            );
            assert!(x == y, "{backend}: {name} differs between runs");
        }
        assert!(
            !a.path().join("frame_000004.png").exists(),
            "frames 1.0, 1.1, 1.2, 1.3 s only"
        );
        // The manifest reads back typed, and written again is the same bytes.
        let bytes = std::fs::read(a.path().join("manifest.json")).expect("manifest");
        let manifest: mecanum_mrac::headless::RenderManifest =
            serde_json::from_slice(&bytes).expect("a render manifest");
        assert!(
            manifest.to_bytes().expect("writes") == bytes,
            "{backend}: it round-trips"
        );
        assert_eq!(manifest.schema_version, 1);
        assert_eq!(manifest.frame_count, 4);
        assert_eq!(manifest.backend, backend.to_string());
        assert_eq!(manifest.parameters.terrain.slope, 0.17453292519943295);
    }
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"))
}

fn assert_refused(args: &[&str], pieces: &[&str]) {
    let o = bin().arg("render").args(args).output().expect("runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
    for p in pieces {
        assert!(stderr.contains(p), "{args:?}: stderr lacks {p:?}: {stderr}");
    }
    assert!(!stderr.contains("panicked"));
}

#[test]
fn bad_render_input_is_refused_clearly() {
    let d = tempfile::tempdir().expect("dir");
    let out = d.path().join("frames");
    let out_s = out.to_str().expect("utf8");
    assert_refused(
        &["--out", out_s, "--size", "0x240"],
        &["--size", "0x240", "positive"],
    );
    assert_refused(
        &["--out", out_s, "--size", "320by240"],
        &["--size 320by240", "WIDTHxHEIGHT"],
    );
    assert_refused(&["--out", out_s, "--fps", "0"], &["--fps = 0", "positive"]);
    assert_refused(&["--out", out_s, "--fps=-5"], &["--fps = -5"]);
    assert_refused(
        &["--out", out_s, "--start", "5", "--end", "2"],
        &["--end = 2", "--start = 5"],
    );
    assert_refused(
        &["--out", out_s, "--end", "41"],
        &["--end = 41", "duration 40"],
    );
    assert_refused(
        &["--out", out_s, "--camera", "front"],
        &["--camera = front"],
    );
    assert_refused(
        &["--out", out_s, "--backend", "metal"],
        &["--backend = metal"],
    );
    assert_refused(&["--out", out_s, "--msaa", "2"], &["--msaa = 2", "1 or 4"]);
    assert!(!out.exists(), "nothing created for refused input");
    for backend in common::backends() {
        let b = backend.to_string();
        assert_refused(
            &["--out", out_s, "--backend", &b, "--size", "100000x100"],
            &["--size = 100000x100", "limit"],
        );
    }
    let file = d.path().join("a-file");
    std::fs::write(&file, "x").expect("write");
    assert_refused(
        &["--out", file.to_str().expect("utf8"), "--end", "0"],
        &["is a file"],
    );
    let full = d.path().join("full");
    std::fs::create_dir(&full).expect("mkdir");
    std::fs::write(full.join("keep.txt"), "x").expect("write");
    assert_refused(
        &["--out", full.to_str().expect("utf8"), "--end", "0"],
        &["not empty", "--overwrite"],
    );
    assert_eq!(
        std::fs::read_dir(&full).expect("dir").count(),
        1,
        "nothing written into a refused directory"
    );
}

#[test]
fn missing_adapter_names_the_backends_and_what_to_install() {
    let d = tempfile::tempdir().expect("dir");
    let o = bin()
        .args(["render", "--backend", "vulkan", "--end", "0", "--out"])
        .arg(d.path().join("f"))
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("no graphics adapter found") && stderr.contains("VULKAN"),
        "{stderr}"
    );
    assert!(stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!d.path().join("f").exists());
}

#[test]
fn render_command_writes_frames_manifest_and_a_summary_line() {
    for backend in common::backends() {
        let d = tempfile::tempdir().expect("dir");
        let out = d.path().join("frames");
        let o = bin()
            .args([
                "render",
                "-s",
                "paper-flat",
                "--size",
                "160x120",
                "--fps",
                "5",
                "--end",
                "1",
                "--backend",
            ])
            .arg(backend.to_string())
            .arg("--out")
            .arg(&out)
            .output()
            .expect("runs");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{stderr}");
        assert!(
            stderr.contains("wrote 6 frames")
                && stderr.contains("frames/s")
                && stderr.contains("llvmpipe"),
            "{stderr}"
        );
        let mut names: Vec<String> = std::fs::read_dir(&out)
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names.len(), 7, "{names:?}");
        assert_eq!(names[0], "frame_000000.png");
        assert_eq!(names[5], "frame_000005.png");
        assert_eq!(names[6], "manifest.json");
        let img = image::open(out.join("frame_000003.png")).expect("png");
        assert_eq!((img.width(), img.height()), (160, 120));
    }
}
