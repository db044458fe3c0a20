//! A sweep opened in the viewer: its `sweep.csv` and the `manifest.json` beside it, read and checked; a
//! point's values as settings, and in words.

use mecanum_core::sweep::manifest::SweepManifest;
use mecanum_core::sweep::rows::SweepTable;
use mecanum_core::sweep::spec::Vary;
use mecanum_scene::labels::{metric_label, value_text};
use std::path::Path;

/// Most bytes of a sweep table the viewer opens (10⁶ points of about 1 KiB each).
const TABLE_LIMIT_BYTES: u64 = 1 << 30;

/// Why a sweep could not be opened: the message, naming the file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct SweepOpenError(pub String);

/// A sweep loaded into the viewer.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedSweep {
    /// Its rows, typed (the varied keys are `table.columns.keys`).
    pub table: SweepTable,
    /// The metric coloured.
    pub metric: String,
}

impl LoadedSweep {
    /// Reads `path` (a `sweep.csv`, or the directory holding it) and its manifest.
    ///
    /// # Errors
    /// A message naming the file: unreadable, not a sweep table, or without a manifest; or asking for a path
    /// when `path` is empty.
    pub fn load(path: &Path) -> Result<Self, SweepOpenError> {
        if path.as_os_str().is_empty() {
            return Err(SweepOpenError(
                "sweep: type the directory `mecanum-mrac sweep --out` wrote, or its sweep.csv, first"
                    .to_string(),
            ));
        }
        let csv = if path.is_dir() {
            path.join("sweep.csv")
        } else {
            path.to_path_buf()
        };
        let text = mecanum_core::input::read_text(&csv, TABLE_LIMIT_BYTES, "sweep table")
            .map_err(|e| SweepOpenError(format!("open sweep {}: {e}", csv.display())))?;
        let table = SweepTable::parse(&text)
            .map_err(|e| SweepOpenError(format!("open sweep {}: {e}", csv.display())))?;
        let manifest_path = csv.with_file_name("manifest.json");
        let manifest: SweepManifest = mecanum_core::input::read_text(
            &manifest_path,
            mecanum_core::input::MANIFEST_LIMIT_BYTES,
            "sweep manifest",
        )
        .map_err(|e| e.to_string())
        .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
        .map_err(|e| {
            SweepOpenError(format!(
                "open sweep: {} is missing or not a sweep manifest ({e}; it names the keys and the metric)",
                manifest_path.display()
            ))
        })?;
        let metric = manifest
            .metrics
            .into_iter()
            .next()
            .unwrap_or_else(|| mecanum_core::sweep::DEFAULT_METRIC.to_string());
        if manifest.keys.is_empty() || manifest.keys != table.columns.keys {
            return Err(SweepOpenError(format!(
                "open sweep {}: the manifest's keys ({}) are not the table's ({})",
                csv.display(),
                manifest.keys.join(", "),
                table.columns.keys.join(", ")
            )));
        }
        Ok(Self { table, metric })
    }

    /// The varied keys, in order.
    pub fn keys(&self) -> &[String] {
        &self.table.columns.keys
    }

    /// The `--vary`-like keys and the TOML values of row `row`.
    pub fn point(&self, row: usize) -> Option<(Vec<Vary>, Vec<toml::Value>)> {
        let row = self.table.rows.get(row)?;
        let varies = self
            .keys()
            .iter()
            .zip(&row.values)
            .map(|(key, value)| Vary::parse(&format!("{key}=list:{value}")).ok())
            .collect::<Option<Vec<_>>>()?;
        Some((varies, row.values.clone()))
    }

    /// The settings that give a robot the values of row `row` (a vector's element set within the robot's
    /// current vector).
    ///
    /// # Errors
    /// The row or its values cannot be read.
    pub fn point_settings(
        &self,
        row: usize,
    ) -> Result<Vec<mecanum_core::scenario::Setting>, SweepOpenError> {
        let (varies, values) = self.point(row).ok_or_else(|| {
            SweepOpenError(format!("sweep row {row}: its values do not read as TOML"))
        })?;
        Ok(mecanum_core::sweep::plan::point_settings(&varies, &values))
    }

    /// The values of row `row` as `key = value` text, the metric in words ("settling time of y to 5 cm (s) =
    /// 2.19").
    pub fn describe(&self, row: usize) -> String {
        let Some(r) = self.table.rows.get(row) else {
            return String::new();
        };
        let mut parts: Vec<String> = self
            .keys()
            .iter()
            .zip(&r.values)
            .map(|(k, v)| format!("{k} = {}", value_text(&v.to_string())))
            .collect();
        if let Some(m) = self.table.columns.metric(&self.metric) {
            let value = match r.metrics.get(m) {
                Some(Some(scalar)) => value_text(&scalar.text()),
                _ => "never".to_string(),
            };
            parts.push(format!("{} = {value}", metric_label(&self.metric).long));
        }
        parts.join(", ")
    }
}
