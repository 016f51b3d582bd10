//! The mimic side of `benches/scipy_baseline.py`: integrate the cycle 1→…→n for a number of
//! periods from a point on its limit cycle and print, as JSON, the start state, the onset
//! times of motif 1 and the wall time of the integration alone.
//!
//! `cargo run --release --example integrate_periods -- N PERIODS EPSILON RTOL [REPEATS] [METHOD]
//! [INTEGRATION]`
//!
//! The timed integration runs REPEATS times (default 3) and the shortest wall time is
//! reported: the usual guard against a shared machine's noise. METHOD is `dop853` (default)
//! or `dopri5`; INTEGRATION is `full` (default) or `active-set` (DOP853 on the active set,
//! `wlc::ActiveSetSolver`).

use std::time::Instant;
use wlc::{
    ActiveSetSolver, Couplings, Integration, MeasureOptions, Method, Network, Pathway, Solver,
    Stats, Switch, SwitchTracker, Tolerances, initial_state, measure_durations,
};

/// The α of the comparison: spread evenly over [0.2, 0.8] along the neurons.
fn alpha(n: usize) -> Vec<f64> {
    (0..n)
        .map(|j| 0.2 + 0.6 * j as f64 / (n - 1) as f64)
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().map_or(Ok(13), |s| s.parse())?;
    let periods: usize = args.get(1).map_or(Ok(100), |s| s.parse())?;
    let epsilon: f64 = args.get(2).map_or(Ok(1e-5), |s| s.parse())?;
    let rtol: f64 = args.get(3).map_or(Ok(1e-8), |s| s.parse())?;
    let repeats: usize = args.get(4).map_or(Ok(3), |s| s.parse())?;
    let method = match args.get(5).map(String::as_str) {
        None | Some("dop853") => Method::Dop853,
        Some("dopri5") => Method::Dopri5,
        Some(other) => return Err(format!("METHOD: {other:?}, allowed dop853 or dopri5").into()),
    };
    let integration = match args.get(6).map(String::as_str) {
        None | Some("full") => Integration::Full,
        Some("active-set") => Integration::ActiveSet,
        Some(other) => {
            return Err(format!("INTEGRATION: {other:?}, allowed full or active-set").into());
        }
    };
    let net = Network::new(
        Pathway::ascending(n)?,
        Couplings::teacher(alpha(n))?,
        epsilon,
    )?;
    let period = measure_durations(&net, &MeasureOptions::default())?.period;
    // A point on the limit cycle: the state at the 3rd onset of motif 1 from the default start.
    let mut solver = Solver::new(
        net.clone(),
        0.0,
        &initial_state(n, 0, epsilon),
        Tolerances::default(),
    )?;
    let mut tracker = SwitchTracker::new(&solver.x());
    let mut switches: Vec<Switch> = Vec::new();
    while switches.iter().filter(|s| s.to == 0).count() < 3 {
        solver.step()?;
        tracker.scan(&solver, &mut switches);
    }
    let t_on = switches
        .iter()
        .filter(|s| s.to == 0)
        .nth(2)
        .map_or(0.0, |s| s.t);
    let mut x0 = vec![0.0; n];
    solver.dense_x(t_on, &mut x0);
    // The timed run: the same tolerance on ln x as SciPy's rtol on x, no step cap beyond what
    // switch location needs.
    let tol = Tolerances {
        atol: rtol,
        rtol,
        max_step: 2.0,
    };
    let t_end = periods as f64 * period + 0.5 * period;
    let mut best = f64::INFINITY;
    let mut run = None;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let outcome = match integration {
            Integration::ActiveSet => {
                let mut solver = ActiveSetSolver::new(net.clone(), 0.0, &x0, tol)?;
                onsets_until(&mut solver, ActiveSetSolver::step_towards, &x0, t_end)?
            }
            _ => {
                let mut solver = Solver::with_method(net.clone(), 0.0, &x0, tol, method)?;
                onsets_until(&mut solver, Solver::step_towards, &x0, t_end)?
            }
        };
        best = best.min(start.elapsed().as_secs_f64());
        run = Some(outcome);
    }
    let (switches, stats) = run.expect("at least one run");
    let wall = best;
    let onsets: Vec<f64> = switches.iter().filter(|s| s.to == 0).map(|s| s.t).collect();
    println!(
        "{{\"n\": {n}, \"epsilon\": {epsilon}, \"period\": {period}, \"alpha\": {:?}, \"x0\": {:?}, \"onsets\": {:?}, \"wall_s\": {wall}, \"steps\": {}, \"rhs_calls\": {}}}",
        alpha(n),
        x0,
        onsets,
        stats.accepted,
        stats.rhs_calls
    );
    Ok(())
}

/// Step to `t_end`, locating every switch; the switches and the work done.
fn onsets_until<T: wlc::Trajectory + HasStats>(
    solver: &mut T,
    step_towards: impl Fn(&mut T, f64) -> wlc::Result<f64>,
    x0: &[f64],
    t_end: f64,
) -> wlc::Result<(Vec<Switch>, Stats)> {
    let mut tracker = SwitchTracker::new(x0);
    let mut switches: Vec<Switch> = Vec::new();
    while solver.t() < t_end {
        step_towards(solver, t_end)?;
        tracker.scan(solver, &mut switches);
    }
    Ok((switches, solver.work()))
}

/// The work counters of either solver.
trait HasStats {
    fn work(&self) -> Stats;
}

impl HasStats for Solver<Network> {
    fn work(&self) -> Stats {
        self.stats()
    }
}

impl HasStats for ActiveSetSolver {
    fn work(&self) -> Stats {
        self.stats()
    }
}
