//! `mimic live CONFIG`: a learner that learns from a stream on standard input while it acts.
//!
//! The config's `[teacher] live` says what arrives (`poses`, `pcm`, `activity`; see
//! [`engine::live`]); everything else is as for `mimic run`. Every sample of the learner's
//! clock, its own network y(t) drives its backend: one JSON line per control tick on standard
//! output, the lines of `mimic drive` (`{"t": s, …}`; a backend without a live device writes
//! `{"t": s, "motif": k}`). At the end of the stream, on Ctrl-C or SIGTERM, the run folder is
//! written as `mimic run` writes it, with a `live` section in `summary.json`: how the stream
//! ended, its faults, when the learner started watching, the latency from an observation's
//! arrival to the command that followed it.

use crate::config::{Config, LiveInput, TeacherConfig, TeacherInput, TeacherRhythm};
use crate::console::{LineOut, Sent, Wait};
use crate::error::{MimicError, Result};
use crate::recorder::{Recorder, Series, SeriesCsv};
use crate::registry::Registry;
use crate::session::{Finish, finish_run, output_folder};
use crate::staging::Staging;
use crate::teacher::Teacher;
use engine::live::{
    ActivitySensor, LiveClock, LiveSensor, LiveSetup, LiveTeacher, SeenCycle, SharedReport,
    StreamEnd,
};
use engine::plugin::{LiveDevice, StageSetup};
use engine::{Clock, Observation, Observer, OutputDir, Run, Sample, TeacherSource};
use std::path::Path;

/// Options of `mimic live`.
#[derive(Debug, Clone, Copy)]
pub struct LiveOptions<'a> {
    /// `--clock`.
    pub clock: LiveClock,
    /// `--out`.
    pub out: Option<&'a Path>,
    /// `--quiet`: no closing lines on standard error.
    pub quiet: bool,
    /// `--json`: the closing report is the run's summary as one JSON line on standard error
    /// (standard output carries the commands).
    pub json: bool,
}

/// `mimic live`.
///
/// # Errors
/// A config without `[teacher] live` or `[learner]`, a stream unusable from the start (exit
/// 2), a learner that has not converged when the stream ends (exit 1), an interrupt (130).
pub fn live_command(path: &Path, opts: &LiveOptions<'_>, registry: &Registry) -> Result<()> {
    live_from(path, opts, registry, Box::new(std::io::stdin()))
}

/// `mimic live` from standard input, or from the microphone when `microphone` (a build with
/// the feature `microphone`; without it the flag does not exist).
///
/// # Errors
/// As [`live_command`].
pub fn live_main(
    path: &Path,
    opts: &LiveOptions<'_>,
    registry: &Registry,
    microphone: bool,
) -> Result<()> {
    #[cfg(feature = "microphone")]
    if microphone {
        return live_from_microphone(path, opts, registry);
    }
    let _ = microphone;
    live_command(path, opts, registry)
}

/// [`live_command`] on the default microphone (feature `microphone`; `teacher.live = "pcm"`,
/// captured at `teacher.pcm_rate_hz`).
///
/// # Errors
/// As [`live_command`]; a config that does not read PCM, no input device.
#[cfg(feature = "microphone")]
pub fn live_from_microphone(
    path: &Path,
    opts: &LiveOptions<'_>,
    registry: &Registry,
) -> Result<()> {
    let cfg = Config::load_with(path, registry)?;
    let rate = match &cfg.teacher {
        TeacherInput::Live(l) if l.kind == "pcm" => l.pcm_rate_hz.unwrap_or(16000.0),
        _ => {
            return Err(MimicError::Flag {
                flag: "--microphone",
                message: format!(
                    "{}: its [teacher] is not live = \"pcm\"",
                    cfg.path.display()
                ),
            });
        }
    };
    live_from(path, opts, registry, crate::microphone::open(rate)?)
}

/// [`live_command`] reading `input` instead of standard input.
///
/// # Errors
/// As [`live_command`].
pub fn live_from(
    path: &Path,
    opts: &LiveOptions<'_>,
    registry: &Registry,
    input: Box<dyn std::io::Read + Send>,
) -> Result<()> {
    let cfg = Config::load_with(path, registry)?;
    let flag = |message: String| MimicError::Flag {
        flag: "live",
        message: format!("{}: {message}", cfg.path.display()),
    };
    let TeacherInput::Live(spec) = &cfg.teacher else {
        return Err(flag(
            "its [teacher] has no live = \"poses\" | \"pcm\" | \"activity\": `mimic live` reads a teacher from standard input (`mimic run` runs this config)".into(),
        ));
    };
    let Some(section) = cfg.learner.as_ref() else {
        return Err(flag("it has no [learner]: nobody would learn".into()));
    };
    let n = cfg.n();
    let sensor = sensor_of(&cfg, spec)?;
    let listening = sensor.listening();
    let scale = match (cfg.time_scale_s, sensor.listening()) {
        (Some(s), _) => s,
        (None, engine::plugin::Listening::Activity) => crate::config::DEFAULT_TIME_SCALE_S,
        (None, engine::plugin::Listening::Segmentation) => {
            return Err(MimicError::Config {
                location: spec.location.clone(),
                key: "network.time_scale_s".into(),
                message: "a live teacher seen as motifs is re-made as a network of the learner's time scale, which must be given: network.time_scale_s = seconds per model unit (a motif lasts at least about 9 units at ε = 1e-4: 0.3 s per unit allows motifs from about 3 s)".into(),
            });
        }
    };
    // Ctrl-C and SIGTERM stop the command at its next step; what ran is written.
    let interrupt = crate::interrupt::install();
    let (epsilon, remake_cfg) = (cfg.epsilon, cfg.clone());
    let (teacher, report) = LiveTeacher::start(LiveSetup {
        input,
        sensor,
        clock: opts.clock,
        n,
        seconds_per_unit: scale,
        epsilon,
        gap_s: spec.gap_s,
        remake: Box::new(move |cycle: &SeenCycle| {
            remade(&remake_cfg, cycle, scale).map(|t| {
                (
                    t.network.pathway().successors().to_vec(),
                    t.network.couplings().to_vec(),
                )
            })
        }),
        interrupt: Some(interrupt.clone()),
    });
    let gamma0 = section.gamma0(n);
    let rate = section.sample_rate_hz;
    let thin = ((rate / cfg.run.sample_rate_hz).round() as usize).max(1);
    let folder = output_folder(&cfg, opts.out);
    let (staging, root) = Staging::begin_reading(&folder, &cfg.inputs())?;
    let dir = OutputDir::create(&root)?;
    let mut targets = Targets {
        recorder: Recorder::new(thin, gamma0.clone(), vec![0.5; n], scale),
        gamma: SeriesCsv::create(&dir, Series::Gamma(vec![0.5; n]), n, thin)?,
        report: report.clone(),
        remakes: 0,
    };
    let mut activity = SeriesCsv::create(&dir, Series::Teacher, n, thin)?;
    let mut own = SeriesCsv::create(&dir, Series::Learner, n, thin)?;
    let seed = section.seed;
    let mut stage = cfg.backend.as_ref().map(|b| {
        b.backend.stage(&StageSetup {
            learner: true,
            seed,
        })
    });
    let device = cfg.backend.as_ref().and_then(|b| b.backend.live());
    let mut commands = Commands::new(device, rate, report.clone());
    let mut run = Run::new(
        TeacherSource::Live(Box::new(teacher)),
        Clock::rate(rate, scale),
    )
    .learner(
        crate::session::learner(&cfg, section, gamma0)?,
        Observation::exact(),
    )
    .interrupt(interrupt)
    .observer(&mut targets)
    .observer(&mut activity)
    .observer(&mut own)
    .observer(&mut commands);
    if let Some(st) = stage.as_mut() {
        run = crate::session::with_devices(run, st.as_mut());
    }
    let outcome = run.run()?;
    commands.finish();
    let report = report.lock().unwrap_or_else(|p| p.into_inner()).clone();
    if let Some(StreamEnd::Unusable(why)) = &report.end {
        drop(staging);
        return Err(MimicError::Flag {
            flag: "live",
            message: format!("the stream on standard input is unusable: {why}"),
        });
    }
    // The teacher as last re-made (the cycle seen last may not be one the learner's time scale
    // can make: then the re-make before it stands, and `live.remake_error` says why).
    let Some(cycle) = report.remade_cycle.clone().or(report.cycle.clone()) else {
        drop(staging);
        return Err(MimicError::NoCycleSeen {
            message: format!(
                "{:.3} s of stream, {} observations; faults: {} malformed, {} back in time, {} repeated, {} gaps",
                report.last_t_s,
                report.observations,
                report.faults.malformed,
                report.faults.back_in_time,
                report.faults.repeated,
                report.faults.gaps
            ),
        });
    };
    let teacher = remade(&cfg, &cycle, scale).map_err(|why| MimicError::Flag {
        flag: "live",
        message: format!(
            "the cycle seen ({:?}, {:?} s) makes no network: {why}",
            cycle.order, cycle.durations_s
        ),
    })?;
    let mut cfg_seen = cfg.clone();
    let seen_teacher = TeacherConfig {
        order: cycle.order.clone(),
        pathway: teacher.network.pathway().clone(),
        rhythm: TeacherRhythm::Durations(cycle.durations_s.clone()),
    };
    cfg_seen.teacher = TeacherInput::Given(seen_teacher.clone());
    cfg_seen.time_scale_s = Some(scale);
    cfg_seen.run.periods = ((report.last_t_s / teacher.period_s()).floor() as usize).max(1);
    let prepared = crate::config::Prepared {
        teacher: seen_teacher,
        heard: None,
    };
    let mut live_json = live_section(spec, opts.clock, listening, &report, outcome.stop.name());
    live_json["commands_skipped"] = commands.out.skipped.into();
    let Targets {
        recorder,
        gamma: gamma_csv,
        ..
    } = targets;
    let result = finish_run(Finish {
        cfg: &cfg_seen,
        prepared: &prepared,
        teacher: &teacher,
        section: Some(section),
        recorder: &recorder,
        outcome: &outcome,
        learner_csvs: Some((gamma_csv, own)),
        stage,
        activity,
        dir,
        staging,
        root,
        out: &folder,
        seed,
        extra_section: Some(("live", live_json)),
    })?;
    let s = &result.summary;
    if opts.json {
        crate::console::warn(&serde_json::to_string(s).unwrap_or_default());
    } else if !opts.quiet
        && let (Some(l), Some(r)) = (&s.learner, &s.rewiring)
    {
        crate::console::warn(&format!(
            "mimic live: {} after {:.1} s of stream ({} observations): teacher seen {}; learner {} ({} iterations, phase {}); wrote {}/",
            s.stopped,
            report.last_t_s,
            report.observations,
            crate::summary::order_text(&cycle.order),
            crate::summary::order_text(&l.order),
            r.iterations.map_or_else(|| "—".into(), |k| k.to_string()),
            l.phase,
            result.out.display()
        ));
    }
    if s.stopped == "interrupted" {
        return Err(MimicError::Interrupted {
            at_s: s.stopped_at_s,
            out: result.out.clone(),
        });
    }
    if s.rewiring.as_ref().is_some_and(|r| !r.converged) {
        return Err(MimicError::NotLearned {
            periods: cfg_seen.run.periods,
            out: result.out.clone(),
        });
    }
    Ok(())
}

/// The sensor of the config's live input.
fn sensor_of(cfg: &Config, spec: &LiveInput) -> Result<Box<dyn LiveSensor>> {
    if spec.kind == "activity" {
        return Ok(Box::new(ActivitySensor::new(cfg.n())));
    }
    let located = |message: String| MimicError::Config {
        location: spec.location.clone(),
        key: "teacher.live".into(),
        message,
    };
    let backend = cfg.backend.as_ref().ok_or_else(|| {
        located(format!(
            "live = {:?} needs a [backend] that reads it",
            spec.kind
        ))
    })?;
    match backend.backend.live_sensor(&spec.kind, spec.pcm_rate_hz) {
        Some(Ok(s)) => Ok(s),
        Some(Err(why)) => Err(located(why)),
        None => Err(located(format!(
            "the {} backend reads no live {:?} (the robot reads \"poses\", the audio backend \"pcm\")",
            backend.kind, spec.kind
        ))),
    }
}

/// The teacher re-made from a cycle seen: its order, durations calibrated at the learner's
/// time scale.
/// The teacher re-made from `cycle` (never stopped by Ctrl-C: the last one is made after it).
fn remade(cfg: &Config, cycle: &SeenCycle, scale: f64) -> std::result::Result<Teacher, String> {
    let order: Vec<i64> = cycle.order.iter().map(|&m| m as i64).collect();
    let pathway = wlc::Pathway::from_order(&order).map_err(|e| e.to_string())?;
    let mut given = cfg.clone();
    given.time_scale_s = Some(scale);
    let teacher = TeacherConfig {
        order: cycle.order.clone(),
        pathway,
        rhythm: TeacherRhythm::Durations(cycle.durations_s.clone()),
    };
    given.teacher = TeacherInput::Given(teacher.clone());
    Teacher::from_config_stopping(&given, &teacher, wlc::StopFlag::default())
        .map_err(|e| e.to_string())
}

/// The `live` section of `summary.json`.
fn live_section(
    spec: &LiveInput,
    clock: LiveClock,
    listening: engine::plugin::Listening,
    report: &engine::live::LiveReport,
    stopped: &str,
) -> serde_json::Value {
    let ms = |q: f64| report.latency.quantile(q).map(|s| s * 1e3);
    serde_json::json!({
        "input": spec.kind,
        "clock": clock,
        // How the stream ended; a run stopped by Ctrl-C between two reads ends as the run did.
        "ended": report.end.as_ref().map_or(stopped.to_string(), |e| match e {
            StreamEnd::EndOfStream => "end_of_stream".into(),
            StreamEnd::Interrupted => "interrupted".into(),
            StreamEnd::Unusable(w) => format!("unusable: {w}"),
            StreamEnd::ReadError(w) => format!("read error: {w}"),
        }),
        "observations": report.observations,
        "stream_s": report.last_t_s,
        "learner_watching_from_s": report.watching_from_s,
        "learner_watched": match listening {
            engine::plugin::Listening::Segmentation => "the teacher re-made from the cycle seen (a WLC network of its order and median durations, re-made when they change)",
            engine::plugin::Listening::Activity => "the activity estimate itself",
        },
        "remakes": report.remakes,
        "remake_error": report.remake_error,
        "cycle_seen": report.cycle.as_ref().map(|c| serde_json::json!({
            "order": c.order, "durations_s": c.durations_s, "runs": c.runs, "glitches": c.glitches,
        })),
        "faults": report.faults,
        "gap_limit_s": report.gap_limit_s,
        "latency_ms": {
            "median": ms(0.5), "p99": ms(0.99), "max": report.latency.max_s() * 1e3,
            "count": report.latency.count(),
        },
    })
}

/// The learner's commands on standard output, one line per control tick.
struct Commands {
    device: Option<Box<dyn LiveDevice>>,
    every: usize,
    out: LineOut,
    report: SharedReport,
    last_t: f64,
}

impl Commands {
    fn new(device: Option<Box<dyn LiveDevice>>, rate: f64, report: SharedReport) -> Self {
        let tick = device.as_ref().map_or(rate.min(50.0), |d| d.rate_hz());
        Self {
            every: ((rate / tick).round() as usize).max(1),
            device,
            out: LineOut::default(),
            report,
            last_t: 0.0,
        }
    }

    /// A reader that has gone or stalls never holds the learner back: the learner learns on,
    /// lines the reader has no room for are skipped (and counted), a failure is said once.
    fn write(&mut self, line: &str) {
        if self.out.write(line, Wait::No) == Sent::Closed
            && let Some(e) = self.out.failed.take()
        {
            crate::console::warn(&format!(
                "mimic live: cannot write the commands to standard output ({e}); the learner learns on"
            ));
        }
    }

    fn finish(&mut self) {
        if let Some(d) = &self.device {
            let line = crate::console::json_line(self.last_t, d.stop());
            self.write(&line);
        }
    }
}

impl Observer for Commands {
    fn sample(&mut self, s: &Sample<'_>) {
        if !s.index.is_multiple_of(self.every) {
            return;
        }
        let Some(y) = s.y else {
            return;
        };
        let fields = match &mut self.device {
            Some(d) => d.command(y),
            None => engine::plugin::Fields::from_iter([(
                "motif".to_string(),
                (wlc::argmax(y) + 1).into(),
            )]),
        };
        self.last_t = s.t_s;
        self.write(&crate::console::json_line(s.t_s, fields));
        let mut r = self.report.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(arrived) = r.pending_arrival.take() {
            r.latency.add(arrived.elapsed());
        }
    }
}

/// The run's recorder and γ series, their α kept to the teacher re-made last.
struct Targets {
    recorder: Recorder,
    gamma: SeriesCsv,
    report: SharedReport,
    remakes: usize,
}

impl Observer for Targets {
    fn sample(&mut self, s: &Sample<'_>) {
        let r = self.report.lock().unwrap_or_else(|p| p.into_inner());
        if r.remakes != self.remakes
            && let Some(alpha) = &r.target_alpha
        {
            self.remakes = r.remakes;
            self.recorder.set_alpha(alpha);
            self.gamma.set_alpha(alpha);
        }
        drop(r);
        self.recorder.sample(s);
        self.gamma.sample(s);
    }

    fn interval(&mut self, report: &learning::IterationReport, learner: &learning::Learner) {
        self.recorder.interval(report, learner);
        self.gamma.interval(report, learner);
    }

    fn end(&mut self, outcome: &engine::Outcome) {
        self.recorder.end(outcome);
        self.gamma.end(outcome);
    }
}
