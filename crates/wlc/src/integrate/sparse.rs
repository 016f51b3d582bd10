//! One sample of a network integrated on its active set, kept in the solver's own terms: the
//! members' activity, the quiescent law that gives everyone else's, and Σx. A learner that
//! reads it touches O(members) numbers per sample instead of n.

use super::QuiescentLaw;
use std::sync::Arc;

/// The constants `(a_i, b_i)` of the quiescent law, per neuron: a quiescent neuron's activity
/// is [`QuiescentLaw::x`]`(a_i, b_i)`.
///
/// ```
/// let c = wlc::LawConstants { a: vec![2.5, 2.2], b: vec![18.0, 16.0] };
/// assert_eq!(c.len(), 2);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LawConstants {
    /// `a_i = 1 + c_i`.
    pub a: Vec<f64>,
    /// `b_i = (1 + c_i)(2 + c_i) + c_i (1 + c_p)`.
    pub b: Vec<f64>,
}

impl LawConstants {
    /// Number of neurons.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// True without neurons.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }
}

/// The activity of every neuron at one time, as an [`ActiveSetSolver`](super::ActiveSetSolver)
/// holds it: `x` of the `members` (integrated in full), the law for the others, and `Σx` over
/// all n. [`SparseSample::x_of`] and [`SparseSample::to_dense`] give exactly the numbers the
/// solver's `dense_x` writes.
///
/// ```
/// use std::sync::Arc;
/// use wlc::{LawConstants, QuiescentLaw, SparseSample};
/// let s = SparseSample {
///     t: 1.0,
///     members: vec![2],
///     x: vec![0.9],
///     law: QuiescentLaw { y: [1.0, 1.0, 1.0], epsilon: 1e-4 },
///     sum: 0.9 + 2.0 * 1e-4,
///     constants: Arc::new(LawConstants { a: vec![2.5; 3], b: vec![18.0; 3] }),
/// };
/// assert_eq!(s.x_of(2), 0.9);
/// assert_eq!(s.x_of(0), s.law.x(2.5, 18.0));
/// assert_eq!(s.winner(), 2);
/// ```
#[derive(Debug, PartialEq)]
pub struct SparseSample {
    /// Time (model units).
    pub t: f64,
    /// The neurons integrated in full at `t`.
    pub members: Vec<usize>,
    /// Their activity, in the order of `members`.
    pub x: Vec<f64>,
    /// The law of every other neuron.
    pub law: QuiescentLaw,
    /// Σx over all neurons.
    pub sum: f64,
    /// The law's constants per neuron.
    pub constants: Arc<LawConstants>,
}

impl Clone for SparseSample {
    fn clone(&self) -> Self {
        Self {
            t: self.t,
            members: self.members.clone(),
            x: self.x.clone(),
            law: self.law,
            sum: self.sum,
            constants: Arc::clone(&self.constants),
        }
    }

    /// Reuses `self`'s buffers (a learner copies one sample per observation).
    fn clone_from(&mut self, source: &Self) {
        self.t = source.t;
        self.members.clone_from(&source.members);
        self.x.clone_from(&source.x);
        self.law = source.law;
        self.sum = source.sum;
        if !Arc::ptr_eq(&self.constants, &source.constants) {
            self.constants = Arc::clone(&source.constants);
        }
    }
}

impl Default for SparseSample {
    fn default() -> Self {
        Self {
            t: 0.0,
            members: Vec::new(),
            x: Vec::new(),
            law: QuiescentLaw {
                y: [0.0; 3],
                epsilon: 0.0,
            },
            sum: 0.0,
            constants: Arc::default(),
        }
    }
}

impl SparseSample {
    /// Number of neurons.
    pub fn len(&self) -> usize {
        self.constants.len()
    }

    /// True without neurons.
    pub fn is_empty(&self) -> bool {
        self.constants.is_empty()
    }

    /// `x_i`: a member's own value, else the law's (a scan of the few members).
    pub fn x_of(&self, i: usize) -> f64 {
        match self.members.iter().position(|&m| m == i) {
            Some(k) => self.x[k],
            None => self.law_x(i),
        }
    }

    /// The law's `x_i`, whether or not `i` is a member.
    #[inline]
    pub fn law_x(&self, i: usize) -> f64 {
        self.law.x(self.constants.a[i], self.constants.b[i])
    }

    /// The most active neuron: the first of the largest among the members, as
    /// [`argmax`](crate::argmax) of the dense vector (the members hold the leader: a quiescent
    /// neuron sits near ε).
    pub fn winner(&self) -> usize {
        let mut best: Option<(usize, f64)> = None;
        for (&i, &v) in self.members.iter().zip(&self.x) {
            match best {
                Some((b, bv)) if !(v > bv || (v == bv && i < b)) => {}
                _ => best = Some((i, v)),
            }
        }
        best.map_or(0, |b| b.0)
    }

    /// Every neuron's `x` into `out` (length n).
    pub fn to_dense(&self, out: &mut [f64]) {
        let c = &self.constants;
        for ((o, &a), &b) in out.iter_mut().zip(&c.a).zip(&c.b) {
            *o = self.law.x(a, b);
        }
        for (&i, &v) in self.members.iter().zip(&self.x) {
            out[i] = v;
        }
    }
}
