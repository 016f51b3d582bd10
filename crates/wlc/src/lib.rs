//! # wlc — winner-less-competition decision networks
//!
//! A network of n ≥ 3 neurons with global inhibition, `x' = x ⊙ (1 − ρ x) + ε` (paper eq. 3),
//! whose coupling matrix ρ (eq. 4) encodes a cycle of neurons (the [`Pathway`], one of (n−1)!)
//! and one coupling α_j per neuron that sets how long neuron j stays on. One neuron is "on" at
//! a time; each on-neuron runs one motif of a [`Motifs`] backend.
//!
//! ```
//! use wlc::{measure_durations, Couplings, MeasureOptions, Network, Pathway};
//!
//! // The paper's Fig. 2 network: N1 → N2 → … → N6.
//! let net = Network::new(
//!     Pathway::from_order(&[1, 2, 3, 4, 5, 6])?,
//!     Couplings::teacher(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3])?,
//!     1e-4,
//! )?;
//! let d = measure_durations(&net, &MeasureOptions::default())?;
//! assert_eq!(d.order, vec![0, 1, 2, 3, 4, 5]);
//! println!("on-times {:?}, period {}", d.on_time, d.period);
//! # Ok::<(), wlc::WlcError>(())
//! ```
//!
//! Modules, one job each: [`pathway`] (which neuron follows which), [`network`] (the
//! right-hand side, structured; dense ρ in `dense`, feature `dense`), [`integrate`] (Dormand–Prince 8(5,3) or 5(4) in `ln x` with
//! dense output), [`durations`] (switch times, on-times, period), [`calibrate`](mod@calibrate) (α from target
//! durations), [`motifs`] (the backend trait). A new backend in one file:
//! `examples/custom_backend.rs` in the repository.
#![warn(missing_docs)]
// `!(v > 0.0)` is deliberate throughout: unlike `v <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod calibrate;
#[cfg(feature = "dense")]
pub mod dense;
pub mod durations;
pub mod error;
pub mod fastexp;
pub mod integrate;
pub mod motifs;
pub mod network;
pub mod pathway;
mod simd;
pub mod stop;

pub use calibrate::{CalibrateOptions, Calibration, calibrate};
#[cfg(feature = "dense")]
pub use dense::DenseNetwork;
pub use durations::{
    Durations, MeasureOptions, Switch, SwitchTracker, Trajectory, argmax, initial_state,
    measure_durations, measure_system,
};
pub use error::{Result, WlcError};
pub use integrate::{
    ActiveSetSolver, Integration, LawConstants, Method, NetworkSolver, PeriodicSolver,
    QuiescentLaw, RecordedCycle, Solver, SparseSample, Stats, Tolerances,
};
pub use motifs::{ActivityTrace, DynMotifs, Motifs, ReadActivity, WinnerLog, check_backend};
pub use network::{Couplings, LogSystem, Network};
pub use pathway::Pathway;
pub use stop::StopFlag;

/// The README's example, compiled and run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
