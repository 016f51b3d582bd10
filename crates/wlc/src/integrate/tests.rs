//! The pairs against their defining properties: the order conditions of the tableaus, the
//! observed order of convergence on a problem with a closed-form solution, the order of the
//! dense output, and the agreement of the two methods on the paper's network.

use super::*;
use crate::{Couplings, Network, Pathway, initial_state};

/// The logistic equation x' = x(1 − x) in log-coordinates, u' = 1 − eᵘ, whose solution is
/// x(t) = 1 / (1 + (1/x0 − 1) e^(−t)).
struct Logistic;

impl LogSystem for Logistic {
    fn dim(&self) -> usize {
        1
    }
    fn rhs_log(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        x[0] = u[0].exp();
        du[0] = 1.0 - x[0];
    }
}

fn logistic_exact(x0: f64, t: f64) -> f64 {
    1.0 / (1.0 + (1.0 / x0 - 1.0) * (-t).exp())
}

/// The paper's Fig. 2 network at ε = 1e-2 (through a switch by t = 6), for convergence tests.
fn fig2_network() -> Network {
    Network::new(
        Pathway::ascending(6).unwrap(),
        Couplings::teacher(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3]).unwrap(),
        1e-2,
    )
    .unwrap()
}

/// `u(6)` with every step of size h: the tolerance is so loose that the controller never
/// rejects, so steps are capped by `max_step`, and the first step starts at the cap.
fn fixed_step_end(method: Method, h: f64) -> Vec<f64> {
    let tol = Tolerances {
        atol: 0.99,
        rtol: 0.0,
        max_step: h,
    };
    let x0 = [0.6, 0.3, 0.05, 0.02, 0.02, 0.01];
    let mut s = Solver::with_method(fig2_network(), 0.0, &x0, tol, method).unwrap();
    s.h = h;
    s.advance_to(6.0).unwrap();
    s.u().to_vec()
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

#[test]
fn dop853_tableau_satisfies_the_order_conditions() {
    use dop853::*;
    let rows: [(&[usize], &[f64]); 15] = [
        (&STAGE_1.0, &STAGE_1.1),
        (&STAGE_2.0, &STAGE_2.1),
        (&STAGE_3.0, &STAGE_3.1),
        (&STAGE_4.0, &STAGE_4.1),
        (&STAGE_5.0, &STAGE_5.1),
        (&STAGE_6.0, &STAGE_6.1),
        (&STAGE_7.0, &STAGE_7.1),
        (&STAGE_8.0, &STAGE_8.1),
        (&STAGE_9.0, &STAGE_9.1),
        (&STAGE_10.0, &STAGE_10.1),
        (&STAGE_11.0, &STAGE_11.1),
        (&WEIGHTS.0, &WEIGHTS.1),
        (&STAGE_13.0, &STAGE_13.1),
        (&STAGE_14.0, &STAGE_14.1),
        (&STAGE_15.0, &STAGE_15.1),
    ];
    // Row sums are the nodes (the stage times of a non-autonomous problem).
    for (s, (_, a)) in rows.iter().enumerate() {
        let sum: f64 = a.iter().sum();
        assert!(
            (sum - C[s + 1]).abs() < 1e-14,
            "row {} sums to {sum}",
            s + 1
        );
    }
    // Quadrature conditions Σ b_j c_j^(q−1) = 1/q up to order 8.
    for q in 1..=8 {
        let sum: f64 = WEIGHTS
            .0
            .iter()
            .zip(&WEIGHTS.1)
            .map(|(&j, b)| b * C[j].powi(q - 1))
            .sum();
        assert!((sum - 1.0 / q as f64).abs() < 1e-14, "order {q}: {sum}");
    }
    // Both error estimators are differences of consistent methods.
    for (name, e) in [("5th", &ERROR_5.1[..]), ("3rd", &ERROR_3.1[..])] {
        assert!(e.iter().sum::<f64>().abs() < 1e-14, "{name}-order weights");
    }
}

#[test]
fn dopri5_tableau_satisfies_the_order_conditions() {
    use dopri5::*;
    let c = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
    let rows: [(&[usize], &[f64]); 6] = [
        (&STAGE_1.0, &STAGE_1.1),
        (&STAGE_2.0, &STAGE_2.1),
        (&STAGE_3.0, &STAGE_3.1),
        (&STAGE_4.0, &STAGE_4.1),
        (&STAGE_5.0, &STAGE_5.1),
        (&WEIGHTS.0, &WEIGHTS.1),
    ];
    for (s, (_, a)) in rows.iter().enumerate() {
        assert!((a.iter().sum::<f64>() - c[s + 1]).abs() < 1e-14);
    }
    for q in 1..=5 {
        let sum: f64 = WEIGHTS
            .0
            .iter()
            .zip(&WEIGHTS.1)
            .map(|(&j, b)| b * c[j].powi(q - 1))
            .sum();
        assert!((sum - 1.0 / q as f64).abs() < 1e-14, "order {q}: {sum}");
    }
    assert!(ERROR.1.iter().sum::<f64>().abs() < 1e-15);
}

#[test]
fn observed_order_of_convergence_is_eight_and_five() {
    // Halving h divides the global error by 2^p; the reference is the same method at h/16.
    for (method, p, h) in [(Method::Dop853, 8.0, 0.8), (Method::Dopri5, 5.0, 0.2)] {
        let reference = fixed_step_end(method, h / 16.0);
        let coarse = max_difference(&fixed_step_end(method, h), &reference);
        let fine = max_difference(&fixed_step_end(method, h / 2.0), &reference);
        let observed = (coarse / fine).log2();
        assert!(
            (observed - p).abs() < 0.6,
            "{method:?}: errors {coarse:e} → {fine:e}, observed order {observed:.2}"
        );
    }
}

#[test]
fn dense_output_has_the_order_of_its_interpolant() {
    // Interpolate inside a single large step from the exact start value; the error inside
    // the step falls at least as h^(q+1) with q = 7 (DOP853) and 4 (DOPRI5). (On this problem
    // DOP853's falls faster still, as h^10.5: some error terms of the logistic vanish.)
    for (method, q) in [(Method::Dop853, 7.0), (Method::Dopri5, 4.0)] {
        let mid_error = |h: f64| {
            let tol = Tolerances {
                atol: 0.99,
                rtol: 0.0,
                max_step: h,
            };
            let mut s = Solver::with_method(Logistic, 0.0, &[0.1], tol, method).unwrap();
            s.h = h;
            s.step().unwrap();
            (s.dense_u_component(0, 0.3 * h) - logistic_exact(0.1, 0.3 * h).ln()).abs()
        };
        let observed = (mid_error(0.8) / mid_error(0.4)).log2();
        assert!(observed > q + 0.5, "{method:?}: observed {observed:.2}");
    }
}

#[test]
fn both_methods_agree_on_the_paper_network() {
    let net = Network::new(
        Pathway::ascending(6).unwrap(),
        Couplings::teacher(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3]).unwrap(),
        1e-4,
    )
    .unwrap();
    let x0 = initial_state(6, 0, 1e-4);
    let tol = Tolerances::uniform(1e-11);
    let mut a = Solver::with_method(net.clone(), 0.0, &x0, tol, Method::Dopri5).unwrap();
    let mut b = Solver::with_method(net, 0.0, &x0, tol, Method::Dop853).unwrap();
    let (mut xa, mut xb) = ([0.0; 6], [0.0; 6]);
    for k in 1..=300 {
        let t = k as f64;
        a.sample(t, &mut xa).unwrap();
        b.sample(t, &mut xb).unwrap();
        for (p, q) in xa.iter().zip(&xb) {
            assert!(((p - q) / q).abs() < 1e-6, "t = {t}: {p} vs {q}");
        }
    }
    // The 8th-order pair does the same with fewer evaluations, dense output included.
    assert!(b.stats().rhs_calls < a.stats().rhs_calls);
}

#[test]
fn dense_output_survives_a_change_of_the_system() {
    // The learner changes couplings between steps; the last step's interpolant must still
    // describe the system that step was taken with.
    let net = Network::new(
        Pathway::ascending(3).unwrap(),
        Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(),
        1e-4,
    )
    .unwrap();
    let mut s = Solver::new(net, 0.0, &[0.9, 0.05, 0.05], Tolerances::default()).unwrap();
    s.step().unwrap();
    s.step().unwrap();
    let t_mid = 0.5 * (s.t_prev() + s.t());
    let mut other = s.clone();
    let (mut before, mut after) = ([0.0; 3], [0.0; 3]);
    s.dense_x(t_mid, &mut before);
    other.system_mut().set_couplings(&[1.5, 1.5, 1.5]);
    other.dense_x(t_mid, &mut after);
    assert_eq!(before, after);
}

#[test]
fn the_builds_for_each_vector_width_agree() {
    // Baseline (separate roundings) against the fused builds: equal to the tolerance; AVX2
    // against AVX-512 (same operations, wider registers): equal bit for bit.
    use crate::simd::Level;
    let n = 70;
    let alpha: Vec<f64> = (0..n).map(|j| 0.2 + 0.6 * j as f64 / n as f64).collect();
    let order: Vec<i64> = (0..n).map(|k| ((k * 11) % n + 1) as i64).collect();
    let run = |level: Level| {
        let mut net = Network::new(
            Pathway::from_order(&order).unwrap(),
            Couplings::teacher(alpha.clone()).unwrap(),
            1e-4,
        )
        .unwrap();
        net.force_level(level);
        let x0 = initial_state(n, 0, 1e-4);
        let mut s = Solver::new(net, 0.0, &x0, Tolerances::default()).unwrap();
        s.level = level;
        s.advance_to(400.0).unwrap();
        let mut x = vec![0.0; n];
        s.dense_x(0.5 * (s.t_prev() + s.t()), &mut x);
        (s.u().to_vec(), x)
    };
    let (baseline, _) = run(Level::Baseline);
    #[cfg(target_arch = "x86_64")]
    {
        use std::is_x86_feature_detected as has;
        if !(has!("avx2") && has!("fma")) {
            eprintln!("no AVX2 + FMA here: only the baseline build was run");
            return;
        }
        let (avx2, avx2_dense) = run(Level::Avx2Fma);
        assert!(
            max_difference(&avx2, &baseline) < 1e-7,
            "{}",
            max_difference(&avx2, &baseline)
        );
        if has!("avx512f") {
            let (avx512, avx512_dense) = run(Level::Avx512);
            assert_eq!(avx2, avx512);
            assert_eq!(avx2_dense, avx512_dense);
        }
    }
    let _ = baseline;
}
