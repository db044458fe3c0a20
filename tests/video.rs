//! `render --video`: what `ffprobe` reads back from the MP4 and the GIF (frame count, size, duration, codec),
//! odd sizes padded, PNG frames only with `--out`, and a missing `ffmpeg` refused with exit 2. Needs `ffmpeg`
//! and `ffprobe` (Debian's `ffmpeg` package, installed by the README's set-up); without them these tests fail.

mod common;

use common::ok;

use std::path::Path;
use std::process::Command;

fn render(args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"));
    cmd.arg("render").args(args);
    cmd
}

/// `ffprobe`'s view of the first video stream: (codec, width, height, frames counted by decoding, pixel
/// format, container duration in seconds).
fn probe(path: &Path) -> (String, u32, u32, u64, String, f64) {
    let output = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames,pix_fmt:format=duration",
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(path)
        .output()
        .expect("ffprobe runs (install Debian's ffmpeg package)");
    assert!(
        output.status.success(),
        "ffprobe: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8_lossy(&output.stdout).to_string();
    let field = |name: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("{name}=")))
            .unwrap_or_else(|| panic!("ffprobe gave no {name}: {text}"))
            .to_string()
    };
    let number = |name: &str| {
        field(name)
            .parse::<f64>()
            .unwrap_or_else(|_| panic!("{name} in {text}"))
    };
    (
        field("codec_name"),
        number("width") as u32,
        number("height") as u32,
        number("nb_read_frames") as u64,
        field("pix_fmt"),
        number("duration"),
    )
}

#[test]
fn mp4_has_the_frames_size_and_duration_of_the_render_on_every_backend() {
    for backend in common::backends() {
        let d = tempfile::tempdir().expect("dir");
        let video = d.path().join("run.mp4");
        // 0 … 1.5 s at 10 fps: 16 frames, 1.6 s of video.
        ok(render(&[
            "--set",
            "sim.duration=1.5",
            "--fps",
            "10",
            "--size",
            "320x240",
            "--msaa",
            "1",
            "--backend",
            &backend.to_string(),
        ])
        .arg("--video")
        .arg(&video)
        .output()
        .expect("runs"));
        let (codec, w, h, frames, pix_fmt, duration_s) = probe(&video);
        assert_eq!(codec, "h264", "{backend}");
        assert_eq!(pix_fmt, "yuv420p", "{backend}");
        assert_eq!((w, h), (320, 240), "{backend}");
        assert_eq!(frames, 16, "{backend}");
        assert!((duration_s - 1.6).abs() < 0.05, "{backend}: {duration_s} s");
        let left: Vec<_> = std::fs::read_dir(d.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(
            left,
            ["run.mp4"],
            "{backend}: only the video, no frames, no temporary"
        );
    }
}

#[test]
fn gif_with_png_frames_too() {
    let d = tempfile::tempdir().expect("dir");
    let video = d.path().join("clip.gif");
    let frames = d.path().join("frames");
    ok(render(&[
        "--set",
        "sim.duration=1",
        "--fps",
        "8",
        "--size",
        "200x150",
        "--msaa",
        "1",
    ])
    .arg("--video")
    .arg(&video)
    .arg("--out")
    .arg(&frames)
    .output()
    .expect("runs"));
    let (codec, w, h, count, _, duration_s) = probe(&video);
    assert_eq!(codec, "gif");
    assert_eq!((w, h), (200, 150));
    assert_eq!(count, 9, "0, 1/8, …, 1 s");
    assert!((duration_s - 9.0 / 8.0).abs() < 0.05, "{duration_s} s");
    let pngs = std::fs::read_dir(&frames)
        .expect("frames dir")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(".png"))
        })
        .count();
    assert_eq!(pngs, 9, "--out writes the PNG frames as well");
}

#[test]
fn odd_sizes_are_padded_for_h264_and_say_so() {
    let d = tempfile::tempdir().expect("dir");
    let video = d.path().join("odd.mp4");
    let output = ok(render(&[
        "--set",
        "sim.duration=0.2",
        "--fps",
        "10",
        "--size",
        "161x99",
        "--msaa",
        "1",
    ])
    .arg("--video")
    .arg(&video)
    .output()
    .expect("runs"));
    let (_, w, h, frames, _, _) = probe(&video);
    assert_eq!((w, h, frames), (162, 100, 3));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("162x100") && stderr.contains("161x99"),
        "the padding is reported: {stderr}"
    );
}

#[test]
fn a_missing_ffmpeg_is_exit_2_with_the_install_hint_before_any_work() {
    let d = tempfile::tempdir().expect("dir");
    let video = d.path().join("run.mp4");
    let frames = d.path().join("frames");
    // A PATH holding nothing: ffmpeg cannot be found.
    let empty = d.path().join("empty-bin");
    std::fs::create_dir(&empty).expect("dir");
    let output = render(&["--set", "sim.duration=0.5", "--size", "64x64"])
        .arg("--video")
        .arg(&video)
        .arg("--out")
        .arg(&frames)
        .env("PATH", &empty)
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("ffmpeg") && stderr.contains("apt-get install ffmpeg"),
        "{stderr}"
    );
    assert!(!video.exists() && !frames.exists(), "nothing written");
}

#[test]
fn an_unknown_video_extension_is_refused_naming_the_flag() {
    let d = tempfile::tempdir().expect("dir");
    let output = render(&["--size", "64x64"])
        .arg("--video")
        .arg(d.path().join("run.avi"))
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("--video") && stderr.contains(".mp4"),
        "{stderr}"
    );
}
