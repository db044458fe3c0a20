//! Running a sweep into a directory and merging shards: points computed in parallel (rayon) and appended to
//! `NAME.inprogress` as they finish (so `--resume` can skip them), then the whole table written in grid order
//! with its manifest and heat map, all or nothing.

use super::DEFAULT_METRIC;
use super::heatmap::{self, HeatmapInput};
use super::plan::Plan;
use super::table::{self, Table};
use super::{SweepError, header, row};
use crate::figures::FigureError;
use crate::interrupt::{self, Interrupted};
use crate::output::OutputError;
use crate::output::atomic::{self, AtomicFile};
use crate::output::dir::{Contents, OutputDir};
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Bad input, before any simulation.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A file could not be read or written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A signal arrived; the points done so far are kept for `--resume`.
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
    /// The heat map could not be drawn.
    #[error(transparent)]
    Figure(#[from] FigureError),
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
    /// Wall time, s.
    pub wall_s: f64,
    /// The table written.
    pub table: PathBuf,
}

fn usage(text: String) -> RunError {
    RunError::Sweep(SweepError::Usage(text))
}

/// Runs the sweep.
///
/// # Errors
/// Bad input (before any simulation: metrics that do not exist, invalid points without `--skip-invalid`, a
/// partial sweep of another spec or without `--resume`), file errors, a signal.
pub fn run_sweep(
    options: &SweepOptions,
    progress: impl Fn(u64, u64) + Sync,
) -> Result<SweepSummary, RunError> {
    let started = std::time::Instant::now();
    let plan = &options.plan;
    let header = header(plan)?;
    let lead = 3 + plan.varies.len();
    let metrics = if options.metrics.is_empty() {
        vec![DEFAULT_METRIC.to_string()]
    } else {
        options.metrics.clone()
    };
    for m in &metrics {
        if !header[lead..].contains(m) {
            let nearest = header[lead..]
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
    let (shard_i, shard_n) = options.shard.unwrap_or((0, 1));
    let indices: Vec<u64> = (0..plan.points)
        .filter(|i| i % shard_n == shard_i)
        .collect();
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
    let dir = OutputDir::claim("--out", &options.out, Contents::Any)?;
    let (csv_name, manifest_name) = match options.shard {
        Some((i, n)) => (
            format!("sweep.shard-{i}-of-{n}.csv"),
            format!("manifest.shard-{i}-of-{n}.json"),
        ),
        None => ("sweep.csv".to_string(), "manifest.json".to_string()),
    };
    let partial_path = dir.join(&format!("{csv_name}.inprogress"));
    let hash = plan.spec_hash();
    let spec_line = format!("# sweep spec {hash}");
    let mut done: Vec<Vec<String>> = Vec::new();
    match std::fs::read_to_string(&partial_path) {
        Ok(text) => {
            if !options.resume {
                return Err(usage(format!(
                    "{} holds a partial sweep: add --resume to continue it, or remove it",
                    partial_path.display()
                )));
            }
            let mut lines = text.lines();
            if lines.next() != Some(spec_line.as_str()) {
                return Err(usage(format!(
                    "{} belongs to a different sweep (another scenario, keys, specs or version): remove it \
                     or run that sweep",
                    partial_path.display()
                )));
            }
            let _header = lines.next();
            // A last line cut short by a kill has fewer cells: it is computed again.
            done = lines
                .map(table::split)
                .filter(|cells| cells.len() == header.len())
                .collect();
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(OutputError::io(&partial_path, e).into()),
    }
    let done_set: std::collections::HashSet<u64> =
        done.iter().filter_map(|c| c[0].parse().ok()).collect();
    let todo: Vec<u64> = indices
        .iter()
        .copied()
        .filter(|i| !done_set.contains(i))
        .collect();
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&partial_path)
        .map_err(|e| OutputError::io(&partial_path, e))?;
    if done.is_empty() {
        file.set_len(0)
            .map_err(|e| OutputError::io(&partial_path, e))?;
        writeln!(file, "{spec_line}\n{}", table::line(&header))
            .map_err(|e| OutputError::io(&partial_path, e))?;
    }
    let file = Mutex::new(file);
    let finished = std::sync::atomic::AtomicU64::new(0);
    let total = todo.len() as u64;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| usage(format!("--jobs {}: {e}", options.jobs)))?;
    let computed: Vec<Vec<String>> = pool.install(|| {
        todo.par_iter()
            .map(|&i| -> Result<Vec<String>, RunError> {
                interrupt::check()?;
                let cells = row(plan, &header, i, options.skip_invalid)?;
                let mut f = file
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                writeln!(f, "{}", table::line(&cells))
                    .map_err(|e| OutputError::io(&partial_path, e))?;
                drop(f);
                let n = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n, total);
                Ok(cells)
            })
            .collect::<Result<Vec<_>, RunError>>()
    })?;
    interrupt::check()?;
    let resumed = done.len() as u64;
    let mut rows = done;
    rows.extend(computed);
    rows.sort_by_key(|c| c[0].parse::<u64>().unwrap_or(u64::MAX));
    rows.dedup_by(|a, b| a[0] == b[0]);
    let table = Table { header, rows };
    let manifest = serde_json::json!({
        "spec": plan.spec_json(),
        "spec_hash": hash,
        "keys": plan.varies.iter().map(|v| v.key.clone()).collect::<Vec<_>>(),
        "metrics": metrics,
        "random": plan.random.is_some(),
        "name": plan.slug(),
        "shard": options.shard.map(|(i, n)| serde_json::json!({"index": i, "count": n})),
    });
    let mut files = vec![table_file(&dir.join(&csv_name), &table)?];
    files.push(json_file(&dir.join(&manifest_name), &manifest)?);
    if options.shard.is_none() {
        files.extend(heatmap_files(&dir, &table, &manifest)?);
    }
    atomic::commit_all(files)?;
    std::fs::remove_file(&partial_path).map_err(|e| OutputError::io(&partial_path, e))?;
    Ok(SweepSummary {
        computed: total,
        resumed,
        wall_s: started.elapsed().as_secs_f64(),
        table: dir.join(&csv_name),
    })
}

fn table_file(path: &Path, table: &Table) -> Result<AtomicFile, OutputError> {
    let mut text = table::line(&table.header);
    text.push('\n');
    for r in &table.rows {
        text.push_str(&table::line(r));
        text.push('\n');
    }
    let mut file = AtomicFile::create("--out", path)?;
    file.write_all(text.as_bytes())?;
    Ok(file)
}

fn json_file(path: &Path, value: &serde_json::Value) -> Result<AtomicFile, OutputError> {
    let mut bytes = serde_json::to_vec_pretty(value).unwrap_or_default();
    bytes.push(b'\n');
    let mut file = AtomicFile::create("--out", path)?;
    file.write_all(&bytes)?;
    Ok(file)
}

fn heatmap_files(
    dir: &OutputDir,
    table: &Table,
    manifest: &serde_json::Value,
) -> Result<Vec<AtomicFile>, RunError> {
    let strings = |key: &str| -> Vec<String> {
        manifest[key]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|v| v.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default()
    };
    let keys = strings("keys");
    let metrics = strings("metrics");
    let metric = metrics.first().map_or(DEFAULT_METRIC, String::as_str);
    let (png, svg) = heatmap::draw(&HeatmapInput {
        table,
        keys: &keys,
        metric,
        random: manifest["random"].as_bool().unwrap_or(false),
        scenario: manifest["name"].as_str().unwrap_or_default(),
    })?;
    let mut png_file = AtomicFile::create("--out", &dir.join("heatmap.png"))?;
    png_file.write_all(&png)?;
    let mut svg_file = AtomicFile::create("--out", &dir.join("heatmap.svg"))?;
    svg_file.write_all(svg.as_bytes())?;
    Ok(vec![png_file, svg_file])
}

/// Merges the shards in `dir` into `sweep.csv`, `manifest.json` and the heat map, byte-identical to a
/// single-machine sweep. Returns the number of shards and of points.
///
/// # Errors
/// No shards, shards of different sweeps (spec hash) or counts, a shard missing or its table absent or
/// incomplete, file errors.
pub fn merge(dir_path: &Path) -> Result<(u64, usize), RunError> {
    let dir = OutputDir::claim("DIR", dir_path, Contents::Any)?;
    let entries = std::fs::read_dir(dir_path).map_err(|e| OutputError::io(dir_path, e))?;
    let mut manifests: Vec<(u64, u64, serde_json::Value)> = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = name
            .strip_prefix("manifest.shard-")
            .and_then(|r| r.strip_suffix(".json"))
        else {
            continue;
        };
        let Some((i, n)) = rest.split_once("-of-") else {
            continue;
        };
        let (Ok(i), Ok(n)) = (i.parse::<u64>(), n.parse::<u64>()) else {
            continue;
        };
        let path = entry.path();
        let text = std::fs::read_to_string(&path).map_err(|e| OutputError::io(&path, e))?;
        let value: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| usage(format!("{}: not a sweep manifest ({e})", path.display())))?;
        manifests.push((i, n, value));
    }
    manifests.sort_by_key(|(i, n, _)| (*n, *i));
    let Some((_, count, first)) = manifests.first().cloned() else {
        return Err(usage(format!(
            "{}: no shard manifests (manifest.shard-I-of-N.json); run `sweep --shard I/N --out {}` first",
            dir_path.display(),
            dir_path.display()
        )));
    };
    let hash = first["spec_hash"].as_str().unwrap_or_default().to_string();
    for (i, n, m) in &manifests {
        if *n != count || m["spec_hash"].as_str() != Some(hash.as_str()) {
            return Err(usage(format!(
                "shard {i} of {n} belongs to a different sweep than shard 0 of {count} (spec hash {} vs {hash})",
                m["spec_hash"].as_str().unwrap_or("none")
            )));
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
    let mut header: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for i in 0..count {
        let path = dir.join(&format!("sweep.shard-{i}-of-{count}.csv"));
        let text = std::fs::read_to_string(&path).map_err(|e| OutputError::io(&path, e))?;
        let t = Table::parse(&text);
        match &header {
            None => header = Some(t.header.clone()),
            Some(h) if *h != t.header => {
                return Err(usage(format!(
                    "{}: columns differ from shard 0's",
                    path.display()
                )));
            }
            Some(_) => {}
        }
        rows.extend(t.rows);
    }
    rows.sort_by_key(|c: &Vec<String>| c[0].parse::<u64>().unwrap_or(u64::MAX));
    let points = first["spec"]["points"].as_u64().unwrap_or(0);
    if rows.len() as u64 != points {
        return Err(usage(format!(
            "the shards hold {} rows, the sweep has {points} points",
            rows.len()
        )));
    }
    let table = Table {
        header: header.unwrap_or_default(),
        rows,
    };
    let mut manifest = first.clone();
    if let Some(o) = manifest.as_object_mut() {
        o.insert("shard".into(), serde_json::Value::Null);
    }
    let mut files = vec![table_file(&dir.join("sweep.csv"), &table)?];
    files.push(json_file(&dir.join("manifest.json"), &manifest)?);
    files.extend(heatmap_files(&dir, &table, &manifest)?);
    atomic::commit_all(files)?;
    Ok((count, table.rows.len()))
}
