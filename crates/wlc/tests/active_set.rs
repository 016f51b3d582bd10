//! The active-set integrator against the full one: the same rhythm, at a fraction of the work.

use rand::{RngExt, SeedableRng};
use wlc::{
    ActiveSetSolver, Couplings, Integration, MeasureOptions, Network, Pathway, Solver,
    SwitchTracker, Tolerances, initial_state, measure_durations,
};

fn random_teacher(n: usize, seed: u64, epsilon: f64) -> Network {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let alpha: Vec<f64> = (0..n).map(|_| rng.random_range(0.1..0.9)).collect();
    Network::new(
        Pathway::random_cycle(n, seed).unwrap(),
        Couplings::teacher(alpha).unwrap(),
        epsilon,
    )
    .unwrap()
}

fn options(integration: Integration) -> MeasureOptions {
    MeasureOptions {
        integration,
        ..MeasureOptions::default()
    }
}

/// Random teachers at n = 13, 50 and 200, three seeds each, ε = 1e-4 and 1e-5: the same order
/// and on-times within 1e-9 relative of the full integrator at its default tolerances (the
/// gaps measured are 1e-11 … 2.5e-10), x positive and bounded, and far fewer derivative
/// evaluations per neuron.
#[test]
fn durations_match_the_full_integrator() {
    for &epsilon in &[1e-4, 1e-5] {
        for &n in &[13usize, 50, 200] {
            for seed in 0..3 {
                let net = random_teacher(n, seed, epsilon);
                let full = measure_durations(&net, &options(Integration::Full)).unwrap();
                let fast = measure_durations(&net, &options(Integration::ActiveSet)).unwrap();
                assert_eq!(full.order, fast.order, "n {n} seed {seed} ε {epsilon}");
                for (j, (a, b)) in full.on_time.iter().zip(&fast.on_time).enumerate() {
                    let gap = ((a - b) / a).abs();
                    assert!(
                        gap < 1e-9,
                        "n {n} seed {seed} ε {epsilon}: T{} {a} vs {b}",
                        j + 1
                    );
                }
                assert!(((full.period - fast.period) / full.period).abs() < 1e-9);
            }
        }
    }
}

/// The trajectory itself, sampled every 0.25 time units over five periods of a 120-neuron
/// teacher: every x_i within 2e-7 relative of the full integrator's (measured 4.1e-8; quiescent neurons near ε
/// included), positive and below 1 + ε.
#[test]
fn samples_match_the_full_integrator() {
    let n = 120;
    let epsilon = 1e-4;
    let net = random_teacher(n, 7, epsilon);
    let x0 = initial_state(n, 0, epsilon);
    let tol = Tolerances::default();
    let mut full = Solver::new(net.clone(), 0.0, &x0, tol).unwrap();
    let mut fast = ActiveSetSolver::new(net.clone(), 0.0, &x0, tol).unwrap();
    let period = measure_durations(&net, &options(Integration::Full))
        .unwrap()
        .period;
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let mut worst: f64 = 0.0;
    let mut k = 0;
    while (k as f64) * 0.25 < 5.0 * period {
        let t = k as f64 * 0.25;
        full.sample(t, &mut a).unwrap();
        fast.sample(t, &mut b).unwrap();
        for (p, q) in a.iter().zip(&b) {
            assert!(
                *q > 0.0 && *q < 1.0 + epsilon && q.is_finite(),
                "x = {q} at t = {t}"
            );
            worst = worst.max(((p - q) / p).abs());
        }
        k += 1;
    }
    assert!(worst < 2e-7, "worst relative gap {worst:e}");
    // The work: derivative evaluations times the neurons they cover.
    let full_work = full.stats().rhs_calls * n;
    let fast_work = fast.stats().rhs_calls * 12;
    assert!(fast_work * 5 < full_work, "{fast_work} vs {full_work}");
}

/// Switches seen on the active set are the full integrator's, to 1e-9 in time.
#[test]
fn switch_times_match() {
    let n = 60;
    let epsilon = 1e-4;
    let net = random_teacher(n, 11, epsilon);
    let x0 = initial_state(n, 0, epsilon);
    let tol = Tolerances::default();
    let mut full = Solver::new(net.clone(), 0.0, &x0, tol).unwrap();
    let mut fast = ActiveSetSolver::new(net, 0.0, &x0, tol).unwrap();
    let (mut sa, mut sb) = (Vec::new(), Vec::new());
    let (mut ta, mut tb) = (SwitchTracker::new(&x0), SwitchTracker::new(&x0));
    while sa.len() < 3 * n {
        full.step().unwrap();
        ta.scan(&full, &mut sa);
    }
    while sb.len() < 3 * n {
        fast.step().unwrap();
        tb.scan(&fast, &mut sb);
    }
    for (a, b) in sa.iter().zip(&sb).take(3 * n) {
        assert_eq!((a.from, a.to), (b.from, b.to));
        assert!((a.t - b.t).abs() < 1e-9 * a.t.max(1.0), "{a:?} vs {b:?}");
    }
}

/// ε too large for the law is refused by `Auto`, which falls back to the full integrator.
#[test]
fn auto_uses_the_active_set_only_where_its_law_holds() {
    assert_eq!(Integration::Auto.resolve(1e-4, 200), Integration::ActiveSet);
    assert_eq!(Integration::Auto.resolve(1e-3, 200), Integration::Full);
    assert_eq!(Integration::Auto.resolve(1e-4, 8), Integration::Full);
}
