//! The learner fed active-set samples ([`Learner::observe_sparse`]) is the learner fed the
//! same samples as full vectors: the same intervals and decisions, fits and γ to rounding
//! of the closed forms.

use learning::{IterationReport, Learner, LearnerConfig};
use wlc::{ActiveSetSolver, Couplings, Network, Pathway, SparseSample, Tolerances, initial_state};

/// |a − b| relative to max(1, |a|).
fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(1.0)
}

struct Gaps {
    gamma: f64,
    intercept: f64,
    residual: f64,
    false_residual: f64,
    mean_p: f64,
    intervals: usize,
}

/// A random teacher of size n watched by two learners for `periods` rough periods.
fn compare(n: usize, seed: u64, dt: f64, time: f64) -> Gaps {
    let pathway = Pathway::random_cycle(n, seed).unwrap();
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut uniform = |lo: f64, hi: f64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let alpha: Vec<f64> = (0..n).map(|_| uniform(0.1, 0.9)).collect();
    let gamma0: Vec<f64> = (0..n).map(|_| uniform(0.05, 2.5)).collect();
    let net = Network::new(pathway, Couplings::teacher(alpha).unwrap(), 1e-4).unwrap();
    let mut teacher =
        ActiveSetSolver::new(net, 0.0, &initial_state(n, 0, 1e-4), Tolerances::default()).unwrap();
    let cfg = LearnerConfig::new(1e-4, gamma0);
    let (mut dense, mut sparse) = (
        Learner::new(cfg.clone()).unwrap(),
        Learner::new(cfg).unwrap(),
    );
    let (mut x, mut s) = (vec![0.0; n], SparseSample::default());
    let mut gaps = Gaps {
        gamma: 0.0,
        intercept: 0.0,
        residual: 0.0,
        false_residual: 0.0,
        mean_p: 0.0,
        intervals: 0,
    };
    let steps = (time / dt) as usize;
    for k in 0..=steps {
        let t = k as f64 * dt;
        teacher.advance_to(t).unwrap();
        teacher.dense_x(t, &mut x);
        teacher.sparse_sample(t, &mut s);
        let a: Option<IterationReport> = dense.observe(t, &x).unwrap();
        let b = sparse.observe_sparse(&s).unwrap();
        assert_eq!(
            a.is_some(),
            b.is_some(),
            "n {n}: an interval ended in one learner only at t = {t}"
        );
        if let (Some(a), Some(b)) = (a, b) {
            gaps.intervals += 1;
            assert_eq!(a.sigma, b.sigma);
            assert_eq!(
                a.newly_found, b.newly_found,
                "n {n} iteration {}",
                a.iteration
            );
            assert_eq!(a.wrong, b.wrong, "n {n} iteration {}", a.iteration);
            for (j, (fa, fb)) in a.fits.iter().zip(&b.fits).enumerate() {
                let accepted = !a.wrong.iter().any(|e| e.0 == j);
                if accepted {
                    // The teacher's edges: α̂, and a residual at the sampling error's level, which
                    // is the rounding of γ's variance once that is large (wrong γ far off).
                    gaps.intercept = gaps.intercept.max((fa.intercept - fb.intercept).abs());
                    gaps.residual = gaps
                        .residual
                        .max((fa.residual - fb.residual).abs() / fa.variance.max(1.0));
                } else {
                    gaps.false_residual = gaps
                        .false_residual
                        .max(((fa.residual - fb.residual) / fa.residual).abs());
                }
                gaps.mean_p = gaps.mean_p.max(((fa.mean_p - fb.mean_p) / fa.mean_p).abs());
            }
            for (ga, gb) in dense.gamma().iter().zip(sparse.gamma()) {
                gaps.gamma = gaps.gamma.max(relative(*ga, *gb));
            }
        }
        if k % 997 == 0 {
            for j in 0..n {
                gaps.gamma = gaps
                    .gamma
                    .max(relative(dense.gamma()[j], sparse.gamma_of(j)));
            }
        }
    }
    sparse.settle();
    for (ga, gb) in dense.gamma().iter().zip(sparse.gamma()) {
        gaps.gamma = gaps.gamma.max(relative(*ga, *gb));
    }
    gaps
}

#[test]
fn sparse_samples_teach_what_full_vectors_teach() {
    for (n, seed, time) in [
        (20usize, 1u64, 8_000.0),
        (60, 2, 30_000.0),
        (60, 3, 30_000.0),
    ] {
        let g = compare(n, seed, 0.1, time);
        println!(
            "n {n} seed {seed}: {} intervals, γ gap {:.1e} (relative to max(1, |γ|)), accepted edges' α̂ {:.1e} and residual {:.1e} (relative to max(1, var γ)), rejected edges' residual {:.1e} relative, ⟨p⟩ {:.1e} relative",
            g.intervals, g.gamma, g.intercept, g.residual, g.false_residual, g.mean_p
        );
        assert!(g.intervals >= 5, "n {n}: only {} intervals", g.intervals);
        assert!(g.gamma < 1e-11, "n {n}: γ gap {:e}", g.gamma);
        assert!(g.intercept < 1e-9, "n {n}: intercept gap {:e}", g.intercept);
        assert!(g.residual < 1e-12, "n {n}: residual gap {:e}", g.residual);
        assert!(
            g.false_residual < 1e-6,
            "n {n}: rejected residual gap {:e}",
            g.false_residual
        );
        assert!(g.mean_p < 1e-10, "n {n}: ⟨p⟩ gap {:e}", g.mean_p);
    }
}
