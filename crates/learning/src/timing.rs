//! The timing rule of paper eq. 10–11 (Theorem 1), integrated from observed samples.
//!
//! For the learner's edge `j → i = σ(j)` the rule `γ = γ0 + W_yᵀ(θ − (x − x0))`,
//! `θ' = x ⊙ (1 − ρ_γ x) + ε` reads, component by component,
//!
//! `γ_j' = G_i(x) − p_j γ_j − x_i'`, with `G_i = x_i (1 − 2Σx + x_i + 2x_j) + ε` and
//! `p_j = x_i x_j` (eq. 12),
//!
//! a linear equation in γ_j driven only by the observed teacher state x. Between two samples
//! it is integrated with an exponential trapezoidal rule: `P = ∫p` and `∫G` by the trapezoid,
//! `Δx_i` exactly, and `γ_b = γ_a e^{−ΔP} + (∫G − Δx_i) φ(ΔP)` with `φ(z) = (1 − e^{−z})/z`.
//! On a true edge the drive is `α_j p_j + x_i'`, so α_j stays an exact fixed point and the
//! only error is the trapezoid's on `∫x_i'` against the exact `Δx_i`: by Euler–Maclaurin a
//! bounded `O(h²)` term that does not accumulate over periods. The learner never reads α nor
//! its own network's state.

/// The quadratic term `p_j = x_{σ(j)} x_j` of paper eq. 12 for every learner edge.
pub fn p_terms(sigma: &[usize], x: &[f64], out: &mut [f64]) {
    for (j, o) in out.iter_mut().enumerate() {
        *o = p_term(x[sigma[j]], x[j]);
    }
}

/// The observable drive `G_{σ(j)}(x)` for every learner edge (see the module docs).
pub fn drive_terms(sigma: &[usize], x: &[f64], epsilon: f64, out: &mut [f64]) {
    let sum: f64 = x.iter().sum();
    for (j, o) in out.iter_mut().enumerate() {
        *o = drive_term(x[sigma[j]], x[j], sum, epsilon);
    }
}

/// `p_j` from `x_σ(j)` and `x_j`.
#[inline(always)]
fn p_term(successor_x: f64, x: f64) -> f64 {
    successor_x * x
}

/// `G_σ(j)` from `x_σ(j)`, `x_j` and `Σx`.
#[inline(always)]
fn drive_term(successor_x: f64, x: f64, sum: f64, epsilon: f64) -> f64 {
    successor_x * (1.0 - 2.0 * sum + successor_x + 2.0 * x) + epsilon
}

/// `x_σ(j)`, `p_j` and `G_σ(j)` of every edge in one pass (the same numbers as [`p_terms`]
/// and [`drive_terms`]).
fn edge_terms(
    sigma: &[usize],
    x: &[f64],
    epsilon: f64,
    successor_x: &mut [f64],
    p: &mut [f64],
    g: &mut [f64],
) {
    let sum: f64 = x.iter().sum();
    for (s, &i) in successor_x.iter_mut().zip(sigma) {
        *s = x[i];
    }
    let n = p.len();
    let (xs, x) = (&successor_x[..n], &x[..n]);
    crate::vector::widest(|| {
        for j in 0..n {
            p[j] = p_term(xs[j], x[j]);
            g[j] = drive_term(xs[j], x[j], sum, epsilon);
        }
    });
}

/// `(1 − e^{−z}) / z`, accurate for small z.
pub fn phi(z: f64) -> f64 {
    if z.abs() < 1e-8 {
        1.0 - 0.5 * z
    } else {
        -(-z).exp_m1() / z
    }
}

/// Below this |∫p| a step's e^{−z} and φ(z) come from their Taylor polynomials
/// ([`decay_and_phi`]).
///
/// ```
/// let (d, _) = learning::timing::decay_and_phi(learning::timing::SMALL_STEP * 0.5);
/// assert_eq!(d, 1.0 - 5e-5 * (1.0 - 5e-5 * (0.5 - 5e-5 / 6.0)));
/// ```
pub const SMALL_STEP: f64 = 1e-4;

/// `(e^{−z}, φ(z))` of one step. Most edges are quiescent (both neurons near ε, so
/// z = ∫p ~ h ε²): for |z| < 1e-4 their Taylor polynomials to z³ are exact to the last bit
/// (the next terms, z⁴/24 and z⁴/120, are below 5e-18), and spare the two transcendental calls
/// that dominated the learner's per-sample cost.
///
/// ```
/// let (d, w) = learning::timing::decay_and_phi(3e-5);
/// assert!((d - (-3e-5f64).exp()).abs() <= f64::EPSILON);
/// assert!((w - learning::timing::phi(3e-5)).abs() <= f64::EPSILON);
/// ```
#[inline]
pub fn decay_and_phi(z: f64) -> (f64, f64) {
    if z.abs() < SMALL_STEP {
        small_decay_and_phi(z)
    } else {
        ((-z).exp(), phi(z))
    }
}

/// The Taylor branch of [`decay_and_phi`]: e^{−z} and φ(z) to z³.
#[inline(always)]
fn small_decay_and_phi(z: f64) -> (f64, f64) {
    let decay = 1.0 - small_one_minus_decay(z);
    let weight = 1.0 - z * (0.5 - z * (1.0 / 6.0 - z / 24.0));
    (decay, weight)
}

/// `1 − e^{−z}` to z³, exact to rounding for |z| < [`SMALL_STEP`] (the edge regression's
/// small-step update of f = 1 − e^{−P}).
#[inline(always)]
pub(crate) fn small_one_minus_decay(z: f64) -> f64 {
    z * (1.0 - z * (0.5 - z / 6.0))
}

/// `G_σ(j) += E[noise²]` of the successor's reading, for every edge (see
/// [`crate::NoiseModel::drive_bias`]).
fn add_noise_bias(noise: Option<&(crate::NoiseModel, Option<f64>)>, xs: &[f64], g: &mut [f64]) {
    if let Some((model, censored)) = noise {
        for (g, &x) in g.iter_mut().zip(xs) {
            *g += model.drive_bias(x, Some(x) == *censored);
        }
    }
}

/// One edge's terms at one sample: `x_σ(j)`, `p_j` and `G_σ(j)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct EdgeEnd {
    pub successor_x: f64,
    pub p: f64,
    pub g: f64,
}

/// The state of the timing rule: γ and the per-edge sample values of the last observation.
///
/// ```
/// use learning::TimingRule;
/// // A true edge (σ = teacher's pathway) keeps γ = α fixed: feed a made-up but consistent x.
/// let mut rule = TimingRule::new(vec![0.3, 0.3, 0.3], 1e-4);
/// let sigma = [1, 2, 0];
/// rule.observe(&sigma, 0.0, &[0.9, 0.1, 0.01]);
/// rule.observe(&sigma, 0.1, &[0.85, 0.14, 0.01]);
/// assert!(rule.gamma().iter().all(|g| g.is_finite()));
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TimingRule {
    gamma: Vec<f64>,
    epsilon: f64,
    last: Option<(f64, Vec<f64>)>,
    // Per edge, at the step's start [0] and end [1]: p_j, G_σ(j) and x_σ(j) (gathered once, so
    // that the update loop reads contiguous memory and vectorises).
    p: [Vec<f64>; 2],
    g: [Vec<f64>; 2],
    successor_x: [Vec<f64>; 2],
    // The step's drive ∫G − Δx per edge, kept for the edges whose step is not small.
    drive: Vec<f64>,
    // The σ under which the step-end terms were computed; empty before.
    cached_sigma: Vec<usize>,
    // The sensor's noise, whose bias in G the rule adds back ([`TimingRule::set_noise`]).
    noise: Option<(crate::NoiseModel, Option<f64>)>,
}

impl TimingRule {
    /// Start from γ0 (any finite values; the user's γ0 is checked positive upstream).
    pub fn new(gamma0: Vec<f64>, epsilon: f64) -> Self {
        let n = gamma0.len();
        let z = || [vec![0.0; n], vec![0.0; n]];
        Self {
            gamma: gamma0,
            epsilon,
            last: None,
            p: z(),
            g: z(),
            successor_x: z(),
            drive: vec![0.0; n],
            cached_sigma: Vec::new(),
            noise: None,
        }
    }

    /// Observations carry the sensor noise `model` (`None`: exact): each step's drive `G_i`
    /// gets the noise's bias added back ([`crate::NoiseModel::drive_bias`]), a reading equal
    /// to the model's censored mean counting as a clipped one.
    ///
    /// ```
    /// let mut rule = learning::TimingRule::new(vec![0.3; 3], 1e-4);
    /// rule.set_noise(Some(learning::NoiseModel { additive: 0.01, ..Default::default() }));
    /// rule.observe(&[1, 2, 0], 0.0, &[0.9, 0.1, 0.01]);
    /// ```
    pub fn set_noise(&mut self, model: Option<crate::NoiseModel>) {
        self.noise = model
            .filter(crate::NoiseModel::is_noisy)
            .map(|m| (m, m.censored_mean()));
    }

    /// The current γ (per neuron: the coupling of neuron j's outgoing edge).
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }

    /// Forget the last observation: the next one starts the rule afresh, as the first did
    /// (nothing is integrated between the two).
    ///
    /// ```
    /// let mut rule = learning::TimingRule::new(vec![0.3; 3], 1e-4);
    /// rule.observe(&[1, 2, 0], 0.0, &[0.9, 0.1, 0.01]);
    /// rule.forget_last();
    /// assert_eq!(rule.last_t(), None);
    /// ```
    pub fn forget_last(&mut self) {
        self.last = None;
    }

    /// Time of the last observation.
    pub fn last_t(&self) -> Option<f64> {
        self.last.as_ref().map(|s| s.0)
    }

    /// Feed the observation `x` at time `t` (model units) under the learner's current wiring
    /// `sigma` (0-based successors). Writes `ΔP_j = ∫p_j` over the step (zeros on the first
    /// call) into `delta_p`.
    ///
    /// Every edge is first updated with the small-step polynomials of [`decay_and_phi`] in one
    /// branch-free loop; the few edges whose step is not small (|ΔP| ≥ 1e-4: their neurons are
    /// handing over) are then redone with the transcendental branch. The numbers are those of
    /// [`decay_and_phi`] edge by edge.
    pub fn observe_into(&mut self, sigma: &[usize], t: f64, x: &[f64], delta_p: &mut [f64]) {
        let Some((t_last, x_last)) = &mut self.last else {
            delta_p.iter_mut().for_each(|d| *d = 0.0);
            self.last = Some((t, x.to_vec()));
            return;
        };
        let h = t - *t_last;
        // Both ends under the current σ: the last sample's values serve again as this step's
        // start unless σ changed since (a rewiring between two samples).
        let [pa, pb] = &mut self.p;
        let [ga, gb] = &mut self.g;
        let [xa, xb] = &mut self.successor_x;
        if self.cached_sigma.as_slice() == sigma {
            std::mem::swap(pa, pb);
            std::mem::swap(ga, gb);
            std::mem::swap(xa, xb);
        } else {
            edge_terms(sigma, x_last, self.epsilon, xa, pa, ga);
            add_noise_bias(self.noise.as_ref(), xa, ga);
            self.cached_sigma.clear();
            self.cached_sigma.extend_from_slice(sigma);
        }
        edge_terms(sigma, x, self.epsilon, xb, pb, gb);
        add_noise_bias(self.noise.as_ref(), xb, gb);
        let n = self.gamma.len();
        let (pa, pb, ga, gb, xa, xb) = (&pa[..n], &pb[..n], &ga[..n], &gb[..n], &xa[..n], &xb[..n]);
        let (drive, delta_p) = (&mut self.drive[..n], &mut delta_p[..n]);
        let gamma = &mut self.gamma[..n];
        if n < crate::vector::MIN_EDGES {
            // Short loops: one pass with the branch is cheaper than two passes.
            for j in 0..n {
                let dp = 0.5 * h * (pa[j] + pb[j]);
                let da = 0.5 * h * (ga[j] + gb[j]) - (xb[j] - xa[j]);
                let (decay, weight) = decay_and_phi(dp);
                gamma[j] = gamma[j] * decay + da * weight;
                delta_p[j] = dp;
            }
            *t_last = t;
            x_last.copy_from_slice(x);
            return;
        }
        crate::vector::widest(|| {
            for j in 0..n {
                let dp = 0.5 * h * (pa[j] + pb[j]);
                let da = 0.5 * h * (ga[j] + gb[j]) - (xb[j] - xa[j]);
                let (decay, weight) = small_decay_and_phi(dp);
                let small = dp.abs() < SMALL_STEP;
                let updated = gamma[j] * decay + da * weight;
                gamma[j] = if small { updated } else { gamma[j] };
                delta_p[j] = dp;
                drive[j] = da;
            }
        });
        for j in 0..n {
            let dp = delta_p[j];
            if !(dp.abs() < SMALL_STEP) {
                let (decay, weight) = decay_and_phi(dp);
                self.gamma[j] = self.gamma[j] * decay + drive[j] * weight;
            }
        }
        *t_last = t;
        x_last.copy_from_slice(x);
    }

    /// One edge's step of length `h` between two samples, each given by its
    /// [`TimingRule::edge_end`]: the update [`TimingRule::observe_into`] makes of that edge.
    /// Returns `ΔP_j`.
    #[inline]
    pub(crate) fn step_edge(&mut self, j: usize, h: f64, a: EdgeEnd, b: EdgeEnd) -> f64 {
        let dp = 0.5 * h * (a.p + b.p);
        let da = 0.5 * h * (a.g + b.g) - (b.successor_x - a.successor_x);
        let (decay, weight) = decay_and_phi(dp);
        self.gamma[j] = self.gamma[j] * decay + da * weight;
        dp
    }

    /// An edge's terms at one sample from `x_σ(j)`, `x_j` and `Σx`.
    #[inline]
    pub(crate) fn edge_end(&self, successor_x: f64, x: f64, sum: f64) -> EdgeEnd {
        EdgeEnd {
            successor_x,
            p: p_term(successor_x, x),
            g: drive_term(successor_x, x, sum, self.epsilon),
        }
    }

    /// γ, to be changed by the learner's closed-form runs.
    pub(crate) fn gamma_mut(&mut self) -> &mut [f64] {
        &mut self.gamma
    }

    /// ε of the rule.
    pub(crate) fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// [`TimingRule::observe_into`] discarding `ΔP`.
    pub fn observe(&mut self, sigma: &[usize], t: f64, x: &[f64]) {
        let mut dp = vec![0.0; self.gamma.len()];
        self.observe_into(sigma, t, x, &mut dp);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Taylor branch agrees with the transcendental one to a couple of ulps on both sides
    /// of the switch-over, for z of either sign (γ's step uses z ≥ 0; the bound holds anyway).
    #[test]
    fn the_small_step_branch_is_exact_to_rounding() {
        for k in -1000..=1000 {
            let z = 1e-4 * k as f64 / 1000.0 * 0.999_999;
            let (d, w) = decay_and_phi(z);
            assert!((d - (-z).exp()).abs() <= 2.0 * f64::EPSILON, "e^-z at {z}");
            assert!((w - phi(z)).abs() <= 2.0 * f64::EPSILON, "φ at {z}");
        }
        assert_eq!(decay_and_phi(0.5), ((-0.5f64).exp(), phi(0.5)));
    }

    /// The two-pass update of many edges gives, bit for bit, what the plain per-edge formula
    /// gives, with small and large steps mixed (some edges hand over, most do not).
    #[test]
    fn many_edges_update_exactly_as_one_at_a_time() {
        let n = 40;
        // A cycle whose edge (j, j + 1) joins the two neurons that are on together.
        let sigma: Vec<usize> = (0..n).map(|j| (j + 1) % n).collect();
        let epsilon = 1e-4;
        let mut saw_large = false;
        let mut rule = TimingRule::new(vec![0.5; n], epsilon);
        let mut gamma = vec![0.5; n];
        let mut dp = vec![0.0; n];
        let sample = |k: usize| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    if (i + k / 7) % n < 2 {
                        0.4 + 0.01 * k as f64 % 0.5
                    } else {
                        1e-4 * (1.0 + (i * k % 5) as f64 * 0.1)
                    }
                })
                .collect()
        };
        let mut last = sample(0);
        rule.observe_into(&sigma, 0.0, &last, &mut dp);
        for k in 1..200 {
            let (t0, t1) = ((k - 1) as f64 * 0.1, k as f64 * 0.1);
            let x = sample(k);
            rule.observe_into(&sigma, t1, &x, &mut dp);
            let (mut pa, mut pb, mut ga, mut gb) =
                (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            p_terms(&sigma, &last, &mut pa);
            p_terms(&sigma, &x, &mut pb);
            drive_terms(&sigma, &last, epsilon, &mut ga);
            drive_terms(&sigma, &x, epsilon, &mut gb);
            for j in 0..n {
                let i = sigma[j];
                let step = 0.5 * (t1 - t0) * (pa[j] + pb[j]);
                let da = 0.5 * (t1 - t0) * (ga[j] + gb[j]) - (x[i] - last[i]);
                let (decay, weight) = decay_and_phi(step);
                gamma[j] = gamma[j] * decay + da * weight;
                assert_eq!(dp[j].to_bits(), step.to_bits());
                saw_large |= step.abs() >= SMALL_STEP;
            }
            last = x;
        }
        for (a, b) in rule.gamma().iter().zip(&gamma) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert!(saw_large, "no large step exercised");
    }
}
