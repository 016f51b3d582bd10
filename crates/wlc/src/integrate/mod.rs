//! Adaptive Runge–Kutta integration in log-coordinates with dense output: Dormand–Prince
//! 8(5,3) ("DOP853", the default) or 5(4).
//!
//! # Why this integrator
//! A WLC trajectory spends most of its time near saddles where all but one neuron sit at
//! x ~ ε ≪ 1, and the moment a neuron takes over is set by how that tiny value grows
//! (at rate 1 − α). In x-coordinates an absolute tolerance either swamps those values or forces
//! tiny steps; in `u = ln x` the same dynamics read `u' = 1 − ρeᵘ + ε e⁻ᵘ`: smooth, O(1) in
//! size, and an absolute error δ in `u` is a *relative* error δ in x, so x stays positive by
//! construction and is resolved to the same relative accuracy at 1e-12 as at 1.
//!
//! The system is not stiff on the limit cycle (the Jacobian's eigenvalues are O(1): 1 − α_j,
//! −1, see `Network::escape_rate`), so an explicit embedded pair is the right tool. The
//! default is Dormand & Prince's 8(5,3) pair with Hairer's step control and its 7th-order
//! continuous extension (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.10): at the
//! tolerances used here (1e-8 … 1e-12) it needs 1.5–3× fewer derivative evaluations than the
//! 5(4) pair for the same error ([`Method::Dopri5`] stays available, with Hairer's PI control
//! and 4th-order dense output). The dense output of a step is built only when somebody asks
//! for it (the switch detector does so only for steps in which the leader changes), which for
//! DOP853 saves its three extra stages on most steps. Both are written here rather than taken
//! from a crate because the switch detector needs per-component access to the dense output
//! and the learner changes the couplings between steps.
//!
//! # Tolerances
//! The error of each step is measured in `u` with weights `atol + rtol·max(|u|, |u_new|)`,
//! RMS over neurons (DOP853: Hairer's blend of its 5th- and 3rd-order estimates). Defaults
//! ([`Tolerances::default`]): `atol = rtol = 1e-10`, `max_step = 0.5` time units (so that a step
//! never spans two switches). With these, durations of the paper's networks agree with a
//! 1e-13 reference to ~1e-8 relative (see the crate tests).
//!
//! # Speed
//! The loops over neurons (stages, error norm, dense output, the right-hand side and its
//! `exp`) are compiled three times — baseline, AVX2 + FMA, AVX-512 for n ≥ 64 — and the
//! solver picks the fastest build the CPU runs when it is created (`simd`).

use crate::error::{Result, WlcError};
use crate::network::LogSystem;

/// Error-control settings, in log-coordinates.
///
/// | field | default | meaning |
/// |---|---|---|
/// | `atol` | 1e-10 | absolute error per step in `ln x` (= relative error in x) |
/// | `rtol` | 1e-10 | relative error per step in `ln x` |
/// | `max_step` | 0.5 | largest step, model time units |
///
/// ```
/// let tol = wlc::Tolerances { atol: 1e-8, ..Default::default() };
/// assert_eq!(tol.rtol, 1e-10);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Absolute tolerance on `u = ln x`.
    pub atol: f64,
    /// Relative tolerance on `u`.
    pub rtol: f64,
    /// Largest step size (model time units).
    pub max_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            atol: 1e-10,
            rtol: 1e-10,
            max_step: 0.5,
        }
    }
}

impl Tolerances {
    /// Both tolerances set to `tol`, the default `max_step`.
    pub fn uniform(tol: f64) -> Self {
        Self {
            atol: tol,
            rtol: tol,
            ..Self::default()
        }
    }
}

/// Work counters, for benchmarks and snapshot tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_calls: usize,
}

mod active;
mod cycle;
mod dop853;
mod dopri5;
mod either;
mod kernels;
mod sparse;

pub use active::{ActiveSetSolver, Integration, QuiescentLaw};
pub use cycle::{CLOSURE_TOL, MAX_LIVE_PERIODS, MAX_QUIET, PeriodicSolver, RecordedCycle};
pub use either::NetworkSolver;
pub use sparse::{LawConstants, SparseSample};

use kernels::{combine, inverse_error_scale, scaled_square_sum, views, weighted};
use std::cell::{Cell, RefCell};

/// The embedded Runge–Kutta pair a [`Solver`] steps with.
///
/// | method | stages per step | error estimate | dense output |
/// |---|---|---|---|
/// | [`Method::Dopri5`] | 6 (+1 shared with the next step) | 4th-order embedded | 4th order, free |
/// | [`Method::Dop853`] | 11 (+1 shared) | 5th- and 3rd-order combined | 7th order, 3 extra stages when first asked for |
///
/// At the tolerances this crate uses (≤ 1e-8) the 8th-order pair needs fewer derivative
/// evaluations for the same accuracy; measured on the WLC cycle in `benches/scipy_baseline.py`.
///
/// ```
/// assert_eq!(wlc::Method::default(), wlc::Method::Dop853);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand–Prince 5(4) with Hairer's PI step control.
    Dopri5,
    /// Dormand–Prince 8(5,3) ("DOP853") with Hairer's step control.
    #[default]
    Dop853,
}

impl Method {
    /// A human-readable name, for reports.
    ///
    /// ```
    /// assert_eq!(wlc::Method::Dopri5.name(), "Dormand-Prince 5(4)");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Self::Dopri5 => "Dormand-Prince 5(4)",
            Self::Dop853 => "Dormand-Prince 8(5,3) (DOP853)",
        }
    }

    /// Stage vectors a step keeps (including the derivative at the new point).
    fn stages(self) -> usize {
        match self {
            Self::Dopri5 => 7,
            Self::Dop853 => 13,
        }
    }

    /// The stage holding the derivative at the new point after an accepted step.
    fn last_stage(self) -> usize {
        self.stages() - 1
    }

    /// Coefficient vectors of the dense-output polynomial.
    fn dense_terms(self) -> usize {
        match self {
            Self::Dopri5 => 5,
            Self::Dop853 => 8,
        }
    }

    /// Step-size controller: (exponent of err, β of the PI term, smallest and largest factor
    /// h_new / h) as in Hairer's DOPRI5 and DOP853.
    fn control(self) -> (f64, f64, f64, f64) {
        match self {
            Self::Dopri5 => (0.2 - 0.04 * 0.75, 0.04, 0.2, 10.0),
            Self::Dop853 => (1.0 / 8.0, 0.0, 1.0 / 3.0, 6.0),
        }
    }
}

/// The dense output of the last accepted step, built on first use.
#[derive(Debug, Clone)]
struct Dense {
    ready: bool,
    coefficients: Vec<Vec<f64>>,
    // DOP853's three extra stages and their scratch.
    extra: Vec<Vec<f64>>,
    scratch_u: Vec<f64>,
    scratch_x: Vec<f64>,
}

/// An adaptive integrator of a [`LogSystem`] in `u = ln x`, stepping on demand.
///
/// After each accepted step the interval `[t_prev, t]` has a continuous interpolant
/// ([`Solver::dense_u`]; 7th order for [`Method::Dop853`], 4th for [`Method::Dopri5`]), so callers
/// sample `x(t)` at any rate and locate events by root-finding. It is built when first asked for,
/// so steps that nobody samples do not pay for it.
///
/// ```
/// use wlc::{Couplings, Network, Pathway, Solver, Tolerances};
/// let net = Network::new(Pathway::ascending(3).unwrap(),
///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
/// let mut solver = Solver::new(net, 0.0, &[0.9, 0.05, 0.05], Tolerances::default()).unwrap();
/// solver.advance_to(100.0).unwrap();
/// let x = solver.x();
/// assert!(x.iter().all(|&v| v > 0.0 && v < 1.0 + 1e-3));
/// ```
#[derive(Debug, Clone)]
pub struct Solver<S: LogSystem> {
    system: S,
    tol: Tolerances,
    method: Method,
    t: f64,
    u: Vec<f64>,
    u_prev: Vec<f64>,
    u_new: Vec<f64>,
    h: f64,
    facold: f64,
    k: Vec<Vec<f64>>,
    // k[0] holds the derivative at `u`.
    k0_fresh: bool,
    // The derivative at `u` sits in the last stage; it moves to k[0] when the next step starts
    // (until then the last step's stages serve its dense output).
    fsal_pending: bool,
    scratch_u: Vec<f64>,
    scratch_x: Vec<f64>,
    inv_scale: Vec<f64>,
    t_prev: f64,
    h_prev: f64,
    dense: RefCell<Dense>,
    stats: Cell<Stats>,
    // Which build of the hot loops this CPU runs (see `simd`), decided once.
    level: crate::simd::Level,
}

impl<S: LogSystem> Solver<S> {
    /// Start at time `t0` from the activity `x0` (every entry > 0), with the default
    /// [`Method`].
    ///
    /// # Errors
    /// Wrong length, an entry of `x0` not finite and > 0, or bad tolerances.
    pub fn new(system: S, t0: f64, x0: &[f64], tol: Tolerances) -> Result<Self> {
        Self::with_method(system, t0, x0, tol, Method::default())
    }

    /// As [`Solver::new`], with a chosen [`Method`].
    ///
    /// ```
    /// use wlc::{Couplings, Method, Network, Pathway, Solver, Tolerances};
    /// let net = Network::new(Pathway::ascending(3).unwrap(),
    ///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
    /// let x0 = [0.9, 0.05, 0.05];
    /// let mut a = Solver::with_method(net.clone(), 0.0, &x0, Tolerances::default(), Method::Dopri5).unwrap();
    /// let mut b = Solver::with_method(net, 0.0, &x0, Tolerances::default(), Method::Dop853).unwrap();
    /// a.advance_to(50.0).unwrap();
    /// b.advance_to(50.0).unwrap();
    /// assert!(a.u().iter().zip(b.u()).all(|(p, q)| (p - q).abs() < 1e-7));
    /// assert!(b.stats().rhs_calls < a.stats().rhs_calls);
    /// ```
    ///
    /// # Errors
    /// As [`Solver::new`].
    pub fn with_method(
        system: S,
        t0: f64,
        x0: &[f64],
        tol: Tolerances,
        method: Method,
    ) -> Result<Self> {
        let n = system.dim();
        check_state(x0, n)?;
        check_tolerances(tol)?;
        let u: Vec<f64> = x0.iter().map(|v| v.ln()).collect();
        Ok(Self::from_log_state(system, t0, u, tol, method))
    }

    /// A solver started at `u0` itself (no round trip through `x`), tolerances already checked:
    /// the active-set solver rebuilds its reduced system this way when its members change.
    pub(crate) fn from_log_state(
        system: S,
        t0: f64,
        u: Vec<f64>,
        tol: Tolerances,
        method: Method,
    ) -> Self {
        let n = u.len();
        let zeros = || vec![0.0; n];
        let extra = if method == Method::Dop853 { 3 } else { 0 };
        Self {
            system,
            tol,
            method,
            t: t0,
            h: (0.01f64).min(tol.max_step),
            facold: 1e-4,
            k: (0..method.stages()).map(|_| zeros()).collect(),
            k0_fresh: false,
            fsal_pending: false,
            scratch_u: zeros(),
            scratch_x: zeros(),
            inv_scale: zeros(),
            u_prev: u.clone(),
            u_new: zeros(),
            t_prev: t0,
            h_prev: 0.0,
            dense: RefCell::new(Dense {
                ready: false,
                coefficients: (0..method.dense_terms()).map(|_| zeros()).collect(),
                extra: (0..extra).map(|_| zeros()).collect(),
                scratch_u: zeros(),
                scratch_x: zeros(),
            }),
            u,
            stats: Cell::new(Stats::default()),
            level: crate::simd::level(n),
        }
    }

    /// The step-size controller's memory (next step, last error), carried over when the
    /// active-set solver rebuilds its reduced system, so a rebuild does not restart at h = 0.01.
    pub(crate) fn controller(&self) -> (f64, f64) {
        (self.h, self.facold)
    }

    /// Restore what [`Solver::controller`] returned.
    pub(crate) fn set_controller(&mut self, (h, facold): (f64, f64)) {
        self.h = h.min(self.tol.max_step);
        self.facold = facold;
    }

    /// The tolerances.
    pub fn tolerances(&self) -> Tolerances {
        self.tol
    }

    /// The Runge–Kutta pair in use.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Start of the last accepted step (the dense output covers `[t_prev, t]`).
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// Current `u = ln x`.
    pub fn u(&self) -> &[f64] {
        &self.u
    }

    /// Current activity `x = exp(u)`.
    pub fn x(&self) -> Vec<f64> {
        self.u.iter().map(|u| u.exp()).collect()
    }

    /// The system being integrated.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Change the system between steps (e.g. the learner's couplings). The next step
    /// re-evaluates the derivative, so the change takes effect exactly at `t`; the dense output
    /// of the last step still describes the old system.
    pub fn system_mut(&mut self) -> &mut S {
        self.ensure_dense();
        self.k0_fresh = false;
        &mut self.system
    }

    /// Work counters so far.
    pub fn stats(&self) -> Stats {
        self.stats.get()
    }

    /// Overwrite the state at the current time (e.g. restarting a network).
    ///
    /// # Errors
    /// Wrong length or an entry not finite and > 0.
    pub fn set_x(&mut self, x: &[f64]) -> Result<()> {
        check_state(x, self.u.len())?;
        for (u, &v) in self.u.iter_mut().zip(x) {
            *u = v.ln();
        }
        self.k0_fresh = false;
        self.fsal_pending = false;
        self.forget_last_step();
        Ok(())
    }

    fn forget_last_step(&mut self) {
        self.h_prev = 0.0;
        self.t_prev = self.t;
    }

    fn count_rhs(&self) {
        let mut s = self.stats.get();
        s.rhs_calls += 1;
        self.stats.set(s);
    }

    /// Evaluate stage `stage` at `scratch_u`.
    #[inline(always)]
    fn eval(&mut self, stage: usize) {
        self.system
            .rhs_log(&self.scratch_u, &mut self.scratch_x, &mut self.k[stage]);
        self.count_rhs();
    }

    /// `scratch_u = u + h Σ a_j k_j`, then evaluate it as stage `stage`.
    #[inline(always)]
    fn stage<const FUSED: bool, const M: usize>(
        &mut self,
        stage: usize,
        h: f64,
        (idx, a): &([usize; M], [f64; M]),
    ) {
        let n = self.u.len();
        combine::<FUSED, M>(&mut self.scratch_u, &self.u, h, a, views(&self.k, idx, n));
        self.eval(stage);
    }

    /// Take one accepted step, at most to `t_limit`. Returns the new time.
    ///
    /// # Errors
    /// [`WlcError::StepSizeUnderflow`] when the tolerance cannot be met,
    /// [`WlcError::NonFinite`] when the state stops being finite.
    pub fn step_towards(&mut self, t_limit: f64) -> Result<f64> {
        match self.level {
            // SAFETY (both arms): `level` checked that the CPU has these features.
            #[cfg(target_arch = "x86_64")]
            crate::simd::Level::Avx512 => unsafe { self.step_towards_avx512(t_limit) },
            #[cfg(target_arch = "x86_64")]
            crate::simd::Level::Avx2Fma => unsafe { self.step_towards_avx2(t_limit) },
            crate::simd::Level::Baseline => self.step_towards_inline::<false>(t_limit),
        }
    }

    /// The same code compiled for 256-bit vectors with fused multiply-adds: twice the lanes of
    /// the baseline x86-64 build, the same operations in the same order, each `a·b + c`
    /// rounded once instead of twice (see `simd`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn step_towards_avx2(&mut self, t_limit: f64) -> Result<f64> {
        self.step_towards_inline::<true>(t_limit)
    }

    /// As [`Self::step_towards_avx2`], for 512-bit vectors.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f")]
    unsafe fn step_towards_avx512(&mut self, t_limit: f64) -> Result<f64> {
        self.step_towards_inline::<true>(t_limit)
    }

    #[inline(always)]
    fn step_towards_inline<const FUSED: bool>(&mut self, t_limit: f64) -> Result<f64> {
        let (expo, beta, fac_min, fac_max) = self.method.control();
        let mut h = self.h.min(self.tol.max_step);
        let remaining = t_limit - self.t;
        if remaining <= 0.0 {
            return Ok(self.t);
        }
        // Once per call: rejected attempts leave `t` and stage 0 as they were.
        self.start_step();
        let mut last_reject = false;
        loop {
            // A step that would stop a hair short of the limit goes all the way, so that no
            // sliver of a step (below the underflow threshold) is left over.
            let clipped = h * (1.0 + 1e-10) >= remaining;
            if clipped {
                h = remaining;
            }
            if h < 1e-14 * self.t.abs().max(1.0) {
                return Err(WlcError::StepSizeUnderflow { t: self.t, h });
            }
            let err = match self.method {
                Method::Dopri5 => self.attempt_dopri5::<FUSED>(h),
                Method::Dop853 => self.attempt_dop853::<FUSED>(h),
            };
            if !err.is_finite() {
                // A stage left the region where exp(u) is representable: retry much smaller.
                self.reject();
                h *= 0.1;
                last_reject = true;
                continue;
            }
            let fac11 = err.powf(expo);
            let fac = (fac11 / self.facold.powf(beta) / 0.9).clamp(1.0 / fac_max, 1.0 / fac_min);
            let mut h_new = h / fac;
            if err <= 1.0 {
                self.facold = err.max(1e-4);
                self.accept::<FUSED>(h);
                if clipped {
                    // Land on `t_limit` exactly: t + h may round just short of it.
                    self.t = t_limit;
                }
                if last_reject {
                    h_new = h_new.min(h);
                }
                // Keep the step the controller wanted, not the one clipped to `t_limit`.
                if !clipped || h_new < self.h {
                    self.h = h_new.min(self.tol.max_step);
                }
                if !self.u.iter().all(|u| u.is_finite()) {
                    return Err(WlcError::NonFinite { t: self.t });
                }
                return Ok(self.t);
            }
            self.reject();
            h /= (fac11 / 0.9).min(1.0 / fac_min);
            last_reject = true;
        }
    }

    /// Bring the derivative at `u` into stage 0; the last step's dense output is given up.
    #[inline(always)]
    fn start_step(&mut self) {
        if self.fsal_pending {
            let last = self.method.last_stage();
            self.k.swap(0, last);
            self.fsal_pending = false;
        }
        self.forget_last_step();
        if !self.k0_fresh {
            self.scratch_u.copy_from_slice(&self.u);
            self.eval(0);
            self.k0_fresh = true;
        }
    }

    #[inline(always)]
    fn reject(&mut self) {
        let mut s = self.stats.get();
        s.rejected += 1;
        self.stats.set(s);
    }

    /// Dormand–Prince 5(4): the stages, the new point in `u_new` and its derivative in the last
    /// stage; returns the scaled RMS error.
    #[inline(always)]
    fn attempt_dopri5<const FUSED: bool>(&mut self, h: f64) -> f64 {
        use dopri5::*;
        let n = self.u.len();
        self.stage::<FUSED, _>(1, h, &STAGE_1);
        self.stage::<FUSED, _>(2, h, &STAGE_2);
        self.stage::<FUSED, _>(3, h, &STAGE_3);
        self.stage::<FUSED, _>(4, h, &STAGE_4);
        self.stage::<FUSED, _>(5, h, &STAGE_5);
        self.stage::<FUSED, _>(6, h, &WEIGHTS);
        self.u_new.copy_from_slice(&self.scratch_u);
        let (atol, rtol) = (self.tol.atol, self.tol.rtol);
        inverse_error_scale(&mut self.inv_scale, &self.u, &self.u_new, atol, rtol);
        let ks = views(&self.k, &ERROR.0, n);
        let sum = scaled_square_sum::<FUSED, 6>(&mut self.scratch_u, &self.inv_scale, &ERROR.1, ks);
        h.abs() * (sum / n as f64).sqrt()
    }

    /// Dormand–Prince 8(5,3): the stages and the new point in `u_new` (its derivative is
    /// evaluated on acceptance); returns Hairer's combined 5th/3rd-order error estimate.
    #[inline(always)]
    fn attempt_dop853<const FUSED: bool>(&mut self, h: f64) -> f64 {
        use dop853::*;
        let n = self.u.len();
        self.stage::<FUSED, _>(1, h, &STAGE_1);
        self.stage::<FUSED, _>(2, h, &STAGE_2);
        self.stage::<FUSED, _>(3, h, &STAGE_3);
        self.stage::<FUSED, _>(4, h, &STAGE_4);
        self.stage::<FUSED, _>(5, h, &STAGE_5);
        self.stage::<FUSED, _>(6, h, &STAGE_6);
        self.stage::<FUSED, _>(7, h, &STAGE_7);
        self.stage::<FUSED, _>(8, h, &STAGE_8);
        self.stage::<FUSED, _>(9, h, &STAGE_9);
        self.stage::<FUSED, _>(10, h, &STAGE_10);
        self.stage::<FUSED, _>(11, h, &STAGE_11);
        let (idx, b) = &WEIGHTS;
        combine::<FUSED, 8>(&mut self.u_new, &self.u, h, b, views(&self.k, idx, n));
        let (atol, rtol) = (self.tol.atol, self.tol.rtol);
        inverse_error_scale(&mut self.inv_scale, &self.u, &self.u_new, atol, rtol);
        let (scale, scratch) = (&self.inv_scale, &mut self.scratch_u);
        let ks = views(&self.k, &ERROR_5.0, n);
        let err5 = scaled_square_sum::<FUSED, 8>(scratch, scale, &ERROR_5.1, ks);
        let ks = views(&self.k, &ERROR_3.0, n);
        let err3 = scaled_square_sum::<FUSED, 8>(scratch, scale, &ERROR_3.1, ks);
        let denominator = err5 + 0.01 * err3;
        if denominator > 0.0 {
            h.abs() * err5 / (n as f64 * denominator).sqrt()
        } else if denominator == 0.0 {
            0.0
        } else {
            f64::NAN
        }
    }

    #[inline(always)]
    fn accept<const FUSED: bool>(&mut self, h: f64) {
        let mut s = self.stats.get();
        s.accepted += 1;
        self.stats.set(s);
        if self.method == Method::Dop853 {
            // The derivative at the new point: stage 12, first of the next step.
            self.scratch_u.copy_from_slice(&self.u_new);
            self.eval(12);
        }
        std::mem::swap(&mut self.u_prev, &mut self.u);
        std::mem::swap(&mut self.u, &mut self.u_new);
        self.t_prev = self.t;
        self.h_prev = h;
        self.t += h;
        self.fsal_pending = true;
        self.dense.get_mut().ready = false;
    }

    /// Take one accepted step of the size the controller chooses.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn step(&mut self) -> Result<f64> {
        self.step_towards(f64::INFINITY)
    }

    /// Step until `t == t_end` exactly (the last step is shortened).
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn advance_to(&mut self, t_end: f64) -> Result<()> {
        while self.t < t_end {
            self.step_towards(t_end)?;
        }
        Ok(())
    }

    /// Build the dense output of the last step if it is not built yet.
    fn ensure_dense(&self) {
        if self.h_prev == 0.0 || self.dense.borrow().ready {
            return;
        }
        let dense = &mut *self.dense.borrow_mut();
        match self.level {
            // SAFETY (both arms): `level` checked that the CPU has these features.
            #[cfg(target_arch = "x86_64")]
            crate::simd::Level::Avx512 => unsafe { self.build_dense_avx512(dense) },
            #[cfg(target_arch = "x86_64")]
            crate::simd::Level::Avx2Fma => unsafe { self.build_dense_avx2(dense) },
            crate::simd::Level::Baseline => self.build_dense_inline::<false>(dense),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn build_dense_avx2(&self, dense: &mut Dense) {
        self.build_dense_inline::<true>(dense);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f")]
    unsafe fn build_dense_avx512(&self, dense: &mut Dense) {
        self.build_dense_inline::<true>(dense);
    }

    #[inline(always)]
    fn build_dense_inline<const FUSED: bool>(&self, dense: &mut Dense) {
        let n = self.u.len();
        let h = self.h_prev;
        let last = self.method.last_stage();
        // Hairer's form: y(θ) = c0 + θ(c1 + (1−θ)(c2 + θ(c3 + (1−θ)(c4 + …)))).
        let (k0, k_last) = (&self.k[0][..n], &self.k[last][..n]);
        let (u0, u1) = (&self.u_prev[..n], &self.u[..n]);
        {
            let [c0, c1, c2, c3, ..] = &mut dense.coefficients[..] else {
                unreachable!("at least four dense-output coefficient vectors")
            };
            for i in 0..n {
                let ydiff = u1[i] - u0[i];
                let bspl = h * k0[i] - ydiff;
                c0[i] = u0[i];
                c1[i] = ydiff;
                c2[i] = bspl;
                c3[i] = ydiff - h * k_last[i] - bspl;
            }
        }
        match self.method {
            Method::Dopri5 => {
                let (idx, d) = &dopri5::DENSE_4;
                weighted::<FUSED, 6>(&mut dense.coefficients[4], h, d, views(&self.k, idx, n));
            }
            Method::Dop853 => self.build_dense_dop853::<FUSED>(dense, h),
        }
        dense.ready = true;
    }

    #[inline(always)]
    fn build_dense_dop853<const FUSED: bool>(&self, dense: &mut Dense, h: f64) {
        use dop853::*;
        let n = self.u.len();
        let Dense {
            coefficients,
            extra,
            scratch_u,
            scratch_x,
            ..
        } = dense;
        // Stages 13–15 from the step's stages 0–12 and each other.
        for (target, (idx, a)) in [STAGE_13, STAGE_14, STAGE_15].iter().enumerate() {
            {
                let ks = std::array::from_fn(|m| stage_of(&self.k, extra, idx[m], n));
                combine::<FUSED, 8>(scratch_u, &self.u_prev, h, a, ks);
            }
            self.system
                .rhs_log(scratch_u, scratch_x, &mut extra[target]);
            self.count_rhs();
        }
        for (row, (idx, d)) in [DENSE_4, DENSE_5, DENSE_6, DENSE_7].iter().enumerate() {
            let ks = std::array::from_fn(|m| stage_of(&self.k, extra, idx[m], n));
            weighted::<FUSED, 12>(&mut coefficients[4 + row], h, d, ks);
        }
    }

    /// `u_i(t)` from the dense output of the last step, `t` in `[t_prev, t]`.
    pub fn dense_u_component(&self, i: usize, t: f64) -> f64 {
        if self.h_prev == 0.0 {
            return self.u[i];
        }
        self.ensure_dense();
        let dense = self.dense.borrow();
        let s = (t - self.t_prev) / self.h_prev;
        evaluate(&dense.coefficients, i, s)
    }

    /// `u(t)` from the dense output of the last step into `out`, `t` in `[t_prev, t]`.
    pub fn dense_u(&self, t: f64, out: &mut [f64]) {
        self.dense_map(t, out, |u| u);
    }

    /// `x(t) = exp(u(t))` from the dense output into `out`, with the right-hand side's
    /// branch-free `exp` (3 ulp, [`crate::fastexp`]) so that the loop vectorises: sampling all
    /// n neurons at every observation was a fifth of a large sweep's time with libm's `exp`.
    pub fn dense_x(&self, t: f64, out: &mut [f64]) {
        self.dense_map(t, out, |u| u);
        for v in out.iter_mut() {
            *v = crate::fastexp::exp(*v);
        }
    }

    fn dense_map(&self, t: f64, out: &mut [f64], f: impl Fn(f64) -> f64) {
        if self.h_prev == 0.0 {
            for (o, &u) in out.iter_mut().zip(&self.u) {
                *o = f(u);
            }
            return;
        }
        self.ensure_dense();
        let dense = self.dense.borrow();
        let s = (t - self.t_prev) / self.h_prev;
        evaluate_all(&dense.coefficients, s, out);
        for o in out.iter_mut() {
            *o = f(*o);
        }
    }

    /// `(t_prev, h)` of the last accepted step, as its dense output reads them.
    pub(crate) fn last_step(&self) -> (f64, f64) {
        (self.t_prev, self.h_prev)
    }

    /// Append the dense output of the last step to `out`, coefficient vector by coefficient
    /// vector, each padded with zeros to `LANES`-multiple length (`terms × stride` numbers),
    /// building it first if needed. [`evaluate_block`] evaluates it as [`Solver::dense_u`]
    /// does. The last step must exist.
    pub(crate) fn copy_dense(&self, out: &mut Vec<f64>) {
        self.ensure_dense();
        let dense = self.dense.borrow();
        for c in &dense.coefficients {
            out.extend_from_slice(c);
            out.resize(out.len() + padded(c.len()) - c.len(), 0.0);
        }
    }

    /// Integrate to `t` if needed and write `x(t)` into `out`; `t` must not lie before the
    /// start of the last step. The way to sample a trajectory at a fixed rate.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn sample(&mut self, t: f64, out: &mut [f64]) -> Result<()> {
        while self.t < t {
            self.step()?;
        }
        self.dense_x(t, out);
        Ok(())
    }
}

/// Stage `j` of DOP853's 16: one of the step's 13, or one of the three built for dense output.
#[inline(always)]
fn stage_of<'a>(k: &'a [Vec<f64>], extra: &'a [Vec<f64>], j: usize, n: usize) -> &'a [f64] {
    if j < k.len() {
        &k[j][..n]
    } else {
        &extra[j - k.len()][..n]
    }
}

/// The dense-output polynomial of component `i` at `s = (t − t_prev)/h`:
/// `c0 + s(c1 + (1−s)(c2 + s(c3 + (1−s)(c4 + …))))`, alternating factors s and 1−s.
#[inline(always)]
fn evaluate(c: &[Vec<f64>], i: usize, s: f64) -> f64 {
    alternating_horner(c.len(), s, |j| c[j][i])
}

/// `c(0) + s(c(1) + (1−s)(c(2) + s(…)))` over `m` coefficients, innermost first: the one
/// order every dense-output evaluation here uses, so that all of them give the same bits.
#[inline(always)]
fn alternating_horner(m: usize, s: f64, c: impl Fn(usize) -> f64) -> f64 {
    let s1 = 1.0 - s;
    let mut acc = c(m - 1);
    for j in (1..m - 1).rev() {
        let factor = if j % 2 == 1 { s1 } else { s };
        acc = c(j) + factor * acc;
    }
    c(0) + s * acc
}

/// [`evaluate`] for every component at once, one pass over each coefficient vector, so that
/// the loops vectorise (the same operations in the same order: the same bits).
fn evaluate_all(c: &[Vec<f64>], s: f64, out: &mut [f64]) {
    let s1 = 1.0 - s;
    let m = c.len();
    let n = out.len();
    out.copy_from_slice(&c[m - 1][..n]);
    for j in (1..m - 1).rev() {
        let factor = if j % 2 == 1 { s1 } else { s };
        for (o, &cj) in out.iter_mut().zip(&c[j][..n]) {
            *o = cj + factor * *o;
        }
    }
    for (o, &c0) in out.iter_mut().zip(&c[0][..n]) {
        *o = c0 + s * *o;
    }
}

/// Components per chunk of [`evaluate_block`]: one 256-bit vector.
pub(crate) const LANES: usize = 4;

/// `dim` rounded up to a multiple of [`LANES`]: the stride of a stored block's rows.
pub(crate) fn padded(dim: usize) -> usize {
    dim.div_ceil(LANES) * LANES
}

/// [`evaluate_all`] on coefficients stored as one block of rows of `padded(out.len())`
/// numbers ([`Solver::copy_dense`]): the same operations in the same order, the same bits.
/// Four components at a time, each one's sum held in a register through all the terms (a
/// pass per term through `out` made a playback's samples twice as slow).
#[inline(always)]
pub(crate) fn evaluate_block(block: &[f64], s: f64, out: &mut [f64]) {
    let s1 = 1.0 - s;
    let n = out.len();
    let stride = padded(n);
    let m = block.len() / stride;
    for (c, o) in out.chunks_mut(LANES).enumerate() {
        let row = |j: usize| -> &[f64; LANES] {
            let at = j * stride + c * LANES;
            block[at..at + LANES]
                .try_into()
                .expect("rows are padded to LANES")
        };
        let mut acc = *row(m - 1);
        for j in (1..m - 1).rev() {
            let factor = if j % 2 == 1 { s1 } else { s };
            let r = row(j);
            for l in 0..LANES {
                acc[l] = r[l] + factor * acc[l];
            }
        }
        let r0 = row(0);
        for (l, o) in o.iter_mut().enumerate() {
            *o = r0[l] + s * acc[l];
        }
    }
}

/// [`evaluate`] of component `i` of a block of `dim`-component rows (as [`evaluate_block`]
/// lays it out).
pub(crate) fn evaluate_block_component(block: &[f64], dim: usize, i: usize, s: f64) -> f64 {
    let stride = padded(dim);
    alternating_horner(block.len() / stride, s, |j| block[j * stride + i])
}

fn check_tolerances(tol: Tolerances) -> Result<()> {
    for (what, value) in [("atol", tol.atol), ("rtol", tol.rtol)] {
        if !(0.0..1.0).contains(&value) {
            return Err(WlcError::ParameterOutOfRange {
                what,
                value,
                allowed: "0 ≤ tolerance < 1",
            });
        }
    }
    if !(tol.atol + tol.rtol > 0.0) || !(tol.max_step > 0.0) {
        return Err(WlcError::ParameterOutOfRange {
            what: "atol + rtol and max_step",
            value: tol.atol + tol.rtol,
            allowed: "both > 0",
        });
    }
    Ok(())
}

fn check_state(x0: &[f64], n: usize) -> Result<()> {
    if x0.len() != n {
        return Err(WlcError::LengthMismatch {
            what: "the initial state",
            got: x0.len(),
            n,
        });
    }
    match x0
        .iter()
        .enumerate()
        .find(|(_, v)| !(**v > 0.0 && v.is_finite()))
    {
        Some((index, &value)) => Err(WlcError::CouplingOutOfRange {
            what: "x0",
            index,
            value,
            allowed: "a finite activity > 0",
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests;
