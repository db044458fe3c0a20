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

/// Writes one sample row. `{:?}` on f64 is the shortest text that parses back to the same number.
///
/// # Errors
/// Any write error.
pub fn write_row(out: &mut (impl Write + ?Sized), s: &Snapshot) -> io::Result<()> {
    write!(out, "{:?}", s.t_s)?;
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
    for value in groups.iter().flat_map(|g| g.iter()) {
        write!(out, ",{value:?}")?;
    }
    writeln!(out)
}
