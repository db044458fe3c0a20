//! Running a sweep into a directory and merging shards: points computed in parallel (rayon) and appended to
//! `NAME.inprogress` as they finish (so `--resume` can skip them), then the whole table written in grid order
//! with its manifest and heat map, all or nothing. A shard holds the directory shared with the other shards
//! and locks only its own files; a whole sweep and a merge hold it alone.

use super::heatmap::{self, HeatmapInput};
use super::partial::{Partial, PartialError};
use crate::figures::FigureError;
use mecanum_core::exit::{Classify, ExitClass};
use mecanum_core::input::{self, InputError, Line};
use mecanum_core::sweep::DEFAULT_METRIC;
use mecanum_core::sweep::manifest::{MANIFEST_SCHEMA_VERSION, ShardInfo, SweepManifest};
use mecanum_core::sweep::plan::Plan;
use mecanum_core::sweep::rows::{SweepRow, SweepTable};
use mecanum_core::sweep::table;
use mecanum_core::sweep::verify::RowCheck;
use mecanum_core::sweep::{SweepError, columns, fnv1a64, row};
use mecanum_io::interrupt::{self, Interrupted};
use mecanum_io::output::OutputError;
use mecanum_io::output::atomic::{self, AtomicFile};
use mecanum_io::output::dir::{Contents, OutputDir};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Bad input, before any simulation.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A file could not be read or written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The partial file of an earlier run cannot be continued.
    #[error(transparent)]
    Partial(#[from] PartialError),
    /// A signal arrived before the points were computed; those done are kept for `--resume`.
    #[error(
        "{signal}; the {done} of {total} points done are kept in `{}`: run the same command with --resume to \
         continue", partial.display()
    )]
    Paused {
        /// The signal.
        signal: Interrupted,
        /// Points done (this run and earlier ones).
        done: u64,
        /// Points of this sweep or shard.
        total: u64,
        /// The partial file.
        partial: PathBuf,
    },
    /// A file operation failed (a full disk) after points were computed; those done are kept for `--resume`.
    #[error(
        "{source}; the points done are kept in `{}`: make room (or fix the file system) and run the same command \
         with --resume to continue", partial.display()
    )]
    Stopped {
        /// What failed.
        #[source]
        source: OutputError,
        /// The partial file.
        partial: PathBuf,
    },
    /// A signal arrived (while merging, or before the partial file existed).
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
    /// The heat map could not be drawn.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// `sweep-merge` found a shard it cannot trust.
    #[error(transparent)]
    Merge(#[from] Refusal),
}

impl Classify for RunError {
    fn exit_class(&self) -> ExitClass {
        match self {
            Self::Sweep(_) | Self::Merge(_) => ExitClass::Invalid,
            Self::Output(o) => o.exit_class(),
            Self::Partial(p) => p.exit_class(),
            Self::Paused { signal, .. } | Self::Interrupted(signal) => signal.exit_class(),
            Self::Figure(f) => f.exit_class(),
            Self::Stopped { .. } => ExitClass::Failure,
        }
    }
}

/// A shard or manifest that `sweep-merge` refuses: the file, the line when one is to blame, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{}`{}: {why}", file.display(), line.map(|l| format!(" line {l}")).unwrap_or_default())]
pub struct Refusal {
    /// The file.
    pub file: PathBuf,
    /// The line, from 1.
    pub line: Option<usize>,
    /// What is wrong, and what to do.
    pub why: String,
}

impl Refusal {
    fn file(file: &Path, why: impl Into<String>) -> Self {
        Self {
            file: file.to_path_buf(),
            line: None,
            why: why.into(),
        }
    }

    fn line(file: &Path, line: usize, why: impl Into<String>) -> Self {
        Self {
            file: file.to_path_buf(),
            line: Some(line),
            why: why.into(),
        }
    }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// The points.
    pub plan: Plan,
    /// The metrics of the heat map, first first (default: the y settling time).
    pub metrics: Vec<String>,
    /// The output directory.
    pub out: PathBuf,
    /// Worker threads (0: one per core).
    pub jobs: usize,
    /// `--shard I/N`: only the points with index ≡ I (mod N).
    pub shard: Option<(u64, u64)>,
    /// Continue a partial sweep.
    pub resume: bool,
    /// Write invalid points as rows instead of refusing.
    pub skip_invalid: bool,
}

/// What a finished sweep did.
#[derive(Debug, Clone)]
pub struct SweepSummary {
    /// Points computed now.
    pub computed: u64,
    /// Points taken from the partial file.
    pub resumed: u64,
    /// Lines of the partial file not trusted (their points were computed again unless another line had them).
    pub distrusted: u64,
    /// Wall time, s.
    pub wall_s: f64,
    /// The table written.
    pub table: PathBuf,
    /// Its rows (this shard's, for a shard).
    pub rows: SweepTable,
}

fn usage(text: String) -> RunError {
    RunError::Sweep(SweepError::Usage(text))
}

/// The cores this process may use.
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// Most `--jobs`: more threads than cores only slow a sweep, and thousands take minutes to start.
pub fn max_jobs() -> usize {
    4 * cores()
}

/// The file names a run writes: table, manifest, and (whole sweeps) the heat map.
fn output_names(shard: Option<(u64, u64)>) -> Vec<String> {
    match shard {
        Some((i, n)) => vec![
            format!("sweep.shard-{i}-of-{n}.csv"),
            format!("manifest.shard-{i}-of-{n}.json"),
        ],
        None => ["sweep.csv", "manifest.json", "heatmap.png", "heatmap.svg"]
            .map(String::from)
            .to_vec(),
    }
}

/// Checks, before any work, that every output of this run can be written where it goes.
fn check_outputs(dir: &OutputDir, names: &[String]) -> Result<(), OutputError> {
    for name in names {
        let path = dir.join(name);
        match atomic::check_target("--out", &path) {
            Err(OutputError::Unusable { reason, .. }) => {
                let what = reason.split(';').next().unwrap_or(&reason);
                return Err(OutputError::unusable(
                    "--out",
                    dir.path(),
                    format!(
                        "`{}`, where the sweep writes its results, {what}; remove it or give another --out",
                        path.display()
                    ),
                ));
            }
            other => {
                other?;
            }
        }
    }
    Ok(())
}

/// Runs the sweep.
///
/// # Errors
/// Bad input (before any simulation: metrics that do not exist, invalid points without `--skip-invalid`, a
/// partial sweep of another spec or without `--resume`, outputs that cannot be written), file errors, a
/// signal.
pub fn run_sweep(
    options: &SweepOptions,
    progress: impl Fn(u64, u64) + Sync,
) -> Result<SweepSummary, RunError> {
    let started = std::time::Instant::now();
    let plan = &options.plan;
    if options.jobs > max_jobs() {
        return Err(usage(format!(
            "--jobs {}: must be between 1 and {} (4 × the {} cores this process may use; more threads than \
             cores only slow a sweep)",
            options.jobs,
            max_jobs(),
            cores()
        )));
    }
    let (shard_i, shard_n) = options.shard.unwrap_or((0, 1));
    if shard_n > plan.points {
        return Err(usage(format!(
            "--shard {shard_i}/{shard_n}: N must be at most the number of points ({}), so that no shard is empty",
            plan.points
        )));
    }
    let columns = columns(plan)?;
    let metrics = if options.metrics.is_empty() {
        vec![DEFAULT_METRIC.to_string()]
    } else {
        options.metrics.clone()
    };
    for m in &metrics {
        if !columns.metrics.contains(m) {
            let nearest = columns
                .metrics
                .iter()
                .min_by_key(|h| strsim::levenshtein(h, m))
                .cloned()
                .unwrap_or_default();
            return Err(usage(format!(
                "--metric {m}: no such metric; did you mean `{nearest}`? (the columns of `simulate --metrics`, \
                 dotted, arrays by [i]: settle_time_s.y_5cm, wheels[1].saturated_s, lyapunov.max_step_increase, …)"
            )));
        }
    }
    let indices: Vec<u64> = (shard_i..plan.points).step_by(shard_n as usize).collect();
    if !options.skip_invalid {
        // Every point is checked before any simulation starts.
        indices
            .par_iter()
            .try_for_each(|&i| match plan.scenario(i) {
                Ok(_) => Ok(()),
                Err(source) => Err(SweepError::Invalid {
                    index: i,
                    values: plan.describe(i),
                    source: Box::new(source),
                }),
            })?;
    }
    let dir = match options.shard {
        Some(_) => OutputDir::claim_shared("--out", &options.out)?,
        None => OutputDir::claim("--out", &options.out, Contents::Any)?,
    };
    let names = output_names(options.shard);
    check_outputs(&dir, &names)?;
    let partial_path = dir.join(&format!("{}.inprogress", names[0]));
    let hash = plan.spec_hash();
    let rows_check = RowCheck::new(plan, &columns, (shard_i, shard_n));
    let partial = Partial::open(
        &partial_path,
        &hash,
        &columns.header(),
        &rows_check,
        options.resume,
    )?;
    if options.shard.is_some() {
        // Only this run may write this shard's files now: any temporary of them is a killed run's.
        let own: Vec<&str> = names.iter().map(String::as_str).collect();
        atomic::remove_temporaries_of(dir.path(), &own)?;
    }
    report_distrusted(&partial);
    let todo: Vec<u64> = indices
        .iter()
        .copied()
        .filter(|i| !partial.done.contains_key(i))
        .collect();
    let finished = std::sync::atomic::AtomicU64::new(0);
    let total = todo.len() as u64;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| usage(format!("--jobs {}: {e}", options.jobs)))?;
    let computed = pool.install(|| {
        todo.par_iter()
            .map(|&i| -> Result<SweepRow, RunError> {
                interrupt::check()?;
                let row = row(plan, &columns, i, options.skip_invalid)?;
                partial.append(&row)?;
                let n = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n, total);
                Ok(row)
            })
            .collect::<Result<Vec<_>, RunError>>()
    });
    let paused = |signal| RunError::Paused {
        signal,
        done: partial.done.len() as u64 + finished.load(std::sync::atomic::Ordering::Relaxed),
        total: indices.len() as u64,
        partial: partial_path.clone(),
    };
    let stopped = |source: OutputError| RunError::Stopped {
        source,
        partial: partial_path.clone(),
    };
    let computed = match computed {
        Err(RunError::Interrupted(signal)) => return Err(paused(signal)),
        Err(RunError::Output(e)) if !e.is_usage() => return Err(stopped(e)),
        other => other?,
    };
    interrupt::check().map_err(paused)?;
    let resumed = partial.done.len() as u64;
    let distrusted = partial.distrusted.len() as u64;
    let mut rows: BTreeMap<u64, SweepRow> = partial.done.clone();
    for row in computed {
        rows.insert(row.point, row);
    }
    let table = SweepTable {
        columns,
        rows: rows.into_values().collect(),
    };
    let table_bytes = table.to_csv();
    let manifest = SweepManifest {
        schema_version: MANIFEST_SCHEMA_VERSION,
        spec: plan.spec(),
        spec_hash: hash,
        keys: plan.varies.iter().map(|v| v.key.clone()).collect(),
        metrics,
        random: plan.random.is_some(),
        name: plan.slug().to_string(),
        shard: options.shard.map(|(index, count)| ShardInfo {
            index,
            count,
            rows: table.rows.len() as u64,
            table_check: format!("{:016x}", fnv1a64(&table_bytes)),
        }),
    };
    let mut files = vec![bytes_file(&dir.join(&names[0]), &table_bytes).map_err(stopped)?];
    files.push(bytes_file(&dir.join(&names[1]), &manifest.to_bytes()).map_err(stopped)?);
    if options.shard.is_none() {
        files.extend(heatmap_files(&dir, &table, &manifest)?);
    }
    atomic::commit_all(files).map_err(stopped)?;
    partial.remove()?;
    Ok(SweepSummary {
        computed: total,
        resumed,
        distrusted,
        wall_s: started.elapsed().as_secs_f64(),
        table: dir.join(&names[0]),
        rows: table,
    })
}

/// Says which lines of the partial file were not trusted, and why (the first few of them).
fn report_distrusted(partial: &Partial) {
    const SHOWN: usize = 5;
    for (line, why) in partial.distrusted.iter().take(SHOWN) {
        log::warn!("`{}` line {line} not kept: {why}", partial.path().display());
    }
    if partial.distrusted.len() > SHOWN {
        log::warn!(
            "… and {} more lines of `{}` not kept",
            partial.distrusted.len() - SHOWN,
            partial.path().display()
        );
    }
    if !partial.distrusted.is_empty() {
        log::warn!(
            "the points of lines not kept are computed again unless another line holds them"
        );
    }
}

fn bytes_file(path: &Path, bytes: &[u8]) -> Result<AtomicFile, OutputError> {
    let mut file = AtomicFile::create("--out", path)?;
    file.write_all(bytes)?;
    Ok(file)
}

fn heatmap_files(
    dir: &OutputDir,
    table: &SweepTable,
    manifest: &SweepManifest,
) -> Result<Vec<AtomicFile>, RunError> {
    let metric = manifest
        .metrics
        .first()
        .map_or(DEFAULT_METRIC, String::as_str);
    let (png, svg) = heatmap::draw(&HeatmapInput {
        table,
        keys: &manifest.keys,
        metric,
        random: manifest.random,
        scenario: &manifest.name,
    })?;
    Ok(vec![
        bytes_file(&dir.join("heatmap.png"), &png)?,
        bytes_file(&dir.join("heatmap.svg"), svg.as_bytes())?,
    ])
}

/// `manifest.shard-I-of-N.json` → (I, N).
fn shard_of_name(name: &str) -> Option<(u64, u64)> {
    let rest = name
        .strip_prefix("manifest.shard-")?
        .strip_suffix(".json")?;
    let (i, n) = rest.split_once("-of-")?;
    let parse = |t: &str| t.parse::<u64>().ok().filter(|v| v.to_string() == t);
    Some((parse(i)?, parse(n)?))
}

/// Reads and checks one shard manifest: JSON of this tool, its name's shard, a spec that matches its hash.
fn read_manifest(path: &Path, i: u64, n: u64) -> Result<SweepManifest, RunError> {
    let text = input::read_text(path, input::MANIFEST_LIMIT_BYTES, "sweep manifest")
        .map_err(|e| OutputError::read(path, e))?;
    let manifest: SweepManifest = serde_json::from_str(&text)
        .map_err(|e| Refusal::file(path, format!("not a sweep manifest of this tool ({e})")))?;
    if manifest.schema_version > MANIFEST_SCHEMA_VERSION {
        return Err(Refusal::file(
            path,
            format!(
                "has schema_version {}, newer than the {MANIFEST_SCHEMA_VERSION} this build reads: it was \
                 written by a newer mecanum-mrac",
                manifest.schema_version
            ),
        )
        .into());
    }
    match &manifest.shard {
        Some(s) if s.index == i && s.count == n => {}
        Some(s) => {
            return Err(Refusal::file(
                path,
                format!(
                    "says it is shard {} of {}, but its name says {i} of {n} (renamed?)",
                    s.index, s.count
                ),
            )
            .into());
        }
        None => {
            return Err(Refusal::file(path, "is a whole sweep's manifest, not a shard's").into());
        }
    }
    let computed = manifest.spec.hash();
    if computed != manifest.spec_hash {
        return Err(Refusal::file(
            path,
            format!(
                "its spec hashes to {computed}, not the {} it records (edited by hand?); run the shard again",
                manifest.spec_hash
            ),
        )
        .into());
    }
    Ok(manifest)
}

/// Merges the shards in `dir` into `sweep.csv`, `manifest.json` and the heat map, byte-identical to a
/// single-machine sweep. Returns the number of shards and of points. Every shard's manifest must be of one
/// sweep and match its spec; every row must pass [`RowCheck`] for its shard, each point once, none missing;
/// every table must be the bytes its manifest's check records. Anything else is refused naming the file and
/// the line.
///
/// # Errors
/// [`Refusal`] for the first thing that cannot be trusted; a missing directory or shard; file errors.
pub fn merge(dir_path: &Path) -> Result<(u64, usize), RunError> {
    let dir = OutputDir::claim_existing("DIR", dir_path)?;
    let entries = std::fs::read_dir(dir_path).map_err(|e| OutputError::io(dir_path, e))?;
    let mut found: BTreeMap<(u64, u64), PathBuf> = BTreeMap::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(key) = shard_of_name(&name) {
            found.insert((key.1, key.0), entry.path());
        }
    }
    let counts: std::collections::BTreeSet<u64> = found.keys().map(|(n, _)| *n).collect();
    let Some(&count) = counts.iter().next() else {
        return Err(usage(format!(
            "{}: no shard manifests (manifest.shard-I-of-N.json); run `sweep --shard I/N --out {}` first",
            dir_path.display(),
            dir_path.display()
        )));
    };
    if counts.len() > 1 {
        let listed: Vec<String> = counts.iter().map(u64::to_string).collect();
        return Err(usage(format!(
            "{} holds shards of sweeps split {} ways: merge one sweep's shards per directory (remove the others)",
            dir_path.display(),
            listed.join(" and ")
        )));
    }
    let mut manifests = Vec::new();
    for ((n, i), path) in &found {
        interrupt::check()?;
        manifests.push((*i, path.clone(), read_manifest(path, *i, *n)?));
    }
    let (_, first_path, first) = manifests[0].clone();
    for (_, path, m) in &manifests[1..] {
        if m.spec_hash != first.spec_hash {
            return Err(Refusal::file(
                path,
                format!(
                    "belongs to a different sweep than `{}` (spec hash {} vs {})",
                    first_path.display(),
                    m.spec_hash,
                    first.spec_hash
                ),
            )
            .into());
        }
    }
    let present: Vec<u64> = manifests.iter().map(|(i, _, _)| *i).collect();
    let missing: Vec<String> = (0..count)
        .filter(|i| !present.contains(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(usage(format!(
            "shards missing: {} of {count} (each of 0..{} must be present once)",
            missing.join(", "),
            count - 1
        )));
    }
    let plan = Plan::from_manifest(&first)
        .map_err(|e| Refusal::file(&first_path, format!("its spec does not make a sweep: {e}")))?;
    if count > plan.points {
        return Err(Refusal::file(
            &first_path,
            format!("{count} shards for {} points", plan.points),
        )
        .into());
    }
    let columns = columns(&plan)?;
    let header_line = table::line(&columns.header());
    let mut rows: BTreeMap<u64, (SweepRow, PathBuf, usize)> = BTreeMap::new();
    for (i, _, manifest) in &manifests {
        interrupt::check()?;
        let path = dir.join(&format!("sweep.shard-{i}-of-{count}.csv"));
        let check = RowCheck::new(&plan, &columns, (*i, count));
        let mut bytes_check = Fnv::default();
        let mut lines = 0_u64;
        input::for_each_line(&path, |line: Line| -> Result<(), Stop> {
            let number = line.number;
            let Some(text) = line.text else {
                return Err(Refusal::line(&path, number, "is not UTF-8 text").into());
            };
            if !line.terminated {
                return Err(Refusal::line(
                    &path,
                    number,
                    "is cut before its end (the shard's run was stopped while writing, or its disk was full); \
                     run the shard again",
                )
                .into());
            }
            bytes_check.add(text.as_bytes());
            bytes_check.add(b"\n");
            if number == 1 {
                if text != header_line {
                    return Err(Refusal::line(
                        &path,
                        number,
                        "the columns are not this sweep's (another sweep's table, or another version's)",
                    )
                    .into());
                }
                return Ok(());
            }
            let row = check
                .row(&table::split(&text))
                .map_err(|e| Refusal::line(&path, number, e.to_string()))?;
            let index = row.point;
            if let Some((_, other, at)) = rows.get(&index) {
                return Err(Refusal::line(
                    &path,
                    number,
                    format!("point {index} again (first in `{}` line {at})", other.display()),
                )
                .into());
            }
            rows.insert(index, (row, path.clone(), number));
            lines += 1;
            Ok(())
        })
        .map_err(|e| match e {
            Stop::Input(e) => RunError::from(OutputError::read(&path, e)),
            Stop::Run(e) => e,
        })?;
        let Some(info) = &manifest.shard else {
            continue;
        };
        let table_check = format!("{:016x}", bytes_check.0);
        if lines != info.rows || table_check != info.table_check {
            return Err(Refusal::file(
                &path,
                format!(
                    "is not the table shard {i} wrote ({lines} rows with check {table_check}; its manifest records \
                     {} rows with check {}): it was edited, cut or replaced; run `sweep --shard {i}/{count}` \
                     again",
                    info.rows, info.table_check
                ),
            )
            .into());
        }
    }
    let missing: Vec<u64> = (0..plan.points)
        .filter(|p| !rows.contains_key(p))
        .take(10)
        .collect();
    if let Some(&p) = missing.first() {
        let listed: Vec<String> = missing.iter().map(u64::to_string).collect();
        return Err(Refusal::file(
            &dir.join(&format!("sweep.shard-{}-of-{count}.csv", p % count)),
            format!("lacks point {} (points missing: {}…)", p, listed.join(", ")),
        )
        .into());
    }
    let table = SweepTable {
        columns,
        rows: rows.into_values().map(|(row, _, _)| row).collect(),
    };
    let mut manifest = first.clone();
    manifest.shard = None;
    let names = output_names(None);
    check_outputs(&dir, &names)?;
    let mut files = vec![bytes_file(&dir.join(&names[0]), &table.to_csv())?];
    files.push(bytes_file(&dir.join(&names[1]), &manifest.to_bytes())?);
    files.extend(heatmap_files(&dir, &table, &manifest)?);
    interrupt::check()?;
    atomic::commit_all(files)?;
    Ok((count, table.rows.len()))
}

/// Why reading a shard's table stopped: the file itself, or what a line holds.
enum Stop {
    Input(InputError),
    Run(RunError),
}

impl From<InputError> for Stop {
    fn from(e: InputError) -> Self {
        Self::Input(e)
    }
}

impl From<Refusal> for Stop {
    fn from(e: Refusal) -> Self {
        Self::Run(e.into())
    }
}

/// FNV-1a fed in pieces.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn add(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}
