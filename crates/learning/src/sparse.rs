//! The learner's per-sample work on a teacher integrated on its active set
//! ([`wlc::SparseSample`]): exact steps for the edges that touch a member, closed-form runs
//! ([`crate::lazy`]) for all the others, brought up to date only when an edge becomes active
//! again or the interval ends. Per sample the work is O(members), not O(n).

use crate::criterion::{EdgeRegression, NoiseFloor};
use crate::lazy::{Coefficients, Sums, advance, law_terms, regression_sums};
use crate::period::{Onset, OnsetDetector};
use crate::timing::TimingRule;
use std::collections::VecDeque;
use std::sync::Arc;
use wlc::{LawConstants, SparseSample};

const NOT_LAZY: u32 = u32::MAX;
const NO_SLOT: u32 = u32::MAX;
const IN_PREVIOUS: u8 = 1;
const IN_CURRENT: u8 = 2;

/// What the learner keeps between active-set samples.
#[derive(Debug, Clone)]
pub(crate) struct SparseState {
    n: usize,
    started: bool,
    samples: usize,
    cur: SparseSample,
    prev: SparseSample,
    // Where each neuron sits in `cur.members` / `prev.members`.
    slot_cur: Vec<u32>,
    slot_prev: Vec<u32>,
    sums: Sums,
    sums_prev: Sums,
    snapshots: Vec<Sums>,
    // The snapshot taken at the current sample, if any.
    snapshot_now: Option<u32>,
    // Per edge: the snapshot its closed-form run started from, or NOT_LAZY.
    lazy: Vec<u32>,
    coef: Vec<Coefficients>,
    constants: Arc<LawConstants>,
    predecessor: Vec<usize>,
    // Edges touching a member at this sample and at the last one, and their marks.
    active: Vec<usize>,
    active_prev: Vec<usize>,
    mark: Vec<u8>,
    recent: VecDeque<SparseSample>,
    onsets: OnsetDetector<SparseSample>,
}

impl SparseState {
    pub(crate) fn new(n: usize, margin: f64) -> Self {
        Self {
            n,
            started: false,
            samples: 0,
            cur: SparseSample::default(),
            prev: SparseSample::default(),
            slot_cur: vec![NO_SLOT; n],
            slot_prev: vec![NO_SLOT; n],
            sums: Sums::default(),
            sums_prev: Sums::default(),
            snapshots: Vec::new(),
            snapshot_now: None,
            lazy: vec![NOT_LAZY; n],
            coef: vec![Coefficients::default(); n],
            constants: Arc::default(),
            predecessor: vec![0; n],
            active: Vec::new(),
            active_prev: Vec::new(),
            mark: vec![0; n],
            recent: VecDeque::with_capacity(4),
            onsets: OnsetDetector::with_margin(margin),
        }
    }

    /// The period estimate of the onset detector.
    pub(crate) fn period(&self) -> Option<f64> {
        self.onsets.period()
    }

    /// Take the sample `s` under wiring `sigma`: every edge touching a member now or at the
    /// last sample steps exactly (after its closed-form run, if it had one, is closed); edges
    /// that stopped touching one start a run. `regression` is `None` during warm-up.
    pub(crate) fn observe(
        &mut self,
        s: &SparseSample,
        sigma: &[usize],
        timing: &mut TimingRule,
        mut regression: Option<&mut EdgeRegression>,
    ) {
        self.samples += 1;
        if !Arc::ptr_eq(&self.constants, &s.constants) {
            self.constants = Arc::clone(&s.constants);
            self.rewire(sigma);
        }
        if !self.started {
            self.started = true;
            self.cur.clone_from(s);
            set_slots(&mut self.slot_cur, &self.cur.members, &[]);
            self.restart(sigma);
            return;
        }
        std::mem::swap(&mut self.prev, &mut self.cur);
        std::mem::swap(&mut self.slot_prev, &mut self.slot_cur);
        let stale = std::mem::take(&mut self.cur.members);
        set_slots(&mut self.slot_cur, &s.members, &stale);
        self.cur.members = stale;
        self.cur.clone_from(s);
        let h = self.cur.t - self.prev.t;
        self.sums_prev = self.sums;
        self.sums.step(
            h,
            timing.epsilon(),
            law_terms(&self.prev.law),
            self.prev.sum,
            law_terms(&self.cur.law),
            self.cur.sum,
        );
        self.snapshot_now = None;
        if let Some(r) = regression.as_deref_mut()
            && h > 0.0
        {
            r.add_time(h);
        }
        self.collect_active();
        let before = self.sums_prev;
        for k in 0..self.active_prev.len() + self.active.len() {
            let j = if k < self.active_prev.len() {
                self.active_prev[k]
            } else {
                let j = self.active[k - self.active_prev.len()];
                if self.mark[j] & IN_PREVIOUS != 0 {
                    continue;
                }
                j
            };
            self.close_run(j, &before, timing, regression.as_deref_mut());
            let i = sigma[j];
            let a = (self.x_prev(i), self.x_prev(j), self.prev.sum);
            let b = (self.x_cur(i), self.x_cur(j), self.cur.sum);
            let dp = timing.step_edge(j, h, a, b);
            if let Some(r) = regression.as_deref_mut()
                && h > 0.0
            {
                r.add_edge(j, 0.5 * h, timing.gamma()[j], dp);
            }
        }
        for k in 0..self.active_prev.len() {
            let j = self.active_prev[k];
            if self.mark[j] & IN_CURRENT == 0 {
                self.lazy[j] = self.snapshot();
            }
            self.mark[j] &= !IN_PREVIOUS;
        }
        for &j in &self.active {
            self.mark[j] = IN_PREVIOUS;
        }
        std::mem::swap(&mut self.active, &mut self.active_prev);
    }

    /// Feed the noise floor the difference of this sample's neuron in rotation.
    pub(crate) fn observe_noise(&mut self, noise: &mut NoiseFloor) {
        let mut frame = if self.recent.len() == 4 {
            self.recent.pop_front().unwrap_or_default()
        } else {
            SparseSample::default()
        };
        frame.clone_from(&self.cur);
        self.recent.push_back(frame);
        let recent = &self.recent;
        let last = recent.len().saturating_sub(1);
        noise.observe_held(self.n, self.samples, |age, i| recent[last - age].x_of(i));
    }

    /// Feed the onset detector this sample.
    pub(crate) fn observe_onset(&mut self) -> Option<Onset> {
        let mut frame = self.onsets.spare_frame().unwrap_or_default();
        frame.clone_from(&self.cur);
        let best = self.cur.winner();
        self.onsets.observe_frame(self.cur.t, frame, best)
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
                self.close_run(j, &now, timing, regression.as_deref_mut());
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
        for &j in &self.active_prev {
            self.mark[j] = 0;
        }
        self.active_prev.clear();
        self.collect_active();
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
                advance(
                    &self.coef[j],
                    &self.snapshots[id as usize],
                    &self.sums,
                    timing.gamma()[j],
                )
                .gamma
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

    /// The edges touching a member of the current sample into `active`, marked.
    fn collect_active(&mut self) {
        self.active.clear();
        for &i in &self.cur.members {
            for j in [i, self.predecessor[i]] {
                if self.mark[j] & IN_CURRENT == 0 {
                    self.mark[j] |= IN_CURRENT;
                    self.active.push(j);
                }
            }
        }
    }

    fn snapshot(&mut self) -> u32 {
        *self.snapshot_now.get_or_insert_with(|| {
            self.snapshots.push(self.sums);
            (self.snapshots.len() - 1) as u32
        })
    }

    fn close_run(
        &mut self,
        j: usize,
        to: &Sums,
        timing: &mut TimingRule,
        regression: Option<&mut EdgeRegression>,
    ) {
        let id = std::mem::replace(&mut self.lazy[j], NOT_LAZY);
        if id == NOT_LAZY {
            return;
        }
        let from = &self.snapshots[id as usize];
        if from.same_time(to) {
            return;
        }
        let coef = &self.coef[j];
        let gamma = timing.gamma()[j];
        let run = advance(coef, from, to, gamma);
        if let Some(r) = regression {
            let (g, f) = r.edge_state(j, gamma);
            let sums = regression_sums(coef, from, to, gamma, g, f);
            r.add_run(j, sums, run.delta_p, run.gamma);
        }
        timing.gamma_mut()[j] = run.gamma;
    }

    #[inline]
    fn x_cur(&self, i: usize) -> f64 {
        match self.slot_cur[i] {
            NO_SLOT => self.cur.law_x(i),
            k => self.cur.x[k as usize],
        }
    }

    #[inline]
    fn x_prev(&self, i: usize) -> f64 {
        match self.slot_prev[i] {
            NO_SLOT => self.prev.law_x(i),
            k => self.prev.x[k as usize],
        }
    }
}

/// Point `slot` at `members` (their positions), after clearing the entries of `stale`.
fn set_slots(slot: &mut [u32], members: &[usize], stale: &[usize]) {
    for &i in stale {
        slot[i] = NO_SLOT;
    }
    for (k, &i) in members.iter().enumerate() {
        slot[i] = k as u32;
    }
}
