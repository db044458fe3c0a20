//! Wheel-force allocation along B's null direction: B is 3×4, so u = B⁺·F + c·n gives the same wrench for every
//! c. Choosing c to minimise max_i |u_i|/w_i is a one-dimensional convex piecewise-linear problem, solved
//! exactly in closed form (the largest of six pairwise bounds).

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
/// the minimum.
///
/// With n_i = ±1, |u_i + c·n_i| = |c − p_i| for p_i = −n_i·u_i, so the peak is the upper envelope of eight
/// lines ±(c − p_i)/w_i. For any c and two wheels i, j, |p_i − p_j| ≤ |c − p_i| + |c − p_j| bounds the peak
/// from below by |p_i − p_j|/(w_i + w_j). No line is flat, so at the envelope's minimum one rising and one
/// falling line meet, and there the bound of their two wheels is reached: the minimum is the largest of the
/// six pairwise bounds, at c = p_i + w_i·ρ for the lower point p_i of that pair. The bounds are compared by
/// cross-multiplying (both sides are non-negative), so only the winning pair is divided: six subtractions,
/// six comparisons of two products and one division, no candidate evaluated, no iteration and no tolerance;
/// ties keep the earlier pair, so the result is deterministic. A non-finite `u` gives NaN.
#[inline]
pub fn min_max_offset(u: &Vector4<f64>, weights: &Vector4<f64>) -> (f64, f64) {
    match widest_pair(u, weights) {
        Some(pair) => {
            let rho = pair.gap / pair.weight;
            (pair.p_low + weights[pair.low] * rho, rho)
        }
        None => (f64::NAN, f64::NAN),
    }
}

/// The minimum of [`weighted_peak`] alone (ρ), as [`min_max_offset`] finds it, without the offset.
#[inline]
pub fn min_max_peak(u: &Vector4<f64>, weights: &Vector4<f64>) -> f64 {
    widest_pair(u, weights).map_or(f64::NAN, |pair| pair.gap / pair.weight)
}

/// The pair of wheels whose bound |p_j − p_i|/(w_i + w_j) is the largest.
struct WidestPair {
    gap: f64,
    weight: f64,
    /// The wheel with the lower point, and that point.
    low: usize,
    p_low: f64,
}

/// [`WidestPair`] for `u`, or `None` when `u` is not finite.
#[inline(always)]
fn widest_pair(u: &Vector4<f64>, weights: &Vector4<f64>) -> Option<WidestPair> {
    let p = [
        -NULL_DIRECTION[0] * u[0],
        -NULL_DIRECTION[1] * u[1],
        -NULL_DIRECTION[2] * u[2],
        -NULL_DIRECTION[3] * u[3],
    ];
    if !(p[0] + p[1] + p[2] + p[3]).is_finite() {
        return None;
    }
    // The best pair so far; the first pair always beats the start (−1 over 1).
    let (mut gap_best, mut weight_best, mut low) = (-1.0_f64, 1.0_f64, 0_usize);
    for i in 0..4 {
        for j in (i + 1)..4 {
            let gap = p[j] - p[i];
            let weight = weights[i] + weights[j];
            if gap.abs() * weight_best > gap_best * weight {
                (gap_best, weight_best) = (gap.abs(), weight);
                low = if gap >= 0.0 { i } else { j };
            }
        }
    }
    Some(WidestPair {
        gap: gap_best,
        weight: weight_best,
        low,
        p_low: p[low],
    })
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

    /// The earlier solver: the peak at each of the 28 crossings of the eight lines, the lowest kept.
    fn min_max_by_crossings(u: &Vector4<f64>, weights: &Vector4<f64>) -> (f64, f64) {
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
                if slope != 0.0 {
                    let c = (a[k] - a[j]) / slope;
                    let peak = weighted_peak(u, c, weights);
                    if peak < best.1 {
                        best = (c, peak);
                    }
                }
            }
        }
        best
    }

    #[test]
    fn the_pairwise_bound_is_the_minimum_over_every_crossing() {
        let mut next = crate::sim::uniform_sequence(0x9e37_79b9_7f4a_7c15);
        for _ in 0..20_000 {
            let u = Vector4::from_fn(|_, _| (next() - 0.5) * 200.0);
            let w = Vector4::from_fn(|_, _| 0.5 + next() * 80.0);
            let (c, rho) = min_max_offset(&u, &w);
            assert_eq!(min_max_peak(&u, &w).to_bits(), rho.to_bits(), "ρ alone");
            let (c_ref, rho_ref) = min_max_by_crossings(&u, &w);
            assert!(
                (rho - rho_ref).abs() <= 1e-12 * rho_ref.max(1.0),
                "{rho} vs {rho_ref} for {u:?} {w:?}"
            );
            assert!(
                (c - c_ref).abs() <= 1e-9 * c_ref.abs().max(1.0),
                "c {c} vs {c_ref}"
            );
            assert!((weighted_peak(&u, c, &w) - rho).abs() <= 1e-12 * rho.max(1.0));
        }
    }

    #[test]
    fn a_non_finite_command_gives_nan() {
        let (c, rho) = min_max_offset(
            &Vector4::new(f64::NAN, 1.0, 2.0, 3.0),
            &Vector4::repeat(1.0),
        );
        assert!(c.is_nan() && rho.is_nan(), "{c} {rho}");
        let peak = min_max_peak(
            &Vector4::new(1.0, f64::INFINITY, 2.0, 3.0),
            &Vector4::repeat(1.0),
        );
        assert!(peak.is_nan(), "{peak}");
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
