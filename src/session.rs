//! One run of a config: the teacher, its recording, the summary and the pictures.

use crate::config::Config;
use crate::error::Result;
use crate::figures;
use crate::output::{OutputDir, csv};
use crate::teacher::{Recording, Teacher, record};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The teacher section of `summary.json` (keys are public surface: keep them).
#[derive(Debug, Clone, Serialize)]
pub struct TeacherSummary {
    /// Motif order as configured, 1-based.
    pub order: Vec<usize>,
    /// The order observed on the limit cycle, 1-based, starting at motif 1.
    pub observed_order: Vec<usize>,
    /// α per motif (given or calibrated).
    pub alpha: Vec<f64>,
    /// On-time per motif in seconds, measured from the simulation.
    pub durations_s: Vec<f64>,
    /// Period in seconds, measured.
    pub period_s: f64,
    /// Target durations when the config gave `durations_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_durations_s: Option<Vec<f64>>,
    /// Simulations the calibration needed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibration_simulations: Option<usize>,
}

/// The network section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct NetworkSummary {
    /// Number of neurons (motifs).
    pub n: usize,
    /// ε.
    pub epsilon: f64,
    /// Seconds per model time unit.
    pub time_scale_s: f64,
    /// Integrator and tolerances used.
    pub integrator: String,
    /// Smallest and largest activity recorded: 0 < x ≤ 1 + ε.
    pub x_range: [f64; 2],
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// mimic version that wrote it.
    pub mimic_version: String,
    /// The config file and its text.
    pub config: ConfigEcho,
    /// Network settings.
    pub network: NetworkSummary,
    /// The teacher.
    pub teacher: TeacherSummary,
    /// Periods simulated.
    pub periods: usize,
    /// Files written beside the summary.
    pub files: Vec<String>,
}

/// The config echo of a summary.
#[derive(Debug, Clone, Serialize)]
pub struct ConfigEcho {
    /// Path as given.
    pub path: String,
    /// Its text.
    pub text: String,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The summary written.
    pub summary: Summary,
    /// The output folder.
    pub out: PathBuf,
}

/// Where a config's outputs go: the flag, else `run.out`, else `out/<name>/`.
pub fn output_folder(cfg: &Config, flag: Option<&Path>) -> PathBuf {
    flag.map(Path::to_path_buf)
        .or_else(|| cfg.run.out.clone())
        .unwrap_or_else(|| PathBuf::from("out").join(&cfg.name))
}

/// Run a validated config and write all outputs into `out`.
///
/// # Errors
/// A network that cannot be built or run, or an output that cannot be written.
pub fn run(cfg: &Config, out: &Path) -> Result<RunResult> {
    let teacher = Teacher::from_config(cfg)?;
    let n = teacher.network.len();
    let seconds = cfg.run.periods as f64 * teacher.period_s();
    let rec = record(
        teacher.network.clone(),
        &teacher.initial_state(),
        seconds,
        teacher.time_scale_s,
        cfg.run.sample_rate_hz,
    )?;
    let mut dir = OutputDir::create(out)?;
    dir.write("activity.csv", activity_csv(&rec, n).as_bytes())?;
    let title = format!("teacher activity: order {:?}", cfg.teacher.order);
    dir.write(
        "activity.svg",
        figures::activity_svg(&rec, n, &title).as_bytes(),
    )?;
    let summary = Summary {
        mimic_version: env!("CARGO_PKG_VERSION").to_string(),
        config: ConfigEcho {
            path: cfg.path.display().to_string(),
            text: cfg.source.clone(),
        },
        network: NetworkSummary {
            n,
            epsilon: cfg.epsilon,
            time_scale_s: teacher.time_scale_s,
            integrator: format!(
                "Dormand-Prince 5(4) in ln x, {:?}",
                wlc::Tolerances::default()
            ),
            x_range: [rec.min_x, rec.max_x],
        },
        teacher: TeacherSummary {
            order: cfg.teacher.order.clone(),
            observed_order: teacher.durations.order.iter().map(|j| j + 1).collect(),
            alpha: teacher.network.couplings().to_vec(),
            durations_s: teacher.durations.seconds(teacher.time_scale_s),
            period_s: teacher.period_s(),
            target_durations_s: match &cfg.teacher.rhythm {
                crate::config::TeacherRhythm::Durations(d) => Some(d.clone()),
                crate::config::TeacherRhythm::Alpha(_) => None,
            },
            calibration_simulations: teacher.calibration.as_ref().map(|c| c.simulations),
        },
        periods: cfg.run.periods,
        files: {
            let mut f = dir.written().to_vec();
            f.push("summary.json".into());
            f
        },
    };
    let json = serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n";
    dir.write("summary.json", json.as_bytes())?;
    Ok(RunResult {
        summary,
        out: out.to_path_buf(),
    })
}

fn activity_csv(rec: &Recording, n: usize) -> String {
    let mut header = vec!["t".to_string()];
    header.extend((1..=n).map(|j| format!("x{j}")));
    csv(
        &header,
        rec.trace.t.iter().zip(&rec.trace.x).map(|(&t, x)| {
            let mut row = vec![t];
            row.extend_from_slice(x);
            row
        }),
    )
}

/// `mimic run`: load, override from flags, run, report.
///
/// # Errors
/// As [`Config::load`] and [`run`].
pub fn run_command(
    path: &Path,
    out: Option<&Path>,
    periods: Option<usize>,
    quiet: bool,
    json: bool,
) -> Result<()> {
    let mut cfg = Config::load(path)?;
    if let Some(p) = periods {
        if p == 0 {
            return Err(crate::error::MimicError::Flag {
                flag: "--periods",
                message: "0 is out of range: allowed 1..=100000".into(),
            });
        }
        cfg.run.periods = p;
    }
    let folder = output_folder(&cfg, out);
    let result = run(&cfg, &folder)?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&result.summary).unwrap_or_default()
        );
    } else if !quiet {
        let t = &result.summary.teacher;
        println!("teacher  order {:?}  period {:.4} s", t.order, t.period_s);
        println!(
            "         durations_s {:?}",
            t.durations_s
                .iter()
                .map(|d| (d * 1e4).round() / 1e4)
                .collect::<Vec<_>>()
        );
        println!(
            "wrote    {}/ ({})",
            result.out.display(),
            result.summary.files.join(", ")
        );
    }
    Ok(())
}
