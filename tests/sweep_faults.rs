//! What `sweep --resume` and `sweep-merge` do with files that are not what a sweep wrote: a corruption fuzzer
//! with fixed seeds (cut, duplicate, reorder, alien rows, bad numbers and indices, other specs, CRLF, invalid
//! UTF-8) whose every case must end in the table a fresh sweep gives (resume) or a refusal naming the file
//! (merge); and the bad input, concurrency and interruption cases of `sweep` and `sweep-merge`.
//!
//! `MECANUM_SWEEP_FUZZ_CASES=N` runs N cases per kind instead of the fixed few (an opt-in exploration; a
//! failure prints its seed).

mod common;

use common::{bin, ok, signal, spawn, wait_for};
use mecanum_mrac::sweep::partial::Partial;
use mecanum_mrac::sweep::plan::Plan;
use mecanum_mrac::sweep::spec::Vary;
use mecanum_mrac::sweep::verify::RowCheck;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::time::{Duration, Instant};

const SETS: [&str; 1] = ["sim.duration=0.5"];
const VARIES: [&str; 2] = [
    "controller.k[*]=lin:20:200:3",
    "controller.lambda[1]=log:0.1:2:3",
];
const POINTS: u64 = 9;

fn sweep_cmd(dir: &Path, sets: &[&str], extra: &[&str]) -> Command {
    let mut cmd = bin();
    cmd.args(["sweep", "-s", "paper-slope"]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    for v in VARIES {
        cmd.args(["--vary", v]);
    }
    cmd.args(extra).arg("--out").arg(dir);
    cmd
}

fn sweep(dir: &Path, extra: &[&str]) -> Output {
    sweep_cmd(dir, &SETS, extra).output().expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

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

/// splitmix64, for the fuzzer's choices.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn cases(fixed: usize) -> usize {
    std::env::var("MECANUM_SWEEP_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(fixed)
}

fn plan(sets: &[&str]) -> Plan {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let varies = VARIES
        .iter()
        .map(|v| Vary::parse(v).expect("vary"))
        .collect();
    Plan::new("paper-slope", &sets, varies, None, false).expect("plan")
}

/// A partial file as the sweep writes it, through the library's own writer: rows `points` computed for real.
fn write_partial(path: &Path, sets: &[&str], points: &[u64]) {
    let plan = plan(sets);
    let columns = mecanum_mrac::sweep::columns(&plan).expect("columns");
    let check = RowCheck::new(&plan, &columns, (0, 1));
    let partial =
        Partial::open(path, &plan.spec_hash(), &columns.header(), &check, true).expect("open");
    for &i in points {
        let row = mecanum_mrac::sweep::row(&plan, &columns, i, false).expect("row");
        partial.append(&row).expect("append");
    }
}

/// The files of a fresh sweep, computed once for every test that compares with it.
fn fresh() -> &'static (Vec<u8>, Vec<u8>, Vec<u8>) {
    static FRESH: std::sync::OnceLock<(Vec<u8>, Vec<u8>, Vec<u8>)> = std::sync::OnceLock::new();
    FRESH.get_or_init(|| {
        let d = tempfile::tempdir().expect("dir");
        ok(sweep(d.path(), &[]));
        (
            read(&d.path().join("sweep.csv")),
            read(&d.path().join("manifest.json")),
            read(&d.path().join("heatmap.png")),
        )
    })
}

fn lines_of(bytes: &[u8]) -> Vec<Vec<u8>> {
    bytes
        .split_inclusive(|b| *b == b'\n')
        .map(<[u8]>::to_vec)
        .collect()
}

/// One corruption of a partial file's bytes (lines 1 and 2 are the spec and the header); `alien` is a partial
/// file of another sweep.
fn corrupt_partial(kind: usize, rng: &mut Rng, bytes: &[u8], alien: &[u8]) -> (String, Vec<u8>) {
    let mut lines = lines_of(bytes);
    let rows = 2..lines.len();
    let pick_row = |rng: &mut Rng| rows.start + rng.below(rows.len());
    match kind {
        0 => {
            let at = rng.below(bytes.len());
            (format!("cut at byte {at}"), bytes[..at].to_vec())
        }
        1 => {
            let r = pick_row(rng);
            let copy = lines[r].clone();
            let at = 2 + rng.below(lines.len() - 1);
            lines.insert(at, copy);
            (format!("line {r} copied to {at}"), lines.concat())
        }
        2 => {
            let (a, b) = (pick_row(rng), pick_row(rng));
            lines.swap(a, b);
            (format!("lines {a} and {b} swapped"), lines.concat())
        }
        3 => {
            let alien_lines = lines_of(alien);
            let row = alien_lines[2 + rng.below(alien_lines.len() - 2)].clone();
            let at = 2 + rng.below(lines.len() - 1);
            lines.insert(at, row);
            (
                format!("a row of another sweep inserted at {at}"),
                lines.concat(),
            )
        }
        4 => {
            let r = pick_row(rng);
            let text = String::from_utf8(lines[r].clone()).expect("utf-8");
            let mut cells: Vec<String> = text.trim_end().split(',').map(String::from).collect();
            let c = rng.below(cells.len() - 1);
            let bad = [
                "x", "+7", "007", "1e999", "", "NaN", "-0", "150", "5", "0.5",
            ];
            let value = bad[rng.below(bad.len())];
            cells[c] = value.to_string();
            lines[r] = format!("{}\n", cells.join(",")).into_bytes();
            (format!("line {r} cell {c} = {value:?}"), lines.concat())
        }
        5 => (
            "CRLF line ends".to_string(),
            String::from_utf8(bytes.to_vec())
                .expect("utf-8")
                .replace('\n', "\r\n")
                .into_bytes(),
        ),
        6 => {
            let r = pick_row(rng);
            let at = rng.below(lines[r].len());
            lines[r].insert(at, 0xff);
            (format!("0xff in line {r} at {at}"), lines.concat())
        }
        7 => {
            // The first cell of the last row alone, without a line break: what a full disk leaves.
            let mut out = bytes.to_vec();
            let keep = 1 + rng.below(3);
            out.extend_from_slice(&b"1234"[..keep]);
            (format!("a cut line of {keep} bytes at the end"), out)
        }
        _ => {
            let r = pick_row(rng);
            let text = String::from_utf8(lines[r].clone()).expect("utf-8");
            let (body, check) = text.trim_end().rsplit_once(',').expect("check");
            let mut check: Vec<u8> = check.bytes().collect();
            let c = rng.below(check.len());
            check[c] = if check[c] == b'0' { b'1' } else { b'0' };
            lines[r] = format!("{body},{}\n", String::from_utf8(check).expect("hex")).into_bytes();
            (format!("line {r}'s check changed"), lines.concat())
        }
    }
}

#[test]
fn resume_keeps_only_rows_that_pass_their_checks_and_ends_in_the_fresh_table() {
    let (csv, manifest, png) = fresh();
    let scratch = tempfile::tempdir().expect("dir");
    let alien = scratch.path().join("alien.inprogress");
    write_partial(&alien, &["sim.duration=0.4"], &[0, 1, 2, 3]);
    let alien = read(&alien);
    let original = scratch.path().join("partial");
    write_partial(&original, &SETS, &[0, 2, 3, 5, 8]);
    let original = read(&original);
    let kinds = 9;
    for kind in 0..kinds {
        for seed in 0..cases(3) as u64 {
            let mut rng = Rng(seed * 31 + kind as u64);
            let (what, bytes) = corrupt_partial(kind, &mut rng, &original, &alien);
            let d = tempfile::tempdir().expect("dir");
            let partial = d.path().join("sweep.csv.inprogress");
            std::fs::write(&partial, &bytes).expect("write");
            let out = sweep(d.path(), &["--resume"]);
            let err = stderr(&out);
            let case = format!("kind {kind} seed {seed} ({what})");
            assert_eq!(out.status.code(), Some(0), "{case}: {err}");
            assert!(!err.contains("panicked"), "{case}: {err}");
            assert!(
                read(&d.path().join("sweep.csv")) == *csv,
                "{case}: the table differs from a fresh sweep's"
            );
            assert!(read(&d.path().join("manifest.json")) == *manifest, "{case}");
            assert!(read(&d.path().join("heatmap.png")) == *png, "{case}");
            assert!(
                err.contains(&format!("swept {POINTS} points (")),
                "{case}: {err}"
            );
            assert!(!partial.exists(), "{case}: the partial file stays");
        }
    }
}

#[test]
fn resume_trusts_intact_rows_and_refuses_without_the_flag() {
    let (csv, _, _) = fresh();
    let d = tempfile::tempdir().expect("dir");
    let partial = d.path().join("sweep.csv.inprogress");
    write_partial(&partial, &SETS, &[0, 4]);
    // A row with a valid check but a changed value: kept by --resume, so it shows that rows are resumed, not
    // recomputed.
    let plan = plan(&SETS);
    let columns = mecanum_mrac::sweep::columns(&plan).expect("columns");
    let states = columns.metric("states").expect("column");
    let mut row = mecanum_mrac::sweep::row(&plan, &columns, 7, false).expect("row");
    row.metrics[states] = Some(mecanum_mrac::sweep::rows::Scalar::Number(123_456.into()));
    let check = RowCheck::new(&plan, &columns, (0, 1));
    Partial::open(&partial, &plan.spec_hash(), &columns.header(), &check, true)
        .expect("reopen")
        .append(&row)
        .expect("append");
    let refused = sweep(d.path(), &[]);
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    assert!(
        stderr(&refused).contains("3 points done") && stderr(&refused).contains("--resume"),
        "{}",
        stderr(&refused)
    );
    let out = ok(sweep(d.path(), &["--resume"]));
    assert!(
        stderr(&out).contains("swept 9 points (6 computed, 3 resumed)"),
        "{}",
        stderr(&out)
    );
    let table = String::from_utf8(read(&d.path().join("sweep.csv"))).expect("utf-8");
    assert!(table.contains(",123456,"), "point 7 was resumed");
    let fresh_table = String::from_utf8(csv.clone()).expect("utf-8");
    let fresh_row = fresh_table.lines().nth(8).expect("point 7");
    let resumed_row = table.lines().nth(8).expect("point 7");
    assert_ne!(fresh_row, resumed_row);
    for (a, b) in fresh_table
        .lines()
        .zip(table.lines())
        .filter(|(a, _)| *a != fresh_row)
    {
        assert_eq!(a, b, "every other row as a fresh sweep's");
    }
}

#[test]
fn a_partial_file_of_another_sweep_or_not_ours_is_refused_and_an_empty_one_resumes() {
    let d = tempfile::tempdir().expect("dir");
    let partial = d.path().join("sweep.csv.inprogress");
    write_partial(&partial, &["sim.duration=0.4"], &[1]);
    let out = sweep(d.path(), &["--resume"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("belongs to a different sweep (spec hash"),
        "{err}"
    );
    let hashes: Vec<&str> = err
        .split(|c: char| !c.is_ascii_hexdigit())
        .filter(|w| w.len() == 16)
        .collect();
    assert_eq!(hashes.len(), 2, "{err}");
    assert_ne!(hashes[0], hashes[1], "two different hashes named: {err}");
    std::fs::write(&partial, "point,x\n1,2\n").expect("write");
    let out = sweep(d.path(), &["--resume"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("is not a partial sweep of this tool"),
        "{}",
        stderr(&out)
    );
    std::fs::write(&partial, "").expect("write");
    let out = ok(sweep(d.path(), &["--resume"]));
    assert!(stderr(&out).contains("(9 computed, 0 resumed)"));
    assert!(read(&d.path().join("sweep.csv")) == fresh().0);
}

/// Three shards of the fresh sweep, in `dir`.
fn shards(dir: &Path) {
    for i in 0..3 {
        ok(sweep(dir, &["--shard", &format!("{i}/3")]));
    }
}

fn merge(dir: &Path) -> Output {
    bin().arg("sweep-merge").arg(dir).output().expect("runs")
}

/// One corruption of a shard directory; returns what it did and whether a line is to blame.
fn corrupt_shards(kind: usize, rng: &mut Rng, dir: &Path, other: &Path) -> (String, bool) {
    let i = rng.below(3);
    let csv = dir.join(format!("sweep.shard-{i}-of-3.csv"));
    let manifest = dir.join(format!("manifest.shard-{i}-of-3.json"));
    let bytes = read(&csv);
    let mut lines = lines_of(&bytes);
    let rows = 1..lines.len();
    let pick = |rng: &mut Rng| rows.start + rng.below(rows.len());
    let write = |b: Vec<u8>| std::fs::write(&csv, b).expect("write");
    match kind {
        0 => {
            let at = 1 + rng.below(bytes.len() - 1);
            write(bytes[..at].to_vec());
            (format!("shard {i} cut at byte {at}"), false)
        }
        1 => {
            let r = pick(rng);
            lines.push(lines[r].clone());
            write(lines.concat());
            (format!("shard {i} line {r} repeated"), true)
        }
        2 => {
            let last = lines.len() - 1;
            lines.swap(1, last);
            write(lines.concat());
            (format!("shard {i} rows reordered"), false)
        }
        3 => {
            let j = (i + 1) % 3;
            let theirs = lines_of(&read(&dir.join(format!("sweep.shard-{j}-of-3.csv"))));
            lines.push(theirs[1].clone());
            write(lines.concat());
            (format!("shard {j}'s first row added to shard {i}"), true)
        }
        4 => {
            let r = pick(rng);
            let text = String::from_utf8(lines[r].clone()).expect("utf-8");
            let mut cells: Vec<String> = text.trim_end().split(',').map(String::from).collect();
            let c = rng.below(cells.len());
            let bad = ["x", "+7", "007", "1e999", "NaN", "12"];
            let value = bad[rng.below(bad.len())];
            cells[c] = value.to_string();
            let mut all = lines.clone();
            all[r] = format!("{}\n", cells.join(",")).into_bytes();
            write(all.concat());
            (format!("shard {i} line {r} cell {c} = {value}"), false)
        }
        5 => {
            write(
                String::from_utf8(bytes)
                    .expect("utf-8")
                    .replace('\n', "\r\n")
                    .into_bytes(),
            );
            (format!("shard {i} with CRLF"), false)
        }
        6 => {
            let r = pick(rng);
            lines[r].insert(0, 0xff);
            write(lines.concat());
            (format!("0xff in shard {i} line {r}"), true)
        }
        7 => {
            std::fs::copy(other.join(format!("sweep.shard-{i}-of-3.csv")), &csv).expect("copy");
            (format!("shard {i}'s table from another sweep"), false)
        }
        8 => {
            let r = pick(rng);
            lines.remove(r);
            write(lines.concat());
            (format!("shard {i} line {r} removed"), false)
        }
        9 => {
            lines.push(b"1,2\n".to_vec());
            write(lines.concat());
            (format!("a two-cell row in shard {i}"), true)
        }
        10 => {
            let text = String::from_utf8(read(&manifest)).expect("utf-8");
            let cut = text.len() / 2;
            std::fs::write(&manifest, &text[..cut]).expect("write");
            (format!("manifest {i} cut"), false)
        }
        11 => {
            let text = String::from_utf8(read(&manifest)).expect("utf-8");
            std::fs::write(&manifest, text.replace("\"points\": 9", "\"points\": 10"))
                .expect("write");
            (format!("manifest {i}'s spec edited"), false)
        }
        _ => {
            std::fs::copy(
                other.join(format!("manifest.shard-{i}-of-3.json")),
                &manifest,
            )
            .expect("copy");
            (format!("manifest {i} of another sweep"), false)
        }
    }
}

#[test]
fn merge_refuses_every_shard_it_cannot_trust_naming_the_file() {
    let good = tempfile::tempdir().expect("dir");
    shards(good.path());
    let out = ok(merge(good.path()));
    assert!(stderr(&out).contains("merged 3 shards, 9 points"));
    assert!(read(&good.path().join("sweep.csv")) == fresh().0);
    let other = tempfile::tempdir().expect("dir");
    for i in 0..3 {
        ok(sweep_cmd(
            other.path(),
            &["sim.duration=0.4"],
            &["--shard", &format!("{i}/3")],
        )
        .output()
        .expect("runs"));
    }
    for kind in 0..13 {
        for seed in 0..cases(2) as u64 {
            let mut rng = Rng(seed * 17 + kind as u64);
            let d = tempfile::tempdir().expect("dir");
            for name in names(good.path()) {
                if name.contains(".shard-") {
                    std::fs::copy(good.path().join(&name), d.path().join(&name)).expect("copy");
                }
            }
            let (what, line_blamed) = corrupt_shards(kind, &mut rng, d.path(), other.path());
            let out = merge(d.path());
            let err = stderr(&out);
            let case = format!("kind {kind} seed {seed} ({what})");
            assert_eq!(out.status.code(), Some(2), "{case}: {err}");
            assert!(!err.contains("panicked"), "{case}: {err}");
            assert!(
                err.contains("sweep.shard-") || err.contains("manifest.shard-"),
                "{case}: names the file: {err}"
            );
            if line_blamed {
                assert!(err.contains(" line "), "{case}: names the line: {err}");
            }
            assert_eq!(err.lines().count(), 1, "{case}: one message: {err}");
            assert!(!d.path().join("sweep.csv").exists(), "{case}");
        }
    }
}

/// Breaks one file of a shard directory.
type Breaker = Box<dyn Fn(&Path)>;

#[test]
fn merge_names_missing_unreadable_and_mixed_shards_and_does_not_create_its_directory() {
    let d = tempfile::tempdir().expect("dir");
    let absent = d.path().join("absent");
    let out = merge(&absent);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("no such directory"),
        "{}",
        stderr(&out)
    );
    assert!(!absent.exists(), "sweep-merge created its directory");

    let base = tempfile::tempdir().expect("dir");
    shards(base.path());
    let fresh_copy = |d: &Path| {
        for name in names(base.path()) {
            std::fs::copy(base.path().join(&name), d.join(&name)).expect("copy");
        }
    };
    const TABLE: &str = "sweep.shard-1-of-3.csv";
    let cases: Vec<(&str, Breaker)> = vec![
        (
            "No such file",
            Box::new(|d: &Path| std::fs::remove_file(d.join(TABLE)).expect("rm")),
        ),
        (
            "No such file",
            Box::new(|d: &Path| {
                std::fs::remove_file(d.join(TABLE)).expect("rm");
                std::os::unix::fs::symlink(d.join("nowhere"), d.join(TABLE)).expect("link");
            }),
        ),
        (
            "is a directory",
            Box::new(|d: &Path| {
                std::fs::remove_file(d.join(TABLE)).expect("rm");
                std::fs::create_dir(d.join(TABLE)).expect("dir");
            }),
        ),
        (
            "is not UTF-8",
            Box::new(|d: &Path| {
                let mut bytes = read(&d.join(TABLE));
                bytes.insert(3, 0xfe);
                std::fs::write(d.join(TABLE), bytes).expect("write");
            }),
        ),
    ];
    for (piece, break_it) in cases {
        let d = tempfile::tempdir().expect("dir");
        fresh_copy(d.path());
        break_it(d.path());
        let out = merge(d.path());
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{piece}: {err}");
        assert!(err.contains(piece) && err.contains(TABLE), "{piece}: {err}");
        assert!(!err.contains("cannot write"), "{piece}: {err}");
    }
    // Shards of a 3-way and a 4-way split of one sweep in one directory.
    let mixed = tempfile::tempdir().expect("dir");
    fresh_copy(mixed.path());
    ok(sweep(mixed.path(), &["--shard", "0/4"]));
    let out = merge(mixed.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("split 3 and 4 ways"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn impossible_sweeps_are_refused_before_any_work_with_readable_numbers() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["--shard", "1/1000000000"],
            "at most the number of points (9)",
        ),
        (
            &["--jobs", "100000"],
            "--jobs 100000: must be between 1 and",
        ),
        (&["--jobs", "0"], "--jobs 0: must be between 1 and"),
        (
            &["--vary", "controller.k[0]=lin:1:2:3"],
            "sets a value that --vary controller.k[*] also sets",
        ),
        (
            &["--vary", "controller.lambda[1]=log:0.1:2:3"],
            "--vary controller.lambda[1]: is given twice",
        ),
        (
            &["--vary", "controller.k=list:[1,1,1]"],
            "--vary controller.k: sets a value that --vary controller.k[*] also sets",
        ),
        (
            &["--random", "20000000", "--yes"],
            "20000000 points; at most 10000000 can be run",
        ),
    ];
    for (args, piece) in cases {
        let d = tempfile::tempdir().expect("dir");
        let started = Instant::now();
        let out = sweep(&d.path().join("s"), args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(piece), "{args:?}: {err}");
        assert!(started.elapsed() < Duration::from_secs(60), "{args:?}");
        assert!(!d.path().join("s").join("sweep.csv.inprogress").exists());
    }
    // 10²⁴ points: named as such, not as 18446744073709551615, with or without --yes.
    let huge: Vec<String> = (0..8)
        .map(|k| format!("controller.gamma[{k}]=lin:1:2:1000"))
        .take(7)
        .chain(["controller.k[0]=lin:1:2:1000".to_string()])
        .collect();
    for yes in [false, true] {
        let d = tempfile::tempdir().expect("dir");
        let mut cmd = bin();
        cmd.args(["sweep", "-s", "paper-slope"]);
        for v in &huge {
            cmd.args(["--vary", v]);
        }
        if yes {
            cmd.arg("--yes");
        }
        let out = cmd.arg("--out").arg(d.path()).output().expect("runs");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("1000000000000000000000000 points"),
            "the count as it is: {err}"
        );
        assert!(!err.contains("18446744073709551615"), "{err}");
    }
}

#[test]
fn outputs_that_are_directories_are_refused_before_any_point_is_computed() {
    for name in [
        "sweep.csv",
        "heatmap.png",
        "manifest.json",
        "sweep.csv.inprogress",
    ] {
        let d = tempfile::tempdir().expect("dir");
        std::fs::create_dir_all(d.path().join(name)).expect("dir");
        // 400 points of 40 s would take minutes in this build: a refusal within seconds is before the work.
        let started = Instant::now();
        let out = bin()
            .args(["sweep", "-s", "paper-slope"])
            .args(["--vary", "controller.k[*]=lin:20:200:20"])
            .args(["--vary", "controller.lambda[*]=log:0.1:2:20", "--out"])
            .arg(d.path())
            .output()
            .expect("runs");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(name) && err.contains("directory"),
            "{name}: {err}"
        );
        assert!(started.elapsed() < Duration::from_secs(60), "{name}");
    }
}

fn finish(child: Child) -> Output {
    child.wait_with_output().expect("output")
}

/// A sweep that takes a few seconds in this build: 40 points of 10 s on one job.
fn long_sweep(dir: &Path, extra: &[&str]) -> Command {
    let mut cmd = bin();
    cmd.args(["sweep", "-s", "paper-slope", "--set", "sim.duration=10"])
        .args(["--vary", "controller.k[*]=lin:20:200:40", "--jobs", "1"])
        .args(extra)
        .arg("--out")
        .arg(dir);
    cmd
}

#[test]
fn shards_run_at_once_into_one_directory_but_not_twice_or_beside_a_whole_sweep() {
    let d = tempfile::tempdir().expect("dir");
    let mut slow = spawn(long_sweep(d.path(), &["--shard", "0/2"]));
    wait_for(
        &d.path().join("sweep.shard-0-of-2.csv.inprogress"),
        &mut slow,
    );
    // Held still (with its locks) while the others try, so that it is certainly running meanwhile.
    signal(&slow, "STOP");
    // The same shard again: refused, naming the partial file it holds.
    let twice = long_sweep(d.path(), &["--shard", "0/2"])
        .output()
        .expect("runs");
    assert_eq!(twice.status.code(), Some(2), "{}", stderr(&twice));
    assert!(
        stderr(&twice).contains("another mecanum-mrac process is computing these points"),
        "{}",
        stderr(&twice)
    );
    // A whole sweep into the same directory: refused by the directory lock.
    let whole = long_sweep(d.path(), &[]).output().expect("runs");
    assert_eq!(whole.status.code(), Some(2), "{}", stderr(&whole));
    assert!(
        stderr(&whole).contains("another mecanum-mrac process is writing into this directory"),
        "{}",
        stderr(&whole)
    );
    // The other shard, at the same time: it runs and finishes while the first is still computing.
    ok(long_sweep(d.path(), &["--shard", "1/2"])
        .output()
        .expect("runs"));
    assert!(d.path().join("sweep.shard-1-of-2.csv").is_file());
    assert!(
        slow.try_wait().expect("poll").is_none(),
        "shard 0 still runs"
    );
    signal(&slow, "CONT");
    let first = finish(slow);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    ok(merge(d.path()));
    let one = tempfile::tempdir().expect("dir");
    ok(long_sweep(one.path(), &[]).output().expect("runs"));
    assert_eq!(
        read(&d.path().join("sweep.csv")),
        read(&one.path().join("sweep.csv")),
        "two shards at once merge into the one-machine table"
    );
}

#[test]
fn an_interrupted_sweep_says_how_to_resume_and_resumes_to_the_same_table() {
    let d = tempfile::tempdir().expect("dir");
    let partial = d.path().join("sweep.csv.inprogress");
    let mut child = spawn(long_sweep(d.path(), &[]));
    // Wait for two rows after the spec and header lines.
    let started = Instant::now();
    while std::fs::read_to_string(&partial)
        .map(|t| t.lines().count())
        .unwrap_or(0)
        < 4
    {
        assert!(child.try_wait().expect("poll").is_none(), "ended too soon");
        assert!(started.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(10));
    }
    signal(&child, "STOP");
    signal(&child, "INT");
    signal(&child, "CONT");
    let out = finish(child);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted by SIGINT")
            && err.contains("points done are kept in")
            && err.contains("run the same command with --resume"),
        "{err}"
    );
    assert!(partial.exists());
    let out = ok(long_sweep(d.path(), &["--resume"]).output().expect("runs"));
    assert!(!stderr(&out).contains(" 0 resumed"), "{}", stderr(&out));
    let one = tempfile::tempdir().expect("dir");
    ok(long_sweep(one.path(), &[]).output().expect("runs"));
    assert_eq!(
        read(&d.path().join("sweep.csv")),
        read(&one.path().join("sweep.csv"))
    );
    assert!(!partial.exists());
}

#[test]
fn a_shards_temporary_files_left_by_a_killed_run_are_removed_by_its_next_run_only() {
    let d = tempfile::tempdir().expect("dir");
    // Left by runs on another machine of a shared file system (a live process id there, a dead one here).
    let mine = d
        .path()
        .join(".sweep.shard-0-of-2.csv.mecanum-mrac-1-0.partial");
    let theirs = d
        .path()
        .join(".sweep.shard-1-of-2.csv.mecanum-mrac-1-0.partial");
    std::fs::write(&mine, "x").expect("write");
    std::fs::write(&theirs, "x").expect("write");
    ok(sweep(d.path(), &["--shard", "0/2"]));
    assert!(!mine.exists(), "shard 0's stale temporary is removed");
    assert!(
        theirs.exists(),
        "shard 1's is left to shard 1 (it may be writing it)"
    );
    let listed: Vec<PathBuf> = names(d.path()).into_iter().map(PathBuf::from).collect();
    assert!(listed.contains(&PathBuf::from("sweep.shard-0-of-2.csv")));
}
