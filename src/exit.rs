//! The exit status, decided in one place for every command and front end: each error class of the library
//! maps to one [`ExitClass`], and each class to one number (`mecanum-mrac --help` lists them).

pub use mecanum_core::failures::{Diverged, UsageError};
use mecanum_core::scenario::ScenarioError;
use mecanum_core::sim::ParamError;
use mecanum_core::sweep::SweepError;
use mecanum_io::interrupt::Interrupted;
use mecanum_io::output::OutputError;
use mecanum_io::output::video::VideoError;
use mecanum_render::headless::RenderError;
use mecanum_runs::sweep::partial::PartialError;
use mecanum_runs::sweep::runner::RunError;
use mecanum_viewer::error::ViewerError;

pub use mecanum_core::exit::ExitClass;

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
    if let Some(e) = e.downcast_ref::<mecanum_runs::simulate::SimulateError>() {
        use mecanum_runs::simulate::SimulateError as S;
        return Some(match e {
            S::Param(_) | S::Usage(_) => ExitClass::Invalid,
            S::Output(o) => output_class(o),
            S::Interrupted(i) => ExitClass::Signal(i.signal),
            S::Json(_) | S::Recording(_) | S::Toml(_) => ExitClass::Failure,
        });
    }
    if let Some(e) = e.downcast_ref::<mecanum_runs::figures::FiguresError>() {
        use mecanum_runs::figures::FiguresError as F;
        return Some(match e {
            F::Usage(_) | F::Param(_) => ExitClass::Invalid,
            F::Output(o) | F::Figure(mecanum_runs::figures::FigureError::Output(o)) => {
                output_class(o)
            }
            F::Interrupted(i) => ExitClass::Signal(i.signal),
            F::Figure(_) => ExitClass::Failure,
        });
    }
    if let Some(e) = e.downcast_ref::<mecanum_runs::figures::FigureError>() {
        return Some(match e {
            mecanum_runs::figures::FigureError::Output(o) => output_class(o),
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
        || e.is::<mecanum_core::recorded::file::ReadError>()
        || e.is::<mecanum_viewer::replay::ReplayError>()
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
