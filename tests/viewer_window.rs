//! The real window under a display (Xvfb in CI): run N frames, screenshot what the window showed, exit 0.
//! Without a display these tests FAIL rather than skip: run them under `xvfb-run` (as the README's test
//! command does).

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"))
}

fn require_display() {
    let has =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    assert!(
        has,
        "no display: run the tests under xvfb-run (CI={:?})",
        std::env::var("CI").ok()
    );
}

#[test]
fn viewer_runs_frames_and_screenshots_scene_and_ui() {
    require_display();
    let d = tempfile::tempdir().expect("dir");
    let shot = d.path().join("viewer.png");
    let o = bin()
        .args([
            "view",
            "--paused",
            "--msaa",
            "1",
            "--exit-after-frames",
            "8",
            "--screenshot",
        ])
        .arg(&shot)
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "exit {:?}: {stderr}", o.status.code());
    assert!(stdout.contains("8 frames, median frame time"), "{stdout}");
    let img = image::open(&shot).expect("screenshot").to_rgb8();
    assert_eq!(
        img.dimensions(),
        (1280, 800),
        "the window's size under Xvfb (scale factor 1)"
    );
    // The UI: the control panel on the left is light grey egui background.
    let panel = img.get_pixel(150, 780).0;
    assert!(
        panel.iter().all(|&c| c > 200),
        "side panel at (150, 780): {panel:?}"
    );
    // The scene: the robot's dark slate deck drawn in the central area (right of the panel, above the plots).
    let deck_pixels = (360..1270)
        .flat_map(|x| (0..520).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b] = img.get_pixel(x, y).0;
            r < 80 && g < 90 && b < 110 && b > r
        })
        .count();
    assert!(
        deck_pixels > 2000,
        "the 3D scene shows the robot's deck: {deck_pixels} pixels"
    );
}

#[test]
fn no_display_is_a_clear_error_pointing_to_render() {
    let o = bin()
        .args(["view", "--exit-after-frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("mecanum-mrac render") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

fn screenshot(dir: &std::path::Path, name: &str, scene_as_image: bool) -> image::RgbImage {
    let shot = dir.join(name);
    let mut command = bin();
    command
        .args([
            "view",
            "--paused",
            "--backend",
            "vulkan",
            "--msaa",
            "1",
            "--exit-after-frames",
            "3",
            "--screenshot",
        ])
        .arg(&shot);
    if scene_as_image {
        command.env("MECANUM_SCENE_AS_IMAGE", "1");
    } else {
        command.env_remove("MECANUM_SCENE_AS_IMAGE");
    }
    let o = command.output().expect("runs");
    assert!(
        o.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    image::open(&shot).expect("screenshot").to_rgb8()
}

/// The scene reaches the window either by a texture copy (surfaces that allow it, Vulkan here) or as an egui
/// image (GL surfaces); both must show the same frame, with the robot in the middle of the central area.
#[test]
fn scene_copy_and_scene_image_show_the_same_centred_frame() {
    require_display();
    let d = tempfile::tempdir().expect("dir");
    let copied = screenshot(d.path(), "copy.png", false);
    let drawn = screenshot(d.path(), "image.png", true);
    assert_eq!(copied.dimensions(), drawn.dimensions());
    let differing = copied
        .pixels()
        .zip(drawn.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 2))
        .count();
    assert!(
        differing < 50,
        "{differing} pixels differ by more than 2 levels between the two composites"
    );
    // The deck's centroid sits in the middle third of the central area (x 348..1280, y 0..540 at 1280×800), where
    // the camera, framed for that area, puts it (drawn full-window, it landed near y = 420).
    let deck: Vec<(u32, u32)> = (348..1280)
        .flat_map(|x| (0..540).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b] = copied.get_pixel(x, y).0;
            r < 80 && g < 90 && b < 110 && b > r
        })
        .collect();
    assert!(deck.len() > 2000, "deck pixels: {}", deck.len());
    let n = deck.len() as f64;
    let cx = deck.iter().map(|p| f64::from(p.0)).sum::<f64>() / n;
    let cy = deck.iter().map(|p| f64::from(p.1)).sum::<f64>() / n;
    assert!(
        (cx - 814.0).abs() < 932.0 / 6.0 && (cy - 270.0).abs() < 540.0 / 6.0,
        "deck centroid ({cx:.0}, {cy:.0}) should be in the middle third of the central area, around (814, 270)"
    );
}
