//! The comparison robot and events on the command line: `simulate --compare` needs `--compare-out`, writes the
//! second robot's CSV with the same columns and its metrics under `"compare"`; `--compare-set` implies
//! `--compare`; per-event recovery times agree with the CSV; a plant change shows in `n1..n4`; bad events are
//! refused naming the event by index and label.

mod common;

use common::{bin, ok, read_csv};
use std::path::Path;
use std::process::{Command, Output};

fn refused(output: Output) -> String {
    assert_eq!(
        output.status.code(),
        Some(2),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stderr).to_string()
}

fn simulate(scenario: &str, extra: &[&str], dir: &Path) -> Command {
    let mut cmd = bin();
    cmd.args(["simulate", "-s", scenario])
        .args(extra)
        .arg("--out")
        .arg(dir.join("a.csv"));
    cmd
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("metrics")).expect("json")
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn compare_without_compare_out_is_refused_before_writing() {
    let d = tempfile::tempdir().expect("dir");
    for flags in [
        &["--compare"][..],
        &["--compare-set", "controller.k=[20,20,20]"][..],
    ] {
        let stderr = refused(
            simulate("paper-slope", flags, d.path())
                .output()
                .expect("runs"),
        );
        assert!(stderr.contains("--compare-out"), "{stderr}");
        assert!(!d.path().join("a.csv").exists(), "nothing written");
    }
}

#[test]
fn the_second_robot_gets_the_same_columns_and_its_own_metrics() {
    let d = tempfile::tempdir().expect("dir");
    let metrics = d.path().join("m.json");
    ok(simulate(
        "paper-slope",
        &["--set", "sim.duration=5", "--sample-hz", "10", "--compare"],
        d.path(),
    )
    .arg("--compare-out")
    .arg(d.path().join("b.csv"))
    .arg("--metrics")
    .arg(&metrics)
    .output()
    .expect("runs"));
    let a = std::fs::read_to_string(d.path().join("a.csv")).expect("a");
    let b = std::fs::read_to_string(d.path().join("b.csv")).expect("b");
    let (ha, ra) = read_csv(&a);
    let (hb, rb) = read_csv(&b);
    assert_eq!(ha, hb, "same columns");
    assert_eq!(ra.len(), 51);
    assert_eq!(rb.len(), 51);
    assert_eq!(ra[0], rb[0], "both start from the same state");
    // Paper-slope has no [compare]: the second robot is the same one with adaptation off, so its θ̂ never
    // moves from θ̂(0) while the first robot's does.
    let th = column(&ha, "theta_hat1");
    assert!(rb.iter().all(|r| r[th] == rb[0][th]), "θ̂ frozen");
    assert!(ra.last().expect("rows")[th] != ra[0][th], "θ̂ adapts");
    let xd = column(&ha, "x_d");
    assert!(
        ra.iter().zip(&rb).all(|(p, q)| p[xd] == q[xd]),
        "same reference"
    );
    let m = json(&metrics);
    let compare = &m["compare"];
    assert_eq!(compare["label"], "adaptation off");
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&compare["metrics"]),
        keys(&m["metrics"]),
        "the same metrics"
    );
    let last_b = rb.last().expect("rows");
    let final_y = compare["metrics"]["final_errors"]["y_m"]
        .as_f64()
        .unwrap_or_else(|| panic!("final y error in {}", compare["metrics"]["final_errors"]));
    let y = column(&ha, "y");
    let y_d = column(&ha, "y_d");
    assert!(
        (final_y - (last_b[y] - last_b[y_d])).abs() < 1e-9,
        "the compare metrics are the second robot's: {final_y} vs {}",
        last_b[y] - last_b[y_d]
    );
}

#[test]
fn compare_set_overrides_the_second_robot_only() {
    let d = tempfile::tempdir().expect("dir");
    ok(simulate(
        "paper-slope",
        &[
            "--set",
            "sim.duration=2",
            "--sample-hz",
            "10",
            "--compare-set",
            "robot.mass=40",
        ],
        d.path(),
    )
    .arg("--compare-out")
    .arg(d.path().join("b.csv"))
    .output()
    .expect("runs"));
    let (h, ra) = read_csv(&std::fs::read_to_string(d.path().join("a.csv")).expect("a"));
    let (_, rb) = read_csv(&std::fs::read_to_string(d.path().join("b.csv")).expect("b"));
    // Twice the mass, twice the normal forces and friction limits.
    let n1 = column(&h, "n1");
    assert!(
        (rb[0][n1] / ra[0][n1] - 2.0).abs() < 1e-9,
        "{} vs {}",
        rb[0][n1],
        ra[0][n1]
    );
}

#[test]
fn recovery_after_a_push_matches_the_csv_and_is_null_when_never() {
    let d = tempfile::tempdir().expect("dir");
    let metrics = d.path().join("m.json");
    ok(simulate(
        "push-recovery",
        &["--sample-hz", "1000", "--compare"],
        d.path(),
    )
    .arg("--compare-out")
    .arg(d.path().join("b.csv"))
    .arg("--metrics")
    .arg(&metrics)
    .output()
    .expect("runs"));
    let (h, rows) = read_csv(&std::fs::read_to_string(d.path().join("a.csv")).expect("a"));
    let (t, x, y, x_d, y_d) = (
        column(&h, "t"),
        column(&h, "x"),
        column(&h, "y"),
        column(&h, "x_d"),
        column(&h, "y_d"),
    );
    // From the CSV: the first time after the push from which the position error stays below 5 cm.
    let last_bad = rows
        .iter()
        .filter(|r| r[t] >= 20.0 && (r[x] - r[x_d]).hypot(r[y] - r[y_d]) >= 0.05)
        .map(|r| r[t])
        .fold(f64::NAN, f64::max);
    let expected_s = last_bad + 0.001 - 20.0;
    let m = json(&metrics);
    let event = &m["metrics"]["events"][0];
    assert_eq!(event["at"], 20.0);
    assert_eq!(event["label"], "push");
    let recovery_s = event["recovery_s"].as_f64().expect("recovered");
    assert!(
        (recovery_s - expected_s).abs() < 1e-6 && recovery_s > 0.5,
        "recovery {recovery_s} s, from the CSV {expected_s} s"
    );
    let never = &m["compare"]["metrics"]["events"][0];
    assert_eq!(never["label"], "push");
    assert!(
        never["recovery_s"].is_null(),
        "adaptation off keeps its slope error: {never}"
    );
}

#[test]
fn a_plant_event_shows_in_the_wheel_limits_from_its_step() {
    let d = tempfile::tempdir().expect("dir");
    ok(
        simulate("payload-shift", &["--sample-hz", "1000"], d.path())
            .output()
            .expect("runs"),
    );
    let (h, rows) = read_csv(&std::fs::read_to_string(d.path().join("a.csv")).expect("a"));
    let (t, n4) = (column(&h, "t"), column(&h, "n4"));
    let at = |time_s: f64| {
        rows.iter()
            .find(|r| (r[t] - time_s).abs() < 1e-9)
            .unwrap_or_else(|| panic!("a row at {time_s}"))[n4]
    };
    assert_eq!(at(14.999), at(0.0), "unchanged before the event");
    assert!(
        at(15.0) > 1.5 * at(14.999),
        "the load moves onto wheel 4 at 15 s: {} → {}",
        at(14.999),
        at(15.0)
    );
}

/// Writes a scenario with the given `[[events]]` (TOML) and returns the refusal.
fn refused_events(events: &str) -> String {
    let d = tempfile::tempdir().expect("dir");
    let file = d.path().join("s.toml");
    std::fs::write(
        &file,
        format!("name = \"events\"\n\n[sim]\nduration = 10.0\n\n{events}"),
    )
    .expect("write");
    let stderr = refused(
        bin()
            .args(["simulate", "-s"])
            .arg(&file)
            .arg("--out")
            .arg(d.path().join("a.csv"))
            .output()
            .expect("runs"),
    );
    assert!(!d.path().join("a.csv").exists(), "nothing written");
    stderr
}

#[test]
fn bad_events_are_refused_naming_the_event() {
    let cases: &[(&str, &[&str])] = &[
        (
            "[[events]]\nat = 12.0\nlabel = \"late\"\nset = { \"terrain.slope\" = 0.2 }\n",
            &["events[0]", "\"late\"", "at", "12", "duration 10 s"],
        ),
        (
            "[[events]]\nat = 5.0\nset = { \"terrain.slope\" = 0.2 }\n\n\
             [[events]]\nat = 4.0\nlabel = \"early\"\nimpulse = [1.0, 0.0, 0.0]\n",
            &["events[1]", "\"early\"", "previous event's 5 s"],
        ),
        (
            "[[events]]\nat = 1.0005\nlabel = \"between\"\nimpulse = [1.0, 0.0, 0.0]\n",
            &["events[0]", "whole number of steps"],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"wheels\"\nset = { \"robot.lx\" = 0.3 }\n",
            &[
                "events[0]",
                "\"wheels\"",
                "robot.lx",
                "cannot change",
                "robot.mass",
            ],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"tip\"\nset = { \"robot.cog\" = [0.0, 0.9] }\n",
            &["events[0]", "\"tip\"", "robot.cog"],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"light\"\nset = { \"robot.inertia\" = 0.01, \"robot.cog\" = [0.1, 0.1] }\n",
            &["events[0]", "\"light\"", "robot.inertia", "m·(x_g² + y_g²)"],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"lift\"\n\
             set = { \"robot.cog\" = [0.39, 0.59], \"terrain.slope\" = 0.5 }\n",
            &["events[0]", "\"lift\"", "lifts off"],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"nothing\"\n",
            &["events[0]", "\"nothing\"", "must change something"],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"typo\"\nimpulse = [1.0, 0.0, 0.0]\nimpuls = 3\n",
            &["impuls", "impulse"],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"all of it\"\npayload = { mass = 20.0, from = [0.0, 0.0], to = [0.1, 0.0] }\n",
            &["events[0]", "payload.mass = 20", "the robot's mass 20 kg"],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"overboard\"\npayload = { mass = 5.0, from = [0.0, 0.0], to = [0.5, 0.0] }\n",
            &[
                "events[0]",
                "payload.to = [0.5, 0.0]",
                "robot.half_width = 0.4 m",
            ],
        ),
        (
            "[[events]]\nat = 2.0\nlabel = \"both\"\nset = { \"robot.cog\" = [0.1, 0.0] }\n\
             payload = { mass = 5.0, from = [0.0, 0.0], to = [0.1, 0.0] }\n",
            &["events[0]", "\"both\"", "give one or the other"],
        ),
    ];
    for (events, needles) in cases {
        let stderr = refused_events(events);
        for needle in *needles {
            assert!(
                stderr.contains(needle),
                "missing `{needle}` for\n{events}\nin: {stderr}"
            );
        }
    }
}

#[test]
fn render_with_a_comparison_names_it_in_the_manifest() {
    let d = tempfile::tempdir().expect("dir");
    let out = d.path().join("frames");
    ok(bin()
        .args([
            "render",
            "-s",
            "push-recovery",
            "--compare",
            "--start",
            "20",
            "--end",
            "20.1",
            "--fps",
            "10",
            "--size",
            "96x64",
            "--msaa",
            "1",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("runs"));
    let manifest = json(&out.join("manifest.json"));
    let text = manifest.to_string();
    assert!(
        text.contains("adaptation off"),
        "the manifest names the comparison: {text}"
    );
}
