//! # motifs-robot — a Pioneer 3DX motif backend and the curvature distance D(t)
//!
//! Paper sec. V: each neuron of a WLC network drives one wheel command (go straight, turn left,
//! turn right, …) while it is the most active; the robot's path is compared with another's by
//! the curvature distance D(t), invariant to translation, rotation and phase lag.
//!
//! ```
//! use motifs_robot::{MotifKind, Platform, Robot, Selection, WheelCommand};
//! use wlc::{Couplings, Motifs, Network, Pathway, initial_state};
//! let p = Platform::default();
//! let cmd = |k, r| WheelCommand::new(k, 0.1, r, &p).unwrap();
//! let table = vec![cmd(MotifKind::Straight, None), cmd(MotifKind::Left, Some(0.17)), cmd(MotifKind::Right, Some(0.17))];
//! let net = Network::new(Pathway::from_order(&[1, 3, 2]).unwrap(),
//!     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
//! let mut robot = Robot::new(p, table, Selection::Argmax, 20.0);
//! engine::perform(net, &initial_state(3, 0, 1e-4), &mut robot, 60.0, 0.4).unwrap();
//! assert_eq!(robot.behaviour().len(), 1201);
//! ```
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
pub mod curvature;
pub mod live;
pub mod pioneer;
pub mod recognise;
pub mod robot;
#[cfg(feature = "rosbag")]
pub mod rosbag;
pub mod stage;
pub mod units;

pub use config::RobotConfig;
pub use pioneer::{CommandError, MotifKind, Platform, Pose, WheelCommand, twist};
pub use robot::{PathSample, Robot, Selection, Walls};
pub use stage::{MetricSummary, RobotPlugin, RobotStage};

/// The README's example, compiled and run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
