//! The generic sections of a config, `[network]`, `[teacher]`, `[learner]` and `[run]`: their
//! raw serde shapes and their checks.

use super::{LearnerSection, RunConfig, TeacherConfig, TeacherRhythm};
use crate::error::{MimicError, Result};
use engine::config::Source;
use serde::Deserialize;
use std::path::PathBuf;
use toml::Spanned;
use wlc::{Couplings, Pathway};

/// ε when a config does not set `network.epsilon` (see the README, "Choosing ε").
pub const DEFAULT_EPSILON: f64 = 1e-4;
/// Seconds per model time unit when neither `network.time_scale_s` nor durations fix it.
pub const DEFAULT_TIME_SCALE_S: f64 = 1.0;
/// Teacher periods simulated when `run.periods` is absent.
pub const DEFAULT_PERIODS: usize = 5;
/// Samples per second of `activity.csv` when `run.sample_rate_hz` is absent.
pub const DEFAULT_SAMPLE_RATE_HZ: f64 = 20.0;
/// Samples per second at which the learner observes the teacher when
/// `learner.sample_rate_hz` is absent.
pub const DEFAULT_LEARNER_RATE_HZ: f64 = 100.0;
/// Range of the uniform draw of γ0 from `learner.seed` (paper: "random γ0", e.g. (1.6, 0.1, 2.3)).
pub const GAMMA0_RANGE: (f64, f64) = (0.05, 2.5);

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLearner {
    seed: Option<Spanned<i64>>,
    gamma0: Option<Spanned<Vec<Spanned<f64>>>>,
    initial_order: Option<Spanned<Vec<Spanned<i64>>>>,
    observe: Option<Spanned<String>>,
    sample_rate_hz: Option<Spanned<f64>>,
    noise: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawNetwork {
    epsilon: Option<Spanned<f64>>,
    time_scale_s: Option<Spanned<f64>>,
    integration: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTeacher {
    order: Option<Spanned<Vec<Spanned<i64>>>>,
    alpha: Option<Spanned<Vec<Spanned<f64>>>>,
    durations_s: Option<Spanned<Vec<Spanned<f64>>>>,
    pub(super) recording: Option<Spanned<String>>,
    pub(super) activity: Option<Spanned<String>>,
    pub(super) path: Option<Spanned<String>>,
    pub(super) live: Option<Spanned<String>>,
    pub(super) pcm_rate_hz: Option<Spanned<f64>>,
    pub(super) motifs: Option<Spanned<i64>>,
    pub(super) gap_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRun {
    periods: Option<Spanned<i64>>,
    out: Option<Spanned<String>>,
    sample_rate_hz: Option<Spanned<f64>>,
}

/// `[network]`: ε, the time scale and how the teacher network is integrated.
pub(super) fn network(
    src: &Source<'_>,
    raw: Option<&RawNetwork>,
) -> Result<(f64, Option<f64>, wlc::Integration)> {
    let Some(net) = raw else {
        return Ok((DEFAULT_EPSILON, None, wlc::Integration::Auto));
    };
    let epsilon = src.scalar(
        "network.epsilon",
        &net.epsilon,
        DEFAULT_EPSILON,
        wlc::network::epsilon_ok,
        "1e-12 ≤ epsilon < 0.5 (the paper's 0 < ε ≪ 1; 1e-6 to 1e-2 in practice; below 1e-12 a switch takes longer than ln(1/ε) ≈ 28 time units each)",
    )?;
    let scale = match &net.time_scale_s {
        None => None,
        Some(_) => Some(src.scalar(
            "network.time_scale_s",
            &net.time_scale_s,
            DEFAULT_TIME_SCALE_S,
            |v| v > 0.0 && v.is_finite(),
            "a finite number of seconds per model time unit > 0",
        )?),
    };
    // "auto" first: the default (full below n = 16, where the two agree to 1e-9 anyway).
    let integration = src.choice(
        "network.integration",
        &net.integration,
        &["auto", "full", "active-set"],
        "way to integrate the teacher network",
        0..0,
    )?;
    let integration = wlc::Integration::parse(integration).unwrap_or_default();
    Ok((epsilon, scale, integration))
}

/// A motif order: a permutation of 1..=n that is one cycle.
pub(super) fn order(
    src: &Source<'_>,
    key: &str,
    order: &Spanned<Vec<Spanned<i64>>>,
) -> Result<(Vec<usize>, Pathway)> {
    let values: Vec<i64> = order.get_ref().iter().map(|v| *v.get_ref()).collect();
    if values.len() > super::MAX_MOTIFS {
        return Ok(src.error(
            order.span(),
            key,
            format!(
                "{} motifs is past the limit of {}: a network's work grows as n² per period (n = 2000 takes about a minute to plan with the full integrator)",
                values.len(),
                super::MAX_MOTIFS
            ),
        )?);
    }
    match Pathway::from_order(&values) {
        Ok(p) => Ok((
            values.iter().map(|&v| v as usize).collect(),
            p.require_hamiltonian().map_err(MimicError::from)?,
        )),
        Err(e) => {
            // Point at the offending entry when there is one.
            let span = match &e {
                wlc::WlcError::NeuronOutOfRange { neuron, .. } => order
                    .get_ref()
                    .iter()
                    .find(|v| v.get_ref() == neuron)
                    .map(|v| v.span()),
                wlc::WlcError::RepeatedNeuron { neuron, .. } => order
                    .get_ref()
                    .iter()
                    .filter(|v| *v.get_ref() == *neuron as i64)
                    .nth(1)
                    .map(|v| v.span()),
                _ => None,
            }
            .unwrap_or_else(|| order.span());
            Ok(src.error(
                span,
                key,
                format!("{e}; the order lists every motif 1..=n exactly once"),
            )?)
        }
    }
}

/// `[teacher]` with an order and a rhythm.
pub(super) fn teacher(src: &Source<'_>, raw: &Spanned<RawTeacher>) -> Result<TeacherConfig> {
    let t = raw.get_ref();
    let Some(order_raw) = &t.order else {
        return Ok(src.error(raw.span(), "teacher.order", "missing: the motif cycle, e.g. order = [1, 3, 2] (or give recording = \"file.wav\" instead)")?);
    };
    let (order, pathway) = order(src, "teacher.order", order_raw)?;
    let n = order.len();
    let rhythm = match (&t.alpha, &t.durations_s) {
        (Some(_), Some(d)) => {
            return Ok(src.error(
                d.span(),
                "teacher.durations_s",
                "give exactly one of teacher.alpha and teacher.durations_s, not both",
            )?);
        }
        (None, None) => {
            return Ok(src.error(raw.span(), "teacher", "missing the rhythm: give exactly one of alpha = [...] (each in (0, 1)) or durations_s = [...] (seconds)")?);
        }
        (Some(alpha), None) => {
            let values = src.list(
                "teacher.alpha",
                alpha,
                n,
                |v| v > 0.0 && v < 1.0,
                "the open interval (0, 1)",
            )?;
            TeacherRhythm::Alpha(Couplings::teacher(values)?)
        }
        (None, Some(d)) => TeacherRhythm::Durations(src.list(
            "teacher.durations_s",
            d,
            n,
            |v| v > 0.0 && v.is_finite(),
            "a finite duration > 0 seconds",
        )?),
    };
    Ok(TeacherConfig {
        order,
        pathway,
        rhythm,
    })
}

/// A recorded teacher's order and durations are read from the recording, not given; and a
/// teacher is one recording, of one kind (`key`: `teacher.recording` or `teacher.activity`).
pub(super) fn no_rhythm_with_recording(
    src: &Source<'_>,
    raw: &Spanned<RawTeacher>,
    rec: &Spanned<String>,
    key_of_rec: &str,
) -> Result<()> {
    let t = raw.get_ref();
    for (key, set) in [
        ("teacher.order", t.order.is_some()),
        ("teacher.alpha", t.alpha.is_some()),
        ("teacher.durations_s", t.durations_s.is_some()),
    ] {
        if set {
            return Ok(src.error(rec.span(), key, format!("not allowed with {key_of_rec}: the order and durations are read from the recording"))?);
        }
    }
    let given = [
        ("teacher.recording", t.recording.is_some()),
        ("teacher.activity", t.activity.is_some()),
        ("teacher.path", t.path.is_some()),
        ("teacher.live", t.live.is_some()),
    ];
    if given.iter().filter(|g| g.1).count() > 1 {
        let keys: Vec<&str> = given.iter().filter(|g| g.1).map(|g| g.0).collect();
        return Ok(src.error(
            rec.span(),
            keys[1],
            format!(
                "not allowed with {}: a teacher is one recording: a sound (recording), an activity x(t) (activity), a robot's path (path) or a live stream (live)",
                keys[0]
            ),
        )?);
    }
    Ok(())
}

/// `[learner]`.
pub(super) fn learner(
    src: &Source<'_>,
    raw: &Spanned<RawLearner>,
    n: usize,
    from_recording: bool,
    can_watch_behaviour: bool,
) -> Result<LearnerSection> {
    let l = raw.get_ref();
    let seed = match &l.seed {
        None => 0,
        Some(s) => {
            let v = *s.get_ref();
            if v < 0 {
                return Ok(src.error(
                    s.span(),
                    "learner.seed",
                    format!("{v} is out of range: allowed an integer ≥ 0"),
                )?);
            }
            v as u64
        }
    };
    let gamma0 = match &l.gamma0 {
        None => None,
        Some(g) => Some(src.list(
            "learner.gamma0",
            g,
            n,
            |v| v > 0.0 && v.is_finite(),
            "a finite value > 0 (≥ 1 is allowed)",
        )?),
    };
    let initial_order = match &l.initial_order {
        None => None,
        Some(o) => {
            let (written, _) = order(src, "learner.initial_order", o)?;
            if written.len() != n {
                return Ok(src.error(
                    o.span(),
                    "learner.initial_order",
                    format!("has {} motifs but teacher.order has {n}", written.len()),
                )?);
            }
            Some(written)
        }
    };
    let observe = l.observe.as_ref().map(|o| o.get_ref().as_str());
    let span = l.observe.as_ref().map_or(raw.span(), |o| o.span());
    let behaviour = observe == Some("behaviour");
    match (observe, from_recording) {
        (None | Some("state"), false) | (None | Some("recording"), true) => {}
        (Some("behaviour"), false) if can_watch_behaviour => {}
        (Some("behaviour"), false) => {
            return Ok(src.error(
                span,
                "learner.observe",
                "\"behaviour\" needs a [backend] whose behaviour can be seen back (robot: the camera's view of the path; audio: the sound)",
            )?);
        }
        (Some("behaviour"), true) => {
            return Ok(src.error(
                span,
                "learner.observe",
                "a recorded teacher is its behaviour already: the learner watches the recording (allowed \"recording\", or leave observe out)",
            )?);
        }
        (Some("recording"), false) => {
            return Ok(src.error(
                span,
                "learner.observe",
                "\"recording\" needs a recorded teacher: teacher.recording = \"file.wav\", teacher.activity = \"x.csv\" or teacher.path = \"poses.csv\"",
            )?);
        }
        (Some("state"), true) => {
            return Ok(src.error(
                span,
                "learner.observe",
                "a recorded teacher has no state to observe: allowed \"recording\"",
            )?);
        }
        (Some(other), _) => {
            return Ok(src.error(span, "learner.observe", format!("{other:?} is not available: allowed \"state\" (the teacher's activity x(t)), \"behaviour\" (what the backend shows of it) or \"recording\""))?);
        }
    }
    let sample_rate_hz = src.scalar(
        "learner.sample_rate_hz",
        &l.sample_rate_hz,
        DEFAULT_LEARNER_RATE_HZ,
        |v| v > 0.0 && v <= 1e6,
        "0 < rate ≤ 1e6 Hz",
    )?;
    let noise = src.scalar(
        "learner.noise",
        &l.noise,
        0.0,
        |v| (0.0..1.0).contains(&v),
        "0 ≤ noise < 1 (standard deviation of x)",
    )?;
    Ok(LearnerSection {
        seed,
        gamma0,
        initial_order,
        sample_rate_hz,
        noise,
        behaviour,
    })
}

/// `[run]`.
pub(super) fn run(src: &Source<'_>, raw: Option<&RawRun>) -> Result<RunConfig> {
    let Some(raw) = raw else {
        return Ok(RunConfig {
            periods: DEFAULT_PERIODS,
            out: None,
            sample_rate_hz: DEFAULT_SAMPLE_RATE_HZ,
        });
    };
    let periods = match &raw.periods {
        None => DEFAULT_PERIODS,
        Some(p) => {
            let v = *p.get_ref();
            if !(1..=100_000).contains(&v) {
                return Ok(src.error(
                    p.span(),
                    "run.periods",
                    format!("{v} is out of range: allowed an integer 1..=100000"),
                )?);
            }
            v as usize
        }
    };
    let sample_rate_hz = src.scalar(
        "run.sample_rate_hz",
        &raw.sample_rate_hz,
        DEFAULT_SAMPLE_RATE_HZ,
        |v| v > 0.0 && v <= 1e6,
        "0 < rate ≤ 1e6 Hz",
    )?;
    if let Some(o) = raw.out.as_ref()
        && o.get_ref().trim().is_empty()
    {
        return Ok(src.error(
            o.span(),
            "run.out",
            "empty: give a folder name, or leave run.out out (then out/<config name>/)",
        )?);
    }
    Ok(RunConfig {
        periods,
        out: raw.out.as_ref().map(|o| PathBuf::from(o.get_ref())),
        sample_rate_hz,
    })
}

/// `[teacher] live = "poses" | "pcm" | "activity"` with its `pcm_rate_hz`, `motifs` and
/// `gap_s`: what `mimic live` reads on standard input.
pub(super) fn live(
    src: &Source<'_>,
    raw: &Spanned<RawTeacher>,
    live: &Spanned<String>,
) -> Result<super::LiveInput> {
    no_rhythm_with_recording(src, raw, live, "teacher.live")?;
    let t = raw.get_ref();
    let kind = live.get_ref().as_str();
    if !["poses", "pcm", "activity"].contains(&kind) {
        return Ok(src.error(
            live.span(),
            "teacher.live",
            format!("{kind:?} is not a live input: allowed \"poses\", \"pcm\", \"activity\""),
        )?);
    }
    let pcm_rate_hz = match (&t.pcm_rate_hz, kind) {
        (Some(r), "pcm") => {
            let v = *r.get_ref();
            if !(1000.0..=192_000.0).contains(&v) {
                return Ok(src.error(
                    r.span(),
                    "teacher.pcm_rate_hz",
                    format!("{v} is out of range: allowed 1000 ≤ rate ≤ 192000 Hz"),
                )?);
            }
            Some(v)
        }
        (Some(r), _) => {
            return Ok(src.error(r.span(), "teacher.pcm_rate_hz", "only with live = \"pcm\"")?);
        }
        (None, "pcm") => Some(16000.0),
        (None, _) => None,
    };
    let motifs = match &t.motifs {
        Some(m) if kind == "activity" => {
            let v = *m.get_ref();
            if !(3..=100_000).contains(&v) {
                return Ok(src.error(
                    m.span(),
                    "teacher.motifs",
                    format!("{v} is out of range: allowed 3..=100000"),
                )?);
            }
            Some(v as usize)
        }
        Some(m) => {
            return Ok(src.error(
                m.span(),
                "teacher.motifs",
                "only with live = \"activity\" (a backend's motif table gives the count)",
            )?);
        }
        None => None,
    };
    let gap_s = match &t.gap_s {
        Some(g) => {
            let v = *g.get_ref();
            if !(v > 0.0 && v <= 3600.0) {
                return Ok(src.error(
                    g.span(),
                    "teacher.gap_s",
                    format!("{v} is out of range: allowed 0 < gap ≤ 3600 s"),
                )?);
            }
            v
        }
        None => 1.0,
    };
    Ok(super::LiveInput {
        kind: kind.to_string(),
        pcm_rate_hz,
        motifs,
        gap_s,
        location: src.locate(live.span().start),
    })
}
