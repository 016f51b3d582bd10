//! Latencies in constant memory: a histogram of log-spaced bins, 20 per decade from 1 µs to
//! 100 s, read back as quantiles (each the upper edge of its bin: at most 12 % high).

use std::time::Duration;

const PER_DECADE: f64 = 20.0;
const LOWEST_S: f64 = 1e-6;
const BINS: usize = 160;

/// A latency histogram.
///
/// ```
/// use engine::live::Latency;
/// use std::time::Duration;
/// let mut l = Latency::default();
/// for k in 1..=100 { l.add(Duration::from_micros(10 * k)); }
/// let p50 = l.quantile(0.5).unwrap();
/// assert!(p50 >= 0.5e-3 && p50 < 0.5e-3 * 1.13, "{p50}");
/// assert_eq!(l.count(), 100);
/// ```
#[derive(Debug, Clone)]
pub struct Latency {
    bins: Vec<u64>,
    count: u64,
    max_s: f64,
}

impl Default for Latency {
    fn default() -> Self {
        Self {
            bins: vec![0; BINS],
            count: 0,
            max_s: 0.0,
        }
    }
}

impl Latency {
    /// One latency.
    pub fn add(&mut self, d: Duration) {
        let s = d.as_secs_f64();
        let bin = ((s / LOWEST_S).log10() * PER_DECADE).ceil();
        let bin = if bin.is_finite() {
            bin.max(0.0) as usize
        } else {
            0
        };
        self.bins[bin.min(BINS - 1)] += 1;
        self.count += 1;
        self.max_s = self.max_s.max(s);
    }

    /// Latencies added.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The largest, s.
    pub fn max_s(&self) -> f64 {
        self.max_s
    }

    /// The `q` quantile (0..=1), s: the upper edge of its bin; `None` when empty.
    pub fn quantile(&self, q: f64) -> Option<f64> {
        if self.count == 0 {
            return None;
        }
        let rank = ((q.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (b, &c) in self.bins.iter().enumerate() {
            seen += c;
            if seen >= rank {
                let edge = LOWEST_S * 10f64.powf(b as f64 / PER_DECADE);
                return Some(edge.min(self.max_s));
            }
        }
        Some(self.max_s)
    }
}
