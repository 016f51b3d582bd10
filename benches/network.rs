//! Right-hand side and one-period integration, structured (O(n)) vs dense (faer), for
//! n = 6, 13, 100, 1000, the two Runge–Kutta pairs on one period, and the full integrator
//! against the active set at n = 100 and 1000, and a sampled period integrated against played
//! back (n = 13, 200). `cargo bench --bench network`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wlc::{
    ActiveSetSolver, Couplings, DenseNetwork, Integration, LogSystem, MeasureOptions, Method,
    Network, NetworkSolver, Pathway, PeriodicSolver, Solver, SparseSample, Tolerances,
    initial_state, measure_durations,
};

fn network(n: usize) -> Network {
    let alpha = (0..n)
        .map(|j| 0.2 + 0.6 * j as f64 / (n - 1) as f64)
        .collect();
    Network::new(
        Pathway::ascending(n).unwrap(),
        Couplings::teacher(alpha).unwrap(),
        1e-5,
    )
    .unwrap()
}

fn rhs(c: &mut Criterion) {
    let mut g = c.benchmark_group("rhs_log");
    for n in [6, 13, 100, 1000] {
        let net = network(n);
        let dense = DenseNetwork::new(net.coupling_matrix(), 1e-5).unwrap();
        let u: Vec<f64> = (0..n).map(|j| -(((j * 7) % 11) as f64)).collect();
        let (mut x, mut du) = (vec![0.0; n], vec![0.0; n]);
        g.bench_with_input(BenchmarkId::new("structured", n), &n, |b, _| {
            b.iter(|| net.rhs_log(black_box(&u), &mut x, &mut du))
        });
        g.bench_with_input(BenchmarkId::new("dense", n), &n, |b, _| {
            b.iter(|| dense.rhs_log(black_box(&u), &mut x, &mut du))
        });
    }
    g.finish();
}

fn one_period(c: &mut Criterion) {
    let mut g = c.benchmark_group("one_period");
    g.sample_size(10);
    for n in [6, 13, 100, 1000] {
        let net = network(n);
        let period = measure_durations(&net, &MeasureOptions::default())
            .unwrap()
            .period;
        let x0 = initial_state(n, 0, 1e-5);
        g.bench_with_input(BenchmarkId::new("structured", n), &n, |b, _| {
            b.iter(|| {
                let mut s = Solver::new(net.clone(), 0.0, &x0, Tolerances::default()).unwrap();
                s.advance_to(period).unwrap();
                black_box(s.u()[0])
            })
        });
        // Dense n = 1000 costs a 10⁶-entry product per stage, ~55× the structured right-hand
        // side: one period would take minutes, so the dense path is timed at n ≤ 100 only.
        if n <= 100 {
            let dense = DenseNetwork::new(net.coupling_matrix(), 1e-5).unwrap();
            g.bench_with_input(BenchmarkId::new("dense", n), &n, |b, _| {
                b.iter(|| {
                    let mut s =
                        Solver::new(dense.clone(), 0.0, &x0, Tolerances::default()).unwrap();
                    s.advance_to(period).unwrap();
                    black_box(s.u()[0])
                })
            });
        }
    }
    g.finish();
}

fn one_period_by_method(c: &mut Criterion) {
    let mut g = c.benchmark_group("one_period_by_method");
    g.sample_size(10);
    for n in [13, 100] {
        let net = network(n);
        let period = measure_durations(&net, &MeasureOptions::default())
            .unwrap()
            .period;
        let x0 = initial_state(n, 0, 1e-5);
        for (name, method) in [("dopri5", Method::Dopri5), ("dop853", Method::Dop853)] {
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    let tol = Tolerances::default();
                    let mut s = Solver::with_method(net.clone(), 0.0, &x0, tol, method).unwrap();
                    s.advance_to(period).unwrap();
                    black_box(s.u()[0])
                })
            });
        }
    }
    g.finish();
}

/// One period of the full integrator against the active set (`wlc::ActiveSetSolver`), both
/// from the same start, in one run: the ratio is the active set's gain.
fn one_period_by_integration(c: &mut Criterion) {
    let mut g = c.benchmark_group("one_period_by_integration");
    g.sample_size(10);
    for n in [100, 1000] {
        let net = network(n);
        let period = measure_durations(&net, &MeasureOptions::default())
            .unwrap()
            .period;
        let x0 = initial_state(n, 0, 1e-5);
        let tol = Tolerances::default();
        g.bench_with_input(BenchmarkId::new("full", n), &n, |b, _| {
            b.iter(|| {
                let mut s = Solver::new(net.clone(), 0.0, &x0, tol).unwrap();
                s.advance_to(period).unwrap();
                black_box(s.u()[0])
            })
        });
        g.bench_with_input(BenchmarkId::new("active-set", n), &n, |b, _| {
            b.iter(|| {
                let mut s = ActiveSetSolver::new(net.clone(), 0.0, &x0, tol).unwrap();
                s.advance_to(period).unwrap();
                black_box(s.u_of(0))
            })
        });
    }
    g.finish();
}

/// One period sampled every 0.1 time units as a learner watches it, integrated live against
/// played back from the recorded cycle (`wlc::PeriodicSolver`), in one run: each iteration
/// takes the next period of the same solver, so both are measured on the limit cycle.
fn sampled_period_by_source(c: &mut Criterion) {
    let mut g = c.benchmark_group("sampled_period_by_source");
    g.sample_size(20);
    for (n, integration) in [(13, Integration::Full), (200, Integration::ActiveSet)] {
        let net = network(n);
        let x0 = initial_state(n, 0, 1e-5);
        let start = || {
            NetworkSolver::new(net.clone(), 0.0, &x0, Tolerances::default(), integration).unwrap()
        };
        let mut played = PeriodicSolver::new(start());
        let period = played.close().unwrap().expect("the cycle closes");
        let samples = (period / 0.1) as usize;
        let mut live = PeriodicSolver::integrated(start());
        for (name, solver) in [("integrated", &mut live), ("played back", &mut played)] {
            let mut t = solver.t();
            let (mut x, mut sparse) = (vec![0.0; n], SparseSample::default());
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    for _ in 0..samples {
                        t += 0.1;
                        while solver.t() < t {
                            solver.step().unwrap();
                        }
                        if !solver.sparse_sample(t, &mut sparse) {
                            solver.dense_x(t, &mut x);
                        }
                    }
                    black_box((x[0], sparse.sum))
                })
            });
        }
    }
    g.finish();
}

criterion_group!(
    benches,
    rhs,
    one_period,
    one_period_by_method,
    one_period_by_integration,
    sampled_period_by_source
);
criterion_main!(benches);
