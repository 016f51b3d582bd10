//! # learning — a learner that copies a teacher's motif sequence by watching it
//!
//! Paper sec. IV: the learner observes only the teacher's activity x(t). The timing rule
//! ([`timing`], Theorem 1) moves its couplings γ towards the teacher's α exponentially fast
//! once its wiring is right; the edge criterion ([`criterion`], Theorem 2) tells, per teacher
//! period, which of its edges j → σ(j) are the teacher's; rewiring ([`rewiring`], Theorem 3)
//! shifts the wrong ones so that the whole cycle is found in at most n − 1 periods. The
//! period itself is found from the observations ([`period`]). [`Learner`] runs all of it on a
//! stream of samples.
//!
//! ```
//! use learning::{Learner, LearnerConfig};
//! let mut learner = Learner::new(LearnerConfig::new(1e-4, vec![0.5; 4])).unwrap();
//! learner.observe(0.0, &[0.9, 0.05, 0.03, 0.02]).unwrap();
//! assert_eq!(learner.sigma(), &[1, 2, 3, 0]); // σ0 = 1 → 2 → 3 → 4
//! ```
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod criterion;
pub mod lazy;
pub mod learner;
pub mod noise;
pub mod period;
pub mod rewiring;
mod sparse;
pub mod timing;

mod vector;

pub use criterion::{EdgeCriterion, EdgeFit, EdgeRegression, NoiseFloor};
pub use learner::{IterationReport, Learner, LearnerConfig, Phase};
pub use noise::{NoiseEstimator, NoiseModel};
pub use period::{Onset, OnsetDetector};
pub use rewiring::Rewiring;
pub use timing::TimingRule;

/// The README's example, compiled and run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
