//! The promises the README makes about faults, one test per class: a newcomer's first run, writes that fail
//! mid-run, sizes the device cannot hold, special output paths, several outputs all or nothing, interrupts,
//! two runs on one directory, one exit status per class of error, messages, whole-step durations.

mod common;

use common::{signal, spawn, wait_for};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"))
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

/// Waits for `child` at most `limit`; a run still going then is a hang, and fails the test.
fn wait_at_most(mut child: Child, limit: Duration, what: &str) -> Output {
    let started = Instant::now();
    loop {
        if child.try_wait().expect("poll").is_some() {
            return child.wait_with_output().expect("output");
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let output = child.wait_with_output().expect("output");
            panic!(
                "{what} still running after {limit:?} (a hang); stderr: {}",
                String::from_utf8_lossy(&output.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn run(mut cmd: Command, what: &str) -> Output {
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    // A binary copied for `unprivileged` can be busy for a moment: a process another test thread forked while
    // the copy was open for writing holds it until it execs, and exec then fails with ETXTBSY (status 126).
    for _ in 0..10 {
        let o = wait_at_most(cmd.spawn().expect("spawn"), Duration::from_secs(120), what);
        if !(o.status.code() == Some(126) && stderr(&o).contains("Text file busy")) {
            return o;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    panic!("{what}: the copied binary stayed busy (ETXTBSY) for a second");
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file name in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Fails if any temporary file of this tool is left anywhere under `dir`.
fn assert_no_temporaries(dir: &Path) {
    for entry in walk(dir) {
        let name = entry.file_name().map(|n| n.to_string_lossy().into_owned());
        assert!(
            !name.is_some_and(|n| n.ends_with(".partial")),
            "temporary file left: {}",
            entry.display()
        );
    }
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                out.extend(walk(&path));
            }
            out.push(path);
        }
    }
    out
}

/// Every PNG under `dir` decodes: no frame is half-written.
fn assert_whole_pngs(dir: &Path) {
    for path in walk(dir) {
        if path.extension().is_some_and(|e| e == "png") {
            image::open(&path).unwrap_or_else(|e| panic!("{} is not whole: {e}", path.display()));
        }
    }
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// A command that runs this tool where writing into `dir` is refused: `dir` is made read-only, and as root
/// (whom permissions do not stop) the tool runs as `nobody` from a copy of the binary it can execute.
fn unprivileged(scratch: &Path) -> Command {
    if !is_root() {
        return bin();
    }
    let copy_dir = scratch.join("bin");
    std::fs::create_dir_all(&copy_dir).expect("bin dir");
    let copy = copy_dir.join("mecanum-mrac");
    std::fs::copy(env!("CARGO_BIN_EXE_mecanum-mrac"), &copy).expect("copy binary");
    set_mode(scratch, 0o755);
    set_mode(&copy_dir, 0o755);
    set_mode(&copy, 0o755);
    let mut cmd = Command::new("setpriv");
    cmd.args([
        "--reuid=65534",
        "--regid=65534",
        "--clear-groups",
        "--reset-env",
    ])
    .arg(&copy);
    cmd
}

fn set_mode(path: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).expect("chmod");
}

/// Runs the tool with files limited to `bytes` (RLIMIT_FSIZE), the stand-in for a full disk.
fn with_file_size_limit(bytes: u64) -> Command {
    let mut cmd = Command::new("prlimit");
    cmd.arg(format!("--fsize={bytes}"))
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_mecanum-mrac"));
    cmd
}

// 1. First run -------------------------------------------------------------------------------------------------

/// The README's run command, as the arguments after `cargo run --release --` of its headless branch.
fn readme_render_arguments() -> Vec<String> {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README");
    let line = readme
        .lines()
        .find(|l| l.contains("cargo run --release -- render"))
        .expect("the README's run command renders headless without a display");
    let after = line
        .split("cargo run --release -- ")
        .nth(1)
        .expect("arguments");
    let command = after
        .split(';')
        .next()
        .expect("up to the end of the branch");
    command.split_whitespace().map(str::to_string).collect()
}

#[test]
fn a_newcomers_first_render_creates_its_directory_and_prints_no_error() {
    let arguments = readme_render_arguments();
    let end = arguments
        .iter()
        .position(|a| a == "--end")
        .expect("the README command names --end");
    for backend in common::backends() {
        let d = tmp();
        let mut args = arguments.clone();
        // The README's 10 s would take minutes in a debug build; the rest is verbatim.
        args[end + 1] = "0.1".to_string();
        let mut cmd = bin();
        cmd.args(&args)
            .args(["--backend", &backend.to_string(), "--size", "320x180"])
            .current_dir(d.path())
            .env_remove("XDG_RUNTIME_DIR")
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY");
        let o = run(cmd, "first render");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(
            !err.lines().any(|l| l.to_lowercase().starts_with("error")),
            "a successful run printed an error line: {err}"
        );
        let out = d
            .path()
            .join(&args[args.iter().position(|a| a == "--out").expect("--out") + 1]);
        assert!(out.join("frame_000003.png").is_file(), "{:?}", names(&out));
        assert!(out.join("manifest.json").is_file());
    }
    let d = tmp();
    let mut cmd = bin();
    cmd.args(["figures", "--set", "sim.duration=2", "--out", "a/b/figures"])
        .current_dir(d.path())
        .env_remove("XDG_RUNTIME_DIR");
    let o = run(cmd, "figures");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        names(&d.path().join("a/b/figures")),
        ["paper-slope.png", "paper-slope.svg"]
    );
}

// 2. A write that fails mid-run ends the run -------------------------------------------------------------------

#[test]
fn a_full_disk_ends_render_simulate_and_figures_with_status_1_and_only_whole_files() {
    let d = tmp();
    let frames = d.path().join("frames");
    let mut cmd = with_file_size_limit(20_000);
    cmd.args([
        "render", "--size", "320x240", "--msaa", "1", "--end", "5", "--out",
    ])
    .arg(&frames);
    let o = run(cmd, "render on a full disk");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("frame_") && err.contains("File too large"),
        "names the frame and the OS error: {err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!frames.join("manifest.json").exists());
    assert_no_temporaries(d.path());
    assert_whole_pngs(d.path());

    let mut cmd = with_file_size_limit(100_000);
    cmd.args(["simulate", "--sample-hz", "1000", "--out"])
        .arg(d.path().join("run.csv"))
        .arg("--metrics")
        .arg(d.path().join("m.json"));
    let o = run(cmd, "simulate on a full disk");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("run.csv") && stderr(&o).contains("File too large"));
    assert!(!d.path().join("run.csv").exists() && !d.path().join("m.json").exists());

    // A recording (about 1.2 MB for the 40 s) is written in one go at the end: it fails there, as whole.
    let mut cmd = with_file_size_limit(100_000);
    cmd.args(["simulate", "--out"])
        .arg(d.path().join("run.mcap"))
        .arg("--metrics")
        .arg(d.path().join("m.json"));
    let o = run(cmd, "simulate a recording on a full disk");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("run.mcap") && stderr(&o).contains("File too large"));
    assert!(!d.path().join("run.mcap").exists() && !d.path().join("m.json").exists());
    assert_no_temporaries(d.path());

    let mut cmd = with_file_size_limit(30_000);
    cmd.args(["figures", "--set", "sim.duration=2", "--out"])
        .arg(d.path().join("figs"));
    let o = run(cmd, "figures on a full disk");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        names(&d.path().join("figs")).is_empty(),
        "neither figure appears: {:?}",
        names(&d.path().join("figs"))
    );
    assert_no_temporaries(d.path());
}

#[test]
fn a_read_only_directory_ends_every_command_with_status_1() {
    let d = tmp();
    let ro = d.path().join("ro");
    std::fs::create_dir(&ro).expect("mkdir");
    std::fs::create_dir(ro.join("frames")).expect("mkdir");
    set_mode(&ro.join("frames"), 0o555);
    set_mode(&ro, 0o555);
    for (args, what) in [
        (
            vec!["simulate", "--set", "sim.duration=1", "--out", "ro/run.csv"],
            "ro/run.csv",
        ),
        (
            vec![
                "render",
                "--end",
                "0.2",
                "--size",
                "64x48",
                "--out",
                "ro/frames",
            ],
            "ro/frames/frame_000000.png",
        ),
        (
            vec!["figures", "--set", "sim.duration=1", "--out", "ro"],
            "ro/paper-slope.png",
        ),
    ] {
        let mut cmd = unprivileged(d.path());
        cmd.args(&args).current_dir(d.path());
        let o = run(cmd, what);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(what) && err.contains("Permission denied"),
            "{args:?}: {err}"
        );
        assert!(
            !err.contains(".partial"),
            "no temporary name in the message: {err}"
        );
    }
    assert_eq!(names(&ro), ["frames"]);
    assert!(names(&ro.join("frames")).is_empty());
}

// 3. Sizes and counts the machine cannot hold ------------------------------------------------------------------

#[test]
fn frames_and_counts_beyond_the_device_are_refused_before_any_work() {
    for backend in common::backends() {
        let d = tmp();
        let out = d.path().join("f");
        let b = backend.to_string();
        for (args, pieces) in [
            (
                vec!["--size", "16384x4097", "--msaa", "1"],
                vec!["--size = 16384x4097", "readback buffer", "16384x4096"],
            ),
            (
                vec!["--size", "100000x10"],
                vec!["--size = 100000x10", "limit"],
            ),
            (
                vec!["--fps", "1e300"],
                vec!["--fps = 1e300", "1000000 frames", "largest --fps"],
            ),
            (
                vec!["--fps", "1e19"],
                vec!["--fps = 1e19", "1000000 frames"],
            ),
        ] {
            let mut cmd = bin();
            cmd.args(["render", "--backend", &b, "--out"])
                .arg(&out)
                .args(&args);
            let o = run(cmd, "oversized render");
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{b} {args:?}: {err}");
            for p in pieces {
                assert!(err.contains(p), "{b} {args:?}: lacks {p:?}: {err}");
            }
            assert!(!err.contains("panicked"), "{err}");
            assert!(!out.exists(), "nothing created before the refusal");
        }
    }
}

// 4. Special output paths ----------------------------------------------------------------------------------------

fn simulate_to(out: &Path) -> Output {
    let mut cmd = bin();
    cmd.args(["simulate", "--set", "sim.duration=1", "--out"])
        .arg(out);
    run(cmd, "simulate")
}

fn reference_csv() -> Vec<u8> {
    let mut cmd = bin();
    cmd.args(["simulate", "--set", "sim.duration=1", "--out", "-"]);
    let o = run(cmd, "simulate to stdout");
    assert!(o.status.success(), "{}", stderr(&o));
    o.stdout
}

#[test]
fn devices_fifos_and_stdout_are_written_in_place_and_links_kept() {
    use std::os::unix::fs::FileTypeExt;
    let expected = reference_csv();
    let d = tmp();
    // As root a broken tool could replace the system's /dev/null, so root tests a null device of its own.
    let null = if is_root() {
        let own = d.path().join("null");
        let made = Command::new("mknod")
            .arg(&own)
            .args(["c", "1", "3"])
            .status()
            .expect("mknod");
        assert!(made.success(), "mknod a null device");
        own
    } else {
        PathBuf::from("/dev/null")
    };
    let o = simulate_to(&null);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::metadata(&null)
            .expect("null")
            .file_type()
            .is_char_device(),
        "{} is still the device",
        null.display()
    );

    let mut cmd = bin();
    cmd.args([
        "simulate",
        "--set",
        "sim.duration=1",
        "--out",
        "/dev/stdout",
    ]);
    let o = run(cmd, "simulate to /dev/stdout");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, expected, "/dev/stdout equals --out -");

    let fifo = d.path().join("pipe");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(&fifo).expect("read the fifo"))
    };
    let o = simulate_to(&fifo);
    if !o.status.success() {
        // Release the reader, which waits for a writer, before failing.
        let _ = std::fs::OpenOptions::new().write(true).open(&fifo);
        panic!("writing into a FIFO failed: {}", stderr(&o));
    }
    assert_eq!(
        reader.join().expect("reader"),
        expected,
        "the FIFO got the CSV"
    );
    assert!(
        std::fs::symlink_metadata(&fifo)
            .expect("fifo")
            .file_type()
            .is_fifo()
    );

    let target = d.path().join("real.csv");
    std::fs::write(&target, "old").expect("old");
    let link = d.path().join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).expect("symlink");
    let o = simulate_to(&link);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink(),
        "the link stays a link"
    );
    assert_eq!(std::fs::read(&target).expect("target"), expected);
    let mut expected_names = vec!["link.csv", "pipe", "real.csv"];
    if is_root() {
        expected_names.insert(1, "null");
    }
    assert_eq!(names(d.path()), expected_names);
}

// 5. Several outputs are all or nothing --------------------------------------------------------------------------

#[test]
fn outputs_of_one_run_appear_together_or_not_at_all() {
    let d = tmp();
    let ro = d.path().join("ro");
    std::fs::create_dir(&ro).expect("mkdir");
    set_mode(&ro, 0o555);
    let mut cmd = unprivileged(d.path());
    cmd.args([
        "simulate",
        "--set",
        "sim.duration=1",
        "--out",
        "run.csv",
        "--metrics",
        "ro/m.json",
    ])
    .current_dir(d.path());
    set_mode(d.path(), 0o777);
    let o = run(cmd, "simulate with an unwritable metrics file");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("ro/m.json"), "{}", stderr(&o));
    assert!(
        !d.path().join("run.csv").exists(),
        "no CSV without its metrics"
    );
    assert_no_temporaries(d.path());

    let e = tmp();
    for (out, metrics) in [("x.csv", "x.csv"), ("x.csv", "./sub/../x.csv")] {
        std::fs::create_dir_all(e.path().join("sub")).expect("sub");
        let mut cmd = bin();
        cmd.args([
            "simulate",
            "--set",
            "sim.duration=1",
            "--out",
            out,
            "--metrics",
            metrics,
        ])
        .current_dir(e.path());
        let o = run(cmd, "one file named twice");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("--out and --metrics both name"), "{err}");
        assert_eq!(names(e.path()), ["sub"]);
    }
}

// 6. Interrupts -------------------------------------------------------------------------------------------------

/// The temporary file of `name` in `dir`, once it appears.
fn wait_for_temporary(dir: &Path, name: &str, child: &mut Child) -> PathBuf {
    let started = Instant::now();
    loop {
        if let Some(found) = names(dir)
            .into_iter()
            .find(|n| n.starts_with(&format!(".{name}.")) && n.ends_with(".partial"))
        {
            return dir.join(found);
        }
        assert!(child.try_wait().expect("poll").is_none(), "ended too soon");
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no temporary file"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn signals_remove_temporaries_and_exit_128_plus_the_signal() {
    let d = tmp();
    let frames = d.path().join("frames");
    let mut cmd = bin();
    cmd.args([
        "render", "--size", "160x120", "--msaa", "1", "--fps", "100", "--out",
    ])
    .arg(&frames);
    let mut child = spawn(cmd);
    wait_for(&frames.join("frame_000002.png"), &mut child);
    signal(&child, "INT");
    let o = wait_at_most(child, Duration::from_secs(60), "render after SIGINT");
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("interrupted by SIGINT"),
        "{}",
        stderr(&o)
    );
    assert!(
        !frames.join("manifest.json").exists(),
        "no manifest for an interrupted render"
    );
    assert_no_temporaries(d.path());
    assert_whole_pngs(d.path());

    let long_run = ["--set", "sim.duration=20000", "--sample-hz", "1"];
    let mut cmd = bin();
    cmd.arg("simulate")
        .args(long_run)
        .arg("--out")
        .arg(d.path().join("run.csv"));
    let mut child = spawn(cmd);
    wait_for_temporary(d.path(), "run.csv", &mut child);
    signal(&child, "TERM");
    let o = wait_at_most(child, Duration::from_secs(60), "simulate after SIGTERM");
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(!d.path().join("run.csv").exists());
    assert_no_temporaries(d.path());

    // A recording's scenario may take at most 10⁷ steps (its readers simulate it again).
    let mut cmd = bin();
    cmd.arg("simulate")
        .args(["--set", "sim.duration=9000", "--sample-hz", "1"])
        .arg("--out")
        .arg(d.path().join("run.mcap"));
    let mut child = spawn(cmd);
    wait_for_temporary(d.path(), "run.mcap", &mut child);
    signal(&child, "TERM");
    let o = wait_at_most(child, Duration::from_secs(60), "a recording after SIGTERM");
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    assert!(!d.path().join("run.mcap").exists());
    assert_no_temporaries(d.path());

    // figures writes nothing until it has simulated; SIGHUP arrives while it does.
    let mut cmd = bin();
    cmd.arg("figures")
        .args(long_run)
        .arg("--out")
        .arg(d.path().join("figs"));
    let mut child = spawn(cmd);
    wait_for(&d.path().join("figs"), &mut child);
    signal(&child, "HUP");
    let o = wait_at_most(child, Duration::from_secs(60), "figures after SIGHUP");
    assert_eq!(o.status.code(), Some(129), "{}", stderr(&o));
    assert!(names(&d.path().join("figs")).is_empty());
}

#[test]
fn a_killed_runs_temporary_file_is_removed_by_the_next_run() {
    let d = tmp();
    let mut cmd = bin();
    cmd.args([
        "simulate",
        "--set",
        "sim.duration=20000",
        "--sample-hz",
        "1",
        "--out",
    ])
    .arg(d.path().join("run.csv"));
    let mut child = spawn(cmd);
    let temporary = wait_for_temporary(d.path(), "run.csv", &mut child);
    signal(&child, "KILL");
    let _ = wait_at_most(child, Duration::from_secs(60), "simulate after SIGKILL");
    assert!(
        temporary.exists(),
        "SIGKILL cannot be caught: the file stays"
    );
    let o = simulate_to(&d.path().join("other.csv"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !temporary.exists(),
        "the next run into the directory removed it"
    );
    assert_eq!(names(d.path()), ["other.csv"]);
}

// 7. Concurrent runs into one directory -------------------------------------------------------------------------

#[test]
fn a_second_render_into_a_directory_in_use_is_refused() {
    let d = tmp();
    let frames = d.path().join("frames");
    let mut cmd = bin();
    cmd.args([
        "render", "--size", "160x120", "--msaa", "1", "--fps", "100", "--out",
    ])
    .arg(&frames);
    let mut first = spawn(cmd);
    wait_for(&frames.join("frame_000000.png"), &mut first);
    let mut cmd = bin();
    cmd.args([
        "render",
        "--size",
        "160x120",
        "--msaa",
        "1",
        "--end",
        "1",
        "--overwrite",
        "--out",
    ])
    .arg(&frames);
    let o = run(cmd, "second render");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("another mecanum-mrac process") && err.contains(&frames.display().to_string()),
        "{err}"
    );
    signal(&first, "INT");
    let o = wait_at_most(first, Duration::from_secs(60), "first render");
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
}

#[test]
fn overwrite_removes_the_frames_the_new_render_does_not_write() {
    let d = tmp();
    let frames = d.path().join("frames");
    let render = |end: &str| {
        let mut cmd = bin();
        cmd.args([
            "render",
            "--size",
            "64x48",
            "--msaa",
            "1",
            "--fps",
            "5",
            "--overwrite",
            "--end",
            end,
        ])
        .arg("--out")
        .arg(&frames);
        let o = run(cmd, "render");
        assert!(o.status.success(), "{}", stderr(&o));
    };
    render("1");
    std::fs::write(frames.join("notes.txt"), "mine").expect("a file of the user's");
    render("0.4");
    assert_eq!(
        names(&frames),
        [
            "frame_000000.png",
            "frame_000001.png",
            "frame_000002.png",
            "manifest.json",
            "notes.txt"
        ]
    );
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(frames.join("manifest.json")).expect("manifest"),
    )
    .expect("json");
    assert_eq!(manifest["frame_count"], 3);
}

// 8. One error class, one exit code -----------------------------------------------------------------------------

#[test]
fn each_class_of_error_has_one_exit_status_in_every_command() {
    let d = tmp();
    std::fs::write(d.path().join("a-file"), "x").expect("file");
    std::fs::create_dir(d.path().join("a-dir")).expect("dir");
    let in_dir = |args: &[&str]| {
        let mut cmd = bin();
        cmd.args(args)
            .args(["--set", "sim.duration=0.5"])
            .current_dir(d.path());
        run(cmd, "command")
    };
    // Something the user named that cannot take the output: 2, before any work.
    for args in [
        &["simulate", "--out", "a-file/run.csv"][..],
        &["simulate", "--out", "a-dir"],
        &["simulate", "--out", "x.csv", "--metrics", "a-dir"],
        &["render", "--end", "0", "--out", "a-file"],
        &["render", "--end", "0", "--out", "a-file/frames"],
        &["figures", "--out", "a-file"],
        &["figures", "--out", "a-file/figs"],
    ] {
        let o = in_dir(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("a-"),
            "{args:?} names the path: {}",
            stderr(&o)
        );
    }
    assert_eq!(names(d.path()), ["a-dir", "a-file"], "nothing written");
    // A missing parent is created, by every command alike.
    for args in [
        &[
            "simulate",
            "--out",
            "new/a/run.csv",
            "--metrics",
            "new/b/m.json",
        ][..],
        &[
            "render",
            "--end",
            "0",
            "--size",
            "32x24",
            "--out",
            "new/c/frames",
        ],
        &["figures", "--out", "new/d/figs"],
    ] {
        let o = in_dir(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    }
    let help = run(
        {
            let mut c = bin();
            c.arg("--help");
            c
        },
        "help",
    );
    let text = String::from_utf8_lossy(&help.stdout);
    for piece in [
        "1 a file-system operation failed",
        "2 invalid input",
        "3 a simulation diverged",
        "130",
    ] {
        assert!(text.contains(piece), "--help lacks {piece:?}: {text}");
    }
}

// 9. Messages ----------------------------------------------------------------------------------------------------

fn message_of(args: &[&str]) -> String {
    let d = tmp();
    let mut cmd = bin();
    cmd.args(args).current_dir(d.path());
    let o = run(cmd, "bad input");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(names(d.path()).is_empty(), "nothing written for {args:?}");
    err
}

#[test]
fn messages_are_printed_once_and_blame_what_the_user_changed() {
    let sim = |set: &str| message_of(&["simulate", "--out", "x.csv", "--set", set]);
    let slope = sim("terrain.slope=2");
    assert_eq!(slope.matches("terrain.slope = 2").count(), 1, "{slope}");
    let mass = sim("robot.mass=1e-300");
    assert!(mass.starts_with("error: robot.mass = 1e-300:"), "{mass}");
    let heavy = sim("robot.mass=1000");
    assert!(
        heavy.starts_with("error: robot.mass = 1000") && heavy.contains("robot.inertia = 3.46"),
        "{heavy}"
    );
    let regressor = sim("controller.regressor=1.5");
    assert!(
        regressor.contains("controller.regressor = 1.5")
            && regressor.contains("\"matched\", \"printed\""),
        "{regressor}"
    );
    let table = sim("robot.mass={a=1}");
    assert!(!table.contains("valid here: )"), "{table}");
    assert!(table.contains("robot.mass"), "{table}");
    let tiny = sim("sim.dt=1e-200");
    assert!(
        !tiny.contains(&"0".repeat(12)),
        "numbers are compact: {tiny}"
    );
    let huge = sim("sim.duration=1e300");
    assert!(
        !huge.contains(&"0".repeat(12)),
        "numbers are compact: {huge}"
    );
    let long = sim(&format!("robot.mass={}", "x".repeat(5000)));
    assert!(
        long.len() < 400 && long.contains("expected a number"),
        "a long value is cut, the rest of the message kept: {long}"
    );
}

#[test]
fn file_messages_name_the_problem_and_negative_numbers_are_values() {
    let d = tmp();
    let file = d.path().join("noname.toml");
    std::fs::write(&file, "[robot]\nmass = 2.0\n").expect("write");
    let err = message_of(&[
        "simulate",
        "--out",
        "x.csv",
        "--scenario",
        file.to_str().expect("utf8"),
    ]);
    assert!(err.starts_with("error: missing field `name`"), "{err}");
    let err = message_of(&["simulate", "--out", "x.csv", "--sample-hz", "-1"]);
    assert!(err.contains("--sample-hz = -1"), "{err}");
    let err = message_of(&["render", "--out", "f", "--start", "-1"]);
    assert!(err.contains("--start = -1"), "{err}");
    let err = message_of(&["render", "--out", "f", "--msaa", "-1"]);
    assert!(
        err.contains("--msaa = -1") && err.contains("1 or 4"),
        "{err}"
    );
    let e = tmp();
    let a_file = e.path().join("f");
    std::fs::write(&a_file, "x").expect("write");
    let mut cmd = bin();
    cmd.args(["figures", "--out"]).arg(&a_file);
    let o = run(cmd, "figures into a file");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is a file, not a directory"),
        "{}",
        stderr(&o)
    );
}

// 10. Whole-step durations ---------------------------------------------------------------------------------------

#[test]
fn durations_must_be_whole_steps_whatever_the_step() {
    let err = message_of(&[
        "simulate",
        "--out",
        "x.csv",
        "--set",
        "sim.dt=3e-11",
        "--set",
        "sim.duration=1e-10",
    ]);
    assert!(
        err.contains("sim.duration = 1e-10") && err.contains("whole number of steps"),
        "{err}"
    );
    let d = tmp();
    let mut cmd = bin();
    cmd.args([
        "simulate",
        "--set",
        "sim.dt=3e-11",
        "--set",
        "sim.duration=3e-10",
        "--sample-hz",
    ])
    .arg(format!("{}", 1.0 / 3e-11))
    .arg("--out")
    .arg(d.path().join("x.csv"));
    let o = run(cmd, "ten steps of 30 ps");
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn ci_runs_the_readmes_test_command_verbatim() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README");
    let ci = std::fs::read_to_string(root.join(".ci/run")).expect(".ci/run");
    let block = readme
        .split("```sh")
        .find(|b| b.contains("cargo test"))
        .and_then(|b| b.split("```").next())
        .expect("a test block in the README");
    let lines: Vec<&str> = block.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(lines.len() >= 2, "set-up and test lines: {lines:?}");
    let ci_lines: Vec<&str> = ci.lines().collect();
    let found = ci_lines.windows(lines.len()).any(|w| w == lines.as_slice());
    assert!(
        found,
        ".ci/run lacks the README's test command verbatim:\n{block}"
    );
}
