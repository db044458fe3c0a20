//! Recordings from the command line: the same bytes twice, read back to the CSV's rows and the metrics, the
//! second robot inside, and every kind of bad file refused with its reason (tests in python/tests read them
//! with the official MCAP reader and Rerun).

mod common;

use common::{bin, ok, read_csv};
use mecanum_mrac::recording::{self, ReadError};
use std::borrow::Cow;
use std::path::Path;
use std::process::Output;

fn simulate(args: &[&str], out: &Path) -> Output {
    let mut cmd = bin();
    cmd.arg("simulate").args(args).arg("--out").arg(out);
    cmd.output().expect("runs")
}

const PAYLOAD_SHIFT: &[&str] = &[
    "-s",
    "payload-shift",
    "--set",
    "sim.duration=20",
    "--compare",
];

#[test]
fn two_runs_write_the_same_recording() {
    let d = tempfile::tempdir().expect("tmp");
    let (a, b) = (d.path().join("a.mcap"), d.path().join("b.MCAP"));
    ok(simulate(PAYLOAD_SHIFT, &a));
    ok(simulate(PAYLOAD_SHIFT, &b));
    let (a, b) = (std::fs::read(a).expect("a"), std::fs::read(b).expect("b"));
    assert!(a.len() > 100_000, "{} bytes", a.len());
    assert!(a == b, "the bytes differ");
}

#[test]
fn a_recording_reads_back_to_the_csv_rows_metrics_and_events() {
    let d = tempfile::tempdir().expect("tmp");
    let mcap = d.path().join("run.mcap");
    ok(simulate(PAYLOAD_SHIFT, &mcap));
    let mut cmd = bin();
    cmd.arg("simulate").args(PAYLOAD_SHIFT).arg("--out");
    cmd.arg(d.path().join("robot.csv"))
        .arg("--compare-out")
        .arg(d.path().join("compare.csv"))
        .arg("--metrics")
        .arg(d.path().join("run.json"));
    ok(cmd.output().expect("runs"));

    let run = recording::open(&mcap).expect("reads back");
    for (rows, csv) in [
        (&run.robot.rows, "robot.csv"),
        (
            &run.compare.as_ref().expect("second robot").rows,
            "compare.csv",
        ),
    ] {
        let text = std::fs::read_to_string(d.path().join(csv)).expect("csv");
        let (_, expected) = read_csv(&text);
        assert_eq!(rows.len(), expected.len(), "{csv}");
        for (got, want) in rows.iter().zip(&expected) {
            for (g, w) in got.iter().zip(want) {
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "{csv}"
                );
            }
        }
    }
    // The recording's metrics, read back typed and written again, are the `--metrics` file's bytes.
    let json = std::fs::read(d.path().join("run.json")).expect("json");
    assert!(
        run.metrics.to_bytes().expect("writes") == json,
        "the metrics differ"
    );
    assert_eq!(run.scenario.slug, "payload-shift");
    assert_eq!(run.scenario.duration_s, 20.0);
    assert_eq!(run.sample_hz, 100.0);
    let events: Vec<(f64, &str)> = run
        .events
        .iter()
        .map(|(t, r, _)| (*t, r.as_str()))
        .collect();
    assert_eq!(events, [(15.0, "robot"), (15.0, "compare")]);
    assert_eq!(run.topics["/robot/sample"], 2001);
    assert_eq!(run.topics["/compare/trail"], 201);

    // `inspect` says the same.
    let inspect = ok(bin().arg("inspect").arg(&mcap).output().expect("runs"));
    let said = String::from_utf8_lossy(&inspect.stdout);
    assert!(
        said.contains("2001 from t = 0 s to 20 s at 100 Hz"),
        "{said}"
    );
    assert!(
        said.contains("compare     adaptation off: 2001 samples"),
        "{said}"
    );
    assert!(said.contains("t = 15 s  robot: payload shifts"), "{said}");
}

#[test]
fn a_csv_opens_with_its_metrics_beside_it() {
    let d = tempfile::tempdir().expect("tmp");
    let csv = d.path().join("run.csv");
    let mut cmd = bin();
    cmd.args([
        "simulate",
        "-s",
        "push-recovery",
        "--set",
        "sim.duration=25",
    ]);
    cmd.args(["--sample-hz", "20", "--out"]).arg(&csv);
    cmd.arg("--metrics").arg(d.path().join("run.json"));
    ok(cmd.output().expect("runs"));
    let run = recording::open(&csv).expect("reads back");
    assert_eq!(run.robot.rows.len(), 501);
    assert_eq!(run.sample_hz, 20.0);
    assert_eq!(
        (run.scenario.slug.as_str(), run.scenario.duration_s),
        ("push-recovery", 25.0)
    );

    std::fs::remove_file(d.path().join("run.json")).expect("rm");
    let o = bin().arg("inspect").arg(&csv).output().expect("runs");
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("run.csv opens with its metrics JSON beside it") && err.contains("run.json"),
        "{err}"
    );
}

/// `inspect PATH`'s status and first stderr line.
fn refused(path: &Path) -> String {
    let o = bin().arg("inspect").arg(path).output().expect("runs");
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{}: {err}", path.display());
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    err
}

#[test]
fn bad_recordings_are_refused_with_their_reason() {
    let d = tempfile::tempdir().expect("tmp");
    let good = d.path().join("good.mcap");
    ok(simulate(&["--set", "sim.duration=5"], &good));
    let bytes = std::fs::read(&good).expect("good");

    // Cut anywhere: at the start, in a chunk, just before the end.
    for keep in [4, 100, bytes.len() / 2, bytes.len() - 1] {
        let cut = d.path().join(format!("cut_{keep}.mcap"));
        std::fs::write(&cut, &bytes[..keep]).expect("write");
        let err = refused(&cut);
        let expected = if keep < 8 {
            "is not an MCAP recording"
        } else {
            "is damaged or cut short"
        };
        assert!(
            err.contains(expected) && err.contains(&format!("cut_{keep}.mcap")),
            "{keep}: {err}"
        );
    }
    // Another format renamed.
    let zip = d.path().join("zip.mcap");
    std::fs::write(&zip, b"PK\x03\x04 something else entirely").expect("write");
    assert!(refused(&zip).contains("zip.mcap is not an MCAP recording"));
    // Two middle bytes flipped inside a compressed chunk: refused as damaged (the chunk's CRC, or its zstd
    // frame), not read as other numbers and not a panic.
    let mut flipped = bytes.clone();
    let k = bytes.len() / 3;
    flipped[k] ^= 0xff;
    flipped[k + 1] ^= 0x5a;
    let flip = d.path().join("flipped.mcap");
    std::fs::write(&flip, &flipped).expect("write");
    let err = refused(&flip);
    assert!(
        err.contains("flipped.mcap is damaged") && !err.contains("panicked"),
        "{err}"
    );
    // An MCAP from elsewhere: no scenario attached.
    let foreign = d.path().join("foreign.mcap");
    {
        let file = std::io::BufWriter::new(std::fs::File::create(&foreign).expect("create"));
        let mut w = mcap::Writer::new(file).expect("writer");
        w.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: "metrics.json".into(),
            media_type: "application/json".into(),
            data: Cow::Borrowed(b"{}"),
        })
        .expect("attach");
        w.finish().expect("finish");
    }
    let err = refused(&foreign);
    assert!(
        err.contains("foreign.mcap has no attachment `scenario.toml`"),
        "{err}"
    );
    // 2 GB (sparse): refused by its size before a byte is read.
    let huge = d.path().join("huge.mcap");
    std::fs::File::create(&huge)
        .and_then(|f| f.set_len(2 << 30))
        .expect("sparse file");
    let err = refused(&huge);
    assert!(
        err.contains("huge.mcap") && err.contains("larger than 536870912 bytes"),
        "{err}"
    );
    // A directory, and a file that is not there.
    assert!(refused(d.path()).contains("is a directory"));
    assert!(refused(&d.path().join("missing.mcap")).contains("No such file"));
    // The library says the same, as values.
    assert!(matches!(
        recording::open(&zip),
        Err(ReadError::NotMcap { .. })
    ));
}

#[test]
fn a_recording_holds_the_second_robot_so_compare_out_is_refused() {
    let d = tempfile::tempdir().expect("tmp");
    let mut args = PAYLOAD_SHIFT.to_vec();
    let compare_out = d.path().join("b.csv");
    args.extend(["--compare-out", compare_out.to_str().expect("utf-8")]);
    let o = simulate(&args, &d.path().join("run.mcap"));
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--compare-out") && err.contains("recorded in --out"),
        "{err}"
    );
    assert!(!d.path().join("run.mcap").exists() && !compare_out.exists());
}

#[test]
fn a_divergence_is_recorded_up_to_the_last_finite_state() {
    let d = tempfile::tempdir().expect("tmp");
    let out = d.path().join("run.mcap");
    // Gains far beyond what a 1 ms step can integrate, and friction that never limits them.
    let o = simulate(
        &[
            "--set",
            "controller.k=[90000, 90000, 90000]",
            "--set",
            "terrain.friction=1e9",
        ],
        &out,
    );
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let run = recording::open(&out).expect("reads back");
    assert!(!run.metrics.run.completed);
    let (t_s, robot, message) = run.events.last().expect("the divergence is logged");
    assert_eq!(robot, "robot");
    assert!(message.contains("diverged at t = "), "{message}");
    let last_row_s = run.robot.rows.last().expect("rows")[0];
    assert!(
        *t_s < 1.0 && *t_s >= last_row_s,
        "{t_s} after the last row at {last_row_s}"
    );
}
