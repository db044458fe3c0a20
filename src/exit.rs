//! The exit status, decided in one place for every command and front end: each error class of the library
//! maps to one [`ExitClass`], and each class to one number (`mecanum-mrac --help` lists them).

pub use crate::failures::{Diverged, UsageError};
use crate::headless::RenderError;
use crate::interrupt::Interrupted;
use crate::output::OutputError;
use crate::output::video::VideoError;
use crate::scenario::ScenarioError;
use crate::sim::ParamError;
use crate::sweep::SweepError;
use crate::sweep::partial::PartialError;
use crate::sweep::runner::RunError;
use crate::viewer::error::ViewerError;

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

fn output_class(e: &OutputError) -> ExitClass {
    if e.is_closed_stdout() {
        ExitClass::ClosedStdout
    } else if e.is_usage() {
        ExitClass::Invalid
    } else {
        ExitClass::Failure
    }
}

fn video_class(e: &VideoError) -> ExitClass {
    match e {
        VideoError::Output(o) => output_class(o),
        e if e.is_usage() => ExitClass::Invalid,
        _ => ExitClass::Failure,
    }
}

/// The class of one error (not its causes), when it knows it.
fn own_class(e: &(dyn std::error::Error + 'static)) -> Option<ExitClass> {
    if let Some(e) = e.downcast_ref::<RenderError>() {
        return Some(match e {
            RenderError::Param(_) => ExitClass::Invalid,
            RenderError::Output(o) => output_class(o),
            RenderError::Video(v) => video_class(v),
            RenderError::Diverged(_) => ExitClass::Diverged,
            RenderError::Interrupted(i) => ExitClass::Signal(i.signal),
            _ => ExitClass::Failure,
        });
    }
    if let Some(e) = e.downcast_ref::<ViewerError>() {
        return Some(match e {
            ViewerError::Output(o) => output_class(o),
            ViewerError::Interrupted { signal, .. } => ExitClass::Signal(*signal),
            ViewerError::Diverged(_) => ExitClass::Diverged,
            _ => ExitClass::Failure,
        });
    }
    if let Some(e) = e.downcast_ref::<RunError>() {
        return Some(match e {
            RunError::Sweep(_) | RunError::Merge(_) => ExitClass::Invalid,
            RunError::Output(o) | RunError::Partial(PartialError::Output(o)) => output_class(o),
            RunError::Partial(_) => ExitClass::Invalid,
            RunError::Paused { signal, .. } | RunError::Interrupted(signal) => {
                ExitClass::Signal(signal.signal)
            }
            RunError::Figure(_) | RunError::Stopped { .. } => ExitClass::Failure,
        });
    }
    if let Some(e) = e.downcast_ref::<crate::simulate::SimulateError>() {
        use crate::simulate::SimulateError as S;
        return Some(match e {
            S::Param(_) | S::Usage(_) => ExitClass::Invalid,
            S::Output(o) => output_class(o),
            S::Interrupted(i) => ExitClass::Signal(i.signal),
            S::Json(_) | S::Recording(_) | S::Toml(_) => ExitClass::Failure,
        });
    }
    if let Some(e) = e.downcast_ref::<crate::figures::FiguresError>() {
        use crate::figures::FiguresError as F;
        return Some(match e {
            F::Usage(_) | F::Param(_) => ExitClass::Invalid,
            F::Output(o) | F::Figure(crate::figures::FigureError::Output(o)) => output_class(o),
            F::Interrupted(i) => ExitClass::Signal(i.signal),
            F::Figure(_) => ExitClass::Failure,
        });
    }
    if let Some(e) = e.downcast_ref::<crate::figures::FigureError>() {
        return Some(match e {
            crate::figures::FigureError::Output(o) => output_class(o),
            _ => ExitClass::Failure,
        });
    }
    if let Some(i) = e.downcast_ref::<Interrupted>() {
        return Some(ExitClass::Signal(i.signal));
    }
    if let Some(o) = e.downcast_ref::<OutputError>() {
        return Some(output_class(o));
    }
    if let Some(v) = e.downcast_ref::<VideoError>() {
        return Some(video_class(v));
    }
    if e.is::<Diverged>() {
        return Some(ExitClass::Diverged);
    }
    if e.is::<ScenarioError>()
        || e.is::<crate::recording::ReadError>()
        || e.is::<crate::viewer::replay::ReplayError>()
        || e.is::<ParamError>()
        || e.is::<SweepError>()
        || e.is::<UsageError>()
    {
        return Some(ExitClass::Invalid);
    }
    None
}

/// The class of `error`: the first error in its chain of causes that knows its class decides; an error no
/// class claims is a [`ExitClass::Failure`].
pub fn classify(error: &(dyn std::error::Error + 'static)) -> ExitClass {
    let mut cause = Some(error);
    while let Some(e) = cause {
        if let Some(class) = own_class(e) {
            return class;
        }
        cause = e.source();
    }
    ExitClass::Failure
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_class_has_its_number_and_a_cause_decides_for_its_wrapper() {
        assert_eq!(ExitClass::Signal(2).code(), 130);
        assert_eq!(ExitClass::Signal(15).code(), 143);
        assert_eq!(ExitClass::Signal(1).code(), 129);
        let io = OutputError::io(
            std::path::Path::new("-"),
            std::io::Error::from(std::io::ErrorKind::BrokenPipe),
        );
        assert_eq!(classify(&io), ExitClass::ClosedStdout);
        let wrapped = anyhow::Error::new(UsageError("x".into())).context("while doing y");
        assert_eq!(classify(wrapped.as_ref()), ExitClass::Invalid);
        let plain = anyhow::anyhow!("something else");
        assert_eq!(classify(plain.as_ref()), ExitClass::Failure);
        let interrupted = RunError::Paused {
            signal: Interrupted { signal: 2 },
            done: 1,
            total: 2,
            partial: "p".into(),
        };
        assert_eq!(classify(&interrupted).code(), 130);
    }
}
