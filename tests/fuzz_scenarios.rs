//! Grammar-aware fuzzing of what a user feeds the tool: the built-in scenario files with fields deleted,
//! retyped, duplicated, set to extreme or non-finite numbers, arrays of the wrong length, deep nesting, long
//! and unicode strings, a BOM, CRLF line ends, binary junk, truncation; and `--set` arguments built from the
//! schema's field names and a value grammar. Every case runs `simulate` and must end with exit 0, 2 or 3, no
//! panic, one informative line for a refusal, and no file left behind on a refusal.
//!
//! 2,000 cases from two fixed seeds, the same in every run (a failure in CI replays here). Exploring beyond
//! them is an opt-in command: `MECANUM_FUZZ_SEED=clock cargo test --test fuzz_scenarios` draws a seed from the
//! clock and prints it (replay with `MECANUM_FUZZ_SEED=N`); `MECANUM_FUZZ_CASES=N` changes the size.

use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::scenario::builtin::BUILTIN;
use mecanum_mrac::scenario::schema::FIELDS;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use toml::{Table, Value};

/// Steps a valid case may simulate; a longer valid scenario is cut to this many steps by a last `--set`
/// (its parsing and validation, which are what is fuzzed, are unchanged).
const MAX_CASE_STEPS: u64 = 4000;

/// Numbers at the edges: zeros, subnormals, huge, non-finite, integer extremes, π/2.
fn extreme_numbers() -> Vec<Value> {
    vec![
        Value::Float(0.0),
        Value::Float(-0.0),
        Value::Float(5e-324),
        Value::Float(1e-300),
        Value::Float(-1e-300),
        Value::Float(1e300),
        Value::Float(-1e300),
        Value::Float(f64::NAN),
        Value::Float(f64::INFINITY),
        Value::Float(f64::NEG_INFINITY),
        Value::Float(1e16),
        Value::Float(std::f64::consts::FRAC_PI_2),
        Value::Integer(i64::MAX),
        Value::Integer(i64::MIN),
        Value::Integer(-1),
        Value::Integer(0),
    ]
}

const UNICODE: &[&str] = &[
    "ταχύτητα",
    "🚗💨",
    "\u{202e}evil",
    "e\u{301}\u{301}\u{301}",
    "\u{200b}",
    "名前",
    "\u{fffd}",
];

/// A TOML value from a small grammar: numbers of every kind, strings, booleans, dates, arrays, tables.
fn value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        any::<f64>().prop_map(Value::Float),
        (-1e3..1e3f64).prop_map(Value::Float),
        any::<i64>().prop_map(Value::Integer),
        proptest::sample::select(extreme_numbers()),
        any::<bool>().prop_map(Value::Boolean),
        "\\PC{0,12}".prop_map(Value::String),
        proptest::sample::select(UNICODE).prop_map(|s| Value::String(s.to_string())),
        Just(Value::String("matched".into())),
        Just(Value::String("paper".into())),
        Just(Value::Datetime(
            "1979-05-27T07:32:00Z".parse().expect("datetime")
        )),
    ];
    leaf.prop_recursive(3, 24, 8, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..9).prop_map(Value::Array),
            prop::collection::btree_map("[a-z]{1,6}", inner, 0..4)
                .prop_map(|m| Value::Table(m.into_iter().collect())),
        ]
    })
}

/// One change to the parsed scenario. `field` picks among the file's dotted paths (modulo their number).
#[derive(Debug, Clone)]
enum Mutation {
    Delete {
        field: usize,
    },
    Retype {
        field: usize,
        value: Value,
    },
    Extreme {
        field: usize,
        number: usize,
    },
    ArrayLength {
        field: usize,
        keep: usize,
        extra: Vec<f64>,
    },
    Nest {
        field: usize,
        depth: usize,
        table: bool,
    },
    LongString {
        field: usize,
        length: usize,
    },
    UnicodeKey {
        field: usize,
        which: usize,
    },
    UnknownField {
        parent: usize,
        key: String,
    },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let field = any::<usize>();
    prop_oneof![
        field.prop_map(|field| Mutation::Delete { field }),
        (field, value()).prop_map(|(field, value)| Mutation::Retype { field, value }),
        (field, any::<usize>()).prop_map(|(field, number)| Mutation::Extreme { field, number }),
        (
            field,
            0..9usize,
            prop::collection::vec(-10.0..10.0f64, 0..4)
        )
            .prop_map(|(field, keep, extra)| Mutation::ArrayLength { field, keep, extra }),
        (field, 1..150usize, any::<bool>()).prop_map(|(field, depth, table)| Mutation::Nest {
            field,
            depth,
            table
        }),
        (field, 100..20_000usize)
            .prop_map(|(field, length)| Mutation::LongString { field, length }),
        (field, any::<usize>()).prop_map(|(field, which)| Mutation::UnicodeKey { field, which }),
        (field, "[a-z_]{1,10}").prop_map(|(parent, key)| Mutation::UnknownField { parent, key }),
    ]
}

/// A change to the file's text after the tree changes.
#[derive(Debug, Clone)]
enum TextMutation {
    Bom,
    Crlf,
    DuplicateLine { line: usize },
    Junk { at: usize, bytes: Vec<u8> },
    Truncate { at: usize },
}

fn text_mutation() -> impl Strategy<Value = TextMutation> {
    prop_oneof![
        Just(TextMutation::Bom),
        Just(TextMutation::Crlf),
        any::<usize>().prop_map(|line| TextMutation::DuplicateLine { line }),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(at, bytes)| TextMutation::Junk { at, bytes }),
        any::<usize>().prop_map(|at| TextMutation::Truncate { at }),
    ]
}

/// A `--set` argument: a schema field (or a typo of one, a path too deep, an empty key) and a value (TOML text
/// or anything at all).
fn set_argument() -> impl Strategy<Value = String> {
    let names: Vec<&'static str> = FIELDS.iter().map(|(path, _)| *path).collect();
    let key = prop_oneof![
        4 => proptest::sample::select(names.clone()).prop_map(str::to_string),
        1 => (proptest::sample::select(names.clone()), any::<prop::sample::Index>())
            .prop_map(|(k, i)| {
                let mut k = k.to_string();
                k.remove(i.index(k.len()));
                k
            }),
        1 => proptest::sample::select(names).prop_map(|k| format!("{k}.deeper")),
        1 => "\\PC{0,8}",
    ];
    let text = prop_oneof![
        4 => value().prop_map(|v| v.to_string()),
        1 => "\\PC{0,20}",
        1 => proptest::sample::select(UNICODE).prop_map(str::to_string),
    ];
    // Plausible values of the right shape, so that many cases run (and some diverge) rather than being refused.
    let scalar = proptest::sample::select(vec![
        "robot.mass",
        "robot.inertia",
        "terrain.slope",
        "terrain.friction",
        "robot.half_width",
        "sim.dt",
    ]);
    let vector = proptest::sample::select(vec![
        ("controller.k", 3),
        ("controller.lambda", 3),
        ("controller.gamma", 7),
        ("controller.theta0", 7),
        ("robot.cog", 2),
        ("initial.velocity", 3),
    ]);
    let plausible = prop_oneof![
        (scalar, 1e-4..100.0f64).prop_map(|(k, v)| format!("{k}={v:?}")),
        (vector, prop::collection::vec(-5.0..3000.0f64, 7)).prop_map(|((k, n), v)| {
            let items: Vec<String> = v[..n].iter().map(|x| format!("{x:?}")).collect();
            format!("{k}=[{}]", items.join(", "))
        }),
    ];
    prop_oneof![
        6 => (key, text).prop_map(|(k, v)| format!("{k}={v}")),
        4 => plausible,
        1 => "\\PC{0,10}",
    ]
}

#[derive(Debug, Clone)]
struct Case {
    base: usize,
    mutations: Vec<Mutation>,
    text: Vec<TextMutation>,
    sets: Vec<String>,
}

fn case() -> impl Strategy<Value = Case> {
    (
        any::<usize>(),
        prop::collection::vec(mutation(), 0..4),
        prop::collection::vec(text_mutation(), 0..2),
        prop::collection::vec(set_argument(), 0..4),
    )
        .prop_map(|(base, mutations, text, sets)| Case {
            base,
            mutations,
            text,
            sets,
        })
}

/// Every dotted path in `table` (tables included), depth first.
fn paths(prefix: &str, table: &Table, out: &mut Vec<String>) {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        out.push(path.clone());
        if let Value::Table(inner) = value {
            paths(&path, inner, out);
        }
    }
}

/// The table holding the last segment of `path`, and that segment.
fn parent_of<'a>(table: &'a mut Table, path: &str) -> Option<(&'a mut Table, String)> {
    let mut segments: Vec<&str> = path.split('.').collect();
    let last = segments.pop()?.to_string();
    let mut current = table;
    for segment in segments {
        current = current.get_mut(segment)?.as_table_mut()?;
    }
    Some((current, last))
}

fn apply(table: &mut Table, mutation: &Mutation) {
    let mut all = Vec::new();
    paths("", table, &mut all);
    if all.is_empty() {
        return;
    }
    let pick = |i: usize| all[i % all.len()].clone();
    match mutation {
        Mutation::Delete { field } => {
            if let Some((parent, key)) = parent_of(table, &pick(*field)) {
                parent.remove(&key);
            }
        }
        Mutation::Retype { field, value } => set(table, &pick(*field), value.clone()),
        Mutation::Extreme { field, number } => {
            let numbers = extreme_numbers();
            set(
                table,
                &pick(*field),
                numbers[number % numbers.len()].clone(),
            );
        }
        Mutation::ArrayLength { field, keep, extra } => {
            if let Some((parent, key)) = parent_of(table, &pick(*field))
                && let Some(Value::Array(items)) = parent.get_mut(&key)
            {
                items.truncate(*keep);
                items.extend(extra.iter().map(|&x| Value::Float(x)));
            }
        }
        Mutation::Nest {
            field,
            depth,
            table: as_table,
        } => {
            let mut nested = Value::Float(1.0);
            for _ in 0..*depth {
                nested = if *as_table {
                    Value::Table([("a".to_string(), nested)].into_iter().collect())
                } else {
                    Value::Array(vec![nested])
                };
            }
            set(table, &pick(*field), nested);
        }
        Mutation::LongString { field, length } => {
            set(table, &pick(*field), Value::String("x".repeat(*length)))
        }
        Mutation::UnicodeKey { field, which } => {
            if let Some((parent, key)) = parent_of(table, &pick(*field))
                && let Some(value) = parent.remove(&key)
            {
                parent.insert(format!("{key}{}", UNICODE[which % UNICODE.len()]), value);
            }
        }
        Mutation::UnknownField { parent, key } => {
            let path = format!("{}.{key}", pick(*parent));
            set(table, &path, Value::Float(1.0));
        }
    }
}

fn set(table: &mut Table, path: &str, value: Value) {
    if let Some((parent, key)) = parent_of(table, path) {
        parent.insert(key, value);
    }
}

fn mutate_text(text: String, mutation: &TextMutation) -> Vec<u8> {
    match mutation {
        TextMutation::Bom => [b"\xef\xbb\xbf".as_slice(), text.as_bytes()].concat(),
        TextMutation::Crlf => text.replace('\n', "\r\n").into_bytes(),
        TextMutation::DuplicateLine { line } => {
            let lines: Vec<&str> = text.lines().collect();
            if lines.is_empty() {
                return text.into_bytes();
            }
            let k = line % lines.len();
            let mut out: Vec<&str> = lines[..=k].to_vec();
            out.extend_from_slice(&lines[k..]);
            (out.join("\n") + "\n").into_bytes()
        }
        TextMutation::Junk { at, bytes } => {
            let mut out = text.into_bytes();
            let at = at % (out.len() + 1);
            out.splice(at..at, bytes.iter().copied());
            out
        }
        TextMutation::Truncate { at } => {
            let mut out = text.into_bytes();
            out.truncate(at % (out.len() + 1));
            out
        }
    }
}

/// The scenario file's bytes for `case`.
fn scenario_bytes(case: &Case) -> Vec<u8> {
    let base = &BUILTIN[case.base % BUILTIN.len()];
    let mut table: Table = base.toml.parse().expect("built-in scenarios parse");
    for m in &case.mutations {
        apply(&mut table, m);
    }
    let mut bytes = toml::to_string(&table)
        .unwrap_or_else(|_| base.toml.to_string())
        .into_bytes();
    for m in &case.text {
        bytes = mutate_text(String::from_utf8_lossy(&bytes).into_owned(), m);
    }
    bytes
}

/// How many cases ended with exit 0, 2 and 3 (printed, so a run shows what it exercised).
static OUTCOMES: [std::sync::atomic::AtomicU32; 3] =
    [const { std::sync::atomic::AtomicU32::new(0) }; 3];

fn count(slot: usize) {
    OUTCOMES[slot].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
}

/// Runs one case through `simulate` and checks how it ended.
fn check(case: &Case) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().map_err(|e| TestCaseError::fail(e.to_string()))?;
    let file = dir.path().join("scenario.toml");
    let bytes = scenario_bytes(case);
    std::fs::write(&file, &bytes).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let mut sets = case.sets.clone();
    // A valid scenario is cut to a few thousand steps so the run stays short; in-process, this is also a
    // first check that loading it does not panic.
    if let Ok(text) = std::str::from_utf8(&bytes)
        && let Ok(s) = Scenario::from_toml("scenario", "scenario.toml", text, &sets)
        && s.steps > MAX_CASE_STEPS
    {
        sets.push(format!(
            "sim.duration={:?}",
            s.config.dt_s * MAX_CASE_STEPS as f64
        ));
    }
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"));
    cmd.args([
        "simulate",
        "--scenario",
        "scenario.toml",
        "--out",
        "run.csv",
    ])
    .args(["--metrics", "m.json"])
    .current_dir(dir.path())
    .stdin(Stdio::null())
    .stdout(Stdio::null())
    .stderr(Stdio::piped());
    for s in &sets {
        cmd.arg("--set").arg(s);
    }
    let mut child = cmd
        .spawn()
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let started = Instant::now();
    while child.try_wait().ok().flatten().is_none() {
        if started.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            return Err(TestCaseError::fail("still running after 60 s"));
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let output = child
        .wait_with_output()
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .map_err(|e| TestCaseError::fail(e.to_string()))?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<Result<_, _>>()
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    names.sort();
    prop_assert!(
        !stderr.contains("panicked") && !stderr.contains("RUST_BACKTRACE"),
        "panic: {stderr}"
    );
    prop_assert!(
        !names.iter().any(|n| n.ends_with(".partial")),
        "temporary file left: {names:?}"
    );
    let last = stderr.lines().last().unwrap_or_default();
    match output.status.code() {
        Some(0) => {
            count(0);
            prop_assert_eq!(&names, &["m.json", "run.csv", "scenario.toml"]);
        }
        Some(2) => {
            count(1);
            prop_assert!(
                last.starts_with("error: ") && last.len() > 30,
                "an informative message: {stderr}"
            );
            prop_assert!(
                stderr.lines().filter(|l| l.starts_with("error")).count() == 1,
                "one message: {stderr}"
            );
            prop_assert_eq!(&names, &["scenario.toml"], "nothing written: {}", stderr);
        }
        Some(3) => {
            count(2);
            prop_assert!(last.contains("diverged"), "{stderr}");
            prop_assert_eq!(&names, &["m.json", "run.csv", "scenario.toml"]);
        }
        other => prop_assert!(false, "exit {other:?} (only 0, 2, 3 allowed): {stderr}"),
    }
    Ok(())
}

fn fuzz(seed: u64, cases: u32) {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 200,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &key));
    if let Err(e) = runner.run(&case(), |c| check(&c)) {
        panic!("fuzz seed {seed} (replay: MECANUM_FUZZ_SEED={seed}): {e}");
    }
}

#[test]
fn scenario_files_and_overrides_never_panic_or_leave_files() {
    let cases = std::env::var("MECANUM_FUZZ_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(2000u32);
    match std::env::var("MECANUM_FUZZ_SEED").ok().as_deref() {
        Some("clock") => {
            let seed = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(1, |d| d.as_secs());
            println!("time-seeded fuzz run: MECANUM_FUZZ_SEED={seed}");
            fuzz(seed, cases);
            return;
        }
        Some(text) => {
            let seed = text
                .parse()
                .unwrap_or_else(|_| panic!("MECANUM_FUZZ_SEED={text}: a whole number or `clock`"));
            fuzz(seed, cases);
            return;
        }
        None => {}
    }
    // Two halves on two threads: the machines have two cores and each case is mostly a process start.
    let halves: Vec<_> = [20_261_213u64, 20_261_214]
        .into_iter()
        .map(|seed| std::thread::spawn(move || fuzz(seed, cases / 2)))
        .collect();
    for half in halves {
        if let Err(panic) = half.join() {
            std::panic::resume_unwind(panic);
        }
    }
    let [ok, refused, diverged] = OUTCOMES
        .each_ref()
        .map(|c| c.load(std::sync::atomic::Ordering::Relaxed));
    println!("outcomes: {ok} ran, {refused} refused (exit 2), {diverged} diverged (exit 3)");
}
