//! The teacher: its network built from the config (calibrated when durations are given), its
//! measured rhythm and its recorded activity.

use crate::config::{Config, DEFAULT_TIME_SCALE_S, TeacherRhythm};
use crate::error::Result;
use wlc::{
    ActivityTrace, CalibrateOptions, Calibration, Couplings, Durations, LogSystem, MeasureOptions,
    Network, Solver, Switch, SwitchTracker, Tolerances, calibrate, initial_state,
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
}

impl Teacher {
    /// Build the teacher of `cfg`: α as given, or calibrated from `teacher.durations_s`.
    ///
    /// # Errors
    /// Calibration or measurement failures (an unreachable duration, a network that settles).
    pub fn from_config(cfg: &Config) -> Result<Self> {
        let pathway = cfg.teacher.pathway.clone();
        let (couplings, time_scale_s, calibration) = match &cfg.teacher.rhythm {
            TeacherRhythm::Alpha(alpha) => (
                alpha.clone(),
                cfg.time_scale_s.unwrap_or(DEFAULT_TIME_SCALE_S),
                None,
            ),
            TeacherRhythm::Durations(d) => {
                let c = calibrate(
                    &pathway,
                    d,
                    cfg.epsilon,
                    cfg.time_scale_s,
                    &CalibrateOptions::default(),
                )
                .map_err(|e| match e {
                    wlc::WlcError::UnreachableDuration { .. } => {
                        crate::error::MimicError::Infeasible {
                            file: cfg.path.clone(),
                            key: "teacher.durations_s",
                            message: e.to_string(),
                        }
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
        let durations = measure_durations(&network, &MeasureOptions::default())?;
        Ok(Self {
            network,
            time_scale_s,
            durations,
            calibration,
        })
    }

    /// The period in seconds.
    pub fn period_s(&self) -> f64 {
        self.durations.period * self.time_scale_s
    }

    /// A solver of the teacher's network from its initial state, default tolerances.
    ///
    /// # Errors
    /// Never for a valid teacher; the integrator's error type otherwise.
    pub fn solver(&self) -> Result<Solver<Network>> {
        Ok(Solver::new(
            self.network.clone(),
            0.0,
            &self.initial_state(),
            Tolerances::default(),
        )?)
    }

    /// The teacher's initial state: its first motif on (see [`wlc::initial_state`]).
    pub fn initial_state(&self) -> Vec<f64> {
        let first = self.network.pathway().order()[0] - 1;
        initial_state(self.network.len(), first, self.network.epsilon())
    }
}

/// Activity sampled at a fixed rate plus every switch, located on the dense output.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    /// Samples (seconds, activity).
    pub trace: ActivityTrace,
    /// Switches, times in seconds.
    pub switches: Vec<Switch>,
    /// The winner at t = 0 (0-based).
    pub first_winner: usize,
    /// Largest activity seen (the invariant x ≤ 1 + ε, checked by tests).
    pub max_x: f64,
    /// Smallest activity seen (> 0 by construction of the log-coordinate integrator).
    pub min_x: f64,
}

/// Integrate `system` from `x0` for `seconds`, sampling at `rate_hz`.
///
/// # Errors
/// An integrator failure.
pub fn record<S: LogSystem>(
    system: S,
    x0: &[f64],
    seconds: f64,
    seconds_per_unit: f64,
    rate_hz: f64,
) -> Result<Recording> {
    let mut solver = Solver::new(system, 0.0, x0, Tolerances::default())?;
    let mut tracker = SwitchTracker::new(x0);
    let mut rec = Recording {
        first_winner: tracker.winner(),
        max_x: f64::NEG_INFINITY,
        min_x: f64::INFINITY,
        ..Default::default()
    };
    let samples = (seconds * rate_hz).round() as usize;
    let mut x = vec![0.0; x0.len()];
    for k in 0..=samples {
        let t_s = k as f64 / rate_hz;
        let t = t_s / seconds_per_unit;
        while solver.t() < t {
            solver.step()?;
            tracker.scan(&solver, &mut rec.switches);
        }
        solver.dense_x(t, &mut x);
        for &v in &x {
            rec.max_x = rec.max_x.max(v);
            rec.min_x = rec.min_x.min(v);
        }
        rec.trace.t.push(t_s);
        rec.trace.x.push(x.clone());
    }
    let end = samples as f64 / rate_hz / seconds_per_unit;
    rec.switches.retain(|s| s.t <= end);
    for s in &mut rec.switches {
        s.t *= seconds_per_unit;
    }
    Ok(rec)
}
