//! A teacher watched live (`mimic live`): observations read from a stream as they arrive (on
//! a thread of their own, one unit at a time: no buffering beyond one frame), turned by a
//! backend's [`LiveSensor`] into what the learner watches, and the stream's faults counted.
//!
//! A sensor either estimates the teacher's activity x̂(t) itself (an activity stream, a sound
//! whose loudness follows x) — the learner watches it, held between frames — or recognises
//! motifs (a path's turns, the notes of a tune): then the cycle seen so far ([`CycleTracker`])
//! re-makes the teacher as a WLC network of that order and those durations, which runs on the
//! stream's clock and which the learner watches; it is re-made when the cycle seen changes.
//!
//! Time comes from the stream (relative to its first observation). With [`LiveClock::Wall`]
//! the run also waits for the wall clock, so the learner acts in real time; with
//! [`LiveClock::Stream`] it runs as fast as the stream comes.

mod activity;
pub mod cycle;
mod latency;
mod rows;

pub use activity::ActivitySensor;
pub use cycle::{ClassRuns, CycleTracker, SeenCycle};
pub use latency::Latency;
pub use rows::{Row, RowReader};

use crate::own_network::OwnNetwork;
use crate::plugin::Listening;
use std::io::{BufRead, Read};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A line on standard error, best effort (a standard error that cannot be written loses it).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
    }};
}

/// How a stream is cut into units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Framing {
    /// Text lines, each one observation ([`Row`]).
    Lines,
    /// Raw 16-bit little-endian mono audio at this rate, in blocks of 10 ms.
    Pcm {
        /// Samples per second.
        rate_hz: f64,
    },
}

/// Why a row is refused.
#[derive(Debug, Clone, PartialEq)]
pub enum Refusal {
    /// Skip this row (counted, its line number on standard error).
    Skip(String),
    /// The stream cannot be what the sensor reads (wrong columns, wrong units): honoured
    /// before the first observation is accepted; later it skips the row.
    Unusable(String),
}

/// What a backend makes of a live stream of its behaviour.
///
/// A sensor keeps bounded state: a window of recent frames, the runs of the cycle seen.
pub trait LiveSensor: Send {
    /// How the stream is cut.
    fn framing(&self) -> Framing {
        Framing::Lines
    }

    /// One observation at `t_s` (from the stream's first one).
    ///
    /// # Errors
    /// A row this sensor cannot use.
    fn row(&mut self, t_s: f64, row: &Row) -> Result<(), Refusal> {
        let _ = (t_s, row);
        Err(Refusal::Unusable(
            "this sensor reads audio, not lines".into(),
        ))
    }

    /// A block of audio starting at `t_s` (samples in −1..1).
    fn pcm(&mut self, t_s: f64, samples: &[f32]) {
        let _ = (t_s, samples);
    }

    /// The activity estimate x̂ at the last observation (sensors that estimate it).
    fn frame(&self) -> Option<&[f64]> {
        None
    }

    /// The cycle seen so far.
    fn cycle(&self) -> Option<&SeenCycle>;

    /// How the learner learns from it: the estimate itself, or the teacher re-made from the
    /// cycle seen.
    fn listening(&self) -> Listening;

    /// In words, what it reads (for messages): e.g. "poses {t, x, y}: JSON lines or CSV under
    /// t,x,y".
    fn reads(&self) -> String;
}

/// Whose clock the run follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LiveClock {
    /// The wall clock: the learner's actions are paced in real time.
    Wall,
    /// The stream's timestamps only: as fast as the stream comes (tests, replays).
    Stream,
}

/// The teacher re-made from a cycle seen: the successors (0-based) and α of a network whose
/// motifs last those durations, or why not.
pub type Remake = Box<dyn FnMut(&SeenCycle) -> Remade + Send>;

/// A re-made teacher (successors, α) or why not.
pub type Remade = Result<(Vec<usize>, Vec<f64>), String>;

/// Whether the learner has something to watch at an instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Availability {
    /// The teacher is seen at this instant.
    Fresh,
    /// Data comes, but nothing to watch yet (no cycle seen yet).
    Waiting,
    /// No data for longer than the gap limit around this instant: the learner holds.
    Gap,
    /// The stream is over (its end, an interrupt, or unusable from the start).
    Ended,
}

/// How a live stream ended.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StreamEnd {
    /// Standard input closed.
    EndOfStream,
    /// Ctrl-C or SIGTERM.
    Interrupted,
    /// Unusable from the start: why.
    Unusable(String),
    /// Reading failed: why.
    ReadError(String),
}

/// Faults in the stream, each counted.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct StreamFaults {
    /// Lines that were not an observation (their numbers on standard error).
    pub malformed: usize,
    /// The first malformed lines' numbers (at most 20).
    pub malformed_lines: Vec<usize>,
    /// Observations whose time went back (skipped).
    pub back_in_time: usize,
    /// Observations with the time of the one before (skipped).
    pub repeated: usize,
    /// Gaps: no observation for longer than the gap limit.
    pub gaps: usize,
    /// Their total length, s.
    pub gap_s: f64,
    /// The longest, s.
    pub longest_gap_s: f64,
}

/// What a live run reports as it goes (shared with the caller's observers).
#[derive(Debug, Clone, Default)]
pub struct LiveReport {
    /// Observations accepted.
    pub observations: usize,
    /// The stream's first time stamp (its time 0), s.
    pub first_t_s: Option<f64>,
    /// Stream time of the last observation (from the first), s.
    pub last_t_s: f64,
    /// The faults.
    pub faults: StreamFaults,
    /// How it ended, once it has.
    pub end: Option<StreamEnd>,
    /// The cycle seen last.
    pub cycle: Option<SeenCycle>,
    /// When (stream s) the learner first had something to watch.
    pub watching_from_s: Option<f64>,
    /// Times the teacher was re-made from a changed cycle.
    pub remakes: usize,
    /// The α of the teacher re-made last (the learner's target).
    pub target_alpha: Option<Vec<f64>>,
    /// The cycle that teacher was re-made from.
    pub remade_cycle: Option<SeenCycle>,
    /// Why the last re-make failed, if it did.
    pub remake_error: Option<String>,
    /// When the newest observation arrived (not yet answered by a command).
    pub pending_arrival: Option<Instant>,
    /// From an observation's arrival to the command that followed it.
    pub latency: Latency,
    /// The gap limit in force, s.
    pub gap_limit_s: f64,
}

/// A shared report.
pub type SharedReport = Arc<Mutex<LiveReport>>;

enum Unit {
    Line(String, Instant),
    TooLong,
    Pcm(Vec<f32>, Instant),
    End(Option<String>),
}

/// Lines longer than this are refused (a stream without newlines cannot fill memory).
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Start reading `input` on a thread of its own: one unit handed over at a time.
fn spawn_reader(input: Box<dyn Read + Send>, framing: Framing) -> Receiver<Unit> {
    let (tx, rx) = sync_channel(1);
    std::thread::spawn(move || match framing {
        Framing::Lines => read_lines(input, &tx),
        Framing::Pcm { rate_hz } => read_pcm(input, rate_hz, &tx),
    });
    rx
}

fn read_lines(input: Box<dyn Read + Send>, tx: &SyncSender<Unit>) {
    let mut reader = std::io::BufReader::new(input);
    let mut buf = Vec::new();
    loop {
        buf.clear();
        let got = (&mut reader)
            .take(MAX_LINE_BYTES as u64 + 1)
            .read_until(b'\n', &mut buf);
        let unit = match got {
            Ok(0) => Unit::End(None),
            Ok(_) if buf.len() > MAX_LINE_BYTES && buf.last() != Some(&b'\n') => {
                // Skip the rest of the line.
                let mut rest = Vec::new();
                let _ = reader.read_until(b'\n', &mut rest);
                Unit::TooLong
            }
            Ok(_) => Unit::Line(String::from_utf8_lossy(&buf).into_owned(), Instant::now()),
            Err(e) => Unit::End(Some(e.to_string())),
        };
        let end = matches!(unit, Unit::End(_));
        if tx.send(unit).is_err() || end {
            return;
        }
    }
}

fn read_pcm(mut input: Box<dyn Read + Send>, rate_hz: f64, tx: &SyncSender<Unit>) {
    let block = ((rate_hz / 100.0).round() as usize).max(1) * 2;
    let mut buf = vec![0u8; block];
    loop {
        let mut filled = 0;
        let mut failed = None;
        while filled < block {
            match input.read(&mut buf[filled..]) {
                Ok(0) => break,
                Ok(k) => filled += k,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => {
                    failed = Some(e.to_string());
                    break;
                }
            }
        }
        let samples: Vec<f32> = buf[..filled - filled % 2]
            .chunks_exact(2)
            .map(|b| f32::from(i16::from_le_bytes([b[0], b[1]])) / 32768.0)
            .collect();
        if !samples.is_empty() && tx.send(Unit::Pcm(samples, Instant::now())).is_err() {
            return;
        }
        if filled < block || failed.is_some() {
            let _ = tx.send(Unit::End(failed));
            return;
        }
    }
}

/// Malformed lines printed on standard error before the rest are only counted.
const PRINTED_FAULTS: usize = 20;
/// Lines read without one usable observation before the stream counts as unusable.
const UNUSABLE_AFTER: usize = 50;
/// A re-made teacher's durations move by more than this share before it is re-made again.
const REMAKE_CHANGE: f64 = 0.01;

/// The live teacher of a run ([`crate::TeacherSource::Live`]).
pub struct LiveTeacher {
    sensor: Box<dyn LiveSensor>,
    units: Receiver<Unit>,
    clock: LiveClock,
    n: usize,
    scale: f64,
    epsilon: f64,
    pcm_rate: Option<f64>,
    pcm_samples: u64,
    rows: RowReader,
    line: usize,
    origin: Option<f64>,
    wall_origin: Option<Instant>,
    last_t: Option<f64>,
    // The last gap between two observations (stream mode): (before, after).
    gap: Option<(f64, f64)>,
    in_wall_gap: Option<f64>,
    frames: Option<[(f64, Vec<f64>); 2]>,
    // The cycle the sensor has seen, copied when it changes.
    seen: Option<SeenCycle>,
    remaker: Remaker,
    shadow: Option<Shadow>,
    interrupt: Option<Arc<AtomicBool>>,
    report: SharedReport,
}

struct Shadow {
    network: OwnNetwork,
    sigma: Vec<usize>,
    alpha: Vec<f64>,
}

impl std::fmt::Debug for LiveTeacher {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveTeacher")
            .field("n", &self.n)
            .field("clock", &self.clock)
            .field("last_t", &self.last_t)
            .finish_non_exhaustive()
    }
}

/// How to set up a [`LiveTeacher`].
pub struct LiveSetup {
    /// The stream.
    pub input: Box<dyn Read + Send>,
    /// What reads it.
    pub sensor: Box<dyn LiveSensor>,
    /// Whose clock.
    pub clock: LiveClock,
    /// Motifs.
    pub n: usize,
    /// Seconds per model time unit.
    pub seconds_per_unit: f64,
    /// ε of the re-made teacher's network.
    pub epsilon: f64,
    /// No observation for this long is a gap, s.
    pub gap_s: f64,
    /// The teacher re-made from a cycle seen.
    pub remake: Remake,
    /// Raised by Ctrl-C / SIGTERM.
    pub interrupt: Option<Arc<AtomicBool>>,
}

impl LiveTeacher {
    /// Start reading the stream. The report is shared: the caller reads faults, the cycle
    /// and the latency from it as the run goes and at its end.
    pub fn start(setup: LiveSetup) -> (Self, SharedReport) {
        let framing = setup.sensor.framing();
        let report = Arc::new(Mutex::new(LiveReport {
            gap_limit_s: setup.gap_s,
            ..LiveReport::default()
        }));
        let pcm_rate = match framing {
            Framing::Pcm { rate_hz } => Some(rate_hz),
            Framing::Lines => None,
        };
        let teacher = Self {
            units: spawn_reader(setup.input, framing),
            sensor: setup.sensor,
            clock: setup.clock,
            n: setup.n,
            scale: setup.seconds_per_unit,
            epsilon: setup.epsilon,
            pcm_rate,
            pcm_samples: 0,
            rows: RowReader::default(),
            line: 0,
            origin: None,
            wall_origin: None,
            last_t: None,
            gap: None,
            in_wall_gap: None,
            frames: None,
            remaker: Remaker::spawn(setup.remake),
            seen: None,
            shadow: None,
            interrupt: setup.interrupt,
            report: report.clone(),
        };
        (teacher, report)
    }

    /// Motifs.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for a teacher of no motifs (a config check refuses it before).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    fn report(&self) -> std::sync::MutexGuard<'_, LiveReport> {
        self.report.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn gap_s(&self) -> f64 {
        self.report().gap_limit_s
    }

    fn end(&mut self, why: StreamEnd) {
        let mut r = self.report();
        if r.end.is_none() {
            r.end = Some(why);
        }
    }

    fn ended(&self) -> bool {
        self.report().end.is_some()
    }

    /// Wait until the stream covers `t_s` (or its gap limit passes, or it ends), and say what
    /// the learner has to watch there.
    pub fn ready(&mut self, t_s: f64) -> Availability {
        let poll = Duration::from_millis(50);
        while self.last_t.is_none_or(|l| l < t_s) {
            if self.ended() {
                return Availability::Ended;
            }
            if self
                .interrupt
                .as_ref()
                .is_some_and(|f| f.load(Ordering::Relaxed))
            {
                self.end(StreamEnd::Interrupted);
                return Availability::Ended;
            }
            let wait = match (self.clock, self.wall_origin) {
                (LiveClock::Wall, Some(origin)) => {
                    let deadline = origin + Duration::from_secs_f64(t_s + self.gap_s());
                    match deadline.checked_duration_since(Instant::now()) {
                        Some(left) => left.min(poll),
                        None => {
                            self.wall_gap(t_s);
                            return Availability::Gap;
                        }
                    }
                }
                _ => poll,
            };
            match self.units.recv_timeout(wait) {
                Ok(unit) => self.take(unit),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => self.end(StreamEnd::EndOfStream),
            }
        }
        if let (LiveClock::Wall, Some(origin)) = (self.clock, self.wall_origin) {
            let due = origin + Duration::from_secs_f64(t_s);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
        }
        if self.gap.is_some_and(|(a, b)| t_s > a && t_s < b) {
            return Availability::Gap;
        }
        let watching = match self.sensor.listening() {
            Listening::Activity => self.frames.is_some(),
            Listening::Segmentation => self.shadow.is_some(),
        };
        if watching {
            let mut r = self.report();
            r.watching_from_s.get_or_insert(t_s);
            Availability::Fresh
        } else {
            Availability::Waiting
        }
    }

    /// The wall clock passed an instant's gap limit with no data.
    fn wall_gap(&mut self, t_s: f64) {
        if self.in_wall_gap.is_none() {
            let since = self.last_t.unwrap_or(0.0).min(t_s);
            self.in_wall_gap = Some(since);
            self.report().faults.gaps += 1;
            say!(
                "mimic live: no observation since {since:.3} s of stream for over {:.3} s: the learner holds, its network acts on",
                self.gap_s()
            );
        }
    }

    /// The teacher's activity at `t_s` (model time `t`) as the learner watches it: the
    /// estimate between the two latest frames, or the re-made teacher; zeros before either.
    pub fn activity(&mut self, t_s: f64, t: f64, x: &mut [f64]) {
        match self.sensor.listening() {
            Listening::Activity => match &self.frames {
                Some([(ta, a), (tb, b)]) => {
                    let w = if tb > ta {
                        ((t_s - ta) / (tb - ta)).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    for ((o, p), q) in x.iter_mut().zip(a).zip(b) {
                        *o = p + w * (q - p);
                    }
                }
                None => x.iter_mut().for_each(|v| *v = 0.0),
            },
            Listening::Segmentation => match &mut self.shadow {
                Some(s) => {
                    let _ = s.network.follow(t, &s.sigma, &s.alpha);
                    s.network.y_into(x);
                }
                None => x.iter_mut().for_each(|v| *v = 0.0),
            },
        }
    }

    fn take(&mut self, unit: Unit) {
        match unit {
            Unit::End(None) => self.end(StreamEnd::EndOfStream),
            Unit::End(Some(e)) => self.end(StreamEnd::ReadError(e)),
            Unit::TooLong => {
                self.line += 1;
                let line = self.line;
                self.malformed(line, &format!("longer than {MAX_LINE_BYTES} bytes"));
            }
            Unit::Line(text, arrived) => {
                self.line += 1;
                let line = self.line;
                match self.rows.line(&text) {
                    Ok(None) => {}
                    Ok(Some(row)) => self.accept_row(line, &row, arrived),
                    Err(why) => self.malformed(line, &why),
                }
                self.check_usable();
            }
            Unit::Pcm(samples, arrived) => {
                let rate = self.pcm_rate.unwrap_or(1.0);
                let t = self.pcm_samples as f64 / rate;
                self.sensor.pcm(t, &samples);
                self.pcm_samples += samples.len() as u64;
                let end = self.pcm_samples as f64 / rate;
                self.origin.get_or_insert(0.0);
                self.wall_origin.get_or_insert(arrived);
                self.accepted(end, arrived);
            }
        }
    }

    /// A stream with no usable observation after many lines is unusable.
    fn check_usable(&mut self) {
        let (observations, malformed) = {
            let r = self.report();
            (r.observations, r.faults.malformed)
        };
        if observations == 0 && malformed >= UNUSABLE_AFTER {
            self.end(StreamEnd::Unusable(format!(
                "none of its first {malformed} lines is an observation this config reads ({})",
                self.sensor.reads()
            )));
        }
    }

    fn malformed(&mut self, line: usize, why: &str) {
        let mut r = self.report();
        r.faults.malformed += 1;
        if r.faults.malformed_lines.len() < PRINTED_FAULTS {
            r.faults.malformed_lines.push(line);
            say!("mimic live: line {line} skipped: {why}");
        } else if r.faults.malformed == PRINTED_FAULTS + 1 {
            say!("mimic live: more lines skipped (only counted from now on)");
        }
    }

    fn accept_row(&mut self, line: usize, row: &Row, arrived: Instant) {
        let origin = *self.origin.get_or_insert(row.t_s);
        let t = row.t_s - origin;
        if let Some(last) = self.last_t {
            if t == last {
                self.report().faults.repeated += 1;
                return;
            }
            if t < last {
                self.report().faults.back_in_time += 1;
                return;
            }
        }
        match self.sensor.row(t, row) {
            Ok(()) => {}
            Err(Refusal::Unusable(why)) if self.frames.is_none() && self.shadow.is_none() => {
                self.end(StreamEnd::Unusable(format!("line {line}: {why}")));
                return;
            }
            Err(Refusal::Skip(why) | Refusal::Unusable(why)) => {
                if self.last_t.is_none() {
                    self.origin = None;
                }
                self.malformed(line, &why);
                return;
            }
        }
        self.wall_origin.get_or_insert(arrived);
        self.accepted(t, arrived);
    }

    /// An observation at stream time `t` was taken: gaps, frames, the cycle.
    fn accepted(&mut self, t: f64, arrived: Instant) {
        let gap_limit = self.gap_s();
        if let Some(last) = self.last_t
            && t - last > gap_limit
        {
            self.gap = Some((last, t));
            let resumed = self.in_wall_gap.is_some();
            let mut r = self.report();
            if !resumed {
                r.faults.gaps += 1;
            }
            say!(
                "mimic live: a gap of {:.3} s in the stream ({last:.3} s to {t:.3} s): the learner held through it",
                t - last
            );
            r.faults.gap_s += t - last;
            r.faults.longest_gap_s = r.faults.longest_gap_s.max(t - last);
        }
        self.in_wall_gap = None;
        self.last_t = Some(t);
        if let Some(frame) = self.sensor.frame() {
            match &mut self.frames {
                Some(pair) => {
                    pair.swap(0, 1);
                    pair[1].0 = t;
                    pair[1].1.copy_from_slice(frame);
                }
                None => self.frames = Some([(t, frame.to_vec()), (t, frame.to_vec())]),
            }
        }
        let changed = self.sensor.cycle() != self.seen.as_ref();
        if changed {
            self.seen = self.sensor.cycle().cloned();
        }
        {
            let mut r = self.report();
            r.observations += 1;
            r.last_t_s = t;
            r.pending_arrival = Some(arrived);
            if changed {
                r.cycle.clone_from(&self.seen);
            }
        }
        self.maybe_remake(t);
    }

    /// Re-make the teacher when the cycle seen has a new order or durations that moved. The
    /// calibration runs on the re-maker's thread, off the sample path; its result takes effect
    /// at the first observation [`REMAKE_DELAY_S`] of stream after the request (waiting for it
    /// only if it is not ready by then), so a replay gives the same run however fast it goes.
    fn maybe_remake(&mut self, t_s: f64) {
        if let Some((asked, due)) = &self.remaker.pending
            && t_s >= *due
        {
            let asked = asked.clone();
            self.remaker.pending = None;
            match self.remaker.results.recv() {
                Ok(result) => self.apply_remake(&asked, result, t_s),
                Err(_) => self.report().remake_error = Some("the re-maker stopped".into()),
            }
        }
        let Some(cycle) = &self.seen else {
            return;
        };
        if cycle.order.len() != self.n
            || self.remaker.pending.is_some()
            || self.remaker.failed.as_ref() == Some(cycle)
        {
            return;
        }
        if let Some(made) = &self.remaker.made
            && made.order == cycle.order
            && !made
                .durations_s
                .iter()
                .zip(&cycle.durations_s)
                .any(|(a, b)| (a - b).abs() > REMAKE_CHANGE * a)
        {
            return;
        }
        let cycle = cycle.clone();
        if self.remaker.requests.send(cycle.clone()).is_ok() {
            self.remaker.pending = Some((cycle, t_s + REMAKE_DELAY_S));
        }
    }

    fn apply_remake(&mut self, cycle: &SeenCycle, result: Remade, t_s: f64) {
        let (sigma, alpha) = match result {
            Ok(made) => made,
            Err(why) => {
                self.remaker.failed = Some(cycle.clone());
                self.report().remake_error = Some(why);
                return;
            }
        };
        // An estimate the learner watches itself needs no re-made network: its α is the
        // learner's target only.
        if self.sensor.listening() == Listening::Segmentation {
            match &mut self.shadow {
                Some(s) => {
                    s.sigma = sigma;
                    s.alpha.clone_from(&alpha);
                }
                None => {
                    let t = t_s / self.scale;
                    let Ok(network) = OwnNetwork::started(&sigma, &alpha, self.epsilon, t) else {
                        return;
                    };
                    self.shadow = Some(Shadow {
                        network,
                        sigma,
                        alpha: alpha.clone(),
                    });
                }
            }
        }
        self.remaker.made = Some(cycle.clone());
        let mut r = self.report();
        r.target_alpha = Some(alpha);
        r.remade_cycle = Some(cycle.clone());
        r.remakes += 1;
        r.remake_error = None;
    }
}

/// Stream time between asking for a re-made teacher and its taking effect, s.
pub const REMAKE_DELAY_S: f64 = 2.0;

/// The thread that re-makes teachers.
struct Remaker {
    requests: SyncSender<SeenCycle>,
    results: Receiver<Remade>,
    pending: Option<(SeenCycle, f64)>,
    // The cycle the teacher in force was made from, and the last one that could not be made.
    made: Option<SeenCycle>,
    failed: Option<SeenCycle>,
}

impl Remaker {
    fn spawn(mut remake: Remake) -> Self {
        let (requests, asked) = sync_channel::<SeenCycle>(1);
        let (done, results) = sync_channel(1);
        std::thread::spawn(move || {
            while let Ok(cycle) = asked.recv() {
                if done.send(remake(&cycle)).is_err() {
                    return;
                }
            }
        });
        Self {
            requests,
            results,
            pending: None,
            made: None,
            failed: None,
        }
    }
}
