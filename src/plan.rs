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
        seen(cfg, allow_large)?
    } else {
        cfg.prepare()?
    };
    let teacher = Teacher::from_config(cfg, &prepared.teacher).map_err(|e| match e {
        MimicError::Network(wlc::WlcError::Interrupted { .. }) => MimicError::InterruptedBefore {
            step: "planning the run (measuring the teacher's rhythm)",
        },
        other => other,
    })?;
    let period_s = teacher.period_s();
    log::info!(
        "planned {}: {} motifs, order {:?}, period {period_s:.6} s ({} integration)",
        cfg.path.display(),
        cfg.n(),
        teacher.network.pathway().order(),
        cfg.integration.resolve(cfg.epsilon, cfg.n()).name()
    );
    let infeasible = |key: &'static str, message: String| cfg.infeasible(key, message);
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
    // A period too long for any number of periods is the rhythm's fault, not run.periods'.
    let per_period = period_s * rate;
    if !allow_large && 2.0 * per_period > MAX_SAMPLES {
        let key = match cfg.rhythm_key() {
            "teacher.alpha" if cfg.time_scale_s.is_some() => "network.time_scale_s",
            key => key,
        };
        return Err(infeasible(
            key,
            format!(
                "the teacher's period is {period_s:.4e} s: the two periods the learner needs at least are {:.2e} samples at {rate} Hz, past the limit of {MAX_SAMPLES:e}: shorter durations (or a smaller network.time_scale_s), a lower learner.sample_rate_hz, or --allow-large",
                2.0 * per_period
            ),
        ));
    }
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
fn seen(cfg: &Config, allow_large: bool) -> Result<Prepared> {
    let backend = cfg.backend.as_ref().map(|b| &b.backend);
    let file = backend.and_then(|b| b.seen_behaviour());
    let (Some(_), Some(file)) = (backend, file) else {
        return Err(cfg.infeasible(
            "learner.observe",
            "the backend shows no behaviour to watch".into(),
        ));
    };
    let tmp = std::env::temp_dir();
    clear_stale_renders(&tmp);
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let base = format!("{SEEN_PREFIX}{}-{stamp}", std::process::id());
    let dir = tmp.join(&base);
    // Held until the render is read and removed: no other mimic clears it meanwhile.
    let _hold = crate::lock::OutputLock::take(&tmp.join(format!("{base}.hold")), "--out")?;
    let mut alone = cfg.clone();
    alone.learner = None;
    // Sized like any run before a sample is rendered (unless --allow-large), and stopped by
    // Ctrl-C like one.
    let rendered = crate::session::run_observed(
        &alone,
        &dir,
        &crate::session::RunOptions {
            teacher_only: true,
            allow_large,
            interrupt: crate::interrupt::installed().0,
            ..Default::default()
        },
        &mut [],
    );
    if let Ok(r) = &rendered
        && r.summary.stopped == "interrupted"
    {
        let _ = std::fs::remove_dir_all(&dir);
        return Err(MimicError::InterruptedBefore {
            step: "rendering the teacher's behaviour for the learner to watch (learner.observe = \"behaviour\")",
        });
    }
    let heard = rendered.and_then(|_| {
        read_stopping(cfg, &dir.join(file))?
            .unwrap_or_else(|| Err("the backend cannot read what it shows".into()))
            .map_err(|message| {
                cfg.infeasible(
                    "learner.observe",
                    format!("watching the teacher's behaviour: {message}"),
                )
            })
    });
    let _ = std::fs::remove_dir_all(&dir);
    let mut heard = heard?;
    heard.file = std::path::PathBuf::from(format!("{file} (the simulated teacher, as seen)"));
    Prepared::of_heard(heard).map_err(|message| cfg.infeasible("learner.observe", message))
}

/// The backend's reading of what it showed, on a thread of its own so that Ctrl-C ends the
/// wait at once (a long take's recognition does not look at the flag).
fn read_stopping(
    cfg: &Config,
    file: &std::path::Path,
) -> Result<Option<std::result::Result<engine::plugin::Recognised, String>>> {
    let owned = cfg.clone();
    let file = file.to_path_buf();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let heard = owned
            .backend
            .as_ref()
            .and_then(|b| b.backend.read_recording(&file));
        let _ = tx.send(heard);
    });
    let stop = crate::interrupt::installed();
    loop {
        match rx.recv_timeout(std::time::Duration::from_millis(50)) {
            Ok(heard) => return Ok(heard),
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) if stop.raised() => {
                return Err(MimicError::InterruptedBefore {
                    step: "reading the teacher's behaviour for the learner to watch (learner.observe = \"behaviour\")",
                });
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                return Ok(Some(
                    Err("the backend stopped reading what it shows".into()),
                ));
            }
        }
    }
}

/// The name of a pre-render's folder in the temp directory: `mimic-seen-{pid}-{nanos}`.
const SEEN_PREFIX: &str = "mimic-seen-";

/// Remove what killed pre-renders left in `tmp` (their folder, staging folder and locks):
/// those whose hold lock no process has.
fn clear_stale_renders(tmp: &std::path::Path) {
    let Ok(entries) = std::fs::read_dir(tmp) else {
        return;
    };
    let mut bases = std::collections::BTreeSet::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.trim_start_matches('.').strip_prefix(SEEN_PREFIX) else {
            continue;
        };
        let id: String = rest
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '-')
            .collect();
        let id = id.trim_end_matches('-');
        if id.split('-').count() == 2 {
            bases.insert(format!("{SEEN_PREFIX}{id}"));
        }
    }
    for base in bases {
        let Ok(hold) = crate::lock::OutputLock::take(&tmp.join(format!("{base}.hold")), "--out")
        else {
            continue;
        };
        let _ = std::fs::remove_dir_all(tmp.join(&base));
        crate::staging::remove_staging_folders(tmp, &base);
        let _ = std::fs::remove_file(tmp.join(format!(".{base}.lock")));
        drop(hold);
    }
}
