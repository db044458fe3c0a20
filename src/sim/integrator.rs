//! Classical fourth-order Runge–Kutta at a fixed step.

use nalgebra::SVector;

/// One RK4 step of ẋ = f(t, x) from (t, x) with step `dt`, given k1 = f(t, x) already evaluated (the caller
/// caches it, because it is also the state's output at t). Returns x(t + dt).
pub fn rk4_step<const N: usize>(
    mut f: impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let half = 0.5 * dt;
    let k2 = f(t + half, &(x + k1 * half));
    let k3 = f(t + half, &(x + k2 * half));
    let k4 = f(t + dt, &(x + k3 * dt));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn harmonic_oscillator_is_fourth_order() {
        // ẍ = −x: error after a fixed time must shrink ~16× when dt halves.
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x.y, -x.x);
        let error = |dt: f64| {
            let steps = (2.0 / dt).round() as usize;
            let mut x = Vector2::new(1.0, 0.0);
            for k in 0..steps {
                let t = k as f64 * dt;
                let k1 = f(t, &x);
                x = rk4_step(f, t, &x, &k1, dt);
            }
            (x.x - 2.0_f64.cos()).abs()
        };
        let ratio = error(0.02) / error(0.01);
        assert!((14.0..18.0).contains(&ratio), "convergence ratio {ratio}");
    }
}
