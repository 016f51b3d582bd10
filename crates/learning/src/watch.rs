//! A learner watching a simulated teacher network until it has learned it: the harness behind
//! `mimic sweep` and the Theorem 3 property tests.

use crate::learner::{Learner, LearnerConfig, Phase};
use wlc::{Network, Solver, Tolerances, WlcError};

/// How long and how finely to watch.
///
/// | field | default | meaning |
/// |---|---|---|
/// | `dt` | 0.05 | observation step, model time units |
/// | `max_periods` | n + 40 | give up after this many teacher periods (by the learner's count) |
/// | `gamma_tol` | 1e-3 | stop once max_j \|γ_j − α_j\| is below this with the right wiring |
#[derive(Debug, Clone, PartialEq)]
pub struct WatchOptions {
    /// Observation step.
    pub dt: f64,
    /// Period budget; `None` for n + 40.
    pub max_periods: Option<usize>,
    /// Timing tolerance at which to stop.
    pub gamma_tol: f64,
}

impl Default for WatchOptions {
    fn default() -> Self {
        Self {
            dt: 0.05,
            max_periods: None,
            gamma_tol: 1e-3,
        }
    }
}

/// What watching achieved.
#[derive(Debug, Clone, PartialEq)]
pub struct WatchOutcome {
    /// S1 iterations until the wiring was complete.
    pub iterations: Option<usize>,
    /// True when the final wiring is the teacher's.
    pub wiring_correct: bool,
    /// Teacher periods (from t = 0, by the teacher's measured period) until max |γ − α| < tol.
    pub periods_to_tol: Option<f64>,
    /// Learner's κ estimate.
    pub kappa: Option<f64>,
    /// Largest residual of an accepted edge over all S1 iterations.
    pub max_true_residual: f64,
    /// Smallest residual of a rejected edge over all S1 iterations.
    pub min_false_residual: f64,
}

/// Let a learner with `config` watch `teacher` from `x0`, sampled every `opts.dt`.
///
/// ```
/// use learning::{watch, LearnerConfig, WatchOptions};
/// use wlc::{Couplings, Network, Pathway, initial_state};
/// let teacher = Network::new(Pathway::from_order(&[1, 4, 2, 3]).unwrap(),
///     Couplings::teacher(vec![0.3, 0.5, 0.7, 0.4]).unwrap(), 1e-4).unwrap();
/// let mut cfg = LearnerConfig::new(1e-4, vec![0.9, 1.2, 0.2, 0.6]);
/// cfg.own_network = false;
/// let out = watch(&teacher, &initial_state(4, 0, 1e-4), cfg, 80.0, &WatchOptions::default()).unwrap();
/// assert!(out.wiring_correct && out.iterations.unwrap() <= 3);
/// ```
///
/// `period` is the teacher's period in model units (for `periods_to_tol`).
///
/// # Errors
/// Integration failures.
pub fn watch(
    teacher: &Network,
    x0: &[f64],
    config: LearnerConfig,
    period: f64,
    opts: &WatchOptions,
) -> Result<WatchOutcome, WlcError> {
    let n = teacher.len();
    let alpha = teacher.couplings().to_vec();
    let truth = teacher.pathway().successors().to_vec();
    let mut learner = Learner::new(config)?;
    let mut solver = Solver::new(teacher.clone(), 0.0, x0, Tolerances::default())?;
    let max_periods = opts.max_periods.unwrap_or(n + 40);
    let mut x = vec![0.0; n];
    let (mut max_true, mut min_false) = (0.0f64, f64::INFINITY);
    let mut periods_to_tol = None;
    let mut k = 0usize;
    loop {
        k += 1;
        let t = k as f64 * opts.dt;
        solver.sample(t, &mut x)?;
        if let Some(r) = learner.observe(t, &x)? {
            if matches!(r.phase, Phase::Rewiring { .. }) {
                for (j, f) in r.fits.iter().enumerate() {
                    if r.wrong.iter().any(|e| e.0 == j) {
                        min_false = min_false.min(f.residual);
                    } else {
                        max_true = max_true.max(f.residual);
                    }
                }
            }
            if learner.events().len() > max_periods {
                break;
            }
        }
        let done = matches!(learner.phase(), Phase::Tuning | Phase::Converged)
            && learner
                .gamma()
                .iter()
                .zip(&alpha)
                .all(|(g, a)| (g - a).abs() < opts.gamma_tol);
        if done {
            periods_to_tol = Some(t / period);
            break;
        }
        if t > (max_periods as f64 + 2.0) * period {
            break;
        }
    }
    Ok(WatchOutcome {
        iterations: learner.iterations(),
        wiring_correct: learner.sigma() == truth.as_slice(),
        periods_to_tol,
        kappa: learner.kappa(),
        max_true_residual: max_true,
        min_false_residual: min_false,
    })
}
