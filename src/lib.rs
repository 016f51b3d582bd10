//! # mimic — one machine learns a sequence of behaviours by watching another
//!
//! The front door of the workspace: a TOML config ([`config`]) describes a teacher (and a
//! learner) and names a backend from the [`Registry`] of plug-ins; [`session`] wires them into
//! the [`engine`]'s run and writes the outputs; [`cli`] is the `mimic` command line, which a
//! third party rebuilds with plug-ins of its own ([`cli::main_with`]). The science lives in the
//! crates [`wlc`] (the decision network) and `learning`; behaviours in `motifs-robot` and
//! `motifs-audio`.
//!
//! ```
//! use mimic::config::Config;
//! let cfg = Config::parse(std::path::Path::new("pair.toml"), r#"
//!     [teacher]
//!     order = [1, 3, 2]
//!     alpha = [0.2, 0.6, 0.8]
//! "#).unwrap();
//! let dir = std::env::temp_dir().join("mimic-doc-example");
//! let _ = std::fs::remove_dir_all(&dir);
//! let result = mimic::session::run(&cfg, &dir).unwrap();
//! assert_eq!(result.summary.teacher.observed_order, vec![1, 3, 2]);
//! ```
#![warn(missing_docs)]
// `!(v > 0.0)` is deliberate throughout: unlike `v <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod activity;
pub mod cli;
mod command;
pub mod config;
mod console;
mod drive;
pub mod error;
#[cfg(test)]
mod figure_layout;
mod figures;
pub mod interrupt;
pub mod learned;
pub mod live;
mod lock;
mod logging;
pub mod metrics;
#[cfg(feature = "microphone")]
mod microphone;
pub mod plan;
#[cfg(feature = "playback")]
mod playback;
pub mod program;
mod recorder;
pub mod registry;
mod report;
mod rhythm;
pub mod session;
mod staging;
pub mod summary;
pub mod sweep;
mod teacher;

pub use engine;
pub use registry::Registry;
pub use wlc;
