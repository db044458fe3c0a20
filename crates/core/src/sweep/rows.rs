//! A sweep's rows in memory, typed: each point's index, its varied values (TOML values, as `--vary` gave
//! them), how it ended (computed, and whether it diverged; or invalid, and why) and every metric's scalar (a
//! number as the metrics JSON wrote it, a flag, or none). `sweep.csv` is written from these rows, and read
//! back into them; the viewer, the heat map and Python read the rows, never the CSV's text.

use super::table::{self, LEAD};
use serde_json::Number;

/// Why a table does not read as a sweep's rows.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RowsError {
    /// The header is not `point`, the keys, `diverged`, `invalid`, then the metrics.
    #[error(
        "not a sweep table (its columns are not `point`, the varied keys, `diverged`, `invalid`, the metrics)"
    )]
    Header,
    /// A row that does not read.
    #[error("row {row}: {why}")]
    Row {
        /// The row, from 1 (the line after the header).
        row: usize,
        /// Why.
        why: CellError,
    },
}

/// Why a row's cells do not read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CellError {
    /// Not as many cells as the table has columns.
    #[error("{cells} cells, the table has {columns} columns")]
    Width {
        /// Cells in the row.
        cells: usize,
        /// Columns in the table.
        columns: usize,
    },
    /// The first cell is not a point index.
    #[error("`{0}` is not a point index")]
    Point(String),
    /// A varied key's cell is not a TOML value.
    #[error("{key} = `{text}` is not a TOML value")]
    Value {
        /// The key.
        key: String,
        /// Its cell.
        text: String,
    },
    /// `diverged` and `invalid` do not say one outcome.
    #[error(
        "diverged = `{diverged}` with invalid = `{invalid}` (a computed point has true or false and no \
         reason; an invalid one the reverse)"
    )]
    Outcome {
        /// The `diverged` cell.
        diverged: String,
        /// The `invalid` cell.
        invalid: String,
    },
    /// A metric's cell is not a scalar.
    #[error("{metric}: `{cell}` is not a number, true, false or empty")]
    Scalar {
        /// The metric's column ("" when the cell is read alone).
        metric: String,
        /// Its cell.
        cell: String,
    },
}

/// A metric's scalar.
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    /// A number as the metrics JSON wrote it (shortest round trip; an integer without a point).
    Number(Number),
    /// A flag.
    Flag(bool),
}

impl Scalar {
    /// The number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Self::Number(n) => n.as_f64(),
            Self::Flag(_) => None,
        }
    }

    /// Its cell's text in `sweep.csv`.
    pub fn text(&self) -> String {
        match self {
            Self::Number(n) => n.to_string(),
            Self::Flag(b) => b.to_string(),
        }
    }

    /// The scalar a cell holds: `None` when empty.
    ///
    /// # Errors
    /// A cell that is not a number, `true`, `false` or empty.
    pub fn parse(cell: &str) -> Result<Option<Self>, CellError> {
        match cell {
            "" => Ok(None),
            "true" => Ok(Some(Self::Flag(true))),
            "false" => Ok(Some(Self::Flag(false))),
            // serde_json's own text reads back to the same text; another finite number as the nearest f64.
            _ => serde_json::from_str::<Number>(cell)
                .ok()
                .or_else(|| {
                    cell.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite() && !cell.starts_with('+'))
                        .and_then(Number::from_f64)
                })
                .map(|n| Some(Self::Number(n)))
                .ok_or_else(|| CellError::Scalar {
                    metric: String::new(),
                    cell: cell.to_string(),
                }),
        }
    }
}

/// Every scalar of a metrics JSON value as (column name, scalar): objects by dotted key, arrays by `[i]`;
/// `null` (a time never reached) as none; strings are left out (names and labels, which no map can colour).
pub fn scalars(prefix: &str, value: &serde_json::Value, out: &mut Vec<(String, Option<Scalar>)>) {
    use serde_json::Value;
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                scalars(&key, v, out);
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                scalars(&format!("{prefix}[{i}]"), v, out);
            }
        }
        Value::Number(n) => out.push((prefix.to_string(), Some(Scalar::Number(n.clone())))),
        Value::Bool(b) => out.push((prefix.to_string(), Some(Scalar::Flag(*b)))),
        Value::Null => out.push((prefix.to_string(), None)),
        Value::String(_) => {}
    }
}

/// How a point ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// It ran to its end.
    Computed {
        /// It diverged on the way.
        diverged: bool,
    },
    /// It is not a valid scenario (`--skip-invalid`): why.
    Invalid(String),
}

/// The columns of a sweep's table: the varied keys and the metrics.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Columns {
    /// The varied keys, in `--vary` order.
    pub keys: Vec<String>,
    /// The metrics' column names, in the order `simulate --metrics` writes them.
    pub metrics: Vec<String>,
}

impl Columns {
    /// The CSV header: `point`, the keys, `diverged`, `invalid`, the metrics.
    pub fn header(&self) -> Vec<String> {
        let mut header = vec![LEAD[0].to_string()];
        header.extend(self.keys.iter().cloned());
        header.extend(LEAD[1..].iter().map(|s| s.to_string()));
        header.extend(self.metrics.iter().cloned());
        header
    }

    /// The columns a CSV header names.
    ///
    /// # Errors
    /// [`RowsError::Header`]: not a sweep's header.
    pub fn of_header(header: &[String]) -> Result<Self, RowsError> {
        let diverged = header
            .iter()
            .position(|h| h == LEAD[1])
            .ok_or(RowsError::Header)?;
        if header.first().map(String::as_str) != Some(LEAD[0])
            || header.get(diverged + 1).map(String::as_str) != Some(LEAD[2])
        {
            return Err(RowsError::Header);
        }
        Ok(Self {
            keys: header[1..diverged].to_vec(),
            metrics: header[diverged + LEAD.len() - 1..].to_vec(),
        })
    }

    /// The index of metric `name` among the metrics.
    pub fn metric(&self, name: &str) -> Option<usize> {
        self.metrics.iter().position(|m| m == name)
    }

    /// The index of key `name` among the keys.
    pub fn key(&self, name: &str) -> Option<usize> {
        self.keys.iter().position(|k| k == name)
    }

    /// Cells in a row.
    pub fn len(&self) -> usize {
        LEAD.len() + self.keys.len() + self.metrics.len()
    }

    /// Whether there are no columns but the lead ones (never, for a sweep).
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty() && self.metrics.is_empty()
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// Its index in the plan.
    pub point: u64,
    /// Its value of each varied key, in key order.
    pub values: Vec<toml::Value>,
    /// How it ended.
    pub outcome: Outcome,
    /// Each metric's scalar, in metric order (none: never reached, or not computed).
    pub metrics: Vec<Option<Scalar>>,
}

/// One cell as a column of numbers, flags or text reads it.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Nothing (a metric never reached, the reason of a computed point).
    Empty,
    /// A number.
    Number(f64),
    /// A flag.
    Flag(bool),
    /// Anything else, as its cell's text.
    Text(String),
}

impl SweepRow {
    /// Its cells as `sweep.csv` writes them.
    pub fn cells(&self) -> Vec<String> {
        let mut cells = vec![self.point.to_string()];
        cells.extend(self.values.iter().map(ToString::to_string));
        match &self.outcome {
            Outcome::Computed { diverged } => {
                cells.push(diverged.to_string());
                cells.push(String::new());
            }
            Outcome::Invalid(reason) => {
                cells.push(String::new());
                cells.push(reason.clone());
            }
        }
        cells.extend(
            self.metrics
                .iter()
                .map(|m| m.as_ref().map_or_else(String::new, Scalar::text)),
        );
        cells
    }

    /// The row `cells` (in `columns`) hold.
    ///
    /// # Errors
    /// The cell that does not read, named.
    pub fn from_cells(columns: &Columns, cells: &[String]) -> Result<Self, CellError> {
        if cells.len() != columns.len() {
            return Err(CellError::Width {
                cells: cells.len(),
                columns: columns.len(),
            });
        }
        let point = cells[0]
            .parse::<u64>()
            .map_err(|_| CellError::Point(cells[0].clone()))?;
        let keys = columns.keys.len();
        let values = columns
            .keys
            .iter()
            .zip(&cells[1..=keys])
            .map(|(key, text)| {
                format!("v = {text}")
                    .parse::<toml::Table>()
                    .ok()
                    .and_then(|mut t| t.remove("v"))
                    .ok_or_else(|| CellError::Value {
                        key: key.clone(),
                        text: text.clone(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let outcome = match (cells[keys + 1].as_str(), cells[keys + 2].as_str()) {
            ("true", "") => Outcome::Computed { diverged: true },
            ("false", "") => Outcome::Computed { diverged: false },
            ("", reason) if !reason.is_empty() => Outcome::Invalid(reason.to_string()),
            (diverged, invalid) => {
                return Err(CellError::Outcome {
                    diverged: diverged.to_string(),
                    invalid: invalid.to_string(),
                });
            }
        };
        let metrics = columns
            .metrics
            .iter()
            .zip(&cells[keys + LEAD.len()..])
            .map(|(name, cell)| {
                Scalar::parse(cell).map_err(|_| CellError::Scalar {
                    metric: name.clone(),
                    cell: cell.clone(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            point,
            values,
            outcome,
            metrics,
        })
    }

    /// Whether it diverged.
    pub fn diverged(&self) -> bool {
        matches!(self.outcome, Outcome::Computed { diverged: true })
    }

    /// Whether it was not a valid scenario.
    pub fn invalid(&self) -> bool {
        matches!(self.outcome, Outcome::Invalid(_))
    }

    /// Cell `column` (an index into [`Columns::header`]) as a column reads it.
    pub fn cell(&self, columns: &Columns, column: usize) -> Cell {
        let keys = columns.keys.len();
        match column {
            0 => Cell::Number(self.point as f64),
            c if c <= keys => match &self.values[c - 1] {
                toml::Value::Integer(i) => Cell::Number(*i as f64),
                toml::Value::Float(f) => Cell::Number(*f),
                toml::Value::Boolean(b) => Cell::Flag(*b),
                other => Cell::Text(other.to_string()),
            },
            c if c == keys + 1 => match self.outcome {
                Outcome::Computed { diverged } => Cell::Flag(diverged),
                Outcome::Invalid(_) => Cell::Empty,
            },
            c if c == keys + 2 => match &self.outcome {
                Outcome::Computed { .. } => Cell::Empty,
                Outcome::Invalid(reason) => Cell::Text(reason.clone()),
            },
            c => match self.metrics.get(c - keys - LEAD.len()) {
                Some(Some(Scalar::Number(n))) => n.as_f64().map_or(Cell::Empty, Cell::Number),
                Some(Some(Scalar::Flag(b))) => Cell::Flag(*b),
                Some(None) | None => Cell::Empty,
            },
        }
    }
}

/// A sweep's table: its columns and its rows, in point order.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The columns.
    pub columns: Columns,
    /// The rows.
    pub rows: Vec<SweepRow>,
}

impl SweepTable {
    /// `sweep.csv`'s bytes: the header, then a line per row.
    pub fn to_csv(&self) -> Vec<u8> {
        let mut text = table::line(&self.columns.header());
        text.push('\n');
        for row in &self.rows {
            text.push_str(&table::line(&row.cells()));
            text.push('\n');
        }
        text.into_bytes()
    }

    /// The table `text` (a `sweep.csv`) holds.
    ///
    /// # Errors
    /// A header that is not a sweep's, or the first row that does not read.
    pub fn parse(text: &str) -> Result<Self, RowsError> {
        let mut lines = text.lines();
        let header = lines.next().map(table::split).unwrap_or_default();
        let columns = Columns::of_header(&header)?;
        let rows = lines
            .filter(|l| !l.is_empty())
            .enumerate()
            .map(|(i, line)| {
                SweepRow::from_cells(&columns, &table::split(line))
                    .map_err(|why| RowsError::Row { row: i + 1, why })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { columns, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table written by hand as `sweep` writes one: a computed point, a diverged one with a metric never
    /// reached, an invalid one.
    const CSV: &str = "point,controller.k,diverged,invalid,rms_m,settled,steps\n\
                       0,\"[80.0, 80.0, 80.0]\",false,,0.0125,true,2000\n\
                       1,\"[120.0, 120.0, 120.0]\",true,,1e-7,,2000\n\
                       2,\"[-1.0, 80.0, 80.0]\",,\"controller.k[0] = -1: a gain, must be > 0\",,,\n";

    #[test]
    fn a_table_reads_into_typed_rows_and_writes_back_the_same_bytes() {
        let table = SweepTable::parse(CSV).expect("reads");
        assert_eq!(table.columns.keys, ["controller.k"]);
        assert_eq!(table.columns.metrics, ["rms_m", "settled", "steps"]);
        let [computed, diverged, invalid] = &table.rows[..] else {
            panic!("three rows: {:?}", table.rows);
        };
        assert_eq!(computed.outcome, Outcome::Computed { diverged: false });
        assert_eq!(
            computed.metrics[0].as_ref().and_then(Scalar::as_f64),
            Some(0.0125)
        );
        assert_eq!(computed.metrics[1], Some(Scalar::Flag(true)));
        assert!(diverged.diverged() && diverged.metrics[1].is_none());
        assert!(invalid.invalid());
        assert_eq!(
            invalid.values[0],
            toml::Value::Array(vec![(-1.0).into(), 80.0.into(), 80.0.into()])
        );
        // Numbers keep their text: 1e-7 stays 1e-7, 2000 stays an integer.
        assert_eq!(String::from_utf8(table.to_csv()).expect("utf-8"), CSV);
        assert_eq!(diverged.cell(&table.columns, 4), Cell::Number(1e-7));
        assert_eq!(invalid.cell(&table.columns, 2), Cell::Empty);
        assert_eq!(
            invalid.cell(&table.columns, 3),
            Cell::Text("controller.k[0] = -1: a gain, must be > 0".into())
        );
    }

    #[test]
    fn scalars_name_arrays_and_skip_strings() {
        let v =
            serde_json::json!({"a": {"b": 1.5, "c": null}, "w": [{"n": "x", "s": 2}], "ok": true});
        let mut out = Vec::new();
        scalars("", &v, &mut out);
        let keys: Vec<&str> = out.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["a.b", "a.c", "w[0].s", "ok"]);
        assert_eq!(out[0].1.as_ref().map(Scalar::text).as_deref(), Some("1.5"));
        assert_eq!(out[1].1, None);
        assert_eq!(out[2].1.as_ref().map(Scalar::text).as_deref(), Some("2"));
    }

    #[test]
    fn a_table_that_is_not_a_sweeps_is_refused_naming_the_row() {
        assert_eq!(SweepTable::parse("a,b\n1,2\n"), Err(RowsError::Header));
        let cut = CSV.replace("0.0125,true,2000", "0.0125,true");
        assert!(matches!(
            SweepTable::parse(&cut),
            Err(RowsError::Row { row: 1, .. })
        ));
        let word = CSV.replace("0.0125", "fast");
        let Err(RowsError::Row { row: 1, why }) = SweepTable::parse(&word) else {
            panic!("refused");
        };
        let why = why.to_string();
        assert!(why.contains("rms_m") && why.contains("`fast`"), "{why}");
    }
}
