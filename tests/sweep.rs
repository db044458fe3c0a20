//! `sweep` and `sweep-merge`: a row equals what `simulate --metrics` gives for that point; the table is the
//! same bytes whatever `--jobs`; shards merge into exactly the single-machine files; bad input exits 2 before
//! any simulation; the cluster examples in `docs/cluster/` split the points exactly once each. (Resuming,
//! merging damaged shards and running shards at once: `tests/sweep_faults.rs`.)

mod common;

use common::{bin, ok};
use mecanum_mrac::sweep::table::split;
use std::path::Path;

fn sweep(dir: &Path, extra: &[&str]) -> std::process::Output {
    bin()
        .args(["sweep", "-s", "paper-slope", "--set", "sim.duration=2"])
        .args([
            "--vary",
            "controller.k[*]=lin:20:200:3",
            "--vary",
            "controller.lambda[1]=log:0.1:2:3",
        ])
        .args(extra)
        .arg("--out")
        .arg(dir)
        .output()
        .expect("runs")
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `sweep.csv` as its text: the header and each row's cells (read here as a spreadsheet would, not through
/// the rows the tool keeps).
#[derive(Debug, PartialEq)]
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

fn table(dir: &Path) -> Table {
    let text = String::from_utf8(read(&dir.join("sweep.csv"))).expect("utf-8");
    let mut lines = text.lines();
    let header = lines.next().map(split).unwrap_or_default();
    Table {
        header,
        rows: lines.map(split).collect(),
    }
}

/// Every scalar of the metrics JSON as (dotted key, its text as JSON writes it): objects by key, arrays by
/// `[i]`, null as an empty cell, strings left out.
fn flatten(prefix: &str, value: &serde_json::Value, out: &mut Vec<(String, String)>) {
    use serde_json::Value;
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match value {
        Value::Object(map) => map.iter().for_each(|(k, v)| flatten(&key(k), v, out)),
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), v, out);
            }
        }
        Value::Null => out.push((prefix.to_string(), String::new())),
        Value::String(_) => {}
        scalar => out.push((prefix.to_string(), scalar.to_string())),
    }
}

#[test]
fn a_row_equals_simulate_metrics_for_that_point() {
    let d = tempfile::tempdir().expect("dir");
    ok(sweep(d.path(), &["--jobs", "2"]));
    let t = table(d.path());
    assert_eq!(t.rows.len(), 9, "3 × 3 points");
    // Point 5 is K = 110 (second of three), λ_y = the last of log:0.1:2:3 = 2.
    let row = &t.rows[5];
    assert_eq!(row[0], "5");
    assert_eq!(row[1], "110.0");
    assert_eq!(row[2], "2.0");
    let metrics = d.path().join("m.json");
    ok(bin()
        .args(["simulate", "-s", "paper-slope", "--set", "sim.duration=2"])
        .args([
            "--set",
            "controller.k=[110,110,110]",
            "--set",
            "controller.lambda=[0.4,2,0.4]",
        ])
        .args(["--out", "-", "--sample-hz", "1", "--metrics"])
        .arg(&metrics)
        .output()
        .expect("runs"));
    let json: serde_json::Value = serde_json::from_slice(&read(&metrics)).expect("metrics JSON");
    let mut expected = Vec::new();
    flatten("", &json["metrics"], &mut expected);
    assert!(expected.len() > 40, "every scalar: {}", expected.len());
    for (key, value) in expected {
        let c = t.column(&key).unwrap_or_else(|| panic!("no column {key}"));
        let got = &row[c];
        assert_eq!(&value, got, "{key}: the same text");
    }
    assert_eq!(row[t.column("diverged").expect("diverged")], "false");
}

#[test]
fn jobs_do_not_change_a_byte_and_shards_merge_into_the_same_files() {
    let one = tempfile::tempdir().expect("dir");
    let two = tempfile::tempdir().expect("dir");
    ok(sweep(one.path(), &["--jobs", "1"]));
    ok(sweep(two.path(), &["--jobs", "2"]));
    for name in ["sweep.csv", "heatmap.png", "heatmap.svg", "manifest.json"] {
        assert_eq!(
            read(&one.path().join(name)),
            read(&two.path().join(name)),
            "{name}"
        );
    }
    let shards = tempfile::tempdir().expect("dir");
    for i in 0..4 {
        ok(sweep(shards.path(), &["--shard", &format!("{i}/4")]));
        assert!(!shards.path().join("sweep.csv").exists());
    }
    // One shard missing is refused, naming it.
    let partial = tempfile::tempdir().expect("dir");
    for i in [0, 1, 3] {
        ok(sweep(partial.path(), &["--shard", &format!("{i}/4")]));
    }
    let out = bin()
        .arg("sweep-merge")
        .arg(partial.path())
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("shards missing: 2 of 4"));
    ok(bin()
        .arg("sweep-merge")
        .arg(shards.path())
        .output()
        .expect("runs"));
    for name in ["sweep.csv", "heatmap.png", "heatmap.svg", "manifest.json"] {
        assert_eq!(
            read(&one.path().join(name)),
            read(&shards.path().join(name)),
            "merged {name}"
        );
    }
    // A shard of another sweep (other duration) is refused.
    let other = bin()
        .args(["sweep", "-s", "paper-slope", "--set", "sim.duration=1"])
        .args(["--vary", "controller.k[*]=lin:20:200:3"])
        .args(["--vary", "controller.lambda[1]=log:0.1:2:3"])
        .args(["--shard", "2/4", "--out"])
        .arg(partial.path())
        .output()
        .expect("runs");
    ok(other);
    let out = bin()
        .arg("sweep-merge")
        .arg(partial.path())
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("different sweep"));
}

#[test]
fn bad_input_exits_2_before_any_simulation() {
    let cases: [(&[&str], &str); 9] = [
        (
            &["--vary", "controller.kk=lin:1:2:3"],
            "did you mean `controller.k`",
        ),
        (&["--vary", "controller.k[*]=lin:1:2"], "three fields"),
        (&["--vary", "controller.k[*]=lin:1:2:0"], "COUNT"),
        (&["--vary", "controller.gamma[0]=log:0:2:3"], "above 0"),
        (
            &["--vary", "controller.k[3]=lin:1:2:3"],
            "beyond the 3 elements",
        ),
        (&["--vary", "robot.mass[0]=lin:1:2:3"], "not a vector"),
        (
            &["--vary", "robot.cog[0]=lin:0.1:0.5:3"],
            "point 2 (robot.cog[0] = 0.5)",
        ),
        (
            &[
                "--vary",
                "robot.mass=lin:1:2:1001",
                "--vary",
                "sim.dt=lin:0.001:0.002:1000",
            ],
            "more than 1000000; add --yes",
        ),
        (
            &[
                "--vary",
                "robot.mass=lin:10:20:2",
                "--metric",
                "settle_time.y_5cm",
            ],
            "did you mean `settle_time_s.y_5cm`",
        ),
    ];
    for (args, piece) in cases {
        let d = tempfile::tempdir().expect("dir");
        let out = bin()
            .args(["sweep", "-s", "paper-slope"])
            .args(args)
            .arg("--out")
            .arg(d.path().join("s"))
            .output()
            .expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(piece), "{args:?}: {stderr}");
        assert!(!d.path().join("s").join("sweep.csv").exists());
    }
    // --skip-invalid writes the invalid point as a row with its reason instead.
    let d = tempfile::tempdir().expect("dir");
    ok(bin()
        .args(["sweep", "-s", "paper-slope", "--set", "sim.duration=1"])
        .args([
            "--vary",
            "robot.cog[0]=lin:0.1:0.5:3",
            "--skip-invalid",
            "--out",
        ])
        .arg(d.path())
        .output()
        .expect("runs"));
    let t = table(d.path());
    let invalid = t.column("invalid").expect("column");
    assert!(t.rows[2][invalid].contains("robot.cog"), "{:?}", t.rows[2]);
    assert!(t.rows[0][invalid].is_empty());
}

#[test]
fn random_samples_are_in_range_reproducible_and_log_uniform_for_log() {
    let run = |seed: &str| {
        let d = tempfile::tempdir().expect("dir");
        ok(bin()
            .args(["sweep", "-s", "paper-slope", "--set", "sim.duration=0.5"])
            .args(["--vary", "controller.gamma[0]=log:0.01:100:2"])
            .args(["--vary", "controller.k[*]=lin:50:60:2"])
            .args(["--random", "40", "--seed", seed, "--out"])
            .arg(d.path())
            .output()
            .expect("runs"));
        table(d.path())
    };
    let a = run("7");
    assert_eq!(a, run("7"), "same seed, same points");
    assert_ne!(a.rows, run("8").rows);
    let gammas: Vec<f64> = a
        .rows
        .iter()
        .map(|r| r[1].parse().expect("number"))
        .collect();
    assert!(gammas.iter().all(|g| (0.01..=100.0).contains(g)));
    // Log-uniform over four decades: about half below 1 (uniform would put 99 % above 1).
    let below = gammas.iter().filter(|g| **g < 1.0).count();
    assert!((10..=30).contains(&below), "{below} of 40 below 1");
    assert!(a.rows.iter().all(|r| {
        let k: f64 = r[2].parse().expect("number");
        (50.0..=60.0).contains(&k)
    }));
}

/// Runs the command of a cluster example for every index with the environment the scheduler would set, in
/// `work`, with a short duration, and merges.
fn run_cluster_example(
    work: &Path,
    script: &str,
    envs: impl Fn(u64) -> Vec<(String, String)>,
    n: u64,
) {
    let path_dir = work.join("bin");
    std::fs::create_dir_all(&path_dir).expect("dir");
    std::os::unix::fs::symlink(
        env!("CARGO_BIN_EXE_mecanum-mrac"),
        path_dir.join("mecanum-mrac"),
    )
    .expect("link");
    let script = script.replace("-s paper-slope", "-s paper-slope --set sim.duration=0.2");
    for i in 0..n {
        let mut cmd = std::process::Command::new("bash");
        cmd.arg("-c").arg(&script).current_dir(work);
        cmd.env(
            "PATH",
            format!(
                "{}:{}",
                path_dir.display(),
                std::env::var("PATH").unwrap_or_default()
            ),
        );
        for (k, v) in envs(i) {
            cmd.env(k, v);
        }
        ok(cmd.output().expect("runs"));
    }
}

#[test]
fn the_cluster_examples_cover_every_point_exactly_once() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cluster");
    let single = tempfile::tempdir().expect("dir");
    ok(bin()
        .args(["sweep", "-s", "paper-slope", "--set", "sim.duration=0.2"])
        .args(["--vary", "controller.k[*]=lin:20:200:20"])
        .args(["--vary", "controller.lambda[*]=log:0.1:2:20", "--out"])
        .arg(single.path())
        .output()
        .expect("runs"));
    let expected = read(&single.path().join("sweep.csv"));
    // Slurm: --array=0-(N-1), SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT.
    let slurm = std::fs::read_to_string(root.join("sweep.slurm")).expect("slurm file");
    let array = slurm
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array=0-"))
        .expect("an --array=0-M line");
    let n: u64 = array.trim().parse::<u64>().expect("M") + 1;
    assert!(slurm.contains("--shard \"$SLURM_ARRAY_TASK_ID/$SHARDS\""));
    assert!(
        slurm.contains(&format!("\nSHARDS={n}\n")),
        "SHARDS is the --array length"
    );
    let work = tempfile::tempdir().expect("dir");
    run_cluster_example(
        work.path(),
        &slurm,
        |i| {
            vec![
                ("SLURM_ARRAY_TASK_ID".into(), i.to_string()),
                ("SLURM_CPUS_PER_TASK".into(), "1".into()),
            ]
        },
        n,
    );
    let dir = work.path().join("sweeps/k-lambda");
    ok(bin().arg("sweep-merge").arg(&dir).output().expect("runs"));
    assert_eq!(
        read(&dir.join("sweep.csv")),
        expected,
        "Slurm shards merged"
    );
    // Kubernetes: completions N, SHARDS = N, JOB_COMPLETION_INDEX 0..N-1.
    let job = std::fs::read_to_string(root.join("sweep-job.yaml")).expect("job file");
    let field = |name: &str| -> String {
        job.lines()
            .find_map(|l| l.trim().strip_prefix(name))
            .expect(name)
            .trim()
            .trim_matches('"')
            .to_string()
    };
    let completions: u64 = field("completions:").parse().expect("completions");
    let shards = field("value:");
    assert_eq!(shards, completions.to_string(), "SHARDS equals completions");
    let args_start = job.find("- >-").expect("the command");
    let command: Vec<&str> = job[args_start + 4..]
        .lines()
        .take_while(|l| !l.trim_start().starts_with("volumeMounts"))
        .map(str::trim)
        .collect();
    let work = tempfile::tempdir().expect("dir");
    let command = command
        .join(" ")
        .replace("/data", &work.path().display().to_string());
    run_cluster_example(
        work.path(),
        &command,
        |i| {
            vec![
                ("JOB_COMPLETION_INDEX".into(), i.to_string()),
                ("SHARDS".into(), shards.clone()),
            ]
        },
        completions,
    );
    let dir = work.path().join("k-lambda");
    ok(bin().arg("sweep-merge").arg(&dir).output().expect("runs"));
    assert_eq!(
        read(&dir.join("sweep.csv")),
        expected,
        "Kubernetes shards merged"
    );
    // The CI matrix lists 0..N-1 and passes N.
    let matrix = std::fs::read_to_string(root.join("github-matrix.yml")).expect("matrix");
    let index_line = matrix
        .lines()
        .find_map(|l| l.trim().strip_prefix("index: ["))
        .expect("the index list");
    let indices: Vec<u64> = index_line
        .trim_end_matches(']')
        .split(',')
        .map(|s| s.trim().parse().expect("index"))
        .collect();
    let count = indices.len() as u64;
    assert_eq!(indices, (0..count).collect::<Vec<_>>());
    assert!(matrix.contains(&format!("--shard ${{{{ matrix.index }}}}/{count}")));
}

/// The texts of an SVG picture (plotters writes each `<text>` with its content on a line of its own).
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let content = t.split_once('>')?.1.split_once("</text>")?.0;
            Some(
                content
                    .trim()
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&amp;", "&"),
            )
        })
        .collect()
}

#[test]
fn the_heat_map_names_its_axes_metric_and_best_point_in_words_with_units() {
    let d = tempfile::tempdir().expect("dir");
    // Twelve values of K: more than ten, so that not every cell is labelled, and the last one is not on the
    // stride (it was left unlabelled before).
    ok(bin()
        .args(["sweep", "-s", "paper-slope", "--set", "sim.duration=2"])
        .args(["--vary", "controller.k[*]=lin:20:200:12"])
        .args(["--vary", "controller.lambda[1]=log:0.1:2:3"])
        .args(["--metric", "wheels[0].peak_abs_applied_n", "--out"])
        .arg(d.path())
        .output()
        .expect("runs"));
    let svg = String::from_utf8(read(&d.path().join("heatmap.svg"))).expect("utf-8");
    let texts = svg_texts(&svg);
    let has = |want: &str| texts.iter().any(|t| t == want);
    assert!(
        has("paper-slope: wheel 1: peak |u_s| applied (N)"),
        "{texts:?}"
    );
    assert!(
        has("K, x, y and φ alike (x: N·s/m, y: N·s/m, φ: N·m·s) · controller.k[*]"),
        "{texts:?}"
    );
    assert!(has("λ_y (1/s) · controller.lambda[1]"), "{texts:?}");
    assert!(has("peak |u_s| (N)"), "the colour bar's heading: {texts:?}");
    // Both ends of each axis are labelled.
    for tick in ["20", "200", "0.1", "2"] {
        assert!(has(tick), "tick {tick}: {texts:?}");
    }
    // The best point: the smallest value in the table, at its keys' values.
    let t = table(d.path());
    let metric = t
        .column("wheels[0].peak_abs_applied_n")
        .expect("metric column");
    let number = |row: &Vec<String>, c: usize| row[c].parse::<f64>().expect("number");
    let best = t
        .rows
        .iter()
        .min_by(|a, b| number(a, metric).total_cmp(&number(b, metric)))
        .expect("rows");
    let text = texts
        .iter()
        .find_map(|t| t.strip_prefix("best (circled): "))
        .unwrap_or_else(|| panic!("no best point written: {texts:?}"));
    let (value, at) = text.split_once(" N at ").expect("value, unit, keys");
    let close = |shown: &str, exact: f64| {
        let shown: f64 = shown.parse().unwrap_or(f64::NAN);
        (shown - exact).abs() <= 5e-4 * exact.abs()
    };
    assert!(close(value, number(best, metric)), "{text}");
    // The colour bar's ends are the smallest and the largest value.
    let largest = t
        .rows
        .iter()
        .map(|r| number(r, metric))
        .fold(f64::NEG_INFINITY, f64::max);
    for end in [number(best, metric), largest] {
        assert!(
            texts.iter().any(|t| close(t, end)),
            "no label for the bar's end {end}: {texts:?}"
        );
    }
    let (k, lambda) = at.split_once(", ").expect("two keys");
    let k = k.strip_prefix("controller.k[*] = ").expect("K named");
    let lambda = lambda
        .strip_prefix("controller.lambda[1] = ")
        .expect("λ named");
    assert!(
        close(k, number(best, t.column("controller.k[*]").expect("k"))),
        "{text}"
    );
    assert!(
        close(
            lambda,
            number(best, t.column("controller.lambda[1]").expect("λ"))
        ),
        "{text}"
    );
}
