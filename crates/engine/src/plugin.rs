//! Motif backends as plug-ins: a kind that a config names in `[backend] kind = "…"`, its own
//! typed and checked parameters, the devices it puts on stage for a run, its output files, and
//! (optionally) reading a recording of its behaviour back into an activity.

use crate::config::{BackendTable, ConfigError};
use crate::output::{OutputDir, WriteError};
use std::fmt::Debug;
use std::path::{Path, PathBuf};
use wlc::{ActivityTrace, DynMotifs};

/// A backend kind: builds validated parameters from its `[backend]` table.
///
/// ```
/// use engine::plugin::{Backend, Plugin};
/// use engine::config::{BackendTable, Source};
/// # use engine::plugin::{RunFacts, Stage, StageSetup};
/// #[derive(Debug)]
/// struct Silent(usize);
/// # impl Backend for Silent {
/// #     fn motif_count(&self) -> usize { self.0 }
/// #     fn stage(&self, _: &StageSetup) -> Box<dyn Stage> { unimplemented!() }
/// # }
/// struct SilentPlugin;
/// impl Plugin for SilentPlugin {
///     fn kind(&self) -> &'static str { "silent" }
///     fn configure(&self, t: &BackendTable<'_>) -> Result<Box<dyn Backend>, engine::config::ConfigError> {
///         t.allow_keys("backend", &["kind"], "a silent key")?;
///         Ok(Box::new(Silent(t.motifs.unwrap_or(0))))
///     }
/// }
/// let text = "[backend]\nkind = \"silent\"\nvolume = 3\n";
/// let table = BackendTable { source: Source::new("c.toml".as_ref(), text), motifs: Some(3) };
/// let err = SilentPlugin.configure(&table).unwrap_err();
/// assert_eq!(err.to_string(), "c.toml:3:1: backend.volume: not a silent key: allowed kind");
/// ```
pub trait Plugin: Send + Sync {
    /// The `[backend] kind` it answers to.
    fn kind(&self) -> &'static str;

    /// Check the `[backend]` table and build the backend's typed parameters, with its own
    /// defaults and ranges; every error located (`file:line:col: key: …`).
    ///
    /// # Errors
    /// A key, value or table the backend cannot take.
    fn configure(&self, table: &BackendTable<'_>) -> Result<Box<dyn Backend>, ConfigError>;

    /// Whether its backends can read a recording of their behaviour back
    /// ([`Backend::read_recording`]), so that a config's teacher may be a recording. Default:
    /// false.
    fn reads_recordings(&self) -> bool {
        false
    }
}

/// A configured backend: validated parameters, ready to put devices on stage.
pub trait Backend: Debug + Send + Sync {
    /// Motifs in its table (one per neuron).
    fn motif_count(&self) -> usize;

    /// The devices of one run: the teacher's, and the learner's when `setup.learner`.
    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage>;

    /// Read a recording of this backend's behaviour (e.g. a WAV file) back into what was
    /// performed. Default: `None`, the backend cannot.
    fn read_recording(&self, file: &Path) -> Option<Result<HeardRecording, String>> {
        let _ = file;
        None
    }

    /// The file a teacher-only run (`mimic render`) writes that shows the teacher's behaviour
    /// as an observer sees it, for [`Backend::read_recording`] to recognise (the learner's
    /// `observe = "behaviour"`). Default: `None`, the behaviour cannot be seen back.
    fn seen_behaviour(&self) -> Option<&'static str> {
        None
    }

    /// A sensor for `mimic live`: what reads a live stream of this backend's behaviour.
    /// `input` is the config's `teacher.live` (e.g. `"poses"`, `"pcm"`), `pcm_rate_hz` its
    /// audio rate. Default: `None`, the backend reads no live stream of that kind.
    ///
    /// # Errors
    /// Motifs the sensor cannot recognise (in words).
    fn live_sensor(
        &self,
        input: &str,
        pcm_rate_hz: Option<f64>,
    ) -> Option<Result<Box<dyn crate::live::LiveSensor>, String>> {
        let _ = (input, pcm_rate_hz);
        None
    }

    /// A live device for `mimic drive`: turns the activity into the command a real device
    /// would be sent, tick by tick. Default: `None`, the backend has no live mode.
    fn live(&self) -> Option<Box<dyn LiveDevice>> {
        None
    }
}

/// What a backend sends a real device, one tick at a time (`mimic drive`).
pub trait LiveDevice {
    /// Ticks per second the device wants.
    fn rate_hz(&self) -> f64;

    /// The command for activity `x`: the JSON fields of one line, written after `"t"`, e.g.
    /// `{"linear_x": 0.1, "angular_z": 0.0, "motif": 3}`.
    fn command(&mut self, x: &[f64]) -> Fields;

    /// The command that stops the device, sent last (same fields).
    fn stop(&self) -> Fields;

    /// What a camera sees of the device as it is driven (`mimic drive --poses`). Default:
    /// `None`.
    fn camera(&self) -> Option<Box<dyn LiveCamera>> {
        None
    }
}

/// A camera on a live device: fed the activity every control tick, it answers with what it
/// sees at its own frames (the JSON fields of one line after `"t"`), `None` between frames.
pub trait LiveCamera {
    /// The activity `x` at `t_s`.
    fn see(&mut self, x: &[f64], t_s: f64) -> Option<Fields>;
}

/// The fields of one JSON line of a live device (`mimic drive` writes `"t"` first, then
/// these in their order).
///
/// ```
/// let mut f = engine::plugin::Fields::new();
/// f.insert("linear_x".into(), 0.1.into());
/// f.insert("motif".into(), serde_json::Value::Null);
/// assert_eq!(serde_json::to_string(&f).unwrap(), r#"{"linear_x":0.1,"motif":null}"#);
/// ```
pub type Fields = serde_json::Map<String, serde_json::Value>;

/// What a stage is set up for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageSetup {
    /// A learner's device is wanted beside the teacher's.
    pub learner: bool,
    /// The run's seed, for the devices' own noise.
    pub seed: u64,
}

/// The facts of a finished run a backend may need for its outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFacts {
    /// The teacher's period, s.
    pub period_s: f64,
    /// Teacher periods run.
    pub periods: usize,
    /// The run's seed.
    pub seed: u64,
    /// The teacher's on-time per motif, s.
    pub teacher_durations_s: Vec<f64>,
    /// The teacher's first motif (0-based).
    pub first_motif: usize,
    /// When the learner judged itself converged, s.
    pub learner_converged_at_s: Option<f64>,
    /// Where the teacher was re-made from, when it was (a recording, or what a camera saw of
    /// a simulated teacher): the network the run plays is the one heard, not a configured one,
    /// and a backend's pictures say so.
    pub remade_from: Option<String>,
}

/// What a backend adds to a run's summary: its section of `summary.json` and the rows it wants
/// in the table of `report.html`.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// The key in `summary.json` (e.g. `metric`, `audio`).
    pub key: &'static str,
    /// Its value.
    pub value: serde_json::Value,
    /// (label, value) rows for the report's table.
    pub report: Vec<(String, String)>,
}

/// The devices of one run.
pub trait Stage {
    /// The teacher's device, and the learner's when the stage was set up with one.
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>);

    /// Write the backend's own files into `out` and return its section of `summary.json`.
    ///
    /// # Errors
    /// A file that cannot be written.
    fn finish(
        self: Box<Self>,
        facts: &RunFacts,
        out: &mut OutputDir,
    ) -> Result<Option<Section>, WriteError>;
}

/// How a learner learns from a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Listening {
    /// The recording carries a WLC activity: the learner observes the estimate x̂(t) itself.
    Activity,
    /// Switches too abrupt for the learning rule: segmented, a WLC teacher is calibrated to
    /// the order and durations, and the learner observes that teacher.
    Segmentation,
}

/// One motif's stretch of a recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeardSegment {
    /// Motif, 0-based.
    pub motif: usize,
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// What a backend recognised in a recording of its behaviour.
#[derive(Debug, Clone, PartialEq)]
pub struct HeardRecording {
    /// The file.
    pub file: PathBuf,
    /// The cycle heard, 1-based, written from the lowest motif.
    pub order: Vec<usize>,
    /// On-time per motif (motif 1 first), s: the median over the cycles kept where `rhythm`
    /// is given; otherwise what the backend estimates (a path: the median per position of its
    /// cycle).
    pub durations_s: Vec<f64>,
    /// The take's rhythm: cycles set aside, out-of-cycle hand-overs, spreads, tempo drift
    /// (`None` where the backend segments otherwise).
    pub rhythm: Option<crate::rhythm::Rhythm>,
    /// The activity estimate x̂(t), one frame each `1 / frame_rate_hz` s.
    pub trace: ActivityTrace,
    /// Frames per second of `trace`.
    pub frame_rate_hz: f64,
    /// The segmentation into motifs.
    pub segments: Vec<HeardSegment>,
    /// Median glide between motifs, s.
    pub glide_s: f64,
    /// Which way the learner learns from it.
    pub listening: Listening,
    /// Why that way, in words.
    pub why: String,
    /// The recording's sample rate, Hz.
    pub sample_rate_hz: u32,
    /// Groups of motifs (0-based) that look or sound alike and cannot be told apart in a
    /// recording (a path's straights); empty when every motif is told apart.
    pub look_alike: Vec<Vec<usize>>,
    /// A picture of the recognition (SVG): the segmentation over what it was read from (a
    /// spectrogram, a path's turn rate), written as `seen.svg`.
    pub picture: Option<String>,
}
