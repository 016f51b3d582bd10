//! Ctrl-C in a long call: the work runs on a thread of its own with the GIL released, while
//! the calling thread (Python's main thread, where signals are handled) checks for
//! `KeyboardInterrupt` every few milliseconds. On one, the work's stop flag is raised; the work
//! stops at its next step (every long step of mimic polls such a flag) and the
//! `KeyboardInterrupt` is raised once it has — never a panic, never a wait for the whole call.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// How often the calling thread looks for Ctrl-C, at most (it starts at 0.1 ms and doubles, so
/// that a short call is not held back by the polling).
const POLL: Duration = Duration::from_millis(10);

/// What an interruptible call gives back: the work's result, and the `KeyboardInterrupt` that
/// stopped it, if one did.
pub struct Stopped<T> {
    pub value: T,
    pub interrupt: Option<PyErr>,
}

impl<T> Stopped<T> {
    /// The value, or the `KeyboardInterrupt` when there was one.
    pub fn or_interrupt(self) -> PyResult<T> {
        match self.interrupt {
            Some(e) => Err(e),
            None => Ok(self.value),
        }
    }
}

/// Run `work(stop)` interruptibly (see the module). `work` also runs with `stop` as its
/// thread's interrupt flag, so the planning steps it takes stop with it.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Arc<AtomicBool>) -> T + Send,
) -> PyResult<Stopped<T>> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    std::thread::scope(|scope| {
        let worker = scope.spawn(move || {
            let inner = flag.clone();
            app::interrupt::with_flag(flag, || work(&inner))
        });
        let mut interrupt = None;
        let mut wait = Duration::from_micros(100);
        while !worker.is_finished() {
            py.detach(|| std::thread::sleep(wait));
            wait = (wait * 2).min(POLL);
            if interrupt.is_none()
                && let Err(e) = py.check_signals()
            {
                stop.store(true, Ordering::Relaxed);
                interrupt = Some(e);
            }
        }
        let value = worker.join().map_err(|_| {
            PyRuntimeError::new_err("mimic failed inside (a panic): please report it")
        })?;
        Ok(Stopped { value, interrupt })
    })
}
