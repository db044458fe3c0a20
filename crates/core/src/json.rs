//! Numbers in this tool's JSON files read back: serde_json writes a NaN or an infinity as `null`, so a typed
//! reader takes `null` for a number as NaN (the bytes then round-trip; the sign of an infinity does not).

use serde::{Deserialize, Deserializer};

/// A number, or `null` as NaN.
///
/// # Errors
/// Anything but a number or `null`.
pub fn f64_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// An array of numbers, each `null` as NaN.
///
/// # Errors
/// Anything but an array of `N` numbers or `null`s.
pub fn f64s_or_nan<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    let values: Vec<Option<f64>> = Vec::deserialize(d)?;
    let n = values.len();
    let values: Vec<f64> = values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect();
    values
        .try_into()
        .map_err(|_| serde::de::Error::invalid_length(n, &format!("{N} numbers").as_str()))
}
