//! Classical fourth-order Runge–Kutta at a fixed step.

use nalgebra::SVector;

/// Where in the step a stage is evaluated: the caller knows the times (t + dt/2, t + dt) and can prepare
/// anything that depends only on time (the reference) once per time rather than once per stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StageTime {
    /// t + dt/2 (stages 2 and 3).
    Mid,
    /// t + dt (stage 4).
    End,
}

/// One RK4 step of ẋ = f(·, x) from x with step `dt`, given k1 = f(t, x) already evaluated (the caller
/// caches it, because it is also the state's output at t). Returns x(t + dt).
#[inline]
pub fn rk4_step<const N: usize>(
    mut f: impl FnMut(StageTime, &SVector<f64, N>) -> SVector<f64, N>,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let half = 0.5 * dt;
    let k2 = f(StageTime::Mid, &(x + k1 * half));
    let k3 = f(StageTime::Mid, &(x + k2 * half));
    let k4 = f(StageTime::End, &(x + k3 * dt));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn harmonic_oscillator_is_fourth_order() {
        // ẍ = −x: error after a fixed time must shrink ~16× when dt halves.
        let f = |x: &Vector2<f64>| Vector2::new(x.y, -x.x);
        let error = |dt: f64| {
            let steps = (2.0 / dt).round() as usize;
            let mut x = Vector2::new(1.0, 0.0);
            for _ in 0..steps {
                let k1 = f(&x);
                x = rk4_step(|_, x| f(x), &x, &k1, dt);
            }
            (x.x - 2.0_f64.cos()).abs()
        };
        let ratio = error(0.02) / error(0.01);
        assert!((14.0..18.0).contains(&ratio), "convergence ratio {ratio}");
    }
}
