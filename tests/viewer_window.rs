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
