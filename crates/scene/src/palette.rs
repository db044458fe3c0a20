//! The colours that name things, shared by the figures and the live plots so that wheel 2 or θ̂5 has one
//! colour everywhere: sRGB bytes (matplotlib's "tab10" order), converted by each drawing library.

/// An sRGB colour, one byte per channel.
pub type Srgb8 = [u8; 3];

const BLUE: Srgb8 = [31, 119, 180];
const ORANGE: Srgb8 = [255, 127, 14];
const GREEN: Srgb8 = [44, 160, 44];
const RED: Srgb8 = [214, 39, 40];
const PURPLE: Srgb8 = [148, 103, 189];
const BROWN: Srgb8 = [140, 86, 75];
const PINK: Srgb8 = [227, 119, 194];

/// x, y, φ (positions, references and errors).
pub const AXES: [Srgb8; 3] = [BLUE, RED, GREEN];
/// Wheels 1 to 4 (front-right, front-left, rear-left, rear-right).
pub const WHEELS: [Srgb8; 4] = [BLUE, ORANGE, GREEN, RED];
/// θ1 to θ7 (and their estimates).
pub const PARAMETERS: [Srgb8; 7] = [BLUE, ORANGE, GREEN, RED, PURPLE, BROWN, PINK];
/// The Lyapunov function V.
pub const LYAPUNOV: Srgb8 = PURPLE;
/// The non-adaptive baseline drawn beside the MRAC run.
pub const BASELINE: Srgb8 = [120, 120, 120];
/// Guide lines across a plot (a threshold such as ρ = 1 or ±5 cm).
pub const GUIDE: Srgb8 = [200, 40, 40];
