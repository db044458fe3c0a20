//! What the commands write: CSV shape and precision, stdout, metrics JSON, figures, scenarios, overrides.

mod common;

use common::{bin, ok, read_csv};

const HEADER: &str = "t,x,y,phi,x_d,y_d,phi_d,v_bx,v_by,omega,u1,u2,u3,u4,us1,us2,us3,us4,n1,n2,n3,n4,\
theta_hat1,theta_hat2,theta_hat3,theta_hat4,theta_hat5,theta_hat6,theta_hat7,V,rho,info_min";

#[test]
fn simulate_writes_one_row_per_sample_period_inclusive() {
    let d = tempfile::tempdir().expect("dir");
    let csv = d.path().join("run.csv");
    ok(bin()
        .args([
            "simulate",
            "-s",
            "paper-slope",
            "--set",
            "sim.duration=2.5",
            "--sample-hz",
            "20",
            "--out",
        ])
        .arg(&csv)
        .output()
        .expect("runs"));
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(text.lines().next(), Some(HEADER));
    let (_, rows) = read_csv(&text);
    assert_eq!(rows.len(), 51, "0, 0.05, …, 2.5 s");
    for (k, row) in rows.iter().enumerate() {
        assert!(
            (row[0] - k as f64 * 0.05).abs() < 1e-12,
            "row {k} at t = {}",
            row[0]
        );
        assert_eq!(row.len(), 32);
    }
    // t = 0 of paper-slope: wheel 2 saturated at μN2 = 44.28 N, wheels 2 and 4 commanded 45.25 N.
    let first = &rows[0];
    assert!((first[11] - 45.254834).abs() < 1e-6 && (first[13] - 45.254834).abs() < 1e-6);
    assert!((first[15] - 44.279418).abs() < 1e-6, "us2 = {}", first[15]);
    assert!(
        (first[19] - first[15]).abs() < 1e-12,
        "n2 is the limit us2 hit"
    );
}

#[test]
fn csv_numbers_round_trip_exactly() {
    let d = tempfile::tempdir().expect("dir");
    let csv = d.path().join("run.csv");
    ok(bin()
        .args([
            "simulate",
            "--set",
            "sim.duration=1",
            "--sample-hz",
            "1000",
            "--out",
        ])
        .arg(&csv)
        .output()
        .expect("runs"));
    let text = std::fs::read_to_string(&csv).expect("csv");
    // The significant digits of a number's text, without sign, point, exponent or leading/trailing zeros.
    fn digits(text: &str) -> String {
        let mantissa = text.split(['e', 'E']).next().unwrap_or_default();
        let d: String = mantissa.chars().filter(char::is_ascii_digit).collect();
        d.trim_start_matches('0').trim_end_matches('0').to_string()
    }
    for line in text.lines().skip(1) {
        for field in line.split(',') {
            let value: f64 = field.parse().expect("number");
            // Rust's `{:?}` is the shortest text that reads back exactly; the file must use no more digits.
            assert_eq!(
                digits(field),
                digits(&format!("{value:?}")),
                "shortest round-trip digits: {field}"
            );
        }
    }
    // Full precision: positions carry more than 12 significant digits somewhere.
    assert!(
        text.lines()
            .skip(2)
            .any(|l| l.split(',').nth(1).is_some_and(|x| x.len() > 14))
    );
}

#[test]
fn stdout_output_equals_the_file_output() {
    let d = tempfile::tempdir().expect("dir");
    let csv = d.path().join("run.csv");
    let args = [
        "simulate",
        "-s",
        "paper-flat",
        "--set",
        "sim.duration=1",
        "--out",
    ];
    ok(bin().args(args).arg(&csv).output().expect("runs"));
    let stdout = ok(bin().args(args).arg("-").output().expect("runs")).stdout;
    assert_eq!(stdout, std::fs::read(&csv).expect("csv"));
}

#[test]
fn metrics_json_holds_the_promised_fields() {
    let d = tempfile::tempdir().expect("dir");
    let json_path = d.path().join("m.json");
    ok(bin()
        .args(["simulate", "-s", "paper-slope", "--out", "-", "--metrics"])
        .arg(&json_path)
        .output()
        .expect("runs"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).expect("json")).expect("parse");
    let m = &v["metrics"];
    assert_eq!(v["scenario"], "paper-slope");
    assert_eq!(v["completed"], true);
    for key in ["x_5cm", "x_1cm", "y_5cm", "y_1cm", "phi_0.01rad"] {
        assert!(m["settle_time_s"].get(key).is_some(), "{key}");
    }
    assert!(
        m["settle_time_s"]["x_1cm"].is_null(),
        "x never settles within 1 cm (lag 1.27 cm)"
    );
    assert!((m["settle_time_s"]["x_5cm"].as_f64().expect("x") - 9.107).abs() < 0.002);
    let wheels = m["wheels"].as_array().expect("wheels");
    assert_eq!(wheels.len(), 4);
    for w in wheels {
        for key in [
            "peak_abs_applied_n",
            "peak_time_s",
            "saturated_s",
            "limit_n",
        ] {
            assert!(w[key].is_number(), "{key} in {w}");
        }
    }
    assert!((wheels[1]["saturated_s"].as_f64().expect("s") - 0.009).abs() < 1e-9);
    for key in ["x_m", "y_m", "phi_rad"] {
        assert!(m["final_errors"][key].is_number());
    }
    assert_eq!(m["theta_hat_final"].as_array().expect("θ̂").len(), 7);
    assert_eq!(m["theta_true"][0], 20.0);
}

#[test]
fn figures_writes_png_and_svg_deterministically() {
    let d = tempfile::tempdir().expect("dir");
    let run = |compare: bool| {
        let mut cmd = bin();
        cmd.args([
            "figures",
            "-s",
            "paper-flat",
            "--set",
            "sim.duration=10",
            "--out",
        ])
        .arg(d.path());
        if compare {
            cmd.arg("--compare");
        }
        ok(cmd.output().expect("runs"));
        (
            std::fs::read(d.path().join("paper-flat.png")).expect("png"),
            std::fs::read_to_string(d.path().join("paper-flat.svg")).expect("svg"),
        )
    };
    let (png, svg) = run(false);
    let (png_again, svg_again) = run(false);
    assert_eq!(png, png_again, "PNG identical from run to run");
    assert_eq!(svg, svg_again);
    let image = image::load_from_memory(&png).expect("decodes").to_rgb8();
    assert_eq!(image.dimensions(), (1400, 1650));
    // Not a blank canvas: the x-actual blue of panel (a) is present.
    assert!(image.pixels().any(|p| p.0 == [31, 119, 180]));
    for label in ["t (s)", "x (m)", "force (N)", "(f) estimates"] {
        assert!(svg.contains(label), "SVG lacks {label}");
    }
    let (png_compare, svg_compare) = run(true);
    assert_ne!(png_compare, png);
    assert!(
        svg_compare.contains("adaptation off"),
        "the second robot is named in the key"
    );
    let leftovers: Vec<_> = std::fs::read_dir(d.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn scenarios_lists_every_builtin_and_shows_loadable_toml() {
    let out = ok(bin().arg("scenarios").output().expect("runs"));
    let text = String::from_utf8_lossy(&out.stdout);
    for key in [
        "paper-flat",
        "paper-slope",
        "circle-slope",
        "heavy-payload",
        "icy-slope",
        "paper-typos",
    ] {
        assert!(
            text.lines().any(|l| l.starts_with(key)),
            "{key} missing from {text}"
        );
    }
    let shown = ok(bin()
        .args(["scenarios", "--show", "icy-slope"])
        .output()
        .expect("runs"))
    .stdout;
    let d = tempfile::tempdir().expect("dir");
    let file = d.path().join("icy.toml");
    std::fs::write(&file, &shown).expect("write");
    let a = ok(bin()
        .args([
            "simulate",
            "-s",
            "icy-slope",
            "--set",
            "sim.duration=1",
            "--out",
            "-",
        ])
        .output()
        .expect("runs"));
    let b = ok(bin()
        .args(["simulate", "--set", "sim.duration=1", "--out", "-", "-s"])
        .arg(&file)
        .output()
        .expect("runs"));
    assert_eq!(a.stdout, b.stdout, "the shown TOML reproduces the built-in");
    let bad = bin()
        .args(["scenarios", "--show", "nope"])
        .output()
        .expect("runs");
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn set_equals_the_same_value_in_a_file() {
    let d = tempfile::tempdir().expect("dir");
    let file = d.path().join("s.toml");
    std::fs::write(
        &file,
        "name = \"steeper\"\n[robot]\ncog = [0.1, 0.1]\n[terrain]\nslope = 0.2\n[controller]\nk = [100.0, 100.0, 100.0]\n[sim]\nduration = 2.0\n",
    )
    .expect("write");
    let from_file = ok(bin()
        .args(["simulate", "--out", "-", "-s"])
        .arg(&file)
        .output()
        .expect("runs"))
    .stdout;
    let from_set = ok(bin()
        .args([
            "simulate",
            "--out",
            "-",
            "-s",
            "paper-slope",
            "--set",
            "terrain.slope=0.2",
        ])
        .args([
            "--set",
            "controller.k=[100,100,100]",
            "--set",
            "sim.duration=2",
        ])
        .output()
        .expect("runs"))
    .stdout;
    assert_eq!(from_file, from_set);
    let paper = ok(bin()
        .args([
            "simulate",
            "--out",
            "-",
            "-s",
            "paper-slope",
            "--set",
            "sim.duration=2",
        ])
        .output()
        .expect("runs"))
    .stdout;
    assert_ne!(paper, from_set, "the override changed the run");
}

#[test]
fn help_lists_every_subcommand() {
    let out = ok(bin().arg("--help").output().expect("runs"));
    let text = String::from_utf8_lossy(&out.stdout);
    for sub in ["simulate", "figures", "scenarios", "render", "view"] {
        assert!(text.contains(sub), "{sub} missing from {text}");
    }
}

#[test]
fn bare_command_opens_the_viewer_or_says_why_not() {
    // Without a display the bare command (the viewer) exits 1 and points to the headless `render`.
    let out = bin()
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot open a window") && stderr.contains("mecanum-mrac render"),
        "{stderr}"
    );
}

#[test]
fn the_csv_and_a_divergence_do_not_depend_on_whether_metrics_are_asked_for() {
    // Without --metrics the run takes snapshots at its samples only; its rows, and a divergence's message
    // (but for the metrics it did not write) and rows, must be those of the run that also accumulates
    // metrics at every step.
    let d = tempfile::tempdir().expect("dir");
    let cases: [&[&str]; 3] = [
        &[
            "-s",
            "payload-shift",
            "--set",
            "sim.duration=18",
            "--sample-hz",
            "50",
        ],
        &[
            "-s",
            "paper-slope",
            "--set",
            "sim.duration=3",
            "--compare",
            "--compare-set",
            "terrain.friction=0.3",
        ],
        &[
            "--set",
            "controller.k=[6000, 6000, 6000]",
            "--set",
            "sim.dt=0.01",
            "--set",
            "terrain.friction=1e9",
        ],
    ];
    for (k, args) in cases.iter().enumerate() {
        let run = |with_metrics: bool| {
            let tag = if with_metrics { "with" } else { "without" };
            let csv = d.path().join(format!("{k}-{tag}.csv"));
            let second = d.path().join(format!("{k}-{tag}-second.csv"));
            let mut cmd = bin();
            cmd.arg("simulate").args(*args).arg("--out").arg(&csv);
            if args.contains(&"--compare") {
                cmd.arg("--compare-out").arg(&second);
            }
            if with_metrics {
                cmd.arg("--metrics").arg(d.path().join(format!("{k}.json")));
            }
            let o = cmd.output().expect("runs");
            let read = |p: &std::path::Path| std::fs::read(p).unwrap_or_default();
            (
                o.status.code(),
                String::from_utf8_lossy(&o.stderr).into_owned(),
                read(&csv),
                read(&second),
            )
        };
        let (with, without) = (run(true), run(false));
        assert!(with.2.len() > HEADER.len(), "case {k}: {}", with.1);
        assert_eq!(
            with.0, without.0,
            "case {k}'s exit status: {} / {}",
            with.1, without.1
        );
        // The same message, except that only the run with --metrics says it wrote metrics.
        assert!(!without.1.contains("metrics"), "case {k}: {}", without.1);
        assert_eq!(
            with.1.replace("samples and metrics", "samples"),
            without.1,
            "case {k}'s messages"
        );
        assert!(with.2 == without.2, "case {k}'s CSV differs");
        assert!(with.3 == without.3, "case {k}'s second CSV differs");
    }
}
