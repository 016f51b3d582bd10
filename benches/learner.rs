//! The learner's cost per observation: `cargo bench --bench learner`. The same 3-neuron
//! teacher and samples as the Python package's `Learner.observe_many` measurement in the
//! README, so the ratio is the binding's overhead; and a 1000-neuron teacher on its active set
//! observed as full vectors and as sparse samples (`Learner::observe_sparse`): the same
//! samples, the ratio is what sparse observation saves.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use learning::{Learner, LearnerConfig};
use std::hint::black_box;
use wlc::{
    ActiveSetSolver, Couplings, Network, Pathway, Solver, SparseSample, Tolerances, initial_state,
};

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

/// 4000 samples (200 time units, about ten switches) of a 1000-neuron teacher on its active
/// set, each as the full vector and as the sparse sample.
fn samples_1000() -> (Vec<Vec<f64>>, Vec<SparseSample>) {
    let n = 1000;
    let alpha: Vec<f64> = (0..n).map(|j| 0.2 + 0.6 * j as f64 / n as f64).collect();
    let net = Network::new(
        Pathway::random_cycle(n, 7).unwrap(),
        Couplings::teacher(alpha).unwrap(),
        1e-4,
    )
    .unwrap();
    let mut solver =
        ActiveSetSolver::new(net, 0.0, &initial_state(n, 0, 1e-4), Tolerances::default()).unwrap();
    solver.advance_to(500.0).unwrap();
    let (mut dense, mut sparse) = (Vec::new(), Vec::new());
    for k in 0..4000 {
        let t = 500.0 + k as f64 * 0.05;
        solver.advance_to(t).unwrap();
        let mut x = vec![0.0; n];
        solver.dense_x(t, &mut x);
        let mut s = SparseSample::default();
        solver.sparse_sample(t, &mut s);
        dense.push(x);
        sparse.push(s);
    }
    (dense, sparse)
}

fn observe_1000(c: &mut Criterion) {
    let (dense, sparse) = samples_1000();
    let gamma0 = vec![0.5; 1000];
    let mut g = c.benchmark_group("learner_observe_1000_neurons");
    g.throughput(Throughput::Elements(dense.len() as u64));
    g.sample_size(10);
    g.bench_function("full_vectors", |b| {
        b.iter(|| {
            let mut l = Learner::new(LearnerConfig::new(1e-4, gamma0.clone())).unwrap();
            for (s, x) in sparse.iter().zip(&dense) {
                black_box(l.observe(s.t, x).unwrap());
            }
            black_box(l.gamma()[0])
        })
    });
    g.bench_function("sparse_samples", |b| {
        b.iter(|| {
            let mut l = Learner::new(LearnerConfig::new(1e-4, gamma0.clone())).unwrap();
            for s in &sparse {
                black_box(l.observe_sparse(s).unwrap());
            }
            l.settle();
            black_box(l.gamma()[0])
        })
    });
    g.finish();
}

criterion_group!(benches, observe, observe_1000);
criterion_main!(benches);
