//! When the learner looks: the observation instants of a run.

/// The observation instants `t_k`, in seconds and in model time units.
///
/// Two ways to count, kept apart because they round differently and a run must be reproducible
/// bit for bit: by rate (`t_k = k / rate` seconds from k = 0, as configs say "100 Hz"), or by
/// step (`t_k = k · dt` model units from k = 1, as sweeps say "every 0.1 units").
///
/// ```
/// use engine::Clock;
/// let c = Clock::rate(100.0, 0.5);
/// assert_eq!(c.seconds(3), 0.03);
/// assert_eq!(c.model(3), 0.06);
/// let s = Clock::steps(0.1);
/// assert_eq!(s.first_index(), 1);
/// assert_eq!(s.model(2), 0.2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    kind: Kind,
    seconds_per_unit: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Rate(f64),
    Steps(f64),
}

impl Clock {
    /// `rate_hz` samples per second of behaviour, from t = 0; `seconds_per_unit` converts to
    /// model time.
    pub fn rate(rate_hz: f64, seconds_per_unit: f64) -> Self {
        Self {
            kind: Kind::Rate(rate_hz),
            seconds_per_unit,
        }
    }

    /// Every `dt` model time units from t = dt, one second per unit.
    pub fn steps(dt: f64) -> Self {
        Self {
            kind: Kind::Steps(dt),
            seconds_per_unit: 1.0,
        }
    }

    /// The first sample's index: 0 by rate, 1 by step.
    pub fn first_index(&self) -> usize {
        match self.kind {
            Kind::Rate(_) => 0,
            Kind::Steps(_) => 1,
        }
    }

    /// Samples per second of behaviour.
    pub fn rate_hz(&self) -> f64 {
        match self.kind {
            Kind::Rate(r) => r,
            Kind::Steps(dt) => 1.0 / (dt * self.seconds_per_unit),
        }
    }

    /// Seconds per model time unit.
    pub fn seconds_per_unit(&self) -> f64 {
        self.seconds_per_unit
    }

    /// Sample `k`'s time in seconds.
    pub fn seconds(&self, k: usize) -> f64 {
        match self.kind {
            Kind::Rate(r) => k as f64 / r,
            Kind::Steps(dt) => k as f64 * dt * self.seconds_per_unit,
        }
    }

    /// Sample `k`'s time in model units.
    pub fn model(&self, k: usize) -> f64 {
        match self.kind {
            Kind::Rate(_) => self.seconds(k) / self.seconds_per_unit,
            Kind::Steps(dt) => k as f64 * dt,
        }
    }

    /// The spacing of samples, seconds.
    pub fn spacing_s(&self) -> f64 {
        1.0 / self.rate_hz()
    }
}
