//! Recordings, long runs and concurrent writers attacked as a hostile but fair user would (issue 38's cases,
//! each rebuilt from its description): recordings that grow linearly and are refused before the run when no
//! reader would open them; two runs naming one output; well-formed files that lie (an edited sample with its
//! CRC recomputed, another scenario attached, samples of a second robot without its scenario, a sample at
//! t = 1e300, a forged event); bombs and overflowing lengths; FIFOs and devices; and the messages that were
//! misleading. Every reader here must answer at once, with status 2 and one line naming the file.

mod common;
#[path = "support/mcap_craft.rs"]
mod mcap_craft;

use common::{bin, ok, signal, spawn};
use mcap_craft::{Craft, Item};
use mecanum_mrac::recording;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn simulate(args: &[&str], out: &Path) -> Output {
    bin()
        .arg("simulate")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("runs")
}

/// Runs `cmd` and kills it after `limit` (a hang is a failure, not a stuck test).
fn within(mut cmd: Command, limit: Duration) -> Output {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    let started = Instant::now();
    while child.try_wait().expect("polls").is_none() {
        if started.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().expect("ends");
            panic!(
                "{cmd:?} still ran after {limit:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().expect("ends")
}

/// `inspect PATH` refused with status 2 and one line naming the file (within 30 s, under a 1.5 GiB address
/// space: a reader that tried to hold more would abort, not exit 2); the line.
fn refused(path: &Path) -> String {
    let mut cmd = Command::new("prlimit");
    cmd.arg(format!("--as={}", 3_u64 << 29))
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_mecanum-mrac"))
        .arg("inspect")
        .arg(path);
    let o = within(cmd, Duration::from_secs(30));
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{}: {err}", path.display());
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let name = path.file_name().expect("name").to_string_lossy();
    assert!(err.contains(name.as_ref()), "{err}");
    err
}

/// A short recording of `args` in `dir`, its bytes.
fn recorded(dir: &Path, name: &str, args: &[&str]) -> Vec<u8> {
    let path = dir.join(name);
    ok(simulate(args, &path));
    std::fs::read(path).expect("recording")
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("write");
    path
}

const SHORT: &[&str] = &["-s", "paper-slope", "--set", "sim.duration=2"];
/// A 2 s scenario with a second robot and a push at 1 s, written into `dir`.
fn pushed_with_second(dir: &Path) -> PathBuf {
    write(
        dir,
        "pushed.toml",
        b"name = \"pushed\"\n[sim]\nduration = 2.0\n[compare]\nset = { \"controller.adapt\" = false }\n\
          [[events]]\nat = 1.0\nlabel = \"push\"\nimpulse = [5.0, 0.0, 0.0]\n",
    )
}

// N1 ------------------------------------------------------------------------------------------------------------

#[test]
fn a_recording_grows_linearly_within_its_predicted_size_and_one_no_reader_opens_is_refused_first() {
    let d = tempfile::tempdir().expect("dir");
    let mut sizes = Vec::new();
    for duration in [30, 120] {
        let path = d.path().join(format!("c{duration}.mcap"));
        let set = format!("sim.duration={duration}");
        ok(simulate(&["-s", "circle-slope", "--set", &set], &path));
        let run = recording::open(&path).expect("reads back");
        let scenario =
            mecanum_mrac::scenario::Scenario::load("circle-slope", &[set]).expect("loads");
        let sampling =
            mecanum_mrac::run::Sampling::from_hz(100.0, scenario.config.dt_s).expect("rate");
        let predicted =
            recording::size::predicted_bytes(&scenario, sampling, None).expect("predicts");
        assert!(
            run.record_bytes <= predicted && predicted as f64 <= 1.3 * run.record_bytes as f64,
            "{duration} s: {} bytes of records, {predicted} predicted",
            run.record_bytes
        );
        sizes.push(std::fs::metadata(&path).expect("size").len() as f64);
    }
    // Four times the run, about four times the bytes (every trail message held the whole trail: 11×).
    let ratio = sizes[1] / sizes[0];
    assert!((3.6..4.4).contains(&ratio), "{sizes:?}: {ratio}");

    // 5,000 s at 100 Hz: refused before any work (at once, no file), saying how long a run at this rate may
    // be; 100,000 s at 0.01 Hz, small but 10⁸ steps for every reader to simulate again, too.
    let out = d.path().join("long.mcap");
    for (set, hz, says) in [
        ("sim.duration=5000", "100", "at most about"),
        (
            "sim.duration=100000",
            "0.01",
            "a recording may take at most 10000000",
        ),
    ] {
        let started = Instant::now();
        let o = simulate(&["--set", set, "--sample-hz", hz], &out);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("--out") && err.contains("long.mcap") && err.contains(says),
            "{err}"
        );
        assert!(started.elapsed() < Duration::from_secs(10));
    }
    assert_eq!(
        std::fs::read_dir(d.path()).expect("list").count(),
        2,
        "only c30 and c120"
    );

    // A run that diverges after its last sample (at step 3 of 5, sampled every 10 steps) logs the divergence
    // and reads back as not completed; an event label of 200 characters is kept as readers keep it.
    let diverged = d.path().join("diverged.mcap");
    let o = simulate(
        &[
            "--set",
            "controller.k=[90000, 90000, 90000]",
            "--set",
            "terrain.friction=1e9",
            "--set",
            "sim.duration=0.005",
        ],
        &diverged,
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let o = ok(bin().arg("inspect").arg(&diverged).output().expect("runs"));
    assert!(String::from_utf8_lossy(&o.stdout).contains("completed   no"));
    let label = "a".repeat(200);
    let long_label = write(
        d.path(),
        "label.toml",
        format!(
            "name = \"label\"\n[sim]\nduration = 2.0\n[[events]]\nat = 1.0\nlabel = \"{label}\"\nimpulse = [1.0, 0.0, 0.0]\n"
        )
        .as_bytes(),
    );
    let labelled = d.path().join("label.mcap");
    ok(bin()
        .arg("simulate")
        .arg("-s")
        .arg(&long_label)
        .arg("--out")
        .arg(&labelled)
        .output()
        .expect("runs"));
    ok(bin().arg("inspect").arg(&labelled).output().expect("runs"));
}

// N2 ------------------------------------------------------------------------------------------------------------

#[test]
fn a_second_run_naming_an_output_in_use_is_refused_at_once_and_the_first_writes_both() {
    let d = tempfile::tempdir().expect("dir");
    let (csv, json) = (d.path().join("run.csv"), d.path().join("run.json"));
    let mut first = bin();
    first
        .args(["simulate", "--set", "sim.duration=200", "--out"])
        .arg(&csv)
        .arg("--metrics")
        .arg(&json);
    let mut first = spawn(first);
    let lock = d.path().join(".run.json.mecanum-mrac.lock");
    let started = Instant::now();
    while !lock.exists() {
        assert!(first.try_wait().expect("polls").is_none(), "ended first");
        assert!(started.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(5));
    }
    signal(&first, "STOP");
    // Another run, its --metrics the first's JSON (and its CSV another file): refused, naming that path.
    let other = d.path().join("other.csv");
    let mut second = bin();
    second
        .args(["simulate", "--set", "sim.duration=1", "--out"])
        .arg(&other)
        .arg("--metrics")
        .arg(&json);
    let o = within(second, Duration::from_secs(30));
    signal(&first, "CONT");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--metrics")
            && err.contains("run.json")
            && err.contains("another mecanum-mrac process"),
        "{err}"
    );
    assert!(!other.exists());
    let first = first.wait_with_output().expect("first ends");
    assert!(first.status.success(), "{}", stderr(&first));
    // The CSV and the JSON are of the same run, and no lock file is left.
    let metrics: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&json).expect("json")).expect("parses");
    assert_eq!(metrics["duration_s"].as_f64(), Some(200.0), "{metrics}");
    let text = std::fs::read_to_string(&csv).expect("csv");
    let last_t: f64 = text
        .lines()
        .last()
        .and_then(|l| l.split(',').next())
        .and_then(|t| t.parse().ok())
        .expect("a last row");
    assert_eq!(last_t, 200.0);
    let mut names: Vec<String> = std::fs::read_dir(d.path())
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["run.csv", "run.json"]);
}

// N4, and files that are well formed and lie ------------------------------------------------------------------

#[test]
fn well_formed_recordings_that_do_not_replay_are_refused_by_inspect_naming_what_differs() {
    let d = tempfile::tempdir().expect("dir");
    let good = recorded(d.path(), "good.mcap", SHORT);
    let craft = Craft::parse(&good);
    // As written again by the crafting code, unchanged: it reads (so what follows is refused for its lie).
    ok(bin()
        .arg("inspect")
        .arg(write(d.path(), "same.mcap", &craft.write("zstd")))
        .output()
        .expect("runs"));
    let sample = craft.channel("/robot/sample");

    // An edited sample, its chunk's CRC recomputed: sample 101's y (tag 3, the third double) changed.
    let mut edited = craft.clone();
    edited.edit_messages(sample, |k, body| {
        if k == 100 {
            let data = mcap_craft::message_data(body).to_vec();
            let mut row = mecanum_mrac::recording::wire::decode_row(&data[..]).expect("decodes");
            row[2] += 0.25;
            body.truncate(22);
            body.extend(encode_row(&row));
        }
    });
    let err = refused(&write(d.path(), "edited.mcap", &edited.write("zstd")));
    assert!(
        err.contains("does not replay here: at t = 1 s its robot's `y` was recorded as"),
        "{err}"
    );

    // Another scenario attached (the flat ground's, with this run's duration).
    let mut other = craft.clone();
    let flat = mecanum_mrac::scenario::Scenario::load("paper-flat", &["sim.duration=2".into()])
        .expect("loads")
        .to_toml()
        .expect("toml");
    other.replace_attachment("scenario.toml", flat.as_bytes());
    let err = refused(&write(d.path(), "other.mcap", &other.write("zstd")));
    assert!(err.contains("does not replay here"), "{err}");

    // A sample repeated.
    let mut twice = craft.clone();
    for item in &mut twice.items {
        if let Item::Chunk { records, .. } = item {
            let at = records
                .iter()
                .position(|(op, b)| {
                    *op == mcap_craft::MESSAGE && u16::from_le_bytes([b[0], b[1]]) == sample
                })
                .expect("a sample");
            let copy = records[at].clone();
            records.insert(at + 1, copy);
            break;
        }
    }
    let err = refused(&write(d.path(), "twice.mcap", &twice.write("zstd")));
    assert!(
        err.contains("sample 2 at t = 0 s, where sampling at 100 Hz"),
        "{err}"
    );

    // N7: a sample at t = 1e300 (it hung `view --run` replaying to that time): refused at once.
    let mut far = craft.clone();
    far.edit_messages(sample, |k, body| {
        if k == 150 {
            let mut row = mecanum_mrac::recording::wire::decode_row(mcap_craft::message_data(body))
                .expect("decodes");
            row[0] = 1e300;
            body.truncate(22);
            body.extend(encode_row(&row));
        }
    });
    let err = refused(&write(d.path(), "far.mcap", &far.write("zstd")));
    assert!(err.contains("at t = 1e300 s"), "{err}");

    // sample_hz from the file: NaN and 0 are named, not shown as "at NaN Hz".
    for hz in ["NaN", "0"] {
        let mut meta = craft.clone();
        meta.replace_metadata(mcap_craft::metadata_body(
            "mecanum-mrac",
            &[("sample_hz", hz), ("scenario", "paper-slope")],
        ));
        let err = refused(&write(
            d.path(),
            &format!("hz{hz}.mcap"),
            &meta.write("zstd"),
        ));
        assert!(err.contains(&format!("sample_hz = `{hz}`")), "{err}");
    }

    // N4: samples of a second robot and no compare.toml (the viewer skipped 201 of 402 samples).
    let scenario = pushed_with_second(d.path());
    let scenario = scenario.to_str().expect("utf-8");
    let pair = Craft::parse(&recorded(
        d.path(),
        "pair.mcap",
        &["-s", scenario, "--compare"],
    ));
    let mut lone = pair.clone();
    lone.remove_attachment("compare.toml");
    let err = refused(&write(d.path(), "lone.mcap", &lone.write("zstd")));
    assert!(
        err.contains("201 samples of a second robot on `/compare/sample`")
            && err.contains("compare.toml"),
        "{err}"
    );

    // A forged event label (its chunk's CRC recomputed).
    let events = pair.channel("/events");
    let mut forged = pair.clone();
    let log = mecanum_mrac::recording::wire::LogEntry {
        message: "completed yes".into(),
        name: "robot".into(),
    };
    forged.edit_messages(events, |_, body| {
        body.truncate(22);
        body.extend(prost::Message::encode_to_vec(&log));
    });
    let bytes = forged.write("zstd");
    assert!(bytes != pair.write("zstd"), "the push was logged");
    let err = refused(&write(d.path(), "forged.mcap", &bytes));
    assert!(
        err.contains("logs other events than its scenario fires: its second robot fires \"push\" at t = 1 s, which the recording does not log"),
        "{err}"
    );
}

fn encode_row(row: &[f64; mecanum_mrac::output::csv::COLUMNS]) -> Vec<u8> {
    let mut out = Vec::new();
    foxglove::Encode::encode(
        &mecanum_mrac::recording::sample::RobotSample::from_values(row),
        &mut out,
    )
    .expect("encodes");
    out
}

// N5, N6 and other lengths --------------------------------------------------------------------------------------

/// A zstd frame of `size` zero bytes made of RLE blocks: a few bytes per 128 KiB.
fn zstd_zeros(size: u64) -> Vec<u8> {
    let mut frame = vec![0x28, 0xB5, 0x2F, 0xFD];
    // Frame header: an 8-byte content size, not a single segment; a 1 MiB window.
    frame.push(0b1100_0000);
    frame.push(10 << 3);
    frame.extend_from_slice(&size.to_le_bytes());
    let mut left = size;
    while left > 0 {
        let n = left.min(128 << 10);
        left -= n;
        let last = u32::from(left == 0);
        let header = last | (1 << 1) | ((n as u32) << 3);
        frame.extend_from_slice(&header.to_le_bytes()[..3]);
        frame.push(0);
    }
    frame
}

#[test]
fn bombs_and_lengths_beyond_their_record_are_refused_in_bounded_time_and_memory() {
    let d = tempfile::tempdir().expect("dir");
    let good = Craft::parse(&recorded(d.path(), "good.mcap", SHORT));
    let header = good.items[0].clone();

    // N5: chunks that each decompress to 63.5 MiB of zeros (7.4 million empty records of an unknown kind)
    // from about 2 KiB: refused past the 512 MiB that a recording may decompress to, without holding it
    // (1.5 GiB of address space).
    let size = 9 * 7_400_000;
    let zeros = zstd_zeros(size);
    let mut bomb = Craft {
        items: vec![header.clone()],
    };
    for _ in 0..12 {
        let body = mcap_craft::chunk_body_raw(0, 0, size, 0, "zstd", &zeros);
        bomb.items.push(Item::Record(mcap_craft::CHUNK, body));
    }
    let bytes = bomb.write("zstd");
    assert!(bytes.len() < 100_000, "{} bytes", bytes.len());
    let err = refused(&write(d.path(), "bomb.mcap", &bytes));
    assert!(
        err.contains("more than 536870912 bytes of records once decompressed"),
        "{err}"
    );

    // One chunk that claims 8 GiB: refused before a byte is decompressed.
    let mut claims = Craft {
        items: vec![header.clone()],
    };
    let body = mcap_craft::chunk_body_raw(0, 0, 8 << 30, 0, "zstd", &zeros);
    claims.items.push(Item::Record(mcap_craft::CHUNK, body));
    let err = refused(&write(d.path(), "claims.mcap", &claims.write("zstd")));
    assert!(
        err.contains("a chunk of 8589934592 bytes uncompressed"),
        "{err}"
    );

    // A chunk that holds more than it declares.
    let mut more = Craft {
        items: vec![header.clone()],
    };
    let body = mcap_craft::chunk_body_raw(0, 0, 1000, 0, "zstd", &zstd_zeros(5000));
    more.items.push(Item::Record(mcap_craft::CHUNK, body));
    let err = refused(&write(d.path(), "more.mcap", &more.write("zstd")));
    assert!(
        err.contains("decompresses to 1001 or more bytes, not the 1000 it declares"),
        "{err}"
    );

    // A record claiming u64::MAX bytes, and a string claiming 4 GiB inside a record of a few bytes.
    let mut bytes = mcap_craft::MAGIC.to_vec();
    bytes.push(mcap_craft::HEADER);
    bytes.extend_from_slice(&u64::MAX.to_le_bytes());
    bytes.extend_from_slice(b"tail");
    let err = refused(&write(d.path(), "huge_record.mcap", &bytes));
    assert!(
        err.contains("a record of 18446744073709551615 bytes"),
        "{err}"
    );
    let mut strings = good.clone();
    let mut channel = Vec::new();
    channel.extend_from_slice(&7_u16.to_le_bytes());
    channel.extend_from_slice(&0_u16.to_le_bytes());
    channel.extend_from_slice(&u32::MAX.to_le_bytes());
    channel.extend_from_slice(b"short");
    strings
        .items
        .insert(1, Item::Record(mcap_craft::CHANNEL, channel));
    let err = refused(&write(d.path(), "string.mcap", &strings.write("zstd")));
    assert!(
        err.contains("a field claims 4294967295 bytes where 5 are left"),
        "{err}"
    );

    // N6: summary indexes whose offset + length overflow (the `mcap` crate panics on them, docs/upstream):
    // this reader does not follow the summary's indexes, so the file reads as its data section says.
    let mut overflow = good.clone();
    for item in &mut overflow.items {
        if let Item::Record(mcap_craft::ATTACHMENT_INDEX | mcap_craft::CHUNK_INDEX, body) = item {
            body[..8].copy_from_slice(&(u64::MAX - 3).to_le_bytes());
            body[8..16].copy_from_slice(&10_u64.to_le_bytes());
        }
    }
    let o = within(
        {
            let mut cmd = bin();
            cmd.arg("inspect")
                .arg(write(d.path(), "overflow.mcap", &overflow.write("zstd")));
            cmd
        },
        Duration::from_secs(30),
    );
    assert!(o.status.success(), "{}", stderr(&o));

    // lz4 chunks (as `mcap recompress --compression lz4` writes them) read back to the same samples; an
    // unknown compression is named.
    let lz4 = write(d.path(), "lz4.mcap", &good.write("lz4"));
    let zstd = write(d.path(), "zstd.mcap", &good.write("zstd"));
    assert_eq!(
        recording::open(&lz4).expect("lz4 reads").robot,
        recording::open(&zstd).expect("zstd reads").robot
    );
    let mut brotli = Craft {
        items: vec![header],
    };
    let body = mcap_craft::chunk_body_raw(0, 0, 4, 0, "brotli", b"abcd");
    brotli.items.push(Item::Record(mcap_craft::CHUNK, body));
    let err = refused(&write(d.path(), "brotli.mcap", &brotli.write("zstd")));
    assert!(
        err.contains("compressed with `brotli`, which this reader does not read"),
        "{err}"
    );
}

// N10, N11 ------------------------------------------------------------------------------------------------------

fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(made.success());
}

#[test]
fn fifos_and_devices_are_refused_before_a_byte_is_read() {
    let d = tempfile::tempdir().expect("dir");
    // A recording that is a FIFO, or /dev/zero (read to 1 GiB before), refused at once.
    let fifo = d.path().join("run.mcap");
    mkfifo(&fifo);
    assert!(refused(&fifo).contains("is a FIFO, not a regular file"));
    let zero = d.path().join("zero.mcap");
    std::os::unix::fs::symlink("/dev/zero", &zero).expect("link");
    assert!(refused(&zero).contains("is a character device, not a regular file"));

    // A scenario file that is a FIFO.
    let scenario = d.path().join("s.toml");
    mkfifo(&scenario);
    let mut cmd = bin();
    cmd.args(["simulate", "-s"])
        .arg(&scenario)
        .args(["--out", "-"]);
    let o = within(cmd, Duration::from_secs(30));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a FIFO"), "{}", stderr(&o));

    // A shard's table, and a partial sweep, that are FIFOs.
    let shards = d.path().join("shards");
    ok(bin()
        .args([
            "sweep",
            "--set",
            "sim.duration=1",
            "--vary",
            "controller.k[*]=list:50,100",
        ])
        .args(["--shard", "0/1", "--out"])
        .arg(&shards)
        .output()
        .expect("runs"));
    let table = shards.join("sweep.shard-0-of-1.csv");
    std::fs::remove_file(&table).expect("rm");
    mkfifo(&table);
    let mut cmd = bin();
    cmd.arg("sweep-merge").arg(&shards);
    let o = within(cmd, Duration::from_secs(30));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a FIFO"), "{}", stderr(&o));

    let sweep = d.path().join("sweep");
    std::fs::create_dir(&sweep).expect("dir");
    mkfifo(&sweep.join("sweep.csv.inprogress"));
    let mut cmd = bin();
    cmd.args([
        "sweep",
        "--set",
        "sim.duration=1",
        "--vary",
        "controller.k[*]=list:50,100",
    ])
    .args(["--resume", "--out"])
    .arg(&sweep);
    let o = within(cmd, Duration::from_secs(30));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("FIFO"), "{}", stderr(&o));
}

// Messages ------------------------------------------------------------------------------------------------------

#[test]
fn inspect_escapes_what_a_file_says_so_a_label_cannot_forge_a_line_or_drive_the_terminal() {
    let d = tempfile::tempdir().expect("dir");
    let scenario = d.path().join("forge.toml");
    std::fs::write(
        &scenario,
        "name = \"forge\"\n[sim]\nduration = 2.0\n[[events]]\nat = 1.0\nlabel = \"push\\u001b[2J\\n  completed   yes\"\nimpulse = [1.0, 0.0, 0.0]\n",
    )
    .expect("write");
    let run = d.path().join("forge.mcap");
    ok(bin()
        .args(["simulate", "-s"])
        .arg(&scenario)
        .arg("--out")
        .arg(&run)
        .output()
        .expect("runs"));
    let o = ok(bin().arg("inspect").arg(&run).output().expect("runs"));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains('\u{1b}'), "{text}");
    assert_eq!(text.matches("completed").count(), 2, "{text}");
    assert!(
        text.contains("push\\u{1b}[2J\\n  completed   yes"),
        "{text}"
    );
    assert_eq!(
        text.lines()
            .filter(|l| l.starts_with("  completed"))
            .count(),
        1,
        "{text}"
    );
}

#[test]
fn misleading_messages_now_say_what_is_wrong() {
    let d = tempfile::tempdir().expect("dir");
    // `sweep-merge` of a file: not "(it is created if missing)".
    let file = write(d.path(), "afile", b"x");
    let o = bin().arg("sweep-merge").arg(&file).output().expect("runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is a file, not a directory")
            && !stderr(&o).contains("created if missing"),
        "{}",
        stderr(&o)
    );
    // `--out d` whose sweep.csv is a directory names --out d and the file.
    let out = d.path().join("d");
    std::fs::create_dir_all(out.join("sweep.csv")).expect("dir");
    let o = bin()
        .args([
            "sweep",
            "--set",
            "sim.duration=1",
            "--vary",
            "controller.k[*]=list:50,100",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("--out {}:", out.display()))
            && err.contains("sweep.csv`, where the sweep writes"),
        "{err}"
    );
    // sim.duration = inf: not "must be positive".
    let o = bin()
        .args(["simulate", "--set", "sim.duration=inf", "--out", "-"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("must be a finite number of seconds"),
        "{}",
        stderr(&o)
    );
    // A 301-digit number and a 60,000-deep array are cut in the message.
    let digits = format!("robot.mass={}", "9".repeat(301));
    let deep = format!("robot.cog={}0{}", "[".repeat(60_000), "]".repeat(60_000));
    for set in [digits, deep] {
        let o = within(
            {
                let mut cmd = bin();
                cmd.args(["simulate", "--set", &set, "--out", "-"]);
                cmd
            },
            Duration::from_secs(30),
        );
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}",
            &stderr(&o)[..stderr(&o).len().min(300)]
        );
        assert!(stderr(&o).len() < 600, "{} characters", stderr(&o).len());
    }
    // θ̂(0) = 1e300 was run and "diverged at t = 0 s" with a header-only CSV: refused before any work.
    let csv = d.path().join("theta.csv");
    let o = bin()
        .args(["simulate", "--set", "controller.adaptation=\"plain\""])
        .args([
            "--set",
            "controller.theta0=[1e300, 0, 0, 0, 0, 0, 0]",
            "--out",
        ])
        .arg(&csv)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("controller.theta0") && stderr(&o).contains("±1e12"),
        "{}",
        stderr(&o)
    );
    assert!(!csv.exists());
    // `--out .mcap` is a recording, as every name ending in .mcap.
    let hidden = d.path().join(".mcap");
    ok(simulate(&["--set", "sim.duration=1"], &hidden));
    assert!(
        std::fs::read(&hidden)
            .expect("written")
            .starts_with(mcap_craft::MAGIC)
    );
}

#[test]
fn a_sweep_stopped_by_a_full_disk_says_how_to_resume() {
    let d = tempfile::tempdir().expect("dir");
    let out = d.path().join("sweep");
    let mut cmd = Command::new("prlimit");
    cmd.arg("--fsize=3000")
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_mecanum-mrac"))
        .args([
            "sweep",
            "--set",
            "sim.duration=1",
            "--vary",
            "controller.k[*]=lin:20:200:40",
        ])
        .args(["--jobs", "1", "--out"])
        .arg(&out);
    let o = within(cmd, Duration::from_secs(120));
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("--resume") && err.contains("File too large"),
        "{err}"
    );
}

// N8 ------------------------------------------------------------------------------------------------------------

fn events_scenario(dir: &Path, n: usize) -> PathBuf {
    let mut text = format!(
        "name = \"{n} events\"\n[sim]\nduration = {}.0\n",
        n / 10 + 1
    );
    for i in 0..n {
        text.push_str(&format!(
            "[[events]]\nat = {:.1}\nlabel = \"push {i}\"\nimpulse = [0.1, 0.0, 0.0]\n",
            (i + 1) as f64 * 0.1
        ));
    }
    write(dir, &format!("ev{n}.toml"), text.as_bytes())
}

#[test]
fn more_events_than_the_stated_limit_are_refused_before_any_work_by_every_command() {
    let d = tempfile::tempdir().expect("dir");
    let over = events_scenario(d.path(), mecanum_mrac::scenario::MAX_EVENTS + 1);
    for command in [
        &["simulate", "--out", "-"][..],
        &["render", "--end", "0.1", "--out", "frames"],
        &["view"],
    ] {
        let mut cmd = bin();
        cmd.arg(command[0]).arg("-s").arg(&over).args(&command[1..]);
        cmd.current_dir(d.path())
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY");
        let o = within(cmd, Duration::from_secs(30));
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{command:?}: {err}");
        assert!(err.contains("at most 1000 events"), "{command:?}: {err}");
    }
    // At the limit, a recording of every event reads back and replays.
    let at = events_scenario(d.path(), mecanum_mrac::scenario::MAX_EVENTS);
    let run = d.path().join("at.mcap");
    ok(bin()
        .arg("simulate")
        .arg("-s")
        .arg(&at)
        .arg("--out")
        .arg(&run)
        .output()
        .expect("runs"));
    let read = recording::open(&run).expect("reads");
    assert_eq!(read.events.len(), mecanum_mrac::scenario::MAX_EVENTS);
}
