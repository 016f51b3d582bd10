//! Measure the edge residuals e_j of true and false edges across n, ε, sampling step and
//! observation noise: the data behind the default edge threshold.
//!
//! `cargo run --release -p mimic-engine --example edge_margins -- [n] [epsilon] [dt] [noise] [teachers]`

use engine::{Clock, Observation, Observer, Run, StopReason, TeacherSource};
use learning::{IterationReport, Learner, LearnerConfig};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wlc::{Couplings, Network, Pathway, initial_state};

/// Every interval report, in order.
#[derive(Default)]
struct Reports(Vec<IterationReport>);

impl Observer for Reports {
    fn interval(&mut self, r: &IterationReport, _: &Learner) {
        self.0.push(r.clone());
    }
}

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
    for seed in 0..teachers {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let pathway = Pathway::random_cycle(n, seed).unwrap();
        let alpha: Vec<f64> = (0..n).map(|_| rng.random_range(0.1..0.9)).collect();
        let gamma0: Vec<f64> = (0..n).map(|_| rng.random_range(0.05..2.0)).collect();
        let teacher =
            Network::new(pathway.clone(), Couplings::teacher(alpha).unwrap(), epsilon).unwrap();
        let first = rng.random_range(0..n);
        let source = TeacherSource::network(teacher, &initial_state(n, first, epsilon))
            .unwrap()
            .untracked();
        let mut cfg = LearnerConfig::new(epsilon, gamma0);
        cfg.criterion.threshold = -1.0; // accept nothing: we read the raw residuals
        cfg.criterion.adapt_to_noise = false;
        let mut reports = Reports::default();
        Run::new(source, Clock::steps(dt))
            .learner(
                Learner::new(cfg).unwrap(),
                Observation::noisy(noise, seed + 1000),
            )
            .own_network(false)
            .observer(&mut reports)
            .stop_when(|l, _| (l.intervals() > n).then_some(StopReason::PeriodsDone))
            .run()
            .unwrap();
        let reports = reports.0;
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
    }
    println!(
        "n={n} eps={epsilon:e} dt={dt} noise={noise:e}: max e(true) = {max_true:.3e}, min e(false) = {min_false:.3e}, ratio = {:.3e}",
        min_false / max_true
    );
}
