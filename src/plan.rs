//! Everything a run would reject because of the config's own values, found before it runs:
//! `mimic check` and `mimic run` both go through [`plan`], so they say the same thing.

use crate::config::{Config, Prepared};
use crate::error::{MimicError, Result};
use crate::teacher::Teacher;

/// Observation samples a run may take without `--allow-large` (about an hour of work).
pub const MAX_SAMPLES: f64 = 2e9;
/// Rows of CSV output a run may write without `--allow-large` (about 2 GB for three neurons).
pub const MAX_OUTPUT_ROWS: f64 = 3e7;

/// A config ready to run: its teacher heard (for a recording) and built (calibrated).
#[derive(Debug, Clone)]
pub struct Plan {
    /// Order and rhythm.
    pub prepared: Prepared,
    /// The teacher's network, time scale and measured rhythm.
    pub teacher: Teacher,
}

/// Prepare, build and size the run of `cfg`.
///
/// # Errors
/// A recording that cannot be heard, durations the network cannot make, a period shorter than
/// a sample interval, a run whose work or outputs would pass the documented limits (unless
/// `allow_large`).
pub fn plan(cfg: &Config, allow_large: bool) -> Result<Plan> {
    let prepared = if cfg.learner.as_ref().is_some_and(|l| l.behaviour) {
        seen(cfg)?
    } else {
        cfg.prepare()?
    };
    let teacher = Teacher::from_config(cfg, &prepared.teacher)?;
    let period_s = teacher.period_s();
    let infeasible = |key: &'static str, message: String| MimicError::Infeasible {
        file: cfg.path.clone(),
        key,
        message,
    };
    if !(period_s.is_finite() && period_s > 0.0) {
        return Err(infeasible(
            "network.time_scale_s",
            format!("the teacher's period is {period_s} s: allowed a finite period > 0"),
        ));
    }
    // The learner must see each period at least twice; the outputs at least once a period.
    let intervals = [
        cfg.learner.as_ref().map(|l| {
            (
                "learner.sample_rate_hz",
                l.sample_rate_hz,
                2.0,
                "two sample intervals",
            )
        }),
        Some((
            "run.sample_rate_hz",
            cfg.run.sample_rate_hz,
            1.0,
            "one sample interval",
        )),
    ];
    for (key, rate, samples, words) in intervals.into_iter().flatten() {
        if period_s < samples / rate {
            return Err(infeasible(
                key,
                format!(
                    "the teacher's period {period_s:.3e} s is shorter than {words} ({:.3e} s at {rate} Hz): raise the rate to at least {:.3e} Hz or lengthen the period (network.time_scale_s, teacher.durations_s)",
                    1.0 / rate,
                    samples / period_s
                ),
            ));
        }
    }
    let seconds = cfg.run.periods as f64 * period_s;
    let rate = cfg
        .learner
        .as_ref()
        .map_or(cfg.run.sample_rate_hz, |l| l.sample_rate_hz);
    let samples = seconds * rate;
    let rows = seconds * cfg.run.sample_rate_hz;
    if !allow_large && samples > MAX_SAMPLES {
        return Err(infeasible(
            "run.periods",
            format!(
                "{} periods of {} s at {rate} Hz are {samples:.2e} samples, past the limit of {MAX_SAMPLES:e}: fewer periods or a lower learner.sample_rate_hz, or --allow-large",
                cfg.run.periods,
                engine::output::number((period_s * 1e4).round() / 1e4)
            ),
        ));
    }
    if !allow_large && rows > MAX_OUTPUT_ROWS {
        return Err(infeasible(
            "run.sample_rate_hz",
            format!(
                "the run would write {rows:.2e} rows per CSV (about {:.1} GB), past the limit of {MAX_OUTPUT_ROWS:e}: set run.sample_rate_hz to at most {:.3e} Hz, or --allow-large",
                rows * 3.0 * (teacher.network.len() as f64 + 2.0) * 20.0 / 1e9,
                MAX_OUTPUT_ROWS / seconds
            ),
        ));
    }
    Ok(Plan { prepared, teacher })
}

/// `observe = "behaviour"`: the simulated teacher rendered alone for the run's periods, what an
/// observer sees of it (the backend's [`engine::plugin::Backend::seen_behaviour`] file)
/// recognised back into an order and durations, and a teacher calibrated to those.
fn seen(cfg: &Config) -> Result<Prepared> {
    let backend = cfg.backend.as_ref().map(|b| &b.backend);
    let file = backend.and_then(|b| b.seen_behaviour());
    let (Some(backend), Some(file)) = (backend, file) else {
        return Err(MimicError::Infeasible {
            file: cfg.path.clone(),
            key: "learner.observe",
            message: "the backend shows no behaviour to watch".into(),
        });
    };
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!("mimic-seen-{}-{stamp}", std::process::id()));
    let mut alone = cfg.clone();
    alone.learner = None;
    let rendered = crate::session::run_observed(
        &alone,
        &dir,
        &crate::session::RunOptions {
            teacher_only: true,
            allow_large: true,
            ..Default::default()
        },
        &mut [],
    );
    let heard = rendered.and_then(|_| {
        backend
            .read_recording(&dir.join(file))
            .unwrap_or_else(|| Err("the backend cannot read what it shows".into()))
            .map_err(|message| MimicError::Infeasible {
                file: cfg.path.clone(),
                key: "learner.observe",
                message: format!("watching the teacher's behaviour: {message}"),
            })
    });
    let _ = std::fs::remove_dir_all(&dir);
    let mut heard = heard?;
    heard.file = std::path::PathBuf::from(format!("{file} (the simulated teacher, as seen)"));
    Prepared::of_heard(heard).map_err(|message| MimicError::Infeasible {
        file: cfg.path.clone(),
        key: "learner.observe",
        message,
    })
}
