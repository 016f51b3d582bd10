//! One run of a config: the teacher, its recording, the summary and the pictures.

use crate::audio_run::SynthPair;
use crate::config::{Config, LearnerSection};
use crate::error::Result;
use crate::figures;
use crate::metrics;
use crate::output::{OutputDir, csv};
use crate::pair::{PairRecording, run_pair, wiring_complete};
use crate::robot_run::RobotPair;
use crate::teacher::{Recording, Teacher, record};
use learning::Phase;
use serde::Serialize;
use std::path::{Path, PathBuf};
use wlc::{Couplings, MeasureOptions, Network, Pathway, measure_durations};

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
    /// The learner, when the config has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub learner: Option<LearnerSummary>,
    /// How the wiring was found.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rewiring: Option<RewiringSummary>,
    /// How the durations were learned.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing: Option<TimingSummary>,
    /// Teacher vs learner behaviour (robot backend).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metric: Option<crate::robot_run::MetricSummary>,
    /// What was heard in `teacher.recording`, and which way the learner learned from it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recording: Option<crate::recording::RecordingSummary>,
    /// Sound outputs (audio backend).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub audio: Option<crate::audio_run::AudioSummary>,
    /// Periods simulated.
    pub periods: usize,
    /// Files written beside the summary.
    pub files: Vec<String>,
}

/// The learner section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct LearnerSummary {
    /// The learner's final wiring as an order, 1-based, starting at the teacher's first motif.
    pub order: Vec<usize>,
    /// Final couplings γ per motif.
    pub gamma: Vec<f64>,
    /// γ0 per motif.
    pub gamma0: Vec<f64>,
    /// On-times of the learner's final network, seconds per motif (`null` when it does not
    /// cycle, e.g. wiring incomplete or some γ_j outside (0, 1)).
    pub durations_s: Option<Vec<f64>>,
    /// Relative error of each learned duration against the teacher's.
    pub duration_errors: Option<Vec<f64>>,
    /// The learner's own estimate of α: the intercepts δ1* of its last period's regressions
    /// (paper App. B); averages out observation noise that the instantaneous γ carries.
    pub alpha_estimate: Option<Vec<f64>>,
    /// Restarts of the learner's own network when extreme γ made it too stiff to follow.
    pub own_network_restarts: usize,
    /// The teacher's period as the learner estimated it from the observations, seconds.
    pub period_estimate_s: Option<f64>,
    /// Final phase: warmup, rewiring, tuning or converged.
    pub phase: String,
    /// Observation rate, Hz.
    pub sample_rate_hz: f64,
    /// Observation noise added (standard deviation of x).
    pub noise: f64,
    /// Noise standard deviation the learner estimated from its observations.
    pub noise_estimate: f64,
    /// Edge threshold in force at the end.
    pub edge_threshold: f64,
    /// Seed.
    pub seed: u64,
}

/// The rewiring section of `summary.json` (paper Theorems 2–3).
#[derive(Debug, Clone, Serialize)]
pub struct RewiringSummary {
    /// S1 iterations until the wiring was complete (`null` if it never was).
    pub iterations: Option<usize>,
    /// Theorem 3's bound, n − 1.
    pub bound: usize,
    /// Per S1 iteration, the newly confirmed edges as 1-based `[from, to]`.
    pub edges_found: Vec<Vec<[usize; 2]>>,
    /// Per S1 iteration, the largest residual e_j among accepted edges and the smallest among
    /// rejected ones (`null` when there were none): the margin of the decision.
    pub residual_margin: Vec<[Option<f64>; 2]>,
    /// True when the learner's final wiring is the teacher's (W_y = W_x).
    pub converged: bool,
}

/// The timing section of `summary.json` (paper Theorem 1).
#[derive(Debug, Clone, Serialize)]
pub struct TimingSummary {
    /// κ = min_j ⟨p_j⟩ (paper eq. 13) estimated by the learner over its last full period,
    /// per model time unit.
    pub kappa: Option<f64>,
    /// The decay rate of max_j |γ_j − α_j| measured over the tuning phase, per model time unit.
    pub measured_decay_rate: Option<f64>,
    /// max_j |γ_j − α_j| at the end.
    pub max_gamma_error: f64,
    /// Teacher periods until max_j |γ_j − α_j| < 1e-3 for good.
    #[serde(rename = "periods_to_1e-3")]
    pub periods_to_1e_3: Option<f64>,
    /// Teacher periods until every γ_j is in (0, 1) for good.
    pub periods_to_gamma_in_unit_interval: Option<f64>,
    /// Teacher periods until the learner's own network follows the teacher's switches with a
    /// constant phase lag (paper eq. 7).
    pub periods_to_lock: Option<f64>,
    /// That phase lag, seconds.
    pub phase_lag_s: Option<f64>,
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
    run_with_progress(cfg, out, false)
}

/// [`run`], with a progress bar on standard error when `progress` (drawn only on a terminal).
///
/// # Errors
/// As [`run`].
pub fn run_with_progress(cfg: &Config, out: &Path, progress: bool) -> Result<RunResult> {
    let teacher = Teacher::from_config(cfg)?;
    let n = teacher.network.len();
    let seconds = cfg.run.periods as f64 * teacher.period_s();
    let mut dir = OutputDir::create(out)?;
    let robot_cfg = match &cfg.backend {
        crate::config::Backend::Robot(r) => Some(r.as_ref()),
        _ => None,
    };
    let audio_cfg = match &cfg.backend {
        crate::config::Backend::Audio(a) => Some(a.as_ref()),
        _ => None,
    };
    let mut metric = None;
    let mut audio = None;
    let teacher_durations_s = teacher.durations.seconds(teacher.time_scale_s);
    let first = cfg.teacher.order[0] - 1;
    let (rec, learned) = match &cfg.learner {
        None => {
            let rec = record(
                teacher.network.clone(),
                &teacher.initial_state(),
                seconds,
                teacher.time_scale_s,
                cfg.run.sample_rate_hz,
            )?;
            if let Some(rc) = robot_cfg {
                // Teacher alone: its robot driven at the control rate, the learner's robot idle.
                let mut robots = RobotPair::new(rc, rc.control_rate_hz, 0);
                robots.with_learner = false;
                let mut solver = teacher.solver()?;
                let mut x = vec![0.0; n];
                let idle = vec![1.0; n];
                let steps = (seconds * rc.control_rate_hz).round() as usize;
                for k in 0..steps {
                    solver.sample(k as f64 / rc.control_rate_hz / teacher.time_scale_s, &mut x)?;
                    robots.observe(&x, &idle, 1.0 / rc.control_rate_hz);
                }
                metric = Some(crate::robot_run::write_robot_outputs(
                    &mut dir,
                    rc,
                    &robots,
                    teacher.period_s(),
                    cfg.run.periods,
                    0,
                )?);
            }
            if let Some(ac) = audio_cfg {
                let mut synths = SynthPair::new(ac);
                let mut solver = teacher.solver()?;
                wlc::drive(
                    &mut solver,
                    &mut synths.teacher,
                    seconds,
                    teacher.time_scale_s,
                )?;
                audio = Some(crate::audio_run::write_audio_outputs(
                    &mut dir,
                    ac,
                    &synths,
                    None,
                    &teacher_durations_s,
                    first,
                )?);
            }
            (rec, None)
        }
        Some(section) => {
            let mut robots =
                robot_cfg.map(|rc| RobotPair::new(rc, section.sample_rate_hz, section.seed));
            let mut synths = audio_cfg.map(SynthPair::new);
            let recorded = cfg
                .recording
                .as_ref()
                .filter(|h| h.listening == crate::recording::Listening::Activity)
                .map(|h| &h.trace);
            let bar = if progress {
                indicatif::ProgressBar::new(seconds.ceil() as u64)
            } else {
                indicatif::ProgressBar::hidden()
            };
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} s of teacher behaviour  {elapsed_precise}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            let mut clock = 0.0;
            let pair = run_pair(cfg, &teacher, section, seconds, recorded, |x, y, dt| {
                clock += dt;
                bar.set_position(clock as u64);
                if let Some(r) = robots.as_mut() {
                    r.observe(x, y, dt);
                }
                if let Some(s) = synths.as_mut() {
                    s.observe(x, y, dt);
                }
            })?;
            bar.finish_and_clear();
            let sections = learned_sections(cfg, &teacher, section, &pair);
            write_pair_outputs(&mut dir, &teacher, &pair, &sections.2)?;
            if let (Some(rc), Some(r)) = (robot_cfg, robots.as_ref()) {
                metric = Some(crate::robot_run::write_robot_outputs(
                    &mut dir,
                    rc,
                    r,
                    teacher.period_s(),
                    cfg.run.periods,
                    section.seed,
                )?);
            }
            if let (Some(ac), Some(s)) = (audio_cfg, synths.as_ref()) {
                let converged_from_s = pair
                    .final_learner
                    .converged_at()
                    .map(|t| t * teacher.time_scale_s);
                audio = Some(crate::audio_run::write_audio_outputs(
                    &mut dir,
                    ac,
                    s,
                    converged_from_s,
                    &teacher_durations_s,
                    first,
                )?);
            }
            (pair.teacher.clone(), Some(sections))
        }
    };
    dir.write("activity.csv", activity_csv(&rec, n).as_bytes())?;
    let title = format!("teacher activity: order {:?}", cfg.teacher.order);
    dir.write(
        "activity.svg",
        figures::activity_svg(&rec, n, &title).as_bytes(),
    )?;
    let (learner, rewiring, timing) = match learned {
        Some((l, r, t)) => (Some(l), Some(r), Some(t)),
        None => (None, None, None),
    };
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
                "{} in ln x, {:?}",
                wlc::Method::default().name(),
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
        learner,
        rewiring,
        timing,
        metric,
        recording: cfg
            .recording
            .as_ref()
            .map(crate::recording::RecordingSummary::of),
        audio,
        periods: cfg.run.periods,
        files: {
            let mut f = dir.written().to_vec();
            f.push("summary.json".into());
            f.push("report.html".into());
            f
        },
    };
    let json = serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n";
    dir.write("summary.json", json.as_bytes())?;
    // The page that a person opens after a run: every picture inline, the key numbers on top.
    let pictures: Vec<(String, String)> = dir
        .written()
        .iter()
        .filter(|f| f.ends_with(".svg"))
        .filter_map(|f| Some((f.clone(), std::fs::read_to_string(out.join(f)).ok()?)))
        .collect();
    dir.write(
        "report.html",
        crate::report::report_html(&summary, &pictures).as_bytes(),
    )?;
    Ok(RunResult {
        summary,
        out: out.to_path_buf(),
    })
}

fn phase_name(p: Phase) -> String {
    match p {
        Phase::Warmup => "warmup".into(),
        Phase::Rewiring { iteration } => format!("rewiring (iteration {iteration})"),
        Phase::Tuning => "tuning".into(),
        Phase::Converged => "converged".into(),
    }
}

fn learned_sections(
    cfg: &Config,
    teacher: &Teacher,
    section: &LearnerSection,
    pair: &PairRecording,
) -> (LearnerSummary, RewiringSummary, TimingSummary) {
    let n = teacher.network.len();
    let scale = teacher.time_scale_s;
    let period_s = teacher.period_s();
    let l = &pair.final_learner;
    let alpha = teacher.network.couplings();
    let sigma = l.sigma().to_vec();
    let first = cfg.teacher.order[0] - 1;
    let wiring_right = sigma.as_slice() == teacher.network.pathway().successors();
    // The learner's own rhythm, measured afresh from its final network when it can cycle.
    let durations_s = Pathway::from_successors(sigma.clone())
        .ok()
        .filter(|p| p.is_hamiltonian())
        .and_then(|p| {
            Network::new(
                p,
                Couplings::any_finite(l.gamma().to_vec()).ok()?,
                cfg.epsilon,
            )
            .ok()
        })
        .filter(|_| l.gamma().iter().all(|g| *g > 0.0 && *g < 1.0))
        .and_then(|net| measure_durations(&net, &MeasureOptions::default()).ok())
        .map(|d| d.seconds(scale));
    let teacher_d = teacher.durations.seconds(scale);
    let duration_errors = durations_s
        .as_ref()
        .map(|d| d.iter().zip(&teacher_d).map(|(a, b)| (a - b) / b).collect());
    let rewiring_reports: Vec<&learning::IterationReport> = pair
        .events
        .iter()
        .filter(|r| matches!(r.phase, Phase::Rewiring { .. }))
        .collect();
    let edges_found = rewiring_reports
        .iter()
        .map(|r| r.newly_found.iter().map(|&(a, b)| [a + 1, b + 1]).collect())
        .collect();
    let residual_margin = rewiring_reports
        .iter()
        .map(|r| {
            let accepted = |j: usize| !r.wrong.iter().any(|e| e.0 == j);
            let max_true = (0..n)
                .filter(|&j| accepted(j))
                .map(|j| r.fits[j].residual)
                .reduce(f64::max);
            let min_false = (0..n)
                .filter(|&j| !accepted(j))
                .map(|j| r.fits[j].residual)
                .reduce(f64::min);
            [max_true, min_false]
        })
        .collect();
    let times = &pair.teacher.trace.t;
    let err = |g: &Vec<f64>| {
        g.iter()
            .zip(alpha)
            .map(|(g, a)| (g - a).abs())
            .fold(0.0, f64::max)
    };
    let max_gamma_error = err(&l.gamma().to_vec());
    // Decay rate from the error at the ends of the tuning periods (model units).
    let tuning_points: Vec<(f64, f64)> = pair
        .events
        .iter()
        .filter(|r| matches!(r.phase, Phase::Tuning | Phase::Converged))
        .filter_map(|r| {
            let k = times.iter().position(|&t| t >= r.t_end * scale)?;
            Some((r.t_end, err(&pair.gamma[k])))
        })
        .collect();
    let measured_decay_rate = metrics::log_slope(&tuning_points, 1e-11).map(|s| -s);
    let lock = metrics::lock_time(
        &pair.teacher.switches,
        &pair.learner.switches,
        0.02 * period_s,
    );
    let phase_lag_s = lock.and_then(|_| {
        let last = pair.learner.switches.last()?;
        let t =
            pair.teacher.switches.iter().rev().find(|t| {
                t.from == last.from && t.to == last.to && t.t <= last.t + 0.02 * period_s
            })?;
        Some(last.t - t.t)
    });
    (
        LearnerSummary {
            order: metrics::order_from(&sigma, first),
            gamma: l.gamma().to_vec(),
            gamma0: pair.gamma0.clone(),
            durations_s,
            duration_errors,
            alpha_estimate: l
                .last_fits()
                .map(|f| f.iter().map(|f| f.intercept).collect()),
            own_network_restarts: l.own_restarts(),
            period_estimate_s: l.period().map(|p| p * scale),
            phase: phase_name(l.phase()),
            sample_rate_hz: section.sample_rate_hz,
            noise: section.noise,
            noise_estimate: l.noise_sd(),
            edge_threshold: l.threshold(),
            seed: section.seed,
        },
        RewiringSummary {
            iterations: l.iterations(),
            bound: n - 1,
            edges_found,
            residual_margin,
            converged: wiring_right && wiring_complete(l.phase()),
        },
        TimingSummary {
            kappa: l.kappa(),
            measured_decay_rate,
            max_gamma_error,
            periods_to_1e_3: metrics::settled_from(times, &pair.gamma, |g| err(g) < 1e-3)
                .map(|t| t / period_s),
            periods_to_gamma_in_unit_interval: metrics::settled_from(times, &pair.gamma, |g| {
                g.iter().all(|v| *v > 0.0 && *v < 1.0)
            })
            .map(|t| t / period_s),
            periods_to_lock: lock.map(|t| t / period_s),
            phase_lag_s,
        },
    )
}

fn write_pair_outputs(
    dir: &mut OutputDir,
    teacher: &Teacher,
    pair: &PairRecording,
    timing: &TimingSummary,
) -> Result<()> {
    let n = teacher.network.len();
    let mut header = vec!["t".to_string()];
    header.extend((1..=n).map(|j| format!("gamma{j}")));
    header.push("max_abs_error".into());
    let alpha = teacher.network.couplings();
    let rows = pair.teacher.trace.t.iter().zip(&pair.gamma).map(|(&t, g)| {
        let mut row = vec![t];
        row.extend_from_slice(g);
        row.push(
            g.iter()
                .zip(alpha)
                .map(|(g, a)| (g - a).abs())
                .fold(0.0, f64::max),
        );
        row
    });
    dir.write("gamma.csv", csv(&header, rows).as_bytes())?;
    dir.write(
        "learner_activity.csv",
        activity_csv(&pair.learner, n).as_bytes(),
    )?;
    let kappa_per_s = timing.kappa.map(|k| k / teacher.time_scale_s);
    let svg = figures::learning_svg(
        &pair.teacher.trace.t,
        &pair.gamma,
        alpha,
        kappa_per_s,
        &pair.teacher,
        &pair.learner,
    );
    dir.write("learning.svg", svg.as_bytes())?;
    dir.write("graph.svg", figures::graph_svg(n, &pair.events).as_bytes())?;
    Ok(())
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
    run_command_with(
        path,
        &RunFlags {
            out,
            periods,
            seed: None,
            quiet,
            json,
            teacher_only: false,
        },
    )
}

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
}

/// `mimic run` / `mimic render` with all flags.
///
/// # Errors
/// As [`Config::load`] and [`run`].
pub fn run_command_with(path: &Path, flags: &RunFlags) -> Result<()> {
    let (out, periods, quiet, json) = (flags.out, flags.periods, flags.quiet, flags.json);
    let mut cfg = Config::load(path)?;
    if flags.teacher_only {
        cfg.learner = None;
    }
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
        if p == 0 {
            return Err(crate::error::MimicError::Flag {
                flag: "--periods",
                message: "0 is out of range: allowed 1..=100000".into(),
            });
        }
        cfg.run.periods = p;
    }
    let folder = output_folder(&cfg, out);
    let result = run_with_progress(&cfg, &folder, !quiet && !json)?;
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
        if let (Some(l), Some(r), Some(tm)) = (
            &result.summary.learner,
            &result.summary.rewiring,
            &result.summary.timing,
        ) {
            println!(
                "learner  order {:?}  iterations {:?} (bound {})  phase {}",
                l.order, r.iterations, r.bound, l.phase
            );
            println!(
                "         max |γ−α| {:.3e}  κ {:?}  periods to 1e-3 {:?}",
                tm.max_gamma_error, tm.kappa, tm.periods_to_1e_3
            );
        }
        println!(
            "wrote    {}/ ({})",
            result.out.display(),
            result.summary.files.join(", ")
        );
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
