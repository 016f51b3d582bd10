//! The learner's per-sample work on a teacher integrated on its active set
//! ([`wlc::SparseSample`]): exact steps for the edges that touch a member, closed-form runs
//! ([`crate::lazy`]) for all the others, brought up to date only when an edge becomes active
//! again or the interval ends. Per sample the work is O(members), not O(n).

use crate::criterion::{EdgeRegression, NoiseFloor};
use crate::lazy::{Coefficients, Sums, advance, law_terms, regression_sums};
use crate::period::{Onset, OnsetDetector};
use crate::timing::{EdgeEnd, TimingRule};
use std::sync::Arc;
use wlc::{LawConstants, SparseSample};

const NOT_LAZY: u32 = u32::MAX;
const NEVER: u32 = u32::MAX;
const IN_PREVIOUS: u8 = 1;
const IN_CURRENT: u8 = 2;
/// A member within this relative distance of its law value is treated as on the law: the
/// teacher's own integration is no more accurate than that (its tolerance on `ln x` is
/// 1e-10), and the learner's error from it is below `ON_LAW · (∫p + |∫G − Δx|)` per run,
/// ~1e-14 in γ. It spares the exact steps of the far successors and of neurons that have
/// settled since they switched off.
const ON_LAW: f64 = 1e-10;

/// Where each neuron sat in the members of the sample with index `stamp`.
#[derive(Debug, Clone, Copy)]
struct Slot {
    stamp: u32,
    position: u32,
}

/// What the learner keeps between active-set samples. The samples themselves live in the
/// onset detector's history (the last one and the one before feed the steps, the last four
/// the noise floor).
#[derive(Debug, Clone)]
pub(crate) struct SparseState {
    n: usize,
    // Samples seen; the current one has index `samples − 1`.
    samples: u32,
    // Member positions of the last four samples, by index mod 4.
    slots: [Vec<Slot>; 4],
    sums: Sums,
    sums_prev: Sums,
    snapshots: Vec<Sums>,
    // The snapshot taken at the current sample, if any.
    snapshot_now: Option<u32>,
    // Per edge: the snapshot its closed-form run started from, or NOT_LAZY.
    lazy: Vec<u32>,
    // Per edge: its terms at the end of its last exact step, and that sample's index.
    ends: Vec<(u32, EdgeEnd)>,
    coef: Vec<Coefficients>,
    constants: Arc<LawConstants>,
    predecessor: Vec<usize>,
    // Edges touching a member at this sample and at the last one, and their marks.
    active: Vec<usize>,
    active_prev: Vec<usize>,
    mark: Vec<u8>,
    // The members off the law at this sample and at the last one.
    off_law: Vec<usize>,
    off_law_prev: Vec<usize>,
    onsets: OnsetDetector<SparseSample>,
}

impl SparseState {
    pub(crate) fn new(n: usize, margin: f64) -> Self {
        let slot = Slot {
            stamp: NEVER,
            position: 0,
        };
        Self {
            n,
            samples: 0,
            slots: std::array::from_fn(|_| vec![slot; n]),
            sums: Sums::default(),
            sums_prev: Sums::default(),
            snapshots: Vec::new(),
            snapshot_now: None,
            lazy: vec![NOT_LAZY; n],
            ends: vec![(NEVER, EdgeEnd::default()); n],
            coef: vec![Coefficients::default(); n],
            constants: Arc::default(),
            predecessor: vec![0; n],
            active: Vec::new(),
            active_prev: Vec::new(),
            mark: vec![0; n],
            off_law: Vec::new(),
            off_law_prev: Vec::new(),
            onsets: OnsetDetector::with_margin(margin),
        }
    }

    /// The period estimate of the onset detector.
    pub(crate) fn period(&self) -> Option<f64> {
        self.onsets.period()
    }

    /// Take the sample `s` under wiring `sigma`: every edge touching a member now or at the
    /// last sample steps exactly (after its closed-form run, if it had one, is closed); edges
    /// that stopped touching one start a run. `regression` is `None` during warm-up. Returns
    /// the onset this sample confirms, if any (the caller ends the interval).
    pub(crate) fn observe(
        &mut self,
        s: &SparseSample,
        sigma: &[usize],
        timing: &mut TimingRule,
        mut regression: Option<&mut EdgeRegression>,
    ) -> Option<Onset> {
        let k = self.samples;
        self.samples += 1;
        let mut frame = self.onsets.spare_frame().unwrap_or_default();
        frame.clone_from(s);
        let onset = self.onsets.observe_frame(s.t, frame, s.winner());
        let slots = &mut self.slots[k as usize % 4];
        for (p, &i) in s.members.iter().enumerate() {
            slots[i] = Slot {
                stamp: k,
                position: p as u32,
            };
        }
        if !Arc::ptr_eq(&self.constants, &s.constants) {
            self.constants = Arc::clone(&s.constants);
            self.rewire(sigma);
        }
        if k == 0 {
            self.restart(sigma);
            return onset;
        }
        let (Some(cur), Some(prev)) = (self.onsets.recent(0), self.onsets.recent(1)) else {
            return onset;
        };
        let h = cur.t - prev.t;
        self.sums_prev = self.sums;
        self.sums.step(
            h,
            timing.epsilon(),
            law_terms(&prev.law),
            prev.sum,
            law_terms(&cur.law),
            cur.sum,
        );
        self.snapshot_now = None;
        if let Some(r) = regression.as_deref_mut()
            && h > 0.0
        {
            r.add_time(h);
        }
        // The members off the law decide the active edges; while they stay the same (hundreds
        // of samples at a time), so do the edges.
        std::mem::swap(&mut self.off_law, &mut self.off_law_prev);
        off_law_members(cur, &mut self.off_law);
        let same = self.off_law == self.off_law_prev;
        if same {
            self.active.clear();
        } else {
            collect_active(
                &mut self.active,
                &mut self.mark,
                &self.off_law,
                &self.predecessor,
            );
        }
        let (slots_cur, slots_prev) = (
            &self.slots[k as usize % 4],
            &self.slots[(k as usize + 3) % 4],
        );
        let x_cur = |i: usize| activity(cur, slots_cur, k, i);
        let x_prev = |i: usize| activity(prev, slots_prev, k - 1, i);
        let (n_prev, n_cur) = (self.active_prev.len(), self.active.len());
        for e in 0..n_prev + n_cur {
            let j = if e < n_prev {
                self.active_prev[e]
            } else {
                let j = self.active[e - n_prev];
                if self.mark[j] & IN_PREVIOUS != 0 {
                    continue;
                }
                j
            };
            if self.lazy[j] != NOT_LAZY {
                close_run(
                    &mut self.lazy[j],
                    &self.snapshots,
                    &self.coef[j],
                    j,
                    &self.sums_prev,
                    timing,
                    regression.as_deref_mut(),
                );
            }
            let i = sigma[j];
            let a = match self.ends[j] {
                (stamp, end) if stamp == k - 1 => end,
                _ => timing.edge_end(x_prev(i), x_prev(j), prev.sum),
            };
            let b = timing.edge_end(x_cur(i), x_cur(j), cur.sum);
            self.ends[j] = (k, b);
            let dp = timing.step_edge(j, h, a, b);
            if let Some(r) = regression.as_deref_mut()
                && h > 0.0
            {
                r.add_edge(j, 0.5 * h, timing.gamma()[j], dp);
            }
        }
        if same {
            return onset;
        }
        for e in 0..n_prev {
            let j = self.active_prev[e];
            if self.mark[j] & IN_CURRENT == 0 {
                self.lazy[j] = self.snapshot();
            }
            self.mark[j] &= !IN_PREVIOUS;
        }
        for &j in &self.active {
            self.mark[j] = IN_PREVIOUS;
        }
        std::mem::swap(&mut self.active, &mut self.active_prev);
        onset
    }

    /// Feed the noise floor the difference of this sample's neuron in rotation.
    pub(crate) fn observe_noise(&self, noise: &mut NoiseFloor) {
        let k = self.samples - 1;
        let held = (k as usize + 1).min(4);
        noise.observe_held(self.n, held, |age, i| {
            let stamp = k - age as u32;
            self.onsets.recent(age).map_or(0.0, |f| {
                activity(f, &self.slots[stamp as usize % 4], stamp, i)
            })
        });
    }

    /// Close every closed-form run at the current sample (the end of an interval, or a
    /// caller that wants every γ); with `reopen`, the edges closed start new runs from here.
    pub(crate) fn close_all(
        &mut self,
        timing: &mut TimingRule,
        mut regression: Option<&mut EdgeRegression>,
        reopen: bool,
    ) {
        let now = self.sums;
        for j in 0..self.n {
            if self.lazy[j] != NOT_LAZY {
                close_run(
                    &mut self.lazy[j],
                    &self.snapshots,
                    &self.coef[j],
                    j,
                    &now,
                    timing,
                    regression.as_deref_mut(),
                );
                if reopen {
                    self.lazy[j] = self.snapshot();
                }
            }
        }
    }

    /// After an interval ended here (every run closed): the sums start again from zero, and
    /// every edge not touching a member starts a run under the (possibly new) wiring.
    pub(crate) fn restart(&mut self, sigma: &[usize]) {
        self.rewire(sigma);
        self.sums = Sums::default();
        self.sums_prev = Sums::default();
        self.snapshots.clear();
        self.snapshot_now = None;
        self.ends.iter_mut().for_each(|e| e.0 = NEVER);
        for &j in &self.active_prev {
            self.mark[j] = 0;
        }
        self.active_prev.clear();
        if let Some(cur) = self.onsets.recent(0) {
            off_law_members(cur, &mut self.off_law);
            collect_active(
                &mut self.active,
                &mut self.mark,
                &self.off_law,
                &self.predecessor,
            );
        }
        for &j in &self.active {
            self.mark[j] = IN_PREVIOUS;
        }
        std::mem::swap(&mut self.active, &mut self.active_prev);
        // Every edge "starts a run" here; those touching a member close it, empty, at the
        // next sample.
        let id = self.snapshot();
        self.lazy.iter_mut().for_each(|l| *l = id);
    }

    /// γ_j now: its stored value, or where its open run has brought it.
    pub(crate) fn gamma_of(&self, j: usize, timing: &TimingRule) -> f64 {
        match self.lazy[j] {
            NOT_LAZY => timing.gamma()[j],
            id => {
                let from = &self.snapshots[id as usize];
                advance(&self.coef[j], from, &self.sums, timing.gamma()[j]).gamma
            }
        }
    }

    fn rewire(&mut self, sigma: &[usize]) {
        let c = &self.constants;
        if c.len() != self.n {
            return;
        }
        for (j, &i) in sigma.iter().enumerate() {
            self.coef[j] = Coefficients::new(c.a[i], c.b[i], c.a[j], c.b[j]);
            self.predecessor[i] = j;
        }
    }

    fn snapshot(&mut self) -> u32 {
        *self.snapshot_now.get_or_insert_with(|| {
            self.snapshots.push(self.sums);
            (self.snapshots.len() - 1) as u32
        })
    }
}

/// The members of `sample` farther than [`ON_LAW`] from their law value into `out`.
fn off_law_members(sample: &SparseSample, out: &mut Vec<usize>) {
    out.clear();
    for (&i, &x) in sample.members.iter().zip(&sample.x) {
        let law = sample.law_x(i);
        if (x - law).abs() > ON_LAW * law {
            out.push(i);
        }
    }
}

/// The edges touching one of `members` (each one's own edge and the edge into it) into
/// `active`, marked `IN_CURRENT`.
fn collect_active(
    active: &mut Vec<usize>,
    mark: &mut [u8],
    members: &[usize],
    predecessor: &[usize],
) {
    active.clear();
    for &i in members {
        for j in [i, predecessor[i]] {
            if mark[j] & IN_CURRENT == 0 {
                mark[j] |= IN_CURRENT;
                active.push(j);
            }
        }
    }
}

/// Neuron i's activity in sample `s` (index `stamp`): its member value, else the law's.
#[inline]
fn activity(s: &SparseSample, slots: &[Slot], stamp: u32, i: usize) -> f64 {
    match slots[i] {
        Slot {
            stamp: st,
            position,
        } if st == stamp => s.x[position as usize],
        _ => s.law_x(i),
    }
}

/// Close edge j's open run (if any) at `to`: γ and, outside warm-up, its regression sums.
fn close_run(
    lazy: &mut u32,
    snapshots: &[Sums],
    coef: &Coefficients,
    j: usize,
    to: &Sums,
    timing: &mut TimingRule,
    regression: Option<&mut EdgeRegression>,
) {
    let id = std::mem::replace(lazy, NOT_LAZY);
    if id == NOT_LAZY {
        return;
    }
    let from = &snapshots[id as usize];
    if from.same_time(to) {
        return;
    }
    let gamma = timing.gamma()[j];
    let run = advance(coef, from, to, gamma);
    if let Some(r) = regression {
        let (g, f) = r.edge_state(j, gamma);
        let sums = regression_sums(coef, from, to, gamma, g, f);
        r.add_run(j, sums, run.delta_p, run.gamma);
    }
    timing.gamma_mut()[j] = run.gamma;
}
