//! λ_min of the information window's 7×7 Gram by shifted inverse iteration from the last block's
//! eigenvector, certified by a Cholesky factorisation; nalgebra's full symmetric eigenvalue solve is the
//! fallback and the first solve. Between two blocks the window changes by 1 %, so the last eigenvector is
//! a close start, and the whole solve costs a third of the full one (docs/PERFORMANCE.md).

use nalgebra::{Cholesky, SMatrix, SVector, SymmetricEigen};

/// A symmetric positive semi-definite 7×7 matrix (the window's ∫YᵀY dt).
pub type Gram = SMatrix<f64, 7, 7>;
/// An eigenvector of a [`Gram`].
pub type Eigenvector = SVector<f64, 7>;

/// Most inverse iterations before the full solve takes over.
const MAX_ITERATIONS: usize = 8;
/// The residual ‖Ax − μx‖ at which the iteration stops, relative to trace(A) (≥ the largest eigenvalue).
const RESIDUAL_TOLERANCE: f64 = 1e-13;
/// How far below μ a Cholesky factorisation of A − sI must succeed, relative to trace(A): it proves that
/// no eigenvalue lies below s, so the iteration found the smallest one, not another.
const CERTIFICATE_MARGIN: f64 = 1e-12;

/// The smallest eigenvalue of `gram`, and its eigenvector to start the next solve from.
///
/// `start` is the eigenvector of the last solve (or zero for none) and `previous` its eigenvalue. The
/// result is the inverse iteration's Rayleigh quotient when it converges and the certificate holds,
/// within `CERTIFICATE_MARGIN`·trace of the true λ_min; otherwise (no start, a zero or non-finite matrix,
/// no convergence) nalgebra's eigen solve.
pub fn smallest_eigenpair(gram: &Gram, start: &Eigenvector, previous: f64) -> (f64, Eigenvector) {
    inverse_iteration(gram, start, previous).unwrap_or_else(|| full_solve(gram))
}

/// nalgebra's symmetric eigen solve, its smallest eigenpair.
fn full_solve(gram: &Gram) -> (f64, Eigenvector) {
    let eigen = SymmetricEigen::new(*gram);
    let (index, value) =
        eigen
            .eigenvalues
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |best, (i, v)| {
                    if v < best.1 { (i, v) } else { best }
                },
            );
    (value, eigen.eigenvectors.column(index).into_owned())
}

/// Shifted inverse iteration from `start`, the shift moved up under μ as the residual shrinks; `None`
/// where it cannot vouch for its answer.
fn inverse_iteration(
    gram: &Gram,
    start: &Eigenvector,
    previous: f64,
) -> Option<(f64, Eigenvector)> {
    let scale = gram.trace();
    let start_norm = start.norm();
    if !(scale.is_finite() && scale > 0.0 && start_norm.is_finite() && start_norm > 0.0) {
        return None;
    }
    let margin = CERTIFICATE_MARGIN * scale;
    let tolerance = RESIDUAL_TOLERANCE * scale;
    let factor_below = |shift: f64| {
        let mut shifted = *gram;
        for i in 0..7 {
            shifted[(i, i)] -= shift;
        }
        Cholesky::new(shifted)
    };
    // Just under last block's λ_min, or under zero when λ_min fell by more than 1 %.
    let mut shift = 0.99 * previous.max(0.0) - margin;
    let mut factor = match factor_below(shift) {
        Some(f) => f,
        None => {
            shift = -margin;
            factor_below(shift)?
        }
    };
    let mut x = start / start_norm;
    for _ in 0..MAX_ITERATIONS {
        factor.solve_mut(&mut x);
        let norm = x.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        x /= norm;
        let ax = gram * x;
        let mu = x.dot(&ax);
        let residual = (ax - x * mu).norm();
        if residual <= tolerance {
            // Some eigenvalue lies within the residual of μ; none lies below a shift whose factorisation
            // succeeded. μ is the smallest if that holds just under μ.
            let certified = mu - margin <= shift || factor_below(mu - margin).is_some();
            return certified.then_some((mu, x));
        }
        // An eigenvalue lies within `residual` of μ: shift up to just below it where that still factors.
        let closer = mu - 2.0 * residual - margin;
        if closer > shift
            && let Some(f) = factor_below(closer)
        {
            factor = f;
            shift = closer;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Q diag(values) Qᵀ for a fixed orthogonal Q (from a QR of a deterministic matrix), and Q.
    fn with_eigenvalues(values: [f64; 7]) -> (Gram, SMatrix<f64, 7, 7>) {
        let mut uniform = crate::sim::uniform_sequence(0x9e37_79b9_7f4a_7c15);
        let q = Gram::from_fn(|_, _| uniform() - 0.5).qr().q();
        let d = Gram::from_diagonal(&SVector::from(values));
        (q * d * q.transpose(), q)
    }

    #[test]
    fn a_close_start_converges_to_the_full_solve() {
        let (gram, q) = with_eigenvalues([0.3, 0.9, 2.0, 5.0, 11.0, 40.0, 300.0]);
        let start = q.column(0) + Eigenvector::repeat(1e-3);
        let expected = full_solve(&gram).0;
        let found = inverse_iteration(&gram, &start, 0.29).expect("converges");
        assert!(
            (found.0 - expected).abs() < 1e-12 * gram.trace(),
            "{found:?} against {expected}"
        );
        assert!((found.1.dot(&q.column(0)).abs() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_start_on_the_second_eigenvector_is_refused_by_the_certificate() {
        // λ₁ and λ₂ 0.1 % apart and the start exactly on v₂: the iteration settles on λ₂ at once, and only
        // the factorisation just under it shows that λ₁ lies below.
        let (gram, q) = with_eigenvalues([1.0, 1.001, 3.0, 4.0, 9.0, 20.0, 50.0]);
        let start = q.column(1).into_owned();
        assert!(inverse_iteration(&gram, &start, 1.001).is_none());
        let (value, _) = smallest_eigenpair(&gram, &start, 1.001);
        assert!((value - 1.0).abs() < 1e-12, "{value}");
    }

    #[test]
    fn singular_and_degenerate_matrices_give_zero() {
        // Three columns that never move (two zero eigenvalues), as on flat ground.
        let (gram, q) = with_eigenvalues([0.0, 0.0, 2.0, 5.0, 5.0, 40.0, 300.0]);
        let start = q.column(2) + q.column(0) * 1e-2;
        let (value, _) = smallest_eigenpair(&gram, &start, 2.0);
        assert!(value.abs() < 1e-12 * gram.trace(), "{value}");
        assert_eq!(smallest_eigenpair(&Gram::zeros(), &start, 0.0).0, 0.0);
    }

    #[test]
    fn no_start_or_a_non_finite_matrix_takes_the_full_solve() {
        let (gram, _) = with_eigenvalues([0.5, 0.9, 2.0, 5.0, 11.0, 40.0, 300.0]);
        assert!(inverse_iteration(&gram, &Eigenvector::zeros(), 0.0).is_none());
        let mut broken = gram;
        broken[(3, 3)] = f64::NAN;
        assert!(inverse_iteration(&broken, &Eigenvector::repeat(1.0), 0.5).is_none());
    }
}
