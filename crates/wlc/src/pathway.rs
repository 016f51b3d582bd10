//! The pathway: which neuron hands over to which (paper eq. 1–2).

use crate::error::{Result, WlcError};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

/// A permutation of the neurons `0..n`: `successor(j)` is the neuron that switches on after `j`.
///
/// A teacher's pathway is one Hamiltonian cycle (one of (n−1)! orders); while it rewires, a
/// learner may pass through permutations made of several cycles, so both are representable and
/// [`Pathway::is_hamiltonian`] tells them apart. Neurons are 0-based inside and 1-based in
/// everything a user sees ([`Pathway::from_order`], [`Pathway::order`], error messages).
///
/// ```
/// use wlc::Pathway;
/// let p = Pathway::from_order(&[1, 3, 6, 4, 2, 5]).unwrap();
/// assert_eq!(p.successor(0), 2); // M1 → M3
/// assert_eq!(p.predecessor(0), 4); // M5 → M1
/// assert_eq!(p.order(), vec![1, 3, 6, 4, 2, 5]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Pathway {
    successor: Vec<usize>,
    predecessor: Vec<usize>,
}

impl Pathway {
    /// The cycle in the order users write it: `order[k]` (1-based) is followed by `order[k+1]`,
    /// and the last by the first.
    ///
    /// # Errors
    /// Fewer than 3 neurons, a neuron outside `1..=n`, or a repeated neuron.
    pub fn from_order(order: &[i64]) -> Result<Self> {
        let n = order.len();
        if n < 3 {
            return Err(WlcError::TooFewNeurons { n });
        }
        let mut seen = vec![false; n];
        let mut zero_based = Vec::with_capacity(n);
        for &neuron in order {
            if neuron < 1 || neuron as u64 > n as u64 {
                return Err(WlcError::NeuronOutOfRange { neuron, n });
            }
            let j = (neuron - 1) as usize;
            if seen[j] {
                return Err(WlcError::RepeatedNeuron { neuron: j + 1, n });
            }
            seen[j] = true;
            zero_based.push(j);
        }
        let mut successor = vec![0; n];
        for k in 0..n {
            successor[zero_based[k]] = zero_based[(k + 1) % n];
        }
        Self::from_successors(successor)
    }

    /// A permutation given as 0-based `successor[j]`; may consist of several cycles (see
    /// [`Pathway::require_hamiltonian`]).
    ///
    /// # Errors
    /// Fewer than 3 neurons, an entry ≥ n, a repeated successor, or a fixed point `successor[j] == j`.
    pub fn from_successors(successor: Vec<usize>) -> Result<Self> {
        let n = successor.len();
        if n < 3 {
            return Err(WlcError::TooFewNeurons { n });
        }
        let mut predecessor = vec![usize::MAX; n];
        for (j, &s) in successor.iter().enumerate() {
            if s >= n {
                return Err(WlcError::NeuronOutOfRange {
                    neuron: s as i64 + 1,
                    n,
                });
            }
            if s == j {
                return Err(WlcError::FixedPoint { neuron: j + 1 });
            }
            if predecessor[s] != usize::MAX {
                return Err(WlcError::RepeatedNeuron { neuron: s + 1, n });
            }
            predecessor[s] = j;
        }
        Ok(Self {
            successor,
            predecessor,
        })
    }

    /// The cycle 1→2→…→n→1.
    ///
    /// # Errors
    /// `n < 3`.
    pub fn ascending(n: usize) -> Result<Self> {
        Self::from_successors((0..n).map(|j| (j + 1) % n.max(1)).collect())
    }

    /// A uniformly random Hamiltonian cycle (each of the (n−1)! orders equally likely), reproducible
    /// from `seed`.
    ///
    /// # Errors
    /// `n < 3`.
    pub fn random_cycle(n: usize, seed: u64) -> Result<Self> {
        if n < 3 {
            return Err(WlcError::TooFewNeurons { n });
        }
        // Fix neuron 1 first and shuffle the rest: a uniform permutation of the other n−1 neurons
        // is a uniform choice among the (n−1)! cycles.
        let mut rest: Vec<i64> = (2..=n as i64).collect();
        rest.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        let mut order = vec![1];
        order.extend(rest);
        Self::from_order(&order)
    }

    /// Number of neurons.
    pub fn len(&self) -> usize {
        self.successor.len()
    }

    /// Always false: a pathway has at least three neurons.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The neuron that switches on after `j` (0-based).
    pub fn successor(&self, j: usize) -> usize {
        self.successor[j]
    }

    /// The neuron that was on before `i` (0-based).
    pub fn predecessor(&self, i: usize) -> usize {
        self.predecessor[i]
    }

    /// All successors, 0-based.
    pub fn successors(&self) -> &[usize] {
        &self.successor
    }

    /// All predecessors, 0-based.
    pub fn predecessors(&self) -> &[usize] {
        &self.predecessor
    }

    /// The disjoint cycles of the permutation, each starting at its smallest neuron, 0-based.
    pub fn cycles(&self) -> Vec<Vec<usize>> {
        let n = self.len();
        let mut visited = vec![false; n];
        let mut cycles = Vec::new();
        for start in 0..n {
            if visited[start] {
                continue;
            }
            let mut cycle = Vec::new();
            let mut j = start;
            while !visited[j] {
                visited[j] = true;
                cycle.push(j);
                j = self.successor[j];
            }
            cycles.push(cycle);
        }
        cycles
    }

    /// True when the permutation is one cycle through all neurons.
    pub fn is_hamiltonian(&self) -> bool {
        self.cycles().len() == 1
    }

    /// `Ok(self)` when the pathway is one Hamiltonian cycle, as a teacher's must be.
    ///
    /// # Errors
    /// [`WlcError::NotHamiltonian`] naming the cycles.
    pub fn require_hamiltonian(self) -> Result<Self> {
        let cycles = self.cycles();
        if cycles.len() == 1 {
            return Ok(self);
        }
        let description = cycles
            .iter()
            .map(|c| {
                let mut s: Vec<String> = c.iter().map(|j| (j + 1).to_string()).collect();
                s.push((c[0] + 1).to_string());
                s.join("→")
            })
            .collect::<Vec<_>>()
            .join(", ");
        Err(WlcError::NotHamiltonian {
            cycles: cycles.len(),
            description,
            n: self.len(),
        })
    }

    /// The order as users write it, 1-based, starting at neuron 1 and following successors
    /// (for a non-Hamiltonian pathway: the cycles one after another).
    pub fn order(&self) -> Vec<usize> {
        self.cycles().into_iter().flatten().map(|j| j + 1).collect()
    }

    /// The pathway matrix W of paper eq. 2: `w[i][j] = 1` when neuron `i` follows neuron `j`.
    pub fn matrix(&self) -> Vec<Vec<f64>> {
        let n = self.len();
        let mut w = vec![vec![0.0; n]; n];
        for j in 0..n {
            w[self.successor[j]][j] = 1.0;
        }
        w
    }

    /// The edges `(j, successor(j))`, 0-based, in neuron order.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.successor.iter().enumerate().map(|(j, &s)| (j, s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_orders() {
        assert_eq!(
            Pathway::from_order(&[1, 2]),
            Err(WlcError::TooFewNeurons { n: 2 })
        );
        assert_eq!(
            Pathway::from_order(&[1, 2, 2]),
            Err(WlcError::RepeatedNeuron { neuron: 2, n: 3 })
        );
        assert_eq!(
            Pathway::from_order(&[1, 2, 4]),
            Err(WlcError::NeuronOutOfRange { neuron: 4, n: 3 })
        );
        assert_eq!(
            Pathway::from_order(&[0, 1, 2]),
            Err(WlcError::NeuronOutOfRange { neuron: 0, n: 3 })
        );
        assert_eq!(
            Pathway::from_successors(vec![0, 2, 1]),
            Err(WlcError::FixedPoint { neuron: 1 })
        );
        let split = Pathway::from_successors(vec![1, 0, 3, 4, 2]).unwrap();
        let err = split.require_hamiltonian().unwrap_err().to_string();
        assert!(err.contains("1→2→1, 3→4→5→3"), "{err}");
    }

    #[test]
    fn matrix_is_a_permutation_matching_successors() {
        let p = Pathway::from_order(&[1, 3, 2]).unwrap();
        // Paper sec. IV.A: W_x for 1→3→2 has w_13 = w_21 = w_32 = 1 in the paper's labelling.
        let w = p.matrix();
        assert_eq!(
            w,
            vec![
                vec![0.0, 1.0, 0.0],
                vec![0.0, 0.0, 1.0],
                vec![1.0, 0.0, 0.0]
            ]
        );
    }

    #[test]
    fn random_cycles_are_uniform_over_orders() {
        // n = 4 has 3! = 6 cycles; 6000 draws, each expected 1000 times.
        let mut counts = std::collections::HashMap::new();
        for seed in 0..6000 {
            let p = Pathway::random_cycle(4, seed).unwrap();
            assert!(p.is_hamiltonian());
            *counts.entry(p.order()).or_insert(0usize) += 1;
        }
        assert_eq!(counts.len(), 6);
        for (order, c) in counts {
            assert!((880..1120).contains(&c), "{order:?} drawn {c} times");
        }
    }
}
