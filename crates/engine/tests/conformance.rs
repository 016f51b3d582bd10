//! The conformance suite catches backends that break its rules.

use engine::conformance::check;
use wlc::Motifs;

/// Counts ticks per motif; `reset` forgets the counts but, deliberately, not the tick clock.
#[derive(Debug, Clone)]
struct ForgetfulCounter {
    counts: Vec<(u64, usize)>,
    tick: u64,
    broken_reset: bool,
}

impl Motifs for ForgetfulCounter {
    type Behaviour = Vec<(u64, usize)>;
    fn motif_count(&self) -> usize {
        4
    }
    fn advance(&mut self, x: &[f64], _dt: f64) {
        self.tick += 1;
        self.counts.push((self.tick, wlc::argmax(x)));
    }
    fn behaviour(&self) -> &Self::Behaviour {
        &self.counts
    }
    fn reset(&mut self) {
        self.counts.clear();
        if !self.broken_reset {
            self.tick = 0;
        }
    }
}

fn counter(broken_reset: bool) -> ForgetfulCounter {
    ForgetfulCounter {
        counts: Vec::new(),
        tick: 0,
        broken_reset,
    }
}

#[test]
fn a_reset_that_forgets_its_clock_is_caught() {
    let err = check(|_| counter(true), 4).unwrap_err();
    assert_eq!(err.rule, "3 reset", "{err}");
}

#[test]
fn the_same_backend_with_a_full_reset_passes() {
    check(|_| counter(false), 4).unwrap();
}

#[test]
fn a_wrong_motif_count_is_caught() {
    assert_eq!(
        check(|_| counter(false), 5).unwrap_err().rule,
        "1 motif count"
    );
}

/// A backend whose behaviour depends on the seed only through state it never resets is
/// caught by rule 4 when two instances with the same seed differ.
#[test]
fn backends_that_ignore_their_seed_but_share_global_state_are_caught() {
    use std::sync::atomic::{AtomicU64, Ordering};
    static GLOBAL: AtomicU64 = AtomicU64::new(0);
    #[derive(Debug)]
    struct Leaky(Vec<u64>);
    impl Motifs for Leaky {
        type Behaviour = Vec<u64>;
        fn motif_count(&self) -> usize {
            3
        }
        fn advance(&mut self, _x: &[f64], _dt: f64) {
            self.0.push(GLOBAL.fetch_add(1, Ordering::Relaxed));
        }
        fn behaviour(&self) -> &Vec<u64> {
            &self.0
        }
        fn reset(&mut self) {
            self.0.clear();
        }
    }
    assert!(check(|_| Leaky(Vec::new()), 3).is_err());
}
