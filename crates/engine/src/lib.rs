//! # engine — one teacher/learner run, observed
//!
//! The loop every run of mimic goes through ([`Run`]): a teacher ([`TeacherSource`]: a
//! simulated network or a recorded activity) is sampled at the instants of a [`Clock`]; the
//! learner sees it through an [`Observation`] (exact or noisy); the learner's own network
//! ([`OwnNetwork`]) follows the learner's wiring and couplings; motif backends
//! ([`wlc::DynMotifs`]) are driven at their own rates by the teacher's or the learner's
//! activity; [`Observer`]s are told about every sample, every learning interval and the end,
//! and the run ends with a [`StopReason`]. [`watch()`] is the same loop with a stop condition:
//! watch a teacher until it is learned.
//!
//! ```
//! use engine::{watch, WatchOptions};
//! use learning::LearnerConfig;
//! use wlc::{Couplings, MeasureOptions, Network, Pathway, initial_state, measure_durations};
//! let teacher = Network::new(Pathway::from_order(&[1, 3, 2])?,
//!     Couplings::teacher(vec![0.2, 0.6, 0.8])?, 1e-4)?;
//! let period = measure_durations(&teacher, &MeasureOptions::default())?.period;
//! let cfg = LearnerConfig::new(1e-4, vec![1.6, 0.1, 2.3]);
//! let out = watch(&teacher, &initial_state(3, 0, 1e-4), cfg, period, &WatchOptions::default())?;
//! assert!(out.wiring_correct);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod clock;
pub mod config;
pub mod conformance;
pub mod error;
pub mod input;
pub mod layout;
pub mod live;
pub mod observation;
pub mod observer;
pub mod output;
pub mod own_network;
pub mod plot;
pub mod plugin;
pub mod rhythm;
pub mod run;
mod sparse_run;
pub mod table;
pub mod teacher;
pub mod watch;

// What a backend's code names: with these it depends on `mimic-engine` and `serde` alone.
pub use serde_json;
pub use toml;
pub use toml::Spanned;
pub use wlc;

pub use clock::Clock;
pub use error::{EngineError, Result};
pub use observation::{Observation, normal};
pub use observer::{Observer, Outcome, Sample, StopReason};
pub use output::{CsvWriter, OutputDir, WriteError, csv};
pub use own_network::OwnNetwork;
pub use run::{Role, Run, StopWhen, perform};
pub use teacher::{NetworkTeacher, RecordedActivity, TeacherSource};
pub use watch::{Margins, WatchOptions, WatchOutcome, watch, watch_source};

/// The README's example, compiled and run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
