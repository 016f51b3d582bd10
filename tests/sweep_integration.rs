//! The fast path (the teacher on its active set, the learner observing it sparsely, the two on
//! two threads) against the full path (every neuron integrated, the learner reading full
//! vectors), on random teachers of `mimic sweep`: the same rows (S1 iterations and wiring,
//! periods, κ and residuals to rounding-level differences), and the same edges found in every
//! S1 iteration, on-times to 1e-9 relative and γ within 1e-8.

use engine::{WatchOptions, watch};
use learning::LearnerConfig;
use mimic::sweep::{SweepOptions, SweepRow, derive_seed, draw_teacher, one_teacher};
use wlc::{Integration, MeasureOptions, initial_state, measure_durations};

fn options(integration: Integration) -> SweepOptions {
    SweepOptions {
        sizes: vec![],
        count: 0,
        seed: 0,
        alpha_range: (0.1, 0.9),
        epsilon: 1e-4,
        dt: 0.1,
        progress: false,
        integration,
    }
}

fn close(a: Option<f64>, b: Option<f64>, rel: f64) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => ((a - b) / a).abs() < rel,
        (None, None) => true,
        _ => false,
    }
}

fn assert_same(full: &SweepRow, fast: &SweepRow) {
    let id = format!("n {} seed {}", full.n, full.seed);
    assert_eq!(full.iterations, fast.iterations, "{id}: iterations");
    assert_eq!(full.wiring_correct, fast.wiring_correct, "{id}: wiring");
    assert!(
        close(full.periods_to_1e_3, fast.periods_to_1e_3, 1e-9),
        "{id}: {full:?} vs {fast:?}"
    );
    assert!(
        close(full.kappa, fast.kappa, 1e-8),
        "{id}: κ {full:?} vs {fast:?}"
    );
    // Residuals of rejected edges are O(1e-3) numbers from noisy fits: 1e-6 relative.
    assert!(
        close(
            Some(full.min_false_residual),
            Some(fast.min_false_residual),
            1e-6
        ),
        "{id}"
    );
    assert!(
        full.max_true_residual < 1e-9 && fast.max_true_residual < 1e-9,
        "{id}"
    );
}

#[test]
fn active_set_rows_equal_full_rows() {
    let (full, fast) = (options(Integration::Full), options(Integration::ActiveSet));
    for (n, count) in [(13usize, 3u64), (50, 2)] {
        for k in 0..count {
            let seed = derive_seed(0, n, k);
            let a = one_teacher(n, seed, &full).unwrap();
            let b = one_teacher(n, seed, &fast).unwrap();
            assert_same(&a, &b);
        }
    }
}

/// Watch teacher `seed` of size n one way; returns what was learned and the on-times.
fn learn(
    n: usize,
    seed: u64,
    integration: Integration,
    pipeline: bool,
    replay: bool,
) -> (engine::WatchOutcome, Vec<f64>) {
    let opts = options(integration);
    let drawn = draw_teacher(n, seed, &opts).unwrap();
    let measure = MeasureOptions {
        integration,
        ..MeasureOptions::default()
    };
    let durations = measure_durations(&drawn.network, &measure).unwrap();
    let watch_opts = WatchOptions {
        dt: opts.dt,
        integration,
        pipeline,
        replay,
        ..Default::default()
    };
    let out = watch(
        &drawn.network,
        &initial_state(n, drawn.first, opts.epsilon),
        LearnerConfig::new(opts.epsilon, drawn.gamma0),
        durations.period,
        &watch_opts,
    )
    .unwrap();
    (out, durations.on_time)
}

#[test]
fn the_fast_path_learns_what_the_full_path_learns() {
    for (n, seeds) in [(13usize, 3u64), (50, 3), (200, 1)] {
        for k in 0..seeds {
            let seed = derive_seed(0, n, k);
            // The fast path as `mimic sweep` takes it: the active set from 16 neurons on (the
            // full integrator below), the teacher's cycle played back, two threads for even k.
            let (full, full_on) = learn(n, seed, Integration::Full, false, false);
            let (fast, fast_on) = learn(n, seed, Integration::Auto, k % 2 == 0, true);
            let id = format!("n {n} seed {seed}");
            assert!(full.wiring_correct && fast.wiring_correct, "{id}");
            assert_eq!(full.iterations, fast.iterations, "{id}: iterations");
            assert_eq!(full.found, fast.found, "{id}: edges found per iteration");
            let on_gap = full_on
                .iter()
                .zip(&fast_on)
                .map(|(a, b)| ((a - b) / a).abs())
                .fold(0.0, f64::max);
            let gamma_gap = full
                .gamma
                .iter()
                .zip(&fast.gamma)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let (pa, pb) = (full.periods_to_tol.unwrap(), fast.periods_to_tol.unwrap());
            println!(
                "{id}: {} iterations, on-times {on_gap:.1e} relative, γ {gamma_gap:.1e}, periods to 1e-3 {pa:.6} / {pb:.6}",
                full.iterations.unwrap()
            );
            assert!(on_gap < 1e-9, "{id}: on-times differ by {on_gap:e}");
            assert!(gamma_gap < 1e-8, "{id}: γ differs by {gamma_gap:e}");
            assert!(((pa - pb) / pa).abs() < 1e-9, "{id}: periods {pa} vs {pb}");
        }
    }
}
