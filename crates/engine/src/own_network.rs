//! The learner's own network y(t): its behaviour, integrated from the wiring σ and the
//! couplings γ the learner holds at each moment.

use learning::Learner;
use wlc::{Couplings, Network, Pathway, Result, Solver, Tolerances, initial_state};

/// The learner's network, following the learner's σ and γ.
///
/// Mid-learning γ can be far outside (0, 1) and make y(t) too stiff to follow; y is behaviour,
/// not an input of the learning rule, so the network is then restarted from the saddle of its
/// first neuron and the restart counted, never fatal. A wiring with a fixed point cannot drive
/// y; the network keeps its previous wiring until the learner's is a permutation it can run.
///
/// ```
/// use engine::OwnNetwork;
/// use learning::{Learner, LearnerConfig};
/// let learner = Learner::new(LearnerConfig::new(1e-4, vec![0.5; 3])).unwrap();
/// let mut own = OwnNetwork::new(&learner).unwrap();
/// own.follow(2.0, learner.sigma(), learner.gamma()).unwrap();
/// let y = own.y();
/// assert!(y.iter().all(|v| *v > 0.0) && own.restarts() == 0);
/// ```
#[derive(Debug, Clone)]
pub struct OwnNetwork {
    solver: Solver<Network>,
    sigma: Vec<usize>,
    epsilon: f64,
    restarts: usize,
}

impl OwnNetwork {
    /// The network of `learner` as it starts: σ0, γ0, its first neuron on at t = 0.
    ///
    /// # Errors
    /// A wiring or couplings the network cannot take (the learner has validated both).
    pub fn new(learner: &Learner) -> Result<Self> {
        let n = learner.len();
        let net = Network::new(
            Pathway::from_successors(learner.sigma().to_vec())?,
            Couplings::learner(learner.gamma().to_vec())?,
            learner.epsilon(),
        )?;
        let y0 = initial_state(n, learner.first_neuron(), learner.epsilon());
        Ok(Self {
            solver: Solver::new(net, 0.0, &y0, Tolerances::default())?,
            sigma: learner.sigma().to_vec(),
            epsilon: learner.epsilon(),
            restarts: 0,
        })
    }

    /// A network of successors `sigma` (0-based) and couplings `alpha`, its first neuron on at
    /// model time `t0` (a teacher re-made from what was seen, [`crate::live`]).
    ///
    /// ```
    /// let mut net = engine::OwnNetwork::started(&[1, 2, 0], &[0.5; 3], 1e-4, 10.0).unwrap();
    /// net.follow(40.0, &[1, 2, 0], &[0.5; 3]).unwrap();
    /// assert!(net.y().iter().all(|v| *v > 0.0 && *v <= 1.0 + 1e-4));
    /// ```
    ///
    /// # Errors
    /// A wiring that is not a permutation, couplings that are not positive, a bad ε.
    pub fn started(sigma: &[usize], alpha: &[f64], epsilon: f64, t0: f64) -> Result<Self> {
        let net = Network::new(
            Pathway::from_successors(sigma.to_vec())?,
            Couplings::learner(alpha.to_vec())?,
            epsilon,
        )?;
        let y0 = initial_state(sigma.len(), 0, epsilon);
        Ok(Self {
            solver: Solver::new(net, t0, &y0, Tolerances::default())?,
            sigma: sigma.to_vec(),
            epsilon,
            restarts: 0,
        })
    }

    /// Integrate up to model time `t` under the wiring `sigma` and couplings `gamma`.
    ///
    /// # Errors
    /// Only when a restart itself fails (it cannot for valid couplings).
    pub fn follow(&mut self, t: f64, sigma: &[usize], gamma: &[f64]) -> Result<()> {
        if sigma != self.sigma.as_slice() {
            if let Ok(p) = Pathway::from_successors(sigma.to_vec()) {
                let _ = self.solver.system_mut().set_pathway(p);
            }
            self.sigma.clear();
            self.sigma.extend_from_slice(sigma);
        }
        self.solver.system_mut().set_couplings(gamma);
        if self.solver.advance_to(t).is_err() {
            let y0 = initial_state(gamma.len(), 0, self.epsilon);
            let mut fresh =
                Solver::new(self.solver.system().clone(), t, &y0, Tolerances::default())?;
            fresh.system_mut().set_couplings(gamma);
            self.solver = fresh;
            self.restarts += 1;
        }
        Ok(())
    }

    /// y at the time reached.
    pub fn y(&self) -> Vec<f64> {
        self.solver.x()
    }

    /// y at the time reached, into `out` (no allocation).
    pub fn y_into(&self, out: &mut [f64]) {
        for (o, u) in out.iter_mut().zip(self.solver.u()) {
            *o = u.exp();
        }
    }

    /// Restarts so far.
    pub fn restarts(&self) -> usize {
        self.restarts
    }
}
