//! Measure the edge residuals e_j of true and false edges across n, ε, sampling step and
//! observation noise: the data behind the default edge threshold.
//!
//! `cargo run --release -p learning --example edge_margins -- [n] [epsilon] [dt] [noise] [teachers]`

use learning::{Learner, LearnerConfig};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wlc::{Couplings, Network, Pathway, Solver, Tolerances, initial_state};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let n = args.first().copied().unwrap_or(6.0) as usize;
    let epsilon = args.get(1).copied().unwrap_or(1e-4);
    let dt = args.get(2).copied().unwrap_or(0.05);
    let noise = args.get(3).copied().unwrap_or(0.0);
    let teachers = args.get(4).copied().unwrap_or(20.0) as u64;
    let (mut max_true, mut min_false) = (0.0f64, f64::INFINITY);
    let (mut failures, mut worst_iter) = (0, 0);
    for seed in 0..teachers {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let pathway = Pathway::random_cycle(n, seed).unwrap();
        let alpha: Vec<f64> = (0..n).map(|_| rng.random_range(0.1..0.9)).collect();
        let gamma0: Vec<f64> = (0..n).map(|_| rng.random_range(0.05..2.0)).collect();
        let teacher =
            Network::new(pathway.clone(), Couplings::teacher(alpha).unwrap(), epsilon).unwrap();
        let first = rng.random_range(0..n);
        let mut solver = Solver::new(
            teacher,
            0.0,
            &initial_state(n, first, epsilon),
            Tolerances::default(),
        )
        .unwrap();
        let mut cfg = LearnerConfig::new(epsilon, gamma0);
        cfg.own_network = false;
        cfg.criterion.threshold = -1.0; // accept nothing: we read the raw residuals
        cfg.criterion.adapt_to_noise = false;
        let mut learner = Learner::new(cfg).unwrap();
        let mut x = vec![0.0; n];
        let mut t = 0.0;
        let mut rngn = ChaCha8Rng::seed_from_u64(seed + 1000);
        let mut reports = Vec::new();
        while reports.len() < n + 1 {
            t += dt;
            solver.sample(t, &mut x).unwrap();
            if noise > 0.0 {
                for v in x.iter_mut() {
                    // Box–Muller normal noise.
                    let (u1, u2): (f64, f64) = (rng_unit(&mut rngn), rng_unit(&mut rngn));
                    *v += noise * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                }
            }
            if let Some(r) = learner.observe(t, &x).unwrap() {
                reports.push(r);
            }
        }
        // Nothing was accepted; classify by the truth instead.
        for r in &reports {
            for (j, f) in r.fits.iter().enumerate() {
                if r.sigma[j] == pathway.successor(j) {
                    max_true = max_true.max(f.residual);
                } else {
                    min_false = min_false.min(f.residual);
                }
            }
        }
        let _ = (&mut failures, &mut worst_iter);
    }
    println!(
        "n={n} eps={epsilon:e} dt={dt} noise={noise:e}: max e(true) = {max_true:.3e}, min e(false) = {min_false:.3e}, ratio = {:.3e}",
        min_false / max_true
    );
}

fn rng_unit(rng: &mut ChaCha8Rng) -> f64 {
    rng.random_range(f64::MIN_POSITIVE..1.0)
}
