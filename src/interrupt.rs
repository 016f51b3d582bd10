//! The process's one interrupt flag: Ctrl-C and SIGTERM raise it, and every long step of a
//! command — planning (measuring and calibrating the teacher), the run, a sweep, `drive` —
//! stops at its next step once it is raised. A process has one signal handler, so the flag is
//! one too; a library caller that never installs it (the Python package, a test) is never
//! stopped by it.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// Install the handler (once; later calls return the same flag) and return the flag.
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

/// The flag, when a command has installed it; otherwise a flag that is never raised.
pub fn installed() -> wlc::StopFlag {
    wlc::StopFlag(FLAG.get().cloned())
}

/// [`wlc::MeasureOptions::default`] that stops with the flag.
pub fn measuring() -> wlc::MeasureOptions {
    wlc::MeasureOptions {
        stop: installed(),
        ..wlc::MeasureOptions::default()
    }
}

/// [`wlc::CalibrateOptions::default`] whose every measurement stops with the flag.
pub fn calibrating() -> wlc::CalibrateOptions {
    wlc::CalibrateOptions {
        measure: measuring(),
        ..wlc::CalibrateOptions::default()
    }
}

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_install() {
        let flag = crate::interrupt::install();
        assert!(std::sync::Arc::ptr_eq(&flag, &crate::interrupt::install()));
        assert!(crate::interrupt::installed().0.is_some());
    }

    #[test]
    fn example_measuring() {
        assert_eq!(crate::interrupt::measuring().transient_cycles, 2);
    }

    #[test]
    fn example_calibrating() {
        assert_eq!(crate::interrupt::calibrating().rel_tol, 1e-5);
    }
}
