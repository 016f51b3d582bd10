//! The run loop of [`crate::Run::sparse_observation`]: a teacher on its active set, a learner
//! that observes its members and the quiescent law, and nothing else per sample — optionally
//! with the teacher integrated on a second thread ([`crate::Run::pipeline`]).

use crate::clock::Clock;
use crate::error::{EngineError, Result};
use crate::observer::{Observer, Outcome, Sample, StopReason};
use crate::run::StopWhen;
use crate::teacher::TeacherSource;
use learning::Learner;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;
use wlc::SparseSample;

/// Samples per batch handed from the teacher's thread to the learner's: large enough that the
/// channel's wake-ups stay out of the profile (512 cost 12 % of an n = 500 run: 10.5 s against
/// 9.2 s), a few hundred kB each.
const BATCH: usize = 4096;

/// What the loop needs of a [`crate::Run`].
pub(crate) struct Parts<'a> {
    pub teacher: TeacherSource,
    pub clock: Clock,
    pub learner: Learner,
    pub observers: Vec<&'a mut dyn Observer>,
    pub stop_when: Option<StopWhen<'a>>,
    pub interrupt: Option<Arc<AtomicBool>>,
    pub pipeline: bool,
}

/// The learner's side: one sample in, observers told, the stop test asked.
struct Consumer<'a> {
    clock: Clock,
    learner: Learner,
    observers: Vec<&'a mut dyn Observer>,
    stop_when: Option<StopWhen<'a>>,
    interrupt: Option<Arc<AtomicBool>>,
    processed: usize,
    t_end_s: f64,
}

impl Consumer<'_> {
    /// Take sample `k`; `Some` when the run ends with it.
    fn take(&mut self, k: usize, s: &SparseSample) -> Result<Option<StopReason>> {
        if let Some(report) = self.learner.observe_sparse(s)? {
            for o in self.observers.iter_mut() {
                o.interval(&report, &self.learner);
            }
        }
        let t_s = self.clock.seconds(k);
        let sample = Sample {
            index: k,
            t_s,
            t: s.t,
            x: &[],
            observed: &[],
            sparse: Some(s),
            y: None,
            learner: Some(&self.learner),
        };
        for o in self.observers.iter_mut() {
            o.sample(&sample);
        }
        self.processed += 1;
        self.t_end_s = t_s;
        Ok(crate::run::stop_reason(
            &mut self.stop_when,
            self.interrupt.as_ref(),
            Some(&self.learner),
            &sample,
        ))
    }
}

/// Play the run from the clock's first index to `last` (inclusive) or until it stops.
pub(crate) fn run(parts: Parts<'_>, last: Option<usize>) -> Result<Outcome> {
    let Parts {
        mut teacher,
        clock,
        learner,
        observers,
        stop_when,
        interrupt,
        pipeline,
    } = parts;
    let mut consumer = Consumer {
        clock,
        learner,
        observers,
        stop_when,
        interrupt,
        processed: 0,
        t_end_s: 0.0,
    };
    let first = clock.first_index();
    let stop = if pipeline {
        pipelined(&mut teacher, &mut consumer, first, last)?
    } else {
        let mut s = SparseSample::default();
        let mut k = first;
        loop {
            if last.is_some_and(|l| k > l) {
                break StopReason::PeriodsDone;
            }
            teacher.sparse_activity(clock.model(k), &mut s)?;
            if let Some(reason) = consumer.take(k, &s)? {
                break reason;
            }
            k += 1;
        }
    };
    let mut learner = consumer.learner;
    learner.settle();
    let scale = clock.seconds_per_unit();
    let outcome = Outcome {
        stop,
        samples: consumer.processed,
        t_end_s: consumer.t_end_s,
        teacher_switches: teacher.switches_s(consumer.t_end_s / scale, scale),
        teacher_first_winner: teacher.first_winner(),
        // No learner network runs here: as the full loop reports then.
        learner_first_winner: 0,
        learner_switches: Vec::new(),
        own_network_restarts: 0,
        learner: Some(learner),
    };
    for o in consumer.observers.iter_mut() {
        o.end(&outcome);
    }
    Ok(outcome)
}

/// The teacher integrated on a scoped thread in batches of [`BATCH`] samples, at most three
/// batches ahead; the learner consumes them in order on this thread.
fn pipelined(
    teacher: &mut TeacherSource,
    consumer: &mut Consumer<'_>,
    first: usize,
    last: Option<usize>,
) -> Result<StopReason> {
    let clock = consumer.clock;
    std::thread::scope(|scope| {
        let (full_tx, full_rx) = mpsc::sync_channel::<wlc::Result<(Vec<SparseSample>, usize)>>(2);
        let (empty_tx, empty_rx) = mpsc::channel::<Vec<SparseSample>>();
        scope.spawn(move || {
            let mut k = first;
            loop {
                let mut batch = empty_rx
                    .try_recv()
                    .unwrap_or_else(|_| vec![SparseSample::default(); BATCH]);
                let mut filled = 0;
                while filled < BATCH && last.is_none_or(|l| k <= l) {
                    if let Err(e) = teacher.sparse_activity(clock.model(k), &mut batch[filled]) {
                        let _ = full_tx.send(Err(e));
                        return;
                    }
                    filled += 1;
                    k += 1;
                }
                let done = filled < BATCH;
                // A closed channel: the learner has stopped.
                if full_tx.send(Ok((batch, filled))).is_err() || done {
                    return;
                }
            }
        });
        let mut k = first;
        loop {
            let Ok(batch) = full_rx.recv() else {
                return Ok(StopReason::PeriodsDone);
            };
            let (batch, filled) = batch.map_err(EngineError::from)?;
            for s in &batch[..filled] {
                if let Some(reason) = consumer.take(k, s)? {
                    return Ok(reason);
                }
                k += 1;
            }
            if filled < BATCH {
                return Ok(StopReason::PeriodsDone);
            }
            let _ = empty_tx.send(batch);
        }
    })
}
