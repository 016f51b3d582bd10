//! `mimic run` and `mimic render` as commands: the config loaded, flags applied, the run, what
//! is printed and the exit status.

use crate::config::Config;
use crate::error::Result;
use crate::registry::Registry;
use crate::session::{RunOptions, output_folder, run_observed};
use crate::summary::order_text;
use std::path::Path;

/// Flags of `mimic run` and `mimic render` that override the config.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunFlags<'a> {
    /// `--out`.
    pub out: Option<&'a Path>,
    /// `--periods`.
    pub periods: Option<usize>,
    /// `--seed` (the learner's).
    pub seed: Option<u64>,
    /// `--quiet`.
    pub quiet: bool,
    /// `--json`.
    pub json: bool,
    /// `mimic render`: the teacher alone.
    pub teacher_only: bool,
    /// `--allow-large`.
    pub allow_large: bool,
}

/// `mimic run` / `mimic render` with all flags.
///
/// # Errors
/// As [`Config::load`] and [`crate::session::run`].
pub fn run_command_with(path: &Path, flags: &RunFlags, registry: &Registry) -> Result<()> {
    let (out, periods, quiet, json) = (flags.out, flags.periods, flags.quiet, flags.json);
    let mut cfg = Config::load_with(path, registry)?;
    if let Some(seed) = flags.seed {
        match cfg.learner.as_mut() {
            Some(l) => l.seed = seed,
            None => {
                return Err(crate::error::MimicError::Flag {
                    flag: "--seed",
                    message: "the config has no [learner] to seed".into(),
                });
            }
        }
    }
    if let Some(p) = periods {
        if !(1..=100_000).contains(&p) {
            return Err(crate::error::MimicError::Flag {
                flag: "--periods",
                message: format!("{p} is out of range: allowed 1..=100000 (as run.periods)"),
            });
        }
        cfg.run.periods = p;
    }
    let folder = output_folder(&cfg, out);
    crate::staging::check_target(&folder, &cfg.inputs())?;
    // Ctrl-C and SIGTERM stop the command at its next step; what ran is written.
    let interrupt = crate::interrupt::install();
    let options = RunOptions {
        progress: !quiet && !json,
        teacher_only: flags.teacher_only,
        interrupt: Some(interrupt),
        allow_large: flags.allow_large,
        discard_interrupted: false,
    };
    let result = run_observed(&cfg, &folder, &options, &mut [])?;
    if json {
        crate::console::outln!(
            "{}",
            serde_json::to_string_pretty(&result.summary).unwrap_or_default()
        )?;
    } else if !quiet {
        let t = &result.summary.teacher;
        let seconds = |v: &[f64]| {
            v.iter()
                .map(|d| format!("{d:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let or_dash = |v: Option<f64>, digits: usize| {
            v.map_or_else(|| "—".to_string(), |v| format!("{v:.digits$}"))
        };
        crate::console::outln!(
            "teacher  order {}  period {:.4} s",
            order_text(&t.order),
            t.period_s
        )?;
        crate::console::outln!("         durations_s {}", seconds(&t.durations_s))?;
        if let (Some(l), Some(r), Some(tm)) = (
            &result.summary.learner,
            &result.summary.rewiring,
            &result.summary.timing,
        ) {
            crate::console::outln!(
                "learner  order {}  iterations {} (bound {})  phase {}",
                order_text(&l.order),
                r.iterations
                    .map_or_else(|| "—".to_string(), |k| k.to_string()),
                r.bound,
                l.phase
            )?;
            crate::console::outln!(
                "         max |γ−α| {:.3e}  κ {} per model unit  periods to 1e-3 {}",
                tm.max_gamma_error,
                or_dash(tm.kappa, 5),
                or_dash(tm.periods_to_1e_3, 2)
            )?;
        }
        crate::console::outln!(
            "wrote    {}/ ({})",
            result.out.display(),
            result.summary.files.join(", ")
        )?;
    }
    if result.summary.stopped == "interrupted" {
        return Err(crate::error::MimicError::Interrupted {
            at_s: result.summary.stopped_at_s,
            out: result.out.clone(),
        });
    }
    if let Some(r) = &result.summary.rewiring
        && !r.converged
    {
        return Err(crate::error::MimicError::NotLearned {
            periods: cfg.run.periods,
            out: result.out.clone(),
        });
    }
    Ok(())
}
