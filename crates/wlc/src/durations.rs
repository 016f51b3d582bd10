//! Switch times, on-times and the period, measured on the dense output (paper Fig. 2B).

use crate::error::{Result, WlcError};
use crate::integrate::{ActiveSetSolver, Integration, Solver, Tolerances};
use crate::network::{LogSystem, Network};

/// A change of the most active neuron ("winner", paper eq. 24) at time `t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// When `x_to` overtook `x_from` (model time units).
    pub t: f64,
    /// The neuron that was on (0-based).
    pub from: usize,
    /// The neuron that switched on (0-based).
    pub to: usize,
}

/// Follows `argmax_j x_j(t)` across solver steps and locates each switch by root-finding
/// `u_to(t) − u_from(t) = 0` on the step's dense output (to ~1e-13 relative in t), not at step
/// boundaries.
///
/// ```
/// use wlc::{Couplings, Network, Pathway, Solver, SwitchTracker, Tolerances};
/// let net = Network::new(Pathway::ascending(3).unwrap(),
///     Couplings::teacher(vec![0.5; 3]).unwrap(), 1e-4).unwrap();
/// let mut solver = Solver::new(net, 0.0, &[0.9, 0.05, 0.05], Tolerances::default()).unwrap();
/// let mut tracker = SwitchTracker::new(&solver.x());
/// let mut switches = Vec::new();
/// while switches.len() < 4 {
///     solver.step().unwrap();
///     tracker.scan(&solver, &mut switches);
/// }
/// assert_eq!((switches[0].from, switches[0].to), (0, 1));
/// ```
#[derive(Debug, Clone)]
pub struct SwitchTracker {
    winner: usize,
}

impl SwitchTracker {
    /// Start with the current winner of `x`.
    pub fn new(x: &[f64]) -> Self {
        Self { winner: argmax(x) }
    }

    /// The neuron currently on (0-based).
    pub fn winner(&self) -> usize {
        self.winner
    }

    /// Examine the solver's last step and push every switch inside it, in time order.
    pub fn scan<T: Trajectory>(&mut self, solver: &T, out: &mut Vec<Switch>) {
        let t_hi = solver.t();
        let mut t_lo = solver.t_prev();
        loop {
            let w = self.winner;
            let u_w_hi = solver.u_end(w);
            let mut earliest: Option<(f64, usize)> = None;
            for c in 0..solver.contenders() {
                let k = solver.contender(c);
                if k == w || solver.u_end(k) <= u_w_hi {
                    continue;
                }
                let g = |t: f64| solver.u_at(k, t) - solver.u_at(w, t);
                if g(t_lo) >= 0.0 {
                    continue; // a tie at the start of the interval was handled already
                }
                let root = find_root(g, t_lo, t_hi);
                if earliest.is_none_or(|(t, _)| root < t) {
                    earliest = Some((root, k));
                }
            }
            match earliest {
                Some((t, to)) => {
                    out.push(Switch { t, from: w, to });
                    self.winner = to;
                    t_lo = t;
                }
                None => return,
            }
        }
    }
}

/// What the switch detector reads of an integrator's last accepted step `[t_prev, t]`: the
/// neurons that can be on, and each one's `u = ln x` at the step's end and on its dense output.
/// Implemented by [`Solver`] (every neuron) and [`crate::ActiveSetSolver`] (its active set).
pub trait Trajectory {
    /// End of the last step.
    fn t(&self) -> f64;
    /// Start of the last step.
    fn t_prev(&self) -> f64;
    /// How many neurons can be the winner.
    fn contenders(&self) -> usize;
    /// The `k`-th of them (a neuron index).
    fn contender(&self, k: usize) -> usize;
    /// `u_i` at the end of the step.
    fn u_end(&self, i: usize) -> f64;
    /// `u_i(t)` on the step's dense output, `t` in `[t_prev, t]`.
    fn u_at(&self, i: usize, t: f64) -> f64;
}

impl<S: LogSystem> Trajectory for Solver<S> {
    fn t(&self) -> f64 {
        Solver::t(self)
    }
    fn t_prev(&self) -> f64 {
        Solver::t_prev(self)
    }
    fn contenders(&self) -> usize {
        self.u().len()
    }
    fn contender(&self, k: usize) -> usize {
        k
    }
    fn u_end(&self, i: usize) -> f64 {
        self.u()[i]
    }
    fn u_at(&self, i: usize, t: f64) -> f64 {
        self.dense_u_component(i, t)
    }
}

/// Index of the largest entry (the first of equals).
pub fn argmax(x: &[f64]) -> usize {
    let mut best = 0;
    for (i, &v) in x.iter().enumerate() {
        if v > x[best] {
            best = i;
        }
    }
    best
}

/// Root of `g` on `[a, b]` with `g(a) < 0 ≤ g(b)`: Illinois regula falsi, to 1e-13 relative.
fn find_root(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let (mut ga, mut gb) = (g(a), g(b));
    let tol = 1e-13 * a.abs().max(b.abs()).max(1.0);
    let mut side = 0i8;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = (a * gb - b * ga) / (gb - ga);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if gc >= 0.0 {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// Settings for [`measure_durations`].
///
/// | field | default | meaning |
/// |---|---|---|
/// | `transient_cycles` | 2 | cycles skipped before measuring |
/// | `max_quiet` | 5000 | model time without a switch after which the network counts as settled |
/// | `tolerances` | [`Tolerances::default`] | integrator settings |
/// | `x0` | `None` | initial state; default [`initial_state`] |
/// | `integration` | `Full` | how a [`Network`] is integrated ([`Integration`]) |
/// | `stop` | none | raised, the measurement stops at its next step ([`WlcError::Interrupted`]) |
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureOptions {
    /// Full cycles discarded as start-up transient.
    pub transient_cycles: usize,
    /// Longest time without a switch before reporting [`WlcError::NoSwitching`].
    pub max_quiet: f64,
    /// Integrator settings.
    pub tolerances: Tolerances,
    /// Initial activity; `None` for [`initial_state`].
    pub x0: Option<Vec<f64>>,
    /// Full or active-set integration ([`Integration`]); for a [`Network`] only.
    pub integration: Integration,
    /// Checked at every step: raised, the measurement stops with [`WlcError::Interrupted`].
    pub stop: crate::StopFlag,
}

impl Default for MeasureOptions {
    fn default() -> Self {
        Self {
            transient_cycles: 2,
            max_quiet: 5000.0,
            tolerances: Tolerances::default(),
            x0: None,
            integration: Integration::Full,
            stop: crate::StopFlag::default(),
        }
    }
}

/// The project's default start: neuron `first` on at 1 − (n−1)ε, the others at ε, i.e. the
/// saddle of `first` nudged by ε (the state the limit cycle passes next to).
pub fn initial_state(n: usize, first: usize, epsilon: f64) -> Vec<f64> {
    let mut x = vec![epsilon; n];
    x[first] = 1.0 - (n - 1) as f64 * epsilon;
    x
}

/// The measured rhythm of a network on its limit cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Durations {
    /// On-time of each neuron (0-based index), model time units; 0 for a neuron that never wins.
    pub on_time: Vec<f64>,
    /// The period (model time units) = sum of on-times.
    pub period: f64,
    /// The observed order of winners over one period, 0-based, starting at the lowest neuron.
    pub order: Vec<usize>,
    /// Switch times of the measured period (model time units), the first at `order[0]`'s onset.
    pub onsets: Vec<f64>,
    /// Relative change of the period between the last two cycles: how close to the limit cycle.
    pub cycle_change: f64,
}

impl Durations {
    /// On-times in seconds for a time scale of `seconds_per_unit`.
    pub fn seconds(&self, seconds_per_unit: f64) -> Vec<f64> {
        self.on_time.iter().map(|t| t * seconds_per_unit).collect()
    }
}

/// Integrate the network from its initial state, skip the transient and measure one period on
/// the limit cycle.
///
/// ```
/// use wlc::{measure_durations, Couplings, MeasureOptions, Network, Pathway};
/// let net = Network::new(Pathway::ascending(6).unwrap(),
///     Couplings::teacher(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3]).unwrap(), 1e-4).unwrap();
/// let d = measure_durations(&net, &MeasureOptions::default()).unwrap();
/// assert_eq!(d.order, vec![0, 1, 2, 3, 4, 5]);
/// assert!(d.on_time[4] > d.on_time[0] && d.on_time[0] > d.on_time[3]); // grows with α
/// assert!((d.on_time.iter().sum::<f64>() - d.period).abs() < 1e-9 * d.period);
/// ```
///
/// # Errors
/// [`WlcError::NoSwitching`] when the network settles, or an integrator error.
pub fn measure_durations(net: &Network, opts: &MeasureOptions) -> Result<Durations> {
    let x0 = match &opts.x0 {
        Some(x) => x.clone(),
        None => initial_state(net.len(), 0, net.epsilon()),
    };
    match opts.integration.resolve(net.epsilon(), net.len()) {
        Integration::ActiveSet => {
            let mut solver = ActiveSetSolver::new(net.clone(), 0.0, &x0, opts.tolerances)?;
            measure_on(&mut solver, ActiveSetSolver::step, &x0, opts)
        }
        _ => measure_system(net.clone(), &x0, opts),
    }
}

/// [`measure_durations`] for any [`LogSystem`] (e.g. a `DenseNetwork`, feature `dense`).
///
/// # Errors
/// As [`measure_durations`].
pub fn measure_system<S: LogSystem>(
    system: S,
    x0: &[f64],
    opts: &MeasureOptions,
) -> Result<Durations> {
    let mut solver = Solver::new(system, 0.0, x0, opts.tolerances)?;
    measure_on(&mut solver, Solver::step, x0, opts)
}

/// The measurement on any stepping [`Trajectory`].
fn measure_on<T: Trajectory>(
    solver: &mut T,
    step: impl Fn(&mut T) -> Result<f64>,
    x0: &[f64],
    opts: &MeasureOptions,
) -> Result<Durations> {
    let n = x0.len();
    let mut tracker = SwitchTracker::new(x0);
    let mut switches: Vec<Switch> = Vec::new();
    // Cycle boundaries: onsets of the first neuron that switches on.
    let mut boundaries: Vec<usize> = Vec::new();
    let mut reference: Option<usize> = None;
    let mut last_event = 0.0;
    let needed = opts.transient_cycles + 3;
    while boundaries.len() < needed {
        let before = switches.len();
        if opts.stop.raised() {
            return Err(WlcError::Interrupted { t: solver.t() });
        }
        step(solver)?;
        tracker.scan(solver, &mut switches);
        for (idx, s) in switches.iter().enumerate().skip(before) {
            last_event = s.t;
            let r = *reference.get_or_insert(s.to);
            if s.to == r {
                boundaries.push(idx);
            }
        }
        if solver.t() - last_event > opts.max_quiet {
            return Err(WlcError::NoSwitching {
                time: solver.t() - last_event,
                winner: tracker.winner() + 1,
            });
        }
    }
    let (a, b) = (boundaries[needed - 2], boundaries[needed - 1]);
    let prev = boundaries[needed - 3];
    let period = switches[b].t - switches[a].t;
    let prev_period = switches[a].t - switches[prev].t;
    let mut on_time = vec![0.0; n];
    let mut order = Vec::new();
    let mut onsets = Vec::new();
    for idx in a..b {
        let s = switches[idx];
        on_time[s.to] += switches[idx + 1].t - s.t;
        order.push(s.to);
        onsets.push(s.t);
    }
    // Present the order starting at its lowest neuron, as `Pathway::order` does.
    let start = (0..order.len()).min_by_key(|&k| order[k]).unwrap_or(0);
    order.rotate_left(start);
    onsets.rotate_left(start);
    Ok(Durations {
        on_time,
        period,
        order,
        onsets,
        cycle_change: ((period - prev_period) / period).abs(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::Couplings;
    use crate::pathway::Pathway;

    fn fig2(alpha: Vec<f64>, epsilon: f64) -> Network {
        Network::new(
            Pathway::ascending(alpha.len()).unwrap(),
            Couplings::teacher(alpha).unwrap(),
            epsilon,
        )
        .unwrap()
    }

    #[test]
    fn durations_grow_monotonically_with_alpha() {
        let mut last = 0.0;
        for k in 1..10 {
            let a = 0.1 * k as f64;
            let net = fig2(vec![0.5, a, 0.5, 0.5], 1e-4);
            let d = measure_durations(&net, &MeasureOptions::default()).unwrap();
            assert!(d.on_time[1] > last, "T_2({a}) = {} ≤ {last}", d.on_time[1]);
            last = d.on_time[1];
        }
    }

    #[test]
    fn period_is_the_sum_of_on_times_and_the_cycle_is_periodic() {
        let net = fig2(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3], 1e-4);
        let d = measure_durations(&net, &MeasureOptions::default()).unwrap();
        let sum: f64 = d.on_time.iter().sum();
        assert!((sum - d.period).abs() < 1e-12 * d.period);
        assert!(d.cycle_change < 1e-6, "{}", d.cycle_change);
        assert_eq!(d.order, vec![0, 1, 2, 3, 4, 5]);
    }

    #[test]
    fn durations_are_converged_in_the_tolerance() {
        // The default tolerances against a much tighter reference: switch times agree to ~1e-8.
        let net = fig2(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3], 1e-4);
        let d = measure_durations(&net, &MeasureOptions::default()).unwrap();
        let tight = MeasureOptions {
            tolerances: Tolerances {
                atol: 1e-13,
                rtol: 1e-13,
                max_step: 0.1,
            },
            ..Default::default()
        };
        let r = measure_durations(&net, &tight).unwrap();
        for (a, b) in d.on_time.iter().zip(&r.on_time) {
            assert!(((a - b) / b).abs() < 1e-7, "{a} vs {b}");
        }
    }

    #[test]
    fn settled_network_reports_no_switching() {
        // ε = 0.4 is far too large: the trajectory decays to an interior equilibrium.
        let net = fig2(vec![0.6, 0.5, 0.7], 0.4);
        let opts = MeasureOptions {
            max_quiet: 200.0,
            ..Default::default()
        };
        let err = measure_durations(&net, &opts).unwrap_err();
        assert!(matches!(err, WlcError::NoSwitching { .. }), "{err}");
    }

    #[test]
    fn activity_stays_positive_and_bounded() {
        let net = fig2(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3], 1e-2);
        let mut solver =
            Solver::new(net, 0.0, &initial_state(6, 0, 1e-2), Tolerances::default()).unwrap();
        let mut x = vec![0.0; 6];
        let mut t = 0.0;
        while t < 500.0 {
            t += 0.25;
            solver.sample(t, &mut x).unwrap();
            for &v in &x {
                assert!(v > 0.0 && v <= 1.0 + 1e-2, "x = {v} at t = {t}");
            }
        }
    }

    #[test]
    fn dense_output_matches_a_tight_reference_between_steps() {
        // Sampled (interpolated) values at tolerance 1e-8 against a tightly integrated
        // reference: the 7th-order dense output adds nothing visible to the step error.
        let net = fig2(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3], 1e-4);
        let x0 = initial_state(6, 0, 1e-4);
        let loose = Tolerances::uniform(1e-8);
        let mut a = Solver::new(net.clone(), 0.0, &x0, loose).unwrap();
        let mut b = Solver::new(
            net,
            0.0,
            &x0,
            Tolerances {
                atol: 1e-13,
                rtol: 1e-13,
                max_step: 0.05,
            },
        )
        .unwrap();
        let (mut xa, mut xb) = (vec![0.0; 6], vec![0.0; 6]);
        let mut worst: f64 = 0.0;
        for k in 1..400 {
            let t = k as f64 * 0.37;
            a.sample(t, &mut xa).unwrap();
            b.sample(t, &mut xb).unwrap();
            for (p, q) in xa.iter().zip(&xb) {
                worst = worst.max(((p - q) / q).abs());
            }
        }
        // Measured 2.3e-8 (the step error of tolerance 1e-8 accumulated over ~3 periods).
        assert!(worst < 1e-7, "relative dense-output error {worst}");
    }
}
