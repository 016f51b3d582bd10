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
    /// ([`Backend::read_recording`]), so that a config's teacher may be a recording. Asked of
    /// the kind, not of a configured backend, because a config with a recorded teacher is
    /// checked against the kind before its motif count is known (it then comes from the
    /// backend's table, not from an order); the registry lists such kinds in messages.
    /// Default: false.
    fn reads_recordings(&self) -> bool {
        false
    }
}

/// A configured backend: validated parameters, ready to put devices on stage. (The trait is
/// named for what a config's `[backend]` table becomes: the type implementing it is usually
/// the backend's parameters, e.g. `MidiConfig`; its devices are built per run by
/// [`Backend::stage`].)
pub trait Backend: Debug + Send + Sync {
    /// Motifs in its table (one per neuron).
    fn motif_count(&self) -> usize;

    /// The devices of one run: the teacher's, and the learner's when `setup.learner`.
    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage>;

    /// Read a recording of this backend's behaviour (e.g. a WAV file) back into what was
    /// performed: usually its [`Segment`]s, then [`Recognised::of_segments`]. The engine has
    /// checked `file` first (a regular file of at most [`crate::input::RECORDING_BYTES`]).
    /// A backend that implements it returns `true` from [`Plugin::reads_recordings`] too, or
    /// no config can name a recording of its kind (the conformance suite checks the pair).
    /// Default: `None`, the backend cannot.
    fn read_recording(&self, file: &Path) -> Option<Result<Recognised, String>> {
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

/// The devices of one run, checked against it before anything runs (what `mimic check`
/// and `mimic run` both call): the backend and every device it puts on stage have the run's
/// `n` motifs and a usable rate, and there is a learner's device exactly when one is asked
/// for.
///
/// # Errors
/// The first disagreement, in words that name the method that answered wrongly.
pub fn stage_checked(
    backend: &dyn Backend,
    setup: &StageSetup,
    n: usize,
) -> Result<Box<dyn Stage>, String> {
    if backend.motif_count() != n {
        return Err(format!(
            "Backend::motif_count() is {} but the run has {n} motifs",
            backend.motif_count()
        ));
    }
    let mut stage = backend.stage(setup);
    let (teacher, learner) = stage.devices();
    let check = |role: &str, device: &dyn DynMotifs| {
        let rate = device.sample_rate_hz();
        if device.motif_count() != n {
            Err(format!(
                "the {role}'s device has {} motifs (its motif_count()) but the run has {n}",
                device.motif_count()
            ))
        } else if !(rate > 0.0 && rate.is_finite()) {
            Err(format!(
                "the {role}'s device wants {rate} ticks a second (its sample_rate_hz()): allowed a finite rate > 0"
            ))
        } else {
            Ok(())
        }
    };
    check("teacher", teacher)?;
    match (learner, setup.learner) {
        (Some(l), true) => check("learner", l)?,
        (None, false) => {}
        (Some(_), false) => {
            return Err(
                "Stage::devices gave a learner's device to a stage set up without a learner".into(),
            );
        }
        (None, true) => {
            return Err(
                "Stage::devices gave no learner's device to a stage set up with a learner".into(),
            );
        }
    }
    Ok(stage)
}

/// What a backend adds to a run's summary: its section of `summary.json`, the rows it wants
/// in the table of `report.html`, and the captions of its pictures there.
///
/// ```
/// let s = engine::plugin::Section::new("midi", serde_json::json!({"notes": 12}))
///     .row("notes played", "12")
///     .caption("roll.svg", "The teacher's notes as a piano roll.");
/// assert_eq!(s.report, [("notes played".to_string(), "12".to_string())]);
/// assert_eq!(s.caption_of("roll.svg"), Some("The teacher's notes as a piano roll."));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Section {
    /// The key in `summary.json` (e.g. `metric`, `audio`).
    pub key: &'static str,
    /// Its value.
    pub value: serde_json::Value,
    /// (label, value) rows for the report's table.
    pub report: Vec<(String, String)>,
    /// (file, caption) of the pictures the backend wrote: each `.svg` written in
    /// [`Stage::finish`] is shown in `report.html`, under its caption (none when not given).
    /// Captions may set names as code in backticks and subscripts as `T_j`.
    pub captions: Vec<(String, String)>,
}

impl Section {
    /// The section `key` of `summary.json` holding `value`, without report rows or captions.
    pub fn new(key: &'static str, value: serde_json::Value) -> Self {
        Self {
            key,
            value,
            report: Vec::new(),
            captions: Vec::new(),
        }
    }

    /// A (label, value) row of the report's table.
    #[must_use]
    pub fn row(mut self, label: impl Into<String>, value: impl Into<String>) -> Self {
        self.report.push((label.into(), value.into()));
        self
    }

    /// The caption of the picture `file` in the report.
    #[must_use]
    pub fn caption(mut self, file: impl Into<String>, text: impl Into<String>) -> Self {
        self.captions.push((file.into(), text.into()));
        self
    }

    /// The caption given for `file`.
    pub fn caption_of(&self, file: &str) -> Option<&str> {
        self.captions
            .iter()
            .find(|(f, _)| f == file)
            .map(|(_, c)| c.as_str())
    }
}

/// The devices of one run.
pub trait Stage {
    /// The teacher's device, and the learner's when the stage was set up with one.
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>);

    /// Write the backend's own files into `out` and return its section of `summary.json`.
    /// Every `.svg` written here is shown in `report.html` (captioned by
    /// [`Section::caption`]), every `.wav` gets a player; the engine writes the generic files
    /// (activity, learning, network) and `summary.json` after this.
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

/// One motif's stretch of a recording: the unit every backend's recognition produces and
/// [`Recognised::of_segments`] turns into a cycle and durations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Motif, 0-based (its row in `[[backend.motifs]]`).
    pub motif: usize,
    /// Start, s from the recording's start.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// The name [`Segment`] had before 0.2.
#[deprecated(since = "0.2.0", note = "renamed `engine::plugin::Segment`")]
pub type HeardSegment = Segment;

/// The name [`Recognised`] had before 0.2.
#[deprecated(since = "0.2.0", note = "renamed `engine::plugin::Recognised`")]
pub type HeardRecording = Recognised;

/// What a backend recognised in a recording of its behaviour (a WAV file, a path, a MIDI
/// file): the motifs in time, the cycle they follow and its durations, and how the learner is
/// to learn from it. Built with [`Recognised::of_segments`] (the usual way: the engine finds
/// the cycle and robust durations) or [`Recognised::new`] (a backend that finds its cycle its
/// own way), then the builder methods; read through its fields.
///
/// ```
/// use engine::plugin::{Listening, Recognised, Segment};
/// // Motifs 1 → 3 → 2, 0.5 s each, for four cycles.
/// let segments: Vec<Segment> = (0..12)
///     .map(|k| Segment { motif: [0, 2, 1][k % 3], start_s: 0.5 * k as f64, end_s: 0.5 * (k + 1) as f64 })
///     .collect();
/// let heard = Recognised::of_segments("take.mid", segments, 3)?
///     .why("note-on/note-off events of a MIDI file")
///     .rate_hz(480.0);
/// assert_eq!(heard.order, vec![1, 3, 2]);
/// assert_eq!(heard.durations_s, vec![0.5, 0.5, 0.5]);
/// assert_eq!(heard.listening, Listening::Segmentation);
/// # Ok::<(), String>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Recognised {
    /// The file.
    pub file: PathBuf,
    /// The cycle recognised, 1-based, written from the lowest motif.
    pub order: Vec<usize>,
    /// On-time per motif (motif 1 first), s: the median over the cycles kept where `rhythm`
    /// is given; otherwise what the backend estimates.
    pub durations_s: Vec<f64>,
    /// The take's rhythm: cycles set aside, out-of-cycle hand-overs, spreads, tempo drift
    /// (`None` where the backend finds its cycle otherwise).
    pub rhythm: Option<crate::rhythm::Rhythm>,
    /// The segmentation into motifs.
    pub segments: Vec<Segment>,
    /// Which way the learner learns from it: [`Listening::Segmentation`] unless
    /// [`Recognised::observed`] gave an activity to watch.
    pub listening: Listening,
    /// With [`Listening::Activity`]: the activity estimate x̂(t) the learner watches, one
    /// frame each `1 / frame_rate_hz` s (empty otherwise).
    pub trace: ActivityTrace,
    /// Frames per second of `trace` (0 without one).
    pub frame_rate_hz: f64,
    /// The median glide between motifs, s (0 where motifs switch at once, or unmeasured).
    pub glide_s: f64,
    /// Why the learner learns that way, in words (for `summary.json` and the report).
    pub why: String,
    /// The rate of what the file holds, per second (audio samples, a path's rows), for the
    /// summary; `None` for a file of events (MIDI).
    pub source_rate_hz: Option<f64>,
    /// Groups of motifs (0-based) that look or sound alike and cannot be told apart in a
    /// recording (a path's straights); empty when every motif is told apart.
    pub look_alike: Vec<Vec<usize>>,
    /// A picture of the recognition (SVG, written as `seen.svg`): the segmentation over what
    /// it was read from (a spectrogram, a path's turn rate, a piano roll).
    pub picture: Option<String>,
    /// The caption of `picture` in the report (the report's own words when `None`).
    pub picture_caption: Option<String>,
}

impl Recognised {
    /// A recognition whose cycle and durations the backend found itself: `order` 1-based,
    /// `durations_s` per motif (motif 1 first).
    ///
    /// ```
    /// let r = engine::plugin::Recognised::new("path.csv", vec![1, 2, 3], vec![2.0, 1.0, 3.0], vec![]);
    /// assert_eq!(r.source_rate_hz, None);
    /// ```
    pub fn new(
        file: impl Into<PathBuf>,
        order: Vec<usize>,
        durations_s: Vec<f64>,
        segments: Vec<Segment>,
    ) -> Self {
        Self {
            file: file.into(),
            order,
            durations_s,
            rhythm: None,
            segments,
            listening: Listening::Segmentation,
            trace: ActivityTrace::default(),
            frame_rate_hz: 0.0,
            glide_s: 0.0,
            why: String::from("segmented; a WLC teacher is calibrated to the order and durations"),
            source_rate_hz: None,
            look_alike: Vec::new(),
            picture: None,
            picture_caption: None,
        }
    }

    /// The cycle and durations of `segments` (time order, motifs 0-based, `n` in the table):
    /// the engine's robust reading ([`crate::rhythm`]: the order most hand-overs follow,
    /// durations the medians over the cycles that fit, a skipped, swapped or held motif set
    /// aside). The first and last segments are taken as cut by the take's ends.
    ///
    /// # Errors
    /// A motif never seen, fewer than two complete cycles, hand-overs that follow no single
    /// cycle through every motif; in words (the caller adds the file's name).
    pub fn of_segments(
        file: impl Into<PathBuf>,
        segments: Vec<Segment>,
        n: usize,
    ) -> Result<Self, String> {
        if let Some(m) = (0..n).find(|&m| !segments.iter().any(|s| s.motif == m)) {
            return Err(format!(
                "motif {} is never found in it: a recording must show every motif",
                m + 1
            ));
        }
        let cycles = segments.len().saturating_sub(2) / n.max(1);
        if cycles < 2 {
            return Err(format!(
                "shows {cycles} complete cycle(s) of its {n} motifs ({} segments): a recording needs at least two periods of what it shows",
                segments.len()
            ));
        }
        let rhythm = crate::rhythm::rhythm(&segments, n)?;
        let mut heard = Self::new(
            file,
            rhythm.order.clone(),
            rhythm.durations_s.clone(),
            segments,
        );
        heard.rhythm = Some(rhythm);
        Ok(heard)
    }

    /// The learner watches `trace` (an activity estimate x̂(t) at `frame_rate_hz`) itself,
    /// as it watches a simulated teacher: for recordings whose motifs glide into each other as
    /// a WLC network's do (`glide_s`, the median glide).
    #[must_use]
    pub fn observed(mut self, trace: ActivityTrace, frame_rate_hz: f64, glide_s: f64) -> Self {
        self.listening = Listening::Activity;
        self.trace = trace;
        self.frame_rate_hz = frame_rate_hz;
        self.glide_s = glide_s;
        self
    }

    /// Why the learner learns from it the way it does, in words.
    #[must_use]
    pub fn why(mut self, why: impl Into<String>) -> Self {
        self.why = why.into();
        self
    }

    /// The rate of what the file holds (audio samples, path rows), per second.
    #[must_use]
    pub fn rate_hz(mut self, rate: f64) -> Self {
        self.source_rate_hz = Some(rate);
        self
    }

    /// The median glide between motifs, s, measured where the learner does not watch a
    /// trace.
    #[must_use]
    pub fn glide(mut self, glide_s: f64) -> Self {
        self.glide_s = glide_s;
        self
    }

    /// Motifs (0-based groups) that cannot be told apart.
    #[must_use]
    pub fn look_alike(mut self, groups: Vec<Vec<usize>>) -> Self {
        self.look_alike = groups;
        self
    }

    /// The picture of the recognition (`seen.svg`) and, optionally, its caption in the report.
    #[must_use]
    pub fn picture(mut self, svg: String, caption: Option<String>) -> Self {
        self.picture = Some(svg);
        self.picture_caption = caption;
        self
    }
}
