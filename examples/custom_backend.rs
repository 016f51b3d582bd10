//! A new motif backend in one file: a strip of LEDs printed as text, one LED per motif, lit
//! while its neuron is the most active. A learner watches a teacher's network and its strip
//! comes to blink like the teacher's.
//!
//! `cargo run --release --example custom_backend`

use learning::{Learner, LearnerConfig};
use wlc::{Couplings, Motifs, Network, Pathway, Solver, Tolerances, initial_state};

/// The backend: which LED is lit at each tick.
struct LedStrip {
    leds: usize,
    frames: Vec<String>,
}

impl Motifs for LedStrip {
    /// The behaviour is the list of frames, e.g. "..#...".
    type Behaviour = Vec<String>;

    fn motif_count(&self) -> usize {
        self.leds
    }

    /// One frame per call: light the motif of the most active neuron (paper eq. 24).
    fn advance(&mut self, x: &[f64], _dt: f64) {
        let on = wlc::argmax(x);
        self.frames.push(
            (0..self.leds)
                .map(|j| if j == on { '#' } else { '.' })
                .collect(),
        );
    }

    fn behaviour(&self) -> &Vec<String> {
        &self.frames
    }

    /// Ten frames per second of behaviour.
    fn sample_rate_hz(&self) -> f64 {
        10.0
    }
}

fn main() -> Result<(), wlc::WlcError> {
    // The teacher: 5 LEDs blinking in the order 1 → 4 → 2 → 5 → 3, one unit of model time = 0.1 s.
    let (n, epsilon, scale) = (5, 1e-4, 0.1);
    let teacher = Network::new(
        Pathway::from_order(&[1, 4, 2, 5, 3])?,
        Couplings::teacher(vec![0.3, 0.6, 0.45, 0.2, 0.7])?,
        epsilon,
    )?;
    let mut solver = Solver::new(
        teacher,
        0.0,
        &initial_state(n, 0, epsilon),
        Tolerances::default(),
    )?;
    // The learner knows nothing: wiring 1 → 2 → … → 5, couplings γ0 = 1.
    let mut learner = Learner::new(LearnerConfig::new(epsilon, vec![1.0; n]))?;
    let mut teacher_strip = LedStrip {
        leds: n,
        frames: Vec::new(),
    };
    let mut learner_strip = LedStrip {
        leds: n,
        frames: Vec::new(),
    };

    // Drive both strips at their own rate; the learner sees the teacher's activity 100× a second.
    let mut x = vec![0.0; n];
    let dt = 1.0 / teacher_strip.sample_rate_hz();
    let seconds = 120.0;
    for k in 0..(seconds * 100.0) as usize {
        let t = k as f64 * 0.01;
        solver.sample(t / scale, &mut x)?;
        learner.observe(t / scale, &x)?;
        if k % 10 == 0 {
            teacher_strip.advance(&x, dt);
            let y = learner.own_activity().unwrap_or_else(|| vec![0.0; n]);
            learner_strip.advance(&y, dt);
        }
    }

    // Print the first and the last 4 seconds side by side.
    println!("  t (s)  teacher  learner");
    let frames = teacher_strip.behaviour().len();
    for k in (0..40).chain(frames - 40..frames) {
        println!(
            "{:7.1}  {}    {}",
            k as f64 * dt,
            teacher_strip.behaviour()[k],
            learner_strip.behaviour()[k]
        );
    }
    println!(
        "learner wiring (successors, 0-based): {:?}, phase {:?}",
        learner.sigma(),
        learner.phase()
    );
    Ok(())
}
