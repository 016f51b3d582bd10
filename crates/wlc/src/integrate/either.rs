//! One type for a network integrated either way ([`Integration`]), for code that lets the user
//! choose.

use super::{ActiveSetSolver, Integration, Solver, SparseSample, Stats, Tolerances};
use crate::durations::Trajectory;
use crate::error::Result;
use crate::network::Network;

/// A [`Network`] under the full [`Solver`] or the [`ActiveSetSolver`].
///
/// ```
/// use wlc::{Couplings, Integration, Network, NetworkSolver, Pathway, Tolerances, initial_state};
/// let net = Network::new(Pathway::ascending(30).unwrap(),
///     Couplings::teacher(vec![0.5; 30]).unwrap(), 1e-4).unwrap();
/// let x0 = initial_state(30, 0, 1e-4);
/// let mut s = NetworkSolver::new(net, 0.0, &x0, Tolerances::default(), Integration::Auto).unwrap();
/// assert_eq!(s.integration(), Integration::ActiveSet);
/// let mut x = vec![0.0; 30];
/// s.sample(50.0, &mut x).unwrap();
/// assert!(x.iter().all(|&v| v > 0.0));
/// ```
#[derive(Debug, Clone)]
pub enum NetworkSolver {
    /// Every neuron in full.
    Full(Box<Solver<Network>>),
    /// The active set in full, the rest by the quiescent law.
    ActiveSet(Box<ActiveSetSolver>),
}

impl NetworkSolver {
    /// Start `network` at `t0` from `x0`; `Auto` is resolved for this network here.
    ///
    /// # Errors
    /// As [`Solver::new`].
    pub fn new(
        network: Network,
        t0: f64,
        x0: &[f64],
        tol: Tolerances,
        integration: Integration,
    ) -> Result<Self> {
        Ok(
            match integration.resolve(network.epsilon(), network.len()) {
                Integration::ActiveSet => {
                    Self::ActiveSet(Box::new(ActiveSetSolver::new(network, t0, x0, tol)?))
                }
                _ => Self::Full(Box::new(Solver::new(network, t0, x0, tol)?)),
            },
        )
    }

    /// `Full` or `ActiveSet`: which one runs.
    pub fn integration(&self) -> Integration {
        match self {
            Self::Full(_) => Integration::Full,
            Self::ActiveSet(_) => Integration::ActiveSet,
        }
    }

    /// Number of neurons.
    pub fn len(&self) -> usize {
        self.network().len()
    }

    /// Always false (n ≥ 3).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The network.
    pub fn network(&self) -> &Network {
        match self {
            Self::Full(s) => s.system(),
            Self::ActiveSet(s) => s.network(),
        }
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.trajectory().t()
    }

    /// One accepted step.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn step(&mut self) -> Result<f64> {
        match self {
            Self::Full(s) => s.step(),
            Self::ActiveSet(s) => s.step(),
        }
    }

    /// `x(t)` from the last step's dense output, `t` in `[t_prev, t]`.
    pub fn dense_x(&self, t: f64, out: &mut [f64]) {
        match self {
            Self::Full(s) => s.dense_x(t, out),
            Self::ActiveSet(s) => s.dense_x(t, out),
        }
    }

    /// The sample at `t` in `[t_prev, t]` as the active set holds it
    /// ([`ActiveSetSolver::sparse_sample`]); false (and `out` untouched) under the full
    /// integrator.
    pub fn sparse_sample(&self, t: f64, out: &mut SparseSample) -> bool {
        match self {
            Self::Full(_) => false,
            Self::ActiveSet(s) => {
                s.sparse_sample(t, out);
                true
            }
        }
    }

    /// Integrate to `t` if needed and write `x(t)` into `out`.
    ///
    /// # Errors
    /// As [`Solver::step_towards`].
    pub fn sample(&mut self, t: f64, out: &mut [f64]) -> Result<()> {
        while self.t() < t {
            self.step()?;
        }
        self.dense_x(t, out);
        Ok(())
    }

    /// The activity at the end of the last step.
    pub fn x(&self) -> Vec<f64> {
        match self {
            Self::Full(s) => s.x(),
            Self::ActiveSet(s) => s.x(),
        }
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        match self {
            Self::Full(s) => s.stats(),
            Self::ActiveSet(s) => s.stats(),
        }
    }
}

impl NetworkSolver {
    /// The solver inside, as the switch detector reads it.
    fn trajectory(&self) -> &dyn Trajectory {
        match self {
            Self::Full(s) => &**s,
            Self::ActiveSet(s) => &**s,
        }
    }
}

impl Trajectory for NetworkSolver {
    fn t(&self) -> f64 {
        self.trajectory().t()
    }
    fn t_prev(&self) -> f64 {
        self.trajectory().t_prev()
    }
    fn contenders(&self) -> usize {
        self.trajectory().contenders()
    }
    fn contender(&self, k: usize) -> usize {
        self.trajectory().contender(k)
    }
    fn u_end(&self, i: usize) -> f64 {
        self.trajectory().u_end(i)
    }
    fn u_at(&self, i: usize, t: f64) -> f64 {
        self.trajectory().u_at(i, t)
    }
}
