//! A teacher's cycle found as its behaviour streams in: per-frame labels cut into runs, the
//! runs' repeating pattern, and each motif's median duration, all in bounded memory.
//!
//! Labels are classes of motifs a sensor cannot tell apart (a path's two straights); a class
//! of one motif is the motif itself. The pattern is found once, from the first stretch that
//! repeats (a period of `p` runs followed by at least one run more, each class as often as it
//! has motifs, or fewer where alike motifs follow each other and merge), and then held: each
//! new run is placed at the pattern's next position (a missed run skips one, a run that fits
//! neither is a glitch). Positions map to motifs as in a recording: the k-th position of a
//! class is the class's k-th motif in table order; a class with fewer positions than motifs
//! splits its longest positions evenly. Too many glitches in the last period drop the pattern,
//! and it is found again.

use crate::rhythm::median;
use std::collections::VecDeque;

/// Durations kept per position of the pattern (their median is the duration).
const KEPT_PER_POSITION: usize = 16;

/// A completed run of one class: (class, start s, end s).
pub type Run = (usize, f64, f64);

/// Per-frame labels into runs: a new label must hold for `dwell_s` before it opens a run,
/// which then starts at its first frame (a flicker shorter than that is absorbed).
///
/// ```
/// use engine::live::ClassRuns;
/// let mut runs = ClassRuns::new(0.25);
/// let mut done = Vec::new();
/// for k in 0..40 {
///     let label = if k < 10 || (k >= 15 && k < 16) { 0 } else if k < 25 { 1 } else { 2 };
///     if let Some(r) = runs.push(k as f64 * 0.1, Some(label)) { done.push(r); }
/// }
/// // The one-frame flicker at 1.5 s is absorbed; runs of 0 then 1 are complete.
/// assert_eq!(done.len(), 2);
/// assert_eq!((done[1].0, done[1].1, done[1].2), (1, 1.0, 2.5));
/// ```
#[derive(Debug, Clone)]
pub struct ClassRuns {
    dwell_s: f64,
    blurred: bool,
    current: Option<(usize, f64)>,
    candidate: Option<(usize, f64)>,
}

impl ClassRuns {
    /// Runs of labels that hold at least `dwell_s`.
    pub fn new(dwell_s: f64) -> Self {
        Self {
            dwell_s,
            blurred: false,
            current: None,
            candidate: None,
        }
    }

    /// Labels read through a window that blurs each switch (derivatives of a path): between
    /// two classes the estimate passes through a third for a moment (a left turn into a right
    /// one reads "straight" at the switch). A new label that follows such a passing one then
    /// starts where the two meet halfway, where the window's centre crossed the switch.
    pub fn blurred(mut self) -> Self {
        self.blurred = true;
        self
    }

    /// The label of the frame at `t_s` (`None`: nothing recognised, the run goes on); returns
    /// the run that ended, if one did.
    pub fn push(&mut self, t_s: f64, label: Option<usize>) -> Option<Run> {
        let label = label?;
        let Some((class, start)) = self.current else {
            self.current = Some((label, t_s));
            return None;
        };
        if label == class {
            self.candidate = None;
            return None;
        }
        let (cand, since) = match self.candidate {
            Some((c, s)) if c == label => (c, s),
            Some((_, passing)) if self.blurred => {
                let at = 0.5 * (passing + t_s);
                self.candidate = Some((label, at));
                (label, at)
            }
            _ => {
                self.candidate = Some((label, t_s));
                (label, t_s)
            }
        };
        if t_s - since + 1e-12 < self.dwell_s {
            return None;
        }
        self.current = Some((cand, since));
        self.candidate = None;
        Some((class, start, since))
    }

    /// The class running now and since when.
    pub fn current(&self) -> Option<(usize, f64)> {
        self.current
    }
}

/// What the tracker has seen of the cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct SeenCycle {
    /// The cycle, 1-based, from motif 1.
    pub order: Vec<usize>,
    /// Median on-time per motif (motif 1 first), s.
    pub durations_s: Vec<f64>,
    /// Runs placed in the pattern so far.
    pub runs: usize,
    /// Runs that fitted no position.
    pub glitches: usize,
}

/// The cycle of a stream of runs (see the module docs).
///
/// ```
/// use engine::live::CycleTracker;
/// // Classes: 0 = {M1, M2} (alike), 1 = {M3}, 2 = {M4}; the cycle M1 → M3 → M2 → M4.
/// let mut tracker = CycleTracker::new(vec![vec![0, 1], vec![2], vec![3]]);
/// let lengths = [2.0, 3.0, 4.0, 5.0];
/// let classes = [0, 1, 0, 2];
/// let mut t = 0.0;
/// for k in 0..9 {
///     let d = lengths[k % 4];
///     tracker.push((classes[k % 4], t, t + d));
///     t += d;
/// }
/// let seen = tracker.seen().unwrap();
/// assert_eq!(seen.order, vec![1, 3, 2, 4]);
/// assert_eq!(seen.durations_s, vec![2.0, 4.0, 3.0, 5.0]);
/// ```
#[derive(Debug, Clone)]
pub struct CycleTracker {
    classes: Vec<Vec<usize>>,
    n: usize,
    // Recent runs (bounded) for finding the pattern; the first run ever is cut by the start.
    recent: VecDeque<Run>,
    first_dropped: bool,
    pattern: Option<Pattern>,
    seen: Option<SeenCycle>,
}

#[derive(Debug, Clone)]
struct Pattern {
    classes: Vec<usize>,
    place: usize,
    durations: Vec<VecDeque<f64>>,
    runs: usize,
    glitches: usize,
    recent_glitches: VecDeque<bool>,
}

impl CycleTracker {
    /// A tracker of the motifs grouped into `classes` (motifs 0-based; every motif in one
    /// class).
    pub fn new(classes: Vec<Vec<usize>>) -> Self {
        let n = classes.iter().map(Vec::len).sum();
        Self {
            classes,
            n,
            recent: VecDeque::new(),
            first_dropped: false,
            pattern: None,
            seen: None,
        }
    }

    /// One completed run. Returns true when what is seen changed.
    pub fn push(&mut self, run: Run) -> bool {
        if !self.first_dropped {
            self.first_dropped = true;
            return false;
        }
        self.recent.push_back(run);
        while self.recent.len() > 4 * self.n + 4 {
            self.recent.pop_front();
        }
        match &mut self.pattern {
            Some(p) => {
                p.place_run(run);
                let period = p.classes.len();
                let lost = p.recent_glitches.iter().filter(|&&g| g).count() * 3 > period
                    && p.recent_glitches.len() >= period;
                if lost {
                    self.pattern = None;
                    return self.find();
                }
            }
            None => return self.find(),
        }
        self.update()
    }

    /// The cycle seen, once its pattern is found.
    pub fn seen(&self) -> Option<&SeenCycle> {
        self.seen.as_ref()
    }

    /// The shortest period p whose pattern the latest runs repeat: for p + 1 runs when each
    /// class comes as often as it has motifs, for 2p runs when a class comes less often (alike
    /// motifs that follow each other merge into one run); every class present. The latest
    /// stretch is preferred, so a stream's faulty start does not decide.
    fn find(&mut self) -> bool {
        let seq: Vec<usize> = self.recent.iter().map(|r| r.0).collect();
        let k = self.classes.len();
        for p in k.max(2)..=self.n.min(seq.len().saturating_sub(1)) {
            for start in (0..seq.len() - p).rev() {
                let end = seq.len().min(start + 2 * p);
                if end - start < p + 1 || !(start + p..end).all(|i| seq[i] == seq[i - p]) {
                    continue;
                }
                let pattern = &seq[start..start + p];
                let counts: Vec<usize> = (0..k)
                    .map(|c| pattern.iter().filter(|&&x| x == c).count())
                    .collect();
                let exact = counts.iter().zip(&self.classes).all(|(&c, m)| c == m.len());
                let merged = counts
                    .iter()
                    .zip(&self.classes)
                    .all(|(&c, m)| c >= 1 && c <= m.len())
                    && end - start == 2 * p;
                if !(exact || merged) {
                    continue;
                }
                let mut found = Pattern {
                    classes: pattern.to_vec(),
                    place: 0,
                    durations: vec![VecDeque::new(); p],
                    runs: 0,
                    glitches: 0,
                    recent_glitches: VecDeque::new(),
                };
                for &r in self.recent.iter().skip(start) {
                    found.place_run(r);
                }
                self.pattern = Some(found);
                return self.update();
            }
        }
        false
    }

    /// The order and durations of the pattern's medians. Which of alike motifs is which
    /// depends on where the pattern is read from; of its rotations the one whose order is
    /// the least (read as a list) is taken, so the answer does not depend on when the stream
    /// started.
    fn update(&mut self) -> bool {
        let Some(p) = &self.pattern else {
            return false;
        };
        let mean: Vec<f64> = p
            .durations
            .iter()
            .map(|d| median(&d.iter().copied().collect::<Vec<_>>()))
            .collect();
        if mean.iter().any(|m| !(m.is_finite() && *m > 0.0)) {
            return false;
        }
        let period = p.classes.len();
        let best = (0..period)
            .filter_map(|r| {
                let mut classes = p.classes.clone();
                let mut means = mean.clone();
                classes.rotate_left(r);
                means.rotate_left(r);
                assign(&self.classes, &classes, &means, self.n)
            })
            .min_by(|a, b| a.0.cmp(&b.0));
        let Some((order, durations_s)) = best else {
            return false;
        };
        let seen = SeenCycle {
            order,
            durations_s,
            runs: p.runs,
            glitches: p.glitches,
        };
        let changed = self.seen.as_ref() != Some(&seen);
        self.seen = Some(seen);
        changed
    }
}

/// A cycle of classes with each position's duration into motifs: the k-th position of a class
/// is its k-th motif (in table order), and a class with fewer positions than motifs splits its
/// longest positions evenly. Returns `(position, share of its duration, motif)` in cycle order,
/// or `None` where a class has more positions than motifs. Recordings of paths and live
/// streams number alike motifs by this one rule.
///
/// ```
/// // Classes {M1, M2} (alike) and {M3}; the cycle straight 6 s, M3 2 s: M1 and M2 share the 6 s.
/// let slots = engine::live::cycle::motif_slots(&[vec![0, 1], vec![2]], &[0, 1], &[6.0, 2.0]).unwrap();
/// assert_eq!(slots, vec![(0, 0.5, 0), (0, 0.5, 1), (1, 1.0, 2)]);
/// ```
pub fn motif_slots(
    classes: &[Vec<usize>],
    pattern: &[usize],
    mean: &[f64],
) -> Option<Vec<(usize, f64, usize)>> {
    let period = pattern.len();
    let mut parts = vec![1usize; period];
    let mut slots: Vec<(usize, f64, usize)> = Vec::new();
    for (c, motifs) in classes.iter().enumerate() {
        let positions: Vec<usize> = (0..period).filter(|&q| pattern[q] == c).collect();
        for _ in positions.len()..motifs.len() {
            let &longest = positions.iter().max_by(|&&a, &&b| {
                (mean[a] / parts[a] as f64).total_cmp(&(mean[b] / parts[b] as f64))
            })?;
            parts[longest] += 1;
        }
        let mut m = motifs.iter();
        for &q in &positions {
            for _ in 0..parts[q] {
                slots.push((q, 1.0 / parts[q] as f64, *m.next()?));
            }
        }
    }
    slots.sort_by_key(|s| s.0);
    Some(slots)
}

/// [`motif_slots`] as (order from motif 1, 1-based; duration per motif).
fn assign(
    classes: &[Vec<usize>],
    pattern: &[usize],
    mean: &[f64],
    n: usize,
) -> Option<(Vec<usize>, Vec<f64>)> {
    let slots = motif_slots(classes, pattern, mean)?;
    let mut durations_s = vec![0.0; n];
    for &(q, share, m) in &slots {
        durations_s[m] = mean[q] * share;
    }
    let cycle: Vec<usize> = slots.iter().map(|s| s.2).collect();
    let first = cycle.iter().position(|&m| m == 0)?;
    let mut order: Vec<usize> = cycle.iter().map(|m| m + 1).collect();
    order.rotate_left(first);
    Some((order, durations_s))
}

impl Pattern {
    fn place_run(&mut self, run: Run) {
        let period = self.classes.len();
        let glitch = if run.0 == self.classes[self.place % period] {
            self.record(self.place % period, run.2 - run.1);
            self.place += 1;
            false
        } else if run.0 == self.classes[(self.place + 1) % period] {
            self.place += 1;
            self.record(self.place % period, run.2 - run.1);
            self.place += 1;
            true
        } else {
            true
        };
        self.glitches += usize::from(glitch);
        self.recent_glitches.push_back(glitch);
        while self.recent_glitches.len() > period {
            self.recent_glitches.pop_front();
        }
    }

    fn record(&mut self, position: usize, d: f64) {
        let kept = &mut self.durations[position];
        if kept.len() == KEPT_PER_POSITION {
            kept.pop_front();
        }
        kept.push_back(d);
        self.runs += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_without_look_alikes_is_found_after_one_period_and_a_run() {
        let mut tracker = CycleTracker::new((0..4).map(|m| vec![m]).collect());
        let order = [0, 2, 1, 3];
        let d = [1.0, 2.0, 3.0, 4.0];
        let mut t = 0.0;
        let mut found_after = None;
        for k in 0..12 {
            let m = order[k % 4];
            tracker.push((m, t, t + d[m]));
            t += d[m];
            if found_after.is_none() && tracker.seen().is_some() {
                found_after = Some(k);
            }
        }
        // Run 0 is cut by the start; runs 1..=5 show the period and one run more.
        assert_eq!(found_after, Some(5));
        let seen = tracker.seen().unwrap();
        assert_eq!(seen.order, vec![1, 3, 2, 4]);
        assert_eq!(seen.durations_s, d.to_vec());
    }

    #[test]
    fn a_skipped_motif_is_a_glitch_and_the_medians_hold() {
        let mut tracker = CycleTracker::new((0..3).map(|m| vec![m]).collect());
        let mut t = 0.0;
        for k in 0..30 {
            let m = k % 3;
            if k == 14 {
                continue;
            }
            let d = [1.0, 2.0, 3.0][m];
            tracker.push((m, t, t + d));
            t += d;
        }
        let seen = tracker.seen().unwrap();
        assert_eq!(seen.order, vec![1, 2, 3]);
        assert_eq!(seen.durations_s, vec![1.0, 2.0, 3.0]);
        assert_eq!(seen.glitches, 1);
    }

    #[test]
    fn alike_motifs_that_follow_each_other_split_their_run() {
        // Classes {M1, M2} straight and {M3}: M1 → M2 → M3 is seen as straight, M3.
        let mut tracker = CycleTracker::new(vec![vec![0, 1], vec![2]]);
        let mut t = 0.0;
        for k in 0..10 {
            let (c, d) = if k % 2 == 0 { (0, 6.0) } else { (1, 2.0) };
            tracker.push((c, t, t + d));
            t += d;
        }
        let seen = tracker.seen().unwrap();
        assert_eq!(seen.order, vec![1, 2, 3]);
        assert_eq!(seen.durations_s, vec![3.0, 3.0, 2.0]);
    }
}
