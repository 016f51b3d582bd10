//! What the learner watches: a simulated teacher network, or an activity recorded elsewhere.

use wlc::{
    ActivityTrace, Integration, Network, NetworkSolver, PeriodicSolver, Result, Switch,
    SwitchTracker, Tolerances,
};

/// The teacher of a run.
///
/// ```
/// use engine::TeacherSource;
/// use wlc::{Couplings, Network, Pathway, initial_state};
/// let net = Network::new(Pathway::from_order(&[1, 3, 2]).unwrap(),
///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
/// let mut teacher = TeacherSource::network(net, &initial_state(3, 0, 1e-4)).unwrap();
/// let mut x = [0.0; 3];
/// teacher.activity(0.0, 0.0, &mut x).unwrap();
/// assert_eq!(wlc::argmax(&x), 0);
/// ```
#[derive(Debug)]
pub enum TeacherSource {
    /// A network integrated as the run goes; every switch located on its dense output.
    Network(Box<NetworkTeacher>),
    /// A recorded activity, held at each frame until the next.
    Recorded(RecordedActivity),
    /// A stream read as it comes ([`crate::live`]).
    Live(Box<crate::live::LiveTeacher>),
}

/// A simulated teacher.
#[derive(Debug, Clone)]
pub struct NetworkTeacher {
    solver: PeriodicSolver,
    tracker: Option<SwitchTracker>,
    switches: Vec<Switch>,
    first_winner: usize,
}

/// A recorded activity: frame `k` holds from `k / rate_hz` seconds.
#[derive(Debug, Clone)]
pub struct RecordedActivity {
    /// The frames.
    pub trace: ActivityTrace,
    /// Frames per second.
    pub rate_hz: f64,
}

impl NetworkTeacher {
    /// Step until the last step covers `t`, locating switches on the way.
    fn advance_to(&mut self, t: f64) -> Result<()> {
        while self.solver.t() < t {
            self.solver.step()?;
            if let Some(tr) = &mut self.tracker {
                tr.scan(&self.solver, &mut self.switches);
            }
        }
        Ok(())
    }
}

impl TeacherSource {
    /// A network started at `x0`, its switches tracked.
    ///
    /// # Errors
    /// An initial state the integrator cannot take.
    pub fn network(network: Network, x0: &[f64]) -> Result<Self> {
        Self::network_with(network, x0, Integration::Full)
    }

    /// [`TeacherSource::network`] integrated the chosen way ([`Integration`]: the full
    /// integrator, the active set, or `Auto`).
    ///
    /// ```
    /// use engine::TeacherSource;
    /// use wlc::{Couplings, Integration, Network, Pathway, initial_state};
    /// let net = Network::new(Pathway::ascending(40).unwrap(),
    ///     Couplings::teacher(vec![0.5; 40]).unwrap(), 1e-4).unwrap();
    /// let x0 = initial_state(40, 0, 1e-4);
    /// let mut teacher = TeacherSource::network_with(net, &x0, Integration::ActiveSet).unwrap();
    /// let mut x = [0.0; 40];
    /// teacher.activity(0.0, 30.0, &mut x).unwrap();
    /// assert!(x.iter().all(|&v| v > 0.0 && v < 1.0 + 1e-4));
    /// ```
    ///
    /// # Errors
    /// An initial state the integrator cannot take.
    pub fn network_with(network: Network, x0: &[f64], integration: Integration) -> Result<Self> {
        Ok(Self::Network(Box::new(NetworkTeacher {
            solver: PeriodicSolver::integrated(NetworkSolver::new(
                network,
                0.0,
                x0,
                Tolerances::default(),
                integration,
            )?),
            tracker: Some(SwitchTracker::new(x0)),
            switches: Vec::new(),
            first_winner: wlc::argmax(x0),
        })))
    }

    /// The same without locating switches (a sweep needs none; it saves a scan per step).
    pub fn untracked(self) -> Self {
        match self {
            Self::Network(mut t) => {
                t.tracker = None;
                Self::Network(t)
            }
            other => other,
        }
    }

    /// The same network integrated until it has closed one period of its limit cycle, and
    /// that period played back from then on ([`wlc::PeriodicSolver`]): the teacher's cost
    /// stops growing with the length of the run. A recording is returned as it is.
    ///
    /// ```
    /// use engine::TeacherSource;
    /// use wlc::{Couplings, Network, Pathway, initial_state};
    /// let net = Network::new(Pathway::from_order(&[1, 3, 2]).unwrap(),
    ///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
    /// let x0 = initial_state(3, 0, 1e-4);
    /// let mut played = TeacherSource::network(net.clone(), &x0).unwrap().replaying();
    /// let mut integrated = TeacherSource::network(net, &x0).unwrap();
    /// let (mut a, mut b) = ([0.0f64; 3], [0.0f64; 3]);
    /// played.activity(0.0, 900.0, &mut a).unwrap();
    /// integrated.activity(0.0, 900.0, &mut b).unwrap();
    /// assert!(a.iter().zip(&b).all(|(p, q)| ((p - q) / q).abs() < 1e-6));
    /// ```
    pub fn replaying(self) -> Self {
        match self {
            Self::Network(mut t) => {
                let live = t.solver.into_live();
                t.solver = PeriodicSolver::new(live);
                Self::Network(t)
            }
            other => other,
        }
    }

    /// A network integrated from `x0` until it has closed one period, then rewound to t = 0
    /// ([`wlc::PeriodicSolver::with_history`]): the source, untracked, and the period. It
    /// plays back what was integrated, then the recorded period for ever, so measuring the
    /// period costs no integration on top of watching. `None` for a network that closes no
    /// period (it would have to be integrated live).
    ///
    /// ```
    /// use engine::TeacherSource;
    /// use wlc::{Couplings, Integration, Network, Pathway, initial_state};
    /// let net = Network::new(Pathway::from_order(&[1, 3, 2]).unwrap(),
    ///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
    /// let x0 = initial_state(3, 0, 1e-4);
    /// let (mut played, period) = TeacherSource::closed_cycle(net.clone(), &x0, Integration::Full)
    ///     .unwrap().unwrap();
    /// assert!(period > 10.0);
    /// let mut integrated = TeacherSource::network(net, &x0).unwrap();
    /// let (mut a, mut b) = ([0.0f64; 3], [0.0f64; 3]);
    /// played.activity(0.0, 0.5, &mut a).unwrap();
    /// integrated.activity(0.0, 0.5, &mut b).unwrap();
    /// assert_eq!(a, b);
    /// ```
    ///
    /// # Errors
    /// An initial state the integrator cannot take, or an integrator failure.
    pub fn closed_cycle(
        network: Network,
        x0: &[f64],
        integration: Integration,
    ) -> Result<Option<(Self, f64)>> {
        let live = NetworkSolver::new(network, 0.0, x0, Tolerances::default(), integration)?;
        let mut solver = PeriodicSolver::with_history(live);
        let Some(period) = solver.close()? else {
            return Ok(None);
        };
        let rewound = solver.rewind();
        debug_assert!(rewound, "a closed period with history rewinds");
        Ok(Some((
            Self::Network(Box::new(NetworkTeacher {
                solver,
                tracker: None,
                switches: Vec::new(),
                first_winner: wlc::argmax(x0),
            })),
            period,
        )))
    }

    /// A recorded activity of `rate_hz` frames per second.
    pub fn recorded(trace: ActivityTrace, rate_hz: f64) -> Self {
        Self::Recorded(RecordedActivity { trace, rate_hz })
    }

    /// Number of neurons (motifs).
    pub fn len(&self) -> usize {
        match self {
            Self::Network(t) => t.solver.len(),
            Self::Recorded(r) => r.trace.x.first().map_or(0, Vec::len),
            Self::Live(l) => l.len(),
        }
    }

    /// True for a recording without frames.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The winner at t = 0 (0-based).
    pub fn first_winner(&self) -> usize {
        match self {
            Self::Network(t) => t.first_winner,
            Self::Recorded(r) => r.trace.x.first().map_or(0, |x| wlc::argmax(x)),
            Self::Live(_) => 0,
        }
    }

    /// The activity at `t_s` seconds (`t` in model units) into `out`; times must not go back.
    ///
    /// # Errors
    /// An integrator failure.
    pub fn activity(&mut self, t_s: f64, t: f64, out: &mut [f64]) -> Result<()> {
        match self {
            Self::Network(nt) => {
                nt.advance_to(t)?;
                nt.solver.dense_x(t, out);
            }
            Self::Recorded(r) => {
                let k = ((t_s * r.rate_hz + 1e-9).floor() as usize).min(r.trace.x.len() - 1);
                out.copy_from_slice(&r.trace.x[k]);
            }
            Self::Live(l) => l.activity(t_s, t, out),
        }
        Ok(())
    }

    /// Whether the learner has something to watch at `t_s`: always for a network or a
    /// recording; a live stream waits here until it covers `t_s` ([`crate::live`]).
    pub fn ready(&mut self, t_s: f64) -> crate::live::Availability {
        match self {
            Self::Live(l) => l.ready(t_s),
            _ => crate::live::Availability::Fresh,
        }
    }

    /// True for a live stream.
    pub fn is_live(&self) -> bool {
        matches!(self, Self::Live(_))
    }

    /// True for a network integrated on its active set: [`TeacherSource::sparse_activity`]
    /// works.
    ///
    /// ```
    /// use engine::TeacherSource;
    /// use wlc::{Couplings, Integration, Network, Pathway, initial_state};
    /// let net = Network::new(Pathway::ascending(40).unwrap(),
    ///     Couplings::teacher(vec![0.5; 40]).unwrap(), 1e-4).unwrap();
    /// let x0 = initial_state(40, 0, 1e-4);
    /// assert!(TeacherSource::network_with(net.clone(), &x0, Integration::Auto).unwrap().is_sparse());
    /// assert!(!TeacherSource::network(net, &x0).unwrap().is_sparse());
    /// ```
    pub fn is_sparse(&self) -> bool {
        matches!(self, Self::Network(nt) if nt.solver.integration() == Integration::ActiveSet)
    }

    /// The activity at `t` (model units) as the active set holds it into `out`; false (and
    /// `out` untouched) for a teacher that is not a network on its active set.
    ///
    /// ```
    /// use engine::TeacherSource;
    /// use wlc::{Couplings, Integration, Network, Pathway, SparseSample, initial_state};
    /// let net = Network::new(Pathway::ascending(40).unwrap(),
    ///     Couplings::teacher(vec![0.5; 40]).unwrap(), 1e-4).unwrap();
    /// let x0 = initial_state(40, 0, 1e-4);
    /// let mut teacher = TeacherSource::network_with(net, &x0, Integration::ActiveSet).unwrap();
    /// let mut s = SparseSample::default();
    /// assert!(teacher.sparse_activity(30.0, &mut s).unwrap());
    /// assert!(s.members.len() < 40 && s.t == 30.0);
    /// ```
    ///
    /// # Errors
    /// An integrator failure.
    pub fn sparse_activity(&mut self, t: f64, out: &mut wlc::SparseSample) -> Result<bool> {
        match self {
            Self::Network(nt) if nt.solver.integration() == Integration::ActiveSet => {
                nt.advance_to(t)?;
                Ok(nt.solver.sparse_sample(t, out))
            }
            _ => Ok(false),
        }
    }

    /// Frames in a recording (`None` for a network: it plays for ever).
    pub fn frames(&self) -> Option<usize> {
        match self {
            Self::Network(_) | Self::Live(_) => None,
            Self::Recorded(r) => Some(r.trace.x.len()),
        }
    }

    /// The switches located up to model time `t_end`, times converted to seconds.
    pub fn switches_s(&self, t_end: f64, seconds_per_unit: f64) -> Vec<Switch> {
        match self {
            Self::Network(nt) => nt
                .switches
                .iter()
                .filter(|s| s.t <= t_end)
                .map(|s| Switch {
                    t: s.t * seconds_per_unit,
                    ..*s
                })
                .collect(),
            Self::Recorded(_) | Self::Live(_) => Vec::new(),
        }
    }
}
