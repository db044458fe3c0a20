//! The regressor Y(φ, ω, v_r, v̇_r): the one place where the dynamics are written linear in θ.
//!
//! Matched variants satisfy Y·θ = H·v̇_r + C(ω)·v_r + G_b(φ) exactly, with the actual ω inside C; the printed
//! variant is the paper's equation as typeset (docs/MODEL.md, "The regressor Y").

use super::model::Heading;
use super::params::{CoriolisModel, RegressorVariant};
use nalgebra::{SMatrix, SVector, Vector3};

/// The 3×7 regressor: rows are the body x, y and yaw equations, columns θ1..θ7.
pub type Regressor = SMatrix<f64, 3, 7>;

/// The columns where the x and y rows (0 and 1) of Y can be non-zero in any variant: elsewhere in those rows
/// every variant writes an exact 0, so sums of products over Y can skip the rest.
pub const XY_ROW_COLUMNS: [usize; 4] = [0, 2, 3, 4];
/// The same for the yaw row (2).
pub const YAW_ROW_COLUMNS: [usize; 5] = [1, 2, 3, 5, 6];

/// Whether `Y[row, column]` can be non-zero ([`XY_ROW_COLUMNS`], [`YAW_ROW_COLUMNS`]).
pub fn in_support(row: usize, column: usize) -> bool {
    if row < 2 {
        XY_ROW_COLUMNS.contains(&column)
    } else {
        YAW_ROW_COLUMNS.contains(&column)
    }
}

/// Y·θ̂ (the body force the estimate predicts) with the products of Y's exact zeros left out: the other
/// products are added in nalgebra's order (column by column), so the sums are the same to the bit.
#[inline(always)]
pub fn times_theta(y: &Regressor, theta: &SVector<f64, 7>) -> Vector3<f64> {
    let row = |r: usize, columns: &[usize]| {
        let mut sum = y[(r, columns[0])] * theta[columns[0]];
        for &c in &columns[1..] {
            sum += y[(r, c)] * theta[c];
        }
        sum
    };
    Vector3::new(
        row(0, &XY_ROW_COLUMNS),
        row(1, &XY_ROW_COLUMNS),
        row(2, &YAW_ROW_COLUMNS),
    )
}

/// Yᵀ·s with the products of Y's exact zeros left out, each column's sum in row order as nalgebra adds it.
#[inline(always)]
pub fn transpose_times(y: &Regressor, s: &Vector3<f64>) -> SVector<f64, 7> {
    let xy = |c: usize| y[(0, c)] * s.x + y[(1, c)] * s.y;
    let yaw = |c: usize| y[(2, c)] * s.z;
    SVector::<f64, 7>::from([
        xy(0),
        yaw(1),
        xy(2) + yaw(2),
        xy(3) + yaw(3),
        xy(4),
        yaw(5),
        yaw(6),
    ])
}

/// The signals the regressor is built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegressorInput {
    /// Measured yaw φ as sine and cosine.
    pub heading: Heading,
    /// Measured yaw rate ω, rad/s (the actual one, inside C).
    pub omega: f64,
    /// Reference velocity v_r in the body frame (m/s, m/s, rad/s).
    pub v_r: Vector3<f64>,
    /// Its time derivative v̇_r.
    pub v_r_dot: Vector3<f64>,
    /// Gravitational acceleration g, m/s² (known to the controller).
    pub gravity_m_s2: f64,
}

/// Builds Y for a regressor variant; `coriolis` says which C a matched regressor must match.
#[inline(always)]
pub fn regressor(
    variant: RegressorVariant,
    coriolis: CoriolisModel,
    input: &RegressorInput,
) -> Regressor {
    match (variant, coriolis) {
        (RegressorVariant::Matched, CoriolisModel::Exact) => matched_exact(input),
        (RegressorVariant::Matched, CoriolisModel::Paper) => matched_paper(input),
        (RegressorVariant::Printed, _) => printed(input),
    }
}

/// Y for the exact skew-symmetric C(ω).
#[inline(always)]
fn matched_exact(input: &RegressorInput) -> Regressor {
    let RegressorInput {
        heading,
        omega: w,
        v_r,
        v_r_dot,
        gravity_m_s2: g,
    } = *input;
    let (sin_phi, cos_phi) = (heading.sin, heading.cos);
    let (vrx, vry, wr) = (v_r.x, v_r.y, v_r.z);
    let (dvrx, dvry, dwr) = (v_r_dot.x, v_r_dot.y, v_r_dot.z);
    let a = dvrx - w * vry;
    let b = dvry + w * vrx;
    #[rustfmt::skip]
    let y = Regressor::from_row_slice(&[
        a,   0.0, -w * wr, -dwr,    g * sin_phi, 0.0,         0.0,
        b,   0.0, dwr,     -w * wr, g * cos_phi, 0.0,         0.0,
        0.0, dwr, b,       -a,      0.0,         g * cos_phi, -g * sin_phi,
    ]);
    y
}

/// Y for the paper's printed C(ω) (used with `robot.coriolis = "paper"`).
#[inline(always)]
fn matched_paper(input: &RegressorInput) -> Regressor {
    let RegressorInput {
        heading,
        omega: w,
        v_r,
        v_r_dot,
        gravity_m_s2: g,
    } = *input;
    let (sin_phi, cos_phi) = (heading.sin, heading.cos);
    let (vrx, vry, wr) = (v_r.x, v_r.y, v_r.z);
    let (dvrx, dvry, dwr) = (v_r_dot.x, v_r_dot.y, v_r_dot.z);
    #[rustfmt::skip]
    let y = Regressor::from_row_slice(&[
        dvrx - w * vry, 0.0, 0.0,            -(dwr + w * wr),     g * sin_phi, 0.0,         0.0,
        dvry + w * vrx, 0.0, dwr + w * wr,   0.0,                 g * cos_phi, 0.0,         0.0,
        0.0,            dwr, dvry - w * vry, -(dvrx - w * vrx),   0.0,         g * cos_phi, -g * sin_phi,
    ]);
    y
}

/// The paper's Y as printed (its transposed 7×3 table), with ω_r where the paper writes it.
#[inline(always)]
fn printed(input: &RegressorInput) -> Regressor {
    let RegressorInput {
        heading,
        v_r,
        v_r_dot,
        gravity_m_s2: g,
        ..
    } = *input;
    let (sin_phi, cos_phi) = (heading.sin, heading.cos);
    let (vrx, vry, wr) = (v_r.x, v_r.y, v_r.z);
    let (dvrx, dvry, dwr) = (v_r_dot.x, v_r_dot.y, v_r_dot.z);
    let y11 = dvrx - vry * wr;
    let y12 = dvry - vrx * wr;
    let y23 = dwr + wr * wr;
    let y33 = dvry + vry * wr;
    let y14 = -(dwr + wr * wr);
    let y34 = -(dvrx + vrx * wr);
    // Columns θ1..θ7 as printed: [y11, y12, 0], [0, 0, ω̇_r], [0, y23, y33], [y14, 0, y34],
    // [g cos φ, g sin φ, 0], [0, 0, g cos φ], [0, 0, −g sin φ].
    #[rustfmt::skip]
    let y = Regressor::from_row_slice(&[
        y11, 0.0, 0.0, y14, g * cos_phi, 0.0,         0.0,
        y12, 0.0, y23, 0.0, g * sin_phi, 0.0,         0.0,
        0.0, dwr, y33, y34, 0.0,         g * cos_phi, -g * sin_phi,
    ]);
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variant_is_zero_outside_the_support() {
        let mut uniform = crate::sim::uniform_sequence(0x51_7cc1_b727_220a);
        let mut next = move || 4.0 * uniform() - 2.0;
        for _ in 0..200 {
            let phi = 7.0 * next();
            let input = RegressorInput {
                heading: Heading {
                    sin: phi.sin(),
                    cos: phi.cos(),
                },
                omega: next(),
                v_r: Vector3::new(next(), next(), next()),
                v_r_dot: Vector3::new(next(), next(), next()),
                gravity_m_s2: 9.81,
            };
            for (variant, coriolis) in [
                (RegressorVariant::Matched, CoriolisModel::Exact),
                (RegressorVariant::Matched, CoriolisModel::Paper),
                (RegressorVariant::Printed, CoriolisModel::Exact),
            ] {
                let y = regressor(variant, coriolis, &input);
                for row in 0..3 {
                    for column in 0..7 {
                        assert!(
                            in_support(row, column) || y[(row, column)] == 0.0,
                            "{variant:?}/{coriolis:?}: Y[{row}, {column}] = {}",
                            y[(row, column)]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_sparse_products_are_nalgebras_to_the_bit() {
        let mut uniform = crate::sim::uniform_sequence(0x2545_f491_4f6c_dd1d);
        let mut next = move || 6.0 * uniform() - 3.0;
        for _ in 0..2000 {
            let y = Regressor::from_fn(|r, c| if in_support(r, c) { next() } else { 0.0 });
            let theta = SVector::<f64, 7>::from_fn(|_, _| next());
            let s = Vector3::new(next(), next(), next());
            let (dense_force, dense_tau) = (y * theta, y.transpose() * s);
            let (force, tau) = (times_theta(&y, &theta), transpose_times(&y, &s));
            for r in 0..3 {
                assert_eq!(force[r].to_bits(), dense_force[r].to_bits(), "Y·θ̂ row {r}");
            }
            for c in 0..7 {
                assert_eq!(tau[c].to_bits(), dense_tau[c].to_bits(), "Yᵀ·s column {c}");
            }
        }
    }
}
