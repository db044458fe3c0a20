//! The files this process must not leave behind: its temporary files and its outputs' lock files. Creating,
//! renaming and removing one happen under this registry's lock, so the interrupt path sees each file either
//! registered or already gone, and removes them all before the process exits.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The temporary files this process has open. Creating, renaming and removing one happen under this lock, so
/// the interrupt path sees each file either registered or already gone.
static LIVE_TEMPORARIES: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());

pub(super) fn live() -> MutexGuard<'static, BTreeSet<PathBuf>> {
    LIVE_TEMPORARIES
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
}

/// Removes every temporary file of this process and exits with `code`, holding the registry lock so that no
/// other thread creates one meanwhile. For signal handling: nothing half-written stays behind.
pub fn remove_temporaries_and_exit(code: i32) -> ! {
    let guard = live();
    for path in guard.iter() {
        // Best effort: the process is ending and has no one left to tell.
        let _ = std::fs::remove_file(path);
    }
    std::process::exit(code)
}

/// Registers an output's lock file (see `output::lock`), so that an interrupt removes it with the temporaries.
pub(super) fn remember(path: &Path) {
    live().insert(path.to_path_buf());
}

/// Removes a lock file of this process and forgets it; nothing to report to if the removal fails (the lock
/// goes with the descriptor, and the next run takes and removes a file left behind).
pub(super) fn release(path: &Path) {
    let mut registry = live();
    let _ = std::fs::remove_file(path);
    registry.remove(path);
}
