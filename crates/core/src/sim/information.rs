//! How much the trajectory tells the controller about θ: λ_min of ∫_{t−T}^{t} YᵀY dt over a sliding window.
//! A zero means some direction of θ is invisible (the estimates cannot converge along it); a large value
//! means every parameter is excited.
//!
//! The window is kept as 200 block sums of YᵀY·dt, so its memory does not depend on dt; λ_min is refreshed
//! each time a block completes (every T/200, 50 ms for the 10 s window), from the last block's eigenvector
//! (`smallest_eigenvalue`), which keeps its cost per step small.

use super::regressor::{Regressor, XY_ROW_COLUMNS, YAW_ROW_COLUMNS, in_support};
use super::smallest_eigenvalue::{Eigenvector, Gram, smallest_eigenpair};

/// The window length T, s.
pub const WINDOW_S: f64 = 10.0;
/// Number of blocks the window is made of.
const BLOCKS: usize = 200;

/// The sliding information window of one simulation.
#[derive(Debug, Clone)]
pub struct InformationWindow {
    dt_s: f64,
    /// Steps per block.
    block_steps: u64,
    /// Completed blocks, oldest first from `head` (a ring).
    blocks: Vec<Gram>,
    head: usize,
    /// The block being filled and its step count.
    partial: Gram,
    partial_steps: u64,
    /// Σ of the completed blocks in the ring.
    sum: Gram,
    /// Steps covered by the completed blocks.
    covered_steps: u64,
    /// Window length in steps.
    window_steps: u64,
    lambda_min: f64,
    /// The eigenvector of `lambda_min` (zero before the first block), where the next solve starts.
    eigenvector: Eigenvector,
}

impl InformationWindow {
    /// An empty window for steps of `dt_s`.
    pub fn new(dt_s: f64) -> Self {
        // Capped so that absurdly small steps (still valid) cannot overflow the step arithmetic.
        let window_steps = ((WINDOW_S / dt_s).round().min(1e15) as u64).max(1);
        let block_steps = window_steps.div_ceil(BLOCKS as u64).max(1);
        Self {
            dt_s,
            block_steps,
            blocks: Vec::new(),
            head: 0,
            partial: Gram::zeros(),
            partial_steps: 0,
            sum: Gram::zeros(),
            covered_steps: 0,
            window_steps: block_steps.saturating_mul(window_steps.div_ceil(block_steps)),
            lambda_min: 0.0,
            eigenvector: Eigenvector::zeros(),
        }
    }

    /// Forgets everything (a reset or a jump in time).
    pub fn clear(&mut self) {
        *self = Self::new(self.dt_s);
    }

    /// Adds one step's regressor, which is zero outside the columns of
    /// [`XY_ROW_COLUMNS`] and [`YAW_ROW_COLUMNS`], as every variant's is.
    #[inline]
    pub fn push(&mut self, y: &Regressor) {
        debug_assert!(
            (0..3).all(|r| (0..7).all(|c| in_support(r, c) || y[(r, c)] == 0.0)),
            "a regressor non-zero outside its support: {y}"
        );
        // The upper triangle of YᵀY only (the Gram is symmetric), without dt: a block is mirrored and scaled
        // once, when it completes. Products with an entry outside Y's support (an exact 0) are left out; the
        // others are added in the same order, so the sums are the same to the bit.
        let ys = y.as_slice();
        let partial = self.partial.as_mut_slice();
        let both_rows =
            |a: usize, b: usize| YAW_ROW_COLUMNS.contains(&a) && YAW_ROW_COLUMNS.contains(&b);
        for (ib, &b) in XY_ROW_COLUMNS.iter().enumerate() {
            for &a in &XY_ROW_COLUMNS[..=ib] {
                let mut sum = ys[3 * a] * ys[3 * b] + ys[3 * a + 1] * ys[3 * b + 1];
                if both_rows(a, b) {
                    sum += ys[3 * a + 2] * ys[3 * b + 2];
                }
                partial[7 * b + a] += sum;
            }
        }
        for (ib, &b) in YAW_ROW_COLUMNS.iter().enumerate() {
            for &a in &YAW_ROW_COLUMNS[..=ib] {
                if !(XY_ROW_COLUMNS.contains(&a) && XY_ROW_COLUMNS.contains(&b)) {
                    partial[7 * b + a] += ys[3 * a + 2] * ys[3 * b + 2];
                }
            }
        }
        self.partial_steps += 1;
        if self.partial_steps < self.block_steps {
            return;
        }
        let mut block = std::mem::replace(&mut self.partial, Gram::zeros());
        block.fill_lower_triangle_with_upper_triangle();
        block *= self.dt_s;
        self.partial_steps = 0;
        let capacity = (self.window_steps / self.block_steps) as usize;
        if self.blocks.len() < capacity {
            self.blocks.push(block);
            self.sum += block;
            self.covered_steps += self.block_steps;
        } else {
            self.sum += block - self.blocks[self.head];
            self.blocks[self.head] = block;
            self.head = (self.head + 1) % capacity;
            if self.head == 0 {
                // Re-add from scratch once per window so that rounding does not accumulate.
                self.sum = self.blocks.iter().sum();
            }
        }
        let (smallest, eigenvector) =
            smallest_eigenpair(&self.sum, &self.eigenvector, self.lambda_min);
        self.eigenvector = eigenvector;
        // YᵀY is positive semi-definite: a negative eigenvalue is rounding.
        self.lambda_min = smallest.max(0.0);
    }

    /// λ_min of the window at the last completed block (over what has been seen when shorter than T).
    pub fn lambda_min(&self) -> f64 {
        self.lambda_min
    }

    /// Whether the window spans its whole length T.
    pub fn is_full(&self) -> bool {
        self.covered_steps >= self.window_steps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regressor with a single 1 in column `j` (in the first row where Y's column `j` can be non-zero).
    fn unit(j: usize) -> Regressor {
        let mut y = Regressor::zeros();
        let row = (0..3)
            .find(|&r| in_support(r, j))
            .expect("every column has a row");
        y[(row, j)] = 1.0;
        y
    }

    #[test]
    fn cycling_through_the_columns_gives_t_over_7_and_a_missing_column_gives_zero() {
        let mut window = InformationWindow::new(0.001);
        for k in 0..20_000 {
            window.push(&unit(k % 7));
        }
        assert!(window.is_full());
        // YᵀY summed over the window is diagonal with about T/7 in each entry (10,000 steps over 7 columns).
        let lambda = window.lambda_min();
        assert!((lambda - WINDOW_S / 7.0).abs() < 2e-3, "{lambda}");
        for k in 0..10_000 {
            window.push(&unit(1 + k % 6));
        }
        assert_eq!(window.lambda_min(), 0.0, "column 0 has left the window");
    }

    #[test]
    fn the_window_equals_the_gram_summed_directly() {
        // Regressors that change from step to step (deterministic), 3 s at 1 ms.
        let mut uniform = crate::sim::uniform_sequence(0x2545_f491_4f6c_dd1d);
        let mut next = move || uniform() - 0.5;
        let dt = 0.001;
        let mut window = InformationWindow::new(dt);
        let mut direct = Gram::zeros();
        for _ in 0..3000 {
            let y = Regressor::from_fn(|r, c| if in_support(r, c) { next() } else { 0.0 });
            window.push(&y);
            direct += y.transpose() * y * dt;
        }
        let expected = nalgebra::SymmetricEigen::new(direct)
            .eigenvalues
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let lambda = window.lambda_min();
        assert!(
            expected > 0.1,
            "the regressors excite every direction: {expected}"
        );
        assert!(
            (lambda - expected).abs() < 1e-12 * expected.max(1.0),
            "{lambda} vs {expected}"
        );
    }

    #[test]
    fn a_tiny_step_does_not_overflow() {
        let mut window = InformationWindow::new(1e-200);
        window.push(&unit(0));
        assert!(!window.is_full());
    }
}
