//! The teacher: its network built from the config (calibrated when durations are given) and
//! its measured rhythm.

use crate::config::{Config, DEFAULT_TIME_SCALE_S, TeacherConfig, TeacherRhythm};
use crate::error::Result;
use wlc::{
    Calibration, Couplings, Durations, MeasureOptions, Network, calibrate, initial_state,
    measure_durations,
};

/// A teacher ready to run.
#[derive(Debug, Clone)]
pub struct Teacher {
    /// Its network.
    pub network: Network,
    /// Seconds per model time unit.
    pub time_scale_s: f64,
    /// Its measured rhythm on the limit cycle.
    pub durations: Durations,
    /// The calibration, when the config gave durations.
    pub calibration: Option<Calibration>,
    /// The motif on at t = 0 (0-based): the first of the order as configured, or as heard in a
    /// recording (where the take starts).
    pub first: usize,
}

impl Teacher {
    /// Build `teacher` with the network settings of `cfg`: α as given, or calibrated from the
    /// durations.
    ///
    /// # Errors
    /// Calibration or measurement failures (an unreachable duration, a network that settles),
    /// or Ctrl-C (the process's [`crate::interrupt`] flag) while measuring.
    pub fn from_config(cfg: &Config, teacher: &TeacherConfig) -> Result<Self> {
        Self::from_config_stopping(cfg, teacher, crate::interrupt::installed())
    }

    /// [`Teacher::from_config`] stopped by `stop` (`StopFlag::default()`: never; for what is
    /// built after a run was stopped, to write its outputs).
    ///
    /// # Errors
    /// As [`Teacher::from_config`].
    pub fn from_config_stopping(
        cfg: &Config,
        teacher: &TeacherConfig,
        stop: wlc::StopFlag,
    ) -> Result<Self> {
        let measure = MeasureOptions {
            integration: cfg.integration,
            stop,
            ..MeasureOptions::default()
        };
        let pathway = teacher.pathway.clone();
        let (couplings, time_scale_s, calibration) = match &teacher.rhythm {
            TeacherRhythm::Alpha(alpha) => (
                alpha.clone(),
                cfg.time_scale_s.unwrap_or(DEFAULT_TIME_SCALE_S),
                None,
            ),
            TeacherRhythm::Durations(d) => {
                // A recorded activity was made by a network of the config's ε and time scale
                // (1 s per unit unless given): its α is calibrated at that scale, not a free one.
                let scale = match cfg.teacher {
                    crate::config::TeacherInput::Activity { .. } => {
                        Some(cfg.time_scale_s.unwrap_or(DEFAULT_TIME_SCALE_S))
                    }
                    _ => cfg.time_scale_s,
                };
                let c = calibrate(
                    &pathway,
                    d,
                    cfg.epsilon,
                    scale,
                    &wlc::CalibrateOptions {
                        measure: measure.clone(),
                        ..wlc::CalibrateOptions::default()
                    },
                )
                .map_err(|e| match e {
                    wlc::WlcError::UnreachableDuration { .. } => {
                        cfg.infeasible(cfg.rhythm_key(), e.to_string())
                    }
                    wlc::WlcError::CalibrationFailed { .. } => {
                        // Name the two motifs whose targets are furthest apart.
                        let by = |a: &(usize, &f64), b: &(usize, &f64)| a.1.total_cmp(b.1);
                        let longest = d.iter().enumerate().max_by(by).map_or((0, 0.0), |(j, v)| (j, *v));
                        let shortest = d.iter().enumerate().min_by(by).map_or((0, 0.0), |(j, v)| (j, *v));
                        cfg.infeasible(cfg.rhythm_key(), format!(
                                "{e}: one network cannot make these on-times together; motif {} ({} s) is {:.3e} times motif {} ({} s): bring the targets closer",
                                longest.0 + 1,
                                longest.1,
                                longest.1 / shortest.1,
                                shortest.0 + 1,
                                shortest.1
                            ))
                    }
                    other => other.into(),
                })?;
                (
                    Couplings::teacher(c.alpha.clone())?,
                    c.time_scale_s,
                    Some(c),
                )
            }
        };
        let network = Network::new(pathway, couplings, cfg.epsilon)?;
        // Measured as the run integrates it (the active set at large n: the same on-times
        // within 1e-9, in a time linear in n).
        let durations = measure_durations(&network, &measure).map_err(|e| match e {
            wlc::WlcError::NoSwitching { .. } => cfg.infeasible(
                "network.epsilon",
                format!("{e} (the teacher does not cycle with this ε and α)"),
            ),
            // ε so near 1/(n − 1) that the first motif starts at 1 − (n − 1)ε ≈ 0.
            wlc::WlcError::StepSizeUnderflow { .. } => cfg.infeasible(
                "network.epsilon",
                format!(
                    "the teacher network cannot be integrated at ε = {} with n = {} ({e}): the paper's ε is 1e-4; allowed ε ≪ 1/n",
                    cfg.epsilon,
                    network.len()
                ),
            ),
            other => other.into(),
        })?;
        Ok(Self {
            network,
            time_scale_s,
            durations,
            calibration,
            first: teacher.order.first().map_or(0, |m| m.saturating_sub(1)),
        })
    }

    /// The period in seconds.
    pub fn period_s(&self) -> f64 {
        self.durations.period * self.time_scale_s
    }

    /// The teacher's initial state: its first motif on (see [`wlc::initial_state`]).
    pub fn initial_state(&self) -> Vec<f64> {
        initial_state(self.network.len(), self.first, self.network.epsilon())
    }
}
