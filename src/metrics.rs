//! Numbers a pair run is judged by, computed from its recordings (times in seconds).

use wlc::Switch;

/// First sample time after which `ok(sample)` holds until the end; `None` if it fails at the end.
pub fn settled_from<T>(times: &[f64], values: &[T], ok: impl Fn(&T) -> bool) -> Option<f64> {
    let mut since = None;
    for (t, v) in times.iter().zip(values) {
        if ok(v) {
            since.get_or_insert(*t);
        } else {
            since = None;
        }
    }
    since
}

/// [`settled_from`] as a stream: push each sample's time and whether it is fine.
///
/// ```
/// let mut s = mimic::metrics::Settled::default();
/// for (t, ok) in [(0.0, false), (1.0, true), (2.0, false), (3.0, true), (4.0, true)] {
///     s.push(t, ok);
/// }
/// assert_eq!(s.since(), Some(3.0));
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Settled {
    since: Option<f64>,
}

impl Settled {
    /// One sample.
    pub fn push(&mut self, t: f64, ok: bool) {
        if ok {
            self.since.get_or_insert(t);
        } else {
            self.since = None;
        }
    }

    /// The time from which every sample was fine; `None` if the last was not.
    pub fn since(&self) -> Option<f64> {
        self.since
    }
}

/// Least-squares slope of `ln y` against `t` (points with y > floor only): the exponential
/// rate at which y decays is minus this.
pub fn log_slope(points: &[(f64, f64)], floor: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.1 > floor)
        .map(|&(t, y)| (t, y.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mt = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let cov: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let var: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    (var > 0.0).then(|| cov / var)
}

/// When the learner's own network locked to the teacher up to a constant phase lag (paper
/// eq. 7): the start of the trailing run of learner switches each of which repeats a teacher
/// switch (same from → to) with the same lag, within `tol` seconds, as the last one.
pub fn lock_time(teacher: &[Switch], learner: &[Switch], tol: f64) -> Option<f64> {
    let lag_of = |s: &Switch| {
        teacher
            .iter()
            .rev()
            .find(|t| t.from == s.from && t.to == s.to && t.t <= s.t + tol)
            .map(|t| s.t - t.t)
    };
    let last = learner.last()?;
    let final_lag = lag_of(last)?;
    let mut start = None;
    for s in learner.iter().rev() {
        match lag_of(s) {
            Some(lag) if (lag - final_lag).abs() <= tol => start = Some(s.t),
            _ => break,
        }
    }
    start
}

/// The cycle of successors `sigma` (0-based) written as users do: 1-based, starting at
/// `first` (0-based), each remaining cycle appended after.
pub fn order_from(sigma: &[usize], first: usize) -> Vec<usize> {
    let n = sigma.len();
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let starts = std::iter::once(first).chain(0..n);
    for s in starts {
        let mut j = s;
        while !seen[j] {
            seen[j] = true;
            order.push(j + 1);
            j = sigma[j];
        }
    }
    order
}

/// max_j |γ_j − α_j|: how far learned couplings are from the teacher's.
///
/// ```
/// assert_eq!(mimic::metrics::max_abs_error(&[0.25, 0.75], &[0.5, 0.5]), 0.25);
/// ```
pub fn max_abs_error(gamma: &[f64], alpha: &[f64]) -> f64 {
    gamma
        .iter()
        .zip(alpha)
        .map(|(g, a)| (g - a).abs())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settles_and_slopes() {
        let t = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(
            settled_from(&t, &[5.0, 0.5, 2.0, 0.1], |v| *v < 1.0),
            Some(3.0)
        );
        let pts: Vec<(f64, f64)> = (0..10)
            .map(|k| (k as f64, (-0.3 * k as f64).exp()))
            .collect();
        assert!((log_slope(&pts, 0.0).unwrap() + 0.3).abs() < 1e-12);
        assert_eq!(order_from(&[2, 0, 1], 0), vec![1, 3, 2]);
        assert_eq!(order_from(&[1, 0, 3, 2], 2), vec![3, 4, 1, 2]);
    }

    #[test]
    fn lock_is_the_start_of_the_constant_lag_run() {
        let sw = |t, from, to| Switch { t, from, to };
        let teacher: Vec<Switch> = (0..6)
            .map(|k| sw(k as f64 * 10.0, k % 2, (k + 1) % 2))
            .collect();
        let learner = vec![
            sw(3.0, 0, 1),
            sw(17.0, 1, 0),
            sw(22.0, 0, 1),
            sw(32.0, 1, 0),
            sw(42.0, 0, 1),
        ];
        assert_eq!(lock_time(&teacher, &learner, 0.5), Some(22.0));
    }
}
