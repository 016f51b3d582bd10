//! Dense forms (feature `dense`, faer): [`DenseNetwork`], a Lotka–Volterra network with any
//! positive coupling matrix ρ — the cross-check of the structured right-hand side — and a
//! [`Network`]'s ρ and Jacobian, whose eigenvalues the saddle tests check. Off by default: a
//! user of the network, the integrators or the learner need not compile faer.

use crate::error::{Result, WlcError};
use crate::network::{LogSystem, Network, check_epsilon};
use faer::Mat;

impl Network {
    /// The coupling matrix ρ of paper eq. 4, dense.
    pub fn coupling_matrix(&self) -> Mat<f64> {
        let n = self.len();
        Mat::from_fn(n, n, |i, j| {
            if i == j {
                1.0
            } else if self.pathway().successor(j) == i {
                self.couplings()[j]
            } else {
                2.0
            }
        })
    }

    /// The Jacobian of paper eq. 3 in x-coordinates: `J = diag(1 − ρx) − diag(x) ρ`.
    pub fn jacobian(&self, x: &[f64]) -> Mat<f64> {
        jacobian_of(&self.coupling_matrix(), x)
    }
}

/// A Lotka–Volterra network with any positive coupling matrix ρ (paper eq. 3 without the
/// structure of eq. 4), evaluated with a dense matrix–vector product (faer).
///
/// Used to cross-check [`Network`] and for couplings that are not of WLC form.
///
/// ```
/// use wlc::{Couplings, DenseNetwork, Network, Pathway};
/// let net = Network::new(Pathway::ascending(4).unwrap(),
///     Couplings::teacher(vec![0.3; 4]).unwrap(), 1e-3).unwrap();
/// let dense = DenseNetwork::new(net.coupling_matrix(), 1e-3).unwrap();
/// let x = [0.9, 0.05, 0.02, 0.03];
/// let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
/// net.rhs(&x, &mut a);
/// dense.rhs(&x, &mut b);
/// assert!(a.iter().zip(&b).all(|(p, q)| (p - q).abs() < 1e-12));
/// ```
#[derive(Debug, Clone)]
pub struct DenseNetwork {
    rho: Mat<f64>,
    epsilon: f64,
}

impl DenseNetwork {
    /// # Errors
    /// A non-square or empty matrix, a non-positive or non-finite entry, or ε out of range.
    pub fn new(rho: Mat<f64>, epsilon: f64) -> Result<Self> {
        if rho.nrows() != rho.ncols() || rho.nrows() < 3 {
            return Err(WlcError::LengthMismatch {
                what: "the coupling matrix (rows)",
                got: rho.nrows(),
                n: rho.ncols(),
            });
        }
        for j in 0..rho.ncols() {
            for i in 0..rho.nrows() {
                let v = rho[(i, j)];
                if !(v > 0.0 && v.is_finite()) {
                    return Err(WlcError::CouplingOutOfRange {
                        what: "rho (column-major index)",
                        index: j * rho.nrows() + i,
                        value: v,
                        allowed: "a finite value > 0 (inhibitory couplings)",
                    });
                }
            }
        }
        check_epsilon(epsilon)?;
        Ok(Self { rho, epsilon })
    }

    /// The coupling matrix.
    pub fn rho(&self) -> &Mat<f64> {
        &self.rho
    }

    /// `dx = x ⊙ (1 − ρ x) + ε`.
    pub fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        let xs = faer::ColRef::from_slice(x);
        let rx = &self.rho * xs;
        for (i, d) in dx.iter_mut().enumerate() {
            *d = x[i] * (1.0 - rx[i]) + self.epsilon;
        }
    }

    /// `J = diag(1 − ρx) − diag(x) ρ`.
    pub fn jacobian(&self, x: &[f64]) -> Mat<f64> {
        jacobian_of(&self.rho, x)
    }
}

impl LogSystem for DenseNetwork {
    fn dim(&self) -> usize {
        self.rho.nrows()
    }

    fn rhs_log(&self, u: &[f64], x: &mut [f64], du: &mut [f64]) {
        for (xi, &ui) in x.iter_mut().zip(u) {
            *xi = ui.exp();
        }
        let rx = &self.rho * faer::ColRef::from_slice(x);
        for (i, d) in du.iter_mut().enumerate() {
            *d = 1.0 - rx[i] + self.epsilon / x[i];
        }
    }
}

fn jacobian_of(rho: &Mat<f64>, x: &[f64]) -> Mat<f64> {
    let n = rho.nrows();
    let rx = rho * faer::ColRef::from_slice(x);
    Mat::from_fn(n, n, |i, k| {
        let diag = if i == k { 1.0 - rx[i] } else { 0.0 };
        diag - x[i] * rho[(i, k)]
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Couplings, Pathway};

    fn fig2_network(epsilon: f64) -> Network {
        Network::new(
            Pathway::ascending(6).unwrap(),
            Couplings::teacher(vec![0.6, 0.5, 0.7, 0.1, 0.8, 0.3]).unwrap(),
            epsilon,
        )
        .unwrap()
    }

    #[test]
    fn structured_and_dense_rhs_agree() {
        let net = Network::new(
            Pathway::from_order(&[1, 10, 12, 4, 9, 13, 7, 8, 2, 6, 11, 3, 5]).unwrap(),
            Couplings::teacher((0..13).map(|j| 0.05 + 0.07 * j as f64).collect()).unwrap(),
            1e-4,
        )
        .unwrap();
        let dense = DenseNetwork::new(net.coupling_matrix(), 1e-4).unwrap();
        let x: Vec<f64> = (0..13)
            .map(|j| ((j * 7919) % 13) as f64 / 13.0 + 1e-3)
            .collect();
        let (mut a, mut b) = (vec![0.0; 13], vec![0.0; 13]);
        net.rhs(&x, &mut a);
        dense.rhs(&x, &mut b);
        for (p, q) in a.iter().zip(&b) {
            assert!((p - q).abs() < 1e-12, "{p} vs {q}");
        }
        let u: Vec<f64> = x.iter().map(|v| v.ln()).collect();
        let mut scratch = vec![0.0; 13];
        net.rhs_log(&u, &mut scratch, &mut a);
        dense.rhs_log(&u, &mut scratch, &mut b);
        for (p, q) in a.iter().zip(&b) {
            assert!((p - q).abs() < 1e-12, "{p} vs {q}");
        }
    }

    #[test]
    fn saddle_eigenvalues_are_one_minus_alpha_and_minus_one() {
        // Paper sec. III: at x = e_j the unstable direction is the successor with rate 1 − α_j.
        let net = fig2_network(1e-4);
        for j in 0..6 {
            let mut x = vec![0.0; 6];
            x[j] = 1.0;
            let eig = net.jacobian(&x).eigenvalues().unwrap();
            let mut re: Vec<f64> = eig.iter().map(|z| z.re).collect();
            assert!(eig.iter().all(|z| z.im.abs() < 1e-12));
            re.sort_by(|a, b| b.total_cmp(a));
            assert!((re[0] - net.escape_rate(j)).abs() < 1e-12, "{re:?}");
            for r in &re[1..] {
                assert!((r + 1.0).abs() < 1e-12, "{re:?}");
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let net = fig2_network(1e-3);
        let x = [0.4, 0.3, 0.01, 0.2, 0.05, 0.1];
        let j = net.jacobian(&x);
        let h = 1e-7;
        for k in 0..6 {
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            let (mut fp, mut fm) = ([0.0; 6], [0.0; 6]);
            net.rhs(&xp, &mut fp);
            net.rhs(&xm, &mut fm);
            for i in 0..6 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((fd - j[(i, k)]).abs() < 1e-7, "J[{i},{k}]");
            }
        }
    }
}
