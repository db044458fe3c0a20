//! The sines and cosines the simulation's state depends on, from the `libm` crate on every platform. The
//! standard library's come from the system's C library on the desktop and from Rust's port of musl's libm
//! in the browser; the two differ in the last bit now and then, and a recording replays bit for bit in the
//! page only where both compute the same numbers.

/// sin x and cos x.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}
