//! The generalised Lotka–Volterra network of paper eq. 3–4, structured (O(n)); the dense form
//! is `wlc::dense` (feature `dense`).

use crate::error::{Result, WlcError};
use crate::pathway::Pathway;

/// The coupling strengths along the pathway, one per neuron: `value(j)` sets how long neuron `j`
/// stays on (paper eq. 4: ρ_{σ(j) j} = α_j).
///
/// ```
/// use wlc::Couplings;
/// assert!(Couplings::teacher(vec![0.2, 0.6, 0.8]).is_ok());
/// assert!(Couplings::teacher(vec![0.2, 1.0, 0.8]).is_err()); // α must lie in (0, 1)
/// assert!(Couplings::learner(vec![1.6, 0.1, 2.3]).is_ok()); // γ0 may be ≥ 1 (paper sec. IV.A)
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Couplings(Vec<f64>);

impl Couplings {
    /// A teacher's α: every entry in the open interval (0, 1), the WLC condition of paper eq. 4.
    ///
    /// # Errors
    /// [`WlcError::CouplingOutOfRange`] naming the first bad entry.
    pub fn teacher(alpha: Vec<f64>) -> Result<Self> {
        for (index, &value) in alpha.iter().enumerate() {
            if !(value > 0.0 && value < 1.0) {
                return Err(WlcError::CouplingOutOfRange {
                    what: "alpha",
                    index,
                    value,
                    allowed: "the open interval (0, 1)",
                });
            }
        }
        Ok(Self(alpha))
    }

    /// A learner's initial γ0: any finite positive value (≥ 1 allowed, the network then settles
    /// until learning brings γ_j below 1).
    ///
    /// # Errors
    /// [`WlcError::CouplingOutOfRange`] naming the first bad entry.
    pub fn learner(gamma: Vec<f64>) -> Result<Self> {
        for (index, &value) in gamma.iter().enumerate() {
            if !(value > 0.0 && value.is_finite()) {
                return Err(WlcError::CouplingOutOfRange {
                    what: "gamma",
                    index,
                    value,
                    allowed: "a finite value > 0",
                });
            }
        }
        Ok(Self(gamma))
    }

    /// Couplings as the learning rule leaves them mid-learning: any finite value, even ≤ 0 or ≥ 1
    /// (clamping would change the dynamics the edge criterion relies on).
    ///
    /// # Errors
    /// [`WlcError::CouplingOutOfRange`] on NaN or infinity.
    pub fn any_finite(gamma: Vec<f64>) -> Result<Self> {
        for (index, &value) in gamma.iter().enumerate() {
            if !value.is_finite() {
                return Err(WlcError::CouplingOutOfRange {
                    what: "gamma",
                    index,
                    value,
                    allowed: "a finite value",
                });
            }
        }
        Ok(Self(gamma))
    }

    /// The values, neuron by neuron (0-based index).
    pub fn values(&self) -> &[f64] {
        &self.0
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True for no entries.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// A right-hand side integrated in log-coordinates `u = ln x`: `u' = x'/x`.
///
/// Implemented by [`Network`] (the structured WLC network) and `DenseNetwork` (feature `dense`: any positive
/// coupling matrix), so the integrator serves both.
pub trait LogSystem {
    /// State dimension n.
    fn dim(&self) -> usize;
    /// `du = d(ln x)/dt` at `u`; `x` is scratch space of length n that receives `exp(u)`.
    fn rhs_log(&self, u: &[f64], x: &mut [f64], du: &mut [f64]);
}

/// A WLC decision network: `x' = x ⊙ (1 − ρ x) + ε 1` (paper eq. 3) with ρ from paper eq. 4
/// (1 on the diagonal, `α_j` at `(successor(j), j)`, 2 elsewhere).
///
/// The right-hand side costs O(n): `(ρx)_i = 2Σx − x_i − (2 − α_p) x_p` with `p` the predecessor
/// of `i`.
///
/// ```
/// use wlc::{Couplings, Network, Pathway};
/// let net = Network::new(
///     Pathway::from_order(&[1, 3, 2]).unwrap(),
///     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(),
///     1e-4,
/// ).unwrap();
/// let mut dx = [0.0; 3];
/// net.rhs(&[1.0, 0.0, 0.0], &mut dx);
/// assert!((dx[0] - 1e-4).abs() < 1e-15); // e_1 is an equilibrium up to ε
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    pathway: Pathway,
    couplings: Vec<f64>,
    epsilon: f64,
    // `2 − α_{p(i)}` in neuron order, kept in step with `couplings`: one gather less per
    // neuron in the hot loop.
    weight_of_predecessor: Vec<f64>,
    // The pathway is the cycle 1 → 2 → … → n (the learner's starting wiring, a common
    // teacher), whose right-hand side needs no gather.
    predecessor_is_previous: bool,
    // Which build of the right-hand side this CPU runs (see `simd`), decided once.
    level: crate::simd::Level,
}

impl Network {
    /// Check sizes and ε and build the network.
    ///
    /// # Errors
    /// Length mismatch between pathway and couplings; ε not in (0, 0.5).
    pub fn new(pathway: Pathway, couplings: Couplings, epsilon: f64) -> Result<Self> {
        if couplings.len() != pathway.len() {
            return Err(WlcError::LengthMismatch {
                what: "the coupling vector",
                got: couplings.len(),
                n: pathway.len(),
            });
        }
        check_epsilon(epsilon)?;
        let mut net = Self {
            weight_of_predecessor: vec![0.0; pathway.len()],
            predecessor_is_previous: false,
            level: crate::simd::level(pathway.len()),
            pathway,
            couplings: couplings.0,
            epsilon,
        };
        net.refresh_weights();
        Ok(net)
    }

    /// Number of neurons.
    pub fn len(&self) -> usize {
        self.pathway.len()
    }

    /// Always false (n ≥ 3).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The pathway.
    pub fn pathway(&self) -> &Pathway {
        &self.pathway
    }

    /// The couplings α (or γ), per neuron.
    pub fn couplings(&self) -> &[f64] {
        &self.couplings
    }

    /// ε.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Replace the couplings in place (the learner's γ moves every sample); only finiteness is
    /// the caller's duty, checked in debug builds.
    pub fn set_couplings(&mut self, gamma: &[f64]) {
        debug_assert!(gamma.iter().all(|g| g.is_finite()));
        self.couplings.copy_from_slice(gamma);
        self.refresh_weights();
    }

    fn refresh_weights(&mut self) {
        for (i, w) in self.weight_of_predecessor.iter_mut().enumerate() {
            *w = 2.0 - self.couplings[self.pathway.predecessor(i)];
        }
        let n = self.len();
        self.predecessor_is_previous =
            (0..n).all(|i| self.pathway.predecessor(i) == (i + n - 1) % n);
    }

    /// Replace the pathway (rewiring), keeping the couplings.
    ///
    /// # Errors
    /// A pathway of another size.
    pub fn set_pathway(&mut self, pathway: Pathway) -> Result<()> {
        if pathway.len() != self.len() {
            return Err(WlcError::LengthMismatch {
                what: "the new pathway",
                got: pathway.len(),
                n: self.len(),
            });
        }
        self.pathway = pathway;
        self.refresh_weights();
        Ok(())
    }

    /// `(ρ x)_i` for all i, O(n).
    pub fn coupled_input(&self, x: &[f64], out: &mut [f64]) {
        let sum2 = 2.0 * x.iter().sum::<f64>();
        let pred = self.pathway.predecessors();
        for (((o, &xi), &p), &w) in out
            .iter_mut()
            .zip(x)
            .zip(pred)
            .zip(&self.weight_of_predecessor)
        {
            *o = sum2 - xi - w * x[p];
        }
    }

    /// `dx = x ⊙ (1 − ρ x) + ε` (paper eq. 3).
    pub fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        self.coupled_input(x, dx);
        for (d, &xi) in dx.iter_mut().zip(x) {
            *d = xi * (1.0 - *d) + self.epsilon;
        }
    }

    /// The saddle `e_j`'s linearisation has eigenvalue `1 − α_j` along the successor and −1 in
    /// every other direction (paper sec. III); returns `1 − α_j`, the escape rate.
    pub fn escape_rate(&self, j: usize) -> f64 {
        1.0 - self.couplings[j]
    }
}

impl LogSystem for Network {
    fn dim(&self) -> usize {
        self.len()
    }

    #[inline(always)]
    fn rhs_log(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        match self.level {
            // SAFETY (both arms): `level` checked that the CPU has these features.
            #[cfg(target_arch = "x86_64")]
            crate::simd::Level::Avx512 => unsafe { self.rhs_log_avx512(u, x, du) },
            #[cfg(target_arch = "x86_64")]
            crate::simd::Level::Avx2Fma => unsafe { self.rhs_log_avx2_fma(u, x, du) },
            crate::simd::Level::Baseline => self.rhs_log_with::<false>(u, x, du),
        }
    }
}

impl Network {
    /// Force a build of the right-hand side (tests of the builds against each other).
    #[cfg(test)]
    pub(crate) fn force_level(&mut self, level: crate::simd::Level) {
        self.level = level;
    }

    /// The right-hand side compiled for AVX2 with fused multiply-adds in `exp`.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rhs_log_avx2_fma(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        self.rhs_log_with::<true>(u, x, du);
    }

    /// As [`Self::rhs_log_avx2_fma`], for 512-bit vectors.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f")]
    unsafe fn rhs_log_avx512(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        self.rhs_log_with::<true>(u, x, du);
    }

    #[inline(always)]
    fn rhs_log_with<const FUSED: bool>(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        let n = self.len();
        let (u, x, du) = (&u[..n], &mut x[..n], &mut du[..n]);
        // du first holds ε/x, then the whole right-hand side
        // 1 − (ρx)_i + ε/x_i with (ρx)_i = 2Σx − x_i − (2 − α_p) x_p.
        let total = crate::fastexp::exp_pair_and_sum::<FUSED>(u, x, du, self.epsilon);
        let base = 1.0 - 2.0 * total;
        let weight = &self.weight_of_predecessor[..n];
        let x: &[f64] = x;
        if self.predecessor_is_previous {
            // Cycle 1 → 2 → … → n: the predecessor of i is i − 1, a shifted contiguous load.
            du[0] += base + x[0] + weight[0] * x[n - 1];
            for i in 1..n {
                du[i] += base + x[i] + weight[i] * x[i - 1];
            }
        } else {
            let pred = &self.pathway.predecessors()[..n];
            for i in 0..n {
                // SAFETY: a `Pathway`'s predecessors are a permutation of 0..n (checked when
                // it is built; `set_pathway` keeps n), and `x` has length n. The unchecked
                // gather is what lets this loop vectorise.
                let x_pred = unsafe { *x.get_unchecked(pred[i]) };
                du[i] += base + x[i] + weight[i] * x_pred;
            }
        }
    }
}

/// The smallest ε a network takes.
pub const MIN_EPSILON: f64 = 1e-12;

/// Whether ε is one a network takes: 1e-12 ≤ ε < 0.5 (the paper's 0 < ε ≪ 1; below 1e-12 the
/// saddle passages, ~ln(1/ε) each, make periods of thousands of time units). The one place
/// this rule is written; configs and flags ask here.
///
/// ```
/// assert!(wlc::network::epsilon_ok(1e-4) && !wlc::network::epsilon_ok(0.5) && !wlc::network::epsilon_ok(f64::NAN));
/// ```
pub fn epsilon_ok(epsilon: f64) -> bool {
    (MIN_EPSILON..0.5).contains(&epsilon)
}

/// [`epsilon_ok`] as a result.
///
/// # Errors
/// [`WlcError::ParameterOutOfRange`] naming ε and the allowed range.
pub fn check_epsilon(epsilon: f64) -> Result<()> {
    if epsilon_ok(epsilon) {
        Ok(())
    } else {
        Err(WlcError::ParameterOutOfRange {
            what: "epsilon",
            value: epsilon,
            allowed: "1e-12 ≤ epsilon < 0.5 (paper: 0 < ε ≪ 1)",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "dense")]
    #[test]
    fn every_build_of_the_log_rhs_agrees_with_the_dense_one() {
        use crate::DenseNetwork;
        // The shifted-load path (cycle 1 → … → n) and the gather path (any other cycle), each
        // with and without fused multiply-adds, against faer's matrix–vector product; n = 37
        // leaves a remainder after every vector width.
        let n = 37;
        let alpha: Vec<f64> = (0..n).map(|j| 0.05 + 0.9 * j as f64 / n as f64).collect();
        let shuffled: Vec<i64> = (0..n).map(|k| ((k * 10) % n + 1) as i64).collect();
        for order in [(1..=n as i64).collect::<Vec<_>>(), shuffled] {
            let pathway = Pathway::from_order(&order).unwrap();
            let net =
                Network::new(pathway, Couplings::teacher(alpha.clone()).unwrap(), 1e-4).unwrap();
            assert_eq!(net.predecessor_is_previous, order[1] == 2);
            let dense = DenseNetwork::new(net.coupling_matrix(), 1e-4).unwrap();
            let u: Vec<f64> = (0..n).map(|j| -(((j * 7919) % 23) as f64) * 0.5).collect();
            let (mut x, mut want) = (vec![0.0; n], vec![0.0; n]);
            dense.rhs_log(&u, &mut x, &mut want);
            let (mut plain, mut fused) = (vec![0.0; n], vec![0.0; n]);
            net.rhs_log_with::<false>(&u, &mut x, &mut plain);
            net.rhs_log_with::<true>(&u, &mut x, &mut fused);
            for i in 0..n {
                let scale = want[i].abs().max(1.0);
                assert!(
                    (plain[i] - want[i]).abs() < 1e-12 * scale,
                    "{i}: {} vs {}",
                    plain[i],
                    want[i]
                );
                assert!(
                    (fused[i] - want[i]).abs() < 1e-12 * scale,
                    "{i}: {} vs {}",
                    fused[i],
                    want[i]
                );
            }
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        let p = Pathway::ascending(3).unwrap();
        assert!(matches!(
            Network::new(p.clone(), Couplings::teacher(vec![0.5; 4]).unwrap(), 1e-4),
            Err(WlcError::LengthMismatch { .. })
        ));
        assert!(matches!(
            Network::new(p, Couplings::teacher(vec![0.5; 3]).unwrap(), 0.0),
            Err(WlcError::ParameterOutOfRange {
                what: "epsilon",
                ..
            })
        ));
        assert!(Couplings::teacher(vec![0.5, f64::NAN, 0.2]).is_err());
        assert!(Couplings::learner(vec![0.5, -1.0, 0.2]).is_err());
        assert!(Couplings::any_finite(vec![0.5, -1.0, 2.0]).is_ok());
    }
}
