//! Rewiring (paper sec. IV.C, Theorem 3): the learner's permutation σ and the cyclic shift
//! `σ(ω_i) ← σ(ω_{i+1})` over the set Ω of edges found wrong.
//!
//! # The initial σ
//! The paper's S0 writes "σ = (1, 2, …, n)". Read as the identity it would test n self-loops
//! (never a teacher edge), waste the first period, and break Theorem 3's bound: the proof's
//! `S_k(j) ⊂ V ∖ {j}` needs the first tested successor to differ from j. Read as the cycle
//! 1→2→…→n, the bound holds, and it reproduces the paper's 13-neuron run exactly: the first
//! iteration finds 7→8 and the shift then tests 10→12 and 3→5, found in iteration 2 (paper
//! sec. IV.D). So σ0 is the cycle 1→2→…→n.
//!
//! # Why no fixed point can appear
//! The wrong edges' successors are shifted among themselves in the cyclic order of the initial
//! cycle, so each wrong neuron scans the still-unclaimed successors forward along that cycle
//! and meets its true successor before it could wrap round to itself. This needs Ω ordered by
//! position along σ0 (ascending numbers for 1→2→…→n, as the paper writes); from another
//! initial cycle we sort by position along it, otherwise the n−1 bound can fail.

/// The learner's wiring: a permutation of the neurons (several cycles allowed while searching).
///
/// ```
/// use learning::Rewiring;
/// let mut r = Rewiring::ascending(4);
/// assert_eq!(r.sigma(), &[1, 2, 3, 0]);
/// r.shift(&[0, 2, 3]); // edges of neurons 1, 3, 4 were wrong; 2 → 3 was right
/// assert_eq!(r.sigma(), &[3, 2, 0, 1]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rewiring {
    sigma: Vec<usize>,
    rank: Vec<usize>,
}

impl Rewiring {
    /// σ0 = 1→2→…→n (0-based successors `j ↦ j+1 mod n`).
    pub fn ascending(n: usize) -> Self {
        Self::from_cycle(&(0..n).collect::<Vec<_>>())
    }

    /// σ0 = the cycle `order[0] → order[1] → …` (0-based); Ω is sorted by position along it.
    pub fn from_cycle(order: &[usize]) -> Self {
        let n = order.len();
        let mut sigma = vec![0; n];
        let mut rank = vec![0; n];
        for (k, &j) in order.iter().enumerate() {
            sigma[j] = order[(k + 1) % n];
            rank[j] = k;
        }
        Self { sigma, rank }
    }

    /// The successors, 0-based.
    pub fn sigma(&self) -> &[usize] {
        &self.sigma
    }

    /// Apply `σ(ω_i) ← σ(ω_{i+1})` (cyclically) for the wrong edges `omega` (0-based neurons,
    /// any order: they are sorted by position along the initial cycle first).
    pub fn shift(&mut self, omega: &[usize]) {
        let mut omega = omega.to_vec();
        omega.sort_by_key(|&j| self.rank[j]);
        omega.dedup();
        let old: Vec<usize> = omega.iter().map(|&j| self.sigma[j]).collect();
        for (i, &w) in omega.iter().enumerate() {
            self.sigma[w] = old[(i + 1) % omega.len()];
        }
    }

    /// True when some neuron is its own successor.
    pub fn has_fixed_point(&self) -> bool {
        self.sigma.iter().enumerate().any(|(j, &s)| s == j)
    }
}
