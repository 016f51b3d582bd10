//! The streaming learner: algorithm S0–S2 of paper sec. IV.D, fed one observation at a time.

use crate::criterion::{EdgeCriterion, EdgeFit, EdgeRegression, ExpectedResidual, NoiseFloor};
use crate::noise::{NoiseEstimator, NoiseModel};
use crate::period::OnsetDetector;
use crate::rewiring::Rewiring;
use crate::sparse::SparseState;
use crate::timing::TimingRule;
use wlc::{Couplings, Network, Pathway, SparseSample, WlcError};

/// Where the learner is in algorithm S0–S2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Phase {
    /// Before the first onset of the reference neuron: timing rule running, no decision yet.
    Warmup,
    /// Step S1, testing the wiring during iteration `k` (1-based).
    Rewiring {
        /// The iteration.
        iteration: usize,
    },
    /// Step S2: the wiring is the teacher's; γ converges (Theorem 1).
    Tuning,
    /// γ has converged: every edge's γ_j is within the tolerance of its estimate of α_j.
    Converged,
}

/// Settings of a [`Learner`].
///
/// | field | default | meaning |
/// |---|---|---|
/// | `epsilon` | — | ε of the learner's network (the same hard-wired value as the teacher's) |
/// | `gamma0` | — | initial couplings, each finite and > 0 |
/// | `initial_order` | 1→2→…→n | σ0, 0-based cycle |
/// | `criterion` | [`EdgeCriterion::default`] | true-edge test |
/// | `switch_margin` | 0.05 | hysteresis of the onset detector |
/// | `converged_tol` | 1e-4 | max \|γ_j − α̂_j\| that counts as converged |
/// | `kept_tuning_reports` | unbounded | S2 reports kept in [`Learner::events`] (the latest); S1's are all kept |
///
/// The learner's own network y(t) (its behaviour) is not part of the learner: the run engine
/// integrates it from [`Learner::sigma`] and [`Learner::gamma`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LearnerConfig {
    /// ε of the learner's network.
    pub epsilon: f64,
    /// γ0 per neuron.
    pub gamma0: Vec<f64>,
    /// σ0 as a 0-based cycle; `None` for 1→2→…→n.
    pub initial_order: Option<Vec<usize>>,
    /// The edge test.
    pub criterion: EdgeCriterion,
    /// Hysteresis of the winner tracking.
    pub switch_margin: f64,
    /// Convergence tolerance on γ.
    pub converged_tol: f64,
    /// How many S2 (tuning) reports the event log keeps, the latest; `None` keeps all. A run
    /// of many periods keeps memory bounded with a bound here.
    pub kept_tuning_reports: Option<usize>,
}

impl LearnerConfig {
    /// Defaults for a given ε and γ0.
    pub fn new(epsilon: f64, gamma0: Vec<f64>) -> Self {
        Self {
            epsilon,
            gamma0,
            initial_order: None,
            criterion: EdgeCriterion::default(),
            switch_margin: 0.05,
            converged_tol: 1e-4,
            kept_tuning_reports: None,
        }
    }
}

/// What one finished interval taught the learner (one entry of the event log).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct IterationReport {
    /// The S1 iteration (1-based); in S2 the number of the tuning period after the last one.
    pub iteration: usize,
    /// Phase during the interval.
    pub phase: Phase,
    /// Interval start and end (model units).
    pub t_start: f64,
    /// End of the interval.
    pub t_end: f64,
    /// The wiring tested (0-based successors).
    pub sigma: Vec<usize>,
    /// Per-edge fits.
    pub fits: Vec<EdgeFit>,
    /// Edges confirmed for the first time in this interval, 0-based `(from, to)`.
    pub newly_found: Vec<(usize, usize)>,
    /// Edges confirmed before and still right.
    pub confirmed_before: Vec<(usize, usize)>,
    /// Edges found wrong.
    pub wrong: Vec<(usize, usize)>,
}

/// The learner of paper sec. IV: watches a teacher's activity and rewires and tunes its own
/// network's wiring σ and couplings γ. It is a pure observer of x(t): running the network
/// (y(t), the learner's behaviour) is the run engine's job.
///
/// ```
/// use learning::{Learner, LearnerConfig, Phase};
/// use wlc::{Couplings, Network, Pathway, Solver, Tolerances, initial_state};
/// let teacher = Network::new(Pathway::from_order(&[1, 3, 2]).unwrap(),
///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
/// let mut solver = Solver::new(teacher, 0.0, &initial_state(3, 0, 1e-4), Tolerances::default()).unwrap();
/// let mut learner = Learner::new(LearnerConfig::new(1e-4, vec![1.6, 0.1, 2.3])).unwrap();
/// let mut x = vec![0.0; 3];
/// for k in 0..40_000 {
///     let t = k as f64 * 0.05;
///     solver.sample(t, &mut x).unwrap();
///     learner.observe(t, &x).unwrap();
/// }
/// assert_eq!(learner.sigma(), &[2, 0, 1]); // 1 → 3 → 2
/// assert!(matches!(learner.phase(), Phase::Tuning | Phase::Converged));
/// assert!((learner.gamma()[0] - 0.2).abs() < 1e-3);
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Learner {
    config: LearnerConfig,
    phase: Phase,
    wiring: Rewiring,
    confirmed: Vec<bool>,
    timing: TimingRule,
    regression: EdgeRegression,
    onsets: OnsetDetector,
    events: Vec<IterationReport>,
    intervals: usize,
    interval_start: f64,
    // A gap in the observations cut the interval under way: it is not judged.
    interval_cut: bool,
    kappa: Option<f64>,
    last_fits: Option<Vec<EdgeFit>>,
    iterations: Option<usize>,
    delta_p: Vec<f64>,
    tuning_periods: usize,
    noise: NoiseFloor,
    noise_sd: f64,
    converged_at: Option<f64>,
    threshold: f64,
    // Set by the first active-set sample; then full vectors are refused. Not serialized: a
    // learner fed active-set samples refuses to be (see `no_sparse`).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "no_sparse", deserialize_with = "none_sparse")
    )]
    sparse: Option<Box<SparseState>>,
    dense_seen: bool,
    // The sensor: its noise estimated from the readings, the model in force, a true edge's
    // expected residual under it, and the readings as the rule sees them (clipped zeros
    // replaced); full vectors only.
    sensor: Box<SensorState>,
}

/// What the learner keeps of the sensor (see [`crate::noise`]).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct SensorState {
    estimator: NoiseEstimator,
    model: NoiseModel,
    expected: ExpectedResidual,
    conditioned: Vec<f64>,
    since_refresh: usize,
    thresholds: Vec<f64>,
    // The last onset seen and each neuron's latest on-times (model units).
    last_onset: Option<(usize, f64)>,
    // The last rewiring iteration found no edge while some were wrong.
    stalled: bool,
    on_times: Vec<std::collections::VecDeque<f64>>,
}

/// On-times kept per neuron for [`Learner::observed_durations`].
const KEPT_ON_TIMES: usize = 64;

/// Samples between two refreshes of the noise model in force.
const NOISE_REFRESH: usize = 512;

impl Learner {
    /// Step S0: set up σ0, γ0, θ = 0.
    ///
    /// # Errors
    /// γ0 not finite and positive, fewer than 3 neurons, a bad initial order, bad ε.
    pub fn new(config: LearnerConfig) -> Result<Self, WlcError> {
        let n = config.gamma0.len();
        let couplings = Couplings::learner(config.gamma0.clone())?;
        let wiring = match &config.initial_order {
            None => Rewiring::ascending(n),
            Some(order) => {
                let one_based: Vec<i64> = order.iter().map(|&j| j as i64 + 1).collect();
                if order.len() != n {
                    return Err(WlcError::LengthMismatch {
                        what: "the learner's initial order",
                        got: order.len(),
                        n,
                    });
                }
                Pathway::from_order(&one_based)?;
                Rewiring::from_cycle(order)
            }
        };
        // Validates ε and γ0 as the learner's network would see them.
        Network::new(
            Pathway::from_successors(wiring.sigma().to_vec())?,
            couplings,
            config.epsilon,
        )?;
        Ok(Self {
            timing: TimingRule::new(config.gamma0.clone(), config.epsilon),
            regression: EdgeRegression::new(n),
            onsets: OnsetDetector::new(config.switch_margin),
            phase: Phase::Warmup,
            wiring,
            confirmed: vec![false; n],
            events: Vec::new(),
            intervals: 0,
            interval_start: 0.0,
            interval_cut: false,
            kappa: None,
            last_fits: None,
            iterations: None,
            delta_p: vec![0.0; n],
            tuning_periods: 0,
            noise: NoiseFloor::default(),
            noise_sd: 0.0,
            converged_at: None,
            threshold: config.criterion.threshold,
            sparse: None,
            dense_seen: false,
            sensor: Box::new(SensorState {
                estimator: NoiseEstimator::default(),
                model: NoiseModel::default(),
                expected: ExpectedResidual::new(n),
                conditioned: vec![0.0; n],
                since_refresh: 0,
                thresholds: vec![config.criterion.threshold; n],
                last_onset: None,
                stalled: false,
                on_times: vec![std::collections::VecDeque::new(); n],
            }),
            config,
        })
    }

    /// Number of neurons.
    pub fn len(&self) -> usize {
        self.config.gamma0.len()
    }

    /// Always false (n ≥ 3).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The current wiring σ (0-based successors).
    pub fn sigma(&self) -> &[usize] {
        self.wiring.sigma()
    }

    /// The pathway matrix W_y (paper eq. 2) of the current wiring.
    pub fn pathway_matrix(&self) -> Vec<Vec<f64>> {
        let n = self.len();
        let mut w = vec![vec![0.0; n]; n];
        for (j, &s) in self.sigma().iter().enumerate() {
            w[s][j] = 1.0;
        }
        w
    }

    /// The current couplings γ. After [`Learner::observe_sparse`] the entries of edges whose
    /// neurons have been quiescent since their last update are brought up to date only when
    /// they become active, an interval ends, or [`Learner::settle`] is called; read
    /// [`Learner::gamma_of`] for one current value in between.
    pub fn gamma(&self) -> &[f64] {
        self.timing.gamma()
    }

    /// γ_j now, whichever way the learner observes (O(1)).
    ///
    /// ```
    /// let l = learning::Learner::new(learning::LearnerConfig::new(1e-4, vec![0.3, 0.5, 0.7])).unwrap();
    /// assert_eq!(l.gamma_of(1), 0.5);
    /// ```
    pub fn gamma_of(&self, j: usize) -> f64 {
        match &self.sparse {
            Some(s) => s.gamma_of(j, &self.timing),
            None => self.timing.gamma()[j],
        }
    }

    /// Bring every entry of [`Learner::gamma`] up to date (after active-set samples; a no-op
    /// otherwise). O(n).
    ///
    /// ```
    /// let mut l = learning::Learner::new(learning::LearnerConfig::new(1e-4, vec![0.3, 0.5, 0.7])).unwrap();
    /// l.settle();
    /// assert_eq!(l.gamma(), &[0.3, 0.5, 0.7]);
    /// ```
    pub fn settle(&mut self) {
        if let Some(s) = self.sparse.as_mut() {
            let regression = (self.phase != Phase::Warmup).then_some(&mut self.regression);
            s.close_all(&mut self.timing, regression, true);
        }
    }

    /// The convergence exponent κ = min_j ⟨p_j⟩ (paper eq. 13) of the last full interval.
    pub fn kappa(&self) -> Option<f64> {
        self.kappa
    }

    /// The period estimated from the observations (model units).
    pub fn period(&self) -> Option<f64> {
        match &self.sparse {
            Some(s) => s.period(),
            None => self.onsets.period(),
        }
    }

    /// The fits (e_j, α̂_j, ⟨p_j⟩) of the last full interval.
    pub fn last_fits(&self) -> Option<&[EdgeFit]> {
        self.last_fits.as_deref()
    }

    /// The observation noise (standard deviation) estimated over the last interval.
    pub fn noise_sd(&self) -> f64 {
        self.noise_sd
    }

    /// The sensor's noise as the learner estimated it from full observations (all zeros for a
    /// noise-free teacher or active-set samples): additive and proportional parts, clipping at
    /// zero, quantisation.
    ///
    /// ```
    /// let l = learning::Learner::new(learning::LearnerConfig::new(1e-4, vec![0.5; 3])).unwrap();
    /// assert!(!l.noise().is_noisy());
    /// ```
    pub fn noise(&self) -> NoiseModel {
        self.sensor.estimator.model()
    }

    /// The teacher's on-times as observed: per neuron, the median of its latest on-times
    /// between confirmed onsets (model units); `None` until every neuron has shown two. Full
    /// observations only. The crossings that date them are set by two O(1) readings, so they
    /// hold far less of a sensor's noise than γ, which integrates it (see `DESIGN.md`).
    ///
    /// ```
    /// let mut l = learning::Learner::new(learning::LearnerConfig::new(1e-4, vec![0.5; 3])).unwrap();
    /// // Three neurons taking turns, 1, 2 and 3 time units each, for three periods.
    /// let mut t = 0.0;
    /// for _ in 0..3 {
    ///     for (j, on) in [1.0, 2.0, 3.0].into_iter().enumerate() {
    ///         for _ in 0..(on * 10.0) as usize {
    ///             let mut x = [0.01; 3];
    ///             x[j] = 0.98;
    ///             l.observe(t, &x).unwrap();
    ///             t += 0.1;
    ///         }
    ///     }
    /// }
    /// let d = l.observed_durations().unwrap();
    /// assert!((d[1] - 2.0).abs() < 0.11 && (d[2] - 3.0).abs() < 0.11, "{d:?}");
    /// ```
    pub fn observed_durations(&self) -> Option<Vec<f64>> {
        let on = &self.sensor.on_times;
        on.iter().all(|v| v.len() >= 2).then(|| {
            on.iter()
                .map(|v| crate::noise::median(&v.iter().copied().collect::<Vec<_>>()))
                .collect()
        })
    }

    /// The edge thresholds in force at the end of the last interval, per edge.
    ///
    /// ```
    /// let l = learning::Learner::new(learning::LearnerConfig::new(1e-4, vec![0.5; 3])).unwrap();
    /// assert_eq!(l.thresholds(), &[1e-6; 3]); // the noise-free level until an interval ends
    /// ```
    pub fn thresholds(&self) -> &[f64] {
        &self.sensor.thresholds
    }

    /// When the learner first judged itself converged (model time), from its own estimates.
    pub fn converged_at(&self) -> Option<f64> {
        self.converged_at
    }

    /// The edge threshold used at the end of the last interval.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// S1 iterations needed to find the teacher's wiring, once found.
    pub fn iterations(&self) -> Option<usize> {
        self.iterations
    }

    /// The event log: one report per finished interval (S2's bounded by
    /// `kept_tuning_reports`, the latest kept).
    pub fn events(&self) -> &[IterationReport] {
        &self.events
    }

    /// Intervals finished so far (whether or not their reports are still kept).
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// ε of the learner's network.
    pub fn epsilon(&self) -> f64 {
        self.config.epsilon
    }

    /// The first neuron of σ0 (0-based): the one the learner's own network starts on.
    pub fn first_neuron(&self) -> usize {
        self.config.initial_order.as_ref().map_or(0, |o| o[0])
    }

    /// The observations stopped for a while (a live sensor's gap) and resume with the next
    /// [`Learner::observe`]: nothing is integrated across the gap (the timing rule starts
    /// afresh at the next sample), and the interval under way is cut: its sums miss the gap, so
    /// it is not judged but restarted at the next reference onset (a rewiring iteration is not
    /// spent on it).
    ///
    /// ```
    /// use learning::{Learner, LearnerConfig};
    /// let mut learner = Learner::new(LearnerConfig::new(1e-4, vec![0.5; 3])).unwrap();
    /// learner.observe(0.0, &[0.9, 0.05, 0.05]).unwrap();
    /// learner.gap();
    /// // The next sample is 100 units later: no step of 100 units is integrated.
    /// learner.observe(100.0, &[0.05, 0.9, 0.05]).unwrap();
    /// assert_eq!(learner.gamma(), &[0.5, 0.5, 0.5]);
    /// ```
    pub fn gap(&mut self) {
        self.timing.forget_last();
        self.interval_cut = true;
        self.sensor.last_onset = None;
    }

    /// Feed one observation `x` of the teacher at time `t` (model units, increasing). Returns
    /// the report of an interval that ended with this sample.
    ///
    /// # Errors
    /// An observation of the wrong length or with a non-finite value.
    pub fn observe(&mut self, t: f64, x: &[f64]) -> Result<Option<IterationReport>, WlcError> {
        if x.len() != self.len() {
            return Err(WlcError::LengthMismatch {
                what: "an observation",
                got: x.len(),
                n: self.len(),
            });
        }
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(WlcError::CouplingOutOfRange {
                what: "observation x",
                index,
                value,
                allowed: "a finite activity",
            });
        }
        if self.sparse.is_some() {
            return Err(WlcError::MixedObservations {
                before: "active-set samples",
                got: "a full activity vector",
            });
        }
        self.dense_seen = true;
        let h = self.timing.last_t().map_or(0.0, |t0| t - t0);
        self.noise.observe(x);
        let sensor = &mut *self.sensor;
        sensor.estimator.observe(x);
        sensor.since_refresh += 1;
        if sensor.since_refresh >= NOISE_REFRESH {
            sensor.since_refresh = 0;
            self.refresh_noise();
        }
        let sensor = &mut *self.sensor;
        let x = match sensor.model.censored_mean() {
            Some(c) => {
                for (o, &v) in sensor.conditioned.iter_mut().zip(x) {
                    *o = if v == 0.0 { c } else { v };
                }
                &sensor.conditioned[..]
            }
            None => x,
        };
        if sensor.model.is_noisy() {
            sensor
                .expected
                .add(h, self.wiring.sigma(), x, &sensor.model);
        }
        self.timing
            .observe_into(self.wiring.sigma(), t, x, &mut self.delta_p);
        if self.phase != Phase::Warmup {
            self.regression.add(h, self.timing.gamma(), &self.delta_p);
        }
        let mut report = None;
        if let Some(onset) = self.onsets.observe(t, x) {
            let sensor = &mut *self.sensor;
            if let Some((neuron, since)) = sensor.last_onset {
                let kept = &mut sensor.on_times[neuron];
                if kept.len() == KEPT_ON_TIMES {
                    kept.pop_front();
                }
                kept.push_back(onset.t - since);
            }
            sensor.last_onset = Some((onset.neuron, onset.t));
            if onset.is_reference {
                report = self.end_interval(t);
            }
        }
        Ok(report)
    }

    /// Feed one sample of a teacher integrated on its active set
    /// ([`wlc::ActiveSetSolver::sparse_sample`]): the same learner as [`Learner::observe`] of
    /// the full vector, at O(members) work per sample instead of O(n). Edges with both neurons
    /// quiescent advance in closed form ([`crate::lazy`]: γ within ~1e-11 of the
    /// sample-by-sample rule). Times must increase.
    ///
    /// ```
    /// use learning::{Learner, LearnerConfig};
    /// use wlc::{ActiveSetSolver, Couplings, Network, Pathway, SparseSample, Tolerances, initial_state};
    /// let n = 30;
    /// let alpha: Vec<f64> = (0..n).map(|j| 0.3 + 0.4 * j as f64 / n as f64).collect();
    /// let net = Network::new(Pathway::ascending(n).unwrap(), Couplings::teacher(alpha).unwrap(), 1e-4).unwrap();
    /// let mut teacher = ActiveSetSolver::new(net, 0.0, &initial_state(n, 0, 1e-4), Tolerances::default()).unwrap();
    /// let (mut dense, mut sparse) = (Learner::new(LearnerConfig::new(1e-4, vec![0.5; n])).unwrap(),
    ///     Learner::new(LearnerConfig::new(1e-4, vec![0.5; n])).unwrap());
    /// let (mut x, mut s) = (vec![0.0; n], SparseSample::default());
    /// for k in 0..20_000 {
    ///     let t = k as f64 * 0.1;
    ///     teacher.advance_to(t).unwrap();
    ///     teacher.dense_x(t, &mut x);
    ///     teacher.sparse_sample(t, &mut s);
    ///     dense.observe(t, &x).unwrap();
    ///     sparse.observe_sparse(&s).unwrap();
    /// }
    /// sparse.settle();
    /// assert_eq!(dense.intervals(), sparse.intervals());
    /// for (a, b) in dense.gamma().iter().zip(sparse.gamma()) {
    ///     assert!((a - b).abs() < 1e-9);
    /// }
    /// ```
    ///
    /// # Errors
    /// A sample of another size or with a non-finite value, or one after full vectors.
    pub fn observe_sparse(
        &mut self,
        sample: &SparseSample,
    ) -> Result<Option<IterationReport>, WlcError> {
        if sample.len() != self.len() {
            return Err(WlcError::LengthMismatch {
                what: "an active-set sample",
                got: sample.len(),
                n: self.len(),
            });
        }
        if self.dense_seen {
            return Err(WlcError::MixedObservations {
                before: "full activity vectors",
                got: "an active-set sample",
            });
        }
        check_sparse(sample)?;
        let n = self.len();
        let mut state = self
            .sparse
            .take()
            .unwrap_or_else(|| Box::new(SparseState::new(n, self.config.switch_margin)));
        let warm = self.phase == Phase::Warmup;
        let onset = state.observe(
            sample,
            self.wiring.sigma(),
            &mut self.timing,
            (!warm).then_some(&mut self.regression),
        );
        state.observe_noise(&mut self.noise);
        let mut report = None;
        if let Some(onset) = onset
            && onset.is_reference
        {
            state.close_all(
                &mut self.timing,
                (!warm).then_some(&mut self.regression),
                false,
            );
            report = self.end_interval(sample.t);
            state.restart(self.wiring.sigma());
        }
        self.sparse = Some(state);
        Ok(report)
    }

    /// Put the sensor's latest noise estimate in force: the timing rule's drive correction,
    /// the clipped readings' replacement, the onset detector's hysteresis (four standard
    /// deviations of the difference of two readings at one half, where hand-overs cross).
    fn refresh_noise(&mut self) {
        if self.sparse.is_some() {
            return;
        }
        let model = self.sensor.estimator.model();
        self.sensor.model = model;
        self.timing.set_noise(model.is_noisy().then_some(model));
        let crossing = 4.0 * (2.0 * model.variance(0.5)).sqrt();
        self.onsets
            .set_margin(self.config.switch_margin.max(crossing));
    }

    fn end_interval(&mut self, t: f64) -> Option<IterationReport> {
        if self.dense_seen {
            self.refresh_noise();
        }
        let gamma = self.timing.gamma().to_vec();
        if std::mem::take(&mut self.interval_cut) && self.phase != Phase::Warmup {
            self.sensor.expected.finish();
            self.noise.clear();
            self.interval_start = t;
            self.regression.start(&gamma);
            return None;
        }
        if self.phase == Phase::Warmup {
            self.sensor.expected.finish();
            self.noise.clear();
            self.phase = Phase::Rewiring { iteration: 1 };
            self.interval_start = t;
            self.regression.start(&gamma);
            return None;
        }
        let fits = self.regression.finish();
        // The noise floor of this interval sets the decision level (see `EdgeCriterion`).
        self.noise_sd = self.noise.estimate();
        self.noise.clear();
        let expected = self.sensor.expected.finish();
        let (criterion, n, sd) = (self.config.criterion, self.len(), self.noise_sd);
        for (th, e) in self.sensor.thresholds.iter_mut().zip(&expected) {
            *th = criterion.threshold_with(n, sd, *e);
        }
        self.threshold = self
            .sensor
            .thresholds
            .iter()
            .copied()
            .fold(criterion.threshold_for(n, sd), f64::max);
        self.kappa = fits.iter().map(|f| f.mean_p).reduce(f64::min);
        let sigma = self.wiring.sigma().to_vec();
        let (mut newly_found, mut confirmed_before, mut wrong) = (vec![], vec![], vec![]);
        let mut omega = Vec::new();
        for (j, fit) in fits.iter().enumerate() {
            let edge = (j, sigma[j]);
            if fit.residual <= self.sensor.thresholds[j] {
                if self.confirmed[j] {
                    confirmed_before.push(edge);
                } else {
                    newly_found.push(edge);
                    self.confirmed[j] = true;
                }
            } else {
                wrong.push(edge);
                omega.push(j);
                self.confirmed[j] = false;
            }
        }
        // Under sensor noise a false edge's residual can fall among the true ones' and be
        // confirmed; it then holds a successor the shift needs, and Theorem 3's search stalls
        // for ever. Two iterations in a row that find no edge while edges are wrong release
        // the confirmed edge nearest its threshold into the shift. Exact observations never
        // get here: the criterion is right and the bound n − 1 holds.
        let stalled = newly_found.is_empty() && !omega.is_empty();
        let stalled_twice = stalled && self.sensor.stalled;
        self.sensor.stalled = stalled && matches!(self.phase, Phase::Rewiring { .. });
        if stalled_twice
            && self.sensor.model.is_noisy()
            && matches!(self.phase, Phase::Rewiring { .. })
            && let Some(j) = nearest_threshold(
                &fits,
                &self.sensor.thresholds,
                (0..fits.len()).filter(|&j| self.confirmed[j]),
            )
        {
            self.confirmed[j] = false;
            release(j, &sigma, &mut confirmed_before, &mut wrong, &mut omega);
        }
        // Every edge holding yet no single cycle through all motifs cannot be the teacher's
        // wiring (Theorem 2: it is one cycle): one edge was misjudged (noise). The confirmed
        // edge nearest its threshold goes back into the shift, so that tuning — and a learned
        // order — always mean one cycle. Exact observations never get here.
        if omega.is_empty()
            && !Pathway::from_successors(sigma.clone()).is_ok_and(|p| p.is_hamiltonian())
            && let Some(j) = nearest_threshold(&fits, &self.sensor.thresholds, 0..fits.len())
        {
            self.confirmed[j] = false;
            release(j, &sigma, &mut confirmed_before, &mut wrong, &mut omega);
        }
        let iteration = match self.phase {
            Phase::Rewiring { iteration } => iteration,
            _ => self.iterations.unwrap_or(0) + self.tuning_periods,
        };
        let report = IterationReport {
            iteration,
            phase: self.phase,
            t_start: self.interval_start,
            t_end: t,
            sigma,
            fits: fits.clone(),
            newly_found,
            confirmed_before,
            wrong,
        };
        self.phase = if omega.is_empty() {
            if let Phase::Rewiring { iteration } = self.phase {
                self.iterations = Some(iteration);
            }
            self.tuning_periods += 1;
            let converged = fits
                .iter()
                .zip(&gamma)
                .all(|(f, g)| (g - f.intercept).abs() < self.config.converged_tol);
            if converged {
                self.converged_at.get_or_insert(t);
                Phase::Converged
            } else {
                Phase::Tuning
            }
        } else {
            // Wrong edges (also any that stopped fitting during S2): shift and test again.
            self.wiring.shift(&omega);
            self.iterations = None;
            Phase::Rewiring {
                iteration: iteration + 1,
            }
        };
        self.last_fits = Some(fits);
        self.intervals += 1;
        self.events.push(report.clone());
        if let Some(keep) = self.config.kept_tuning_reports {
            let tuning = |r: &IterationReport| matches!(r.phase, Phase::Tuning | Phase::Converged);
            if self.events.iter().filter(|r| tuning(r)).count() > keep
                && let Some(first) = self.events.iter().position(tuning)
            {
                self.events.remove(first);
            }
        }
        self.interval_start = t;
        self.regression.start(&gamma);
        Some(report)
    }
}

/// The sparse state as serialized: nothing, or an error when there is one (its constants are
/// shared with the teacher's solver and are not the learner's to write).
#[cfg(feature = "serde")]
fn no_sparse<S: serde::Serializer>(
    sparse: &Option<Box<SparseState>>,
    s: S,
) -> Result<S::Ok, S::Error> {
    use serde::Serialize;
    match sparse {
        Some(_) => Err(serde::ser::Error::custom(
            "a learner fed active-set samples (observe_sparse) cannot be serialized",
        )),
        None => Option::<()>::None.serialize(s),
    }
}

#[cfg(feature = "serde")]
fn none_sparse<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<Box<SparseState>>, D::Error> {
    use serde::Deserialize;
    Option::<()>::deserialize(d).map(|_| None)
}

/// Among `edges`, the one whose residual is nearest its threshold (the largest
/// residual / threshold): the likeliest to have been misjudged.
fn nearest_threshold(
    fits: &[EdgeFit],
    thresholds: &[f64],
    edges: impl Iterator<Item = usize>,
) -> Option<usize> {
    edges.max_by(|&a, &b| {
        let ratio = |j: usize| fits[j].residual / thresholds[j];
        ratio(a).total_cmp(&ratio(b))
    })
}

/// Put edge `j` back into the shift: no longer confirmed, wrong, its neuron in Ω.
fn release(
    j: usize,
    sigma: &[usize],
    confirmed_before: &mut Vec<(usize, usize)>,
    wrong: &mut Vec<(usize, usize)>,
    omega: &mut Vec<usize>,
) {
    confirmed_before.retain(|e| e.0 != j);
    wrong.push((j, sigma[j]));
    omega.push(j);
}

/// A sample's members in range and every number finite.
fn check_sparse(sample: &SparseSample) -> Result<(), WlcError> {
    let n = sample.len();
    if let Some(&i) = sample.members.iter().find(|&&i| i >= n) {
        return Err(WlcError::NeuronOutOfRange {
            neuron: i as i64 + 1,
            n,
        });
    }
    if sample.members.len() != sample.x.len() {
        return Err(WlcError::LengthMismatch {
            what: "an active-set sample's member values",
            got: sample.x.len(),
            n: sample.members.len(),
        });
    }
    let bad = sample
        .members
        .iter()
        .zip(&sample.x)
        .find(|(_, v)| !v.is_finite())
        .map(|(&i, &v)| (i, v))
        .or_else(|| (!sample.sum.is_finite()).then_some((0, sample.sum)))
        .or_else(|| {
            sample
                .law
                .y
                .iter()
                .find(|y| !y.is_finite())
                .map(|&y| (0, y))
        });
    if let Some((index, value)) = bad {
        return Err(WlcError::CouplingOutOfRange {
            what: "observation x",
            index,
            value,
            allowed: "a finite activity",
        });
    }
    Ok(())
}
