//! The one loop of the workspace: sample the teacher, let the learner observe, run the
//! learner's own network, drive every backend at its own rate, tell the observers.

use crate::clock::Clock;
use crate::error::{EngineError, Result};
use crate::live::Availability;
use crate::observation::Observation;
use crate::observer::{Observer, Outcome, Sample, StopReason};
use crate::own_network::OwnNetwork;
use crate::teacher::TeacherSource;
use learning::Learner;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use wlc::{DynMotifs, Switch};

/// Which network drives a backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The teacher's activity x(t).
    Teacher,
    /// The learner's own activity y(t).
    Learner,
}

impl Role {
    fn name(self) -> &'static str {
        match self {
            Role::Teacher => "teacher",
            Role::Learner => "learner",
        }
    }
}

struct Slot<'a> {
    role: Role,
    backend: &'a mut dyn DynMotifs,
    rate: f64,
    next: usize,
}

impl Slot<'_> {
    fn next_s(&self) -> f64 {
        self.next as f64 / self.rate
    }
}

/// A stop condition: looks at the learner after each sample and may end the run.
pub type StopWhen<'a> = Box<dyn FnMut(&Learner, &Sample<'_>) -> Option<StopReason> + 'a>;

/// One teacher/learner run, built up and then [`Run::run`].
///
/// Per observation instant t_k of the [`Clock`]: the teacher's activity (its dense output, or
/// the recorded frame), what the learner sees of it ([`Observation`]), the learner's update,
/// the learner's own network y up to t_k ([`OwnNetwork`]), every backend tick due by t_k at the
/// backend's own `sample_rate_hz` (teacher backends get x, learner backends y, at the tick's own
/// time: ticks between observations sample the dense output), then the observers. Backend
/// ticks at m / rate s run while m / rate ≤ the last observation's time.
///
/// ```
/// use engine::{Clock, Observation, Role, Run, StopReason, TeacherSource};
/// use learning::{Learner, LearnerConfig};
/// use wlc::{Couplings, Network, Pathway, WinnerLog, initial_state};
/// let net = Network::new(Pathway::from_order(&[1, 3, 2]).unwrap(),
///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
/// let teacher = TeacherSource::network(net, &initial_state(3, 0, 1e-4)).unwrap();
/// let learner = Learner::new(LearnerConfig::new(1e-4, vec![1.6, 0.1, 2.3])).unwrap();
/// let (mut shown, mut copied) = (WinnerLog::new(3, 10.0), WinnerLog::new(3, 10.0));
/// let outcome = Run::new(teacher, Clock::rate(20.0, 1.0))
///     .learner(learner, Observation::exact())
///     .backend(Role::Teacher, &mut shown)
///     .backend(Role::Learner, &mut copied)
///     .samples(20 * 2000)
///     .run()
///     .unwrap();
/// assert_eq!(outcome.stop, StopReason::PeriodsDone);
/// assert_eq!(outcome.learner.unwrap().sigma(), &[2, 0, 1]); // 1 → 3 → 2
/// assert_eq!(wlc::Motifs::behaviour(&shown).len(), 20_001);
/// ```
pub struct Run<'a> {
    teacher: TeacherSource,
    clock: Clock,
    learner: Option<Learner>,
    observation: Observation,
    own_network: bool,
    sparse: bool,
    pipeline: bool,
    slots: Vec<Slot<'a>>,
    observers: Vec<&'a mut dyn Observer>,
    last_index: Option<usize>,
    stop_when: Option<StopWhen<'a>>,
    interrupt: Option<Arc<AtomicBool>>,
}

impl<'a> Run<'a> {
    /// A run of `teacher` observed at the instants of `clock`.
    pub fn new(teacher: TeacherSource, clock: Clock) -> Self {
        Self {
            teacher,
            clock,
            learner: None,
            observation: Observation::exact(),
            own_network: true,
            sparse: false,
            pipeline: false,
            slots: Vec::new(),
            observers: Vec::new(),
            last_index: None,
            stop_when: None,
            interrupt: None,
        }
    }

    /// A learner that watches the teacher through `observation`.
    pub fn learner(mut self, learner: Learner, observation: Observation) -> Self {
        self.learner = Some(learner);
        self.observation = observation;
        self
    }

    /// Whether the learner's own network y(t) runs (default: yes). A sweep needs only σ and γ.
    pub fn own_network(mut self, on: bool) -> Self {
        self.own_network = on;
        self
    }

    /// Let the learner observe a teacher integrated on its active set through its members and
    /// the quiescent law ([`learning::Learner::observe_sparse`]) instead of all n activities:
    /// per-sample work independent of n, the same learning. It takes effect only for such a
    /// teacher, exact observation, no backends and no learner network (otherwise the run
    /// observes full vectors, as by default); then the [`Sample`]s shown to observers and
    /// the stop test carry empty `x` and `observed` and the teacher in `sparse`.
    ///
    /// ```
    /// use engine::{Clock, Observation, Run, TeacherSource};
    /// use learning::{Learner, LearnerConfig};
    /// use wlc::{Couplings, Integration, Network, Pathway, initial_state};
    /// let n = 40;
    /// let net = Network::new(Pathway::ascending(n).unwrap(),
    ///     Couplings::teacher(vec![0.5; n]).unwrap(), 1e-4).unwrap();
    /// let teacher = TeacherSource::network_with(net, &initial_state(n, 0, 1e-4), Integration::ActiveSet).unwrap();
    /// let learner = Learner::new(LearnerConfig::new(1e-4, vec![0.4; n])).unwrap();
    /// let outcome = Run::new(teacher, Clock::steps(0.1))
    ///     .learner(learner, Observation::exact())
    ///     .own_network(false)
    ///     .sparse_observation(true)
    ///     .samples(10_000)
    ///     .run()
    ///     .unwrap();
    /// assert!(outcome.learner.unwrap().intervals() >= 1);
    /// ```
    pub fn sparse_observation(mut self, on: bool) -> Self {
        self.sparse = on;
        self
    }

    /// With sparse observation in effect, integrate the teacher on a second thread, a few
    /// hundred samples ahead of the learner (the same samples in the same order: the same
    /// result). For one run on an otherwise idle machine; many runs in parallel gain nothing.
    ///
    /// ```
    /// use engine::{Clock, Observation, Run, TeacherSource};
    /// use learning::{Learner, LearnerConfig};
    /// use wlc::{Couplings, Integration, Network, Pathway, initial_state};
    /// let n = 40;
    /// let net = Network::new(Pathway::ascending(n).unwrap(),
    ///     Couplings::teacher(vec![0.5; n]).unwrap(), 1e-4).unwrap();
    /// let run = |pipeline| {
    ///     let teacher = TeacherSource::network_with(net.clone(), &initial_state(n, 0, 1e-4),
    ///         Integration::ActiveSet).unwrap();
    ///     Run::new(teacher, Clock::steps(0.1))
    ///         .learner(Learner::new(LearnerConfig::new(1e-4, vec![0.4; n])).unwrap(), Observation::exact())
    ///         .own_network(false)
    ///         .sparse_observation(true)
    ///         .pipeline(pipeline)
    ///         .samples(5_000)
    ///         .run()
    ///         .unwrap()
    /// };
    /// let (one, two) = (run(false), run(true));
    /// assert_eq!(one.samples, two.samples);
    /// assert_eq!(one.learner.unwrap().gamma(), two.learner.unwrap().gamma());
    /// ```
    pub fn pipeline(mut self, on: bool) -> Self {
        self.pipeline = on;
        self
    }

    /// Drive `backend` with the activity of `role`'s network at the backend's own rate.
    pub fn backend(mut self, role: Role, backend: &'a mut dyn DynMotifs) -> Self {
        let rate = backend.sample_rate_hz();
        self.slots.push(Slot {
            role,
            backend,
            rate,
            next: 0,
        });
        self
    }

    /// Tell `observer` what happens.
    pub fn observer(mut self, observer: &'a mut dyn Observer) -> Self {
        self.observers.push(observer);
        self
    }

    /// Stop after the sample of index `last` (inclusive; by rate the first index is 0).
    pub fn samples(mut self, last: usize) -> Self {
        self.last_index = Some(last);
        self
    }

    /// End the run when `stop` returns a reason.
    pub fn stop_when(
        mut self,
        stop: impl FnMut(&Learner, &Sample<'_>) -> Option<StopReason> + 'a,
    ) -> Self {
        self.stop_when = Some(Box::new(stop));
        self
    }

    /// Stop at the next sample once `flag` is raised (e.g. by a Ctrl-C handler).
    pub fn interrupt(mut self, flag: Arc<AtomicBool>) -> Self {
        self.interrupt = Some(flag);
        self
    }

    /// Play the run to its end.
    ///
    /// # Errors
    /// A backend whose motif count is not the network's or whose rate is unusable, a learner
    /// backend without a learner network, a run with no end, or a network failure.
    pub fn run(mut self) -> Result<Outcome> {
        let n = self.teacher.len();
        for slot in &self.slots {
            wlc::check_backend(&*slot.backend, n).map_err(|source| EngineError::Backend {
                role: slot.role.name(),
                source,
            })?;
            let drives_learner = self.learner.is_some() && self.own_network;
            if slot.role == Role::Learner && !drives_learner {
                return Err(EngineError::NoLearnerNetwork);
            }
        }
        let last = match (self.last_index, self.teacher.frames()) {
            (Some(k), _) => Some(k),
            (None, Some(frames)) => Some(frames.saturating_sub(1)),
            (None, None) if self.stop_when.is_some() || self.teacher.is_live() => None,
            (None, None) => return Err(EngineError::Endless),
        };
        let mut own = match (&self.learner, self.own_network) {
            (Some(l), true) => Some(OwnNetwork::new(l)?),
            _ => None,
        };
        if self.sparse
            && self.teacher.is_sparse()
            && self.observation.sd() == 0.0
            && self.slots.is_empty()
            && own.is_none()
            && let Some(learner) = self.learner.take()
        {
            return crate::sparse_run::run(
                crate::sparse_run::Parts {
                    teacher: self.teacher,
                    clock: self.clock,
                    learner,
                    observers: self.observers,
                    stop_when: self.stop_when,
                    interrupt: self.interrupt,
                    pipeline: self.pipeline,
                },
                last,
            );
        }
        let scale = self.clock.seconds_per_unit();
        let mut x = vec![0.0; n];
        let mut observed = vec![0.0; n];
        let mut y = vec![0.0; n];
        let mut tick_x = vec![0.0; n];
        let mut tick_y = vec![0.0; n];
        if let Some(o) = &own {
            o.y_into(&mut y);
        }
        let learner_first_winner = wlc::argmax(&y);
        let mut own_winner = learner_first_winner;
        let mut learner_switches = Vec::new();
        let mut stop = StopReason::PeriodsDone;
        let mut k = self.clock.first_index();
        let mut processed = 0usize;
        let mut t_end_s = 0.0;
        let mut in_gap = false;
        loop {
            if last.is_some_and(|l| k > l) {
                if self.teacher.frames().is_some() && self.last_index.is_none() {
                    stop = StopReason::EndOfRecording;
                }
                break;
            }
            let (t_s, t) = (self.clock.seconds(k), self.clock.model(k));
            let seen = match self.teacher.ready(t_s) {
                Availability::Ended => {
                    let interrupted = self
                        .interrupt
                        .as_ref()
                        .is_some_and(|f| f.load(Ordering::Relaxed));
                    stop = if interrupted {
                        StopReason::Interrupted
                    } else {
                        StopReason::EndOfStream
                    };
                    break;
                }
                a => a,
            };
            // Backend ticks strictly before this observation, in time order across backends.
            while let Some(i) = earliest_due(&self.slots, t_s) {
                let tick_s = self.slots[i].next_s();
                let tick_t = tick_s / scale;
                let slot = &mut self.slots[i];
                let input = match slot.role {
                    Role::Teacher => {
                        self.teacher.activity(tick_s, tick_t, &mut tick_x)?;
                        &tick_x
                    }
                    Role::Learner => {
                        let (l, o) = (self.learner.as_ref(), own.as_mut());
                        if let (Some(l), Some(o)) = (l, o) {
                            o.follow(tick_t, l.sigma(), l.gamma())?;
                            o.y_into(&mut tick_y);
                        }
                        &tick_y
                    }
                };
                slot.backend.advance(input, 1.0 / slot.rate);
                slot.next += 1;
            }
            self.teacher.activity(t_s, t, &mut x)?;
            if let Some(learner) = self.learner.as_mut() {
                self.observation.apply(&x, &mut observed);
                match seen {
                    Availability::Fresh => {
                        in_gap = false;
                        if let Some(report) = learner.observe(t, &observed)? {
                            for o in self.observers.iter_mut() {
                                o.interval(&report, learner);
                            }
                        }
                    }
                    // A live stream's gap: the learner holds, its network acts on.
                    Availability::Gap if !in_gap => {
                        in_gap = true;
                        learner.gap();
                    }
                    _ => {}
                }
                if let Some(o) = own.as_mut() {
                    o.follow(t, learner.sigma(), learner.gamma())?;
                    o.y_into(&mut y);
                }
            } else {
                observed.copy_from_slice(&x);
            }
            // Ticks that fall on this very instant see the observation's x and y.
            for slot in self.slots.iter_mut() {
                while slot.next_s() <= t_s {
                    let input = match slot.role {
                        Role::Teacher => &x,
                        Role::Learner => &y,
                    };
                    slot.backend.advance(input, 1.0 / slot.rate);
                    slot.next += 1;
                }
            }
            if own.is_some() {
                let w = wlc::argmax(&y);
                if w != own_winner {
                    learner_switches.push(Switch {
                        t: t_s,
                        from: own_winner,
                        to: w,
                    });
                    own_winner = w;
                }
            }

            let sample = Sample {
                index: k,
                t_s,
                t,
                x: &x,
                observed: &observed,
                sparse: None,
                y: own.as_ref().map(|_| y.as_slice()),
                learner: self.learner.as_ref(),
            };
            for o in self.observers.iter_mut() {
                o.sample(&sample);
            }
            processed += 1;
            t_end_s = t_s;
            if let Some(reason) = stop_reason(
                &mut self.stop_when,
                self.interrupt.as_ref(),
                self.learner.as_ref(),
                &sample,
            ) {
                stop = reason;
                break;
            }
            k += 1;
        }
        let outcome = Outcome {
            stop,
            samples: processed,
            t_end_s,
            teacher_switches: self.teacher.switches_s(t_end_s / scale, scale),
            teacher_first_winner: self.teacher.first_winner(),
            learner_first_winner,
            learner_switches,
            own_network_restarts: own.as_ref().map_or(0, OwnNetwork::restarts),
            learner: self.learner.take(),
        };
        for o in self.observers.iter_mut() {
            o.end(&outcome);
        }
        Ok(outcome)
    }
}

/// Why the run ends with `sample`, if it does: the stop test (asked when there is a learner),
/// then the interrupt flag.
pub(crate) fn stop_reason(
    stop_when: &mut Option<StopWhen<'_>>,
    interrupt: Option<&Arc<AtomicBool>>,
    learner: Option<&Learner>,
    sample: &Sample<'_>,
) -> Option<StopReason> {
    if let (Some(f), Some(l)) = (stop_when.as_mut(), learner)
        && let Some(reason) = f(l, sample)
    {
        return Some(reason);
    }
    interrupt
        .is_some_and(|f| f.load(Ordering::Relaxed))
        .then_some(StopReason::Interrupted)
}

/// The backend whose next tick comes first and lies strictly before `t_s`.
fn earliest_due(slots: &[Slot<'_>], t_s: f64) -> Option<usize> {
    (0..slots.len())
        .filter(|&i| slots[i].next_s() < t_s)
        .min_by(|&a, &b| slots[a].next_s().total_cmp(&slots[b].next_s()))
}

/// Play `network` from `x0` on `backend` for `seconds`: its first `round(seconds · rate)`
/// ticks at the backend's own rate, `seconds_per_unit` converting model time to seconds. The
/// [`Run`] of a teacher alone, for rendering a behaviour.
///
/// ```
/// use wlc::{Couplings, Motifs, Network, Pathway, WinnerLog, initial_state};
/// let net = Network::new(Pathway::ascending(3).unwrap(),
///     Couplings::teacher(vec![0.5; 3]).unwrap(), 1e-4).unwrap();
/// let mut log = WinnerLog::new(3, 10.0);
/// engine::perform(net, &initial_state(3, 0, 1e-4), &mut log, 60.0, 0.5).unwrap();
/// assert_eq!(log.behaviour().len(), 600);
/// ```
///
/// # Errors
/// A backend that does not fit the network, or an integrator failure.
pub fn perform(
    network: wlc::Network,
    x0: &[f64],
    backend: &mut dyn DynMotifs,
    seconds: f64,
    seconds_per_unit: f64,
) -> Result<Outcome> {
    let rate = backend.sample_rate_hz();
    let ticks = (seconds * rate).round() as usize;
    let teacher = TeacherSource::network(network, x0)?.untracked();
    let mut run = Run::new(teacher, Clock::rate(rate, seconds_per_unit));
    if ticks > 0 {
        run = run.backend(Role::Teacher, backend);
    }
    run.samples(ticks.saturating_sub(1)).run()
}
