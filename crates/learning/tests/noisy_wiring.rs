//! Through a noisy sensor the learner may misjudge an edge, but what it reports stays one
//! story: whenever it says it tunes (S2), its wiring is one cycle through every motif
//! (Theorem 2: the teacher's wiring is one), and once tuning its period is the teacher's.

use learning::{Learner, LearnerConfig, Phase};
use wlc::{
    ActiveSetSolver, Couplings, MeasureOptions, Network, Pathway, Tolerances, initial_state,
    measure_durations,
};

/// A standard normal deviate from a xorshift64 state (Box–Muller).
fn normal(state: &mut u64) -> f64 {
    let mut uniform = || {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        ((*state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let (u1, u2) = (uniform(), uniform());
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A random teacher of `n` motifs seen with proportional noise `level` for 4n periods,
/// sampled every 0.05: the learner and the teacher's period.
fn learn_through(n: usize, level: f64, seed: u64) -> (Learner, f64) {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let alpha: Vec<f64> = (0..n)
        .map(|_| 0.1 + 0.8 * (normal(&mut state).abs() / 3.0).min(1.0))
        .collect();
    let net = Network::new(
        Pathway::random_cycle(n, seed).unwrap(),
        Couplings::teacher(alpha).unwrap(),
        1e-4,
    )
    .unwrap();
    let period = measure_durations(&net, &MeasureOptions::default())
        .unwrap()
        .period;
    let mut teacher =
        ActiveSetSolver::new(net, 0.0, &initial_state(n, 0, 1e-4), Tolerances::default()).unwrap();
    let mut learner = Learner::new(LearnerConfig::new(1e-4, vec![1.0; n])).unwrap();
    let (mut x, mut seen) = (vec![0.0; n], vec![0.0; n]);
    let dt = 0.05;
    for k in 1..=(4.0 * n as f64 * period / dt) as usize {
        let t = k as f64 * dt;
        teacher.advance_to(t).unwrap();
        teacher.dense_x(t, &mut x);
        for (s, &v) in seen.iter_mut().zip(&x) {
            *s = v * (1.0 + level * normal(&mut state));
        }
        learner.observe(t, &seen).unwrap();
    }
    (learner, period)
}

fn one_cycle(sigma: &[usize]) -> bool {
    Pathway::from_successors(sigma.to_vec()).is_ok_and(|p| p.is_hamiltonian())
}

#[test]
fn tuning_always_means_one_cycle_at_every_noise_level() {
    let mut tuned = 0;
    for (k, level) in [0.01, 0.02, 0.03, 0.05].into_iter().enumerate() {
        for seed in 0..4 {
            let n = 4 + (seed as usize + k) % 5;
            let (learner, period) = learn_through(n, level, 10 * k as u64 + seed);
            for r in learner.events() {
                if matches!(r.phase, Phase::Tuning | Phase::Converged) {
                    assert!(
                        one_cycle(&r.sigma),
                        "noise {level}, seed {seed}: interval {} tunes σ = {:?}, not one cycle",
                        r.iteration,
                        r.sigma
                    );
                }
            }
            if matches!(learner.phase(), Phase::Tuning | Phase::Converged) {
                tuned += 1;
                let seen = learner.period().expect("a tuning learner has a period");
                assert!(
                    (seen - period).abs() < 0.02 * period,
                    "noise {level}, seed {seed}: period {seen} where the teacher's is {period}"
                );
            }
        }
    }
    // Not a vacuous check: through up to 5 % noise the learners do learn (4n periods).
    assert!(tuned >= 14, "only {tuned} of 16 learners reached tuning");
}
