//! The inverse problem: couplings α (and the time scale) from target durations in seconds.
//!
//! # Method
//! Near the saddle of neuron j the successor grows like `e^{(1−α_j)t}` from a level set by ε,
//! so the on-time is close to affine in `z_j = 1/(1−α_j)`: `T_j ≈ c + L·z_j` with
//! `L ≈ ln(1/ε)`. Each iteration simulates the network once ([`measure_durations`]) and moves
//! every `z_j` by a secant step on its own measured `T_j` (the on-times depend only weakly on
//! the other couplings, so this Jacobi-secant iteration converges in a handful of simulations:
//! 5–8 for the paper's networks to 1e-5 relative, see the tests).
//!
//! When the seconds-per-model-unit scale `S` is not given it is chosen so that the couplings
//! sit symmetrically inside (0, 1): `min α + max α = 1`. That maximises the distance of every
//! α_j to both ends of the WLC range, where the durations are either insensitive (α → 0) or
//! explode (α → 1, `dT/dα ~ (1−α)^-2`), so a learner's small γ error changes the rhythm least.

use crate::durations::{MeasureOptions, measure_durations};
use crate::error::{Result, WlcError};
use crate::network::{Couplings, Network};
use crate::pathway::Pathway;

/// Settings for [`calibrate`].
///
/// | field | default | meaning |
/// |---|---|---|
/// | `rel_tol` | 1e-5 | largest relative duration error accepted |
/// | `max_simulations` | 200 | budget of network simulations |
/// | `measure` | [`MeasureOptions::default`] | how each simulation is measured |
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrateOptions {
    /// Stop when every duration is within this relative error.
    pub rel_tol: f64,
    /// Give up after this many simulations.
    pub max_simulations: usize,
    /// Measurement settings of each simulation.
    pub measure: MeasureOptions,
}

impl Default for CalibrateOptions {
    fn default() -> Self {
        Self {
            rel_tol: 1e-5,
            max_simulations: 200,
            measure: MeasureOptions::default(),
        }
    }
}

/// The result of [`calibrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// α per neuron (0-based index).
    pub alpha: Vec<f64>,
    /// Seconds per model time unit.
    pub time_scale_s: f64,
    /// The durations the calibrated network actually produces, seconds, per neuron.
    pub durations_s: Vec<f64>,
    /// Their sum: the period in seconds.
    pub period_s: f64,
    /// Largest relative duration error.
    pub residual: f64,
    /// Network simulations spent.
    pub simulations: usize,
}

/// Find α (and, when `time_scale_s` is `None`, the time scale) such that the network on
/// `pathway` with this ε has on-times `durations_s[j]` seconds for neuron `j` (0-based).
///
/// ```
/// use wlc::{calibrate, CalibrateOptions, Pathway};
/// let order = Pathway::from_order(&[1, 3, 2]).unwrap();
/// let c = calibrate(&order, &[3.0, 5.0, 4.0], 1e-4, Some(0.25), &CalibrateOptions::default()).unwrap();
/// assert!(c.residual < 1e-5);
/// assert!(c.alpha[1] > c.alpha[2] && c.alpha[2] > c.alpha[0]);
/// ```
///
/// # Errors
/// Bad lengths or values, [`WlcError::UnreachableDuration`] when a target is shorter than the
/// network can make at this ε and time scale, [`WlcError::CalibrationFailed`] when the budget
/// runs out.
pub fn calibrate(
    pathway: &Pathway,
    durations_s: &[f64],
    epsilon: f64,
    time_scale_s: Option<f64>,
    opts: &CalibrateOptions,
) -> Result<Calibration> {
    let n = pathway.len();
    if durations_s.len() != n {
        return Err(WlcError::LengthMismatch {
            what: "durations",
            got: durations_s.len(),
            n,
        });
    }
    if let Some((index, &value)) = durations_s
        .iter()
        .enumerate()
        .find(|(_, d)| !(**d > 0.0 && d.is_finite()))
    {
        return Err(WlcError::CouplingOutOfRange {
            what: "durations",
            index,
            value,
            allowed: "a finite duration > 0 seconds",
        });
    }
    let mut budget = Budget {
        used: 0,
        max: opts.max_simulations,
    };
    match time_scale_s {
        Some(s) => {
            if !(s > 0.0 && s.is_finite()) {
                return Err(WlcError::ParameterOutOfRange {
                    what: "time_scale_s",
                    value: s,
                    allowed: "a finite value > 0 seconds per model time unit",
                });
            }
            let start = vec![0.5; n];
            solve_alpha(pathway, durations_s, epsilon, s, start, opts, &mut budget)
        }
        None => solve_scale(pathway, durations_s, epsilon, opts, &mut budget),
    }
}

struct Budget {
    used: usize,
    max: usize,
}

impl Budget {
    fn simulate(
        &mut self,
        pathway: &Pathway,
        alpha: &[f64],
        epsilon: f64,
        opts: &CalibrateOptions,
    ) -> Result<Vec<f64>> {
        self.used += 1;
        let net = Network::new(
            pathway.clone(),
            Couplings::teacher(alpha.to_vec())?,
            epsilon,
        )?;
        Ok(measure_durations(&net, &opts.measure)?.on_time)
    }
}

fn alpha_of(z: f64) -> f64 {
    1.0 - 1.0 / z
}

/// Jacobi-secant iteration in z = 1/(1−α) at a fixed time scale.
fn solve_alpha(
    pathway: &Pathway,
    durations_s: &[f64],
    epsilon: f64,
    scale: f64,
    start_alpha: Vec<f64>,
    opts: &CalibrateOptions,
    budget: &mut Budget,
) -> Result<Calibration> {
    let n = pathway.len();
    let target: Vec<f64> = durations_s.iter().map(|d| d / scale).collect();
    // z ≥ Z_MIN keeps α ≥ 1e-6; z ≤ Z_MAX keeps α ≤ 1 − 1e-9.
    const Z_MIN: f64 = 1.0 + 1e-6;
    const Z_MAX: f64 = 1e9;
    let mut z: Vec<f64> = start_alpha.iter().map(|a| 1.0 / (1.0 - a)).collect();
    let mut prev: Option<(Vec<f64>, Vec<f64>)> = None;
    let mut slope = vec![f64::NAN; n];
    loop {
        let alpha: Vec<f64> = z.iter().map(|&z| alpha_of(z)).collect();
        let t = budget.simulate(pathway, &alpha, epsilon, opts)?;
        let residual = t
            .iter()
            .zip(&target)
            .map(|(a, b)| ((a - b) / b).abs())
            .fold(0.0, f64::max);
        if residual <= opts.rel_tol {
            let durations_s: Vec<f64> = t.iter().map(|v| v * scale).collect();
            return Ok(Calibration {
                alpha,
                time_scale_s: scale,
                period_s: durations_s.iter().sum(),
                durations_s,
                residual,
                simulations: budget.used,
            });
        }
        if budget.used >= budget.max {
            return Err(WlcError::CalibrationFailed {
                simulations: budget.used,
                residual,
            });
        }
        let mut next = z.clone();
        for j in 0..n {
            if let Some((pz, pt)) = &prev {
                let dz = z[j] - pz[j];
                let s = (t[j] - pt[j]) / dz;
                if dz.abs() > 1e-14 * z[j] && s.is_finite() && s > 0.0 {
                    slope[j] = s;
                }
            }
            if !(slope[j] > 0.0) {
                slope[j] = t[j] / z[j]; // proportional model for the first step
            }
            let mut zj = z[j] + (target[j] - t[j]) / slope[j];
            if zj <= Z_MIN {
                if z[j] <= Z_MIN * (1.0 + 1e-9) && t[j] > target[j] {
                    return Err(WlcError::UnreachableDuration {
                        neuron: j + 1,
                        target_s: durations_s[j],
                        why: format!(
                            "even with alpha → 0 the on-time is {:.4} s at epsilon = {epsilon:e} and {scale} s per time unit; \
                             lengthen it, use a smaller time scale, or leave the time scale free",
                            t[j] * scale
                        ),
                    });
                }
                zj = Z_MIN.max(0.5 * (z[j] + Z_MIN));
            }
            next[j] = zj.min(Z_MAX).min(4.0 * z[j]);
        }
        prev = Some((z, t));
        z = next;
    }
}

/// Outer search for the time scale with `min α + max α = 1`, bisection on ln S.
fn solve_scale(
    pathway: &Pathway,
    durations_s: &[f64],
    epsilon: f64,
    opts: &CalibrateOptions,
    budget: &mut Budget,
) -> Result<Calibration> {
    let n = pathway.len();
    // First guess: the scale that makes the mean duration that of a uniform α = 0.5 network.
    let t_half = budget.simulate(pathway, &vec![0.5; n], epsilon, opts)?;
    let mean_s = durations_s.iter().sum::<f64>() / n as f64;
    let mean_model = t_half.iter().sum::<f64>() / n as f64;
    let mut scale = mean_s / mean_model;
    let imbalance = |c: &Calibration| {
        let lo = c.alpha.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = c.alpha.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        lo + hi - 1.0
    };
    let mut coarse = opts.clone();
    coarse.rel_tol = opts.rel_tol.max(1e-3);
    let mut alpha = vec![0.5; n];
    // Bracket: a larger scale shortens the model targets and lowers every α.
    let mut lo: Option<(f64, f64)> = None; // (ln S, imbalance > 0)
    let mut hi: Option<(f64, f64)> = None; // (ln S, imbalance < 0)
    for _ in 0..60 {
        let c = match solve_alpha(
            pathway,
            durations_s,
            epsilon,
            scale,
            alpha.clone(),
            &coarse,
            budget,
        ) {
            Ok(c) => c,
            Err(WlcError::UnreachableDuration { .. }) => {
                // Too coarse a scale: some target is below the shortest on-time.
                hi = Some((scale.ln(), -1.0));
                scale = next_scale(lo, hi, scale);
                continue;
            }
            Err(e) => return Err(e),
        };
        let f = imbalance(&c);
        if f.abs() < 1e-3 {
            return solve_alpha(pathway, durations_s, epsilon, scale, c.alpha, opts, budget);
        }
        alpha = c.alpha;
        if f > 0.0 {
            lo = Some((scale.ln(), f));
        } else {
            hi = Some((scale.ln(), f));
        }
        scale = next_scale(lo, hi, scale);
    }
    Err(WlcError::CalibrationFailed {
        simulations: budget.used,
        residual: f64::NAN,
    })
}

fn next_scale(lo: Option<(f64, f64)>, hi: Option<(f64, f64)>, scale: f64) -> f64 {
    match (lo, hi) {
        (Some((a, fa)), Some((b, fb))) => {
            // Regula falsi on ln S, guarded towards the midpoint.
            let mut c = a - fa * (b - a) / (fb - fa);
            if !(c.is_finite())
                || (c - a).abs() < 0.1 * (b - a).abs()
                || (b - c).abs() < 0.1 * (b - a).abs()
            {
                c = 0.5 * (a + b);
            }
            c.exp()
        }
        (Some(_), None) => scale * 1.5,
        (None, Some(_)) => scale / 1.5,
        (None, None) => scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROBOT: [f64; 6] = [7.0, 7.1, 4.1, 4.1, 9.4, 11.0]; // paper sec. V

    #[test]
    fn reproduces_the_paper_robot_durations() {
        let order = Pathway::from_order(&[1, 3, 6, 4, 2, 5]).unwrap();
        let c = calibrate(&order, &ROBOT, 1e-4, None, &CalibrateOptions::default()).unwrap();
        assert!(c.residual < 1e-5, "{c:?}");
        assert!((c.period_s - 42.7).abs() < 42.7 * 1e-5);
        let lo = c.alpha.iter().cloned().fold(1.0, f64::min);
        let hi = c.alpha.iter().cloned().fold(0.0, f64::max);
        assert!((lo + hi - 1.0).abs() < 2e-3, "{lo} {hi}");
        assert!(c.simulations < 80, "{} simulations", c.simulations);
        // Independent check: simulate the calibrated network afresh.
        let net = Network::new(order, Couplings::teacher(c.alpha.clone()).unwrap(), 1e-4).unwrap();
        let d = measure_durations(&net, &MeasureOptions::default()).unwrap();
        for (t, target) in d.seconds(c.time_scale_s).iter().zip(ROBOT) {
            assert!(((t - target) / target).abs() < 1e-3);
        }
    }

    #[test]
    fn fixed_scale_is_respected_and_unreachable_targets_error() {
        let order = Pathway::from_order(&[1, 3, 6, 4, 2, 5]).unwrap();
        let c = calibrate(
            &order,
            &ROBOT,
            1e-4,
            Some(0.3),
            &CalibrateOptions::default(),
        )
        .unwrap();
        assert_eq!(c.time_scale_s, 0.3);
        assert!(c.residual < 1e-5);
        let err = calibrate(
            &order,
            &ROBOT,
            1e-4,
            Some(5.0),
            &CalibrateOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(err, WlcError::UnreachableDuration { .. }), "{err}");
    }

    #[test]
    fn rejects_bad_targets() {
        let order = Pathway::ascending(3).unwrap();
        let opts = CalibrateOptions::default();
        assert!(matches!(
            calibrate(&order, &[1.0, 2.0], 1e-4, None, &opts),
            Err(WlcError::LengthMismatch { .. })
        ));
        assert!(calibrate(&order, &[1.0, -2.0, 1.0], 1e-4, None, &opts).is_err());
        assert!(calibrate(&order, &[1.0, 2.0, 1.0], 1e-4, Some(0.0), &opts).is_err());
    }
}
