//! A learner watching a simulated teacher network until it has learned it: the harness behind
//! `mimic sweep` and the Theorem 3 property tests.

use crate::clock::Clock;
use crate::error::Result;
use crate::observation::Observation;
use crate::observer::{Observer, StopReason};
use crate::run::Run;
use crate::teacher::TeacherSource;
use learning::{IterationReport, Learner, LearnerConfig, Phase};
use wlc::Network;

/// How long and how finely to watch.
///
/// | field | default | meaning |
/// |---|---|---|
/// | `dt` | 0.05 | observation step, model time units |
/// | `max_periods` | n + 40 | give up after this many teacher periods (by the learner's count) |
/// | `gamma_tol` | 1e-3 | stop once max_j \|γ_j − α_j\| is below this with the right wiring |
/// | `integration` | `Full` | how the teacher network is integrated ([`wlc::Integration`]); on the active set the learner observes it sparsely too ([`crate::Run::sparse_observation`]) |
/// | `pipeline` | false | on the active set, integrate the teacher on a second thread ([`crate::Run::pipeline`]) |
/// | `replay` | false | integrate the teacher until it closes a period, then play that period back ([`TeacherSource::replaying`]) |
#[derive(Debug, Clone, PartialEq)]
pub struct WatchOptions {
    /// Observation step.
    pub dt: f64,
    /// Period budget; `None` for n + 40.
    pub max_periods: Option<usize>,
    /// Timing tolerance at which to stop.
    pub gamma_tol: f64,
    /// How the teacher is integrated.
    pub integration: wlc::Integration,
    /// Teacher and learner on two threads (the same result).
    pub pipeline: bool,
    /// Play the teacher's limit cycle back once it has closed a period.
    pub replay: bool,
    /// Raised (by Ctrl-C) to stop watching at the next sample; the outcome says so.
    pub stop: StopFlag,
}

/// The flag that stops a watch at its next sample once raised ([`wlc::StopFlag`]).
pub use wlc::StopFlag;

impl Default for WatchOptions {
    fn default() -> Self {
        Self {
            dt: 0.05,
            max_periods: None,
            gamma_tol: 1e-3,
            integration: wlc::Integration::Full,
            pipeline: false,
            replay: false,
            stop: StopFlag::default(),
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
    /// The edges found (0-based `(from, to)`) in each S1 iteration, in order.
    pub found: Vec<Vec<(usize, usize)>>,
    /// γ when the watch ended.
    pub gamma: Vec<f64>,
    /// Stopped by [`WatchOptions::stop`] before it was done.
    pub interrupted: bool,
}

/// The decision margins of S1: the largest residual accepted, the smallest rejected, and the
/// edges found in each iteration.
///
/// ```
/// use engine::Margins;
/// let m = Margins::default();
/// assert_eq!((m.max_true, m.min_false), (0.0, f64::INFINITY));
/// assert!(m.found.is_empty());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// Largest residual of an accepted edge.
    pub max_true: f64,
    /// Smallest residual of a rejected edge.
    pub min_false: f64,
    /// The edges newly found in each S1 iteration.
    pub found: Vec<Vec<(usize, usize)>>,
}

impl Default for Margins {
    fn default() -> Self {
        Self {
            max_true: 0.0,
            min_false: f64::INFINITY,
            found: Vec::new(),
        }
    }
}

impl Observer for Margins {
    fn interval(&mut self, r: &IterationReport, _: &Learner) {
        if matches!(r.phase, Phase::Rewiring { .. }) {
            self.found.push(r.newly_found.clone());
            for (j, f) in r.fits.iter().enumerate() {
                if r.wrong.iter().any(|e| e.0 == j) {
                    self.min_false = self.min_false.min(f.residual);
                } else {
                    self.max_true = self.max_true.max(f.residual);
                }
            }
        }
    }
}

/// Let a learner with `config` watch `teacher` from `x0`, sampled every `opts.dt`, until its
/// wiring is the teacher's and γ is within `opts.gamma_tol` of α, or the period budget is spent.
///
/// ```
/// use engine::{watch, WatchOptions};
/// use learning::LearnerConfig;
/// use wlc::{Couplings, Network, Pathway, initial_state};
/// let teacher = Network::new(Pathway::from_order(&[1, 4, 2, 3]).unwrap(),
///     Couplings::teacher(vec![0.3, 0.5, 0.7, 0.4]).unwrap(), 1e-4).unwrap();
/// let cfg = LearnerConfig::new(1e-4, vec![0.9, 1.2, 0.2, 0.6]);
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
) -> Result<WatchOutcome> {
    let mut source =
        TeacherSource::network_with(teacher.clone(), x0, opts.integration)?.untracked();
    if opts.replay {
        source = source.replaying();
    }
    watch_source(source, teacher, config, period, opts)
}

/// [`watch`] of a teacher source built by the caller (e.g. [`TeacherSource::closed_cycle`],
/// which measured the period on the way) that plays `teacher`; `opts.integration` and
/// `opts.replay` are the source's business then.
///
/// ```
/// use engine::{watch, watch_source, TeacherSource, WatchOptions};
/// use learning::LearnerConfig;
/// use wlc::{Couplings, Integration, Network, Pathway, initial_state};
/// let teacher = Network::new(Pathway::from_order(&[1, 4, 2, 3]).unwrap(),
///     Couplings::teacher(vec![0.3, 0.5, 0.7, 0.4]).unwrap(), 1e-4).unwrap();
/// let x0 = initial_state(4, 0, 1e-4);
/// let cfg = LearnerConfig::new(1e-4, vec![0.9, 1.2, 0.2, 0.6]);
/// let (source, period) = TeacherSource::closed_cycle(teacher.clone(), &x0, Integration::Full)
///     .unwrap().unwrap();
/// let opts = WatchOptions::default();
/// let played = watch_source(source, &teacher, cfg.clone(), period, &opts).unwrap();
/// let integrated = watch(&teacher, &x0, cfg, period, &opts).unwrap();
/// assert_eq!(played.iterations, integrated.iterations);
/// assert!(played.gamma.iter().zip(&integrated.gamma).all(|(a, b)| (a - b).abs() < 1e-8));
/// ```
///
/// # Errors
/// Integration failures.
pub fn watch_source(
    source: TeacherSource,
    teacher: &Network,
    config: LearnerConfig,
    period: f64,
    opts: &WatchOptions,
) -> Result<WatchOutcome> {
    let n = teacher.len();
    let alpha = teacher.couplings().to_vec();
    let truth = teacher.pathway().successors().to_vec();
    let learner = Learner::new(config)?;
    let max_periods = opts.max_periods.unwrap_or(n + 40);
    let mut margins = Margins::default();
    let mut periods_to_tol = None;
    // An edge last seen outside the tolerance: checked first, so that the test is O(1) per
    // sample until it comes within; only then are the others scanned for the next one.
    let mut witness = 0usize;
    let mut run = Run::new(source, Clock::steps(opts.dt));
    if let Some(flag) = &opts.stop.0 {
        run = run.interrupt(flag.clone());
    }
    let outcome = run
        .learner(learner, Observation::exact())
        .own_network(false)
        // Takes effect only when the teacher runs on its active set.
        .sparse_observation(true)
        .pipeline(opts.pipeline)
        .observer(&mut margins)
        .stop_when(|l, s| {
            if l.intervals() > max_periods {
                return Some(StopReason::PeriodsDone);
            }
            if matches!(l.phase(), Phase::Tuning | Phase::Converged) {
                let within = |j: usize| (l.gamma_of(j) - alpha[j]).abs() < opts.gamma_tol;
                let outside = if within(witness) {
                    (1..n).map(|k| (witness + k) % n).find(|&j| !within(j))
                } else {
                    Some(witness)
                };
                match outside {
                    Some(j) => witness = j,
                    None => {
                        periods_to_tol = Some(s.t / period);
                        return Some(StopReason::Converged);
                    }
                }
            }
            (s.t > (max_periods as f64 + 2.0) * period).then_some(StopReason::PeriodsDone)
        })
        .run()?;
    let learner = outcome.learner.expect("the run had a learner");
    Ok(WatchOutcome {
        iterations: learner.iterations(),
        wiring_correct: learner.sigma() == truth.as_slice(),
        periods_to_tol,
        kappa: learner.kappa(),
        max_true_residual: margins.max_true,
        min_false_residual: margins.min_false,
        gamma: learner.gamma().to_vec(),
        found: margins.found,
        interrupted: outcome.stop == StopReason::Interrupted,
    })
}
