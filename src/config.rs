//! The TOML config of a teacher/learner pair: parsed with serde, then validated into domain
//! types. Every error names the file, line, column and key (see `configs/README.md`).

use crate::error::{Location, MimicError, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;
use wlc::{Couplings, Pathway};

/// ε when a config does not set `network.epsilon` (see the README, "Choosing ε").
pub const DEFAULT_EPSILON: f64 = 1e-4;
/// Seconds per model time unit when neither `network.time_scale_s` nor durations fix it.
pub const DEFAULT_TIME_SCALE_S: f64 = 1.0;
/// Teacher periods simulated when `run.periods` is absent.
pub const DEFAULT_PERIODS: usize = 5;
/// Samples per second of `activity.csv` when `run.sample_rate_hz` is absent.
pub const DEFAULT_SAMPLE_RATE_HZ: f64 = 20.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    network: Option<RawNetwork>,
    teacher: Spanned<RawTeacher>,
    learner: Option<Spanned<RawLearner>>,
    run: Option<RawRun>,
    backend: Option<Spanned<RawBackend>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBackend {
    kind: Spanned<String>,
    selection: Option<Spanned<String>>,
    arena_m: Option<Spanned<Vec<Spanned<f64>>>>,
    start: Option<Spanned<Vec<Spanned<f64>>>>,
    control_rate_hz: Option<Spanned<f64>>,
    wheel_noise_mps: Option<Spanned<f64>>,
    camera_rate_hz: Option<Spanned<f64>>,
    camera_noise_m: Option<Spanned<f64>>,
    smoothing_s: Option<Spanned<f64>>,
    platform: Option<RawPlatform>,
    sample_rate_hz: Option<Spanned<f64>>,
    gating: Option<Spanned<String>>,
    crossfade_s: Option<Spanned<f64>>,
    wav_format: Option<Spanned<String>>,
    motifs: Option<Spanned<Vec<Spanned<RawMotif>>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlatform {
    wheel_radius_m: Option<Spanned<f64>>,
    wheel_separation_m: Option<Spanned<f64>>,
    max_speed_mps: Option<Spanned<f64>>,
    max_turn_rate_deg_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotif {
    kind: Spanned<String>,
    // robot
    speed_mps: Option<Spanned<f64>>,
    radius_m: Option<Spanned<f64>>,
    turn_rate_deg_s: Option<Spanned<f64>>,
    // audio
    hz: Option<Spanned<f64>>,
    waveform: Option<Spanned<String>>,
    harmonics: Option<Spanned<Vec<Spanned<f64>>>>,
    f0_hz: Option<Spanned<f64>>,
    vowel: Option<Spanned<String>>,
    formants: Option<Spanned<Vec<Spanned<[f64; 2]>>>>,
    decay_s: Option<Spanned<f64>>,
    path: Option<Spanned<String>>,
    stretch_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLearner {
    seed: Option<Spanned<i64>>,
    gamma0: Option<Spanned<Vec<Spanned<f64>>>>,
    initial_order: Option<Spanned<Vec<Spanned<i64>>>>,
    observe: Option<Spanned<String>>,
    sample_rate_hz: Option<Spanned<f64>>,
    noise: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNetwork {
    epsilon: Option<Spanned<f64>>,
    time_scale_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTeacher {
    order: Option<Spanned<Vec<Spanned<i64>>>>,
    alpha: Option<Spanned<Vec<Spanned<f64>>>>,
    durations_s: Option<Spanned<Vec<Spanned<f64>>>>,
    recording: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRun {
    periods: Option<Spanned<i64>>,
    out: Option<Spanned<String>>,
    sample_rate_hz: Option<Spanned<f64>>,
}

/// How the teacher's rhythm is given.
#[derive(Debug, Clone, PartialEq)]
pub enum TeacherRhythm {
    /// Couplings α per neuron (`teacher.alpha`).
    Alpha(Couplings),
    /// Target on-times in seconds per neuron (`teacher.durations_s`), calibrated at run time.
    Durations(Vec<f64>),
}

/// The validated teacher section.
#[derive(Debug, Clone, PartialEq)]
pub struct TeacherConfig {
    /// The motif order as written (1-based).
    pub order: Vec<usize>,
    /// The same as a pathway.
    pub pathway: Pathway,
    /// α or durations.
    pub rhythm: TeacherRhythm,
}

/// Samples per second at which the learner observes the teacher when
/// `learner.sample_rate_hz` is absent.
pub const DEFAULT_LEARNER_RATE_HZ: f64 = 100.0;
/// Range of the uniform draw of γ0 from `learner.seed` (paper: "random γ0", e.g. (1.6, 0.1, 2.3)).
pub const GAMMA0_RANGE: (f64, f64) = (0.05, 2.5);

/// The validated learner section.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnerSection {
    /// Seed of γ0 and of the observation noise.
    pub seed: u64,
    /// γ0 when given (else drawn from the seed).
    pub gamma0: Option<Vec<f64>>,
    /// σ0 as written (1-based), when given.
    pub initial_order: Option<Vec<usize>>,
    /// Observation rate, Hz (samples per second of teacher behaviour).
    pub sample_rate_hz: f64,
    /// Standard deviation of additive Gaussian observation noise on x.
    pub noise: f64,
}

/// The validated robot backend (`[backend] kind = "robot"`).
#[derive(Debug, Clone, PartialEq)]
pub struct RobotBackend {
    /// Platform geometry and limits.
    pub platform: motifs_robot::Platform,
    /// One command per motif, motif 1 first.
    pub motifs: Vec<motifs_robot::WheelCommand>,
    /// The motif names as written (for pictures).
    pub motif_kinds: Vec<String>,
    /// Argmax or blend.
    pub selection: motifs_robot::Selection,
    /// Arena width and height, m (for pictures and the bounding-box check).
    pub arena_m: [f64; 2],
    /// Start pose (x m, y m, heading rad).
    pub start: [f64; 3],
    /// Rate at which the activity drives the wheels, Hz.
    pub control_rate_hz: f64,
    /// Standard deviation of wheel-speed noise, m/s.
    pub wheel_noise_mps: f64,
    /// Rate of the camera observing the paths, Hz.
    pub camera_rate_hz: f64,
    /// Standard deviation of the camera's position noise, m.
    pub camera_noise_m: f64,
    /// Half-width of the Savitzky–Golay smoothing window, s.
    pub smoothing_s: f64,
}

/// The validated audio backend (`[backend] kind = "audio"`).
#[derive(Debug, Clone, PartialEq)]
pub struct AudioBackend {
    /// One sound per motif, motif 1 first.
    pub sounds: Vec<motifs_audio::Sound>,
    /// The motif kinds as written.
    pub motif_kinds: Vec<String>,
    /// Argmax with crossfade, or amplitude ∝ x_j.
    pub gating: motifs_audio::Gating,
    /// Audio sample rate, Hz.
    pub sample_rate_hz: f64,
    /// WAV sample format written.
    pub wav_format: motifs_audio::wav::SampleFormat,
}

/// The validated backend section.
#[derive(Debug, Clone, PartialEq)]
pub enum Backend {
    /// No behaviour: the networks alone (`kind = "none"`, or no `[backend]`).
    None,
    /// The Pioneer 3DX robot.
    Robot(Box<RobotBackend>),
    /// Sound segments.
    Audio(Box<AudioBackend>),
}

/// The validated run section.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Teacher periods to simulate.
    pub periods: usize,
    /// Output folder, if the config names one (relative to the working directory).
    pub out: Option<PathBuf>,
    /// Sample rate of the activity outputs, Hz.
    pub sample_rate_hz: f64,
}

/// A whole validated config.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The file it came from.
    pub path: PathBuf,
    /// The file's stem: the default output folder is `out/<name>/`.
    pub name: String,
    /// The file's text, echoed into `summary.json`.
    pub source: String,
    /// ε of both networks.
    pub epsilon: f64,
    /// Seconds per model time unit, when given.
    pub time_scale_s: Option<f64>,
    /// The teacher.
    pub teacher: TeacherConfig,
    /// The learner, when the config has one.
    pub learner: Option<LearnerSection>,
    /// The run.
    pub run: RunConfig,
    /// The motif backend.
    pub backend: Backend,
    /// What was heard in `teacher.recording`, when the teacher is a recording.
    pub recording: Option<crate::recording::Heard>,
}

/// Turns byte offsets into line/column and builds located errors.
struct Source<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Source<'_> {
    fn locate(&self, offset: usize) -> Location {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location {
            file: self.path.to_path_buf(),
            line,
            column,
        }
    }

    fn error<T>(
        &self,
        span: std::ops::Range<usize>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T> {
        Err(MimicError::Config {
            location: self.locate(span.start),
            key: key.into(),
            message: message.into(),
        })
    }
}

impl Config {
    /// Read and validate a config file.
    ///
    /// # Errors
    /// [`MimicError::Read`] when the file cannot be read, [`MimicError::Syntax`] for TOML or
    /// schema errors (types, unknown keys), [`MimicError::Config`] for values out of range.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| MimicError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(path, &text)
    }

    /// Validate config text; `path` is used in messages and for the default output name.
    ///
    /// ```
    /// let cfg = mimic::config::Config::parse(
    ///     std::path::Path::new("pair.toml"),
    ///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n",
    /// ).unwrap();
    /// assert_eq!(cfg.teacher.order, vec![1, 3, 2]);
    /// let err = mimic::config::Config::parse(
    ///     std::path::Path::new("pair.toml"),
    ///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 1.6, 0.8]\n",
    /// ).unwrap_err();
    /// assert_eq!(err.to_string(),
    ///     "pair.toml:3:15: teacher.alpha[1]: 1.6 is out of range: allowed the open interval (0, 1)");
    /// ```
    ///
    /// # Errors
    /// As [`Config::load`].
    pub fn parse(path: &Path, text: &str) -> Result<Self> {
        let src = Source { path, text };
        let raw: RawConfig = toml::from_str(text).map_err(|e| MimicError::Syntax {
            location: src.locate(e.span().map_or(0, |s| s.start)),
            message: e.message().trim().to_string(),
        })?;
        let (epsilon, time_scale_s) = match &raw.network {
            None => (DEFAULT_EPSILON, None),
            Some(net) => {
                let epsilon = match &net.epsilon {
                    None => DEFAULT_EPSILON,
                    Some(e) => {
                        let v = *e.get_ref();
                        if !(v > 0.0 && v < 0.5) {
                            return src.error(e.span(), "network.epsilon", format!("{v} is out of range: allowed 0 < epsilon < 0.5 (the paper's 0 < ε ≪ 1; 1e-6 to 1e-2 in practice)"));
                        }
                        v
                    }
                };
                let scale = match &net.time_scale_s {
                    None => None,
                    Some(s) => {
                        let v = *s.get_ref();
                        if !(v > 0.0 && v.is_finite()) {
                            return src.error(s.span(), "network.time_scale_s", format!("{v} is out of range: allowed a finite number of seconds per model time unit > 0"));
                        }
                        Some(v)
                    }
                };
                (epsilon, scale)
            }
        };
        let (teacher, backend, recording) = match &raw.teacher.get_ref().recording {
            None => {
                let teacher = validate_teacher(&src, &raw.teacher)?;
                let backend = match &raw.backend {
                    None => Backend::None,
                    Some(b) => validate_backend(&src, b, teacher.order.len())?,
                };
                (teacher, backend, None)
            }
            Some(rec) => {
                let t = raw.teacher.get_ref();
                for (key, set) in [
                    ("teacher.order", t.order.is_some()),
                    ("teacher.alpha", t.alpha.is_some()),
                    ("teacher.durations_s", t.durations_s.is_some()),
                ] {
                    if set {
                        return src.error(rec.span(), key, "not allowed with teacher.recording: the order and durations are heard from the recording");
                    }
                }
                let Some(b) = &raw.backend else {
                    return src.error(rec.span(), "backend", "teacher.recording needs [backend] kind = \"audio\" with the motif sounds to listen for");
                };
                let n = b.get_ref().motifs.as_ref().map_or(0, |m| m.get_ref().len());
                let backend = validate_backend(&src, b, n)?;
                let Backend::Audio(audio) = &backend else {
                    return src.error(
                        b.span(),
                        "backend.kind",
                        "teacher.recording needs kind = \"audio\"",
                    );
                };
                let file = path.parent().unwrap_or(Path::new(".")).join(rec.get_ref());
                let heard = crate::recording::listen(&file, audio).map_err(|message| {
                    MimicError::Config {
                        location: src.locate(rec.span().start),
                        key: "teacher.recording".into(),
                        message,
                    }
                })?;
                (heard.teacher.clone(), backend, Some(heard))
            }
        };
        let learner = match &raw.learner {
            Some(l) => Some(validate_learner(
                &src,
                l,
                teacher.order.len(),
                recording.is_some(),
            )?),
            None => None,
        };
        let run = validate_run(&src, raw.run.as_ref())?;
        let name = path
            .file_stem()
            .map_or_else(|| "run".to_string(), |s| s.to_string_lossy().into_owned());
        Ok(Self {
            path: path.to_path_buf(),
            name,
            source: text.to_string(),
            epsilon,
            time_scale_s,
            teacher,
            learner,
            run,
            backend,
            recording,
        })
    }

    /// Number of neurons (motifs).
    pub fn n(&self) -> usize {
        self.teacher.order.len()
    }
}

fn validate_order(
    src: &Source,
    key: &str,
    order: &Spanned<Vec<Spanned<i64>>>,
) -> Result<(Vec<usize>, Pathway)> {
    let values: Vec<i64> = order.get_ref().iter().map(|v| *v.get_ref()).collect();
    match Pathway::from_order(&values) {
        Ok(p) => Ok((
            values.iter().map(|&v| v as usize).collect(),
            p.require_hamiltonian().map_err(MimicError::from)?,
        )),
        Err(e) => {
            // Point at the offending entry when there is one.
            let span = match &e {
                wlc::WlcError::NeuronOutOfRange { neuron, .. } => order
                    .get_ref()
                    .iter()
                    .find(|v| v.get_ref() == neuron)
                    .map(|v| v.span()),
                wlc::WlcError::RepeatedNeuron { neuron, .. } => order
                    .get_ref()
                    .iter()
                    .filter(|v| *v.get_ref() == *neuron as i64)
                    .nth(1)
                    .map(|v| v.span()),
                _ => None,
            }
            .unwrap_or_else(|| order.span());
            src.error(
                span,
                key,
                format!("{e}; the order lists every motif 1..=n exactly once"),
            )
        }
    }
}

fn validate_teacher(src: &Source, raw: &Spanned<RawTeacher>) -> Result<TeacherConfig> {
    let t = raw.get_ref();
    let Some(order_raw) = &t.order else {
        return src.error(raw.span(), "teacher.order", "missing: the motif cycle, e.g. order = [1, 3, 2] (or give recording = \"file.wav\" instead)");
    };
    let (order, pathway) = validate_order(src, "teacher.order", order_raw)?;
    let n = order.len();
    let rhythm = match (&t.alpha, &t.durations_s) {
        (Some(_), Some(d)) => {
            return src.error(
                d.span(),
                "teacher.durations_s",
                "give exactly one of teacher.alpha and teacher.durations_s, not both",
            );
        }
        (None, None) => {
            return src.error(raw.span(), "teacher", "missing the rhythm: give exactly one of alpha = [...] (each in (0, 1)) or durations_s = [...] (seconds)");
        }
        (Some(alpha), None) => {
            let values = check_list(
                src,
                "teacher.alpha",
                alpha,
                n,
                |v| v > 0.0 && v < 1.0,
                "the open interval (0, 1)",
            )?;
            TeacherRhythm::Alpha(Couplings::teacher(values)?)
        }
        (None, Some(d)) => TeacherRhythm::Durations(check_list(
            src,
            "teacher.durations_s",
            d,
            n,
            |v| v > 0.0 && v.is_finite(),
            "a finite duration > 0 seconds",
        )?),
    };
    Ok(TeacherConfig {
        order,
        pathway,
        rhythm,
    })
}

/// Check a per-neuron list: length n and every entry allowed.
fn check_list(
    src: &Source,
    key: &str,
    list: &Spanned<Vec<Spanned<f64>>>,
    n: usize,
    ok: impl Fn(f64) -> bool,
    allowed: &str,
) -> Result<Vec<f64>> {
    let values = list.get_ref();
    if values.len() != n {
        return src.error(
            list.span(),
            key,
            format!(
                "has {} entries but the order has {n} motifs (one value per motif, motif 1 first)",
                values.len()
            ),
        );
    }
    for (j, v) in values.iter().enumerate() {
        if !ok(*v.get_ref()) {
            return src.error(
                v.span(),
                format!("{key}[{j}]"),
                format!("{} is out of range: allowed {allowed}", v.get_ref()),
            );
        }
    }
    Ok(values.iter().map(|v| *v.get_ref()).collect())
}

fn validate_learner(
    src: &Source,
    raw: &Spanned<RawLearner>,
    n: usize,
    from_recording: bool,
) -> Result<LearnerSection> {
    let l = raw.get_ref();
    let seed = match &l.seed {
        None => 0,
        Some(s) => {
            let v = *s.get_ref();
            if v < 0 {
                return src.error(
                    s.span(),
                    "learner.seed",
                    format!("{v} is out of range: allowed an integer ≥ 0"),
                );
            }
            v as u64
        }
    };
    let gamma0 = match &l.gamma0 {
        None => None,
        Some(g) => Some(check_list(
            src,
            "learner.gamma0",
            g,
            n,
            |v| v > 0.0 && v.is_finite(),
            "a finite value > 0 (≥ 1 is allowed)",
        )?),
    };
    let initial_order = match &l.initial_order {
        None => None,
        Some(o) => {
            let (order, _) = validate_order(src, "learner.initial_order", o)?;
            if order.len() != n {
                return src.error(
                    o.span(),
                    "learner.initial_order",
                    format!("has {} motifs but teacher.order has {n}", order.len()),
                );
            }
            Some(order)
        }
    };
    let observe = l.observe.as_ref().map(|o| o.get_ref().as_str());
    match (observe, from_recording) {
        (None | Some("state"), false) | (None | Some("recording"), true) => {}
        (Some("recording"), false) => {
            let span = l.observe.as_ref().map_or(raw.span(), |o| o.span());
            return src.error(
                span,
                "learner.observe",
                "\"recording\" needs teacher.recording = \"file.wav\"",
            );
        }
        (Some("state"), true) => {
            let span = l.observe.as_ref().map_or(raw.span(), |o| o.span());
            return src.error(
                span,
                "learner.observe",
                "a recorded teacher has no state to observe: allowed \"recording\"",
            );
        }
        (Some(other), _) => {
            let span = l.observe.as_ref().map_or(raw.span(), |o| o.span());
            return src.error(span, "learner.observe", format!("{other:?} is not available: allowed \"state\" (the teacher's activity x(t)) or \"recording\""));
        }
    }
    let sample_rate_hz = match &l.sample_rate_hz {
        None => DEFAULT_LEARNER_RATE_HZ,
        Some(r) => {
            let v = *r.get_ref();
            if !(v > 0.0 && v <= 1e6) {
                return src.error(
                    r.span(),
                    "learner.sample_rate_hz",
                    format!("{v} is out of range: allowed 0 < rate ≤ 1e6 Hz"),
                );
            }
            v
        }
    };
    let noise = match &l.noise {
        None => 0.0,
        Some(s) => {
            let v = *s.get_ref();
            if !(0.0..1.0).contains(&v) {
                return src.error(
                    s.span(),
                    "learner.noise",
                    format!("{v} is out of range: allowed 0 ≤ noise < 1 (standard deviation of x)"),
                );
            }
            v
        }
    };
    Ok(LearnerSection {
        seed,
        gamma0,
        initial_order,
        sample_rate_hz,
        noise,
    })
}

/// A scalar that must satisfy `ok`, with its default.
fn scalar(
    src: &Source,
    key: &str,
    v: &Option<Spanned<f64>>,
    default: f64,
    ok: impl Fn(f64) -> bool,
    allowed: &str,
) -> Result<f64> {
    match v {
        None => Ok(default),
        Some(s) => {
            let x = *s.get_ref();
            if ok(x) {
                Ok(x)
            } else {
                src.error(
                    s.span(),
                    key,
                    format!("{x} is out of range: allowed {allowed}"),
                )
            }
        }
    }
}

fn validate_backend(src: &Source, raw: &Spanned<RawBackend>, n: usize) -> Result<Backend> {
    let b = raw.get_ref();
    match b.kind.get_ref().as_str() {
        "none" => return Ok(Backend::None),
        "robot" => {}
        "audio" => return validate_audio(src, raw, n),
        other => {
            return src.error(
                b.kind.span(),
                "backend.kind",
                format!("{other:?} is not a backend: allowed \"robot\", \"audio\" or \"none\""),
            );
        }
    }
    if let Some(key) = table_foreign_key(b, &["speed_mps", "radius_m", "turn_rate_deg_s"]) {
        return src.error(
            raw.span(),
            "backend.motifs",
            format!(
                "{key} is not a robot motif key: allowed kind, speed_mps, radius_m, turn_rate_deg_s"
            ),
        );
    }
    let pos = |v: f64| v > 0.0 && v.is_finite();
    let defaults = motifs_robot::Platform::default();
    let platform = match &b.platform {
        None => defaults,
        Some(p) => {
            // Every platform quantity is a positive finite number, defaulting to the Pioneer's.
            let positive = |key: &str, v: &Option<Spanned<f64>>, default: f64, allowed: &str| {
                let key = format!("backend.platform.{key}");
                scalar(src, &key, v, default, pos, allowed)
            };
            use motifs_robot::units::{Meters, MetersPerSecond, RadiansPerSecond};
            motifs_robot::Platform {
                wheel_radius: Meters(positive(
                    "wheel_radius_m",
                    &p.wheel_radius_m,
                    defaults.wheel_radius.value(),
                    "a length > 0 m",
                )?),
                wheel_separation: Meters(positive(
                    "wheel_separation_m",
                    &p.wheel_separation_m,
                    defaults.wheel_separation.value(),
                    "a length > 0 m",
                )?),
                max_speed: MetersPerSecond(positive(
                    "max_speed_mps",
                    &p.max_speed_mps,
                    defaults.max_speed.value(),
                    "a speed > 0 m/s",
                )?),
                max_turn_rate: RadiansPerSecond(
                    positive(
                        "max_turn_rate_deg_s",
                        &p.max_turn_rate_deg_s,
                        defaults.max_turn_rate.value().to_degrees(),
                        "a rate > 0 °/s",
                    )?
                    .to_radians(),
                ),
            }
        }
    };
    let Some(table) = &b.motifs else {
        return src.error(
            raw.span(),
            "backend.motifs",
            format!("missing: a robot needs one [[backend.motifs]] entry per motif ({n})"),
        );
    };
    if table.get_ref().len() != n {
        return src.error(
            table.span(),
            "backend.motifs",
            format!(
                "has {} entries but the order has {n} motifs (one per motif, motif 1 first)",
                table.get_ref().len()
            ),
        );
    }
    let mut motifs = Vec::with_capacity(n);
    let mut kinds = Vec::with_capacity(n);
    for (j, m) in table.get_ref().iter().enumerate() {
        let m_ref = m.get_ref();
        let key = format!("backend.motifs[{j}]");
        let kind = match m_ref.kind.get_ref().as_str() {
            "straight" => motifs_robot::MotifKind::Straight,
            "left" => motifs_robot::MotifKind::Left,
            "right" => motifs_robot::MotifKind::Right,
            "spin" => motifs_robot::MotifKind::Spin,
            other => {
                return src.error(m_ref.kind.span(), format!("{key}.kind"), format!("{other:?} is not a motif: allowed \"straight\", \"left\", \"right\", \"spin\""));
            }
        };
        let speed = match kind {
            motifs_robot::MotifKind::Spin => match &m_ref.turn_rate_deg_s {
                Some(r) => r.get_ref().to_radians(),
                None => {
                    return src.error(
                        m.span(),
                        format!("{key}.turn_rate_deg_s"),
                        "missing: a spin needs turn_rate_deg_s (positive: left)",
                    );
                }
            },
            _ => match &m_ref.speed_mps {
                Some(v) => *v.get_ref(),
                None => {
                    return src.error(
                        m.span(),
                        format!("{key}.speed_mps"),
                        "missing: the motif's linear speed in m/s (negative: reverse)",
                    );
                }
            },
        };
        let radius = m_ref.radius_m.as_ref().map(|r| *r.get_ref());
        match motifs_robot::WheelCommand::new(kind, speed, radius, &platform) {
            Ok(c) => motifs.push(c),
            Err(e) => return src.error(m.span(), key, e.to_string()),
        }
        kinds.push(m_ref.kind.get_ref().clone());
    }
    let selection = match b.selection.as_ref().map(|s| s.get_ref().as_str()) {
        None | Some("argmax") => motifs_robot::Selection::Argmax,
        Some("blend") => motifs_robot::Selection::Blend,
        Some(other) => {
            let span = b.selection.as_ref().map_or(raw.span(), |s| s.span());
            return src.error(
                span,
                "backend.selection",
                format!(
                    "{other:?} is not a selection: allowed \"argmax\" (paper eq. 24) or \"blend\""
                ),
            );
        }
    };
    let pair = |key: &str,
                v: &Option<Spanned<Vec<Spanned<f64>>>>,
                len: usize,
                default: Vec<f64>|
     -> Result<Vec<f64>> {
        match v {
            None => Ok(default),
            Some(list) => {
                if list.get_ref().len() != len {
                    return src.error(
                        list.span(),
                        key,
                        format!(
                            "has {} entries: allowed exactly {len}",
                            list.get_ref().len()
                        ),
                    );
                }
                Ok(list.get_ref().iter().map(|x| *x.get_ref()).collect())
            }
        }
    };
    let arena = pair("backend.arena_m", &b.arena_m, 2, vec![8.0, 3.5])?;
    if !arena.iter().all(|&a| pos(a)) {
        return src.error(
            b.arena_m.as_ref().map_or(raw.span(), |a| a.span()),
            "backend.arena_m",
            "allowed two lengths > 0 m (width, height)",
        );
    }
    let start = pair(
        "backend.start",
        &b.start,
        3,
        vec![arena[0] / 2.0, arena[1] / 2.0, 0.0],
    )?;
    let nonneg = |v: f64| (0.0..1.0).contains(&v);
    Ok(Backend::Robot(Box::new(RobotBackend {
        platform,
        motifs,
        motif_kinds: kinds,
        selection,
        arena_m: [arena[0], arena[1]],
        start: [start[0], start[1], start[2]],
        control_rate_hz: scalar(
            src,
            "backend.control_rate_hz",
            &b.control_rate_hz,
            50.0,
            |v| v > 0.0 && v <= 1e4,
            "0 < rate ≤ 10000 Hz",
        )?,
        wheel_noise_mps: scalar(
            src,
            "backend.wheel_noise_mps",
            &b.wheel_noise_mps,
            0.0,
            nonneg,
            "0 ≤ noise < 1 m/s",
        )?,
        camera_rate_hz: scalar(
            src,
            "backend.camera_rate_hz",
            &b.camera_rate_hz,
            10.0,
            |v| v > 0.0 && v <= 1e3,
            "0 < rate ≤ 1000 Hz",
        )?,
        camera_noise_m: scalar(
            src,
            "backend.camera_noise_m",
            &b.camera_noise_m,
            0.0,
            nonneg,
            "0 ≤ noise < 1 m",
        )?,
        smoothing_s: scalar(
            src,
            "backend.smoothing_s",
            &b.smoothing_s,
            0.3,
            |v| v > 0.0 && v <= 60.0,
            "0 < half-window ≤ 60 s",
        )?,
    })))
}

/// The first motif key in the table that is set but not in `allowed` (the motif table is shared
/// by backends, so serde cannot reject another backend's keys by itself).
fn table_foreign_key(b: &RawBackend, allowed: &[&str]) -> Option<String> {
    let table = b.motifs.as_ref()?;
    for (j, m) in table.get_ref().iter().enumerate() {
        let m = m.get_ref();
        let set = [
            ("speed_mps", m.speed_mps.is_some()),
            ("radius_m", m.radius_m.is_some()),
            ("turn_rate_deg_s", m.turn_rate_deg_s.is_some()),
            ("hz", m.hz.is_some()),
            ("waveform", m.waveform.is_some()),
            ("harmonics", m.harmonics.is_some()),
            ("f0_hz", m.f0_hz.is_some()),
            ("vowel", m.vowel.is_some()),
            ("formants", m.formants.is_some()),
            ("decay_s", m.decay_s.is_some()),
            ("path", m.path.is_some()),
            ("stretch_s", m.stretch_s.is_some()),
        ];
        if let Some((k, _)) = set.iter().find(|(k, on)| *on && !allowed.contains(k)) {
            return Some(format!("backend.motifs[{j}].{k}"));
        }
    }
    None
}

/// The audio motif table and settings.
fn validate_audio(src: &Source, raw: &Spanned<RawBackend>, n: usize) -> Result<Backend> {
    use motifs_audio::{Gating, Sound, Waveform, wav::SampleFormat};
    let b = raw.get_ref();
    let rate = scalar(
        src,
        "backend.sample_rate_hz",
        &b.sample_rate_hz,
        44100.0,
        |v| (8000.0..=192000.0).contains(&v),
        "8000 ≤ rate ≤ 192000 Hz",
    )?;
    let nyquist = 0.5 * rate;
    let crossfade = scalar(
        src,
        "backend.crossfade_s",
        &b.crossfade_s,
        0.04,
        |v| v > 0.0 && v <= 1.0,
        "0 < crossfade ≤ 1 s",
    )?;
    let gating = match b.gating.as_ref().map(|g| g.get_ref().as_str()) {
        None | Some("argmax") => Gating::Argmax {
            crossfade_s: crossfade,
        },
        Some("amplitude") => Gating::Amplitude,
        Some(other) => {
            let span = b.gating.as_ref().map_or(raw.span(), |g| g.span());
            return src.error(span, "backend.gating", format!("{other:?} is not a gating: allowed \"argmax\" (with crossfade_s) or \"amplitude\" (∝ x_j)"));
        }
    };
    let wav_format = match b.wav_format.as_ref().map(|f| f.get_ref().as_str()) {
        None | Some("pcm16") => SampleFormat::Pcm16,
        Some("float32") => SampleFormat::Float32,
        Some(other) => {
            let span = b.wav_format.as_ref().map_or(raw.span(), |f| f.span());
            return src.error(
                span,
                "backend.wav_format",
                format!("{other:?} is not a format: allowed \"pcm16\" or \"float32\""),
            );
        }
    };
    if let Some(key) = table_foreign_key(
        b,
        &[
            "hz",
            "waveform",
            "harmonics",
            "f0_hz",
            "vowel",
            "formants",
            "decay_s",
            "path",
            "stretch_s",
        ],
    ) {
        return src.error(raw.span(), "backend.motifs", format!("{key} is not an audio motif key: allowed kind, hz, waveform, harmonics, f0_hz, vowel, formants, decay_s, path, stretch_s"));
    }
    let Some(table) = &b.motifs else {
        return src.error(
            raw.span(),
            "backend.motifs",
            format!("missing: audio needs one [[backend.motifs]] entry per motif ({n})"),
        );
    };
    if table.get_ref().len() != n {
        return src.error(
            table.span(),
            "backend.motifs",
            format!(
                "has {} entries but the order has {n} motifs (one per motif, motif 1 first)",
                table.get_ref().len()
            ),
        );
    }
    let audible = |v: f64| v > 0.0 && v < nyquist;
    let mut sounds = Vec::with_capacity(n);
    let mut kinds = Vec::with_capacity(n);
    for (j, m) in table.get_ref().iter().enumerate() {
        let m_ref = m.get_ref();
        let key = format!("backend.motifs[{j}]");
        let need = |v: &Option<Spanned<f64>>, name: &str| -> Result<f64> {
            match v {
                Some(x) => {
                    let val = *x.get_ref();
                    if audible(val) {
                        Ok(val)
                    } else {
                        src.error(x.span(), format!("{key}.{name}"), format!("{val} is out of range: allowed 0 < Hz < {nyquist} (half the sample rate)"))
                    }
                }
                None => src.error(m.span(), format!("{key}.{name}"), "missing"),
            }
        };
        let sound = match m_ref.kind.get_ref().as_str() {
            "tone" => {
                let hz = need(&m_ref.hz, "hz")?;
                match &m_ref.harmonics {
                    Some(h) => Sound::Tone {
                        hz,
                        partials: h.get_ref().iter().map(|v| *v.get_ref()).collect(),
                    },
                    None => {
                        let waveform = match m_ref.waveform.as_ref().map(|w| w.get_ref().as_str()) {
                            None | Some("sine") => Waveform::Sine,
                            Some("square") => Waveform::Square,
                            Some("saw") => Waveform::Saw,
                            Some("triangle") => Waveform::Triangle,
                            Some(other) => {
                                let span = m_ref.waveform.as_ref().map_or(m.span(), |w| w.span());
                                return src.error(span, format!("{key}.waveform"), format!("{other:?} is not a waveform: allowed sine, square, saw, triangle"));
                            }
                        };
                        Sound::tone(hz, waveform, nyquist)
                    }
                }
            }
            "vowel" => {
                let f0_hz = need(&m_ref.f0_hz, "f0_hz")?;
                let formants = match (
                    &m_ref.formants,
                    m_ref.vowel.as_ref().map(|v| v.get_ref().as_str()),
                ) {
                    (Some(f), _) => f
                        .get_ref()
                        .iter()
                        .map(|p| (p.get_ref()[0], p.get_ref()[1]))
                        .collect(),
                    // Peterson & Barney (1952) adult male formants F1, F2, F3 with 80–120 Hz bandwidths.
                    (None, Some("a")) => vec![(730.0, 90.0), (1090.0, 110.0), (2440.0, 120.0)],
                    (None, Some("e")) => vec![(530.0, 80.0), (1840.0, 100.0), (2480.0, 120.0)],
                    (None, Some("i")) => vec![(270.0, 60.0), (2290.0, 100.0), (3010.0, 120.0)],
                    (None, Some("o")) => vec![(570.0, 80.0), (840.0, 100.0), (2410.0, 120.0)],
                    (None, Some("u")) => vec![(300.0, 60.0), (870.0, 100.0), (2240.0, 120.0)],
                    (None, Some(other)) => {
                        let span = m_ref.vowel.as_ref().map_or(m.span(), |v| v.span());
                        return src.error(span, format!("{key}.vowel"), format!("{other:?} is not a vowel: allowed a, e, i, o, u (or give formants = [[hz, bandwidth], …])"));
                    }
                    (None, None) => {
                        return src.error(
                            m.span(),
                            format!("{key}.vowel"),
                            "missing: give vowel = \"a\" … or formants = [[hz, bandwidth], …]",
                        );
                    }
                };
                Sound::Vowel { f0_hz, formants }
            }
            "noise" => Sound::Noise {
                decay_s: scalar(
                    src,
                    &format!("{key}.decay_s"),
                    &m_ref.decay_s,
                    0.0,
                    |v| (0.0..=10.0).contains(&v),
                    "0 ≤ decay ≤ 10 s (0: steady)",
                )?,
            },
            "clip" => {
                let Some(p) = &m_ref.path else {
                    return src.error(
                        m.span(),
                        format!("{key}.path"),
                        "missing: the WAV file the motif plays",
                    );
                };
                let file = src
                    .path
                    .parent()
                    .unwrap_or(Path::new("."))
                    .join(p.get_ref());
                let audio = match motifs_audio::wav::read(&file) {
                    Ok(a) => a,
                    Err(e) => return src.error(p.span(), format!("{key}.path"), e.to_string()),
                };
                let stretch_s = m_ref.stretch_s.as_ref().map(|s| *s.get_ref());
                if let Some(s) = stretch_s.filter(|s| !(*s > 0.0 && s.is_finite())) {
                    return src.error(
                        m.span(),
                        format!("{key}.stretch_s"),
                        format!("{s} is out of range: allowed a duration > 0 s"),
                    );
                }
                Sound::Clip {
                    samples: audio.to_mono(),
                    sample_rate: audio.sample_rate as f64,
                    looped: stretch_s.is_none(),
                    stretch_s: stretch_s.unwrap_or(1.0),
                }
            }
            "straight" | "left" | "right" | "spin" => {
                return src.error(
                    m_ref.kind.span(),
                    format!("{key}.kind"),
                    format!(
                        "{:?} is a robot motif: allowed for audio tone, vowel, noise, clip",
                        m_ref.kind.get_ref()
                    ),
                );
            }
            other => {
                return src.error(
                    m_ref.kind.span(),
                    format!("{key}.kind"),
                    format!("{other:?} is not a sound: allowed tone, vowel, noise, clip"),
                );
            }
        };
        sounds.push(sound);
        kinds.push(m_ref.kind.get_ref().clone());
    }
    Ok(Backend::Audio(Box::new(AudioBackend {
        sounds,
        motif_kinds: kinds,
        gating,
        sample_rate_hz: rate,
        wav_format,
    })))
}

fn validate_run(src: &Source, raw: Option<&RawRun>) -> Result<RunConfig> {
    let Some(raw) = raw else {
        return Ok(RunConfig {
            periods: DEFAULT_PERIODS,
            out: None,
            sample_rate_hz: DEFAULT_SAMPLE_RATE_HZ,
        });
    };
    let periods = match &raw.periods {
        None => DEFAULT_PERIODS,
        Some(p) => {
            let v = *p.get_ref();
            if !(1..=100_000).contains(&v) {
                return src.error(
                    p.span(),
                    "run.periods",
                    format!("{v} is out of range: allowed an integer 1..=100000"),
                );
            }
            v as usize
        }
    };
    let sample_rate_hz = match &raw.sample_rate_hz {
        None => DEFAULT_SAMPLE_RATE_HZ,
        Some(r) => {
            let v = *r.get_ref();
            if !(v > 0.0 && v <= 1e6) {
                return src.error(
                    r.span(),
                    "run.sample_rate_hz",
                    format!("{v} is out of range: allowed 0 < rate ≤ 1e6 Hz"),
                );
            }
            v
        }
    };
    Ok(RunConfig {
        periods,
        out: raw.out.as_ref().map(|o| PathBuf::from(o.get_ref())),
        sample_rate_hz,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        Config::parse(Path::new("c.toml"), text)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn located_errors_name_key_value_and_range() {
        assert_eq!(
            err("[teacher]\norder = [1, 2, 2]\nalpha = [0.5, 0.5, 0.5]\n"),
            "c.toml:2:16: teacher.order: neuron 2 appears more than once (an order must be a permutation of 1..=3); the order lists every motif 1..=n exactly once"
        );
        assert!(
            err("[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5]\n")
                .starts_with("c.toml:3:9: teacher.alpha: has 2 entries")
        );
        assert!(
            err(
                "[network]\nepsilon = -1.0\n[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n"
            )
            .starts_with("c.toml:2:11: network.epsilon: -1 is out of range")
        );
        assert!(
            err("[teacher]\norder = [1, 2, 3]\nalpah = [0.5, 0.5, 0.5]\n")
                .contains("unknown field `alpah`")
        );
        assert!(err("[teacher]\norder = [1, 2, 3]\n").contains("give exactly one of alpha"));
        assert!(
            err("[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n[run]\nperiods = 0\n")
                .starts_with("c.toml:5:11: run.periods: 0 is out of range")
        );
        assert!(
            err("[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n[run]\nperiods = 2.5\n")
                .starts_with("c.toml:5:11:")
        );
    }

    #[test]
    fn defaults_apply() {
        // Integers are accepted where seconds are expected.
        let cfg = Config::parse(
            Path::new("dir/pair.toml"),
            "[teacher]\norder = [1, 2, 3]\ndurations_s = [1, 2, 3]\n",
        )
        .unwrap();
        assert_eq!(
            cfg.teacher.rhythm,
            TeacherRhythm::Durations(vec![1.0, 2.0, 3.0])
        );
        assert_eq!(cfg.name, "pair");
        assert_eq!(cfg.epsilon, DEFAULT_EPSILON);
        assert_eq!(cfg.run.periods, DEFAULT_PERIODS);
    }
}
