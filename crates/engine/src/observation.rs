//! What the learner sees of the teacher: its activity, exactly or with Gaussian noise.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A standard normal deviate (Box–Muller), reproducible from the generator.
///
/// ```
/// use rand::SeedableRng;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let v: Vec<f64> = (0..4).map(|_| engine::normal(&mut rng)).collect();
/// assert!(v.iter().all(|x| x.is_finite() && x.abs() < 6.0));
/// ```
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Additive Gaussian observation noise of standard deviation `sd` on every component of x.
///
/// ```
/// use engine::Observation;
/// let mut exact = Observation::exact();
/// let mut out = [0.0; 2];
/// exact.apply(&[0.25, 0.75], &mut out);
/// assert_eq!(out, [0.25, 0.75]);
/// let mut noisy = Observation::noisy(0.01, 7);
/// noisy.apply(&[0.25, 0.75], &mut out);
/// assert!(out[0] != 0.25 && (out[0] - 0.25).abs() < 0.1);
/// ```
#[derive(Debug, Clone)]
pub struct Observation {
    sd: f64,
    rng: ChaCha8Rng,
}

impl Observation {
    /// The learner sees x itself.
    pub fn exact() -> Self {
        Self::noisy(0.0, 0)
    }

    /// Noise of standard deviation `sd`, reproducible from `seed`.
    pub fn noisy(sd: f64, seed: u64) -> Self {
        Self {
            sd,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The noise's standard deviation.
    pub fn sd(&self) -> f64 {
        self.sd
    }

    /// Write what the learner sees of `x` into `out`.
    pub fn apply(&mut self, x: &[f64], out: &mut [f64]) {
        for (o, &v) in out.iter_mut().zip(x) {
            *o = if self.sd > 0.0 {
                v + self.sd * normal(&mut self.rng)
            } else {
                v
            };
        }
    }
}
