//! A parameter outside its valid range, named by its dotted scenario path, with its value as the user would
//! write it and what is allowed: the one error every check of a plant, a gain or an option returns, so that a
//! file, a `--set`, a slider and a link all get the same words.

use crate::text::{clip, number};

/// A parameter that is outside its valid range.
///
/// `field` is the dotted scenario path (`robot.mass`), so the same message serves a file, a `--set` and a slider.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {allowed}")]
pub struct ParamError {
    /// Dotted path of the offending field, as in a scenario file (`terrain.slope`).
    pub field: String,
    /// The offending value, as the user would write it.
    pub value: String,
    /// What is allowed instead, in words with units.
    pub allowed: String,
}

impl ParamError {
    /// Builds an error for `field` holding `value`, with the rule `allowed`.
    pub fn new(
        field: impl Into<String>,
        value: impl ValueText,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: clip(&value.value_text()),
            allowed: allowed.into(),
        }
    }
}

/// A value as a message shows it: numbers compact (`1e-300`, `0.25`, `3`), text as given.
pub trait ValueText {
    /// The text.
    fn value_text(&self) -> String;
}

impl ValueText for f64 {
    fn value_text(&self) -> String {
        number(*self)
    }
}

impl ValueText for f32 {
    fn value_text(&self) -> String {
        number(f64::from(*self))
    }
}

impl ValueText for u32 {
    fn value_text(&self) -> String {
        self.to_string()
    }
}

impl ValueText for u64 {
    fn value_text(&self) -> String {
        self.to_string()
    }
}

impl ValueText for &str {
    fn value_text(&self) -> String {
        (*self).to_string()
    }
}

impl ValueText for String {
    fn value_text(&self) -> String {
        self.clone()
    }
}
