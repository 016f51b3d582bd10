//! What a sensor adds to the activity it reports: a noise model σ²(x) = a² + b²x² (additive
//! and proportional parts), clipping at zero and quantisation, estimated from the observations
//! themselves, and what the learner does with it.
//!
//! Two levels of x pin the two parts down, and a WLC activity visits both all the time: the
//! quiet neurons (x ≈ ε, all but two at any instant) and the winner's plateau (x ≈ 1).
//! - **Plateau**: the median absolute third difference of the winner's readings while it stays
//!   above 0.8: white noise gives `Δ³x` a standard deviation `√20·σ(1)`; the plateau's own
//!   `h³x'''` is negligible.
//! - **Quiet neurons**: the same third differences of the readings outside the three largest of
//!   a sample give `a`, unless the sensor clips at zero. A clipped reading is 0 with
//!   probability `Φ(−μ/a)` for a neuron at level μ, so when zeros are common among the quiet
//!   readings (≥ [`CLIP_SHARE`]) `a` and μ come from a censored-normal fit instead: the share of
//!   zeros `P0` and the 75th percentile `q75` give `μ = −a Φ⁻¹(P0)`, `a = q75 / (z75 − Φ⁻¹(P0))`
//!   — unless the quiet readings hold still (their third differences, 0.46a for clipped white
//!   noise, below 0.2a) or stay within three steps of a quantised sensor's 0.
//! - **Quantisation**: readings that are all integer multiples of one step q (an 8- or 16-bit
//!   sensor) add `q²/12` to a².
//!
//! What the model is for (`DESIGN.md`, "Learning from a sensor"):
//! - a clipped reading of 0 is replaced by the mean of the censored part, `μ − a φ(μ/a)/Φ(−μ/a)`,
//!   so that a quiet neuron's readings are unbiased (clipped noise has mean ≈ 0.4 a, and the
//!   learning rule sums it over every quiet neuron);
//! - the timing rule's drive `G_i` is quadratic in x: its expectation under noise is
//!   `G_i − σ_i²`, so the learner adds σ²(x̂_i) back ([`NoiseModel::drive_bias`]);
//! - a true edge's residual under this noise ([`crate::criterion::ExpectedResidual`]) sets the
//!   edge threshold, and the noise at a hand-over sets the onset detector's hysteresis.

/// Share of zeros among the quiet readings above which the sensor counts as clipping at zero.
pub const CLIP_SHARE: f64 = 0.05;

/// Quiet readings before the estimator gives a model.
pub const MIN_READINGS: usize = 100;

/// Readings kept per statistic: past this the estimator keeps every other one and halves its
/// intake, so memory stays bounded however long the stream.
const KEEP: usize = 8192;

/// The noise a sensor adds, as estimated: σ²(x) = a² + b²x² (quantisation folded into a).
///
/// ```
/// let m = learning::NoiseModel { additive: 0.01, proportional: 0.02, ..Default::default() };
/// assert!((m.variance(1.0) - (1e-4 + 4e-4)).abs() < 1e-15);
/// assert!((m.sd(0.0) - 0.01).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NoiseModel {
    /// a: the standard deviation at x = 0, quantisation included.
    pub additive: f64,
    /// b: the standard deviation per unit of x.
    pub proportional: f64,
    /// Share of the quiet neurons' readings that are exactly zero.
    pub zero_share: f64,
    /// True when the sensor clips at zero (zeros common among the quiet readings).
    pub clipped: bool,
    /// The level μ the quiet neurons sit at, as the censored fit sees it (0 unless clipped).
    pub quiet_level: f64,
    /// The noise the censored fit found below the clip (0 when the zeros are not noise's: a
    /// quantised sensor rounding quiet neurons to 0, or no clipping).
    pub censored_sd: f64,
    /// The quantisation step, when every reading is a multiple of one.
    pub quantum: Option<f64>,
    /// Readings the estimate rests on (quiet, plateau).
    pub readings: (usize, usize),
}

impl NoiseModel {
    /// σ²(x) = a² + b²x².
    pub fn variance(&self, x: f64) -> f64 {
        self.additive * self.additive + self.proportional * self.proportional * x * x
    }

    /// σ(x).
    pub fn sd(&self, x: f64) -> f64 {
        self.variance(x).sqrt()
    }

    /// True when the model holds anything worth correcting for: σ(1) above 1e-5 (below that
    /// the corrections are under a part in 10¹⁰ of the learning rule's terms per time unit,
    /// and the estimate itself is at the level of a smooth trajectory's own third
    /// differences; a CSV written to six decimals is quantised at 1e-6 and needs none).
    pub fn is_noisy(&self) -> bool {
        self.variance(1.0) > 1e-10
    }

    /// What a clipped reading of 0 stands for: the mean of the censored noise at the quiet
    /// level, `μ − a φ(μ/a)/Φ(−μ/a)` (≈ −0.80 a at μ = 0); `None` when the sensor does not clip.
    ///
    /// ```
    /// let m = learning::NoiseModel { additive: 0.03, censored_sd: 0.03, clipped: true, ..Default::default() };
    /// let c = m.censored_mean().unwrap();
    /// assert!((c + 0.03 * (2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-6);
    /// ```
    pub fn censored_mean(&self) -> Option<f64> {
        if !self.clipped || self.censored_sd <= 0.0 {
            return None;
        }
        let (mu, a) = (self.quiet_level, self.censored_sd);
        let z = mu / a;
        let tail = normal_cdf(-z).max(1e-12);
        Some(mu - a * normal_pdf(z) / tail)
    }

    /// The bias the noise puts into the timing rule's drive `G_i` at a reading `x_i`, to be
    /// added back: `E[G_i(x̂)] = G_i(x) − E[(x̂_i − x_i)²]`. A censored reading (replaced by
    /// [`NoiseModel::censored_mean`] `c`) stands for a variance of c², which makes the
    /// expectation right for a quiet neuron (0.82 a² on average) as for an active one (a²).
    pub fn drive_bias(&self, x_hat: f64, censored: bool) -> f64 {
        if censored {
            self.censored_mean().map_or(0.0, |c| c * c)
        } else {
            self.variance(x_hat.max(0.0))
        }
    }
}

/// Estimates a [`NoiseModel`] from a stream of observations (see the module docs).
///
/// ```
/// use learning::NoiseEstimator;
/// let mut est = NoiseEstimator::default();
/// let mut state = 7u64;
/// let mut gauss = || {
///     // Box–Muller from a small LCG: a sensor's Gaussian noise.
///     let mut u = || { state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
///                      ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64 };
///     (-2.0 * u().ln()).sqrt() * (std::f64::consts::TAU * u()).cos()
/// };
/// for k in 0..20_000 {
///     // Neuron 0 on, four quiet ones; 1 % proportional and 0.2 % additive noise.
///     let x: Vec<f64> = [0.999, 1e-4, 1e-4, 1e-4, 1e-4].iter()
///         .map(|v| v * (1.0 + 0.01 * gauss()) + 0.002 * gauss()).collect();
///     est.observe(&x);
/// }
/// let m = est.model();
/// assert!((m.additive - 0.002).abs() < 2e-4, "{m:?}");
/// assert!((m.proportional - 0.01).abs() < 1e-3, "{m:?}");
/// assert!(!m.clipped);
/// ```
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NoiseEstimator {
    last: Vec<[f64; 3]>,
    samples: usize,
    quiet_d3: Thinned,
    quiet_level: Thinned,
    plateau_d3: Thinned,
    plateau_level: (f64, usize),
    zeros: (usize, usize),
    readings: Thinned,
    // The largest readings of the last four samples, newest first: a reading counts as quiet
    // by what the *other* samples showed, so that choosing it does not bias its own noise
    // (the lowest readings of a sample are biased low).
    tops: [[usize; 3]; 4],
}

impl NoiseEstimator {
    /// Feed one observation (every reading as the sensor gave it). A frame equal to the last
    /// one is skipped: a recording sampled faster than it was made holds its frames, and a
    /// held frame is no new reading (counting it would bias the choice of quiet readings).
    pub fn observe(&mut self, x: &[f64]) {
        let n = x.len();
        if self.last.len() != n {
            self.last = vec![[0.0; 3]; n];
            self.samples = 0;
        } else if self.samples > 0 && x.iter().zip(&self.last).all(|(v, h)| *v == h[0]) {
            return;
        }
        let top = top3(x);
        let excluded = 3.min(n.saturating_sub(2));
        let ready = self.samples >= 4;
        // The winner's plateau: the same winner over the four samples, all above 0.8 (its
        // core, away from the rise and fall whose own third differences are not small).
        let w = top[0];
        if ready && self.tops[..3].iter().all(|t| t[0] == w) {
            let h = self.last[w];
            if x[w] > 0.8 && h.iter().all(|v| *v > 0.8) {
                self.plateau_d3
                    .push((x[w] - 3.0 * h[0] + 3.0 * h[1] - h[2]).abs());
                self.plateau_level.0 += x[w];
                self.plateau_level.1 += 1;
            }
        }
        if ready {
            let (previous, before_window) = (self.tops[0], self.tops[3]);
            for (i, &v) in x.iter().enumerate() {
                if !previous[..excluded].contains(&i) {
                    self.zeros.1 += 1;
                    if v == 0.0 {
                        self.zeros.0 += 1;
                    }
                    self.quiet_level.push(v);
                }
                if !before_window[..excluded].contains(&i) {
                    let h = self.last[i];
                    self.quiet_d3
                        .push((v - 3.0 * h[0] + 3.0 * h[1] - h[2]).abs());
                }
            }
        }
        for (i, &v) in x.iter().enumerate() {
            let h = &mut self.last[i];
            *h = [v, h[0], h[1]];
        }
        // Every reading of the frame: a slow signal whose frames are skipped while they hold
        // steps by one grid point per frame, so readings of one neuron every few frames would
        // all share a residue of the grid and hide its step.
        for &v in x {
            self.readings.push(v);
        }
        self.tops = [top, self.tops[0], self.tops[1], self.tops[2]];
        self.samples += 1;
    }

    /// The model as estimated so far: all zeros (noise-free) until [`MIN_READINGS`] quiet
    /// readings have been seen, too few to tell noise from a trajectory's own steps.
    pub fn model(&self) -> NoiseModel {
        if self.quiet_level.len_seen < MIN_READINGS {
            return NoiseModel::default();
        }
        let zero_share = if self.zeros.1 > 0 {
            self.zeros.0 as f64 / self.zeros.1 as f64
        } else {
            0.0
        };
        let clipped = zero_share >= CLIP_SHARE;
        let quantum = quantum_of(&self.readings.values);
        let d3_sd = self.quiet_d3.quantile(0.5) / D3_MEDIAN;
        let mut quiet_level = 0.0;
        let mut censored_sd = 0.0;
        let mut a = d3_sd;
        if clipped && zero_share <= 0.95 {
            // Censored-normal fit from the share of zeros and the 75th percentile.
            let q75 = self.quiet_level.quantile(0.75);
            let z0 = normal_quantile(zero_share);
            let denom = Z75 - z0;
            let fit = (q75 > 0.0 && denom > 0.05).then(|| q75 / denom);
            // Zeros of a quantised sensor whose quiet readings stay within a few steps of 0
            // are its rounding of quiet neurons, not noise cut off at zero: nothing to replace.
            let rounding = quantum.is_some_and(|q| q75 < 3.0 * q);
            // Clipped white noise keeps its sample-to-sample scatter (the third differences of
            // max(0, η) give 0.46 of η's σ); zeros beside quiet readings that hold still are
            // a level, not noise cut off at zero.
            let scattered = fit.is_some_and(|a| d3_sd > 0.2 * a);
            if let (Some(fit), false, true) = (fit, rounding, scattered) {
                a = fit;
                censored_sd = fit;
                quiet_level = -fit * z0;
            }
        }
        if let Some(q) = quantum {
            a = (a * a + q * q / 12.0).sqrt();
        }
        let plateau = self.plateau_d3.quantile(0.5) / D3_MEDIAN;
        let level = if self.plateau_level.1 > 0 {
            self.plateau_level.0 / self.plateau_level.1 as f64
        } else {
            1.0
        };
        let b = ((plateau * plateau - a * a).max(0.0)).sqrt() / level.max(0.5);
        NoiseModel {
            additive: a,
            proportional: b,
            zero_share,
            clipped,
            quiet_level,
            censored_sd,
            quantum,
            readings: (self.quiet_level.len_seen, self.plateau_d3.len_seen),
        }
    }
}

/// z of the 75th percentile of N(0, 1).
const Z75: f64 = 0.674_489_750_196_081_7;
/// The median of |N(0, 20)|: the third difference of white noise of unit variance.
const D3_MEDIAN: f64 = Z75 * 4.472_135_954_999_579;

/// The indices of the three largest readings (fewer for n < 3, padded with the first).
fn top3(x: &[f64]) -> [usize; 3] {
    let mut top = [0usize; 3];
    let mut vals = [f64::NEG_INFINITY; 3];
    for (i, &v) in x.iter().enumerate() {
        if v > vals[0] {
            (top, vals) = ([i, top[0], top[1]], [v, vals[0], vals[1]]);
        } else if v > vals[1] {
            (top[1], top[2], vals[1], vals[2]) = (i, top[1], v, vals[1]);
        } else if v > vals[2] {
            (top[2], vals[2]) = (i, v);
        }
    }
    top
}

/// A bounded sample of a stream: every `stride`-th value, the stride doubling whenever
/// [`KEEP`] values are held.
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Thinned {
    values: Vec<f64>,
    stride: usize,
    skipped: usize,
    len_seen: usize,
}

impl Thinned {
    fn push(&mut self, v: f64) {
        self.len_seen += 1;
        if self.stride == 0 {
            self.stride = 1;
        }
        self.skipped += 1;
        if self.skipped < self.stride {
            return;
        }
        self.skipped = 0;
        if self.values.len() == KEEP {
            let mut k = 0;
            self.values.retain(|_| {
                k += 1;
                k % 2 == 0
            });
            self.stride *= 2;
        }
        self.values.push(v);
    }

    fn quantile(&self, q: f64) -> f64 {
        if self.values.is_empty() {
            return 0.0;
        }
        let mut v = self.values.clone();
        let k = ((v.len() - 1) as f64 * q).round() as usize;
        let (_, x, _) = v.select_nth_unstable_by(k, f64::total_cmp);
        *x
    }
}

/// The step every reading is a multiple of, if there is one: the smallest gap between
/// distinct readings, accepted when at least 64 nonzero readings all sit on its grid and it is
/// a sensor's (between 1e-7 and 2⁻⁴).
fn quantum_of(readings: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = readings
        .iter()
        .map(|r| r.abs())
        .filter(|r| *r > 0.0)
        .collect();
    if v.len() < 64 {
        return None;
    }
    v.sort_by(f64::total_cmp);
    v.dedup();
    let step = v
        .windows(2)
        .map(|w| w[1] - w[0])
        .chain(v.first().copied())
        .fold(f64::INFINITY, f64::min);
    ((1e-7..=0.0625).contains(&step) && v.iter().all(|r| on_grid(*r, step))).then_some(step)
}

fn on_grid(v: f64, step: f64) -> bool {
    let r = v / step;
    (r - r.round()).abs() < 1e-6 * r.max(1.0)
}

/// The median of `values` (the mean of the middle two for an even count; 0 for none).
///
/// ```
/// assert_eq!(learning::noise::median(&[3.0, 1.0, 2.0]), 2.0);
/// assert_eq!(learning::noise::median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
/// ```
pub fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// The standard normal density.
fn normal_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (std::f64::consts::TAU).sqrt()
}

/// The standard normal distribution function (Abramowitz–Stegun 7.1.26 through erf, |error|
/// below 1.5e-7).
fn normal_cdf(z: f64) -> f64 {
    let x = z.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erf = 1.0 - poly * (-x * x).exp();
    if z >= 0.0 {
        0.5 * (1.0 + erf)
    } else {
        0.5 * (1.0 - erf)
    }
}

/// The standard normal quantile (bisection on [`normal_cdf`]; p in (0, 1)).
fn normal_quantile(p: f64) -> f64 {
    let (mut lo, mut hi) = (-8.0, 8.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if normal_cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Gauss(u64);
    impl Gauss {
        fn next(&mut self) -> f64 {
            let mut u = || {
                self.0 = self
                    .0
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            (-2.0 * u().ln()).sqrt() * (std::f64::consts::TAU * u()).cos()
        }
    }

    fn levels() -> [f64; 6] {
        [0.999, 2e-4, 1e-4, 1e-4, 1e-4, 1e-4]
    }

    #[test]
    fn clipped_additive_noise_is_fitted_as_censored() {
        let mut g = Gauss(3);
        let mut est = NoiseEstimator::default();
        for _ in 0..30_000 {
            let x: Vec<f64> = levels()
                .iter()
                .map(|v| (v + 0.03 * g.next()).max(0.0))
                .collect();
            est.observe(&x);
        }
        let m = est.model();
        assert!(m.clipped, "{m:?}");
        assert!((m.additive - 0.03).abs() < 0.0015, "{m:?}");
        assert!(m.proportional < 0.005, "{m:?}");
        assert!(m.quiet_level.abs() < 0.003, "{m:?}");
    }

    #[test]
    fn an_eight_bit_sensor_is_seen_as_quantised() {
        let mut g = Gauss(5);
        let mut est = NoiseEstimator::default();
        let q = 1.0 / 256.0;
        for k in 0..5000 {
            let x: Vec<f64> = [0.6 + 0.3 * (k as f64 * 0.01).sin(), 0.2, 0.1, 1e-4]
                .iter()
                .map(|v| ((v + 1e-4 * g.next()) / q).round() * q)
                .collect();
            est.observe(&x);
        }
        let m = est.model();
        assert_eq!(m.quantum, Some(q), "{m:?}");
        assert!(m.additive >= 0.99 * q / 12f64.sqrt(), "{m:?}");
        assert!(m.censored_mean().is_none(), "{m:?}");
    }

    #[test]
    fn a_clean_activity_has_no_noise() {
        let mut est = NoiseEstimator::default();
        for k in 0..5000 {
            let t = k as f64 * 0.05;
            let x = [
                0.999 - 1e-3 * (t * 0.1).sin(),
                1e-4 * (1.0 + 0.1 * t.sin()),
                1e-4,
                1e-4 * (0.02 * t).exp(),
            ];
            est.observe(&x);
        }
        let m = est.model();
        assert!(!m.is_noisy(), "{m:?}");
        assert!(m.quantum.is_none());
    }

    #[test]
    fn the_normal_functions_agree_with_tables() {
        assert!((normal_cdf(1.0) - 0.841_344_746).abs() < 2e-7);
        assert!((normal_quantile(0.75) - Z75).abs() < 1e-6);
        assert!((normal_quantile(0.5)).abs() < 1e-9);
    }
}
