//! Messages name what the user typed, in the user's words: the option (`--compare-set`, `--vary`), the field
//! they changed, the value as given, no Rust type names, source paths or round-off; endless or oversized
//! input files are refused; the second robot's sampling and divergence; time spans within the run; the
//! payload model.

mod common;

use common::{bin, ok};
use std::process::Output;
use std::time::{Duration, Instant};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn refused(args: &[&str]) -> String {
    let o = bin().args(args).output().expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
    err
}

#[test]
fn the_second_robots_settings_are_blamed_for_what_they_break() {
    let err = refused(&[
        "simulate",
        "--compare-set",
        "robot.mass=1000",
        "--out",
        "/dev/null",
        "--compare-out",
        "-",
    ]);
    assert!(err.contains("--compare-set"), "{err}");
    assert!(
        err.contains("robot.mass = 1000: conflicts with robot.inertia"),
        "{err}"
    );
    let err = refused(&[
        "simulate",
        "--compare-set",
        "sim.dt=0.003",
        "--out",
        "/dev/null",
        "--compare-out",
        "-",
    ]);
    assert!(
        err.contains("sim.dt = 0.003: conflicts with sim.duration"),
        "{err}"
    );
    let err = refused(&[
        "simulate",
        "--compare-set",
        "robot.mass=\"heavy\"",
        "--out",
        "/dev/null",
        "--compare-out",
        "-",
    ]);
    assert!(
        err.contains("(in `--compare-set robot.mass=\"heavy\"`)"),
        "{err}"
    );
}

#[test]
fn a_sweep_points_errors_quote_the_vary_the_user_typed() {
    let d = tempfile::tempdir().expect("dir");
    let out = d.path().join("s");
    let err = refused(&[
        "sweep",
        "--vary",
        "robot.mass=list:\"heavy\",20",
        "--out",
        out.to_str().expect("path"),
    ]);
    assert!(
        err.contains("(in `--vary robot.mass=list:\"heavy\",20`)"),
        "{err}"
    );
    assert!(!err.contains("--set"), "{err}");
}

#[test]
fn messages_use_the_words_of_a_scenario_file_not_rust_types_or_source_paths() {
    for (args, absent, present) in [
        (
            vec!["simulate", "--set", "compare=5", "--out", "/dev/null"],
            "CompareSection",
            "expected a table",
        ),
        (
            vec![
                "simulate",
                "--set",
                "controller.k=[1,2,3,4]",
                "--out",
                "/dev/null",
            ],
            "fewer elements in array",
            "too many elements",
        ),
        (
            vec![
                "simulate",
                "--set",
                "robot.mass=\"x\"",
                "--out",
                "/dev/null",
            ],
            "f64",
            "expected a number",
        ),
        (
            vec![
                "render",
                "--force-scale",
                "1e-300",
                "--out",
                "/tmp/unused-frames",
            ],
            "= 0:",
            "--force-scale = 1e-300: must be between 0.01 and 1000000 N per m",
        ),
    ] {
        let err = refused(&args);
        assert!(!err.contains(absent), "{args:?}: {err}");
        assert!(err.contains(present), "{args:?}: {err}");
    }
    let o = bin()
        .args(["view"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("cannot open a window"), "{err}");
    assert!(
        !err.contains(".cargo") && !err.contains(".rs:"),
        "no source location: {err}"
    );
}

#[test]
fn endless_and_oversized_inputs_are_refused_without_reading_them_whole() {
    let started = Instant::now();
    let err = refused(&["simulate", "-s", "/dev/zero", "--out", "/dev/null"]);
    assert!(
        err.contains("`/dev/zero`: is a character device, not a regular file"),
        "{err}"
    );
    assert!(started.elapsed() < Duration::from_secs(20));
    let d = tempfile::tempdir().expect("dir");
    let err = refused(&[
        "simulate",
        "-s",
        d.path().to_str().expect("path"),
        "--out",
        "/dev/null",
    ]);
    assert!(err.contains("is a directory"), "{err}");
    let big = d.path().join("big.toml");
    let mut text = String::from("name = \"big\"\n");
    text.push_str(&"# padding\n".repeat(120_000));
    std::fs::write(&big, text).expect("write");
    let err = refused(&[
        "simulate",
        "-s",
        big.to_str().expect("path"),
        "--out",
        "/dev/null",
    ]);
    assert!(err.contains("larger than"), "{err}");
    let bad = d.path().join("bad.toml");
    std::fs::write(&bad, b"name = \"x\"\n# \xff\n").expect("write");
    let err = refused(&[
        "simulate",
        "-s",
        bad.to_str().expect("path"),
        "--out",
        "/dev/null",
    ]);
    assert!(err.contains("is not UTF-8 text (line 2)"), "{err}");
}

#[test]
fn an_output_path_ending_in_a_slash_is_refused_before_any_work() {
    let d = tempfile::tempdir().expect("dir");
    let out = format!("{}/newdir/", d.path().display());
    let err = refused(&["simulate", "--out", &out]);
    assert!(err.contains("names a directory"), "{err}");
    assert!(!d.path().join("newdir").exists(), "nothing created");
}

#[test]
fn the_second_robot_keeps_its_sampling_and_its_divergence_exits_3() {
    let d = tempfile::tempdir().expect("dir");
    let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
    ok(bin()
        .args([
            "simulate",
            "--set",
            "sim.duration=2",
            "--compare-set",
            "sim.dt=0.002",
        ])
        .arg("--out")
        .arg(&a)
        .arg("--compare-out")
        .arg(&b)
        .output()
        .expect("runs"));
    let rows = |p: &std::path::Path| std::fs::read_to_string(p).expect("csv").lines().count();
    assert_eq!(rows(&a), 202, "the header and t = 0, 0.01, …, 2 s");
    assert_eq!(
        rows(&b),
        202,
        "the second robot at 100 Hz too, with its own dt"
    );
    let err = refused(&[
        "simulate",
        "--compare-set",
        "sim.dt=0.003",
        "--set",
        "sim.duration=3",
        "--out",
        "/dev/null",
        "--compare-out",
        "-",
    ]);
    assert!(err.contains("--sample-hz"), "{err}");
    // The second robot diverges: exit 3, a message that says which robot, its samples up to then written.
    let o = bin()
        .args(["simulate", "--set", "sim.duration=2"])
        .args(["--compare-set", "controller.k=[6000, 6000, 6000]"])
        .args([
            "--compare-set",
            "sim.dt=0.01",
            "--compare-set",
            "terrain.friction=1e9",
        ])
        .arg("--out")
        .arg(&a)
        .arg("--compare-out")
        .arg(&b)
        .output()
        .expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.starts_with("error: the second robot (adaptation off, ")
            && err.contains("): the simulation diverged at t = 0.03 s: "),
        "{err}"
    );
    assert!(rows(&a) == 202 && rows(&b) < 10, "both CSVs written");
}

#[test]
fn divergence_times_are_written_without_round_off() {
    // At dt = 0.001 the step sum 0.001 + 0.001 + … is not exactly k/1000; the message shows k/1000.
    let o = bin()
        .args(["simulate", "--set", "controller.k=[90000, 90000, 90000]"])
        .args(["--set", "terrain.friction=1e9", "--out", "/dev/null"])
        .output()
        .expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    let t = err
        .split("diverged at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .expect("a time");
    assert!(t.len() <= 6, "t = {t}");
    let value: f64 = t.parse().expect("number");
    assert!(
        ((value * 1000.0).round() - value * 1000.0).abs() < 1e-9,
        "{t}"
    );
}

#[test]
fn seconds_saturated_and_infeasible_never_exceed_the_run() {
    let d = tempfile::tempdir().expect("dir");
    let metrics = d.path().join("m.json");
    // μ = 0.05 on the paper's slope: every wheel saturates from the first step to the last.
    ok(bin()
        .args([
            "simulate",
            "-s",
            "paper-slope",
            "--set",
            "terrain.friction=0.05",
        ])
        .args(["--set", "sim.duration=5", "--out", "/dev/null", "--metrics"])
        .arg(&metrics)
        .output()
        .expect("runs"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).expect("metrics")).expect("json");
    let m = &json["metrics"];
    for w in m["wheels"].as_array().expect("wheels") {
        let s = w["saturated_s"].as_f64().expect("seconds");
        assert!(s <= 5.0, "wheel {}: {s} s in a 5 s run", w["wheel"]);
    }
    let all = m["wheels"]
        .as_array()
        .expect("wheels")
        .iter()
        .map(|w| w["saturated_s"].as_f64().expect("s"))
        .fold(0.0, f64::max);
    assert!((all - 5.0).abs() < 1e-9, "saturated throughout: {all}");
    let infeasible = m["feasibility"]["infeasible_s"].as_f64().expect("s");
    assert!((infeasible - 5.0).abs() < 1e-9, "{infeasible}");
}
