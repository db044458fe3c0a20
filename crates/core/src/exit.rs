//! The class of end a run came to, which the command line maps to its exit status (`mecanum-mrac --help`
//! lists the numbers).

/// What kind of end a run came to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExitClass {
    /// A file-system operation failed while working (disk full, permission denied, read-only), or something
    /// else went wrong that the user's input did not cause: 1.
    Failure,
    /// Input the user can correct: an option, a scenario field, an output path of the wrong kind, an input
    /// file that is missing or not this tool's; always found before any work: 2.
    Invalid,
    /// A robot diverged; what was computed up to then is written: 3.
    Diverged,
    /// A signal ended the run: 128 + its number.
    Signal(i32),
    /// Standard output's reader went away (`| head`): 141, as a shell reports SIGPIPE, with no message.
    ClosedStdout,
}

impl ExitClass {
    /// The process's exit status.
    pub fn code(self) -> u8 {
        match self {
            Self::Failure => 1,
            Self::Invalid => 2,
            Self::Diverged => 3,
            Self::Signal(n) => u8::try_from(128 + n).unwrap_or(1),
            Self::ClosedStdout => 141,
        }
    }

    /// Whether the run ends without a message (the reader of its output is gone).
    pub fn is_silent(self) -> bool {
        self == Self::ClosedStdout
    }
}

/// An error that knows its [`ExitClass`]. Every error a command can return implements it where the error is
/// defined, so a new error type cannot fall into "failure" unnoticed: the command line accepts only errors
/// that implement it (`mecanum_mrac::exit::CliError`).
pub trait Classify {
    /// The class of end this error brings a run to.
    fn exit_class(&self) -> ExitClass;
}

impl Classify for crate::scenario::ScenarioError {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Invalid
    }
}

impl Classify for crate::sim::ParamError {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Invalid
    }
}

impl Classify for crate::failures::UsageError {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Invalid
    }
}

impl Classify for crate::failures::Diverged {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Diverged
    }
}

impl Classify for crate::sweep::SweepError {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Invalid
    }
}

impl Classify for crate::input::InputError {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Invalid
    }
}

impl Classify for crate::recording::read::McapError {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Invalid
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Classify for crate::recording::file::ReadError {
    fn exit_class(&self) -> ExitClass {
        ExitClass::Invalid
    }
}
