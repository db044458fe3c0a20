//! The CSV time series: one row per sample, numbers in shortest round-trip form.

use crate::sim::Snapshot;
use std::io::{self, Write};

/// The header, in column order. The names are a contract (README, tests, the reference data).
pub const HEADER: &str = "t,x,y,phi,x_d,y_d,phi_d,v_bx,v_by,omega,u1,u2,u3,u4,us1,us2,us3,us4,n1,n2,n3,n4,\
theta_hat1,theta_hat2,theta_hat3,theta_hat4,theta_hat5,theta_hat6,theta_hat7,V,rho,info_min";

/// Writes the header line.
///
/// # Errors
/// Any write error.
pub fn write_header(out: &mut (impl Write + ?Sized)) -> io::Result<()> {
    writeln!(out, "{HEADER}")
}

/// The column names, in [`HEADER`]'s order.
pub fn column_names() -> impl Iterator<Item = &'static str> {
    HEADER.split(',')
}

/// A sample's values in [`HEADER`]'s order: what a CSV row says, before formatting (the Python package hands
/// these over as arrays).
pub fn row_values(s: &Snapshot) -> [f64; COLUMNS] {
    let mut values = [0.0_f64; COLUMNS];
    values[0] = s.t_s;
    let groups: [&[f64]; 8] = [
        s.pose.as_slice(),
        s.desired.pose.as_slice(),
        s.velocity_b.as_slice(),
        s.command_n.as_slice(),
        s.applied_n.as_slice(),
        s.limits_n.as_slice(),
        s.theta_hat.as_slice(),
        &[s.lyapunov, s.rho, s.info_min],
    ];
    let mut n = 1;
    for g in groups {
        values[n..n + g.len()].copy_from_slice(g);
        n += g.len();
    }
    values
}

/// Columns of a row.
pub const COLUMNS: usize = 32;
/// Longest text `zmij` writes for an f64.
const NUMBER_BYTES: usize = 32;

/// Writes sample rows, formatting each into one reused line buffer (shortest round-trip numbers by `zmij`)
/// and handing it to the writer in one call. A column whose value did not change since the last row (the
/// friction limits, a constant reference, λ_min between refreshes) reuses its text instead of formatting
/// it again.
pub struct RowWriter {
    line: Vec<u8>,
    number: zmij::Buffer,
    last_bits: [u64; COLUMNS],
    last_text: [[u8; NUMBER_BYTES]; COLUMNS],
    last_len: [u8; COLUMNS],
}

impl Default for RowWriter {
    fn default() -> Self {
        Self {
            line: Vec::with_capacity(COLUMNS * 24),
            number: zmij::Buffer::new(),
            // A NaN pattern no computation produces, so that the first row formats every column.
            last_bits: [0x7ff8_dead_beef_0001; COLUMNS],
            last_text: [[0; NUMBER_BYTES]; COLUMNS],
            last_len: [0; COLUMNS],
        }
    }
}

impl std::fmt::Debug for RowWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RowWriter").finish_non_exhaustive()
    }
}

impl RowWriter {
    /// A writer with an empty buffer.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes one sample row.
    ///
    /// # Errors
    /// Any write error.
    pub fn write(&mut self, out: &mut (impl Write + ?Sized), s: &Snapshot) -> io::Result<()> {
        self.write_values(out, &row_values(s))
    }

    /// Writes one row of [`row_values`].
    ///
    /// # Errors
    /// Any write error.
    pub fn write_values(
        &mut self,
        out: &mut (impl Write + ?Sized),
        values: &[f64; COLUMNS],
    ) -> io::Result<()> {
        self.line.clear();
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.line.push(b',');
            }
            if v.to_bits() != self.last_bits[i] {
                let text = if v.is_finite() {
                    self.number.format_finite(*v)
                } else {
                    self.number.format(*v)
                };
                let bytes = text.as_bytes();
                let len = bytes.len().min(NUMBER_BYTES);
                self.last_text[i][..len].copy_from_slice(&bytes[..len]);
                self.last_len[i] = len as u8;
                self.last_bits[i] = v.to_bits();
            }
            self.line
                .extend_from_slice(&self.last_text[i][..usize::from(self.last_len[i])]);
        }
        self.line.push(b'\n');
        out.write_all(&self.line)
    }
}
