//! Wheel-force allocation along B's null direction: B is 3×4, so u = B⁺·F + c·n gives the same wrench for every
//! c. Choosing c to minimise max_i |u_i|/w_i is a one-dimensional convex piecewise-linear problem, solved
//! exactly by checking its breakpoints.

use nalgebra::Vector4;

/// How the controller splits its body force and torque over the four wheels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AllocationMethod {
    /// u = B⁺·F, the minimum-norm split (the paper).
    #[default]
    PseudoInverse,
    /// u = B⁺·F + c·n with c minimising max_i |u_i|/w_i.
    MinMax,
}

/// The wheel-force direction that changes no wrench: B·n = 0 for the X-layout of this robot.
pub const NULL_DIRECTION: Vector4<f64> = Vector4::new(1.0, 1.0, -1.0, -1.0);

/// max_i |u_i + c·n_i| / w_i.
#[inline]
pub fn weighted_peak(u: &Vector4<f64>, c: f64, weights: &Vector4<f64>) -> f64 {
    let mut peak = 0.0_f64;
    for i in 0..4 {
        peak = peak.max((u[i] + c * NULL_DIRECTION[i]).abs() / weights[i]);
    }
    peak
}

/// The c that minimises [`weighted_peak`] for `u` (any allocation of the wrench) and positive `weights`, with
/// the minimum. Each |u_i + c·n_i|/w_i is a V of two lines ±(u_i + c·n_i)/w_i; the maximum of the eight lines
/// is convex and piecewise linear, so its minimum lies where two of them cross: the 28 crossings are the only
/// candidates (no iteration, no tolerance). Ties keep the first candidate, so the result is deterministic.
#[inline]
pub fn min_max_offset(u: &Vector4<f64>, weights: &Vector4<f64>) -> (f64, f64) {
    // Line k: a_k + b_k·c, for wheel i = k / 2 and sign ±.
    let mut a = [0.0; 8];
    let mut b = [0.0; 8];
    for i in 0..4 {
        a[2 * i] = u[i] / weights[i];
        b[2 * i] = NULL_DIRECTION[i] / weights[i];
        a[2 * i + 1] = -a[2 * i];
        b[2 * i + 1] = -b[2 * i];
    }
    let mut best = (0.0, weighted_peak(u, 0.0, weights));
    for j in 0..8 {
        for k in (j + 1)..8 {
            let slope = b[j] - b[k];
            if slope == 0.0 {
                continue;
            }
            let c = (a[k] - a[j]) / slope;
            if !c.is_finite() {
                continue;
            }
            let peak = weighted_peak(u, c, weights);
            if peak < best.1 {
                best = (c, peak);
            }
        }
    }
    best
}

/// The min-max allocation of `u` (any allocation of the wrench, usually B⁺·F): u + c*·n.
#[inline]
pub fn min_max(u: &Vector4<f64>, weights: &Vector4<f64>) -> Vector4<f64> {
    let (c, _) = min_max_offset(u, weights);
    u + NULL_DIRECTION * c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::model::wheel_to_body;

    #[test]
    fn the_null_direction_changes_no_wrench() {
        for arm in [0.3, 0.65, 1.5] {
            let wrench = wheel_to_body(arm) * NULL_DIRECTION;
            assert!(wrench.norm() < 1e-15, "B·n = {wrench:?} for L = {arm}");
        }
    }

    #[test]
    fn the_breakpoint_solution_beats_a_fine_scan() {
        let cases = [
            (
                Vector4::new(10.0, -3.0, 7.5, 1.0),
                Vector4::new(1.0, 1.0, 1.0, 1.0),
            ),
            (
                Vector4::new(-40.0, 22.0, 5.0, -13.0),
                Vector4::new(68.0, 44.0, 28.0, 52.0),
            ),
            (
                Vector4::new(0.0, 0.0, 0.0, 0.0),
                Vector4::new(2.0, 1.0, 1.0, 3.0),
            ),
        ];
        for (u, w) in cases {
            let (c, peak) = min_max_offset(&u, &w);
            assert!((weighted_peak(&u, c, &w) - peak).abs() < 1e-12);
            let mut scan_best = f64::INFINITY;
            for k in -200_000..=200_000 {
                let c = f64::from(k) * 1e-3;
                scan_best = scan_best.min(weighted_peak(&u, c, &w));
            }
            assert!(peak <= scan_best + 1e-12, "{peak} vs scan {scan_best}");
            assert!(peak >= scan_best - 1e-3, "no better than the scan allows");
        }
    }
}
