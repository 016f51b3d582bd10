//! The TOML config of a teacher/learner pair: the generic sections (`[network]`, `[teacher]`,
//! `[learner]`, `[run]`) parsed with serde and validated into domain types, and `[backend]`
//! handed to the plug-in of its `kind`. Every error names the file, line, column and key (see
//! `configs/README.md`). Parsing reads the config (and a backend's own files, e.g. clips) and
//! nothing else: a recorded teacher is listened to when the run starts ([`Config::prepare`]).

mod sections;

use crate::error::{MimicError, Result};
use crate::registry::Registry;
use engine::config::{BackendTable, Location, Source};
use engine::plugin::{Backend, Recognised};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::Spanned;
use wlc::{Couplings, Pathway};

pub use sections::{
    DEFAULT_EPSILON, DEFAULT_LEARNER_RATE_HZ, DEFAULT_PERIODS, DEFAULT_SAMPLE_RATE_HZ,
    DEFAULT_TIME_SCALE_S, GAMMA0_RANGE,
};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    network: Option<sections::RawNetwork>,
    teacher: Spanned<sections::RawTeacher>,
    learner: Option<Spanned<sections::RawLearner>>,
    run: Option<sections::RawRun>,
    backend: Option<Spanned<RawBackendKind>>,
}

/// Only `kind` is read here; the rest of `[backend]` belongs to the plug-in.
#[derive(Debug, Deserialize)]
struct RawBackendKind {
    kind: Spanned<String>,
}

/// What each generic key allows, for the messages of type errors.
const HINTS: &[(&str, &str)] = &[
    (
        "network",
        "[network] with epsilon, time_scale_s, integration",
    ),
    ("network.epsilon", "1e-12 ≤ ε < 0.5"),
    ("network.time_scale_s", "seconds per model time unit > 0"),
    (
        "network.integration",
        "\"full\", \"active-set\" or \"auto\" (a string)",
    ),
    (
        "teacher",
        "[teacher] with order and alpha or durations_s, or recording, or activity, or path, or live",
    ),
    (
        "teacher.order",
        "the motifs 1..=n in cycle order, e.g. [1, 3, 2]",
    ),
    ("teacher.alpha", "one number in (0, 1) per motif"),
    ("teacher.durations_s", "one duration > 0 s per motif"),
    ("teacher.recording", "a file name"),
    ("teacher.activity", "a CSV file name (header t,x1,…,xn)"),
    (
        "teacher.path",
        "a CSV file name (header t,x,y or t,x,y,heading)",
    ),
    (
        "teacher.live",
        "\"poses\", \"pcm\" or \"activity\" (what `mimic live` reads on standard input)",
    ),
    ("teacher.pcm_rate_hz", "1000 ≤ rate ≤ 192000 Hz"),
    ("teacher.motifs", "3..=100000"),
    ("teacher.gap_s", "0 < gap ≤ 3600 s"),
    (
        "learner",
        "[learner] with seed, gamma0, initial_order, observe, sample_rate_hz, noise",
    ),
    ("learner.seed", "≥ 0"),
    ("learner.gamma0", "one number > 0 per motif"),
    ("learner.initial_order", "a permutation of 1..=n"),
    (
        "learner.observe",
        "\"state\", \"behaviour\" or \"recording\"",
    ),
    ("learner.sample_rate_hz", "0 < rate ≤ 1e6 Hz"),
    ("learner.noise", "0 ≤ noise < 1"),
    ("run", "[run] with periods, sample_rate_hz, out"),
    ("run.periods", "1..=100000"),
    ("run.sample_rate_hz", "0 < rate ≤ 1e6 Hz"),
    ("run.out", "a folder name"),
    ("backend", "[backend] with kind and the kind's keys"),
];

/// How the teacher's rhythm is given.
#[derive(Debug, Clone, PartialEq)]
pub enum TeacherRhythm {
    /// Couplings α per neuron (`teacher.alpha`).
    Alpha(Couplings),
    /// Target on-times in seconds per neuron (`teacher.durations_s`), calibrated at run time.
    Durations(Vec<f64>),
}

/// The most motifs a config (or a sweep's teacher, or `mimic durations`) may have.
pub const MAX_MOTIFS: usize = 2000;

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

/// Where the teacher comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum TeacherInput {
    /// Order and rhythm given in the config.
    Given(TeacherConfig),
    /// `teacher.recording`: heard when the run starts.
    Recording {
        /// The file, relative to the working directory.
        file: PathBuf,
        /// Where the config names it.
        location: Location,
        /// The key that names it: `teacher.recording` (a sound) or `teacher.path` (a path).
        key: &'static str,
    },
    /// `teacher.live`: a stream read by `mimic live` as it comes.
    Live(LiveInput),
    /// `teacher.activity`: an activity x(t) recorded elsewhere, read when the run starts.
    Activity {
        /// The CSV, relative to the working directory.
        file: PathBuf,
        /// Where the config names it.
        location: Location,
        /// Its activity columns (from the header).
        n: usize,
    },
}

/// What `mimic live` reads: `teacher.live` and its keys.
#[derive(Debug, Clone, PartialEq)]
pub struct LiveInput {
    /// `poses`, `pcm` or `activity`.
    pub kind: String,
    /// `teacher.pcm_rate_hz` (pcm only; default 16000).
    pub pcm_rate_hz: Option<f64>,
    /// `teacher.motifs` (activity without a backend).
    pub motifs: Option<usize>,
    /// `teacher.gap_s`: no observation for this long is a gap (default 1 s).
    pub gap_s: f64,
    /// Where the config names it.
    pub location: Location,
}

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
    /// `observe = "behaviour"`: the learner watches what the backend shows of a simulated
    /// teacher (the camera's view of a robot, the sound), recognised back into motifs.
    pub behaviour: bool,
}

impl LearnerSection {
    /// γ0: as given, else drawn uniformly from [`GAMMA0_RANGE`] with the learner's seed.
    ///
    /// ```
    /// let cfg = mimic::config::Config::parse("p.toml".as_ref(),
    ///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n[learner]\nseed = 4\n").unwrap();
    /// let g = cfg.learner.unwrap().gamma0(3);
    /// assert!(g.iter().all(|v| (0.05..2.5).contains(v)));
    /// ```
    pub fn gamma0(&self, n: usize) -> Vec<f64> {
        use rand::{RngExt, SeedableRng};
        self.gamma0.clone().unwrap_or_else(|| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
            (0..n)
                .map(|_| rng.random_range(GAMMA0_RANGE.0..GAMMA0_RANGE.1))
                .collect()
        })
    }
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

/// The `[backend]` of a config: its kind and the plug-in's validated parameters.
#[derive(Debug, Clone)]
pub struct BackendChoice {
    /// `backend.kind`.
    pub kind: String,
    /// The plug-in's parameters.
    pub backend: Arc<dyn Backend>,
}

/// A whole validated config.
#[derive(Debug, Clone)]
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
    /// How a simulated teacher network is integrated (`[network] integration`, default
    /// `"full"`).
    pub integration: wlc::Integration,
    /// The teacher.
    pub teacher: TeacherInput,
    /// The learner, when the config has one.
    pub learner: Option<LearnerSection>,
    /// The run.
    pub run: RunConfig,
    /// The motif backend (`None` for `kind = "none"` or no `[backend]`).
    pub backend: Option<BackendChoice>,
}

/// A config ready to run: the teacher known (heard, for a recording).
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The teacher's order and rhythm.
    pub teacher: TeacherConfig,
    /// What was heard in `teacher.recording`.
    pub heard: Option<Recognised>,
}

impl Prepared {
    /// The teacher a recording shows: its order, and a rhythm of its durations to calibrate to.
    ///
    /// # Errors
    /// An order that is not one cycle through every motif, in words.
    pub fn of_heard(heard: Recognised) -> std::result::Result<Self, String> {
        // The re-made teacher starts where the take starts, so that it plays (or drives) in
        // step with the recording rather than from another point of the same cycle: its order
        // from the motif on at the take's start — the first segment's, or, when the take opens
        // with more than half of the motif before it in the cycle that was not segmented (a
        // motif under way when the take began), that motif.
        let mut cycle = heard.order.clone();
        if let Some(first) = heard.segments.first()
            && let Some(k) = cycle.iter().position(|&m| m == first.motif + 1)
        {
            let n = cycle.len();
            let before = (k + n - 1) % n;
            let late = heard
                .durations_s
                .get(cycle[before] - 1)
                .is_some_and(|&d| first.start_s > 0.5 * d);
            cycle.rotate_left(if late { before } else { k });
        }
        let order: Vec<i64> = cycle.iter().map(|&j| j as i64).collect();
        let pathway = Pathway::from_order(&order).map_err(|e| e.to_string())?;
        Ok(Prepared {
            teacher: TeacherConfig {
                order: cycle,
                pathway,
                rhythm: TeacherRhythm::Durations(heard.durations_s.clone()),
            },
            heard: Some(heard),
        })
    }
}

impl Config {
    /// The files a run of this config reads: the config itself and the teacher's file (a
    /// recording, a path or an activity), so that no run writes over what it reads.
    ///
    /// ```
    /// let cfg = mimic::config::Config::parse(std::path::Path::new("pair.toml"),
    ///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n").unwrap();
    /// assert_eq!(cfg.inputs(), vec![std::path::Path::new("pair.toml")]);
    /// ```
    pub fn inputs(&self) -> Vec<&Path> {
        let mut out = vec![self.path.as_path()];
        match &self.teacher {
            TeacherInput::Recording { file, .. } | TeacherInput::Activity { file, .. } => {
                out.push(file);
            }
            TeacherInput::Given(_) | TeacherInput::Live(_) => {}
        }
        out
    }

    /// Read and validate a config file with the default plug-ins.
    ///
    /// # Errors
    /// [`MimicError::Read`] when the file cannot be read, [`MimicError::Syntax`] for TOML or
    /// schema errors (types, unknown keys), [`MimicError::Config`] for values out of range.
    pub fn load(path: &Path) -> Result<Self> {
        Self::load_with(path, &Registry::default())
    }

    /// [`Config::load`] with the plug-ins of `registry`.
    ///
    /// # Errors
    /// As [`Config::load`].
    pub fn load_with(path: &Path, registry: &Registry) -> Result<Self> {
        let text = engine::input::read_text(path, engine::input::CONFIG_BYTES).map_err(|why| {
            MimicError::Read {
                path: path.to_path_buf(),
                source: std::io::Error::other(why),
            }
        })?;
        Self::parse_with(path, &text, registry)
    }

    /// Validate config text with the default plug-ins; `path` is used in messages and for the
    /// default output name.
    ///
    /// ```
    /// let cfg = mimic::config::Config::parse(
    ///     std::path::Path::new("pair.toml"),
    ///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n",
    /// ).unwrap();
    /// assert_eq!(cfg.n(), 3);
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
        Self::parse_with(path, text, &Registry::default())
    }

    /// [`Config::parse`] with the plug-ins of `registry`.
    ///
    /// # Errors
    /// As [`Config::load`].
    pub fn parse_with(path: &Path, text: &str, registry: &Registry) -> Result<Self> {
        let src = Source::new(path, text);
        let raw: RawConfig = toml::from_str(text).map_err(|e| src.syntax_with(&e, HINTS))?;
        let (epsilon, time_scale_s, integration) = sections::network(&src, raw.network.as_ref())?;
        let sound = raw.teacher.get_ref().recording.as_ref();
        let path_csv = raw.teacher.get_ref().path.as_ref();
        let (recording, recording_key) = match (sound, path_csv) {
            (Some(r), _) => (Some(r), "teacher.recording"),
            (None, Some(p)) => (Some(p), "teacher.path"),
            (None, None) => (None, "teacher.recording"),
        };
        let activity = raw.teacher.get_ref().activity.as_ref();
        let live = raw.teacher.get_ref().live.as_ref();
        let teacher = match (recording, activity) {
            (None, None) if live.is_some() => {
                TeacherInput::Live(sections::live(&src, &raw.teacher, live.expect("checked"))?)
            }
            (None, None) => TeacherInput::Given(sections::teacher(&src, &raw.teacher)?),
            (Some(rec), _) => {
                sections::no_rhythm_with_recording(&src, &raw.teacher, rec, recording_key)?;
                TeacherInput::Recording {
                    file: src.resolve(rec.get_ref()),
                    location: src.locate(rec.span().start),
                    key: recording_key,
                }
            }
            (None, Some(act)) => {
                sections::no_rhythm_with_recording(&src, &raw.teacher, act, "teacher.activity")?;
                let file = src.resolve(act.get_ref());
                let n = match crate::activity::motif_count(&file) {
                    Ok(n) => n,
                    Err(message) => {
                        return Ok(src.error(act.span(), "teacher.activity", message)?);
                    }
                };
                TeacherInput::Activity {
                    file,
                    location: src.locate(act.span().start),
                    n,
                }
            }
        };
        let given_n = match &teacher {
            TeacherInput::Given(t) => Some(t.order.len()),
            TeacherInput::Activity { n, .. } => Some(*n),
            TeacherInput::Live(l) => l.motifs,
            TeacherInput::Recording { .. } => None,
        };
        let backend = match &raw.backend {
            None => None,
            Some(b) => backend(&src, registry, b, given_n)?,
        };
        let n = match (&teacher, &backend) {
            (TeacherInput::Given(t), _) => t.order.len(),
            (TeacherInput::Activity { n, .. }, _) => *n,
            (TeacherInput::Live(l), b) => match (l.motifs, b, l.kind.as_str()) {
                (Some(m), _, _) => m,
                (None, Some(b), _) => b.backend.motif_count(),
                (None, None, kind) => {
                    let at = live.map_or(0..0, Spanned::span);
                    let need = if kind == "activity" {
                        "teacher.motifs = n (the activities per row), or a [backend]"
                    } else {
                        "a [backend] that reads it (poses: kind = \"robot\"; pcm: kind = \"audio\")"
                    };
                    return Ok(src.error(
                        at,
                        "teacher.live",
                        format!("live = {kind:?} needs {need}"),
                    )?);
                }
            },
            (TeacherInput::Recording { .. }, Some(b)) if registry.reads_recordings(&b.kind) => {
                b.backend.motif_count()
            }
            (TeacherInput::Recording { .. }, _) => {
                let rec = recording.map_or(0..0, Spanned::span);
                let readers = registry.recording_readers().join(", ");
                // A plug-in author's slip named for them: a kind that says it reads none.
                let why = raw.backend.as_ref().map_or(String::new(), |b| {
                    let kind = b.get_ref().kind.get_ref();
                    if registry.get(kind).is_some() {
                        format!(
                            "; kind {kind:?} reads none (its Plugin::reads_recordings() is false)"
                        )
                    } else {
                        String::new()
                    }
                });
                return Ok(src.error(
                    rec,
                    "backend",
                    format!("{recording_key} needs a [backend] whose kind can read recordings ({readers}), with the motifs to look or listen for{why}"),
                )?);
            }
        };
        // x0 = (1 − (n − 1)ε, ε, …, ε) must be a positive state.
        if n >= 2 && (n - 1) as f64 * epsilon >= 1.0 {
            let n_max = ((1.0 / epsilon) - 1e-12).floor() as usize + 1;
            let span = raw
                .network
                .as_ref()
                .and_then(|_| text.find("epsilon"))
                .map_or(raw.teacher.span(), |at| at..at + 7);
            return Ok(src.error(
                span,
                "network.epsilon",
                format!(
                    "{epsilon} allows at most n = {n_max} motifs (the first motif starts at 1 − (n − 1)ε, which must stay > 0), but there are {n}: a smaller epsilon, or fewer motifs"
                ),
            )?);
        }
        let learner = match &raw.learner {
            Some(l) => Some(sections::learner(
                &src,
                l,
                n,
                recording.is_some() || activity.is_some() || live.is_some(),
                backend
                    .as_ref()
                    .is_some_and(|b| b.backend.seen_behaviour().is_some()),
            )?),
            None => None,
        };
        let run = sections::run(&src, raw.run.as_ref())?;
        let name = path
            .file_stem()
            .map_or_else(|| "run".to_string(), |s| s.to_string_lossy().into_owned());
        Ok(Self {
            path: path.to_path_buf(),
            name,
            source: text.to_string(),
            epsilon,
            time_scale_s,
            integration,
            teacher,
            learner,
            run,
            backend,
        })
    }

    /// A config whose values cannot work together, blamed on `key` and located at the key's
    /// value in the file when the file writes it.
    ///
    /// ```
    /// let cfg = mimic::config::Config::parse(std::path::Path::new("pair.toml"),
    ///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n").unwrap();
    /// let e = cfg.infeasible("teacher.alpha", "too fast".into());
    /// assert_eq!(e.to_string(), "pair.toml:3:9: teacher.alpha: too fast");
    /// ```
    pub fn infeasible(&self, key: &'static str, message: String) -> MimicError {
        let src = Source::new(&self.path, &self.source);
        let at = engine::config::offset_of_key(&self.source, key).map(|offset| {
            let l = src.locate(offset);
            (l.line, l.column)
        });
        MimicError::Infeasible {
            file: self.path.clone(),
            at,
            key,
            message,
        }
    }

    /// The key the teacher's durations come from, in the user's words: `teacher.durations_s`,
    /// `teacher.alpha` (with the time scale), or the file they were read from
    /// (`teacher.recording`, `teacher.path`, `teacher.activity`), or `teacher.live`.
    ///
    /// ```
    /// let cfg = mimic::config::Config::parse(std::path::Path::new("pair.toml"),
    ///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n").unwrap();
    /// assert_eq!(cfg.rhythm_key(), "teacher.alpha");
    /// ```
    pub fn rhythm_key(&self) -> &'static str {
        match &self.teacher {
            TeacherInput::Given(TeacherConfig {
                rhythm: TeacherRhythm::Durations(_),
                ..
            }) => "teacher.durations_s",
            TeacherInput::Given(_) => "teacher.alpha",
            TeacherInput::Recording { key, .. } => key,
            TeacherInput::Activity { .. } => "teacher.activity",
            TeacherInput::Live(_) => "teacher.live",
        }
    }

    /// Number of neurons (motifs).
    pub fn n(&self) -> usize {
        match (&self.teacher, &self.backend) {
            (TeacherInput::Given(t), _) => t.order.len(),
            (TeacherInput::Activity { n, .. }, _) => *n,
            (TeacherInput::Live(l), b) => l
                .motifs
                .or(b.as_ref().map(|b| b.backend.motif_count()))
                .unwrap_or(0),
            (TeacherInput::Recording { .. }, Some(b)) => b.backend.motif_count(),
            (TeacherInput::Recording { .. }, None) => 0,
        }
    }

    /// The teacher's order and rhythm: as given, or heard in the recording (which is read
    /// now).
    ///
    /// # Errors
    /// A recording that cannot be read or holds no complete cycle, located at
    /// `teacher.recording`.
    pub fn prepare(&self) -> Result<Prepared> {
        match &self.teacher {
            TeacherInput::Given(t) => Ok(Prepared {
                teacher: t.clone(),
                heard: None,
            }),
            TeacherInput::Live(l) => Err(MimicError::Config {
                location: l.location.clone(),
                key: "teacher.live".into(),
                message: format!(
                    "a live teacher ({:?}) is read from standard input by `mimic live {}`, not run from a file",
                    l.kind,
                    self.path.display()
                ),
            }),
            TeacherInput::Activity { file, location, n } => {
                let located = |message: String| MimicError::Config {
                    location: location.clone(),
                    key: "teacher.activity".into(),
                    message,
                };
                let heard = crate::activity::read(file, *n).map_err(located)?;
                Prepared::of_heard(heard).map_err(located)
            }
            TeacherInput::Recording {
                file,
                location,
                key,
            } => {
                let located = |message: String| MimicError::Config {
                    location: location.clone(),
                    key: (*key).into(),
                    message,
                };
                // Checked once here for every backend: a FIFO would block its reader for
                // ever, a device stream without end.
                engine::input::check_file(file, engine::input::RECORDING_BYTES).map_err(located)?;
                let reader = self.backend.as_ref();
                let heard = match reader.and_then(|b| b.backend.read_recording(file)) {
                    Some(Ok(h)) => h,
                    Some(Err(message)) => return Err(located(message)),
                    None => {
                        let kind = reader.map_or("none", |b| b.kind.as_str());
                        return Err(located(format!(
                            "the backend kind {kind:?} reads no recordings (its Backend::read_recording returns None)"
                        )));
                    }
                };
                Prepared::of_heard(heard).map_err(located)
            }
        }
    }
}

/// `[backend]`: `none`, or the plug-in of its kind.
fn backend(
    src: &Source<'_>,
    registry: &Registry,
    raw: &Spanned<RawBackendKind>,
    motifs: Option<usize>,
) -> Result<Option<BackendChoice>> {
    let kind = raw.get_ref().kind.get_ref().as_str();
    let table = BackendTable {
        source: *src,
        motifs,
    };
    if kind == "none" {
        table.allow_keys("backend", &["kind"], "a key of kind \"none\"")?;
        return Ok(None);
    }
    let Some(plugin) = registry.get(kind) else {
        let mut kinds: Vec<String> = registry.kinds().iter().map(|k| format!("{k:?}")).collect();
        kinds.push("\"none\"".into());
        return Ok(src.error(
            raw.get_ref().kind.span(),
            "backend.kind",
            format!("{kind:?} is not a backend: allowed {}", kinds.join(", ")),
        )?);
    };
    let backend = plugin.configure(&table)?;
    Ok(Some(BackendChoice {
        kind: kind.to_string(),
        backend: Arc::from(backend),
    }))
}

#[cfg(test)]
mod tests;
