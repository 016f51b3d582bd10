//! `mimic durations` and `mimic calibrate`: a network's rhythm from α, and α from a rhythm,
//! as JSON with the flags checked as their config keys are.

use crate::error::{MimicError, Result};
use wlc::{Couplings, Network, Pathway, calibrate, measure_durations};

pub(crate) fn parse_list<T: std::str::FromStr>(flag: &'static str, text: &str) -> Result<Vec<T>> {
    text.split(',')
        .map(str::trim)
        .enumerate()
        .map(|(k, s)| {
            s.parse::<T>().map_err(|_| MimicError::Flag {
                flag,
                message: format!(
                    "entry {} ({s:?}) is not a number; give a comma-separated list like 1,2,3",
                    k + 1
                ),
            })
        })
        .collect()
}

fn flag_err(flag: &'static str) -> impl Fn(wlc::WlcError) -> MimicError {
    move |e| MimicError::Flag {
        flag,
        message: e.to_string(),
    }
}

pub(crate) fn check_epsilon(epsilon: f64) -> Result<()> {
    if wlc::network::epsilon_ok(epsilon) {
        Ok(())
    } else {
        Err(MimicError::Flag {
            flag: "--epsilon",
            message: format!(
                "{} is out of range: allowed 1e-12 ≤ epsilon < 0.5",
                engine::output::number(epsilon)
            ),
        })
    }
}

/// At most [`crate::config::MAX_MOTIFS`] motifs.
fn check_size(order: &[i64]) -> Result<()> {
    if order.len() > crate::config::MAX_MOTIFS {
        return Err(MimicError::Flag {
            flag: "--order",
            message: format!(
                "{} motifs is past the limit of {}",
                order.len(),
                crate::config::MAX_MOTIFS
            ),
        });
    }
    Ok(())
}

fn check_scale(scale: f64) -> Result<()> {
    if scale > 0.0 && scale.is_finite() {
        Ok(())
    } else {
        Err(MimicError::Flag {
            flag: "--time-scale",
            message: format!(
                "{} is out of range: allowed a finite number of seconds per model time unit > 0",
                engine::output::number(scale)
            ),
        })
    }
}

fn one_based(v: &[usize]) -> Vec<usize> {
    v.iter().map(|j| j + 1).collect()
}

/// `mimic durations`.
///
/// # Errors
/// Bad flags, or a network that does not switch.
pub fn durations_json(
    order: &str,
    alpha: &str,
    epsilon: f64,
    time_scale: f64,
) -> Result<serde_json::Value> {
    let order: Vec<i64> = parse_list("--order", order)?;
    let alpha: Vec<f64> = parse_list("--alpha", alpha)?;
    durations_value(&order, &alpha, epsilon, time_scale)
}

/// [`durations_json`] of parsed values (the Python package's `mimic.durations`).
///
/// ```
/// let v = mimic::cli::durations_value(&[1, 3, 2], &[0.2, 0.6, 0.8], 1e-4, 1.0).unwrap();
/// assert_eq!(v["observed_order"], serde_json::json!([1, 3, 2]));
/// ```
///
/// # Errors
/// As [`durations_json`].
pub fn durations_value(
    order: &[i64],
    alpha: &[f64],
    epsilon: f64,
    time_scale: f64,
) -> Result<serde_json::Value> {
    check_epsilon(epsilon)?;
    check_scale(time_scale)?;
    check_size(order)?;
    let pathway = Pathway::from_order(order).map_err(flag_err("--order"))?;
    if alpha.len() != pathway.len() {
        return Err(MimicError::Flag {
            flag: "--alpha",
            message: format!(
                "has {} entries but --order has {} motifs",
                alpha.len(),
                pathway.len()
            ),
        });
    }
    let couplings = Couplings::teacher(alpha.to_vec()).map_err(flag_err("--alpha"))?;
    let net = Network::new(pathway, couplings, epsilon)?;
    let d = measure_durations(&net, &crate::interrupt::measuring()).map_err(|e| match e {
        wlc::WlcError::NoSwitching { .. } => flag_err("--alpha/--epsilon")(e),
        other => other.into(),
    })?;
    let seconds = d.seconds(time_scale);
    if let Some(bad) = seconds
        .iter()
        .chain([&(d.period * time_scale)])
        .find(|v| !v.is_finite())
    {
        return Err(MimicError::Flag {
            flag: "--time-scale",
            message: format!(
                "{} makes the on-times overflow ({bad} s): allowed a time scale whose period stays finite",
                engine::output::number(time_scale)
            ),
        });
    }
    Ok(serde_json::json!({
        "order": order,
        "alpha": alpha,
        "epsilon": epsilon,
        "time_scale_s": time_scale,
        "durations": d.seconds(time_scale),
        "period": d.period * time_scale,
        "observed_order": one_based(&d.order),
        "cycle_change": d.cycle_change,
    }))
}

/// `mimic calibrate`.
///
/// # Errors
/// Bad flags, or an unreachable target.
pub fn calibrate_json(
    order: &str,
    durations: &str,
    epsilon: f64,
    time_scale: Option<f64>,
) -> Result<serde_json::Value> {
    let order: Vec<i64> = parse_list("--order", order)?;
    let durations: Vec<f64> = parse_list("--durations", durations)?;
    calibrate_value(&order, &durations, epsilon, time_scale)
}

/// [`calibrate_json`] of parsed values (the Python package's `mimic.calibrate`).
///
/// # Errors
/// As [`calibrate_json`].
pub fn calibrate_value(
    order: &[i64],
    durations: &[f64],
    epsilon: f64,
    time_scale: Option<f64>,
) -> Result<serde_json::Value> {
    check_epsilon(epsilon)?;
    if let Some(s) = time_scale {
        check_scale(s)?;
    }
    check_size(order)?;
    let pathway = Pathway::from_order(order).map_err(flag_err("--order"))?;
    if durations.len() != pathway.len() {
        return Err(MimicError::Flag {
            flag: "--durations",
            message: format!(
                "has {} entries but --order has {} motifs",
                durations.len(),
                pathway.len()
            ),
        });
    }
    if let Some((k, d)) = durations
        .iter()
        .enumerate()
        .find(|(_, d)| !(**d > 0.0 && d.is_finite()))
    {
        return Err(MimicError::Flag {
            flag: "--durations",
            message: format!(
                "entry {} = {d} is out of range: allowed a finite duration > 0 seconds",
                k + 1
            ),
        });
    }
    let c = calibrate(
        &pathway,
        durations,
        epsilon,
        time_scale,
        &crate::interrupt::calibrating(),
    )
    .map_err(|e| match e {
        wlc::WlcError::UnreachableDuration { .. } | wlc::WlcError::CalibrationFailed { .. } => {
            flag_err("--durations")(e)
        }
        // Too many motifs for this ε: the network settles instead of switching (a bad flag,
        // as in `durations`).
        wlc::WlcError::NoSwitching { .. } => flag_err("--epsilon")(e),
        other => other.into(),
    })?;
    Ok(serde_json::json!({
        "order": order,
        "epsilon": epsilon,
        "alpha": c.alpha,
        "time_scale_s": c.time_scale_s,
        "durations": c.durations_s,
        "period": c.period_s,
        "residual": c.residual,
        "simulations": c.simulations,
    }))
}

/// The couplings at which [`on_time_curve`] measures: every 0.05 up to 0.8, then every 0.02 to
/// 0.96, where T ∝ 1/(1 − α) bends fastest.
pub fn on_time_grid() -> Vec<f64> {
    let coarse = (1..=16).map(|k| 0.05 * k as f64);
    let fine = (1..=8).map(|k| 0.8 + 0.02 * k as f64);
    coarse.chain(fine).collect()
}

/// On-time against the coupling for a network of `n` neurons with every α_j = α, at the 24
/// couplings of [`on_time_grid`] (measured in parallel): `(α, T)` pairs, T in seconds at
/// `time_scale`. Values at which the network does not switch are left out.
pub fn on_time_curve(n: usize, epsilon: f64, time_scale: f64) -> Vec<(f64, f64)> {
    use rayon::prelude::*;
    // Taken here: the caller's stop flag is this thread's, not the workers'.
    let measure = crate::interrupt::measuring();
    on_time_grid()
        .into_par_iter()
        .filter_map(|a| {
            let pathway = Pathway::ascending(n).ok()?;
            let net = Network::new(pathway, Couplings::teacher(vec![a; n]).ok()?, epsilon).ok()?;
            let d = measure_durations(&net, &measure).ok()?;
            let mean = d.on_time.iter().sum::<f64>() / n as f64;
            Some((a, mean * time_scale))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_on_time_grows_with_alpha() {
        let curve = super::on_time_curve(3, 1e-4, 1.0);
        assert_eq!(curve.len(), super::on_time_grid().len());
        // The successor escapes the saddle at rate 1 − α.
        assert!(curve.windows(2).all(|w| w[1].1 > w[0].1));
    }
}
