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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OnsetDetector<F = Vec<f64>> {
    margin: f64,
    winner: Option<usize>,
    reference: Option<usize>,
    history: VecDeque<(f64, F)>,
    last_reference_onset: Option<f64>,
    period: Option<f64>,
}

const HISTORY: usize = 256;

/// One sample as the detector keeps it: any neuron's activity on demand.
///
/// ```
/// use learning::period::Frame;
/// assert_eq!(vec![0.1, 0.7].value(1), 0.7);
/// ```
pub trait Frame {
    /// `x_i`.
    fn value(&self, i: usize) -> f64;
}

impl Frame for Vec<f64> {
    fn value(&self, i: usize) -> f64 {
        self[i]
    }
}

impl Frame for wlc::SparseSample {
    fn value(&self, i: usize) -> f64 {
        self.x_of(i)
    }
}

impl<F: Frame> OnsetDetector<F> {
    /// A detector of frames of type `F`; `margin`: how far a neuron must exceed the winner to
    /// take over.
    ///
    /// ```
    /// let d = learning::OnsetDetector::<wlc::SparseSample>::with_margin(0.05);
    /// assert!(d.winner().is_none());
    /// ```
    pub fn with_margin(margin: f64) -> Self {
        Self {
            margin,
            winner: None,
            reference: None,
            history: VecDeque::with_capacity(HISTORY),
            last_reference_onset: None,
            period: None,
        }
    }

    /// Change the hysteresis (the learner widens it to the noise it estimates at a hand-over).
    ///
    /// ```
    /// let mut d = learning::OnsetDetector::new(0.05);
    /// d.set_margin(0.2);
    /// assert!(d.observe(0.0, &[0.6, 0.4]).is_none());
    /// assert!(d.observe(1.0, &[0.45, 0.55]).is_none()); // leads by 0.1 < 0.2: no switch
    /// ```
    pub fn set_margin(&mut self, margin: f64) {
        self.margin = margin;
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

    /// The frame seen `age` samples ago (0: the last one), while the history holds it.
    ///
    /// ```
    /// let mut d = learning::OnsetDetector::new(0.05);
    /// d.observe(0.0, &[0.9, 0.1]);
    /// d.observe(0.1, &[0.8, 0.2]);
    /// assert_eq!(d.recent(1), Some(&vec![0.9, 0.1]));
    /// assert_eq!(d.recent(2), None);
    /// ```
    pub fn recent(&self, age: usize) -> Option<&F> {
        let len = self.history.len();
        (age < len).then(|| &self.history[len - 1 - age].1)
    }

    /// The buffer the next frame may be written into: the oldest one once the history is
    /// full (no allocation per sample).
    ///
    /// ```
    /// let mut d = learning::OnsetDetector::new(0.05);
    /// assert!(d.spare_frame().is_none()); // nothing to recycle yet
    /// ```
    pub fn spare_frame(&mut self) -> Option<F> {
        (self.history.len() == HISTORY)
            .then(|| self.history.pop_front().map(|(_, f)| f))
            .flatten()
    }

    /// Feed the sample `frame` at `t` whose most active neuron is `best`; returns the onset
    /// confirmed by it, if any.
    ///
    /// ```
    /// let mut d = learning::OnsetDetector::<Vec<f64>>::with_margin(0.05);
    /// assert!(d.observe_frame(0.0, vec![0.9, 0.1], 0).is_none());
    /// let on = d.observe_frame(1.0, vec![0.1, 0.9], 1).unwrap();
    /// assert!((on.t - 0.5).abs() < 1e-12);
    /// ```
    pub fn observe_frame(&mut self, t: f64, frame: F, best: usize) -> Option<Onset> {
        if self.history.len() == HISTORY {
            self.history.pop_front();
        }
        let (x_best, x_w) = match self.winner {
            Some(w) => (frame.value(best), frame.value(w)),
            None => (0.0, 0.0),
        };
        self.history.push_back((t, frame));
        let Some(w) = self.winner else {
            self.winner = Some(best);
            return None;
        };
        if best == w || x_best <= x_w + self.margin {
            return None;
        }
        // Date the crossing: the last sign change of x_best − x_w in the history.
        let mut t_cross = t;
        for k in (1..self.history.len()).rev() {
            let (ta, xa) = &self.history[k - 1];
            let (tb, xb) = &self.history[k];
            let (da, db) = (xa.value(best) - xa.value(w), xb.value(best) - xb.value(w));
            let (ta, tb) = (*ta, *tb);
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

impl OnsetDetector {
    /// `margin`: how far a neuron must exceed the winner to take over.
    pub fn new(margin: f64) -> Self {
        Self::with_margin(margin)
    }

    /// Feed a sample; returns the onset confirmed by it, if any.
    pub fn observe(&mut self, t: f64, x: &[f64]) -> Option<Onset> {
        let mut frame = self.spare_frame().unwrap_or_default();
        frame.clear();
        frame.extend_from_slice(x);
        self.observe_frame(t, frame, wlc::argmax(x))
    }
}
