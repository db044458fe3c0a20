//! The exit status, decided where each error arises: every error type says its class
//! ([`mecanum_core::exit::Classify`], implemented beside the type), a command's error carries that class from
//! the moment it is made ([`CliError`], as cargo's `CliError { exit_code }`), and [`ExitClass::code`] maps the
//! classes to numbers in one place (`mecanum-mrac --help` lists them). An error type without a class cannot
//! reach the command line: `?` on it does not compile.

pub use mecanum_core::exit::{Classify, ExitClass};
pub use mecanum_core::failures::{Diverged, UsageError};

/// A command's error: what went wrong, and the class of end it brings the run to.
#[derive(Debug)]
pub struct CliError {
    /// The error, with its causes.
    pub error: Box<dyn std::error::Error + Send + Sync + 'static>,
    /// Its class, taken from the error where it arose.
    pub class: ExitClass,
}

impl<E> From<E> for CliError
where
    E: Classify + std::error::Error + Send + Sync + 'static,
{
    fn from(error: E) -> Self {
        Self {
            class: error.exit_class(),
            error: Box::new(error),
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&mecanum_core::error_text(self.error.as_ref()))
    }
}

/// What every command returns.
pub type Outcome = Result<(), CliError>;

#[cfg(test)]
mod tests {
    use super::*;
    use mecanum_io::interrupt::Interrupted;
    use mecanum_io::output::OutputError;
    use mecanum_runs::sweep::runner::RunError;

    #[test]
    fn each_class_has_its_number_and_an_error_brings_its_class_with_it() {
        assert_eq!(ExitClass::Signal(2).code(), 130);
        assert_eq!(ExitClass::Signal(15).code(), 143);
        assert_eq!(ExitClass::Signal(1).code(), 129);
        let io = OutputError::io(
            std::path::Path::new("-"),
            std::io::Error::from(std::io::ErrorKind::BrokenPipe),
        );
        assert_eq!(CliError::from(io).class, ExitClass::ClosedStdout);
        assert_eq!(
            CliError::from(UsageError("x".into())).class,
            ExitClass::Invalid
        );
        // A wrapper takes its class from what it wraps: a sweep paused by Ctrl-C.
        let paused = RunError::Paused {
            signal: Interrupted { signal: 2 },
            done: 1,
            total: 2,
            partial: "p".into(),
        };
        let error = CliError::from(paused);
        assert_eq!(error.class.code(), 130);
        assert!(error.to_string().contains("--resume"), "{error}");
    }
}
