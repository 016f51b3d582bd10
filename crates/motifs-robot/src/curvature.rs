//! Path curvature c(t) (paper eq. 27) and the curvature distance D(t) (paper eq. 26).
//!
//! # Smoothing
//! Curvature needs second derivatives, which amplify position noise by ~1/h². Paths are
//! differentiated with Savitzky–Golay filters (a cubic least-squares fit over a sliding window,
//! evaluated analytically): on a clean path a short window keeps the jumps of curvature at motif
//! switches sharp, on a camera path with centimetre noise a window of a few seconds is needed.
//! The README tabulates D against window length; a cubic fit over ±`half_window` samples was
//! chosen over a wavelet denoiser because it is exact on the arcs and lines the robot draws
//! (locally polynomial) and has a single, interpretable parameter.
//!
//! # Distance
//! `D(t) = min_{τ∈[0,T]} [ (1/T) ∫_{t−T}^{t} |c_T(s) − c_L(s−τ)|² ds ]^{1/2}`, on a uniform grid:
//! for every lag the windowed sum is updated in O(1) per time step, so D at every grid point of
//! a run costs O(M·N) for M points and N lags — cheaper than an FFT cross-correlation per point,
//! O(M·N log N). The sums are recomputed exactly every N steps to stop rounding drift.

use nalgebra::DMatrix;

/// Savitzky–Golay derivative estimation: a polynomial fit of degree `order` over
/// `2·half_window + 1` samples, evaluated at each sample (windows are shifted inwards at the
/// ends of the path).
#[derive(Debug, Clone)]
pub struct Smoother {
    /// Half-width of the window, samples.
    pub half_window: usize,
    order: usize,
    // (order+1) × (2m+1) pseudo-inverse of the Vandermonde matrix on offsets −m..m.
    pinv: DMatrix<f64>,
}

impl Smoother {
    /// A cubic fit over ±`half_window` samples (at least 2).
    pub fn cubic(half_window: usize) -> Self {
        Self::new(half_window.max(2), 3)
    }

    /// A fit of degree `order` (< 2·half_window + 1) over ±`half_window` samples.
    pub fn new(half_window: usize, order: usize) -> Self {
        let m = half_window as i64;
        let rows = (2 * m + 1) as usize;
        let a = DMatrix::from_fn(rows, order + 1, |i, k| {
            ((i as i64 - m) as f64).powi(k as i32)
        });
        let ata = a.transpose() * &a;
        let pinv = ata.try_inverse().map_or_else(
            || DMatrix::zeros(order + 1, rows),
            |inv| inv * a.transpose(),
        );
        Self {
            half_window,
            order,
            pinv,
        }
    }

    /// First and second derivatives of `v` sampled every `h` seconds.
    pub fn derivatives(&self, v: &[f64], h: f64) -> (Vec<f64>, Vec<f64>) {
        let n = v.len();
        let m = self.half_window;
        let mut d1 = vec![0.0; n];
        let mut d2 = vec![0.0; n];
        if n < 2 * m + 1 {
            return (d1, d2);
        }
        let mut coeffs = vec![0.0; self.order + 1];
        for i in 0..n {
            let c = i.clamp(m, n - 1 - m);
            let window = &v[c - m..=c + m];
            for (k, coef) in coeffs.iter_mut().enumerate() {
                *coef = (0..window.len())
                    .map(|j| self.pinv[(k, j)] * window[j])
                    .sum();
            }
            let s = i as f64 - c as f64;
            // p(s) = Σ a_k s^k; p' = Σ k a_k s^{k−1}; p'' = Σ k(k−1) a_k s^{k−2}.
            let (mut p1, mut p2) = (0.0, 0.0);
            for (k, &a) in coeffs.iter().enumerate() {
                if k >= 1 {
                    p1 += k as f64 * a * s.powi(k as i32 - 1);
                }
                if k >= 2 {
                    p2 += (k * (k - 1)) as f64 * a * s.powi(k as i32 - 2);
                }
            }
            d1[i] = p1 / h;
            d2[i] = p2 / (h * h);
        }
        (d1, d2)
    }
}

/// Largest |curvature| reported (1/m): turning on the spot has no finite curvature.
pub const MAX_CURVATURE: f64 = 100.0;

/// Curvature (paper eq. 27) of a path sampled every `h` seconds.
///
/// ```
/// use motifs_robot::curvature::{curvature, Smoother};
/// // A circle of radius 0.17 m at 0.1 m/s sampled at 10 Hz.
/// let (r, v, h) = (0.17, 0.1, 0.1);
/// let pts: Vec<(f64, f64)> = (0..200).map(|k| {
///     let a = v / r * k as f64 * h;
///     (r * a.sin(), r - r * a.cos())
/// }).collect();
/// let c = curvature(&pts, h, &Smoother::cubic(3));
/// // A cubic over ±3 samples (±0.18 rad of arc) is biased by 0.3 %.
/// assert!((c[100] * r - 1.0).abs() < 5e-3);
/// ```
pub fn curvature(points: &[(f64, f64)], h: f64, smoother: &Smoother) -> Vec<f64> {
    let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1).collect();
    let (x1, x2) = smoother.derivatives(&xs, h);
    let (y1, y2) = smoother.derivatives(&ys, h);
    (0..points.len())
        .map(|i| {
            let speed2 = x1[i] * x1[i] + y1[i] * y1[i];
            if speed2 < 1e-18 {
                return 0.0;
            }
            ((x1[i] * y2[i] - y1[i] * x2[i]) / speed2.powf(1.5))
                .clamp(-MAX_CURVATURE, MAX_CURVATURE)
        })
        .collect()
}

/// D(t) (paper eq. 26) at every grid index from `window` on: `window` = T/h samples, lags
/// 0..=window. Returns `(index, D)` pairs. Lags that would reach before the learner's first
/// sample are skipped.
///
/// ```
/// use motifs_robot::curvature::distance;
/// // A periodic signal against itself delayed by 7 samples: D = 0 once the lag is available.
/// let c: Vec<f64> = (0..400).map(|k| ((k % 50) as f64 / 10.0).sin()).collect();
/// let late: Vec<f64> = (0..400).map(|k| (((k + 43) % 50) as f64 / 10.0).sin()).collect();
/// let d = distance(&c, &late, 50);
/// assert!(d.last().unwrap().1 < 1e-12);
/// ```
pub fn distance(teacher: &[f64], learner: &[f64], window: usize) -> Vec<(usize, f64)> {
    let m = teacher.len().min(learner.len());
    let n = window.max(1);
    let mut out = Vec::new();
    if m < n {
        return out;
    }
    let term = |s: usize, k: usize| -> f64 {
        if s < k {
            return f64::NAN;
        }
        let d = teacher[s] - learner[s - k];
        d * d
    };
    let mut acc = vec![f64::NAN; n + 1];
    for e in (n - 1)..m {
        let start = e + 1 - n;
        let epoch = start.is_multiple_of(n);
        for (k, a) in acc.iter_mut().enumerate() {
            if start < k {
                continue; // the learner's path does not reach back this far yet
            }
            if epoch || a.is_nan() {
                // Exact sum: when a lag first becomes available, and every N steps.
                *a = (start..=e).map(|s| term(s, k)).sum();
            } else {
                *a += term(e, k) - term(e - n, k);
            }
        }
        let best = acc
            .iter()
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, |b, &v| b.min(v));
        if best.is_finite() {
            out.push((e, (best.max(0.0) / n as f64).sqrt()));
        }
    }
    out
}

/// D(t) of two paths sampled every `h` seconds with the same `smoother`, over windows of
/// `period` seconds: `(t, D)` pairs. The last `half_window` samples of each curvature are
/// dropped: there the fit window is shifted inwards and its estimate is biased, so D(t) is
/// reported up to the end of the data minus the smoother's half-width.
///
/// ```
/// use motifs_robot::curvature::{distance_of_paths, Smoother};
/// let circle = |phase: f64| -> Vec<(f64, f64)> {
///     (0..600).map(|k| { let a = 0.5 * (k as f64 * 0.1 + phase); (a.cos(), a.sin()) }).collect()
/// };
/// let d = distance_of_paths(&circle(0.0), &circle(3.0), 0.1, 20.0, &Smoother::cubic(3));
/// assert!(d.last().unwrap().1 < 1e-9);
/// ```
pub fn distance_of_paths(
    a: &[(f64, f64)],
    b: &[(f64, f64)],
    h: f64,
    period: f64,
    smoother: &Smoother,
) -> Vec<(f64, f64)> {
    let mut ca = curvature(a, h, smoother);
    let mut cb = curvature(b, h, smoother);
    let keep = |c: &mut Vec<f64>| c.truncate(c.len().saturating_sub(smoother.half_window));
    keep(&mut ca);
    keep(&mut cb);
    let window = (period / h).round() as usize;
    distance(&ca, &cb, window)
        .into_iter()
        .map(|(i, d)| (i as f64 * h, d))
        .collect()
}
