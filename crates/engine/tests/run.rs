//! The run engine: stop reasons, backend ticks at their own rates, and what a learner changes
//! (nothing, for the teacher's behaviour).

use engine::{
    Clock, EngineError, Observation, Observer, Outcome, Role, Run, Sample, StopReason,
    TeacherSource,
};
use learning::{Learner, LearnerConfig};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use wlc::{ActivityTrace, Couplings, Motifs, Network, Pathway, WinnerLog, initial_state};

fn teacher() -> TeacherSource {
    let net = Network::new(
        Pathway::from_order(&[1, 3, 2]).unwrap(),
        Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(),
        1e-4,
    )
    .unwrap();
    TeacherSource::network(net, &initial_state(3, 0, 1e-4)).unwrap()
}

fn learner() -> Learner {
    Learner::new(LearnerConfig::new(1e-4, vec![1.6, 0.1, 2.3])).unwrap()
}

/// Raises the interrupt flag at a given sample, as a Ctrl-C handler would.
struct RaiseAt(usize, Arc<AtomicBool>);

impl Observer for RaiseAt {
    fn sample(&mut self, s: &Sample<'_>) {
        if s.index == self.0 {
            self.1.store(true, Ordering::Relaxed);
        }
    }
}

#[test]
fn an_interrupt_stops_the_run_at_that_sample() {
    let flag = Arc::new(AtomicBool::new(false));
    let mut raise = RaiseAt(250, flag.clone());
    let out = Run::new(teacher(), Clock::rate(100.0, 1.0))
        .learner(learner(), Observation::exact())
        .observer(&mut raise)
        .interrupt(flag)
        .samples(10_000)
        .run()
        .unwrap();
    assert_eq!(out.stop, StopReason::Interrupted);
    assert_eq!(out.samples, 251);
    assert_eq!(out.t_end_s, 2.5);
}

#[test]
fn a_recorded_teacher_ends_with_its_recording() {
    let trace = ActivityTrace {
        t: (0..50).map(|k| k as f64 * 0.01).collect(),
        x: (0..50)
            .map(|k| {
                if k < 25 {
                    vec![0.9, 0.05, 0.05]
                } else {
                    vec![0.05, 0.9, 0.05]
                }
            })
            .collect(),
    };
    let mut log = WinnerLog::new(3, 100.0);
    let out = Run::new(
        TeacherSource::recorded(trace, 100.0),
        Clock::rate(100.0, 1.0),
    )
    .backend(Role::Teacher, &mut log)
    .run()
    .unwrap();
    assert_eq!(out.stop, StopReason::EndOfRecording);
    assert_eq!(out.samples, 50);
    assert_eq!(log.behaviour().len(), 50);
    assert_eq!(log.behaviour()[24..26], [0, 1]);
}

#[test]
fn a_stop_condition_ends_the_run_as_converged() {
    let out = Run::new(teacher(), Clock::steps(0.05))
        .learner(learner(), Observation::exact())
        .own_network(false)
        .stop_when(|l, _| l.iterations().map(|_| StopReason::Converged))
        .run()
        .unwrap();
    assert_eq!(out.stop, StopReason::Converged);
    assert_eq!(out.learner.unwrap().sigma(), &[2, 0, 1]);
}

#[test]
fn backends_tick_at_their_own_rates_whatever_the_observation_rate() {
    // 2 s observed at 100 Hz; a 30 Hz and a 1000 Hz backend tick at m / rate ≤ 2 s.
    let (mut slow, mut fast) = (WinnerLog::new(3, 30.0), WinnerLog::new(3, 1000.0));
    Run::new(teacher(), Clock::rate(100.0, 0.05))
        .backend(Role::Teacher, &mut slow)
        .backend(Role::Teacher, &mut fast)
        .samples(200)
        .run()
        .unwrap();
    assert_eq!(slow.behaviour().len(), 61);
    assert_eq!(fast.behaviour().len(), 2001);
    // The slow backend saw the same teacher as the fast one at the same instants.
    for (m, w) in slow.behaviour().iter().enumerate() {
        let k = (m as f64 / 30.0 * 1000.0).round() as usize;
        if (k as f64 / 1000.0 - m as f64 / 30.0).abs() < 1e-12 {
            assert_eq!(*w, fast.behaviour()[k], "tick {m}");
        }
    }
}

#[test]
fn the_teachers_behaviour_does_not_depend_on_a_learner_watching() {
    let (mut alone, mut watched, mut copy) = (
        WinnerLog::new(3, 1000.0),
        WinnerLog::new(3, 1000.0),
        WinnerLog::new(3, 1000.0),
    );
    Run::new(teacher(), Clock::rate(100.0, 0.05))
        .backend(Role::Teacher, &mut alone)
        .samples(3000)
        .run()
        .unwrap();
    Run::new(teacher(), Clock::rate(100.0, 0.05))
        .learner(learner(), Observation::noisy(0.01, 3))
        .backend(Role::Teacher, &mut watched)
        .backend(Role::Learner, &mut copy)
        .samples(3000)
        .run()
        .unwrap();
    assert_eq!(alone.behaviour(), watched.behaviour());
    assert_eq!(copy.behaviour().len(), watched.behaviour().len());
}

#[test]
fn backends_that_do_not_fit_are_refused_before_the_run() {
    let mut wrong = WinnerLog::new(4, 10.0);
    let err = Run::new(teacher(), Clock::rate(100.0, 1.0))
        .backend(Role::Teacher, &mut wrong)
        .samples(10)
        .run()
        .unwrap_err();
    assert!(
        matches!(
            err,
            EngineError::Backend {
                role: "teacher",
                ..
            }
        ),
        "{err}"
    );
    let mut lonely = WinnerLog::new(3, 10.0);
    let err = Run::new(teacher(), Clock::rate(100.0, 1.0))
        .backend(Role::Learner, &mut lonely)
        .samples(10)
        .run()
        .unwrap_err();
    assert!(matches!(err, EngineError::NoLearnerNetwork), "{err}");
    let err = Run::new(teacher(), Clock::rate(100.0, 1.0))
        .run()
        .unwrap_err();
    assert!(matches!(err, EngineError::Endless), "{err}");
}

/// Observers are told the end, with the outcome.
#[test]
fn observers_see_the_end() {
    #[derive(Default)]
    struct End(Option<StopReason>, usize);
    impl Observer for End {
        fn sample(&mut self, _: &Sample<'_>) {
            self.1 += 1;
        }
        fn end(&mut self, o: &Outcome) {
            self.0 = Some(o.stop);
        }
    }
    let mut end = End::default();
    Run::new(teacher(), Clock::rate(10.0, 1.0))
        .observer(&mut end)
        .samples(9)
        .run()
        .unwrap();
    assert_eq!((end.0, end.1), (Some(StopReason::PeriodsDone), 10));
}
