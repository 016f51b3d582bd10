//! The edge criterion of paper eq. 19–23 (Theorem 2): per teacher period, regress γ_j on
//! f_j = exp(−∫p_j) and test the residual e_j(δ*).
//!
//! On a true edge γ_j(t) = α_j + (γ_j(t_k) − α_j) f_j(t) exactly, so e_j(δ*) = 0 up to the
//! integration and sampling error; on a false edge γ_j is not affine in f_j and e_j > 0.
//! The regression uses `F = 1 − f = −expm1(−P)` (the residual is invariant under affine
//! changes of the regressor, and `expm1` keeps precision while P ≪ 1) and shifts γ by its
//! value at the start of the interval, so the sums stay small and cancellation-free.

/// The least-squares fit of one edge over one interval.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EdgeFit {
    /// e_j(δ*) of paper eq. 20: half the mean squared residual of γ_j against δ1 + δ2 f_j.
    pub residual: f64,
    /// δ1*, the intercept in f: on a true edge it is α_j (paper App. B), the learner's own
    /// estimate of the teacher's coupling.
    pub intercept: f64,
    /// δ2*, the slope in f.
    pub slope: f64,
    /// ⟨p_j⟩ over the interval (paper eq. 13).
    pub mean_p: f64,
    /// Variance of γ_j over the interval.
    pub variance: f64,
}

/// Running time-weighted sums for the regression of every edge over one interval.
///
/// ```
/// use learning::EdgeRegression;
/// let mut reg = EdgeRegression::new(1);
/// reg.start(&[0.5]);
/// // γ = 0.2 + 0.3 f exactly, f = e^{-P}: the residual vanishes and δ1 = 0.2.
/// let mut p_total = 0.0;
/// for k in 1..=100 {
///     let dp = 0.01 * (k as f64 * 0.1).sin().abs();
///     p_total += dp;
///     reg.add(0.1, &[0.2 + 0.3 * (-p_total).exp()], &[dp]);
/// }
/// let fit = reg.finish()[0];
/// assert!(fit.residual < 1e-20);
/// assert!((fit.intercept - 0.2).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EdgeRegression {
    weight: f64,
    shift: Vec<f64>,
    p_total: Vec<f64>,
    last_g: Vec<f64>,
    last_f: Vec<f64>,
    // The step's new f per edge (scratch of `add`).
    next_f: Vec<f64>,
    // Σw g, Σw F, Σw g², Σw F², Σw gF (g shifted), each a vector over the edges (so that the
    // accumulation loop vectorises).
    sums: [Vec<f64>; 5],
}

impl EdgeRegression {
    /// Accumulators for `n` edges.
    pub fn new(n: usize) -> Self {
        Self {
            weight: 0.0,
            shift: vec![0.0; n],
            p_total: vec![0.0; n],
            last_g: vec![0.0; n],
            last_f: vec![0.0; n],
            next_f: vec![0.0; n],
            sums: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// Begin an interval at the current γ.
    pub fn start(&mut self, gamma: &[f64]) {
        self.weight = 0.0;
        self.shift.copy_from_slice(gamma);
        self.p_total.iter_mut().for_each(|p| *p = 0.0);
        self.last_g.iter_mut().for_each(|g| *g = 0.0);
        self.last_f.iter_mut().for_each(|f| *f = 0.0);
        for s in &mut self.sums {
            s.iter_mut().for_each(|v| *v = 0.0);
        }
    }

    /// Length of the interval so far (model units).
    pub fn duration(&self) -> f64 {
        self.weight
    }

    /// Add a step of length `h` ending at γ `gamma` with `∫p` over the step `delta_p`
    /// (trapezoidal weights).
    pub fn add(&mut self, h: f64, gamma: &[f64], delta_p: &[f64]) {
        if h <= 0.0 {
            return;
        }
        self.weight += h;
        let w = 0.5 * h;
        let n = self.shift.len();
        let (delta_p, gamma) = (&delta_p[..n], &gamma[..n]);
        // f = 1 − e^{−P}. A quiescent edge's step adds a tiny δ = ∫p: then
        // f' = f + (1 − f)(1 − e^{−δ}) with the cubic Taylor polynomial of 1 − e^{−δ} (exact to
        // rounding for δ < 1e-4) instead of a call to expm1; every other step (each edge has
        // one per period, when its neurons hand over) recomputes f from P, in a second pass so
        // that the first stays branch-free and vectorises.
        if n < crate::vector::MIN_EDGES {
            self.add_one_pass(w, gamma, delta_p);
            return;
        }
        let next_f = &mut self.next_f[..n];
        let (p_total, last_f, last_g) = (
            &mut self.p_total[..n],
            &mut self.last_f[..n],
            &mut self.last_g[..n],
        );
        crate::vector::widest(|| {
            for j in 0..n {
                p_total[j] += delta_p[j];
                let (d, fa) = (delta_p[j], last_f[j]);
                next_f[j] = fa + (1.0 - fa) * crate::timing::small_one_minus_decay(d);
            }
        });
        for j in 0..n {
            if !(delta_p[j].abs() < crate::timing::SMALL_STEP) {
                next_f[j] = -(-p_total[j]).exp_m1();
            }
        }
        let shift = &self.shift[..n];
        let [s0, s1, s2, s3, s4] = &mut self.sums;
        let (s0, s1, s2, s3, s4) = (
            &mut s0[..n],
            &mut s1[..n],
            &mut s2[..n],
            &mut s3[..n],
            &mut s4[..n],
        );
        crate::vector::widest(|| {
            for j in 0..n {
                let g = gamma[j] - shift[j];
                let f = next_f[j];
                let (ga, fa) = (last_g[j], last_f[j]);
                s0[j] += w * (ga + g);
                s1[j] += w * (fa + f);
                s2[j] += w * (ga * ga + g * g);
                s3[j] += w * (fa * fa + f * f);
                s4[j] += w * (ga * fa + g * f);
                last_g[j] = g;
                last_f[j] = f;
            }
        });
    }

    /// [`EdgeRegression::add`] for few edges: one pass with the branch (the same numbers).
    fn add_one_pass(&mut self, w: f64, gamma: &[f64], delta_p: &[f64]) {
        for j in 0..self.shift.len() {
            self.add_edge(j, w, gamma[j], delta_p[j]);
        }
    }

    /// One edge's step (half-weight `w = h/2`) ending at `gamma` with `∫p = delta_p`; the
    /// interval's length is advanced separately ([`EdgeRegression::add_time`]).
    #[inline]
    pub(crate) fn add_edge(&mut self, j: usize, w: f64, gamma: f64, delta_p: f64) {
        self.p_total[j] += delta_p;
        let fa = self.last_f[j];
        let f = if delta_p.abs() < crate::timing::SMALL_STEP {
            fa + (1.0 - fa) * crate::timing::small_one_minus_decay(delta_p)
        } else {
            -(-self.p_total[j]).exp_m1()
        };
        let g = gamma - self.shift[j];
        let ga = self.last_g[j];
        self.sums[0][j] += w * (ga + g);
        self.sums[1][j] += w * (fa + f);
        self.sums[2][j] += w * (ga * ga + g * g);
        self.sums[3][j] += w * (fa * fa + f * f);
        self.sums[4][j] += w * (ga * fa + g * f);
        self.last_g[j] = g;
        self.last_f[j] = f;
    }

    /// Advance the interval's length by `h` (the per-edge sums are added edge by edge).
    pub(crate) fn add_time(&mut self, h: f64) {
        self.weight += h;
    }

    /// Edge j's `(γ − shift, F)` at its last update.
    pub(crate) fn edge_state(&self, j: usize, gamma: f64) -> (f64, f64) {
        (gamma - self.shift[j], self.last_f[j])
    }

    /// Add a whole run of edge j computed in closed form: its five sums, `∫p`, and γ at the
    /// run's end.
    pub(crate) fn add_run(&mut self, j: usize, sums: [f64; 5], delta_p: f64, gamma: f64) {
        self.p_total[j] += delta_p;
        for (s, v) in self.sums.iter_mut().zip(sums) {
            s[j] += v;
        }
        self.last_g[j] = gamma - self.shift[j];
        self.last_f[j] = -(-self.p_total[j]).exp_m1();
    }

    /// The fits of every edge over the interval so far.
    pub fn finish(&self) -> Vec<EdgeFit> {
        let w = self.weight.max(f64::MIN_POSITIVE);
        (0..self.shift.len())
            .map(|j| {
                let s: [f64; 5] = std::array::from_fn(|k| self.sums[k][j]);
                let (mg, mf) = (s[0] / w, s[1] / w);
                let var_g = (s[2] / w - mg * mg).max(0.0);
                let var_f = (s[3] / w - mf * mf).max(0.0);
                let cov = s[4] / w - mg * mf;
                let (explained, c1) = if var_f > 1e-300 {
                    ((cov * cov / var_f).min(var_g), cov / var_f)
                } else {
                    (0.0, 0.0)
                };
                // γ = c0 + c1 F = (c0 + c1) − c1 f: intercept in f is c0 + c1.
                let c0 = mg - c1 * mf;
                EdgeFit {
                    residual: 0.5 * (var_g - explained),
                    intercept: self.shift[j] + c0 + c1,
                    slope: -c1,
                    mean_p: self.p_total[j] / w,
                    variance: var_g,
                }
            })
            .collect()
    }
}

use crate::NoiseModel;

/// The decision "edge j → σ(j) is the teacher's": `residual ≤ threshold`.
///
/// The threshold is absolute, not relative (1 − r² looks scale-free but is 0/0 once γ_j has
/// converged). Measured with `examples/edge_margins.rs` over 100 random teachers per size (the
/// table in the README's "The learner"): noise-free, true edges stay below ~1e-9 at a sampling
/// step of 0.125 model units (shrinking like h⁴), false edges above ~0.025/n (5.0e-4 at n = 50,
/// 2.5e-4 at n = 100). The default 1e-6 sits between, ~60× above the true edges at twice that
/// step and 25× below the false edges even at n = 1000.
///
/// Observation noise of standard deviation s adds about 0.4·n·s² to a true edge's residual
/// (the noise enters γ_j through x_{σ(j)} and the integral of Σx), so the learner raises the
/// threshold to `NOISE_FACTOR · n · ŝ²` with ŝ estimated from the observations themselves
/// ([`NoiseFloor`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EdgeCriterion {
    /// Smallest threshold used: the noise-free decision level.
    pub threshold: f64,
    /// Adapt the threshold to the estimated observation noise.
    pub adapt_to_noise: bool,
}

impl EdgeCriterion {
    /// The noise-free decision level.
    pub const DEFAULT_THRESHOLD: f64 = 1e-6;
    /// Multiple of the expected noise contribution `n·s²` that the threshold keeps above it.
    pub const NOISE_FACTOR: f64 = 3.0;
    /// Multiple of a true edge's expected residual under the sensor's noise model
    /// ([`ExpectedResidual`]) that the threshold keeps above it.
    pub const MODEL_FACTOR: f64 = 4.0;

    /// The threshold for one edge whose expected residual under the sensor's noise is
    /// `expected`: the larger of [`EdgeCriterion::threshold_for`] and `MODEL_FACTOR · expected`.
    ///
    /// ```
    /// let c = learning::EdgeCriterion::default();
    /// assert_eq!(c.threshold_with(7, 0.0, 0.0), 1e-6);
    /// assert_eq!(c.threshold_with(7, 0.0, 1e-5), 4e-5);
    /// ```
    pub fn threshold_with(&self, n: usize, noise_sd: f64, expected: f64) -> f64 {
        let floor = self.threshold_for(n, noise_sd);
        if self.adapt_to_noise {
            floor.max(Self::MODEL_FACTOR * expected)
        } else {
            floor
        }
    }

    /// The threshold in force for `n` neurons and an estimated noise standard deviation.
    pub fn threshold_for(&self, n: usize, noise_sd: f64) -> f64 {
        if self.adapt_to_noise {
            self.threshold
                .max(Self::NOISE_FACTOR * n as f64 * noise_sd * noise_sd)
        } else {
            self.threshold
        }
    }
}

impl Default for EdgeCriterion {
    fn default() -> Self {
        Self {
            threshold: Self::DEFAULT_THRESHOLD,
            adapt_to_noise: true,
        }
    }
}

/// What a true edge's residual e_j grows to under sensor noise σ²(x) ([`crate::NoiseModel`]),
/// accumulated over one interval from the observations.
///
/// On a true edge j → i the timing rule reads `γ_j = α_j + C f_j − η_i + W_j`, with two noise
/// terms (the derivation is in `DESIGN.md`, "Learning from a sensor"):
/// - `−η_i`, the reading's own noise, through the exact `−Δx_i` of the rule: white, adding
///   `½⟨σ²(x_i)⟩` to e_j;
/// - `W_j`, the noise of `∫G_i`, a random walk with increments `h·∇G_i·η`, where
///   `∂G_i/∂x_i = 1 − 2Σx + 2x_j`, `∂G_i/∂x_k = −2x_i` (k ≠ i, j) and `∂G_i/∂x_j = 0`: over an
///   interval of total variance V its spread about the fit is at most `V/4` (all of it in one
///   step) and `V/6` when spread evenly; e_j gains half of it, taken at `V/8`.
///
/// ```
/// use learning::criterion::ExpectedResidual;
/// use learning::NoiseModel;
/// let m = NoiseModel { additive: 0.01, ..Default::default() };
/// let mut r = ExpectedResidual::new(3);
/// for _ in 0..100 {
///     r.add(0.1, &[1, 2, 0], &[1.0, 0.0, 0.0], &m);
/// }
/// let e = r.finish();
/// // Edge 3 → 1 ends on the winner: ½a² of its own noise and the walk of ∫G_1.
/// assert!(e[2] > 0.5e-4 && e[0] > 0.5e-4);
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExpectedResidual {
    time: f64,
    direct: Vec<f64>,
    walk: Vec<f64>,
    var: Vec<f64>,
    walk_var: Vec<f64>,
    last: Vec<f64>,
}

/// How long (model time units) a quantisation error may stay the same: a reading that does
/// not move keeps its rounding error, which the walk then sums coherently.
pub const QUANTUM_MEMORY: f64 = 10.0;

impl ExpectedResidual {
    /// Accumulators for `n` edges.
    pub fn new(n: usize) -> Self {
        Self {
            time: 0.0,
            direct: vec![0.0; n],
            walk: vec![0.0; n],
            var: vec![0.0; n],
            walk_var: vec![0.0; n],
            last: Vec::new(),
        }
    }

    /// Add a sample `x` (as the rule sees it) ending a step of length `h` under wiring `sigma`.
    ///
    /// A quantised sensor's rounding error is no white noise: it stays while the reading stays
    /// on one step, about `q/|Δx|` samples, so its share `q²/12` of the variance enters the walk
    /// that many times over (at most [`QUANTUM_MEMORY`] time units' worth).
    pub fn add(&mut self, h: f64, sigma: &[usize], x: &[f64], model: &NoiseModel) {
        if h <= 0.0 {
            return;
        }
        if self.last.len() != x.len() {
            self.last = x.to_vec();
        }
        self.time += h;
        let sum: f64 = x.iter().sum();
        let rounding = model.quantum.map_or(0.0, |q| q * q / 12.0);
        let memory = (QUANTUM_MEMORY / h).max(1.0);
        for (k, (&xk, &last)) in x.iter().zip(&self.last).enumerate() {
            let v = model.variance(xk.max(0.0));
            self.var[k] = v;
            self.walk_var[k] = match model.quantum {
                Some(q) => {
                    let steps = (q / (xk - last).abs().max(1e-300)).clamp(1.0, memory);
                    (v - rounding).max(0.0) + rounding * steps
                }
                None => v,
            };
        }
        self.last.copy_from_slice(x);
        let total: f64 = self.walk_var.iter().sum();
        for (j, &i) in sigma.iter().enumerate() {
            let (vi, vj) = (self.walk_var[i], self.walk_var[j]);
            let own = 1.0 - 2.0 * sum + 2.0 * x[j];
            let others = (total - vi - vj).max(0.0);
            self.direct[j] += h * self.var[i];
            self.walk[j] += h * h * (own * own * vi + 4.0 * x[i] * x[i] * others);
        }
    }

    /// The expected residual per edge over the interval so far, and a fresh start.
    pub fn finish(&mut self) -> Vec<f64> {
        let t = self.time.max(f64::MIN_POSITIVE);
        let out = self
            .direct
            .iter()
            .zip(&self.walk)
            .map(|(d, w)| 0.5 * d / t + w / 8.0)
            .collect();
        self.time = 0.0;
        self.direct.iter_mut().for_each(|v| *v = 0.0);
        self.walk.iter_mut().for_each(|v| *v = 0.0);
        out
    }
}

/// Estimates the standard deviation of additive observation noise from the samples: the
/// median absolute third difference of one component per sample (rotating through the
/// neurons). For white noise `Δ³x` has standard deviation `√20·s`; a smooth WLC trajectory
/// contributes `h³x'''`, negligible for most samples, which sit near saddles, and the median
/// ignores the rest.
///
/// ```
/// use learning::NoiseFloor;
/// let mut floor = NoiseFloor::default();
/// let mut state = 1u64;
/// for k in 0..6000 {
///     // A smooth signal plus uniform noise of standard deviation 1e-3 on every component.
///     let mut x = [(k as f64 * 0.01).sin(), 0.5, 0.2];
///     for v in x.iter_mut() {
///         state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
///         let u = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
///         *v += u * 1e-3 * 12f64.sqrt();
///     }
///     floor.observe(&x);
/// }
/// let s = floor.estimate();
/// assert!(s > 0.7e-3 && s < 1.3e-3, "{s}");
/// ```
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NoiseFloor {
    history: Vec<Vec<f64>>,
    values: Vec<f64>,
    next: usize,
}

impl NoiseFloor {
    /// Feed one observation.
    pub fn observe(&mut self, x: &[f64]) {
        // The oldest sample's buffer takes the newest: no allocation per sample.
        let mut newest = if self.history.len() == 4 {
            self.history.remove(0)
        } else {
            Vec::with_capacity(x.len())
        };
        newest.clear();
        newest.extend_from_slice(x);
        self.history.push(newest);
        let history = std::mem::take(&mut self.history);
        self.observe_held(x.len(), history.len(), |age, i| history[3 - age][i]);
        self.history = history;
    }

    /// Feed one sample of n neurons held elsewhere: `x(age, i)` is neuron i's activity `age`
    /// samples ago (0 = this one); `samples` counts the samples so far, this one included.
    /// The same differences as [`NoiseFloor::observe`] of the full vectors.
    pub(crate) fn observe_held(
        &mut self,
        n: usize,
        samples: usize,
        x: impl Fn(usize, usize) -> f64,
    ) {
        if samples >= 4 {
            let i = self.next % n;
            self.next += 1;
            let d3 = x(0, i) - 3.0 * x(1, i) + 3.0 * x(2, i) - x(3, i);
            self.values.push(d3.abs());
        }
    }

    /// The estimate over the samples since the last [`NoiseFloor::clear`]; 0 before 4 samples.
    pub fn estimate(&self) -> f64 {
        if self.values.is_empty() {
            return 0.0;
        }
        let mut v = self.values.clone();
        let mid = v.len() / 2;
        let (_, median, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
        // median |N(0, 20 s²)| = 0.6745 · √20 · s
        *median / (0.6745 * 20f64.sqrt())
    }

    /// Forget the collected differences (keeps the last samples).
    pub fn clear(&mut self) {
        self.values.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two-pass accumulation over many edges gives, bit for bit, the one-pass fits, with
    /// small and large steps mixed.
    #[test]
    fn many_edges_accumulate_exactly_as_one_pass() {
        let n = 40;
        let (mut two, mut one) = (EdgeRegression::new(n), EdgeRegression::new(n));
        let gamma0: Vec<f64> = (0..n).map(|j| 0.3 + 0.01 * j as f64).collect();
        two.start(&gamma0);
        one.start(&gamma0);
        let mut large = false;
        for k in 0..300 {
            let gamma: Vec<f64> = (0..n)
                .map(|j| gamma0[j] + 1e-3 * ((j * k) % 7) as f64)
                .collect();
            let dp: Vec<f64> = (0..n)
                .map(|j| {
                    if (j + k) % 17 == 0 {
                        0.02
                    } else {
                        1e-9 * (j + 1) as f64
                    }
                })
                .collect();
            large |= dp.iter().any(|d| d.abs() >= crate::timing::SMALL_STEP);
            two.add(0.1, &gamma, &dp);
            one.weight += 0.1;
            one.add_one_pass(0.05, &gamma, &dp);
        }
        assert!(large);
        for (a, b) in two.finish().iter().zip(one.finish()) {
            for (x, y) in [
                (a.residual, b.residual),
                (a.intercept, b.intercept),
                (a.slope, b.slope),
                (a.mean_p, b.mean_p),
            ] {
                assert_eq!(x.to_bits(), y.to_bits());
            }
        }
    }
}
