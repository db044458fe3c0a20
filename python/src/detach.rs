//! Long calls without the GIL, and Ctrl-C during them: the work runs on a scoped thread while the calling
//! thread, the GIL released, waits for it and asks Python every 50 ms whether a signal arrived. On Ctrl-C it
//! stops the work the way a signal stops the command line (the work unwinds, removing its temporary files)
//! and raises `KeyboardInterrupt`.

use pyo3::prelude::*;
use std::sync::mpsc;
use std::time::Duration;

/// How often a waiting call looks for Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

/// Runs `work` with the GIL released and returns what it returned; `Err` with `KeyboardInterrupt` (or
/// whatever Python's signal handler raised) when Ctrl-C came first.
pub fn detached<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| {
        std::thread::scope(|scope| {
            let (done, result) = mpsc::channel();
            scope.spawn(move || {
                // The receiver waits until this is sent, or the thread ended without sending (a panic).
                let _ = done.send(work());
            });
            loop {
                match result.recv_timeout(POLL) {
                    Ok(value) => return Ok(value),
                    Err(mpsc::RecvTimeoutError::Disconnected) => {
                        return Err(pyo3::exceptions::PyRuntimeError::new_err(
                            "the computation panicked; see the message above",
                        ));
                    }
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        if let Err(signal) = Python::attach(|py| py.check_signals()) {
                            mecanum_io::interrupt::request_ctrl_c();
                            // The work notices at its next check and unwinds; what it returns is dropped.
                            let _ = result.recv();
                            mecanum_io::interrupt::clear();
                            return Err(signal);
                        }
                    }
                }
            }
        })
    })
}
