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
}

/// Keeps every `thin`-th sample of the teacher's x, the learner's y and γ (the rate of the
/// CSV outputs), the ranges of x and y over every sample, and both networks' switches.
///
/// ```
/// use engine::{Observer, Sample};
/// let mut r = mimic::recorder::Recorder::new(2, vec![0.5; 2]);
/// for k in 0..4 {
///     r.sample(&Sample { index: k, t_s: k as f64, t: k as f64, x: &[0.9, 0.1],
///         observed: &[0.9, 0.1], y: None, learner: None });
/// }
/// assert_eq!(r.teacher.trace.t, vec![0.0, 2.0]);
/// assert_eq!(r.teacher.max_x, 0.9);
/// ```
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
}

impl Recorder {
    /// Keep every `thin`-th sample; `gamma0` is echoed into the summary.
    pub fn new(thin: usize, gamma0: Vec<f64>) -> Self {
        Self {
            thin: thin.max(1),
            teacher: Recording::empty(),
            learner: Recording::empty(),
            gamma: Vec::new(),
            gamma0,
        }
    }
}

impl Observer for Recorder {
    fn sample(&mut self, s: &Sample<'_>) {
        self.teacher.extend_range(s.x);
        if let Some(y) = s.y {
            self.learner.extend_range(y);
        }
        if s.index % self.thin == 0 {
            self.teacher.trace.t.push(s.t_s);
            self.teacher.trace.x.push(s.x.to_vec());
            if let Some(y) = s.y {
                self.learner.trace.t.push(s.t_s);
                self.learner.trace.x.push(y.to_vec());
            }
            if let Some(l) = s.learner {
                self.gamma.push(l.gamma().to_vec());
            }
        }
    }

    fn end(&mut self, o: &Outcome) {
        self.teacher.switches.clone_from(&o.teacher_switches);
        self.teacher.first_winner = o.teacher_first_winner;
        self.learner.switches.clone_from(&o.learner_switches);
        self.learner.first_winner = o.learner_first_winner;
    }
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
                "{bar:40} {pos}/{len} s of teacher behaviour  {elapsed_precise}",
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
