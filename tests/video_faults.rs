//! `render --video` is whole or absent: a full disk (a real tmpfs), and ffmpeg programs that write nothing, a
//! cut file, stop reading, fail, hang, or hang on `-version` each end with exit 1 or 2 and a message within a
//! bounded time and leave no file; a hang-up to the process group gives 129; a render killed with SIGKILL
//! leaves nothing that the next render into that directory keeps. Needs Debian's `ffmpeg` (and `ffprobe`) and
//! root for the tmpfs mount; without them these tests fail.

mod common;

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn render(dir: &Path, video: &Path) -> Command {
    render_with(dir, video, &["--set", "sim.duration=1", "--fps", "30"])
}

fn render_with(dir: &Path, video: &Path, args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"));
    cmd.arg("render")
        .args(args)
        .args(["--size", "160x120", "--msaa", "1", "--video"])
        .arg(video)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    cmd
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Waits at most `limit` for `child`; still running is a hang.
fn wait_at_most(mut child: Child, limit: Duration, what: &str) -> Output {
    let started = Instant::now();
    loop {
        if child.try_wait().expect("poll").is_some() {
            return child.wait_with_output().expect("output");
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let o = child.wait_with_output().expect("output");
            panic!("{what}: still running after {limit:?}: {}", stderr(&o));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A directory with an `ffmpeg` that behaves as `script` says (after answering `-version`, unless the script
/// handles that itself) and the real `ffprobe`.
fn fake_ffmpeg(dir: &Path, script: &str, answers_version: bool) -> PathBuf {
    let bin = dir.join("fake-bin");
    std::fs::create_dir_all(&bin).expect("dir");
    let version = if answers_version {
        "case \"$1\" in -version) echo 'ffmpeg version fake'; exit 0;; esac\n"
    } else {
        ""
    };
    let text =
        format!("#!/bin/sh\n{version}out=\"\"\nfor a in \"$@\"; do out=\"$a\"; done\n{script}\n");
    let path = bin.join("ffmpeg");
    std::fs::write(&path, text).expect("write");
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).expect("chmod");
    let ffprobe = which("ffprobe");
    std::os::unix::fs::symlink(ffprobe, bin.join("ffprobe")).expect("link");
    bin
}

fn which(program: &str) -> PathBuf {
    std::env::var("PATH")
        .unwrap_or_default()
        .split(':')
        .map(|d| Path::new(d).join(program))
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("{program} is not installed (Debian's ffmpeg package)"))
}

fn with_path(cmd: &mut Command, bin: &Path) {
    cmd.env(
        "PATH",
        format!(
            "{}:{}",
            bin.display(),
            std::env::var("PATH").unwrap_or_default()
        ),
    );
}

#[test]
fn ffmpegs_that_fail_in_every_way_leave_no_video_and_say_why() {
    let cases: [(&str, &str, bool, i32, &str); 6] = [
        (
            "writes nothing, exits 0",
            "cat >/dev/null; exit 0",
            true,
            1,
            "not a whole video",
        ),
        (
            "writes 8192 bytes of a cut file, exits 0",
            "cat >/dev/null; head -c 8192 /dev/zero > \"$out\"; exit 0",
            true,
            1,
            "not a whole video",
        ),
        (
            "exits 0 without reading",
            "exit 0",
            true,
            1,
            "ffmpeg stopped taking frames",
        ),
        (
            "fails after a few frames",
            "head -c 100000 >/dev/null; echo 'Conversion failed!' >&2; exit 1",
            true,
            1,
            "Conversion failed!",
        ),
        (
            "never reads, never exits",
            "sleep 600",
            true,
            1,
            "gave no sign of work",
        ),
        ("hangs on -version", "sleep 600", false, 2, "did not answer"),
    ];
    for (what, script, answers_version, code, piece) in cases {
        let d = tempfile::tempdir().expect("dir");
        let bin = fake_ffmpeg(d.path(), script, answers_version);
        let out_dir = d.path().join("out");
        std::fs::create_dir(&out_dir).expect("dir");
        let video = out_dir.join("run.mp4");
        let mut cmd = render(d.path(), &video);
        with_path(&mut cmd, &bin);
        cmd.env("MECANUM_FFMPEG_SILENCE_S", "2");
        let started = Instant::now();
        let o = wait_at_most(cmd.spawn().expect("spawn"), Duration::from_secs(120), what);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{what}: {err}");
        assert!(err.contains(piece), "{what}: {err}");
        assert!(err.starts_with("error: "), "{what}: a message: {err}");
        assert!(
            names(&out_dir).is_empty(),
            "{what}: left {:?}",
            names(&out_dir)
        );
        // Silence is noticed within the limit (2 s here) plus the render's own time.
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "{what}: {:?}",
            started.elapsed()
        );
    }
}

/// A small tmpfs at `at`, unmounted when dropped.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(at: &Path, size: &str) -> Self {
        std::fs::create_dir_all(at).expect("dir");
        let status = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(at)
            .status()
            .expect("mount runs");
        assert!(
            status.success(),
            "mounting a tmpfs (a full disk) needs root and CAP_SYS_ADMIN"
        );
        Self(at.to_path_buf())
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_leaves_no_video_and_exits_1_for_every_format() {
    for ext in ["mp4", "webm", "gif"] {
        let d = tempfile::tempdir().expect("dir");
        let disk = Tmpfs::mount(&d.path().join("disk"), "4k");
        let video = disk.0.join(format!("run.{ext}"));
        let o = wait_at_most(
            render(d.path(), &video).spawn().expect("spawn"),
            Duration::from_secs(120),
            ext,
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{ext}: {err}");
        assert!(
            err.contains("No space left on device") || err.contains("not a whole video"),
            "{ext}: {err}"
        );
        assert!(
            names(&disk.0).is_empty(),
            "{ext}: left {:?}",
            names(&disk.0)
        );
    }
}

#[test]
fn a_hang_up_to_the_process_group_gives_129_and_leaves_nothing() {
    for (signal, code) in [("HUP", 129), ("INT", 130), ("TERM", 143)] {
        let d = tempfile::tempdir().expect("dir");
        let video = d.path().join("run.mp4");
        // Long enough to be caught while frames flow into ffmpeg.
        let mut cmd = render_with(d.path(), &video, &["--end", "20", "--fps", "100"]);
        cmd.process_group(0);
        let mut child = cmd.spawn().expect("spawn");
        let started = Instant::now();
        while !names(d.path()).iter().any(|n| n.ends_with(".partial")) {
            assert!(
                child.try_wait().expect("poll").is_none(),
                "{signal}: ended too soon"
            );
            assert!(started.elapsed() < Duration::from_secs(60), "{signal}");
            std::thread::sleep(Duration::from_millis(10));
        }
        std::thread::sleep(Duration::from_millis(300));
        // The whole group, as a closing terminal does.
        let sent = Command::new("kill")
            .args(["-s", signal, "--"])
            .arg(format!("-{}", child.id()))
            .status()
            .expect("kill");
        assert!(sent.success());
        let o = wait_at_most(child, Duration::from_secs(60), signal);
        assert_eq!(o.status.code(), Some(code), "{signal}: {}", stderr(&o));
        assert!(
            names(d.path()).is_empty(),
            "{signal}: {:?}",
            names(d.path())
        );
    }
}

#[test]
fn a_killed_renders_leftovers_are_gone_after_the_next_render_into_its_directory() {
    let d = tempfile::tempdir().expect("dir");
    let video = d.path().join("run.mp4");
    let mut cmd = render_with(d.path(), &video, &["--end", "20", "--fps", "100"]);
    let mut child = cmd.spawn().expect("spawn");
    let started = Instant::now();
    while !names(d.path()).iter().any(|n| n.ends_with(".partial")) {
        assert!(child.try_wait().expect("poll").is_none(), "ended too soon");
        assert!(started.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(300));
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    // The orphaned ffmpeg may still be finishing; whatever it writes goes into the killed render's temporary
    // file, which the next render removes.
    let again = wait_at_most(
        render(d.path(), &video).spawn().expect("spawn"),
        Duration::from_secs(120),
        "the next render",
    );
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    std::thread::sleep(Duration::from_secs(3));
    assert_eq!(names(d.path()), ["run.mp4"]);
}
