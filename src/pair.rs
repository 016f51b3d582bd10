//! A teacher/learner pair run: the teacher's network plays, the learner watches its samples
//! (optionally noisy) and rewires and tunes its own network, period by period.

use crate::config::{Config, GAMMA0_RANGE, LearnerSection};
use crate::error::Result;
use crate::teacher::{Recording, Teacher};
use learning::{IterationReport, Learner, LearnerConfig, Phase};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wlc::{Switch, SwitchTracker};

/// Everything a pair run recorded.
#[derive(Debug, Clone)]
pub struct PairRecording {
    /// Teacher activity and switches (seconds).
    pub teacher: Recording,
    /// Learner's own activity y(t) and its switches (seconds).
    pub learner: Recording,
    /// γ(t) at the output samples.
    pub gamma: Vec<Vec<f64>>,
    /// The learner's report per finished interval (times in model units).
    pub events: Vec<IterationReport>,
    /// γ0 used.
    pub gamma0: Vec<f64>,
    /// The learner at the end.
    pub final_learner: Learner,
}

/// γ0 from the config, else drawn uniformly from [`GAMMA0_RANGE`] with the learner's seed.
pub fn gamma0(section: &LearnerSection, n: usize) -> Vec<f64> {
    section.gamma0.clone().unwrap_or_else(|| {
        let mut rng = ChaCha8Rng::seed_from_u64(section.seed);
        (0..n)
            .map(|_| rng.random_range(GAMMA0_RANGE.0..GAMMA0_RANGE.1))
            .collect()
    })
}

/// A standard normal deviate (Box–Muller), reproducible from the generator.
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Run the pair for `seconds`; `on_sample(x, y, dt)` sees every observation (true teacher
/// activity, the learner's own activity, the sample spacing in seconds) — the hook of the
/// motif backends. With `recorded`, the learner observes that activity estimate (one frame per
/// listener hop) instead of the teacher network.
///
/// # Errors
/// A network or learner failure.
pub fn run_pair(
    cfg: &Config,
    teacher: &Teacher,
    section: &LearnerSection,
    seconds: f64,
    recorded: Option<&wlc::ActivityTrace>,
    mut on_sample: impl FnMut(&[f64], &[f64], f64),
) -> Result<PairRecording> {
    let n = teacher.network.len();
    let scale = teacher.time_scale_s;
    let g0 = gamma0(section, n);
    let mut lc = LearnerConfig::new(cfg.epsilon, g0.clone());
    lc.initial_order = section
        .initial_order
        .as_ref()
        .map(|o| o.iter().map(|j| j - 1).collect());
    let mut learner = Learner::new(lc)?;
    let x0 = teacher.initial_state();
    let mut solver = teacher.solver()?;
    let mut tracker = SwitchTracker::new(&x0);
    let mut rng = ChaCha8Rng::seed_from_u64(section.seed.wrapping_add(0x9E37_79B9));
    // A recorded teacher is observed frame by frame at the listener's hop instead.
    let rate = recorded.map_or(section.sample_rate_hz, |_| {
        1.0 / motifs_audio::listen::HOP_S
    });
    let thin = ((rate / cfg.run.sample_rate_hz).round() as usize).max(1);
    let samples = recorded.map_or((seconds * rate).round() as usize, |tr| {
        tr.x.len().saturating_sub(1)
    });
    let mut rec = PairRecording {
        teacher: Recording {
            first_winner: tracker.winner(),
            max_x: f64::NEG_INFINITY,
            min_x: f64::INFINITY,
            ..Default::default()
        },
        learner: Recording {
            max_x: f64::NEG_INFINITY,
            min_x: f64::INFINITY,
            ..Default::default()
        },
        gamma: Vec::new(),
        events: Vec::new(),
        gamma0: g0,
        final_learner: learner.clone(),
    };
    let y0 = learner
        .own_activity()
        .unwrap_or_else(|| vec![1.0 / n as f64; n]);
    let mut own_winner = wlc::argmax(&y0);
    rec.learner.first_winner = own_winner;
    let mut x = vec![0.0; n];
    let mut obs = vec![0.0; n];
    for k in 0..=samples {
        let t_s = k as f64 / rate;
        let t = t_s / scale;
        if let Some(tr) = recorded {
            x.copy_from_slice(&tr.x[k]);
        } else {
            while solver.t() < t {
                solver.step()?;
                tracker.scan(&solver, &mut rec.teacher.switches);
            }
            solver.dense_x(t, &mut x);
        }
        for (o, &v) in obs.iter_mut().zip(&x) {
            *o = if section.noise > 0.0 {
                v + section.noise * normal(&mut rng)
            } else {
                v
            };
        }
        if let Some(report) = learner.observe(t, &obs)? {
            rec.events.push(report);
        }
        let y = learner.own_activity().unwrap_or_else(|| vec![0.0; n]);
        on_sample(&x, &y, 1.0 / rate);
        // The learner's own switches, dated at the sample where the winner changed.
        let w = wlc::argmax(&y);
        if w != own_winner {
            rec.learner.switches.push(Switch {
                t: t_s,
                from: own_winner,
                to: w,
            });
            own_winner = w;
        }
        for (r, v) in [(&mut rec.teacher, &x), (&mut rec.learner, &y)] {
            for &e in v.iter() {
                r.max_x = r.max_x.max(e);
                r.min_x = r.min_x.min(e);
            }
        }
        if k % thin == 0 {
            rec.teacher.trace.t.push(t_s);
            rec.teacher.trace.x.push(x.clone());
            rec.learner.trace.t.push(t_s);
            rec.learner.trace.x.push(y);
            rec.gamma.push(learner.gamma().to_vec());
        }
    }
    let end = samples as f64 / rate / scale;
    rec.teacher.switches.retain(|s| s.t <= end);
    for s in &mut rec.teacher.switches {
        s.t *= scale;
    }
    rec.final_learner = learner;
    Ok(rec)
}

/// True once the learner is in S2 (its wiring is complete).
pub fn wiring_complete(phase: Phase) -> bool {
    matches!(phase, Phase::Tuning | Phase::Converged)
}
