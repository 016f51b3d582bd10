//! Observers of a run in the binary: the recorder of the series that outputs and pictures are
//! made from, and the progress bar.

use engine::{Observer, Outcome, Sample};
use wlc::{ActivityTrace, Switch};

/// Activity sampled at a fixed rate plus every switch.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    /// Samples (seconds, activity).
    pub trace: ActivityTrace,
    /// Switches, times in seconds.
    pub switches: Vec<Switch>,
    /// The winner at t = 0 (0-based).
    pub first_winner: usize,
    /// Largest activity seen (the invariant x ≤ 1 + ε, checked by tests).
    pub max_x: f64,
    /// Smallest activity seen (> 0 by construction of the log-coordinate integrator).
    pub min_x: f64,
    /// Per kept sample (aligned with `trace.t`), each neuron's (smallest, largest) value over
    /// every sample it stands for — those since the kept sample before — so that a picture
    /// draws the spikes that fall between kept samples. Empty when not tracked.
    pub envelope: Vec<Vec<(f64, f64)>>,
}

impl Recording {
    fn empty() -> Self {
        Self {
            max_x: f64::NEG_INFINITY,
            min_x: f64::INFINITY,
            ..Default::default()
        }
    }

    fn extend_range(&mut self, x: &[f64]) {
        for &v in x {
            self.max_x = self.max_x.max(v);
            self.min_x = self.min_x.min(v);
        }
    }

    /// Neuron `j`'s points for a picture: each kept sample's smallest and largest value (in
    /// time order of neither, one slot is too short to matter) when the envelope is tracked,
    /// else the samples themselves.
    pub fn drawn(&self, j: usize) -> Vec<(f64, f64)> {
        if self.envelope.len() != self.trace.t.len() {
            return self
                .trace
                .t
                .iter()
                .zip(&self.trace.x)
                .map(|(&t, x)| (t, x[j]))
                .collect();
        }
        let mut out = Vec::with_capacity(2 * self.trace.t.len());
        for (&t, slot) in self.trace.t.iter().zip(&self.envelope) {
            let (lo, hi) = slot[j];
            out.push((t, lo));
            if hi != lo {
                out.push((t, hi));
            }
        }
        out
    }
}

/// Each component's (smallest, largest) value over the samples since the last kept one.
#[derive(Debug, Clone, Default)]
struct Slot(Vec<(f64, f64)>);

impl Slot {
    fn widen(&mut self, x: &[f64]) {
        if self.0.len() != x.len() {
            self.0 = x.iter().map(|&v| (v, v)).collect();
            return;
        }
        for (s, &v) in self.0.iter_mut().zip(x) {
            *s = (s.0.min(v), s.1.max(v));
        }
    }

    fn take(&mut self) -> Vec<(f64, f64)> {
        std::mem::take(&mut self.0)
    }
}

/// Series kept for the pictures at most: past this, every other point is dropped and the
/// stride doubled, so memory stays bounded however long the run (the CSVs keep every sample).
pub const MAX_POINTS: usize = 100_000;

/// Keeps every `thin`-th sample of the teacher's x, the learner's y and γ (the rate of the
/// CSV outputs; decimated past [`MAX_POINTS`]), the ranges of x and y over every sample, both
/// networks' switches, and the timing numbers of the summary computed as the samples pass
/// (at every output sample, decimated or not).
#[derive(Debug, Clone)]
pub struct Recorder {
    thin: usize,
    /// The teacher's activity.
    pub teacher: Recording,
    /// The learner's own activity.
    pub learner: Recording,
    /// γ(t) at the kept samples.
    pub gamma: Vec<Vec<f64>>,
    /// γ0.
    pub gamma0: Vec<f64>,
    stride: usize,
    kept: usize,
    alpha: Vec<f64>,
    seconds_per_unit: f64,
    /// Since when max |γ − α| < 1e-3 (s).
    pub settled_1e3: crate::metrics::Settled,
    /// Since when every γ_j is in (0, 1) (s).
    pub settled_unit: crate::metrics::Settled,
    /// (t_end model units, max |γ − α|) at the end of each tuning interval.
    pub tuning_points: Vec<(f64, f64)>,
    pending_ends: std::collections::VecDeque<f64>,
    teacher_slot: Slot,
    learner_slot: Slot,
}

impl Recorder {
    /// Keep every `thin`-th sample; `gamma0` is echoed into the summary; `alpha` (the
    /// teacher's) and the time scale serve the timing numbers.
    pub fn new(thin: usize, gamma0: Vec<f64>, alpha: Vec<f64>, seconds_per_unit: f64) -> Self {
        Self {
            thin: thin.max(1),
            teacher: Recording::empty(),
            learner: Recording::empty(),
            gamma: Vec::new(),
            gamma0,
            stride: 1,
            kept: 0,
            alpha,
            seconds_per_unit,
            settled_1e3: Default::default(),
            settled_unit: Default::default(),
            tuning_points: Vec::new(),
            pending_ends: Default::default(),
            teacher_slot: Slot::default(),
            learner_slot: Slot::default(),
        }
    }

    /// Drop every other kept point and keep every second one from now on.
    fn halve(&mut self) {
        every_other(&mut self.teacher.trace.t);
        every_other(&mut self.teacher.trace.x);
        every_other(&mut self.learner.trace.t);
        every_other(&mut self.learner.trace.x);
        merge_pairs(&mut self.teacher.envelope);
        merge_pairs(&mut self.learner.envelope);
        every_other(&mut self.gamma);
        self.stride *= 2;
    }
}

impl Recorder {
    /// The α the learner's γ is measured against from now on (a live teacher re-made from a
    /// changed cycle).
    pub fn set_alpha(&mut self, alpha: &[f64]) {
        self.alpha.clear();
        self.alpha.extend_from_slice(alpha);
    }
}

impl Observer for Recorder {
    fn sample(&mut self, s: &Sample<'_>) {
        self.teacher.extend_range(s.x);
        self.teacher_slot.widen(s.x);
        if let Some(y) = s.y {
            self.learner.extend_range(y);
            self.learner_slot.widen(y);
        }
        if !s.index.is_multiple_of(self.thin) {
            return;
        }
        if let Some(l) = s.learner {
            let g = l.gamma();
            let err = crate::metrics::max_abs_error(g, &self.alpha);
            self.settled_1e3.push(s.t_s, err < 1e-3);
            self.settled_unit
                .push(s.t_s, g.iter().all(|v| *v > 0.0 && *v < 1.0));
            while let Some(&t_end) = self.pending_ends.front() {
                if s.t_s >= t_end * self.seconds_per_unit {
                    self.tuning_points.push((t_end, err));
                    self.pending_ends.pop_front();
                } else {
                    break;
                }
            }
        }
        let k = self.kept;
        self.kept += 1;
        if k.is_multiple_of(self.stride) {
            if self.teacher.trace.t.len() >= MAX_POINTS {
                self.halve();
                if !k.is_multiple_of(self.stride) {
                    return;
                }
            }
            self.teacher.trace.t.push(s.t_s);
            self.teacher.trace.x.push(s.x.to_vec());
            self.teacher.envelope.push(self.teacher_slot.take());
            if let Some(y) = s.y {
                self.learner.trace.t.push(s.t_s);
                self.learner.trace.x.push(y.to_vec());
                self.learner.envelope.push(self.learner_slot.take());
            }
            if let Some(l) = s.learner {
                self.gamma.push(l.gamma().to_vec());
            }
        }
    }

    fn interval(&mut self, r: &learning::IterationReport, _: &learning::Learner) {
        if matches!(
            r.phase,
            learning::Phase::Tuning | learning::Phase::Converged
        ) {
            self.pending_ends.push_back(r.t_end);
        }
    }

    fn end(&mut self, o: &Outcome) {
        self.teacher.switches.clone_from(&o.teacher_switches);
        self.teacher.first_winner = o.teacher_first_winner;
        self.learner.switches.clone_from(&o.learner_switches);
        self.learner.first_winner = o.learner_first_winner;
    }
}

/// The envelope after [`every_other`]: kept sample 2i now stands for the samples of old
/// slots 2i − 1 and 2i as well.
fn merge_pairs(envelope: &mut Vec<Vec<(f64, f64)>>) {
    let merged: Vec<Vec<(f64, f64)>> = (0..envelope.len().div_ceil(2))
        .map(|i| {
            let mut slot = envelope[2 * i].clone();
            if i > 0 {
                for (s, p) in slot.iter_mut().zip(&envelope[2 * i - 1]) {
                    *s = (s.0.min(p.0), s.1.max(p.1));
                }
            }
            slot
        })
        .collect();
    *envelope = merged;
}

/// Keep elements 0, 2, 4, …
fn every_other<T>(v: &mut Vec<T>) {
    let mut k = 0;
    v.retain(|_| {
        k += 1;
        (k - 1) % 2 == 0
    });
}

/// A progress bar over the seconds of teacher behaviour, on standard error (drawn only on a
/// terminal; hidden when not wanted).
#[derive(Debug)]
pub struct Progress {
    bar: indicatif::ProgressBar,
}

impl Progress {
    /// A bar for a run of `seconds`; `visible` false hides it.
    pub fn new(seconds: f64, visible: bool) -> Self {
        let bar = if visible {
            indicatif::ProgressBar::new(seconds.ceil() as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} s of teacher behaviour  {elapsed_precise} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Self { bar }
    }
}

impl Observer for Progress {
    fn sample(&mut self, s: &Sample<'_>) {
        self.bar.set_position(s.t_s as u64);
    }

    fn end(&mut self, _: &Outcome) {
        self.bar.finish_and_clear();
    }
}

/// Which series a [`SeriesCsv`] writes.
#[derive(Debug, Clone, PartialEq)]
pub enum Series {
    /// `t, x1..xn`: the teacher's activity (`activity.csv`).
    Teacher,
    /// `t, x1..xn`: the learner's own activity (`learner_activity.csv`).
    Learner,
    /// `t, gamma1..gamman, max_abs_error` against these α (`gamma.csv`).
    Gamma(Vec<f64>),
}

/// Streams one series to its CSV file as the run goes, every `thin`-th sample.
#[derive(Debug)]
pub struct SeriesCsv {
    writer: engine::CsvWriter,
    thin: usize,
    series: Series,
    row: Vec<f64>,
}

impl SeriesCsv {
    /// The α a γ series measures its error against, from now on (a live teacher re-made
    /// from a changed cycle).
    pub fn set_alpha(&mut self, alpha: &[f64]) {
        if let Series::Gamma(a) = &mut self.series {
            a.clear();
            a.extend_from_slice(alpha);
        }
    }

    /// Start the file of `series` (n neurons) in `dir`.
    ///
    /// # Errors
    /// The file cannot be created.
    pub fn create(
        dir: &engine::OutputDir,
        series: Series,
        n: usize,
        thin: usize,
    ) -> Result<Self, engine::WriteError> {
        let mut header = vec!["t".to_string()];
        let name = match &series {
            Series::Teacher | Series::Learner => {
                header.extend((1..=n).map(|j| format!("x{j}")));
                if series == Series::Teacher {
                    "activity.csv"
                } else {
                    "learner_activity.csv"
                }
            }
            Series::Gamma(_) => {
                header.extend((1..=n).map(|j| format!("gamma{j}")));
                header.push("max_abs_error".into());
                "gamma.csv"
            }
        };
        Ok(Self {
            writer: engine::CsvWriter::create(dir, name, &header)?,
            thin: thin.max(1),
            series,
            row: Vec::with_capacity(n + 2),
        })
    }

    /// Rename the finished file into place.
    ///
    /// # Errors
    /// A write that failed during the run, or the rename.
    pub fn finish(self, dir: &mut engine::OutputDir) -> Result<(), engine::WriteError> {
        self.writer.finish(dir)
    }
}

impl Observer for SeriesCsv {
    fn sample(&mut self, s: &Sample<'_>) {
        if !s.index.is_multiple_of(self.thin) {
            return;
        }
        self.row.clear();
        self.row.push(s.t_s);
        match (&self.series, s.y, s.learner) {
            (Series::Teacher, _, _) => self.row.extend_from_slice(s.x),
            (Series::Learner, Some(y), _) => self.row.extend_from_slice(y),
            (Series::Gamma(alpha), _, Some(l)) => {
                self.row.extend_from_slice(l.gamma());
                self.row
                    .push(crate::metrics::max_abs_error(l.gamma(), alpha));
            }
            _ => return,
        }
        self.writer.row(&self.row);
    }
}

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_recorder() {
        use engine::{Observer, Sample};
        let mut r = crate::recorder::Recorder::new(2, vec![0.5; 2], vec![0.5; 2], 1.0);
        for k in 0..4 {
            r.sample(&Sample {
                index: k,
                t_s: k as f64,
                t: k as f64,
                x: &[0.9, 0.1],
                observed: &[0.9, 0.1],
                sparse: None,
                y: None,
                learner: None,
            });
        }
        assert_eq!(r.teacher.trace.t, vec![0.0, 2.0]);
        assert_eq!(r.teacher.max_x, 0.9);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spike between kept samples is drawn: the recorder keeps every 10th sample, the spike
    /// lives on one sample it drops, and `drawn` still reaches it; halving keeps it too.
    #[test]
    fn a_spike_between_kept_samples_is_drawn() {
        let mut rec = Recorder::new(10, vec![0.5], vec![0.5], 1.0);
        for k in 0..(MAX_POINTS * 10 + 500) {
            let x = [if k == 4321 { 5.92 } else { 0.5 }];
            rec.sample(&Sample {
                index: k,
                t_s: k as f64,
                t: k as f64,
                x: &x,
                observed: &x,
                sparse: None,
                y: None,
                learner: None,
            });
        }
        assert_eq!(rec.teacher.max_x, 5.92);
        assert!(
            !rec.teacher.trace.x.iter().any(|x| x[0] > 1.0),
            "the spike is not a kept sample"
        );
        let peak = rec.teacher.drawn(0).iter().map(|p| p.1).fold(0.0, f64::max);
        assert_eq!(peak, 5.92);
    }
}
