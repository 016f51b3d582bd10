//! The process's one interrupt flag: Ctrl-C and SIGTERM raise it, and every long step of a
//! command — planning (measuring and calibrating the teacher), the run, a sweep, `drive` —
//! stops at its next step once it is raised. A process has one signal handler, so the flag is
//! one too; a library caller that never installs it (the Python package, a test) is never
//! stopped by it, and gives the steps a flag of its own instead ([`with_flag`]: the Python
//! package raises it on `KeyboardInterrupt`).

use std::cell::RefCell;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

thread_local! {
    static SCOPED: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Run `work` with `flag` as this thread's interrupt flag: the planning steps it takes
/// ([`measuring`], [`calibrating`]) stop once `flag` is raised, whatever the process's flag.
///
/// ```
/// use std::sync::{Arc, atomic::AtomicBool};
/// let flag = Arc::new(AtomicBool::new(true));
/// let stopped = mimic::interrupt::with_flag(flag, || mimic::interrupt::installed().raised());
/// assert!(stopped);
/// assert!(!mimic::interrupt::installed().raised());
/// ```
pub fn with_flag<T>(flag: Arc<AtomicBool>, work: impl FnOnce() -> T) -> T {
    let before = SCOPED.with(|s| s.replace(Some(flag)));
    // Put back on every way out, a panic included.
    struct Restore(Option<Arc<AtomicBool>>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let before = self.0.take();
            SCOPED.with(|s| *s.borrow_mut() = before);
        }
    }
    let _restore = Restore(before);
    work()
}

/// Install the handler (once; later calls return the same flag) and return the flag.
///
/// ```
/// let flag = mimic::interrupt::install();
/// assert!(std::sync::Arc::ptr_eq(&flag, &mimic::interrupt::install()));
/// assert!(mimic::interrupt::installed().0.is_some());
/// ```
pub fn install() -> Arc<AtomicBool> {
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let raised = flag.clone();
        // Fails only when another handler is installed already; then that one serves.
        let _ = ctrlc::set_handler(move || {
            raised.store(true, std::sync::atomic::Ordering::Relaxed);
        });
        flag
    })
    .clone()
}

/// This thread's flag ([`with_flag`]), else the process's when a command has installed it,
/// else a flag that is never raised.
pub fn installed() -> wlc::StopFlag {
    let scoped = SCOPED.with(|s| s.borrow().clone());
    wlc::StopFlag(scoped.or_else(|| FLAG.get().cloned()))
}

/// [`wlc::MeasureOptions::default`] that stops with the flag.
///
/// ```
/// assert_eq!(mimic::interrupt::measuring().transient_cycles, 2);
/// ```
pub fn measuring() -> wlc::MeasureOptions {
    wlc::MeasureOptions {
        stop: installed(),
        ..wlc::MeasureOptions::default()
    }
}

/// [`wlc::CalibrateOptions::default`] whose every measurement stops with the flag.
///
/// ```
/// assert_eq!(mimic::interrupt::calibrating().rel_tol, 1e-5);
/// ```
pub fn calibrating() -> wlc::CalibrateOptions {
    wlc::CalibrateOptions {
        measure: measuring(),
        ..wlc::CalibrateOptions::default()
    }
}
