//! Active-set integration of a WLC network: DOP853 on the few neurons that move, one shared
//! law for all the others.
//!
//! # The quiescent law
//! At any moment one neuron is on, its successor rises, and every other neuron `i` sits near
//! ε. Writing `x_i = ε y_i`, paper eq. 3 reads exactly
//!
//! `y_i' = g y_i + 1 + ε y_i (y_i + c_i y_p)`, with `g = 1 − 2Σx`, `c_i = 2 − α_p`, `p` the
//! predecessor of `i`.
//!
//! `g` is one function of time for all neurons; only the O(ε) term tells them apart. Expanding
//! `y_i = Y0 + ε a_i Y1 + ε² b_i Y2 + O(ε³)` and matching powers of ε gives three shared
//! equations and two constants per neuron:
//!
//! `Y0' = g Y0 + 1`, `Y1' = g Y1 + Y0²`, `Y2' = g Y2 + Y0 Y1`,
//! `a_i = 1 + c_i`, `b_i = (1 + c_i)(2 + c_i) + c_i (1 + c_p)`,
//!
//! valid while `i`, `p` and `p`'s predecessor all follow the law. The neglected term is
//! `ε³ (a_i b_i + …) Y0 Y1²`-sized: a relative error of order `C ε³` in each quiescent x_i
//! (C ≈ 50 for couplings in (0, 1)), hence an error of order `n ε · C ε³` in Σx. Both are
//! below the integrator's own tolerance for ε ≤ 1e-4 (measured in the tests against the full
//! integrator); [`Integration::Auto`] picks this solver only there.
//!
//! # Who is active
//! The members integrated in full (in `u = ln x`, with the same error control as [`Solver`])
//! are
//! - the leader (the most active neuron) and its `K` successors along the pathway: the
//!   successor rises at `1 − α` and drags its own successor's `y` away from the law by O(1), the
//!   next by O(ε), …, the k-th by O(ε^{k−2}); `K = 2 + ⌈ln(atol/10) / ln ε⌉` (at least 3)
//!   keeps the first neuron left to the law within a tenth of `atol`;
//! - every neuron that has not yet come back to the law: a neuron that switched off leaves
//!   the active set when `|ln y_i − ln law_i|` is below `atol / ε`, at most 1e-8 and at least
//!   `100 ε³`, and its predecessor follows the law too (why that bound: `release_threshold`).
//!
//! Membership changes only between steps: the reduced system is rebuilt (its controller state
//! kept) and a neuron that joins starts from the law's value. Any error it brings decays at
//! rate ≈ 1 while another neuron is on, long before it rises.
//!
//! When no neuron is clearly on (the leader below 0.1) or the quiescent neurons grow (Y0 above
//! 1e3: g > 0 for long), every neuron becomes active until the law holds again.
//!
//! Cost: O(K + trailing) per right-hand side instead of O(n); sampling all n neurons costs
//! two multiply-adds per quiescent neuron.

use super::{LawConstants, Method, Solver, SparseSample, Stats, Tolerances, check_state};
use crate::durations::Trajectory;
use crate::error::Result;
use crate::network::{LogSystem, Network};
use std::sync::Arc;

/// How a WLC network is integrated.
///
/// | value | meaning |
/// |---|---|
/// | `Full` | every neuron under DOP853's error control (the reference) |
/// | `ActiveSet` | [`ActiveSetSolver`]: the moving neurons in full, the quiescent ones by a shared law |
/// | `Auto` | `ActiveSet` when ε ≤ 1e-4 and n ≥ 16, else `Full` |
///
/// ```
/// use wlc::Integration;
/// assert_eq!(Integration::parse("active-set"), Some(Integration::ActiveSet));
/// assert_eq!(Integration::Auto.resolve(1e-4, 100), Integration::ActiveSet);
/// assert_eq!(Integration::Auto.resolve(1e-2, 100), Integration::Full);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integration {
    /// Every neuron integrated in full.
    #[default]
    Full,
    /// The active set in full, the quiescent neurons by the shared law.
    ActiveSet,
    /// `ActiveSet` where its law is accurate and it pays (ε ≤ 1e-4, n ≥ 16), else `Full`.
    Auto,
}

impl Integration {
    /// The names a config or a flag uses.
    pub const NAMES: [&'static str; 3] = ["full", "active-set", "auto"];

    /// Parse one of [`Integration::NAMES`].
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "full" => Some(Self::Full),
            "active-set" => Some(Self::ActiveSet),
            "auto" => Some(Self::Auto),
            _ => None,
        }
    }

    /// The name of this choice.
    pub fn name(self) -> &'static str {
        match self {
            Self::Full => "full",
            Self::ActiveSet => "active-set",
            Self::Auto => "auto",
        }
    }

    /// `Full` or `ActiveSet` for a network of `n` neurons and this ε.
    pub fn resolve(self, epsilon: f64, n: usize) -> Self {
        match self {
            Self::Auto if epsilon <= 1e-4 && n >= 16 => Self::ActiveSet,
            Self::Auto => Self::Full,
            other => other,
        }
    }
}

/// The shared state of the quiescent neurons at one time: `x_i = ε (Y0 + ε a_i Y1 + ε² b_i Y2)`
/// (see the module docs).
///
/// ```
/// let law = wlc::QuiescentLaw { y: [1.0, 1.0, 1.0], epsilon: 1e-4 };
/// assert!((law.x(2.5, 20.0) - 1e-4 * (1.0 + 2.5e-4 + 20e-8)).abs() < 1e-20);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuiescentLaw {
    /// `(Y0, Y1, Y2)`.
    pub y: [f64; 3],
    /// ε of the network.
    pub epsilon: f64,
}

impl QuiescentLaw {
    /// `ln x_i` of a quiescent neuron with constants `(a_i, b_i)`, given `ln_base = ln(ε Y0)`:
    /// `ln_base + ln(1 + z)` with `z = ε (a Y1 + ε b Y2) / Y0`, by its series while `|z| <
    /// 1e-3` (error below `z⁵/5`, 2e-16).
    ///
    /// ```
    /// let law = wlc::QuiescentLaw { y: [1.2, 0.9, 1.1], epsilon: 1e-4 };
    /// let direct = law.x(2.5, 20.0).ln();
    /// let fast = law.ln_x(2.5, 20.0, (1e-4f64 * 1.2).ln());
    /// assert!((direct - fast).abs() < 1e-15 * direct.abs());
    /// ```
    #[inline]
    pub fn ln_x(&self, a: f64, b: f64, ln_base: f64) -> f64 {
        let [y0, y1, y2] = self.y;
        let e = self.epsilon;
        let z = e * (a * y1 + e * b * y2) / y0;
        let ln1p = if z.abs() < 1e-3 {
            z * (1.0 - z * (0.5 - z * (1.0 / 3.0 - 0.25 * z)))
        } else {
            z.ln_1p()
        };
        ln_base + ln1p
    }

    /// `x_i` of a quiescent neuron with constants `(a_i, b_i)`.
    #[inline(always)]
    pub fn x(&self, a: f64, b: f64) -> f64 {
        let [y0, y1, y2] = self.y;
        let e = self.epsilon;
        e * (y0 + e * (a * y1 + e * b * y2))
    }
}

const QUIESCENT: usize = usize::MAX;

/// Where an active neuron's predecessor is: another member's slot, or on the law.
#[derive(Debug, Clone, Copy)]
enum Upstream {
    Slot(usize),
    Law { a: f64, b: f64 },
}

/// The reduced system: `u = ln x` of the members, then `(Y0, Y1, Y2)`.
#[derive(Debug, Clone)]
struct Reduced {
    epsilon: f64,
    weight: Vec<f64>,
    upstream: Vec<Upstream>,
    // (count, Σ a_i, Σ b_i) over the quiescent neurons.
    quiescent: [f64; 3],
    // The build of the right-hand side this CPU runs (as the full network's).
    level: crate::simd::Level,
}

impl LogSystem for Reduced {
    fn dim(&self) -> usize {
        self.weight.len() + 3
    }

    #[inline(always)]
    fn rhs_log(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        match self.level {
            // SAFETY: `level` checked that the CPU has these features.
            #[cfg(target_arch = "x86_64")]
            crate::simd::Level::Avx2Fma | crate::simd::Level::Avx512 => unsafe {
                self.rhs_log_avx2_fma(u, x, du)
            },
            crate::simd::Level::Baseline => self.rhs_log_with::<false>(u, x, du),
        }
    }
}

impl Reduced {
    /// The right-hand side compiled for AVX2 with fused multiply-adds in `exp` (the reduced
    /// system is short: AVX-512 would hold mostly remainders).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rhs_log_avx2_fma(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        self.rhs_log_with::<true>(u, x, du);
    }

    #[inline(always)]
    fn rhs_log_with<const FUSED: bool>(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        let m = self.weight.len();
        let e = self.epsilon;
        let law = QuiescentLaw {
            y: [u[m], u[m + 1], u[m + 2]],
            epsilon: e,
        };
        // x = eᵘ and du = ε e⁻ᵘ from one range reduction, as the full right-hand side does.
        let mut sum = crate::fastexp::exp_pair_and_sum::<FUSED>(&u[..m], &mut x[..m], du, e);
        let [q0, q1, q2] = self.quiescent;
        let [y0, y1, y2] = law.y;
        sum += e * (q0 * y0 + e * (q1 * y1 + e * q2 * y2));
        let g = 1.0 - 2.0 * sum;
        for k in 0..m {
            let x_pred = match self.upstream[k] {
                Upstream::Slot(s) => x[s],
                Upstream::Law { a, b } => law.x(a, b),
            };
            du[k] += g + x[k] + self.weight[k] * x_pred;
        }
        du[m] = g * y0 + 1.0;
        du[m + 1] = g * y1 + y0 * y0;
        du[m + 2] = g * y2 + y0 * y1;
    }
}

/// A WLC network integrated on its active set (module docs): the same interface as a
/// [`Solver`] for stepping, sampling and switch detection, at O(active) cost per step.
///
/// ```
/// use wlc::{ActiveSetSolver, Couplings, Network, Pathway, Solver, Tolerances, initial_state};
/// let n = 40;
/// let alpha: Vec<f64> = (0..n).map(|j| 0.3 + 0.4 * j as f64 / n as f64).collect();
/// let net = Network::new(Pathway::ascending(n).unwrap(), Couplings::teacher(alpha).unwrap(), 1e-4).unwrap();
/// let x0 = initial_state(n, 0, 1e-4);
/// let mut fast = ActiveSetSolver::new(net.clone(), 0.0, &x0, Tolerances::default()).unwrap();
/// let mut full = Solver::new(net, 0.0, &x0, Tolerances::default()).unwrap();
/// let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
/// fast.sample(300.0, &mut a).unwrap();
/// full.sample(300.0, &mut b).unwrap();
/// assert!(a.iter().zip(&b).all(|(p, q)| ((p - q) / q).abs() < 1e-6));
/// assert!(fast.members().len() < 12);
/// ```
#[derive(Debug, Clone)]
pub struct ActiveSetSolver {
    network: Network,
    tol: Tolerances,
    method: Method,
    constants: Arc<LawConstants>,
    members: Vec<usize>,
    slot: Vec<usize>,
    inner: Solver<Reduced>,
    retired: Stats,
    window: usize,
    release: f64,
    rebuilds: usize,
    // Scratch membership marks, all false between calls.
    wanted: Vec<bool>,
    // Scratch lists of `update_members`, kept to spare an allocation per step.
    window_scratch: Vec<usize>,
    keep_scratch: Vec<usize>,
}

impl ActiveSetSolver {
    /// Start at `t0` from `x0` (every entry finite and > 0), every neuron active until it
    /// follows the law.
    ///
    /// # Errors
    /// Wrong length, a bad entry of `x0`, or bad tolerances (as [`Solver::new`]).
    pub fn new(network: Network, t0: f64, x0: &[f64], tol: Tolerances) -> Result<Self> {
        let n = network.len();
        check_state(x0, n)?;
        super::check_tolerances(tol)?;
        let constants = Arc::new(law_constants(&network));
        let epsilon = network.epsilon();
        let window = forward_window(epsilon, tol.atol, n);
        let members: Vec<usize> = (0..n).collect();
        let mut u: Vec<f64> = x0.iter().map(|v| v.ln()).collect();
        // Y = 1 is the law's rest point while one neuron is on (g = −1); it is forgotten at
        // rate ≈ 1 anyway, and no neuron leaves the active set before it has.
        u.extend([1.0, 1.0, 1.0]);
        let reduced = Reduced {
            epsilon,
            weight: Vec::new(),
            upstream: Vec::new(),
            quiescent: [0.0; 3],
            level: crate::simd::level(0),
        };
        let mut solver = Self {
            inner: Solver::from_log_state(reduced, t0, u, tol, Method::Dop853),
            network,
            tol,
            method: Method::Dop853,
            constants,
            slot: (0..n).collect(),
            members,
            retired: Stats::default(),
            window,
            release: release_threshold(epsilon, tol.atol),
            rebuilds: 0,
            wanted: vec![false; n],
            window_scratch: Vec::new(),
            keep_scratch: Vec::new(),
        };
        solver.wire();
        Ok(solver)
    }

    /// The network.
    pub fn network(&self) -> &Network {
        &self.network
    }

    /// The Runge–Kutta pair of the active set.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.inner.t()
    }

    /// Start of the last accepted step.
    pub fn t_prev(&self) -> f64 {
        self.inner.t_prev()
    }

    /// The neurons integrated in full now, in slot order.
    pub fn members(&self) -> &[usize] {
        &self.members
    }

    /// How many successors of the leader are kept active (`K` of the module docs).
    pub fn forward_window(&self) -> usize {
        self.window
    }

    /// How often the active set changed.
    pub fn rebuilds(&self) -> usize {
        self.rebuilds
    }

    /// The law's constants `(a_i, b_i)` of neuron `i`.
    pub fn law_constants(&self, i: usize) -> (f64, f64) {
        (self.constants.a[i], self.constants.b[i])
    }

    /// The quiescent law at the end of the last step.
    pub fn law(&self) -> QuiescentLaw {
        let u = self.inner.u();
        let m = self.members.len();
        QuiescentLaw {
            y: [u[m], u[m + 1], u[m + 2]],
            epsilon: self.network.epsilon(),
        }
    }

    /// Work counters since the start (over every rebuild of the active set).
    pub fn stats(&self) -> Stats {
        let s = self.inner.stats();
        Stats {
            accepted: self.retired.accepted + s.accepted,
            rejected: self.retired.rejected + s.rejected,
            rhs_calls: self.retired.rhs_calls + s.rhs_calls,
        }
    }

    /// `u_i = ln x_i` at the end of the last step.
    pub fn u_of(&self, i: usize) -> f64 {
        match self.slot[i] {
            QUIESCENT => {
                let (a, b) = (self.constants.a[i], self.constants.b[i]);
                self.law().x(a, b).ln()
            }
            s => self.inner.u()[s],
        }
    }

    /// The activity at the end of the last step.
    pub fn x(&self) -> Vec<f64> {
        (0..self.network.len())
            .map(|i| self.u_of(i).exp())
            .collect()
    }

    /// Take one accepted step, at most to `t_limit`, after bringing the active set up to date.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn step_towards(&mut self, t_limit: f64) -> Result<f64> {
        if t_limit <= self.t() {
            return Ok(self.t());
        }
        self.update_members();
        self.inner.step_towards(t_limit)
    }

    /// One step of the size the controller chooses.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn step(&mut self) -> Result<f64> {
        self.step_towards(f64::INFINITY)
    }

    /// Step until `t == t_end`.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn advance_to(&mut self, t_end: f64) -> Result<()> {
        while self.t() < t_end {
            self.step_towards(t_end)?;
        }
        Ok(())
    }

    /// `x(t)` of every neuron from the last step's dense output (members) and the law
    /// (the rest), `t` in `[t_prev, t]`.
    pub fn dense_x(&self, t: f64, out: &mut [f64]) {
        let m = self.members.len();
        let mut buf = [0.0; 3];
        let law = self.dense_law(t, &mut buf);
        for ((o, &a), &b) in out.iter_mut().zip(&self.constants.a).zip(&self.constants.b) {
            *o = law.x(a, b);
        }
        for (k, &i) in self.members[..m].iter().enumerate() {
            out[i] = crate::fastexp::exp(self.inner.dense_u_component(k, t));
        }
    }

    /// The law at `t` in `[t_prev, t]`, from the dense output.
    pub fn dense_law(&self, t: f64, buf: &mut [f64; 3]) -> QuiescentLaw {
        let m = self.members.len();
        for (j, y) in buf.iter_mut().enumerate() {
            *y = self.inner.dense_u_component(m + j, t);
        }
        QuiescentLaw {
            y: *buf,
            epsilon: self.network.epsilon(),
        }
    }

    /// The sample at `t` in `[t_prev, t]` in the solver's own terms (members, law, Σx) into
    /// `out`, reusing its buffers: what [`ActiveSetSolver::dense_x`] gives, at O(members)
    /// cost.
    ///
    /// ```
    /// use wlc::{ActiveSetSolver, Couplings, Network, Pathway, SparseSample, Tolerances, initial_state};
    /// let n = 40;
    /// let net = Network::new(Pathway::ascending(n).unwrap(),
    ///     Couplings::teacher(vec![0.5; n]).unwrap(), 1e-4).unwrap();
    /// let mut s = ActiveSetSolver::new(net, 0.0, &initial_state(n, 0, 1e-4), Tolerances::default()).unwrap();
    /// s.advance_to(200.0).unwrap();
    /// let (mut sparse, mut dense, mut again) = (SparseSample::default(), vec![0.0; n], vec![0.0; n]);
    /// s.sparse_sample(200.0, &mut sparse);
    /// s.dense_x(200.0, &mut dense);
    /// sparse.to_dense(&mut again);
    /// assert_eq!(dense, again);
    /// assert!(((sparse.sum - dense.iter().sum::<f64>()) / sparse.sum).abs() < 1e-14);
    /// ```
    pub fn sparse_sample(&self, t: f64, out: &mut SparseSample) {
        let m = self.members.len();
        out.t = t;
        out.members.clear();
        out.members.extend_from_slice(&self.members);
        // One pass over the dense output: the members' u, then Y0…Y2.
        out.x.resize(m + 3, 0.0);
        self.inner.dense_u(t, &mut out.x);
        out.law = QuiescentLaw {
            y: [out.x[m], out.x[m + 1], out.x[m + 2]],
            epsilon: self.network.epsilon(),
        };
        out.x.truncate(m);
        for v in out.x.iter_mut() {
            *v = crate::fastexp::exp(*v);
        }
        let [q0, q1, q2] = self.inner.system().quiescent;
        let [y0, y1, y2] = out.law.y;
        let e = out.law.epsilon;
        out.sum = out.x.iter().sum::<f64>() + e * (q0 * y0 + e * (q1 * y1 + e * q2 * y2));
        if !Arc::ptr_eq(&out.constants, &self.constants) {
            out.constants = Arc::clone(&self.constants);
        }
    }

    /// What a recorded step needs besides its dense output: the members, the quiescent
    /// neurons' (count, Σa, Σb) and the law's constants.
    pub(crate) fn record_parts(&self) -> (&[usize], [f64; 3], &Arc<LawConstants>) {
        (
            &self.members,
            self.inner.system().quiescent,
            &self.constants,
        )
    }

    /// The last step's dense output (members' u, then Y0…Y2) appended to `out`
    /// ([`Solver::copy_dense`]); `(t_prev, h)` of the step.
    pub(crate) fn copy_dense(&self, out: &mut Vec<f64>) -> (f64, f64) {
        self.inner.copy_dense(out);
        self.inner.last_step()
    }

    /// Integrate to `t` if needed and write `x(t)` into `out`.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn sample(&mut self, t: f64, out: &mut [f64]) -> Result<()> {
        while self.t() < t {
            self.step()?;
        }
        self.dense_x(t, out);
        Ok(())
    }

    /// Decide who is active for the next step and rebuild the reduced system if that changed.
    /// O(members + K): only the entries it marks in `wanted` are cleared again.
    fn update_members(&mut self) {
        let n = self.network.len();
        let m = self.members.len();
        let law = self.law();
        let u = self.inner.u();
        let (leader_slot, u_leader) =
            (0..m)
                .map(|k| (k, u[k]))
                .fold(
                    (0, f64::NEG_INFINITY),
                    |best, c| if c.1 > best.1 { c } else { best },
                );
        // The leader below 0.1 (compared in u = ln x: no exp per step).
        if u_leader < -std::f64::consts::LN_10 || law.y[0] > 1e3 {
            if m < n {
                let everyone: Vec<usize> = (0..n).collect();
                self.wanted.iter_mut().for_each(|w| *w = true);
                self.rebuild(&everyone);
                self.wanted.iter_mut().for_each(|w| *w = false);
            }
            return;
        }
        let pathway = self.network.pathway();
        let mut window = std::mem::take(&mut self.window_scratch);
        let mut keep = std::mem::take(&mut self.keep_scratch);
        window.clear();
        keep.clear();
        let mut i = self.members[leader_slot];
        for _ in 0..=self.window {
            window.push(i);
            i = pathway.successor(i);
        }
        let mut changed = false;
        for &i in &window {
            self.wanted[i] = true;
            changed |= self.slot[i] == QUIESCENT;
        }
        // A member outside the window stays until it and its predecessor follow the law.
        // ln of the law's x without a logarithm per neuron: ln(εY0) once, then ln(1 + z)
        // for the small z = ε(a Y1 + ε b Y2)/Y0.
        let ln_base = (law.epsilon * law.y[0]).ln();
        let off_law = |i: usize| match self.slot[i] {
            QUIESCENT => false,
            s => {
                let (a, b) = (self.constants.a[i], self.constants.b[i]);
                (u[s] - law.ln_x(a, b, ln_base)).abs() >= self.release
            }
        };
        for &i in &self.members {
            if self.wanted[i] {
                continue;
            }
            if off_law(i) || off_law(pathway.predecessor(i)) {
                keep.push(i);
            } else {
                changed = true;
            }
        }
        for &i in &keep {
            self.wanted[i] = true;
        }
        if changed {
            let joiners: Vec<usize> = window
                .iter()
                .copied()
                .filter(|&i| self.slot[i] == QUIESCENT)
                .collect();
            let old = self.members.clone();
            self.rebuild(&joiners);
            for i in old {
                self.wanted[i] = false;
            }
        }
        for &i in window.iter().chain(&keep) {
            self.wanted[i] = false;
        }
        self.window_scratch = window;
        self.keep_scratch = keep;
    }

    /// Move to the members in `wanted`: `joiners` (quiescent now, wanted) start on the law,
    /// leavers' constants go into the quiescent sums.
    fn rebuild(&mut self, joiners: &[usize]) {
        let law = self.law();
        let old_u = self.inner.u().to_vec();
        let m_old = self.members.len();
        let mut u = Vec::with_capacity(m_old + joiners.len() + 3);
        let mut members = Vec::with_capacity(m_old + joiners.len());
        let mut quiescent = self.inner.system().quiescent;
        for &i in &self.members {
            if self.wanted[i] {
                u.push(old_u[self.slot[i]]);
                members.push(i);
            } else {
                quiescent[0] += 1.0;
                quiescent[1] += self.constants.a[i];
                quiescent[2] += self.constants.b[i];
                self.slot[i] = QUIESCENT;
            }
        }
        for &i in joiners {
            if self.slot[i] != QUIESCENT {
                continue;
            }
            u.push(law.x(self.constants.a[i], self.constants.b[i]).ln());
            members.push(i);
            quiescent[0] -= 1.0;
            quiescent[1] -= self.constants.a[i];
            quiescent[2] -= self.constants.b[i];
        }
        // Nobody quiescent: the sums are exactly zero, whatever rounding left in them.
        if quiescent[0] == 0.0 {
            quiescent = [0.0; 3];
        }
        u.extend_from_slice(&old_u[m_old..m_old + 3]);
        for (k, &i) in members.iter().enumerate() {
            self.slot[i] = k;
        }
        self.members = members;
        let controller = self.inner.controller();
        let t = self.inner.t();
        let s = self.inner.stats();
        self.retired.accepted += s.accepted;
        self.retired.rejected += s.rejected;
        self.retired.rhs_calls += s.rhs_calls;
        let mut reduced = self.inner.system().clone();
        reduced.quiescent = quiescent;
        self.inner = Solver::from_log_state(reduced, t, u, self.tol, self.method);
        self.inner.set_controller(controller);
        self.wire();
        self.rebuilds += 1;
    }

    /// The members' weights and upstream links, from `members` and `slot`.
    fn wire(&mut self) {
        let pathway = self.network.pathway();
        let alpha = self.network.couplings();
        let (weight, upstream): (Vec<f64>, Vec<Upstream>) = self
            .members
            .iter()
            .map(|&i| {
                let p = pathway.predecessor(i);
                let up = match self.slot[p] {
                    QUIESCENT => Upstream::Law {
                        a: self.constants.a[p],
                        b: self.constants.b[p],
                    },
                    s => Upstream::Slot(s),
                };
                (2.0 - alpha[p], up)
            })
            .unzip();
        let system = self.inner.system_mut();
        system.weight = weight;
        system.upstream = upstream;
    }
}

impl Trajectory for ActiveSetSolver {
    fn t(&self) -> f64 {
        ActiveSetSolver::t(self)
    }
    fn t_prev(&self) -> f64 {
        ActiveSetSolver::t_prev(self)
    }
    fn contenders(&self) -> usize {
        self.members.len()
    }
    fn contender(&self, k: usize) -> usize {
        self.members[k]
    }
    fn u_end(&self, i: usize) -> f64 {
        self.u_of(i)
    }
    fn u_at(&self, i: usize, t: f64) -> f64 {
        match self.slot[i] {
            QUIESCENT => {
                let mut buf = [0.0; 3];
                self.dense_law(t, &mut buf)
                    .x(self.constants.a[i], self.constants.b[i])
                    .ln()
            }
            s => self.inner.dense_u_component(s, t),
        }
    }
}

/// `(a_i, b_i)` of every neuron (module docs).
fn law_constants(network: &Network) -> LawConstants {
    let pathway = network.pathway();
    let alpha = network.couplings();
    let c = |i: usize| 2.0 - alpha[pathway.predecessor(i)];
    let (a, b) = (0..network.len())
        .map(|i| {
            let ci = c(i);
            let cp = c(pathway.predecessor(i));
            (1.0 + ci, (1.0 + ci) * (2.0 + ci) + ci * (1.0 + cp))
        })
        .unzip();
    LawConstants { a, b }
}

/// How far (in `ln x`) a member outside the window may be from the law when it leaves the
/// active set. What it carries into the law is felt by others only through Σx and its
/// successor's coupling, both scaled by ε, and decays at rate ≈ 1 before it rises again, so
/// `atol / ε` would cost the others no more than `atol`; but the learner observes the
/// quiescent neurons themselves, so the bound is capped at 1e-8 (a released neuron's sample is
/// then within 1e-8 of the full integrator's). It must exceed the law's own truncation
/// (~`50 ε³`), or nobody would ever leave: hence the floor `100 ε³`.
fn release_threshold(epsilon: f64, atol: f64) -> f64 {
    (atol / epsilon)
        .min(1e-8)
        .max(100.0 * epsilon.powi(3))
        .max(atol)
        .max(1e-14)
}

/// `K` of the module docs.
fn forward_window(epsilon: f64, atol: f64, n: usize) -> usize {
    let k = 2.0 + ((0.1 * atol.max(1e-16)).ln() / epsilon.ln()).ceil();
    (k.max(3.0) as usize).min(n - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::Couplings;
    use crate::pathway::Pathway;

    /// The law's constants solve the expanded equation: a finite-difference check of
    /// `y_i' − (g y_i + 1 + ε y_i (y_i + c_i y_p))` along made-up smooth Y(t) and g(t) shows
    /// a residual of order ε³, not ε or ε².
    #[test]
    fn the_law_is_exact_to_third_order_in_epsilon() {
        let residual = |e: f64| {
            let (ci, cp) = (1.4, 1.7);
            let (a, b) = (1.0 + ci, (1.0 + ci) * (2.0 + ci) + ci * (1.0 + cp));
            let (ap, bp) = (1.0 + cp, (1.0 + cp) * (2.0 + cp) + cp * (1.0 + 1.2));
            let (y0, y1, y2, g) = (1.3, 0.8, 0.6, -0.7);
            let (d0, d1, d2) = (g * y0 + 1.0, g * y1 + y0 * y0, g * y2 + y0 * y1);
            let yi = y0 + e * a * y1 + e * e * b * y2;
            let yp = y0 + e * ap * y1 + e * e * bp * y2;
            let lhs = d0 + e * a * d1 + e * e * b * d2;
            lhs - (g * yi + 1.0 + e * yi * (yi + ci * yp))
        };
        let (r1, r2) = (residual(1e-2).abs(), residual(1e-3).abs());
        let order = (r1 / r2).log10();
        assert!((order - 3.0).abs() < 0.05, "residual order {order}");
    }

    fn teacher(n: usize) -> Network {
        let alpha: Vec<f64> = (0..n).map(|j| 0.3 + 0.4 * j as f64 / n as f64).collect();
        Network::new(
            Pathway::random_cycle(n, 5).unwrap(),
            Couplings::teacher(alpha).unwrap(),
            1e-4,
        )
        .unwrap()
    }

    #[test]
    fn bad_starts_and_tolerances_are_refused() {
        let net = teacher(20);
        let tol = Tolerances::default();
        assert!(ActiveSetSolver::new(net.clone(), 0.0, &[0.5; 19], tol).is_err());
        let mut x0 = vec![1e-4; 20];
        x0[3] = f64::NAN;
        assert!(ActiveSetSolver::new(net.clone(), 0.0, &x0, tol).is_err());
        let bad = Tolerances { atol: 2.0, ..tol };
        assert!(ActiveSetSolver::new(net, 0.0, &[0.5; 20], bad).is_err());
    }

    /// From a state with no neuron on (all at 0.01, the law's Y0 far from its rest), everyone
    /// stays active until a leader emerges; the trajectory is the full integrator's.
    #[test]
    fn without_a_leader_everyone_is_active_and_the_result_is_the_same() {
        let n = 30;
        let net = teacher(n);
        let mut x0 = vec![0.01; n];
        x0[7] = 0.011;
        let tol = Tolerances::default();
        let mut fast = ActiveSetSolver::new(net.clone(), 0.0, &x0, tol).unwrap();
        let mut full = Solver::new(net, 0.0, &x0, tol).unwrap();
        fast.step().unwrap();
        fast.step().unwrap();
        assert_eq!(fast.members().len(), n, "no leader yet: everyone active");
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        for k in 1..=400 {
            let t = k as f64;
            fast.sample(t, &mut a).unwrap();
            full.sample(t, &mut b).unwrap();
            for (p, q) in a.iter().zip(&b) {
                assert!(((p - q) / q).abs() < 1e-6, "t = {t}: {p} vs {q}");
            }
        }
        assert!(
            fast.members().len() < n / 2,
            "{} members",
            fast.members().len()
        );
    }

    #[test]
    fn the_window_grows_as_epsilon_grows() {
        assert_eq!(forward_window(1e-4, 1e-10, 100), 5);
        assert!(forward_window(1e-2, 1e-10, 100) > 5);
        assert_eq!(forward_window(1e-4, 1e-10, 4), 3);
    }

    #[test]
    fn the_active_set_stays_small_and_x_stays_positive() {
        let n = 60;
        let alpha: Vec<f64> = (0..n)
            .map(|j| 0.2 + 0.6 * ((j * 7) % n) as f64 / n as f64)
            .collect();
        let net = Network::new(
            Pathway::random_cycle(n, 3).unwrap(),
            Couplings::teacher(alpha).unwrap(),
            1e-4,
        )
        .unwrap();
        let x0 = crate::durations::initial_state(n, 0, 1e-4);
        let mut s = ActiveSetSolver::new(net, 0.0, &x0, Tolerances::default()).unwrap();
        let mut x = vec![0.0; n];
        let mut largest = 0;
        for k in 1..4000 {
            s.sample(k as f64 * 0.5, &mut x).unwrap();
            assert!(
                x.iter()
                    .all(|&v| v > 0.0 && v < 1.0 + 1e-3 && v.is_finite())
            );
            if k > 200 {
                largest = largest.max(s.members().len());
            }
        }
        assert!(largest <= 12, "{largest} members");
    }
}
