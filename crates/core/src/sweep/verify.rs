//! What a row read back must be before `--resume` or `sweep-merge` keeps it: the right number of cells, a
//! point index written as this tool writes it, inside the grid and in this shard, the key values of that
//! point exactly, and cells the metrics could hold. (Whether the metrics are the ones computed is told by the
//! checks in the partial file and the shard manifest: see [`super::partial`] and [`super::runner`].)

use super::plan::Plan;
use super::rows::{Columns, SweepRow};
use super::table::LEAD;

/// Why a row is not kept.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RowProblem {
    /// Too few or too many cells.
    #[error("{found} cells, the table has {expected} columns")]
    Cells {
        /// Cells in the row.
        found: usize,
        /// Columns in the header.
        expected: usize,
    },
    /// The first cell is not a point index as this tool writes it (`7`, not `+7`, `007` or `x`).
    #[error("`{0}` is not a point index")]
    Index(String),
    /// An index beyond the grid.
    #[error("point {index} is beyond the sweep's {points} points")]
    OutOfGrid {
        /// The index.
        index: u64,
        /// Points in the sweep.
        points: u64,
    },
    /// A point another shard computes.
    #[error("point {index} belongs to shard {belongs} of {count}, not {shard}")]
    OtherShard {
        /// The index.
        index: u64,
        /// Its shard.
        belongs: u64,
        /// This shard.
        shard: u64,
        /// Shards.
        count: u64,
    },
    /// A key's value is not the value of that point.
    #[error("{key} = {found}, but point {index} has {key} = {expected}")]
    Values {
        /// The point.
        index: u64,
        /// The key.
        key: String,
        /// What the row says.
        found: String,
        /// What the grid says.
        expected: String,
    },
    /// A cell that no metric can hold.
    #[error("{column} = `{found}` is not a number, true, false or empty")]
    Cell {
        /// The column.
        column: String,
        /// The cell.
        found: String,
    },
    /// `diverged` and `invalid` disagree with each other or with the metrics.
    #[error("{0}")]
    Inconsistent(String),
    /// The cells pass every check and still do not read as a row.
    #[error("{0}")]
    Unreadable(super::rows::CellError),
}

/// Checks rows of one sweep (or one shard of it) against its plan.
#[derive(Debug)]
pub struct RowCheck<'a> {
    plan: &'a Plan,
    table: &'a Columns,
    columns: usize,
    header: Vec<String>,
    shard: (u64, u64),
}

impl<'a> RowCheck<'a> {
    /// For the rows of `plan` with `columns` in shard `shard` (`(0, 1)`: the whole grid).
    pub fn new(plan: &'a Plan, columns: &'a Columns, shard: (u64, u64)) -> Self {
        let header = columns.header();
        Self {
            plan,
            table: columns,
            columns: header.len(),
            header,
            shard,
        }
    }

    /// The row `cells` hold, when it may be kept.
    ///
    /// # Errors
    /// The first [`RowProblem`] found.
    pub fn row(&self, cells: &[String]) -> Result<SweepRow, RowProblem> {
        self.check(cells)?;
        SweepRow::from_cells(self.table, cells).map_err(RowProblem::Unreadable)
    }

    /// The point index of a row that may be kept.
    ///
    /// # Errors
    /// The first [`RowProblem`] found.
    pub fn check(&self, cells: &[String]) -> Result<u64, RowProblem> {
        if cells.len() != self.columns {
            return Err(RowProblem::Cells {
                found: cells.len(),
                expected: self.columns,
            });
        }
        let index_text = &cells[0];
        let index = index_text
            .parse::<u64>()
            .ok()
            .filter(|i| i.to_string() == *index_text)
            .ok_or_else(|| RowProblem::Index(index_text.clone()))?;
        if index >= self.plan.points {
            return Err(RowProblem::OutOfGrid {
                index,
                points: self.plan.points,
            });
        }
        let (shard, count) = self.shard;
        if index % count != shard {
            return Err(RowProblem::OtherShard {
                index,
                belongs: index % count,
                shard,
                count,
            });
        }
        let keys = self.plan.varies.len();
        for ((vary, value), found) in self
            .plan
            .varies
            .iter()
            .zip(self.plan.values(index))
            .zip(&cells[1..=keys])
        {
            let expected = value.to_string();
            if *found != expected {
                return Err(RowProblem::Values {
                    index,
                    key: vary.key.clone(),
                    found: found.clone(),
                    expected,
                });
            }
        }
        let diverged = &cells[keys + 1];
        let invalid = &cells[keys + 2];
        let metrics = &cells[keys + LEAD.len()..];
        match (diverged.as_str(), invalid.is_empty()) {
            ("true" | "false", true) => {}
            ("", false) => {
                if let Some(c) = metrics.iter().position(|m| !m.is_empty()) {
                    return Err(RowProblem::Inconsistent(format!(
                        "an invalid point with a value in {}",
                        self.header[keys + LEAD.len() + c]
                    )));
                }
            }
            _ => {
                return Err(RowProblem::Inconsistent(format!(
                    "diverged = `{diverged}` with invalid = `{invalid}` (a computed point has true or false and \
                     no reason; an invalid one the reverse)"
                )));
            }
        }
        for (c, cell) in metrics.iter().enumerate() {
            // serde_json writes finite numbers (null for the rest), never with a sign `+`.
            let fine = cell.is_empty()
                || cell == "true"
                || cell == "false"
                || (cell.parse::<f64>().is_ok_and(f64::is_finite) && !cell.starts_with('+'));
            if !fine {
                return Err(RowProblem::Cell {
                    column: self.header[keys + LEAD.len() + c].clone(),
                    found: cell.clone(),
                });
            }
        }
        Ok(index)
    }
}
