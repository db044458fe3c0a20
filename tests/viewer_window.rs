//! The real window under a display (Xvfb in CI): run N frames, screenshot what the window showed, exit 0.
//! Without a display these tests FAIL rather than skip: run them under `xvfb-run` (as the README's test
//! command does).

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"))
}

/// The window tests share one X server and its pointer, so they take turns: a window mapped under the pointer
/// by one test, or the pointer left over a plot, must not reach another test's frames.
static DISPLAY_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn require_display() -> std::sync::MutexGuard<'static, ()> {
    let has =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    assert!(
        has,
        "no display: run the tests under xvfb-run (CI={:?})",
        std::env::var("CI").ok()
    );
    let guard = DISPLAY_LOCK
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    park_pointer();
    guard
}

#[test]
fn viewer_runs_frames_and_screenshots_scene_and_ui() {
    let _display = require_display();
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

/// The viewer, paused, drawing `frames` frames without MSAA on `backend`, with the default drawing paths.
fn paused_viewer(backend: &str, frames: u64) -> Command {
    let mut command = bin();
    command
        .args(["view", "--paused", "--backend", backend, "--msaa", "1"])
        .arg("--exit-after-frames")
        .arg(frames.to_string())
        .env_remove("MECANUM_FULL_REPAINT")
        .env_remove("MECANUM_PRESENT_BY_DRAW");
    command
}

/// A paused window's screenshot after three frames, with the given backend and environment.
fn screenshot(
    dir: &std::path::Path,
    name: &str,
    backend: &str,
    env: &[(&str, &str)],
) -> image::RgbImage {
    let shot = dir.join(name);
    park_pointer();
    let mut command = paused_viewer(backend, 3);
    command.arg("--screenshot").arg(&shot);
    for (k, v) in env {
        command.env(k, v);
    }
    let o = command.output().expect("runs");
    assert!(
        o.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    image::open(&shot).expect("screenshot").to_rgb8()
}

/// Moves the X pointer to the screen's bottom-right corner, outside the 1280×800 window: where Xvfb leaves it
/// (the screen's centre) it hovers a plot, and whether the hover reaches a frame before the screenshot is a
/// matter of timing (it made two screenshots differ by a crosshair under load).
fn park_pointer() {
    use x11rb::connection::Connection;
    use x11rb::protocol::xproto::ConnectionExt;
    use x11rb::wrapper::ConnectionExt as _;
    // A connection is sometimes refused while another client is starting; try again a few times.
    let mut attempt = 0;
    let (conn, screen) = loop {
        match x11rb::connect(None) {
            Ok(c) => break c,
            Err(e) if attempt < 20 => {
                attempt += 1;
                eprintln!("connecting to the X display to park the pointer: {e}; retrying");
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            Err(e) => panic!("the X display: {e}"),
        }
    };
    let root = &conn.setup().roots[screen];
    let (w, h) = (root.width_in_pixels, root.height_in_pixels);
    conn.warp_pointer(
        x11rb::NONE,
        root.root,
        0,
        0,
        0,
        0,
        (w - 1) as i16,
        (h - 1) as i16,
    )
    .expect("warp");
    conn.sync().expect("sync");
}

/// The centroid of the robot's dark deck within the central area (x 348..1280, y 0..540 at 1280×800).
fn deck_centroid(shot: &image::RgbImage) -> (f64, f64) {
    let deck: Vec<(u32, u32)> = (348..1280)
        .flat_map(|x| (0..540).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b] = shot.get_pixel(x, y).0;
            r < 80 && g < 90 && b < 110 && b > r
        })
        .collect();
    assert!(deck.len() > 2000, "deck pixels: {}", deck.len());
    let n = deck.len() as f64;
    let cx = deck.iter().map(|p| f64::from(p.0)).sum::<f64>() / n;
    let cy = deck.iter().map(|p| f64::from(p.1)).sum::<f64>() / n;
    (cx, cy)
}

/// The window shows the same frame whether only the changed pixels are painted (the default) or every frame
/// whole, and whether the window image is copied into the surface (Vulkan) or drawn into it (GL, or
/// `MECANUM_PRESENT_BY_DRAW`); the robot sits in the middle of the central area.
#[test]
fn damage_tracking_and_both_present_paths_show_the_same_centred_frame() {
    let _display = require_display();
    let d = tempfile::tempdir().expect("dir");
    let tracked = screenshot(d.path(), "tracked.png", "vulkan", &[]);
    let whole = screenshot(
        d.path(),
        "whole.png",
        "vulkan",
        &[("MECANUM_FULL_REPAINT", "1")],
    );
    let drawn = screenshot(
        d.path(),
        "drawn.png",
        "vulkan",
        &[("MECANUM_PRESENT_BY_DRAW", "1")],
    );
    let gl = screenshot(d.path(), "gl.png", "gl", &[]);
    for (name, other) in [("whole", &whole), ("drawn", &drawn)] {
        assert_eq!(tracked.dimensions(), other.dimensions());
        let differing = tracked
            .pixels()
            .zip(other.pixels())
            .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 2))
            .count();
        if differing >= 50 {
            let kept = keep_for_diagnosis(&[("tracked", &tracked), (name, other)]);
            panic!(
                "{differing} pixels differ by more than 2 levels between the default window and {name}; both \
                 are in {kept}"
            );
        }
    }
    // The camera, framed for the central area, puts the deck's centroid in its middle third (drawn full-window,
    // it landed near y = 420), on both backends.
    for (name, shot) in [("vulkan", &tracked), ("gl", &gl)] {
        let (cx, cy) = deck_centroid(shot);
        assert!(
            (cx - 814.0).abs() < 932.0 / 6.0 && (cy - 270.0).abs() < 540.0 / 6.0,
            "{name}: deck centroid ({cx:.0}, {cy:.0}) should be in the middle third of the central area, around \
             (814, 270)"
        );
    }
}

/// A counted frame is the same however fast the frames before it came: with `--exit-after-frames`, egui's
/// animations (which advance with the clock) are off, so the second frame already shows the panel, the plots
/// and the scene as the tenth does. The scene's legend is left out of the comparison: it takes its size on
/// its first frame and its place on its second. With animations on, the second frame differed from the
/// tenth in 3,900 to 5,600 pixels outside the legend, and a 3-frame screenshot taken under load once differed from the settled
/// window in 7,653 (the panel's scroll bar half slid in, so everything right of it one pixel over).
#[test]
fn a_counted_frame_does_not_wait_for_animations() {
    let _display = require_display();
    let d = tempfile::tempdir().expect("dir");
    let shot = |frames: u64| {
        let path = d.path().join(format!("frame-{frames}.png"));
        park_pointer();
        let o = paused_viewer("vulkan", frames)
            .arg("--screenshot")
            .arg(&path)
            .output()
            .expect("runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        image::open(&path).expect("screenshot").to_rgb8()
    };
    let (second, tenth) = (shot(2), shot(10));
    assert_eq!(second.dimensions(), (1280, 800));
    // The legend's band across the scene at 1280×800 (y 290 to 475), the rest compared.
    let outside_legend = |image: &image::RgbImage| {
        let mut out = image.clone();
        for y in 290..475 {
            for x in 0..out.width() {
                out.put_pixel(x, y, image::Rgb([0, 0, 0]));
            }
        }
        out
    };
    let differing = differing_pixels(&outside_legend(&second), &outside_legend(&tenth));
    if differing >= 50 {
        let kept = keep_for_diagnosis(&[("frame-2", &second), ("frame-10", &tenth)]);
        panic!(
            "{differing} pixels outside the legend differ between the second and the tenth frame; both are in \
             {kept}"
        );
    }
}

/// The window's pixels as the X server shows them, if a viewable top-level window titled "mecanum-mrac…" exists.
fn grab_viewer_window() -> Option<image::RgbImage> {
    use x11rb::connection::Connection;
    use x11rb::protocol::xproto::{AtomEnum, ConnectionExt, ImageFormat, MapState};
    let (conn, screen) = x11rb::connect(None).ok()?;
    let root = conn.setup().roots[screen].root;
    let tree = conn.query_tree(root).ok()?.reply().ok()?;
    for window in tree.children {
        let attributes = conn.get_window_attributes(window).ok()?.reply().ok()?;
        if attributes.map_state != MapState::VIEWABLE {
            continue;
        }
        let name = conn
            .get_property(false, window, AtomEnum::WM_NAME, AtomEnum::ANY, 0, 256)
            .ok()?
            .reply()
            .ok()?;
        if !name.value.starts_with(b"mecanum-mrac") {
            continue;
        }
        let geometry = conn.get_geometry(window).ok()?.reply().ok()?;
        let (w, h) = (geometry.width, geometry.height);
        let image = conn
            .get_image(ImageFormat::Z_PIXMAP, window, 0, 0, w, h, !0)
            .ok()?
            .reply()
            .ok()?;
        // Xvfb at depth 24: 32 bits per pixel, least significant byte first (B, G, R, unused).
        if image.data.len() != usize::from(w) * usize::from(h) * 4 {
            return None;
        }
        let rgb = image
            .data
            .chunks_exact(4)
            .flat_map(|p| [p[2], p[1], p[0]])
            .collect();
        return image::RgbImage::from_raw(u32::from(w), u32::from(h), rgb);
    }
    None
}

/// Saves images as `NAME.png` in the tests' target directory, where a failed run leaves them to be looked at;
/// returns the directory.
fn keep_for_diagnosis(images: &[(&str, &image::RgbImage)]) -> String {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    for (name, image) in images {
        image.save(dir.join(format!("{name}.png"))).expect("save");
    }
    dir.display().to_string()
}

fn differing_pixels(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    if a.dimensions() != b.dimensions() {
        return usize::MAX;
    }
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 2))
        .count()
}

/// What reaches the screen is what `--screenshot` wrote: the X server's copy of the window (read back with
/// GetImage) matches the screenshot of the same paused state, for the copy into the surface (Vulkan) and for
/// drawing into it (GL).
#[test]
fn the_screen_shows_what_the_screenshot_shows() {
    let _display = require_display();
    let d = tempfile::tempdir().expect("dir");
    for backend in ["vulkan", "gl"] {
        let expected = screenshot(d.path(), &format!("{backend}.png"), backend, &[]);
        let mut child = paused_viewer(backend, 100_000)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("viewer starts");
        let started = std::time::Instant::now();
        let mut best: Option<(usize, image::RgbImage)> = None;
        while started.elapsed() < std::time::Duration::from_secs(60) {
            std::thread::sleep(std::time::Duration::from_millis(500));
            if let Some(grabbed) = grab_viewer_window() {
                let differing = differing_pixels(&grabbed, &expected);
                if best.as_ref().is_none_or(|(n, _)| differing < *n) {
                    best = Some((differing, grabbed));
                }
                if differing < 50 {
                    break;
                }
            }
        }
        let _ = child.kill();
        let _ = child.wait();
        let (differing, grabbed) =
            best.expect("a viewable mecanum-mrac window appeared within 60 s");
        if differing >= 50 {
            let kept = keep_for_diagnosis(&[
                (&format!("screen-{backend}-actual"), &grabbed),
                (&format!("screen-{backend}-expected"), &expected),
            ]);
            panic!(
                "{backend}: {differing} pixels on screen differ from the screenshot by more than 2 levels; the \
                 screen and the screenshot are in {kept}"
            );
        }
    }
}

/// CPU time (user + system) the process has used, in clock ticks, from `/proc/PID/stat`.
fn cpu_ticks(pid: u32) -> u64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).expect("the viewer runs");
    // Fields after the command name (which is in parentheses): state is field 3, utime 14, stime 15.
    let after = stat.rsplit_once(')').expect("stat format").1;
    let fields: Vec<&str> = after.split_whitespace().collect();
    fields[11].parse::<u64>().expect("utime") + fields[12].parse::<u64>().expect("stime")
}

fn ticks_per_second() -> f64 {
    let out = Command::new("getconf")
        .arg("CLK_TCK")
        .output()
        .expect("getconf");
    String::from_utf8_lossy(&out.stdout)
        .trim()
        .parse()
        .expect("CLK_TCK")
}

/// The share of one core the process used over `span` (after `settle` for start-up).
fn core_share(pid: u32, settle: std::time::Duration, span: std::time::Duration) -> f64 {
    std::thread::sleep(settle);
    let before = cpu_ticks(pid);
    std::thread::sleep(span);
    let used = cpu_ticks(pid) - before;
    used as f64 / ticks_per_second() / span.as_secs_f64()
}

fn stop(mut child: std::process::Child) -> std::process::Output {
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(sent.success());
    let started = std::time::Instant::now();
    while child.try_wait().expect("poll").is_none() {
        assert!(
            started.elapsed() < std::time::Duration::from_secs(30),
            "the viewer did not stop on SIGINT"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

#[test]
fn a_paused_viewer_with_no_input_sleeps() {
    let _display = require_display();
    let secs = std::time::Duration::from_secs;
    let spawn = |extra: &[&str]| {
        bin()
            .args(["view", "--msaa", "1"])
            .args(extra)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("spawns")
    };
    let paused = spawn(&["--paused"]);
    let share = core_share(paused.id(), secs(6), secs(10));
    let o = stop(paused);
    assert_eq!(
        o.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        share < 0.02,
        "a paused viewer with no input used {:.1} % of a core over 10 s",
        share * 100.0
    );
    // The same measurement sees a running viewer work, so the bound above is not met by accident.
    let playing = spawn(&[]);
    let share_playing = core_share(playing.id(), secs(6), secs(3));
    stop(playing);
    assert!(
        share_playing > 0.2,
        "a running viewer used only {:.1} % of a core",
        share_playing * 100.0
    );
}
