//! Reference and property tests of the learner against paper Theorems 1–3 and sec. IV.

use engine::{Clock, Observation, Observer, Run, StopReason, TeacherSource, WatchOptions, watch};
use learning::{IterationReport, Learner, LearnerConfig, Phase, Rewiring};
use proptest::prelude::*;
use wlc::{Couplings, MeasureOptions, Network, Pathway, initial_state, measure_durations};

fn teacher(order: &[i64], alpha: Vec<f64>, epsilon: f64) -> Network {
    Network::new(
        Pathway::from_order(order).unwrap(),
        Couplings::teacher(alpha).unwrap(),
        epsilon,
    )
    .unwrap()
}

/// A learner (no own network) watching `net` from its first neuron every `dt`, until `stop`.
fn observe(
    net: Network,
    cfg: LearnerConfig,
    dt: f64,
    observer: &mut dyn Observer,
    stop: impl FnMut(&Learner, &engine::Sample<'_>) -> Option<StopReason>,
) -> Learner {
    let n = net.len();
    let eps = net.epsilon();
    let teacher = TeacherSource::network(net, &initial_state(n, 0, eps)).unwrap();
    Run::new(teacher, Clock::steps(dt))
        .learner(Learner::new(cfg).unwrap(), Observation::exact())
        .own_network(false)
        .observer(observer)
        .stop_when(stop)
        .run()
        .unwrap()
        .learner
        .unwrap()
}

/// Every interval report, in order.
#[derive(Default)]
struct Reports(Vec<IterationReport>);

impl Observer for Reports {
    fn interval(&mut self, r: &IterationReport, _: &Learner) {
        self.0.push(r.clone());
    }
}

/// Paper sec. IV.D / Fig. 4: the 13-neuron teacher is found in 5 iterations, 7→8 first, then
/// 10→12 and 3→5. The edges found do not depend on α (only the wiring is tested).
#[test]
fn paper_thirteen_neuron_run_finds_the_same_edges_in_five_iterations() {
    let order = [1, 10, 12, 4, 9, 13, 7, 8, 2, 6, 11, 3, 5];
    let alpha: Vec<f64> = (0..13).map(|j| 0.2 + 0.05 * j as f64).collect();
    let net = teacher(&order, alpha, 1e-4);
    let mut reports = Reports::default();
    let learner = observe(
        net,
        LearnerConfig::new(1e-4, vec![0.5; 13]),
        0.05,
        &mut reports,
        |l, s| {
            assert!(s.t < 20_000.0, "did not finish");
            matches!(l.phase(), Phase::Tuning | Phase::Converged).then_some(StopReason::Converged)
        },
    );
    let found: Vec<Vec<(usize, usize)>> = reports
        .0
        .iter()
        .map(|r| {
            let mut e: Vec<(usize, usize)> =
                r.newly_found.iter().map(|&(a, b)| (a + 1, b + 1)).collect();
            e.sort();
            e
        })
        .collect();
    assert_eq!(learner.iterations(), Some(5));
    assert_eq!(found[0], vec![(7, 8)]);
    assert_eq!(found[1], vec![(3, 5), (10, 12)]);
    let truth = Pathway::from_order(&order).unwrap();
    assert_eq!(learner.sigma(), truth.successors());
}

/// Theorem 1 (paper eq. 13): with the right wiring, max |γ − α| decays at the rate κ the
/// learner estimates; checked to 2 %.
#[test]
fn gamma_error_decays_at_the_estimated_kappa() {
    let net = teacher(&[1, 3, 2], vec![0.2, 0.6, 0.8], 1e-5);
    let mut cfg = LearnerConfig::new(1e-5, vec![1.6, 0.1, 2.3]);
    cfg.initial_order = Some(vec![0, 2, 1]);
    let alpha = [0.2, 0.6, 0.8];
    let mut ends = Vec::new();
    let mut reports = Reports::default();
    let learner = observe(net, cfg, 0.01, &mut reports, |l, s| {
        if l.events().len() > ends.len() {
            let e = l
                .gamma()
                .iter()
                .zip(alpha)
                .map(|(g, a)| (g - a).abs())
                .fold(0.0, f64::max);
            ends.push((s.t, e));
        }
        (ends.len() == 9 || s.index >= 200_000).then_some(StopReason::PeriodsDone)
    });
    let ((t0, e0), (t1, e1)) = (ends[4], ends[8]);
    let rate = (e0 / e1).ln() / (t1 - t0);
    let kappa = learner.kappa().unwrap();
    assert!(
        ((rate - kappa) / kappa).abs() < 0.02,
        "decay {rate} vs κ {kappa}"
    );
    // The paper reports κ = 0.0134 for this example; at ε = 1e-5 we measure 0.0133.
    assert!((kappa - 0.0134).abs() < 5e-4, "κ = {kappa}");
}

/// A true edge keeps γ_j = α_j fixed under the timing rule: its residual is pure sampling error.
#[test]
fn true_edges_have_residuals_at_the_sampling_error() {
    let alpha = vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3];
    let net = teacher(&[1, 2, 3, 4, 5, 6], alpha.clone(), 1e-4);
    let cfg = LearnerConfig::new(1e-4, alpha.clone());
    let learner = observe(net, cfg, 0.05, &mut Reports::default(), |_, s| {
        (s.index >= 19_999).then_some(StopReason::PeriodsDone)
    });
    for (g, a) in learner.gamma().iter().zip(&alpha) {
        assert!((g - a).abs() < 1e-5, "γ drifted from α: {g} vs {a}");
    }
    for f in learner.last_fits().unwrap() {
        assert!(f.residual < 1e-10, "{f:?}");
        assert!(
            (f.intercept
                - alpha[learner
                    .last_fits()
                    .unwrap()
                    .iter()
                    .position(|g| g == f)
                    .unwrap()])
            .abs()
                < 1e-5
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Theorem 3, combinatorially: with an exact edge oracle the shift finds any teacher cycle
    /// in at most n − 1 iterations from σ0 = 1→…→n and never creates a fixed point.
    #[test]
    fn shift_search_finds_any_cycle_within_n_minus_one(n in 3usize..60, seed in any::<u64>()) {
        let truth = Pathway::random_cycle(n, seed).unwrap();
        let mut r = Rewiring::ascending(n);
        let mut iterations = 0;
        loop {
            iterations += 1;
            let omega: Vec<usize> = (0..n).filter(|&j| r.sigma()[j] != truth.successor(j)).collect();
            if omega.is_empty() { break; }
            r.shift(&omega);
            prop_assert!(!r.has_fixed_point());
            prop_assert!(iterations < n, "more than n − 1 iterations");
        }
        prop_assert!(iterations < n, "Theorem 3: at most n − 1 iterations");
    }

    /// Theorem 3 with the full numerical learner (small n): the wiring is found within n − 1
    /// periods and is the teacher's, from random α and γ0.
    #[test]
    fn learner_finds_random_teachers(n in 3usize..7, seed in 0u64..10_000, a in proptest::collection::vec(0.1f64..0.9, 6), g in proptest::collection::vec(0.05f64..2.5, 6)) {
        let net = Network::new(Pathway::random_cycle(n, seed).unwrap(), Couplings::teacher(a[..n].to_vec()).unwrap(), 1e-4).unwrap();
        let period = measure_durations(&net, &MeasureOptions::default()).unwrap().period;
        let cfg = LearnerConfig::new(1e-4, g[..n].to_vec());
        let opts = WatchOptions { dt: 0.1, gamma_tol: 1e-2, ..Default::default() };
        let out = watch(&net, &initial_state(n, (seed % n as u64) as usize, 1e-4), cfg, period, &opts).unwrap();
        prop_assert!(out.wiring_correct);
        prop_assert!(out.iterations.unwrap() < n, "Theorem 3: at most n − 1 iterations");
    }
}
