//! The backend conformance suite: what every [`wlc::Motifs`] backend must do, checked in one
//! call from the backend's own tests.
//!
//! 1. `motif_count()` is the network's n and `sample_rate_hz()` is finite and positive.
//! 2. `advance` survives extreme activities — every neuron at ε, one at 1 + ε, exact ties,
//!    a zero time step — without panicking.
//! 3. After `reset()`, the same inputs reproduce the behaviour bit for bit.
//! 4. Two backends made with the same seed behave identically; the backend is driven by a
//!    WLC teacher through the [`Run`] engine, at its own rate, for several periods.
//!
//! ```
//! use wlc::WinnerLog;
//! engine::conformance::check(|_seed| WinnerLog::new(4, 50.0), 4).unwrap();
//! ```

use crate::clock::Clock;
use crate::run::{Role, Run};
use crate::teacher::TeacherSource;
use std::fmt::Debug;
use std::panic::{AssertUnwindSafe, catch_unwind};
use wlc::{Couplings, Motifs, Network, Pathway, initial_state};

/// A rule a backend broke.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("backend conformance: {rule}: {detail}")]
pub struct Failure {
    /// The rule, as numbered in the module docs.
    pub rule: &'static str,
    /// What happened.
    pub detail: String,
}

fn fail(rule: &'static str, detail: impl Into<String>) -> Failure {
    Failure {
        rule,
        detail: detail.into(),
    }
}

const EPSILON: f64 = 1e-4;

/// Check the backend made by `make(seed)` for a network of `n` ≥ 3 neurons.
///
/// # Errors
/// The first rule broken.
pub fn check<M, F>(make: F, n: usize) -> Result<(), Failure>
where
    M: Motifs + 'static,
    M::Behaviour: PartialEq + Clone + Debug,
    F: Fn(u64) -> M,
{
    let mut backend = make(7);
    if backend.motif_count() != n {
        return Err(fail(
            "1 motif count",
            format!(
                "motif_count() = {} for a network of {n}",
                backend.motif_count()
            ),
        ));
    }
    let rate = backend.sample_rate_hz();
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(fail("1 rate", format!("sample_rate_hz() = {rate}")));
    }
    let dt = 1.0 / rate;
    for (name, x) in extremes(n) {
        let survived = catch_unwind(AssertUnwindSafe(|| {
            backend.advance(&x, dt);
            backend.advance(&x, 0.0);
        }));
        if survived.is_err() {
            return Err(fail(
                "2 extreme activity",
                format!("advance panicked on {name}"),
            ));
        }
    }
    let first = drive(&mut make(11), n)?;
    let mut again = make(11);
    let _ = drive(&mut again, n)?;
    again.reset();
    let after_reset = drive(&mut again, n)?;
    if after_reset != first {
        return Err(fail(
            "3 reset",
            "after reset() the same activity gave another behaviour: reset() must restore every \
             piece of state (phases, noise generators, clocks)",
        ));
    }
    let twin = drive(&mut make(11), n)?;
    if twin != first {
        return Err(fail(
            "4 seed",
            "two backends made with the same seed behaved differently",
        ));
    }
    Ok(())
}

/// Activities at the edges of what a WLC network produces.
fn extremes(n: usize) -> Vec<(&'static str, Vec<f64>)> {
    let mut one = vec![EPSILON; n];
    one[n - 1] = 1.0 + EPSILON;
    let mut two = vec![EPSILON; n];
    two[0] = 0.5;
    two[1] = 0.5;
    vec![
        ("every neuron at ε", vec![EPSILON; n]),
        ("one neuron at 1 + ε", one),
        ("a tie between two neurons", two),
        ("all neurons equal", vec![1.0 / n as f64; n]),
    ]
}

/// Three periods of a WLC teacher through the engine, at the backend's own rate.
fn drive<M>(backend: &mut M, n: usize) -> Result<M::Behaviour, Failure>
where
    M: Motifs + 'static,
    M::Behaviour: Clone,
{
    let alpha: Vec<f64> = (0..n).map(|j| 0.2 + 0.6 * j as f64 / n as f64).collect();
    let order: Vec<i64> = (1..=n as i64).collect();
    let net = Pathway::from_order(&order)
        .and_then(|p| Network::new(p, Couplings::teacher(alpha)?, EPSILON))
        .map_err(|e| fail("setup", e.to_string()))?;
    let teacher = TeacherSource::network(net, &initial_state(n, 0, EPSILON))
        .map_err(|e| fail("setup", e.to_string()))?;
    // One model unit = 0.1 s: a period of a few seconds.
    let clock = Clock::rate(100.0, 0.1);
    Run::new(teacher, clock)
        .backend(Role::Teacher, backend)
        .samples(1500)
        .run()
        .map_err(|e| fail("1 fits the run", e.to_string()))?;
    Ok(backend.behaviour().clone())
}
