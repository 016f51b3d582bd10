//! Observers: what a run tells the outside world as it goes, and how it ended.

use learning::{IterationReport, Learner};
use wlc::Switch;

/// One observation instant, as the run saw it.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Index of the sample.
    pub index: usize,
    /// Time, seconds of behaviour.
    pub t_s: f64,
    /// Time, model units.
    pub t: f64,
    /// The teacher's true activity x(t); empty when the run observes sparsely
    /// ([`crate::Run::sparse_observation`]: then see `sparse`).
    pub x: &'a [f64],
    /// What the learner saw of it (x plus observation noise); empty when sparse.
    pub observed: &'a [f64],
    /// The teacher as its active set holds it, when the run observes sparsely
    /// ([`wlc::SparseSample::x_of`] gives any neuron's x).
    pub sparse: Option<&'a wlc::SparseSample>,
    /// The learner's own activity y(t), when its network runs.
    pub y: Option<&'a [f64]>,
    /// The learner after this observation, when there is one.
    pub learner: Option<&'a Learner>,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StopReason {
    /// The planned length (teacher periods, or a sample budget) was played.
    PeriodsDone,
    /// The stop condition said the learner had learned what it was to learn.
    Converged,
    /// A recorded teacher ran out of frames.
    EndOfRecording,
    /// Someone raised the run's interrupt flag (Ctrl-C); the run stopped at that sample.
    Interrupted,
    /// A live stream ended (its input closed, or it was unusable).
    EndOfStream,
}

impl StopReason {
    /// The name written in summaries: `periods_done`, `converged`, `end_of_recording`,
    /// `interrupted`, `end_of_stream`.
    pub fn name(self) -> &'static str {
        match self {
            Self::PeriodsDone => "periods_done",
            Self::Converged => "converged",
            Self::EndOfRecording => "end_of_recording",
            Self::Interrupted => "interrupted",
            Self::EndOfStream => "end_of_stream",
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Why it stopped.
    pub stop: StopReason,
    /// Observation samples processed.
    pub samples: usize,
    /// The last sample's time, seconds.
    pub t_end_s: f64,
    /// The learner as it ended, when there was one.
    pub learner: Option<Learner>,
    /// Restarts of the learner's own network.
    pub own_network_restarts: usize,
    /// The teacher's switches (seconds), located on its dense output (none for a recording).
    pub teacher_switches: Vec<Switch>,
    /// The learner's own switches (seconds), dated at the sample where its winner changed.
    pub learner_switches: Vec<Switch>,
    /// The teacher's winner at t = 0 (0-based).
    pub teacher_first_winner: usize,
    /// The learner's winner at t = 0 (0-based).
    pub learner_first_winner: usize,
}

/// Hooks into a run; every method's default does nothing.
///
/// ```
/// use engine::{Observer, Sample};
/// /// Counts the samples it is shown.
/// struct Count(usize);
/// impl Observer for Count {
///     fn sample(&mut self, _: &Sample<'_>) { self.0 += 1; }
/// }
/// let mut c = Count(0);
/// c.sample(&Sample { index: 0, t_s: 0.0, t: 0.0, x: &[1.0], observed: &[1.0], sparse: None,
///     y: None, learner: None });
/// assert_eq!(c.0, 1);
/// ```
pub trait Observer {
    /// Every observation instant, after the learner has seen it. Default: does nothing.
    fn sample(&mut self, sample: &Sample<'_>) {
        let _ = sample;
    }

    /// The end of a learning interval (one teacher period). Default: does nothing.
    fn interval(&mut self, report: &IterationReport, learner: &Learner) {
        let _ = (report, learner);
    }

    /// The end of the run. Default: does nothing.
    fn end(&mut self, outcome: &Outcome) {
        let _ = outcome;
    }
}
