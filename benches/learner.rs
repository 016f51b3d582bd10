//! The learner's cost per observation: `cargo bench --bench learner`. The same 3-neuron
//! teacher and samples as the Python package's `Learner.observe_many` measurement in the
//! README, so the ratio is the binding's overhead.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use learning::{Learner, LearnerConfig};
use std::hint::black_box;
use wlc::{Couplings, Network, Pathway, Solver, Tolerances, initial_state};

fn samples() -> (Vec<f64>, Vec<Vec<f64>>) {
    let net = Network::new(
        Pathway::from_order(&[1, 3, 2]).unwrap(),
        Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(),
        1e-4,
    )
    .unwrap();
    let mut solver =
        Solver::new(net, 0.0, &initial_state(3, 0, 1e-4), Tolerances::default()).unwrap();
    let t: Vec<f64> = (0..40_000).map(|k| k as f64 * 0.05).collect();
    let x = t
        .iter()
        .map(|&tk| {
            let mut x = vec![0.0; 3];
            solver.sample(tk, &mut x).unwrap();
            x
        })
        .collect();
    (t, x)
}

fn observe(c: &mut Criterion) {
    let (t, x) = samples();
    let mut g = c.benchmark_group("learner_observe_3_neurons");
    g.throughput(Throughput::Elements(t.len() as u64));
    g.sample_size(20);
    g.bench_function("40000_samples", |b| {
        b.iter(|| {
            let mut l = Learner::new(LearnerConfig::new(1e-4, vec![1.6, 0.1, 2.3])).unwrap();
            for (tk, xk) in t.iter().zip(&x) {
                black_box(l.observe(*tk, xk).unwrap());
            }
            black_box(l.gamma()[0])
        })
    });
    g.finish();
}

criterion_group!(benches, observe);
criterion_main!(benches);
