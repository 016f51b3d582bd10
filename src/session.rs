//! One run of a config: the teacher, the learner and the backend wired into the engine's
//! [`Run`], the binary's observers, and every output (CSVs, pictures, `summary.json`,
//! `report.html`).

use crate::config::{Config, LearnerSection, Prepared};
use crate::error::{MimicError, Result};
use crate::figures::{self, TimeUnit};
use crate::recorder::{Progress, Recorder, Series, SeriesCsv};
use crate::staging::Staging;
use crate::summary::{
    ConfigEcho, LearnedConfig, NetworkSummary, RecordingSummary, Summary, TeacherSummary,
    TimingSummary, learned_sections, order_text,
};
use crate::teacher::Teacher;
use engine::plugin::{Listening, RunFacts, StageSetup};
use engine::{Clock, Observation, Observer, Outcome, OutputDir, Role, Run, TeacherSource};
use learning::{Learner, LearnerConfig};
use std::path::{Path, PathBuf};

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The summary written.
    pub summary: Summary,
    /// The output folder.
    pub out: PathBuf,
}

/// How to run a config.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Draw a progress bar on standard error (on a terminal only).
    pub progress: bool,
    /// The teacher's behaviour alone (`mimic render`): no learner, the same clock and backend
    /// ticks as the full run, so the teacher's outputs are the run's.
    pub teacher_only: bool,
    /// Raised (by a Ctrl-C handler) to stop the run at the next sample; what ran is written
    /// and `summary.json` says `"stopped": "interrupted"`.
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Run past the work and output limits of [`crate::plan`].
    pub allow_large: bool,
    /// A run stopped by `interrupt` writes nothing and ends in
    /// [`MimicError::InterruptedBefore`] (a caller that would throw the outputs away: the
    /// Python package without `out=`), instead of writing what ran.
    pub discard_interrupted: bool,
}

/// Where a config's outputs go: the flag, else `run.out`, else `out/<name>/`.
pub fn output_folder(cfg: &Config, flag: Option<&Path>) -> PathBuf {
    flag.map(Path::to_path_buf)
        .or_else(|| cfg.run.out.clone())
        .unwrap_or_else(|| PathBuf::from("out").join(&cfg.name))
}

/// Run a validated config and write all outputs into `out`.
///
/// ```
/// use mimic::config::Config;
/// let cfg = Config::parse(std::path::Path::new("pair.toml"), r#"
///     [teacher]
///     order = [1, 3, 2]
///     alpha = [0.2, 0.6, 0.8]
/// "#).unwrap();
/// let dir = std::env::temp_dir().join("mimic-doc-session");
/// let _ = std::fs::remove_dir_all(&dir);
/// let result = mimic::session::run(&cfg, &dir).unwrap();
/// assert_eq!(result.summary.teacher.observed_order, vec![1, 3, 2]);
/// ```
///
/// # Errors
/// A network that cannot be built or run, or an output that cannot be written.
pub fn run(cfg: &Config, out: &Path) -> Result<RunResult> {
    run_observed(cfg, out, &RunOptions::default(), &mut [])
}

/// [`run`] with options and observers of one's own (each told every sample, every learning
/// interval and the end, beside the binary's own).
///
/// # Errors
/// As [`run`].
pub fn run_observed(
    cfg: &Config,
    out: &Path,
    options: &RunOptions,
    extra: &mut [&mut dyn Observer],
) -> Result<RunResult> {
    let crate::plan::Plan { prepared, teacher } = crate::plan::plan(cfg, options.allow_large)?;
    let n = teacher.network.len();
    let scale = teacher.time_scale_s;
    let seconds = cfg.run.periods as f64 * teacher.period_s();
    let section = cfg.learner.as_ref().filter(|_| !options.teacher_only);
    let recorded = section
        .and(prepared.heard.as_ref())
        .filter(|h| h.listening == Listening::Activity);
    // The learner's clock even when rendering the teacher alone, so that backends tick alike.
    let rate = recorded.map_or_else(
        || {
            cfg.learner
                .as_ref()
                .map_or(cfg.run.sample_rate_hz, |l| l.sample_rate_hz)
        },
        |h| h.frame_rate_hz,
    );
    let thin = ((rate / cfg.run.sample_rate_hz).round() as usize).max(1);
    let source = match recorded {
        Some(h) => TeacherSource::recorded(h.trace.clone(), h.frame_rate_hz),
        None => TeacherSource::network_with(
            teacher.network.clone(),
            &teacher.initial_state(),
            cfg.integration,
        )?,
    };
    let seed = cfg.learner.as_ref().map_or(0, |l| l.seed);
    let mut stage = staged(cfg, section.is_some(), n)?;
    let gamma0 = section.map_or_else(Vec::new, |s| s.gamma0(n));
    let (staging, root) = Staging::begin_reading(out, &cfg.inputs())?;
    let dir = OutputDir::create(&root)?;
    let mut recorder = Recorder::new(
        thin,
        gamma0.clone(),
        teacher.network.couplings().to_vec(),
        scale,
    );
    let mut progress = Progress::new(seconds, options.progress && section.is_some());
    let alpha = teacher.network.couplings().to_vec();
    let mut activity = SeriesCsv::create(&dir, Series::Teacher, n, thin)?;
    let mut learner_csvs = match section {
        Some(_) => Some((
            SeriesCsv::create(&dir, Series::Gamma(alpha), n, thin)?,
            SeriesCsv::create(&dir, Series::Learner, n, thin)?,
        )),
        None => None,
    };
    let mut engine_run = Run::new(source, Clock::rate(rate, scale));
    if let Some(flag) = &options.interrupt {
        engine_run = engine_run.interrupt(flag.clone());
    }
    engine_run = engine_run
        .observer(&mut recorder)
        .observer(&mut progress)
        .observer(&mut activity);
    if let Some((gamma, own)) = learner_csvs.as_mut() {
        engine_run = engine_run.observer(gamma).observer(own);
    }
    for o in extra.iter_mut() {
        engine_run = engine_run.observer(&mut **o);
    }
    if recorded.is_none() {
        engine_run = engine_run.samples((seconds * rate).round() as usize);
    }
    if let Some(s) = section {
        engine_run = engine_run.learner(
            learner(cfg, s, gamma0)?,
            Observation::noisy(s.noise, s.seed.wrapping_add(0x9E37_79B9)),
        );
    }
    if let Some(st) = stage.as_mut() {
        engine_run = with_devices(engine_run, st.as_mut());
    }
    log::info!(
        "running into {} (teacher and learner at {rate} Hz)",
        out.display()
    );
    let outcome = engine_run.run()?;
    log::info!(
        "stopped: {} at {:.3} s after {} samples",
        outcome.stop.name(),
        outcome.t_end_s,
        outcome.samples
    );
    if options.discard_interrupted && outcome.stop == engine::StopReason::Interrupted {
        // The staging folder goes with `staging`; nothing reaches `out`.
        return Err(MimicError::InterruptedBefore {
            step: "running (nothing kept: the outputs were not asked for)",
        });
    }
    finish_run(Finish {
        cfg,
        prepared: &prepared,
        teacher: &teacher,
        section,
        recorder: &recorder,
        outcome: &outcome,
        learner_csvs,
        stage,
        activity,
        dir,
        staging,
        root,
        out,
        seed,
        extra_section: None,
    })
}

/// The backend's devices for a run of `cfg` with `n` motifs (a learner's too when `learner`),
/// checked against the run ([`engine::plugin::stage_checked`]); `None` without a backend.
///
/// # Errors
/// A backend whose motif count, devices or rates disagree with the run, located at
/// `backend.kind`.
pub fn staged(
    cfg: &Config,
    learner: bool,
    n: usize,
) -> Result<Option<Box<dyn engine::plugin::Stage>>> {
    let Some(b) = cfg.backend.as_ref() else {
        return Ok(None);
    };
    let seed = cfg.learner.as_ref().map_or(0, |l| l.seed);
    engine::plugin::stage_checked(b.backend.as_ref(), &StageSetup { learner, seed }, n)
        .map(Some)
        .map_err(|why| cfg.infeasible("backend.kind", format!("kind {:?}: {why}", b.kind)))
}

/// `file` as a link from a page in `dir` (`../../configs/recordings/take.wav`), `None` when
/// either cannot be resolved.
fn relative_link(dir: &Path, file: &Path) -> Option<String> {
    let absolute = |p: &Path| -> Option<PathBuf> {
        let p = if p.is_absolute() {
            p.to_path_buf()
        } else {
            std::env::current_dir().ok()?.join(p)
        };
        Some(p.components().fold(PathBuf::new(), |mut acc, c| {
            match c {
                std::path::Component::ParentDir => {
                    acc.pop();
                }
                std::path::Component::CurDir => {}
                other => acc.push(other),
            }
            acc
        }))
    };
    let (dir, file) = (absolute(dir)?, absolute(file)?);
    let common = dir
        .components()
        .zip(file.components())
        .take_while(|(a, b)| a == b)
        .count();
    let ups = dir.components().count() - common;
    let rest: Vec<String> = file
        .components()
        .skip(common)
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    Some(
        std::iter::repeat_n("..".to_string(), ups)
            .chain(rest)
            .collect::<Vec<_>>()
            .join("/"),
    )
}

/// A run with a stage's devices: the teacher's, and the learner's when it has one.
pub(crate) fn with_devices<'a>(
    mut run: Run<'a>,
    stage: &'a mut dyn engine::plugin::Stage,
) -> Run<'a> {
    let (t, l) = stage.devices();
    run = run.backend(Role::Teacher, t);
    if let Some(l) = l {
        run = run.backend(Role::Learner, l);
    }
    run
}

/// A finished run and everything its outputs are written from.
pub(crate) struct Finish<'a> {
    pub cfg: &'a Config,
    pub prepared: &'a Prepared,
    pub teacher: &'a Teacher,
    pub section: Option<&'a LearnerSection>,
    pub recorder: &'a Recorder,
    pub outcome: &'a Outcome,
    pub learner_csvs: Option<(SeriesCsv, SeriesCsv)>,
    pub stage: Option<Box<dyn engine::plugin::Stage>>,
    pub activity: SeriesCsv,
    pub dir: OutputDir,
    pub staging: Staging,
    pub root: PathBuf,
    pub out: &'a Path,
    pub seed: u64,
    /// A section of `summary.json` of the caller's own (`live`).
    pub extra_section: Option<(&'static str, serde_json::Value)>,
}

/// Write a finished run's outputs: the learner's sections and figures, the backend's files,
/// the network figures, `summary.json`, `report.html`; then the folder is committed whole.
pub(crate) fn finish_run(f: Finish<'_>) -> Result<RunResult> {
    let Finish {
        cfg,
        prepared,
        teacher,
        section,
        recorder,
        outcome,
        learner_csvs,
        stage,
        activity,
        mut dir,
        staging,
        root,
        out,
        seed,
        extra_section,
    } = f;
    let prepared = prepared.clone();
    let scale = teacher.time_scale_s;
    let outputs = Outputs {
        cfg,
        prepared: &prepared,
        teacher,
        recorder,
        outcome,
    };
    let mut summary = outputs.summary();
    if let (Some(s), Some(l)) = (section, &outcome.learner) {
        let first = prepared.teacher.order[0] - 1;
        let (ls, rs, ts) = learned_sections(cfg.epsilon, teacher, s, recorder, outcome, l, first);
        if let Some((gamma, own)) = learner_csvs {
            gamma.finish(&mut dir)?;
            own.finish(&mut dir)?;
        }
        outputs.write_learner_figures(&mut dir, l, &ts)?;
        summary.learned_config = Some(
            match crate::learned::of_summary(cfg, &ls, teacher.time_scale_s) {
                Ok(text) => {
                    dir.write("learned.toml", text.as_bytes())?;
                    LearnedConfig {
                        file: Some("learned.toml".into()),
                        why: None,
                    }
                }
                Err(why) => LearnedConfig {
                    file: None,
                    why: Some(why),
                },
            },
        );
        (summary.learner, summary.rewiring, summary.timing) = (Some(ls), Some(rs), Some(ts));
    }
    let mut captions: Vec<(String, String)> = Vec::new();
    if let Some(st) = stage {
        let facts = RunFacts {
            period_s: teacher.period_s(),
            periods: cfg.run.periods,
            seed,
            teacher_durations_s: teacher.durations.seconds(scale),
            first_motif: prepared.teacher.order[0] - 1,
            remade_from: prepared
                .heard
                .as_ref()
                .map(|h| h.file.display().to_string()),
            learner_converged_at_s: outcome
                .learner
                .as_ref()
                .and_then(Learner::converged_at)
                .map(|t| t * scale),
        };
        if let Some(section) = st.finish(&facts, &mut dir)? {
            summary
                .backend
                .insert(section.key.to_string(), section.value);
            summary.backend_report = section.report;
            captions = section.captions;
        }
    }
    activity.finish(&mut dir)?;
    outputs.write_network_figures(&mut dir, time_unit(cfg, &prepared))?;
    let seen = prepared
        .heard
        .as_ref()
        .and_then(|h| match (&h.rhythm, &h.picture) {
            (Some(r), picture) => Some(r.drawn_under(picture.as_deref())),
            (None, picture) => picture.clone(),
        });
    if let Some(picture) = seen {
        dir.write("seen.svg", picture.as_bytes())?;
        if let Some(c) = prepared
            .heard
            .as_ref()
            .and_then(|h| h.picture_caption.clone())
        {
            captions.push(("seen.svg".into(), c));
        }
    }
    if let Some((key, value)) = extra_section {
        summary.backend.insert(key.to_string(), value);
    }
    summary.files = dir.written().to_vec();
    summary.files.push("summary.json".into());
    summary.files.push("report.html".into());
    let json = serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n";
    dir.write("summary.json", json.as_bytes())?;
    // The page that a person opens after a run: every picture inline, the key numbers on top.
    let pictures: Vec<(String, String)> = dir
        .written()
        .iter()
        .filter(|f| f.ends_with(".svg"))
        .filter_map(|f| Some((f.clone(), std::fs::read_to_string(root.join(f)).ok()?)))
        .collect();
    let mut sounds: Vec<String> = dir
        .written()
        .iter()
        .filter(|f| f.ends_with(".wav"))
        .cloned()
        .collect();
    // A sound recording the teacher was heard in: played from where it lies (a browser plays
    // these; a MIDI file it does not).
    let playable = |f: &Path| {
        f.extension().and_then(|e| e.to_str()).is_some_and(|e| {
            ["wav", "flac", "ogg", "mp3"].contains(&e.to_ascii_lowercase().as_str())
        })
    };
    if let crate::config::TeacherInput::Recording { file, key, .. } = &cfg.teacher
        && *key == "teacher.recording"
        && playable(file)
        && let Some(link) = relative_link(out, file)
    {
        sounds.push(link);
    }
    dir.write(
        "report.html",
        crate::report::report_html(&summary, &pictures, &sounds, &captions).as_bytes(),
    )?;
    drop(dir);
    staging.commit()?;
    Ok(RunResult {
        summary,
        out: out.to_path_buf(),
    })
}

/// Seconds, unless the config fixes no time in seconds at all: no `time_scale_s`, no
/// `durations_s`, no backend and no recording (then the run is in the network's own units).
pub(crate) fn time_unit(cfg: &Config, prepared: &Prepared) -> TimeUnit {
    let model = cfg.time_scale_s.is_none()
        && matches!(
            prepared.teacher.rhythm,
            crate::config::TeacherRhythm::Alpha(_)
        )
        && cfg.backend.is_none()
        && prepared.heard.is_none();
    if model {
        TimeUnit::Model
    } else {
        TimeUnit::Seconds
    }
}

/// S2 reports a run's learner keeps (its S1 reports are all kept).
pub const KEPT_TUNING_REPORTS: usize = 1000;

/// The learner of a config: ε, γ0 and σ0.
pub(crate) fn learner(cfg: &Config, section: &LearnerSection, gamma0: Vec<f64>) -> Result<Learner> {
    let mut lc = LearnerConfig::new(cfg.epsilon, gamma0);
    // S2 reports are summarised as they pass (the recorder); the log keeps the latest only, so
    // a run of many periods stays in constant memory.
    lc.kept_tuning_reports = Some(KEPT_TUNING_REPORTS);
    lc.initial_order = section
        .initial_order
        .as_ref()
        .map(|o| o.iter().map(|j| j - 1).collect());
    Ok(Learner::new(lc)?)
}

/// A finished run and what it needs to write its outputs.
struct Outputs<'a> {
    cfg: &'a Config,
    prepared: &'a Prepared,
    teacher: &'a Teacher,
    recorder: &'a Recorder,
    outcome: &'a Outcome,
}

impl Outputs<'_> {
    /// The summary's generic sections (the learner's and the backend's are added after).
    fn summary(&self) -> Summary {
        let (cfg, teacher) = (self.cfg, self.teacher);
        let rec = &self.recorder.teacher;
        Summary {
            mimic_version: env!("CARGO_PKG_VERSION").to_string(),
            config: ConfigEcho {
                path: cfg.path.display().to_string(),
                text: cfg.source.clone(),
            },
            network: NetworkSummary {
                n: teacher.network.len(),
                epsilon: cfg.epsilon,
                time_scale_s: teacher.time_scale_s,
                time_unit: time_unit(cfg, self.prepared).short().to_string(),
                integrator: format!(
                    "{} in ln x, {:?}",
                    wlc::Method::default().name(),
                    wlc::Tolerances::default()
                ),
                integration: cfg
                    .integration
                    .resolve(cfg.epsilon, teacher.network.len())
                    .name()
                    .to_string(),
                x_range: [rec.min_x, rec.max_x],
            },
            teacher: TeacherSummary {
                order: self.prepared.teacher.order.clone(),
                observed_order: teacher.durations.order.iter().map(|j| j + 1).collect(),
                alpha: teacher.network.couplings().to_vec(),
                durations_s: teacher.durations.seconds(teacher.time_scale_s),
                period_s: teacher.period_s(),
                target_durations_s: match &self.prepared.teacher.rhythm {
                    crate::config::TeacherRhythm::Durations(d) => Some(d.clone()),
                    crate::config::TeacherRhythm::Alpha(_) => None,
                },
                calibration_simulations: teacher.calibration.as_ref().map(|c| c.simulations),
            },
            learner: None,
            rewiring: None,
            timing: None,
            backend: serde_json::Map::new(),
            backend_report: Vec::new(),
            recording: self.prepared.heard.as_ref().map(RecordingSummary::of),
            learned_config: None,
            stopped: self.outcome.stop.name().to_string(),
            stopped_at_s: self.outcome.t_end_s,
            periods: cfg.run.periods,
            files: Vec::new(),
        }
    }

    /// `activity.svg` (paper Fig. 2B), `network.svg` (Fig. 2A), `durations.svg` and
    /// `durations.csv` (on-time against α, the law behind Fig. 2B).
    fn write_network_figures(&self, dir: &mut OutputDir, unit: TimeUnit) -> Result<()> {
        let (teacher, order) = (self.teacher, &self.prepared.teacher.order);
        let n = teacher.network.len();
        // A teacher re-made from a recording (or a camera's view) is the network heard there,
        // not a configured one: the title says where it came from.
        let title = match &self.prepared.heard {
            Some(h) => format!(
                "teacher activity, re-made from {}: order {}",
                h.file.display(),
                order_text(order)
            ),
            None => format!("teacher activity: order {}", order_text(order)),
        };
        dir.write(
            "activity.svg",
            figures::activity_svg(&self.recorder.teacher, n, &title, unit).as_bytes(),
        )?;
        let alpha = teacher.network.couplings();
        dir.write("network.svg", figures::network_svg(order, alpha).as_bytes())?;
        let curve = crate::rhythm::on_time_curve(n, self.cfg.epsilon, teacher.time_scale_s);
        let neurons: Vec<(f64, f64)> = alpha
            .iter()
            .copied()
            .zip(teacher.durations.seconds(teacher.time_scale_s))
            .collect();
        dir.write(
            "durations.csv",
            engine::output::csv(
                &["alpha".to_string(), "on_time".to_string()],
                curve.iter().map(|&(a, t)| vec![a, t]),
            )
            .as_bytes(),
        )?;
        dir.write(
            "durations.svg",
            figures::durations_svg(&curve, &neurons, self.cfg.epsilon, unit).as_bytes(),
        )?;
        Ok(())
    }

    /// `learning.svg`, `graph.svg`.
    fn write_learner_figures(
        &self,
        dir: &mut OutputDir,
        learner: &Learner,
        timing: &TimingSummary,
    ) -> Result<()> {
        let (teacher, rec) = (self.teacher, self.recorder);
        let n = teacher.network.len();
        let alpha = teacher.network.couplings();
        let kappa_per_s = timing.kappa.map(|k| k / teacher.time_scale_s);
        let svg = figures::learning_svg(
            &rec.teacher.trace.t,
            &rec.gamma,
            alpha,
            kappa_per_s,
            teacher.period_s(),
            (&rec.teacher, &rec.learner),
            time_unit(self.cfg, self.prepared),
        );
        dir.write("learning.svg", svg.as_bytes())?;
        dir.write(
            "graph.svg",
            figures::graph_svg(n, learner.events()).as_bytes(),
        )?;
        Ok(())
    }
}
