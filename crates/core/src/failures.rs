//! Errors that belong to no one module, so that any module can return them without depending on the exit
//! status's rules (`mecanum_mrac::exit` classifies them): options that cannot work together, a robot that diverged.

/// Input the user can correct that no other error type describes (an option's combination, a flag's value):
/// [`ExitClass::Invalid`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// A robot diverged: [`ExitClass::Diverged`]. The message says which, when, and what was written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct Diverged(pub String);
