//! The teacher's period, found from the observations alone: onsets of one reference neuron.
//!
//! The winner (`argmax x`) is followed with a hysteresis `margin` so that observation noise
//! near a crossing does not make it flicker; each confirmed switch is dated by linear
//! interpolation of `x_new − x_old` across the samples where it changed sign. The first
//! neuron seen to switch on becomes the reference; its successive onsets delimit the learner's
//! iteration intervals I_k (paper sec. IV.C), and their spacing is the period estimate.

use std::collections::VecDeque;

/// A confirmed change of winner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Onset {
    /// Interpolated crossing time (model units).
    pub t: f64,
    /// The neuron that switched on (0-based).
    pub neuron: usize,
    /// True when it is the reference neuron: an interval boundary.
    pub is_reference: bool,
}

/// Follows the winner of a stream of samples.
///
/// ```
/// use learning::OnsetDetector;
/// let mut d = OnsetDetector::new(0.05);
/// assert!(d.observe(0.0, &[0.9, 0.1, 0.0]).is_none());
/// let on = d.observe(1.0, &[0.1, 0.9, 0.0]).unwrap();
/// assert_eq!(on.neuron, 1);
/// assert!((on.t - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct OnsetDetector {
    margin: f64,
    winner: Option<usize>,
    reference: Option<usize>,
    history: VecDeque<(f64, Vec<f64>)>,
    last_reference_onset: Option<f64>,
    period: Option<f64>,
}

const HISTORY: usize = 256;

impl OnsetDetector {
    /// `margin`: how far a neuron must exceed the winner to take over.
    pub fn new(margin: f64) -> Self {
        Self {
            margin,
            winner: None,
            reference: None,
            history: VecDeque::with_capacity(HISTORY),
            last_reference_onset: None,
            period: None,
        }
    }

    /// The current winner.
    pub fn winner(&self) -> Option<usize> {
        self.winner
    }

    /// The reference neuron, once chosen.
    pub fn reference(&self) -> Option<usize> {
        self.reference
    }

    /// The latest period estimate: the spacing of the last two reference onsets.
    pub fn period(&self) -> Option<f64> {
        self.period
    }

    /// Feed a sample; returns the onset confirmed by it, if any.
    pub fn observe(&mut self, t: f64, x: &[f64]) -> Option<Onset> {
        // The oldest sample's buffer takes the newest: no allocation per sample.
        let mut newest = match self.history.len() {
            HISTORY => self.history.pop_front().map_or_else(Vec::new, |(_, v)| v),
            _ => Vec::with_capacity(x.len()),
        };
        newest.clear();
        newest.extend_from_slice(x);
        self.history.push_back((t, newest));
        let best = wlc::argmax(x);
        let Some(w) = self.winner else {
            self.winner = Some(best);
            return None;
        };
        if best == w || x[best] <= x[w] + self.margin {
            return None;
        }
        // Date the crossing: the last sign change of x_best − x_w in the history.
        let mut t_cross = t;
        let samples: Vec<&(f64, Vec<f64>)> = self.history.iter().collect();
        for k in (1..samples.len()).rev() {
            let (ta, xa) = samples[k - 1];
            let (tb, xb) = samples[k];
            let (da, db) = (xa[best] - xa[w], xb[best] - xb[w]);
            if da <= 0.0 && db > 0.0 {
                t_cross = ta + (tb - ta) * (-da) / (db - da);
                break;
            }
        }
        self.winner = Some(best);
        let reference = *self.reference.get_or_insert(best);
        let is_reference = best == reference;
        if is_reference {
            if let Some(prev) = self.last_reference_onset {
                self.period = Some(t_cross - prev);
            }
            self.last_reference_onset = Some(t_cross);
        }
        Some(Onset {
            t: t_cross,
            neuron: best,
            is_reference,
        })
    }
}
