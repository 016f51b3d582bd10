//! A network's limit cycle integrated once and played back for ever.
//!
//! # Why
//! A teacher network is autonomous and, after a short transient, runs on its stable limit
//! cycle: every period repeats the last one. A learner watches it for up to n + 40 periods,
//! so integrating every period again is almost all of the teacher's cost. A
//! [`PeriodicSolver`] integrates the network until one period has closed on itself, keeps
//! the dense output of that period's steps ([`RecordedCycle`]), and from then on answers
//! every sample from the recording, shifted by whole periods.
//!
//! # When a period counts as closed
//! The section is the onset of one neuron (the first one seen switching on), located by the
//! switch detector on the dense output. Two successive onsets at `t_a` and `t_b` close a
//! period when `max_i |ln x_i(t_b) − ln x_i(t_a)|` is at most [`CLOSURE_TOL`]. The transverse
//! contraction of a WLC cycle is strong (each saddle passage divides a deviation by about
//! `x/ε`): from the project's start (one neuron on, the rest at ε) the first comparison
//! fails (the start is not on the cycle), the next one closes to 1e-13…1e-11 at n = 13 to
//! 1000, and later laps stay within 1e-9 (the integrator's own step-to-step noise, seen on
//! the active set at n = 500 and 1000). The tolerance, 1e-8, sits above that noise and far
//! below anything the learner resolves; a period closes after about two. A winner above one
//! half is required as well (`WINNER_LN_X`). A network that has not closed after
//! [`MAX_LIVE_PERIODS`] onsets (one that is not periodic) is integrated live for ever, its
//! recording dropped.
//!
//! The seam where one lap joins the next sits halfway through the section neuron's on-time,
//! as far from a switch as the period allows: a seam on a switch would hide it from the
//! switch detector (the root sits on the boundary of two steps from different laps).
//!
//! # What the playback gets wrong
//! The recorded trajectory is the integrated one, so within a period it carries the same
//! error as live integration. Across periods two things differ from integrating on:
//! - a jump of at most [`CLOSURE_TOL`] in `ln x` where one lap joins the next;
//! - a phase error that grows by the error of the recorded period `T = t_b − t_a` each lap.
//!   `T` comes from two located switches (about 1e-13 relative each), and live integration
//!   drifts in phase by a similar amount per period; the equivalence tests of the sweep
//!   compare both ways to 1e-9 in on-times and 1e-8 in γ.
//!
//! Memory: one period's steps, `terms × dim` numbers each (dim = n under the full
//! integrator, members + 3 on the active set, rounded up to a multiple of four): about 0.4 MB
//! at n = 13, 60 MB at n = 1000; [`PeriodicSolver::with_history`] keeps the two periods or so
//! before the closing one too.

use super::{NetworkSolver, QuiescentLaw, SparseSample, Stats};
use super::{evaluate_block, evaluate_block_component};
use crate::durations::{Switch, SwitchTracker, Trajectory};
use crate::error::Result;
use crate::network::Network;
use crate::{Integration, LawConstants};
use std::sync::Arc;

/// Largest `|Δ ln x|` between two onsets of the section neuron for the period to count as
/// closed (module docs).
pub const CLOSURE_TOL: f64 = 1e-8;

/// `ln ½`: some neuron must pass one half in a recorded period. On a WLC cycle the winner
/// reaches about `1 − 2(n−1)ε` (0.88 at n = 500, ε = 1e-4); a spiral into the interior
/// fixed point, whose onsets also come closer and closer, stays near `x* ≈ 1/(2n − 1)`.
const WINNER_LN_X: f64 = -std::f64::consts::LN_2;

/// Onsets of the section neuron after which a network that has not closed a period is
/// integrated live for ever.
pub const MAX_LIVE_PERIODS: usize = 8;

/// Model time without a switch after which the search gives up (a network settling into a
/// fixed point): [`crate::MeasureOptions`]' default `max_quiet`.
pub const MAX_QUIET: f64 = 5000.0;

/// One recorded step: where its dense output is, and (on the active set) its members.
#[derive(Debug, Clone)]
struct RecordedStep {
    t_prev: f64,
    h: f64,
    at: usize,
    dim: usize,
    // Index into `RecordedCycle::member_sets` (active set only).
    set: usize,
    // The quiescent neurons' (count, Σa, Σb) (active set only).
    quiescent: [f64; 3],
}

impl RecordedStep {
    fn end(&self) -> f64 {
        self.t_prev + self.h
    }
}

/// One period of a network's limit cycle: the dense output of the steps that cover
/// `[start, start + period]`, as the integrator built it.
///
/// ```
/// use wlc::{Couplings, Integration, Network, NetworkSolver, Pathway, PeriodicSolver, Tolerances, initial_state};
/// let net = Network::new(Pathway::ascending(4).unwrap(),
///     Couplings::teacher(vec![0.3, 0.5, 0.7, 0.4]).unwrap(), 1e-4).unwrap();
/// let live = NetworkSolver::new(net, 0.0, &initial_state(4, 0, 1e-4), Tolerances::default(),
///     Integration::Full).unwrap();
/// let mut s = PeriodicSolver::new(live);
/// while !s.is_playing() { s.step().unwrap(); }
/// let cycle = s.cycle().unwrap();
/// assert!(cycle.period() > 20.0 && cycle.steps() > 10);
/// ```
#[derive(Debug, Clone)]
pub struct RecordedCycle {
    n: usize,
    start: f64,
    period: f64,
    steps: Vec<RecordedStep>,
    coefficients: Vec<f64>,
    member_sets: Vec<Vec<usize>>,
    constants: Option<Arc<LawConstants>>,
    epsilon: f64,
    // The CPU has AVX2 (see `full_x_avx2`).
    avx2: bool,
    // Where the live integration started, and whether the steps begin there.
    t0: f64,
    from_start: bool,
}

impl RecordedCycle {
    fn new(n: usize, epsilon: f64, t0: f64) -> Self {
        Self {
            t0,
            from_start: true,
            n,
            start: 0.0,
            period: 0.0,
            steps: Vec::new(),
            coefficients: Vec::new(),
            member_sets: Vec::new(),
            constants: None,
            epsilon,
            #[cfg(target_arch = "x86_64")]
            avx2: std::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            avx2: false,
        }
    }

    fn clear(&mut self) {
        self.from_start = false;
        self.steps.clear();
        self.coefficients.clear();
        self.member_sets.clear();
    }

    /// Copy the last step of `live`.
    fn record(&mut self, live: &NetworkSolver) {
        let at = self.coefficients.len();
        match live {
            NetworkSolver::Full(s) => {
                let (t_prev, h) = s.last_step();
                s.copy_dense(&mut self.coefficients);
                self.steps.push(RecordedStep {
                    t_prev,
                    h,
                    at,
                    dim: self.n,
                    set: 0,
                    quiescent: [0.0; 3],
                });
            }
            NetworkSolver::ActiveSet(s) => {
                let (t_prev, h) = s.copy_dense(&mut self.coefficients);
                let (members, quiescent, constants) = s.record_parts();
                if self.member_sets.last().is_none_or(|m| m != members) {
                    self.member_sets.push(members.to_vec());
                }
                if self.constants.is_none() {
                    self.constants = Some(Arc::clone(constants));
                }
                self.steps.push(RecordedStep {
                    t_prev,
                    h,
                    at,
                    dim: members.len() + 3,
                    set: self.member_sets.len() - 1,
                    quiescent,
                });
            }
        }
    }

    /// The period (model time units).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The onset that starts the recorded period (model time units).
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Recorded steps.
    pub fn steps(&self) -> usize {
        self.steps.len()
    }

    /// Numbers held (dense-output coefficients), a measure of its memory.
    pub fn coefficients(&self) -> usize {
        self.coefficients.len()
    }

    fn block(&self, k: usize) -> &[f64] {
        let st = &self.steps[k];
        let terms_len = self.terms_len(k);
        &self.coefficients[st.at..st.at + terms_len]
    }

    fn terms_len(&self, k: usize) -> usize {
        match self.steps.get(k + 1) {
            Some(next) => next.at - self.steps[k].at,
            None => self.coefficients.len() - self.steps[k].at,
        }
    }

    fn members(&self, k: usize) -> &[usize] {
        match self.constants {
            Some(_) => &self.member_sets[self.steps[k].set],
            None => &[],
        }
    }

    /// `u_i` of step `k` at recorded time `tau`.
    fn u_at(&self, k: usize, i: usize, tau: f64) -> f64 {
        let st = &self.steps[k];
        let s = (tau - st.t_prev) / st.h;
        match &self.constants {
            None => evaluate_block_component(self.block(k), st.dim, i, s),
            Some(c) => match self.members(k).iter().position(|&m| m == i) {
                Some(slot) => evaluate_block_component(self.block(k), st.dim, slot, s),
                None => self.law(k, s).x(c.a[i], c.b[i]).ln(),
            },
        }
    }

    fn law(&self, k: usize, s: f64) -> QuiescentLaw {
        let st = &self.steps[k];
        let m = st.dim - 3;
        let y = std::array::from_fn(|j| evaluate_block_component(self.block(k), st.dim, m + j, s));
        QuiescentLaw {
            y,
            epsilon: self.epsilon,
        }
    }

    /// `x(t)` of every neuron at recorded time `tau` in step `k`, exactly as the live solver's
    /// `dense_x` computed it.
    fn dense_x(&self, k: usize, tau: f64, out: &mut [f64]) {
        let st = &self.steps[k];
        let s = (tau - st.t_prev) / st.h;
        match &self.constants {
            None => {
                #[cfg(target_arch = "x86_64")]
                if self.avx2 {
                    // SAFETY: `avx2` was set from the CPU's features.
                    unsafe { full_x_avx2(self.block(k), s, out) };
                    return;
                }
                full_x(self.block(k), s, out);
            }
            Some(c) => {
                let law = self.law(k, s);
                for ((o, &a), &b) in out.iter_mut().zip(&c.a).zip(&c.b) {
                    *o = law.x(a, b);
                }
                for (slot, &i) in self.members(k).iter().enumerate() {
                    let u = evaluate_block_component(self.block(k), st.dim, slot, s);
                    out[i] = crate::fastexp::exp(u);
                }
            }
        }
    }

    /// The active set's sample at recorded time `tau` in step `k`, as
    /// [`crate::ActiveSetSolver::sparse_sample`] computed it; false under the full integrator.
    fn sparse_sample(&self, k: usize, tau: f64, t: f64, out: &mut SparseSample) -> bool {
        let Some(constants) = &self.constants else {
            return false;
        };
        let st = &self.steps[k];
        let s = (tau - st.t_prev) / st.h;
        out.t = t;
        out.members.clear();
        out.members.extend_from_slice(self.members(k));
        out.x.resize(st.dim, 0.0);
        #[cfg(target_arch = "x86_64")]
        let y = if self.avx2 {
            // SAFETY: `avx2` was set from the CPU's features.
            unsafe { members_x_avx2(self.block(k), s, &mut out.x) }
        } else {
            members_x(self.block(k), s, &mut out.x)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let y = members_x(self.block(k), s, &mut out.x);
        out.law = QuiescentLaw {
            y,
            epsilon: self.epsilon,
        };
        let [q0, q1, q2] = st.quiescent;
        let [y0, y1, y2] = out.law.y;
        let e = self.epsilon;
        out.sum = out.x.iter().sum::<f64>() + e * (q0 * y0 + e * (q1 * y1 + e * q2 * y2));
        if !Arc::ptr_eq(&out.constants, constants) {
            out.constants = Arc::clone(constants);
        }
        true
    }
}

/// Every neuron's `x` from a full network's step: [`evaluate_block`] and the branch-free
/// `exp`, the operations of [`crate::Solver::dense_x`] in its order.
#[inline(always)]
fn full_x(block: &[f64], s: f64, out: &mut [f64]) {
    evaluate_block(block, s, out);
    for v in out.iter_mut() {
        *v = crate::fastexp::exp(*v);
    }
}

/// [`full_x`] in 256-bit vectors. Without fused multiply-adds, so that it rounds as the
/// baseline build does: the playback gives the live solver's bits. The playback's samples
/// are most of what a replayed teacher costs.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn full_x_avx2(block: &[f64], s: f64, out: &mut [f64]) {
    full_x(block, s, out);
}

/// An active-set step's members' `x` into `x` (which comes in with the step's length,
/// members + 3, and leaves with the members'), and the law's Y: the operations of
/// [`crate::ActiveSetSolver::sparse_sample`] in its order.
#[inline(always)]
fn members_x(block: &[f64], s: f64, x: &mut Vec<f64>) -> [f64; 3] {
    evaluate_block(block, s, x);
    let m = x.len() - 3;
    let y = [x[m], x[m + 1], x[m + 2]];
    x.truncate(m);
    for v in x.iter_mut() {
        *v = crate::fastexp::exp(*v);
    }
    y
}

/// [`members_x`] in 256-bit vectors, without fused multiply-adds (as [`full_x_avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn members_x_avx2(block: &[f64], s: f64, x: &mut Vec<f64>) -> [f64; 3] {
    members_x(block, s, x)
}

/// Integrating live while looking for a period that closes.
#[derive(Debug, Clone)]
struct Search {
    tracker: SwitchTracker,
    switches: Vec<Switch>,
    section: Option<usize>,
    // The last onset of the section neuron and ln x there.
    anchor: Option<(f64, Vec<f64>)>,
    // The first switch after the anchor (the section neuron turning off).
    next_switch: Option<f64>,
    // The largest ln x of any neuron since the anchor.
    peak: f64,
    // A period has closed at this onset; recording goes on to the seam one lap on.
    closed: Option<f64>,
    // The last switch seen (or the start).
    last_switch: f64,
    onsets: usize,
    // Keep every step from the start, so that the playback can be rewound to it.
    history: bool,
    cycle: RecordedCycle,
    scratch: Vec<f64>,
}

/// Playing the recording: the current virtual step `[lo, hi]` is recorded step `step` shifted
/// by `lap` periods.
#[derive(Debug, Clone)]
struct Playback {
    cycle: RecordedCycle,
    // The recorded step that holds the seam, where each lap starts.
    first: usize,
    step: usize,
    lap: f64,
    lo: f64,
    hi: f64,
}

impl Playback {
    fn tau(&self, t: f64) -> f64 {
        t - self.lap * self.cycle.period
    }

    fn window_end(&self) -> f64 {
        self.cycle.start + self.cycle.period
    }

    /// Position on the recorded step that holds `t − lap·T`, the virtual step starting at `t`.
    fn seek(&mut self, t: f64) {
        let start = self.cycle.start;
        self.first = self
            .cycle
            .steps
            .iter()
            .position(|s| s.end() > start)
            .unwrap_or(0);
        let tau = self.tau(t);
        self.step = self
            .cycle
            .steps
            .iter()
            .position(|s| s.end() > tau)
            .unwrap_or(self.cycle.steps.len() - 1);
        self.lo = t;
        self.hi = self.virtual_end();
    }

    fn virtual_end(&self) -> f64 {
        let end = self.cycle.steps[self.step].end().min(self.window_end());
        end + self.lap * self.cycle.period
    }

    fn advance(&mut self) -> f64 {
        loop {
            let last = self.cycle.steps[self.step].end() >= self.window_end()
                || self.step + 1 == self.cycle.steps.len();
            if last {
                self.lap += 1.0;
                self.step = self.first;
            } else {
                self.step += 1;
            }
            self.lo = self.hi;
            let hi = self.virtual_end();
            if hi > self.lo {
                self.hi = hi;
                return hi;
            }
        }
    }
}

#[derive(Debug, Clone)]
enum Mode {
    Live,
    Searching(Box<Search>),
    // A period has closed in the live step just taken, which still serves its samples; the
    // playback starts with the next step.
    Ready(Box<Playback>),
    Playing(Box<Playback>),
}

/// A [`NetworkSolver`] that, once its network has closed a period, plays that period back
/// instead of integrating it again (module docs): the same samples and switches at a small
/// fraction of the cost.
///
/// ```
/// use wlc::{Couplings, Integration, Network, NetworkSolver, Pathway, PeriodicSolver, Tolerances, initial_state};
/// let net = Network::new(Pathway::from_order(&[1, 3, 2, 4]).unwrap(),
///     Couplings::teacher(vec![0.3, 0.5, 0.7, 0.4]).unwrap(), 1e-4).unwrap();
/// let x0 = initial_state(4, 0, 1e-4);
/// let live = || NetworkSolver::new(net.clone(), 0.0, &x0, Tolerances::default(), Integration::Full).unwrap();
/// let (mut played, mut integrated) = (PeriodicSolver::new(live()), live());
/// let (mut a, mut b) = (vec![0.0f64; 4], vec![0.0f64; 4]);
/// for k in 1..=400 {
///     let t = k as f64 * 5.0;
///     while played.t() < t { played.step().unwrap(); }
///     played.dense_x(t, &mut a);
///     integrated.sample(t, &mut b).unwrap();
///     assert!(a.iter().zip(&b).all(|(p, q)| ((p - q) / q).abs() < 1e-6));
/// }
/// assert!(played.is_playing());
/// assert!(played.stats().accepted < integrated.stats().accepted / 3);
/// ```
#[derive(Debug, Clone)]
pub struct PeriodicSolver {
    live: NetworkSolver,
    mode: Mode,
}

impl PeriodicSolver {
    /// Integrate `live` until a period closes, then play it back.
    pub fn new(live: NetworkSolver) -> Self {
        Self::searching(live, false)
    }

    /// [`PeriodicSolver::new`], keeping every step from the start as well, so that once a
    /// period has closed the solver can go back to the start ([`PeriodicSolver::rewind`])
    /// and play the whole trajectory from there: what it integrated, then the laps. Holds
    /// about two periods more than [`PeriodicSolver::new`].
    pub fn with_history(live: NetworkSolver) -> Self {
        Self::searching(live, true)
    }

    fn searching(live: NetworkSolver, history: bool) -> Self {
        let x = live.x();
        let (n, epsilon) = (live.len(), live.network().epsilon());
        Self {
            mode: Mode::Searching(Box::new(Search {
                tracker: SwitchTracker::new(&x),
                switches: Vec::new(),
                section: None,
                anchor: None,
                next_switch: None,
                peak: f64::NEG_INFINITY,
                closed: None,
                last_switch: live.t(),
                onsets: 0,
                history,
                cycle: RecordedCycle::new(n, epsilon, live.t()),
                scratch: vec![0.0; n],
            })),
            live,
        }
    }

    /// `live` integrated for ever, as a plain [`NetworkSolver`] is (the reference).
    pub fn integrated(live: NetworkSolver) -> Self {
        Self {
            live,
            mode: Mode::Live,
        }
    }

    /// The live solver inside, any recording dropped. After playback has started it stands
    /// where the live integration stopped, not at [`PeriodicSolver::t`].
    pub fn into_live(self) -> NetworkSolver {
        self.live
    }

    /// Step until a period has closed and return it; `None` for a network that has not
    /// closed one after [`MAX_LIVE_PERIODS`] onsets or has not switched for [`MAX_QUIET`]
    /// (or one integrated live for ever). The
    /// cheapest exact period of a network's limit cycle from a given start: about one period
    /// and a half of integration.
    ///
    /// ```
    /// use wlc::{Couplings, Integration, MeasureOptions, Network, NetworkSolver, Pathway, PeriodicSolver, Tolerances, initial_state, measure_durations};
    /// let net = Network::new(Pathway::from_order(&[1, 3, 2, 4]).unwrap(),
    ///     Couplings::teacher(vec![0.3, 0.5, 0.7, 0.4]).unwrap(), 1e-4).unwrap();
    /// let live = NetworkSolver::new(net.clone(), 0.0, &initial_state(4, 2, 1e-4),
    ///     Tolerances::default(), Integration::Full).unwrap();
    /// let period = PeriodicSolver::new(live).close().unwrap().unwrap();
    /// let measured = measure_durations(&net, &MeasureOptions::default()).unwrap().period;
    /// assert!((period - measured).abs() < 1e-9 * measured);
    /// ```
    ///
    /// # Errors
    /// As [`crate::Solver::step_towards`].
    pub fn close(&mut self) -> Result<Option<f64>> {
        while let Mode::Searching(_) = self.mode {
            self.step()?;
        }
        Ok(self.cycle().map(RecordedCycle::period))
    }

    /// Go back to the start and play from there, once a period has closed under
    /// [`PeriodicSolver::with_history`]: the next [`PeriodicSolver::step`] is the first step
    /// again, and every sample from then on is the one the live integration gave, then the
    /// laps. False (and nothing changed) without a closed period or without history.
    ///
    /// ```
    /// use wlc::{Couplings, Integration, Network, NetworkSolver, Pathway, PeriodicSolver, Tolerances, initial_state};
    /// let net = Network::new(Pathway::from_order(&[1, 3, 2, 4]).unwrap(),
    ///     Couplings::teacher(vec![0.3, 0.5, 0.7, 0.4]).unwrap(), 1e-4).unwrap();
    /// let x0 = initial_state(4, 0, 1e-4);
    /// let live = || NetworkSolver::new(net.clone(), 0.0, &x0, Tolerances::default(), Integration::Full).unwrap();
    /// let mut played = PeriodicSolver::with_history(live());
    /// let period = played.close().unwrap().unwrap();
    /// assert!(played.rewind());
    /// let (mut again, mut a, mut b) = (live(), vec![0.0; 4], vec![0.0; 4]);
    /// for k in 0..=100 {
    ///     let t = k as f64 * 0.02 * period;
    ///     played.sample(t, &mut a).unwrap();
    ///     again.sample(t, &mut b).unwrap();
    ///     assert_eq!(a, b); // the recorded steps, bit for bit
    /// }
    /// ```
    pub fn rewind(&mut self) -> bool {
        let history_from_start =
            |c: &RecordedCycle| c.steps.first().map(|s| s.t_prev) == Some(c.t0) && c.from_start;
        match std::mem::replace(&mut self.mode, Mode::Live) {
            Mode::Ready(mut p) | Mode::Playing(mut p) if history_from_start(&p.cycle) => {
                p.lap = 0.0;
                p.seek(p.cycle.t0);
                p.step = 0;
                p.lo = p.cycle.t0;
                p.hi = p.virtual_end();
                self.mode = Mode::Playing(p);
                true
            }
            other => {
                self.mode = other;
                false
            }
        }
    }

    /// True once a period has closed: every step after the current one is played back.
    pub fn is_playing(&self) -> bool {
        matches!(self.mode, Mode::Ready(_) | Mode::Playing(_))
    }

    /// The recorded period, once one has closed.
    pub fn cycle(&self) -> Option<&RecordedCycle> {
        match &self.mode {
            Mode::Ready(p) | Mode::Playing(p) => Some(&p.cycle),
            _ => None,
        }
    }

    /// `Full` or `ActiveSet`: how the live part is integrated.
    pub fn integration(&self) -> Integration {
        self.live.integration()
    }

    /// Number of neurons.
    pub fn len(&self) -> usize {
        self.live.len()
    }

    /// Always false (n ≥ 3).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The network.
    pub fn network(&self) -> &Network {
        self.live.network()
    }

    /// End of the current step.
    pub fn t(&self) -> f64 {
        match &self.mode {
            Mode::Playing(p) => p.hi,
            _ => self.live.t(),
        }
    }

    /// The integrator's work counters (playback steps cost no right-hand side and are not
    /// counted).
    pub fn stats(&self) -> Stats {
        self.live.stats()
    }

    /// One step: integrated while live, the next recorded step once playing.
    ///
    /// # Errors
    /// As [`crate::Solver::step_towards`].
    pub fn step(&mut self) -> Result<f64> {
        match &mut self.mode {
            Mode::Playing(p) => return Ok(p.advance()),
            Mode::Ready(_) => {
                let Mode::Ready(mut p) = std::mem::replace(&mut self.mode, Mode::Live) else {
                    unreachable!("ready")
                };
                p.seek(self.live.t());
                let t = p.hi;
                self.mode = Mode::Playing(p);
                return Ok(t);
            }
            _ => {}
        }
        let t = self.live.step()?;
        if let Mode::Searching(search) = &mut self.mode {
            match search.after_step(&self.live) {
                Found::Nothing => {}
                Found::Cycle => {
                    let Mode::Searching(search) = std::mem::replace(&mut self.mode, Mode::Live)
                    else {
                        unreachable!("searching")
                    };
                    self.mode = Mode::Ready(Box::new(Playback {
                        cycle: search.cycle,
                        first: 0,
                        step: 0,
                        lap: 1.0,
                        lo: t,
                        hi: t,
                    }));
                }
                Found::NotPeriodic => self.mode = Mode::Live,
            }
        }
        Ok(t)
    }

    /// `x(t)` of the current step, `t` in `[t_prev, t]`.
    pub fn dense_x(&self, t: f64, out: &mut [f64]) {
        match &self.mode {
            Mode::Playing(p) => p.cycle.dense_x(p.step, p.tau(t), out),
            _ => self.live.dense_x(t, out),
        }
    }

    /// The active set's sample at `t` in the current step; false under the full integrator.
    pub fn sparse_sample(&self, t: f64, out: &mut SparseSample) -> bool {
        match &self.mode {
            Mode::Playing(p) => p.cycle.sparse_sample(p.step, p.tau(t), t, out),
            _ => self.live.sparse_sample(t, out),
        }
    }

    /// Step to `t` if needed and write `x(t)` into `out`.
    ///
    /// # Errors
    /// As [`crate::Solver::step_towards`].
    pub fn sample(&mut self, t: f64, out: &mut [f64]) -> Result<()> {
        while self.t() < t {
            self.step()?;
        }
        self.dense_x(t, out);
        Ok(())
    }

    /// The activity at the end of the current step.
    pub fn x(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.len()];
        match &self.mode {
            Mode::Playing(p) => p.cycle.dense_x(p.step, p.tau(p.hi), &mut x),
            _ => x = self.live.x(),
        }
        x
    }
}

enum Found {
    Nothing,
    Cycle,
    NotPeriodic,
}

impl Search {
    /// Record the step just taken and look for the section's onsets in it.
    fn after_step(&mut self, live: &NetworkSolver) -> Found {
        if self.anchor.is_some() || self.history {
            self.cycle.record(live);
            for c in 0..live.contenders() {
                self.peak = self.peak.max(live.u_end(live.contender(c)));
            }
        }
        if let Some(seam) = self.closed {
            return if live.t() >= seam + self.cycle.period {
                Found::Cycle
            } else {
                Found::Nothing
            };
        }
        let before = self.switches.len();
        self.tracker.scan(live, &mut self.switches);
        if self.switches.len() == before && live.t() - self.last_switch > MAX_QUIET {
            return Found::NotPeriodic;
        }
        for k in before..self.switches.len() {
            let s = self.switches[k];
            self.last_switch = s.t;
            if self.anchor.is_some() && self.next_switch.is_none() {
                self.next_switch = Some(s.t);
            }
            if *self.section.get_or_insert(s.to) != s.to {
                continue;
            }
            self.onsets += 1;
            live.dense_x(s.t, &mut self.scratch);
            for v in self.scratch.iter_mut() {
                *v = v.ln();
            }
            if let (Some((t_a, ln_a)), Some(off)) = (&self.anchor, self.next_switch) {
                let gap = ln_a
                    .iter()
                    .zip(&self.scratch)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                // A winner above one half rules out a slow spiral into a fixed point.
                if gap <= CLOSURE_TOL && self.peak >= WINNER_LN_X {
                    // The seam halfway through the section neuron's on-time, as far from a
                    // switch as the period allows, so that no switch falls on it.
                    let seam = t_a + 0.5 * (off - t_a);
                    self.cycle.start = seam;
                    self.cycle.period = s.t - t_a;
                    self.closed = Some(seam);
                    return Found::Nothing;
                }
            }
            if self.onsets >= MAX_LIVE_PERIODS {
                return Found::NotPeriodic;
            }
            // Start a new recording at this onset, with the step that holds it.
            self.anchor = Some((s.t, self.scratch.clone()));
            self.next_switch = None;
            self.peak = f64::NEG_INFINITY;
            if !self.history {
                self.cycle.clear();
                self.cycle.record(live);
            }
        }
        // Only the switches of this step are needed next time.
        self.switches.clear();
        Found::Nothing
    }
}

impl Trajectory for PeriodicSolver {
    fn t(&self) -> f64 {
        PeriodicSolver::t(self)
    }
    fn t_prev(&self) -> f64 {
        match &self.mode {
            Mode::Playing(p) => p.lo,
            _ => self.live.t_prev(),
        }
    }
    fn contenders(&self) -> usize {
        match &self.mode {
            Mode::Playing(p) if p.cycle.constants.is_some() => p.cycle.members(p.step).len(),
            Mode::Playing(p) => p.cycle.n,
            _ => self.live.contenders(),
        }
    }
    fn contender(&self, k: usize) -> usize {
        match &self.mode {
            Mode::Playing(p) if p.cycle.constants.is_some() => p.cycle.members(p.step)[k],
            Mode::Playing(_) => k,
            _ => self.live.contender(k),
        }
    }
    fn u_end(&self, i: usize) -> f64 {
        match &self.mode {
            Mode::Playing(p) => p.cycle.u_at(p.step, i, p.tau(p.hi)),
            _ => self.live.u_end(i),
        }
    }
    fn u_at(&self, i: usize, t: f64) -> f64 {
        match &self.mode {
            Mode::Playing(p) => p.cycle.u_at(p.step, i, p.tau(t)),
            _ => self.live.u_at(i, t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Couplings, Pathway, Tolerances, initial_state};

    fn teacher(n: usize, seed: u64) -> Network {
        let alpha: Vec<f64> = (0..n)
            .map(|j| 0.15 + 0.7 * ((j as u64 * 7919 + seed) % 97) as f64 / 97.0)
            .collect();
        Network::new(
            Pathway::random_cycle(n, seed).unwrap(),
            Couplings::teacher(alpha).unwrap(),
            1e-4,
        )
        .unwrap()
    }

    /// Samples and switches of the playback against live integration, over `periods`.
    fn compare(n: usize, integration: Integration, periods: f64) -> (f64, f64) {
        let net = teacher(n, 7);
        let x0 = initial_state(n, 0, 1e-4);
        let live = || NetworkSolver::new(net.clone(), 0.0, &x0, Tolerances::default(), integration);
        let mut played = PeriodicSolver::new(live().unwrap());
        let mut integrated = PeriodicSolver::integrated(live().unwrap());
        let (mut tp, mut ti) = (SwitchTracker::new(&x0), SwitchTracker::new(&x0));
        let (mut sp, mut si) = (Vec::new(), Vec::new());
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        let mut worst_x = 0.0f64;
        let t_end = periods * 18.0 * n as f64;
        let mut t = 0.0;
        while t < t_end {
            t += 0.37;
            for (s, tr, out) in [
                (&mut played, &mut tp, &mut sp),
                (&mut integrated, &mut ti, &mut si),
            ] {
                while s.t() < t {
                    s.step().unwrap();
                    tr.scan(&*s, out);
                }
            }
            played.dense_x(t, &mut a);
            integrated.dense_x(t, &mut b);
            for (p, q) in a.iter().zip(&b) {
                assert!(*p > 0.0 && p.is_finite(), "x = {p} at t = {t}");
                worst_x = worst_x.max(((p - q) / q).abs());
            }
        }
        assert!(played.is_playing(), "n {n}: no period closed");
        assert_eq!(sp.len(), si.len());
        let mut worst_t = 0.0f64;
        for (p, q) in sp.iter().zip(&si) {
            assert_eq!((p.from, p.to), (q.from, q.to));
            worst_t = worst_t.max((p.t - q.t).abs());
        }
        let cycle = played.cycle().unwrap();
        eprintln!(
            "n {n} {}: {} switches, period {:.12} closed at {:.3}, {} steps recorded; x gap {worst_x:.1e} relative, switch times {worst_t:.1e}",
            integration.name(),
            sp.len(),
            cycle.period(),
            cycle.start(),
            cycle.steps(),
        );
        (worst_x, worst_t)
    }

    #[test]
    fn playback_follows_live_integration_under_the_full_integrator() {
        let (x, t) = compare(7, Integration::Full, 30.0);
        // Phase drift of ~1e-12 per period times the local rate of change of ln x (≤ 1).
        assert!(x < 1e-7, "x gap {x:e}");
        assert!(t < 1e-7, "switch-time gap {t:e}");
    }

    #[test]
    fn playback_follows_live_integration_on_the_active_set() {
        let (x, t) = compare(40, Integration::ActiveSet, 12.0);
        assert!(x < 1e-6, "x gap {x:e}");
        assert!(t < 1e-6, "switch-time gap {t:e}");
    }

    #[test]
    fn one_lap_on_the_playback_repeats_the_recorded_period() {
        let net = teacher(6, 3);
        let x0 = initial_state(6, 0, 1e-4);
        let live = || {
            NetworkSolver::new(
                net.clone(),
                0.0,
                &x0,
                Tolerances::default(),
                Integration::Full,
            )
            .unwrap()
        };
        let mut played = PeriodicSolver::new(live());
        while !played.is_playing() {
            played.step().unwrap();
        }
        let cycle = played.cycle().unwrap().clone();
        let (start, period) = (cycle.start(), cycle.period());
        // The same integration again gives the recorded steps; sample it across the
        // recorded period and the playback one, two and five laps on.
        let mut again = live();
        let (mut a, mut b) = (vec![0.0; 6], vec![0.0; 6]);
        let taus: Vec<f64> = (1..40).map(|k| start + period * k as f64 / 40.0).collect();
        let recorded: Vec<Vec<f64>> = taus
            .iter()
            .map(|&tau| {
                again.sample(tau, &mut a).unwrap();
                a.clone()
            })
            .collect();
        for lap in [1.0, 2.0, 5.0] {
            for (tau, want) in taus.iter().zip(&recorded) {
                played.sample(tau + lap * period, &mut b).unwrap();
                for (p, q) in b.iter().zip(want) {
                    // Only the rounding of t − lap·T separates them.
                    assert!(((p - q) / q).abs() < 1e-12, "lap {lap}: {p} against {q}");
                }
            }
        }
    }

    #[test]
    fn a_long_cycle_closes_in_about_two_periods() {
        // At n = 500 the winner only reaches ~0.88 (1 − 2(n−1)ε).
        let n = 500;
        let live = NetworkSolver::new(
            teacher(n, 11),
            0.0,
            &initial_state(n, 0, 1e-4),
            Tolerances::default(),
            Integration::ActiveSet,
        )
        .unwrap();
        let mut s = PeriodicSolver::new(live);
        let period = s.close().unwrap().expect("the cycle closes");
        assert!(s.t() < 2.5 * period, "closed at {} periods", s.t() / period);
    }

    #[test]
    fn a_network_that_never_closes_stays_live() {
        // ε large enough that the cycle is a stable interior point: no switches at all.
        let net = Network::new(
            Pathway::ascending(3).unwrap(),
            Couplings::teacher(vec![0.5; 3]).unwrap(),
            0.3,
        )
        .unwrap();
        let x0 = [0.4, 0.3, 0.3];
        let live =
            NetworkSolver::new(net, 0.0, &x0, Tolerances::default(), Integration::Full).unwrap();
        let mut s = PeriodicSolver::new(live);
        s.advance(500.0);
        assert!(!s.is_playing());
        // Without switches the search gives up after MAX_QUIET instead of stepping for ever.
        assert_eq!(s.close().unwrap(), None);
        // Its damped oscillation still swaps the leader a few times early on.
        assert!(
            s.t() > MAX_QUIET && s.t() < 2.0 * MAX_QUIET,
            "gave up at t = {}",
            s.t()
        );
    }

    impl PeriodicSolver {
        fn advance(&mut self, t: f64) {
            while self.t() < t {
                self.step().unwrap();
            }
        }
    }
}
