//! The device: which note or chord sounds when, as the activity x(t) plays it.

use engine::wlc::{Motifs, argmax};

/// One motif's stretch of a performance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Played {
    /// The motif, 0-based.
    pub motif: usize,
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// The motif of `played` (in time order) sounding at `t` s; `None` past its end.
///
/// ```
/// use motifs_midi::{Played, device::motif_at};
/// let played = [Played { motif: 2, start_s: 0.0, end_s: 1.0 }, Played { motif: 0, start_s: 1.0, end_s: 2.0 }];
/// assert_eq!((motif_at(&played, 0.5), motif_at(&played, 1.0), motif_at(&played, 2.5)), (Some(2), Some(0), None));
/// ```
pub fn motif_at(played: &[Played], t: f64) -> Option<usize> {
    played
        .get(played.partition_point(|p| p.end_s <= t))
        .map(|p| p.motif)
}

/// A MIDI performer: the motif of the most active neuron sounds (paper eq. 24), switching
/// where the two neurons' activities cross between control ticks (linear interpolation), so
/// switch times do not depend on the control rate.
///
/// ```
/// use engine::wlc::Motifs;
/// let mut p = motifs_midi::Performer::new(2, 100.0);
/// p.advance(&[0.9, 0.1], 0.01);
/// p.advance(&[0.1, 0.9], 0.01); // they cross half way through this tick
/// let played = p.behaviour();
/// assert_eq!(played.len(), 2);
/// assert!((played[1].start_s - 0.015).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Performer {
    n: usize,
    rate_hz: f64,
    t_s: f64,
    last: Vec<f64>,
    played: Vec<Played>,
}

impl Performer {
    /// A performer of `n` motifs reading the activity `rate_hz` times a second.
    pub fn new(n: usize, rate_hz: f64) -> Self {
        Self {
            n,
            rate_hz,
            t_s: 0.0,
            last: Vec::new(),
            played: Vec::new(),
        }
    }
}

impl Motifs for Performer {
    /// What was played, in time order.
    type Behaviour = Vec<Played>;

    fn motif_count(&self) -> usize {
        self.n
    }

    fn advance(&mut self, x: &[f64], dt: f64) {
        let w = argmax(x);
        let end = self.t_s + dt;
        match self.played.last_mut() {
            Some(p) if p.motif == w => p.end_s = end,
            Some(p) => {
                let m = p.motif;
                let (before, now) = (self.last[m] - self.last[w], x[m] - x[w]);
                let f = if before > 0.0 && now < before {
                    (before / (before - now)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let at = self.t_s + f * dt;
                p.end_s = at;
                self.played.push(Played {
                    motif: w,
                    start_s: at,
                    end_s: end,
                });
            }
            None => self.played.push(Played {
                motif: w,
                start_s: self.t_s,
                end_s: end,
            }),
        }
        self.t_s = end;
        self.last.clear();
        self.last.extend_from_slice(x);
    }

    fn behaviour(&self) -> &Vec<Played> {
        &self.played
    }

    fn sample_rate_hz(&self) -> f64 {
        self.rate_hz
    }

    fn reset(&mut self) {
        self.t_s = 0.0;
        self.last.clear();
        self.played.clear();
    }
}
