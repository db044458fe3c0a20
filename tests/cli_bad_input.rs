//! Every class of bad input: a non-zero exit, one clear message naming the field, the value and what is
//! allowed, no panic, and no output file left behind.

use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"))
}

fn simulate(dir: &Path, args: &[&str]) -> Output {
    let out = dir.join("run.csv");
    let mut cmd = bin();
    cmd.args(["simulate", "--out"]).arg(&out).args(args);
    cmd.output().expect("runs")
}

/// Asserts exit code 2, that stderr contains every piece, that nothing panicked and no file was written.
fn assert_invalid(dir: &Path, output: &Output, pieces: &[&str]) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "exit code; stderr: {stderr}");
    for piece in pieces {
        assert!(stderr.contains(piece), "stderr lacks {piece:?}: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "one message: {stderr}"
    );
    let leftovers: Vec<_> = std::fs::read_dir(dir).expect("dir").collect();
    assert!(leftovers.is_empty(), "files left behind: {leftovers:?}");
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

#[test]
fn unknown_field_names_the_nearest_valid_one() {
    let d = tmp();
    let o = simulate(d.path(), &["--set", "terrain.slop=0.1"]);
    assert_invalid(
        d.path(),
        &o,
        &["terrain.slop", "did you mean `terrain.slope`"],
    );
    let file = d.path().join("s.toml");
    std::fs::write(&file, "name = \"x\"\n[controler]\nk = [1.0, 1.0, 1.0]\n").expect("write");
    let o = simulate(d.path(), &["--scenario", file.to_str().expect("utf8")]);
    std::fs::remove_file(&file).expect("rm");
    assert_invalid(d.path(), &o, &["controler", "did you mean `controller`"]);
}

#[test]
fn wrong_type_names_the_field_and_the_expected_type() {
    let d = tmp();
    let o = simulate(d.path(), &["--set", "robot.mass=heavy"]);
    assert_invalid(d.path(), &o, &["robot.mass", "heavy", "expected a number"]);
    let o = simulate(d.path(), &["--set", "controller.gamma=[1,2,3]"]);
    assert_invalid(d.path(), &o, &["controller.gamma", "length 3", "7"]);
}

#[test]
fn nan_and_infinite_numbers_are_refused() {
    let d = tmp();
    let o = simulate(d.path(), &["--set", "terrain.friction=nan"]);
    assert_invalid(d.path(), &o, &["terrain.friction = NaN", "finite"]);
    let o = simulate(d.path(), &["--set", "reference.x.poly=[0.0, inf]"]);
    assert_invalid(d.path(), &o, &["reference.x.poly", "inf", "finite"]);
    let o = simulate(d.path(), &["--set", "initial.pose=[0.0, nan, 0.0]"]);
    assert_invalid(d.path(), &o, &["initial.pose", "finite"]);
}

#[test]
fn non_positive_physical_quantities_are_refused() {
    let d = tmp();
    for (set, field) in [
        ("robot.mass=0", "robot.mass = 0"),
        ("robot.inertia=-3.46", "robot.inertia = -3.46"),
        ("robot.half_width=0", "robot.half_width = 0"),
        ("robot.half_length=-0.6", "robot.half_length = -0.6"),
        ("robot.wheel_radius=0", "robot.wheel_radius = 0"),
        ("terrain.friction=0", "terrain.friction = 0"),
        ("sim.dt=0", "sim.dt = 0"),
        ("sim.duration=-1", "sim.duration = -1"),
    ] {
        let o = simulate(d.path(), &["--set", set]);
        assert_invalid(d.path(), &o, &[field, "must be positive"]);
    }
}

#[test]
fn gains_must_be_positive() {
    let d = tmp();
    let o = simulate(d.path(), &["--set", "controller.k=[80, 0, 80]"]);
    assert_invalid(
        d.path(),
        &o,
        &["controller.k = [80.0, 0.0, 80.0]", "positive"],
    );
    let o = simulate(
        d.path(),
        &[
            "--set",
            "controller.gamma=[2.5, 10, 10, 10, -0.25, 0.5, 0.5]",
        ],
    );
    assert_invalid(d.path(), &o, &["controller.gamma", "-0.25", "positive"]);
}

#[test]
fn slope_of_ninety_degrees_or_more_is_refused() {
    let d = tmp();
    let o = simulate(d.path(), &["--set", "terrain.slope=1.5707963267948966"]);
    assert_invalid(
        d.path(),
        &o,
        &["terrain.slope = 1.5707963267948966", "|α| < π/2", "radians"],
    );
    let o = simulate(d.path(), &["--set", "terrain.slope=-2"]);
    assert_invalid(d.path(), &o, &["terrain.slope = -2"]);
}

#[test]
fn cog_outside_the_wheel_rectangle_is_refused() {
    let d = tmp();
    let o = simulate(d.path(), &["--set", "robot.cog=[0.5, 0.0]"]);
    assert_invalid(
        d.path(),
        &o,
        &[
            "robot.cog = [0.5, 0.0]",
            "inside the wheel rectangle",
            "l_x = 0.4 m",
        ],
    );
}

#[test]
fn cog_that_lifts_a_wheel_names_the_wheel() {
    let d = tmp();
    // Inside the rectangle, but |x|/lx + |y|/ly = 0.75 + 0.5 > 1: the opposite wheel 3 (rear-left) lifts off.
    let o = simulate(d.path(), &["--set", "robot.cog=[0.3, 0.3]"]);
    assert_invalid(
        d.path(),
        &o,
        &["robot.cog = [0.3, 0.3]", "wheel 3 (rear-left) lifts off"],
    );
    let o = simulate(d.path(), &["--set", "robot.cog=[-0.3, 0.3]"]);
    assert_invalid(d.path(), &o, &["wheel 4 (rear-right) lifts off"]);
}

#[test]
fn sample_rate_must_divide_the_step_rate() {
    let d = tmp();
    let o = simulate(d.path(), &["--sample-hz", "300"]);
    assert_invalid(
        d.path(),
        &o,
        &["--sample-hz = 300", "divide 1/sim.dt = 1000 Hz evenly"],
    );
    let o = simulate(d.path(), &["--sample-hz", "0"]);
    assert_invalid(d.path(), &o, &["--sample-hz = 0"]);
}

#[test]
fn unreadable_scenario_path_is_named() {
    let d = tmp();
    let o = simulate(d.path(), &["--scenario", "/nonexistent/scenario.toml"]);
    assert_invalid(d.path(), &o, &["/nonexistent/scenario.toml", "paper-slope"]);
    let bad = tmp();
    let file = bad.path().join("broken.toml");
    std::fs::write(&file, "name = \"x\"\n[robot\nmass = 1").expect("write");
    let o = simulate(d.path(), &["--scenario", file.to_str().expect("utf8")]);
    assert_invalid(d.path(), &o, &["not valid TOML"]);
}

#[test]
fn an_output_under_a_file_is_named_before_any_work() {
    let d = tmp();
    let file = d.path().join("a-file");
    std::fs::write(&file, "x").expect("write");
    let o = bin()
        .args([
            "simulate",
            "--set",
            "sim.duration=1",
            "--out",
            "-",
            "--metrics",
        ])
        .arg(file.join("m.json"))
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("a-file") && stderr.contains("is a file, not a directory"),
        "{stderr}"
    );
    assert!(
        o.stdout.is_empty(),
        "nothing simulated before the output check"
    );
    let o = bin()
        .args(["figures", "--out"])
        .arg(file.join("figs"))
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is a file, not a directory"));
    assert_eq!(std::fs::read_dir(d.path()).expect("dir").count(), 1);
}

#[test]
fn slope_the_tyres_cannot_hold_is_warned_but_runs() {
    let d = tmp();
    let o = simulate(
        d.path(),
        &[
            "--set",
            "terrain.slope=0.5",
            "--set",
            "terrain.friction=0.5",
            "--set",
            "sim.duration=1",
        ],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("warning: terrain.slope = 0.5") && stderr.contains("cannot hold"),
        "{stderr}"
    );
    assert!(d.path().join("run.csv").is_file());
}

#[test]
fn divergence_writes_what_was_computed_and_exits_non_zero() {
    let d = tmp();
    // K/m·dt = 300·0.01 = 3 is outside RK4's stability region, and μ = 1e9 lets the wheels apply whatever
    // is asked, so the state grows geometrically until it crosses the divergence bounds.
    let metrics = d.path().join("m.json");
    let o = bin()
        .args([
            "simulate",
            "--set",
            "controller.k=[6000, 6000, 6000]",
            "--set",
            "sim.dt=0.01",
        ])
        .args(["--set", "terrain.friction=1e9", "--metrics"])
        .arg(&metrics)
        .arg("--out")
        .arg(d.path().join("run.csv"))
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("diverged at t = ") && stderr.contains(" = "),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
    let csv = std::fs::read_to_string(d.path().join("run.csv")).expect("partial CSV written");
    let rows = csv.lines().count() - 1;
    assert!(
        (3..4001).contains(&rows),
        "rows up to the divergence only: {rows}"
    );
    assert!(csv.lines().skip(1).all(|l| {
        l.split(',')
            .all(|v| v.parse::<f64>().is_ok_and(f64::is_finite))
    }));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).expect("metrics written"))
            .expect("json");
    assert_eq!(json["completed"], false);
    assert!(json["divergence"]["quantity"].is_string());
}

#[test]
fn viewer_flags_are_checked_before_a_window_opens() {
    // No display is needed: each is refused before the window is created.
    for (args, pieces) in [
        (&["--msaa", "2"][..], &["--msaa 2", "1, 4 or auto"][..]),
        (
            &["--start-at", "-1"][..],
            &["--start-at -1", "between 0 and 3600 s"][..],
        ),
        (
            &["--start-at", "inf"][..],
            &["--start-at inf", "between 0 and 3600 s"][..],
        ),
        (
            &["--start-at", "4000"][..],
            &["--start-at 4000", "between 0 and 3600 s"][..],
        ),
    ] {
        let dir = tmp();
        let o = bin()
            .arg("view")
            .args(args)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .current_dir(dir.path())
            .output()
            .expect("runs");
        assert_invalid(dir.path(), &o, pieces);
    }
}
