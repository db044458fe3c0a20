//! Ctrl-C, SIGTERM and SIGHUP: the work loops notice ([`check`]) and unwind, which removes their temporary
//! files, and the process exits 128 + the signal number. A loop that does not notice within [`GRACE`] (a
//! long simulation between two samples, a write blocked on a FIFO) is cut short: the temporary files are
//! removed and the process exits with the same status. A second signal ends it at once, the same way.

use std::sync::atomic::{AtomicI32, Ordering};
use std::time::{Duration, Instant};

/// How long the work loops have to unwind after a signal before the process is ended for them.
pub const GRACE: Duration = Duration::from_millis(1500);

/// The signal received, or 0.
static RECEIVED: AtomicI32 = AtomicI32::new(0);

/// The run was ended by a signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted by {}; temporary files removed, outputs not yet complete were not written", signal_name(*.signal))]
pub struct Interrupted {
    /// The signal number.
    pub signal: i32,
}

impl mecanum_core::exit::Classify for Interrupted {
    /// 128 + the signal number (130 for Ctrl-C, 143 for SIGTERM).
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        mecanum_core::exit::ExitClass::Signal(self.signal)
    }
}

fn signal_name(signal: i32) -> &'static str {
    match signal {
        signal_hook::consts::SIGINT => "SIGINT (Ctrl-C)",
        signal_hook::consts::SIGTERM => "SIGTERM",
        signal_hook::consts::SIGHUP => "SIGHUP",
        _ => "a signal",
    }
}

/// `Err` once a signal has arrived.
///
/// # Errors
/// [`Interrupted`] with the signal.
pub fn check() -> Result<(), Interrupted> {
    match RECEIVED.load(Ordering::Relaxed) {
        0 => Ok(()),
        signal => Err(Interrupted { signal }),
    }
}

/// Asks the work loops to stop as if Ctrl-C had arrived, for a host that catches signals itself (the Python
/// package turns Python's `KeyboardInterrupt` into this); [`clear`] undoes it once the work has unwound.
pub fn request_ctrl_c() {
    RECEIVED.store(signal_hook::consts::SIGINT, Ordering::Relaxed);
}

/// Forgets a [`request_ctrl_c`], so that the next run starts afresh.
pub fn clear() {
    RECEIVED.store(0, Ordering::Relaxed);
}

/// Installs the handlers (once, early in `main`). `SIGXFSZ` (a file grew past `RLIMIT_FSIZE`) is caught too,
/// so that the write fails with an error the run reports instead of killing the process.
///
/// # Errors
/// The handlers cannot be registered.
#[cfg(unix)]
pub fn install() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM, SIGXFSZ};
    let file_too_large = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    signal_hook::flag::register(SIGXFSZ, file_too_large)?;
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            let Some(first) = signals.forever().next() else {
                return;
            };
            RECEIVED.store(first, Ordering::Relaxed);
            let deadline = Instant::now() + GRACE;
            while Instant::now() < deadline {
                if signals.pending().next().is_some() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            log::warn!(
                "{}: the run did not stop within {} ms; ending it",
                signal_name(first),
                GRACE.as_millis()
            );
            crate::output::atomic::remove_temporaries_and_exit(128 + first);
        })?;
    Ok(())
}

/// Without Unix signals there is nothing to install.
///
/// # Errors
/// Never.
#[cfg(not(unix))]
pub fn install() -> std::io::Result<()> {
    Ok(())
}
