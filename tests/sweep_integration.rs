//! `mimic sweep` with the active-set teacher gives the full integrator's rows: the same S1
//! iterations and wiring, and periods, κ and residuals equal to rounding-level differences.

use mimic::sweep::{SweepOptions, SweepRow, derive_seed, one_teacher};
use wlc::Integration;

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
