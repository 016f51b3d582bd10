//! Adaptive Dormand–Prince 5(4) integration in log-coordinates with dense output.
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
//! −1, see `Network::escape_rate`), so an explicit embedded pair is the right tool. We use
//! Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.5) with FSAL, the PI
//! step-size controller of Hairer's DOPRI5 and its 4th-order continuous extension, written here
//! rather than taken from a crate because the switch detector needs per-component access to
//! the dense output of the last step, and the learner changes the couplings between steps.
//!
//! # Tolerances
//! The error of each step is measured in `u` with weights `atol + rtol·|u|`, RMS over neurons.
//! Defaults ([`Tolerances::default`]): `atol = rtol = 1e-10`, `max_step = 0.5` time units
//! (so that a step never spans two switches). With these, durations of the paper's networks
//! agree with a 1e-13 reference to ~1e-8 relative (see the crate tests).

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

// Dormand–Prince 5(4) tableau (Hairer, Nørsett & Wanner, Table II.5.2). The system is
// autonomous, so the nodes c_i are not needed.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order weights minus the embedded 4th-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's DOPRI5 `contd5`).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// An adaptive integrator of a [`LogSystem`] in `u = ln x`, stepping on demand.
///
/// After each accepted step the interval `[t_prev, t]` has a 4th-order interpolant
/// ([`Solver::dense_u`]), so callers sample `x(t)` at any rate and locate events by
/// root-finding.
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
    t: f64,
    u: Vec<f64>,
    h: f64,
    facold: f64,
    k: [Vec<f64>; 7],
    k1_fresh: bool,
    scratch_u: Vec<f64>,
    scratch_x: Vec<f64>,
    u_new: Vec<f64>,
    // Dense output of the last accepted step.
    t_prev: f64,
    h_prev: f64,
    cont: [Vec<f64>; 5],
    stats: Stats,
}

impl<S: LogSystem> Solver<S> {
    /// Start at time `t0` from the activity `x0` (every entry > 0).
    ///
    /// # Errors
    /// Wrong length, an entry of `x0` not finite and > 0, or bad tolerances.
    pub fn new(system: S, t0: f64, x0: &[f64], tol: Tolerances) -> Result<Self> {
        let n = system.dim();
        check_state(x0, n)?;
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
        let u: Vec<f64> = x0.iter().map(|v| v.ln()).collect();
        let zeros = || vec![0.0; n];
        Ok(Self {
            system,
            tol,
            t: t0,
            h: (0.01f64).min(tol.max_step),
            facold: 1e-4,
            k: std::array::from_fn(|_| zeros()),
            k1_fresh: false,
            scratch_u: zeros(),
            scratch_x: zeros(),
            u_new: zeros(),
            t_prev: t0,
            h_prev: 0.0,
            cont: std::array::from_fn(|_| u.clone()),
            u,
            stats: Stats::default(),
        })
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
    /// re-evaluates the derivative, so the change takes effect exactly at `t`.
    pub fn system_mut(&mut self) -> &mut S {
        self.k1_fresh = false;
        &mut self.system
    }

    /// Work counters so far.
    pub fn stats(&self) -> Stats {
        self.stats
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
        self.k1_fresh = false;
        self.h_prev = 0.0;
        self.t_prev = self.t;
        Ok(())
    }

    fn eval(&mut self, stage: usize) {
        let (k, rest) = (&mut self.k, &mut self.scratch_x);
        self.system.rhs_log(&self.scratch_u, rest, &mut k[stage]);
        self.stats.rhs_calls += 1;
    }

    /// `scratch_u = u + h Σ_s a_s k_s` for the stages `0..a.len()`, written out per stage
    /// count so that each is one straight, vectorisable loop.
    fn stage_input(&mut self, h: f64, a: &[f64]) {
        let (u, k, out) = (&self.u, &self.k, &mut self.scratch_u);
        match *a {
            [a0] => {
                for i in 0..u.len() {
                    out[i] = u[i] + h * (a0 * k[0][i]);
                }
            }
            [a0, a1] => {
                for i in 0..u.len() {
                    out[i] = u[i] + h * (a0 * k[0][i] + a1 * k[1][i]);
                }
            }
            [a0, a1, a2] => {
                for i in 0..u.len() {
                    out[i] = u[i] + h * (a0 * k[0][i] + a1 * k[1][i] + a2 * k[2][i]);
                }
            }
            [a0, a1, a2, a3] => {
                for i in 0..u.len() {
                    out[i] = u[i] + h * (a0 * k[0][i] + a1 * k[1][i] + a2 * k[2][i] + a3 * k[3][i]);
                }
            }
            [a0, a1, a2, a3, a4] => {
                for i in 0..u.len() {
                    out[i] = u[i]
                        + h * (a0 * k[0][i]
                            + a1 * k[1][i]
                            + a2 * k[2][i]
                            + a3 * k[3][i]
                            + a4 * k[4][i]);
                }
            }
            [a0, a1, a2, a3, a4, a5] => {
                for i in 0..u.len() {
                    out[i] = u[i]
                        + h * (a0 * k[0][i]
                            + a1 * k[1][i]
                            + a2 * k[2][i]
                            + a3 * k[3][i]
                            + a4 * k[4][i]
                            + a5 * k[5][i]);
                }
            }
            _ => unreachable!("Dormand–Prince has at most six earlier stages"),
        }
    }

    /// Take one accepted step, at most to `t_limit`. Returns the new time.
    ///
    /// # Errors
    /// [`WlcError::StepSizeUnderflow`] when the tolerance cannot be met,
    /// [`WlcError::NonFinite`] when the state stops being finite.
    pub fn step_towards(&mut self, t_limit: f64) -> Result<f64> {
        if !self.k1_fresh {
            self.scratch_u.copy_from_slice(&self.u);
            self.eval(0);
            self.k1_fresh = true;
        }
        let n = self.u.len();
        let mut h = self.h.min(self.tol.max_step);
        let mut last_reject = false;
        loop {
            let remaining = t_limit - self.t;
            if remaining <= 0.0 {
                return Ok(self.t);
            }
            let clipped = h >= remaining;
            if clipped {
                h = remaining;
            }
            if h < 1e-14 * self.t.abs().max(1.0) {
                return Err(WlcError::StepSizeUnderflow { t: self.t, h });
            }
            self.stage_input(h, &[A21]);
            self.eval(1);
            self.stage_input(h, &[A31, A32]);
            self.eval(2);
            self.stage_input(h, &[A41, A42, A43]);
            self.eval(3);
            self.stage_input(h, &[A51, A52, A53, A54]);
            self.eval(4);
            self.stage_input(h, &[A61, A62, A63, A64, A65]);
            self.eval(5);
            self.stage_input(h, &[A71, 0.0, A73, A74, A75, A76]);
            self.u_new.copy_from_slice(&self.scratch_u);
            self.eval(6);
            let mut err = 0.0;
            for i in 0..n {
                let k = &self.k;
                let e = h
                    * (E1 * k[0][i]
                        + E3 * k[2][i]
                        + E4 * k[3][i]
                        + E5 * k[4][i]
                        + E6 * k[5][i]
                        + E7 * k[6][i]);
                let sc = self.tol.atol + self.tol.rtol * self.u[i].abs().max(self.u_new[i].abs());
                err += (e / sc) * (e / sc);
            }
            let err = (err / n as f64).sqrt();
            if !err.is_finite() {
                // A stage left the region where exp(u) is representable: retry much smaller.
                self.stats.rejected += 1;
                h *= 0.1;
                last_reject = true;
                continue;
            }
            // PI controller of Hairer's DOPRI5 (beta = 0.04).
            let beta = 0.04;
            let fac11 = err.powf(0.2 - beta * 0.75);
            let fac = (fac11 / self.facold.powf(beta) / 0.9).clamp(0.2, 10.0);
            let mut h_new = h / fac;
            if err <= 1.0 {
                self.facold = err.max(1e-4);
                self.stats.accepted += 1;
                self.accept(h);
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
            self.stats.rejected += 1;
            h /= (fac11 / 0.9).min(5.0);
            last_reject = true;
        }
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

    fn accept(&mut self, h: f64) {
        let n = self.u.len();
        for i in 0..n {
            let k = &self.k;
            let ydiff = self.u_new[i] - self.u[i];
            let bspl = h * k[0][i] - ydiff;
            self.cont[0][i] = self.u[i];
            self.cont[1][i] = ydiff;
            self.cont[2][i] = bspl;
            self.cont[3][i] = ydiff - h * k[6][i] - bspl;
            self.cont[4][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        self.t_prev = self.t;
        self.h_prev = h;
        self.t += h;
        self.u.copy_from_slice(&self.u_new);
        // FSAL: the last stage is the derivative at the new point.
        self.k.swap(0, 6);
    }

    /// `u_i(t)` from the dense output of the last step, `t` in `[t_prev, t]`.
    pub fn dense_u_component(&self, i: usize, t: f64) -> f64 {
        if self.h_prev == 0.0 {
            return self.u[i];
        }
        let s = (t - self.t_prev) / self.h_prev;
        let s1 = 1.0 - s;
        let c = &self.cont;
        c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * c[4][i])))
    }

    /// `u(t)` from the dense output of the last step into `out`, `t` in `[t_prev, t]`.
    pub fn dense_u(&self, t: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.dense_u_component(i, t);
        }
    }

    /// `x(t) = exp(u(t))` from the dense output into `out`.
    pub fn dense_x(&self, t: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.dense_u_component(i, t).exp();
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
