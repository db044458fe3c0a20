//! The adaptive integrator: Dormand–Prince 5(4) with error control and dense output, the published method
//! (Hairer, Nørsett and Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., II.4–II.6 and the
//! `DOPRI5` code: its tableau, its error norm, its step-size control with Lund stabilisation, and its
//! fourth-order continuous extension). Not taken from a crate: the `differential-equations` crate's
//! Dormand–Prince, driven the same way, interpolated between substeps with a cubic Hermite polynomial only (its
//! dense-output coefficients are stored in a row its stepper never reads), which cost 34× in accuracy here;
//! docs/upstream/differential-equations-dopri5-dense-output.md has the measurement and the fix.
//!
//! Substeps are as long as the tolerance allows, across several steps of `sim.dt`; the state at each step of
//! dt (the grid the samples, events, λ_min's window and the metrics read) comes from the dense output of the
//! substep that covers it. Substeps stop exactly at the next event's time and at the run's end; the
//! projection box clamps θ̂ after each substep. A checkpoint keeps a [`Resume`]: the substep that covers
//! it, which restoring takes again, so that the run continues bit for bit.

use nalgebra::SVector;

/// How the closed loop is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical RK4, one step of dt (the default; its output never changes).
    Rk4,
    /// Dormand–Prince 5(4): substeps whose estimated local error, measured in each state component against
    /// `atol + rtol·|x|` (in that component's unit: m, rad, m/s, rad/s, θ̂'s units), has an RMS of at most 1.
    Dopri5 {
        /// Relative tolerance (dimensionless).
        rtol: f64,
        /// Absolute tolerance, in each state component's unit.
        atol: f64,
    },
}

/// The relative tolerance a scenario gets when it names `dopri5` without one.
pub const DEFAULT_RTOL: f64 = 1e-8;
/// The absolute tolerance a scenario gets when it names `dopri5` without one.
pub const DEFAULT_ATOL: f64 = 1e-10;
/// The tolerances a scenario may ask for: tighter than 1e-14 is below the rounding of the state's sums, looser
/// than 1e-2 is no longer a solution.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-14, 1e-2);
/// The longest substep, s: the dense output is a polynomial over the substep, and a substep past the run's end
/// is work thrown away.
pub const MAX_SUBSTEP_S: f64 = 1.0;
/// Most substeps (accepted or rejected) in one step of dt before the run is called stalled.
pub const MAX_SUBSTEPS_PER_STEP: u64 = 100_000;

/// What the integration cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Work {
    /// Substeps accepted (RK4: steps).
    pub accepted: u64,
    /// Substeps rejected (tried again shorter).
    pub rejected: u64,
    /// Right-hand sides evaluated by the integrator (the evaluation of each step's outputs aside).
    pub evaluations: u64,
}

impl std::ops::AddAssign for Work {
    fn add_assign(&mut self, other: Self) {
        self.accepted += other.accepted;
        self.rejected += other.rejected;
        self.evaluations += other.evaluations;
    }
}

/// The substeps could not go on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stalled {
    /// Simulated time the substeps stopped at, s.
    pub t_s: f64,
    /// The substep last tried, s.
    pub substep_s: f64,
}

// The Dormand–Prince 5(4) tableau (Hairer, Nørsett and Wanner, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// The fifth-order solution minus the embedded fourth-order one.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// The continuous extension's fourth-order term (the DOPRI5 code's d1…d7).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;
// Step-size control, as the DOPRI5 code's defaults: safety factor, the bounds of the factor h_new / h, and
// the Lund stabilisation's β.
const SAFETY: f64 = 0.9;
const MOST_SHRINK: f64 = 0.2;
const MOST_GROWTH: f64 = 10.0;
const BETA: f64 = 0.04;
const EXPONENT: f64 = 0.2 - BETA * 0.75;

/// A right-hand side the method integrates, with the map applied after each accepted substep.
pub trait System<const N: usize> {
    /// ẋ = f(t, x).
    fn f(&self, t_s: f64, x: &SVector<f64, N>) -> SVector<f64, N>;
    /// The state after an accepted substep changed by a map (the closed loop's projection box), when it
    /// changes it.
    fn clamped(&self, x: &SVector<f64, N>) -> Option<SVector<f64, N>>;
}

/// The dense output of one accepted substep: x(t0 + θh) for θ in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Continuous<const N: usize> {
    t0_s: f64,
    h_s: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> Continuous<N> {
    fn at(&self, t_s: f64) -> SVector<f64, N> {
        let theta = (t_s - self.t0_s) / self.h_s;
        let theta1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.r;
        r1 + (r2 + (r3 + (r4 + r5 * theta1) * theta) * theta1) * theta
    }
}

/// Where a Dormand–Prince integration is between substeps: everything the next substep depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point<const N: usize> {
    t_s: f64,
    x: SVector<f64, N>,
    /// f(t, x): the first stage of the next substep (and the last of the one before).
    k1: SVector<f64, N>,
    /// The substep to try next, s.
    h_s: f64,
    /// The previous accepted substep's error norm (the Lund stabilisation's memory).
    error_before: f64,
    /// Whether the last try was rejected (the next accepted one then does not grow).
    rejected: bool,
    tolerances: (f64, f64),
}

/// How to take again the accepted substep that covers a checkpoint: where it began, the length it was
/// tried at, and the proposal it was cut from when it landed on a stop. Taking it again gives the same bits,
/// so a restored run goes on as it went; one value serves every grid point the substep covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resume<const N: usize> {
    from: Point<N>,
    tried_h_s: f64,
    cut_from_s: Option<f64>,
}

/// A Dormand–Prince integration under way: where it is, and the dense output of the substep that brought it
/// there.
#[derive(Debug, Clone, PartialEq)]
pub struct Dense<const N: usize> {
    at: Point<N>,
    last: Option<Continuous<N>>,
    covering: Option<Resume<N>>,
}

impl<const N: usize> Dense<N> {
    /// Starts at (`t_s`, `x`), the first substep tried being `h_s`.
    pub fn start(
        system: &impl System<N>,
        tolerances: (f64, f64),
        t_s: f64,
        x: &SVector<f64, N>,
        h_s: f64,
        work: &mut Work,
    ) -> Self {
        work.evaluations += 1;
        Self {
            at: Point {
                t_s,
                x: *x,
                k1: system.f(t_s, x),
                h_s: h_s.clamp(1e-12, MAX_SUBSTEP_S),
                error_before: 1e-4,
                rejected: false,
                tolerances,
            },
            last: None,
            covering: None,
        }
    }

    /// The integration as it was after the substep `resume` describes, that substep taken again; `None` if
    /// it is not accepted again (it was, so this would mean a different closed loop).
    pub fn resume(system: &impl System<N>, resume: &Resume<N>, work: &mut Work) -> Option<Self> {
        let mut dense = Self {
            at: resume.from,
            last: None,
            covering: None,
        };
        dense
            .substep(system, resume.tried_h_s, resume.cut_from_s, work)
            .then_some(dense)
    }

    /// The time the integration has reached, s.
    pub fn t_s(&self) -> f64 {
        self.at.t_s
    }

    /// The substep to try next, s.
    pub fn h_s(&self) -> f64 {
        self.at.h_s
    }

    /// How to come back to this point of the integration (`None` before its first substep: a start from the
    /// state there is the same).
    pub fn resumption(&self) -> Option<Resume<N>> {
        self.covering
    }

    /// One try of a substep of length `h` (cut from the proposal `cut_from_s` when it lands on a stop);
    /// whether it was accepted.
    fn substep(
        &mut self,
        system: &impl System<N>,
        h: f64,
        cut_from_s: Option<f64>,
        work: &mut Work,
    ) -> bool {
        let from = self.at;
        let Point { t_s: t, x, k1, .. } = from;
        let k2 = system.f(t + C2 * h, &(x + k1 * (h * A21)));
        let k3 = system.f(t + C3 * h, &(x + (k1 * A31 + k2 * A32) * h));
        let k4 = system.f(t + C4 * h, &(x + (k1 * A41 + k2 * A42 + k3 * A43) * h));
        let k5 = system.f(
            t + C5 * h,
            &(x + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        );
        let t_new = t + h;
        let k6 = system.f(
            t_new,
            &(x + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        );
        let x_new = x + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
        let k7 = system.f(t_new, &x_new);
        work.evaluations += 6;
        let estimate = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let (rtol, atol) = from.tolerances;
        let mut sum = 0.0;
        for i in 0..x.len() {
            let scale = atol + rtol * x[i].abs().max(x_new[i].abs());
            let e = estimate[i] / scale;
            sum += e * e;
        }
        let error = (sum / x.len() as f64).sqrt();
        // A non-finite error (a state gone non-finite) is a rejection that shrinks the substep the most.
        let accepted = error <= 1.0; // false for a NaN error too
        if !accepted {
            let shrink = if error.is_finite() {
                1.0_f64
                    .min(SAFETY / libm::pow(error, EXPONENT))
                    .max(MOST_SHRINK)
            } else {
                MOST_SHRINK
            };
            self.at.h_s = h * shrink;
            self.at.rejected = true;
            work.rejected += 1;
            return false;
        }
        work.accepted += 1;
        let growth = (SAFETY * libm::pow(from.error_before, BETA) / libm::pow(error, EXPONENT))
            .clamp(MOST_SHRINK, MOST_GROWTH);
        let mut h_next = (h * growth).min(MAX_SUBSTEP_S);
        if from.rejected {
            h_next = h_next.min(h);
        }
        // A substep cut short to land on a stop: the next one tries at least the length proposed before.
        if let Some(proposal) = cut_from_s {
            h_next = h_next.max(proposal);
        }
        let diff = x_new - x;
        let bspl = k1 * h - diff;
        self.last = Some(Continuous {
            t0_s: t,
            h_s: h,
            r: [
                x,
                diff,
                bspl,
                diff - k7 * h - bspl,
                (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
            ],
        });
        self.covering = Some(Resume {
            from,
            tried_h_s: h,
            cut_from_s,
        });
        let (x_end, k1_end) = match system.clamped(&x_new) {
            Some(clamped) => {
                work.evaluations += 1;
                (clamped, system.f(t_new, &clamped))
            }
            None => (x_new, k7),
        };
        self.at = Point {
            t_s: t_new,
            x: x_end,
            k1: k1_end,
            h_s: h_next,
            error_before: error.max(1e-4),
            rejected: false,
            tolerances: from.tolerances,
        };
        true
    }

    /// Integrates until `t_s` is covered, never past `stop_s` (an event's time or the run's end), and returns
    /// the state at `t_s` (`t_s` ≤ `stop_s`).
    ///
    /// # Errors
    /// [`Stalled`] when [`MAX_SUBSTEPS_PER_STEP`] tries do not reach `t_s` (or the substep shrinks to
    /// nothing: a state gone non-finite rejects every one).
    pub fn advance_to(
        &mut self,
        system: &impl System<N>,
        t_s: f64,
        stop_s: Option<f64>,
        work: &mut Work,
    ) -> Result<SVector<f64, N>, Stalled> {
        // A substep that lands on a stop sums t + (stop − t), which may miss it by a rounding.
        let slack_s = 1e-12 * t_s.abs().max(1.0);
        let mut tries = 0;
        while self.at.t_s < t_s - slack_s {
            tries += 1;
            if tries > MAX_SUBSTEPS_PER_STEP || self.at.h_s < slack_s * 1e-3 {
                return Err(Stalled {
                    t_s: self.at.t_s,
                    substep_s: self.at.h_s,
                });
            }
            let proposal = self.at.h_s;
            let remaining = stop_s.map(|stop| stop - self.at.t_s);
            // A substep that would pass the stop, or nearly reach it, lands on it exactly.
            match remaining.filter(|&r| proposal * 1.01 >= r) {
                Some(r) => self.substep(system, r, Some(proposal), work),
                None => self.substep(system, proposal, None, work),
            };
        }
        match &self.last {
            Some(last) if self.at.t_s > t_s + slack_s => Ok(last.at(t_s)),
            _ => Ok(self.at.x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type State = SVector<f64, 13>;

    /// The tableau's order conditions that a typo would break: rows sum to c, both solutions to 1, and the
    /// error weights to 0.
    #[test]
    fn the_tableau_is_consistent() {
        let rows = [
            (A21, C2),
            (A31 + A32, C3),
            (A41 + A42 + A43, C4),
            (A51 + A52 + A53 + A54, C5),
            (A61 + A62 + A63 + A64 + A65, 1.0),
            (A71 + A73 + A74 + A75 + A76, 1.0),
        ];
        for (sum, c) in rows {
            assert!((sum - c).abs() < 1e-14, "{sum} vs {c}");
        }
        assert!((E1 + E3 + E4 + E5 + E6 + E7).abs() < 1e-15);
        // b·c = 1/2, b·c² = 1/3, b·c³ = 1/4, b·c⁴ = 1/5 (fifth order's quadrature conditions).
        let b = [A71, 0.0, A73, A74, A75, A76, 0.0];
        let c = [0.0, C2, C3, C4, C5, 1.0, 1.0];
        for power in 1..=4 {
            let sum: f64 = b.iter().zip(c).map(|(b, c)| b * c.powi(power)).sum();
            assert!(
                (sum - 1.0 / f64::from(power + 1)).abs() < 1e-14,
                "power {power}: {sum}"
            );
        }
        // The continuous extension adds nothing at θ = 0 or 1: its weights sum to 0.
        assert!((D1 + D3 + D4 + D5 + D6 + D7).abs() < 1e-12);
    }

    /// ẍ = −x in the first two components (the rest still): an exact solution to measure against.
    struct Oscillator;
    impl System<13> for Oscillator {
        fn f(&self, _t_s: f64, x: &State) -> State {
            let mut d = State::zeros();
            d[0] = x[1];
            d[1] = -x[0];
            d
        }
        fn clamped(&self, _x: &State) -> Option<State> {
            None
        }
    }

    /// The largest error over 0…10 s sampled every 0.01 s (from the dense output) and the work, at `rtol`.
    fn oscillator(rtol: f64) -> (f64, Work) {
        let mut x0 = State::zeros();
        x0[0] = 1.0;
        let mut work = Work::default();
        let mut dense = Dense::start(&Oscillator, (rtol, rtol * 1e-3), 0.0, &x0, 0.01, &mut work);
        let mut worst = 0.0_f64;
        for k in 1..=1000 {
            let t = f64::from(k) * 0.01;
            let x = dense
                .advance_to(&Oscillator, t, Some(10.0), &mut work)
                .unwrap_or_else(|e| panic!("stalled: {e:?}"));
            worst = worst
                .max((x[0] - t.cos()).abs())
                .max((x[1] + t.sin()).abs());
        }
        (worst, work)
    }

    #[test]
    fn the_error_follows_the_tolerance_and_the_work_its_fifth_root() {
        let (loose, loose_work) = oscillator(1e-5);
        let (tight, tight_work) = oscillator(1e-10);
        assert!(loose < 1e-4 && tight < 1e-9, "errors {loose:e}, {tight:e}");
        assert!(tight < loose / 1e3, "{loose:e} -> {tight:e}");
        // Fifth order: 10⁵ times tighter costs about 10^(5/5) = 10× the substeps (not 10⁵×, as a first-order
        // method would, nor 10^(5/4) ≈ 18×, as a fourth-order one).
        let ratio = tight_work.accepted as f64 / loose_work.accepted as f64;
        assert!(
            (6.0..16.0).contains(&ratio),
            "{loose_work:?} -> {tight_work:?}"
        );
        // Substeps far longer than the 0.01 s samples: the samples come from the dense output.
        assert!(loose_work.accepted < 100, "{loose_work:?}");
    }
}
