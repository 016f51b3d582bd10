//! The one error type of the `wlc` crate.

/// Everything that can go wrong when building or running a decision network.
///
/// Neurons are reported 1-based, as users write them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WlcError {
    /// Fewer than three neurons: a heteroclinic cycle needs n ≥ 3 (paper sec. III).
    #[error("a network needs at least 3 neurons, got {n}")]
    TooFewNeurons {
        /// The number given.
        n: usize,
    },
    /// A neuron number outside 1..=n.
    #[error("neuron {neuron} is out of range: allowed 1..={n}")]
    NeuronOutOfRange {
        /// The offending neuron (1-based as written).
        neuron: i64,
        /// The network size.
        n: usize,
    },
    /// A neuron listed twice in an order or used twice as a successor.
    #[error("neuron {neuron} appears more than once (an order must be a permutation of 1..={n})")]
    RepeatedNeuron {
        /// The repeated neuron (1-based).
        neuron: usize,
        /// The network size.
        n: usize,
    },
    /// A neuron that is its own successor: a self-loop, not a switching pathway.
    #[error(
        "neuron {neuron} is its own successor (a fixed point; every neuron must hand over to another)"
    )]
    FixedPoint {
        /// The neuron (1-based).
        neuron: usize,
    },
    /// A permutation made of several cycles where one Hamiltonian cycle is required.
    #[error(
        "the pathway splits into {cycles} cycles ({description}); a single cycle through all {n} neurons is required"
    )]
    NotHamiltonian {
        /// Number of disjoint cycles.
        cycles: usize,
        /// The cycles, 1-based, e.g. "1→2→1, 3→4→5→3".
        description: String,
        /// The network size.
        n: usize,
    },
    /// Two inputs that must have the same length do not.
    #[error("{what} has {got} entries but the network has {n} neurons")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The expected length.
        n: usize,
    },
    /// A coupling value outside its allowed range.
    #[error("{what}[{index}] = {value} is out of range: allowed {allowed}")]
    CouplingOutOfRange {
        /// `alpha` or `gamma`.
        what: &'static str,
        /// 0-based index, i.e. neuron index+1.
        index: usize,
        /// The value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A scalar parameter outside its allowed range.
    #[error("{what} = {value} is out of range: allowed {allowed}")]
    ParameterOutOfRange {
        /// The parameter's name.
        what: &'static str,
        /// The value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The network settled instead of switching (ε too large, a coupling ≥ 1, …).
    #[error(
        "no switching within {time} time units: the network settled to an equilibrium (neuron {winner} stays on); try a smaller epsilon or couplings in (0, 1)"
    )]
    NoSwitching {
        /// How long the integration ran without a switch.
        time: f64,
        /// The neuron that stayed the winner (1-based).
        winner: usize,
    },
    /// Stopped by its [`crate::StopFlag`] (Ctrl-C) before it was done.
    #[error(
        "interrupted (Ctrl-C or SIGTERM) at t = {t:.1} model time units of the integration, before it was done"
    )]
    Interrupted {
        /// How far the integration had come.
        t: f64,
    },
    /// The integrator could not meet its tolerance.
    #[error(
        "step size underflow at t = {t} (h = {h:e}): the system is too stiff for the tolerances"
    )]
    StepSizeUnderflow {
        /// Time of failure.
        t: f64,
        /// Step size at failure.
        h: f64,
    },
    /// A state that is not finite and positive.
    #[error("the state became non-finite at t = {t}")]
    NonFinite {
        /// Time of failure.
        t: f64,
    },
    /// A behaviour that cannot be read back into an activity ([`crate::ReadActivity`]).
    #[error("{what} cannot be read as an activity: {why}")]
    Unreadable {
        /// What was read.
        what: &'static str,
        /// Why not.
        why: String,
    },
    /// A learner fed full activity vectors and active-set samples in one run.
    #[error(
        "a learner observes either full activity vectors or active-set samples, not both: it got {got} after {before}"
    )]
    MixedObservations {
        /// What it saw first.
        before: &'static str,
        /// What came after.
        got: &'static str,
    },
    /// Calibration could not reach a target duration.
    #[error("duration {target_s} s for neuron {neuron} is unreachable: {why}")]
    UnreachableDuration {
        /// The neuron (1-based).
        neuron: usize,
        /// The target in seconds.
        target_s: f64,
        /// Why, with the reachable bound.
        why: String,
    },
    /// Calibration ran out of iterations.
    #[error(
        "calibration did not converge in {simulations} simulations (largest relative error {residual:e})"
    )]
    CalibrationFailed {
        /// Simulations spent.
        simulations: usize,
        /// Largest relative duration error reached.
        residual: f64,
    },
}

/// Short alias used throughout the crate.
pub type Result<T> = std::result::Result<T, WlcError>;
