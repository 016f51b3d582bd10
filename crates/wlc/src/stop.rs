//! A flag that stops a long computation (a measurement, a calibration, a watch) at its next
//! step once raised — by Ctrl-C, by a caller's own deadline.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A flag that stops a computation at its next step once raised; two are equal when they are
/// the same flag. The default is no flag: never stopped.
///
/// ```
/// use wlc::StopFlag;
/// use std::sync::{Arc, atomic::{AtomicBool, Ordering}};
/// let flag = Arc::new(AtomicBool::new(false));
/// let stop = StopFlag(Some(flag.clone()));
/// assert_eq!(stop, StopFlag(Some(flag.clone())));
/// assert_ne!(StopFlag(Some(Arc::new(AtomicBool::new(false)))), StopFlag::default());
/// assert!(!stop.raised());
/// flag.store(true, Ordering::Relaxed);
/// assert!(stop.raised());
/// ```
#[derive(Debug, Clone, Default)]
pub struct StopFlag(pub Option<Arc<AtomicBool>>);

impl StopFlag {
    /// Whether the flag is there and raised.
    pub fn raised(&self) -> bool {
        self.0.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
    }
}

impl PartialEq for StopFlag {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}
