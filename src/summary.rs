//! `summary.json`: its sections (their keys are public surface: keep them) and how the
//! learner's sections are computed from a run.

use crate::config::LearnerSection;
use crate::metrics;
use crate::recorder::Recorder;
use crate::teacher::Teacher;
use engine::Outcome;
use engine::plugin::{Listening, Recognised};
use learning::{Learner, Phase};
use serde::Serialize;
use wlc::{Couplings, Network, Pathway, measure_durations};

/// An order as people write it: "1 → 3 → 2".
///
/// ```
/// assert_eq!(mimic::summary::order_text(&[1, 3, 2]), "1 → 3 → 2");
/// ```
pub fn order_text(order: &[usize]) -> String {
    order
        .iter()
        .map(|m| m.to_string())
        .collect::<Vec<_>>()
        .join(" → ")
}

/// The teacher section of `summary.json` (keys are public surface: keep them).
#[derive(Debug, Clone, Serialize)]
pub struct TeacherSummary {
    /// Motif order as configured, 1-based.
    pub order: Vec<usize>,
    /// The order observed on the limit cycle, 1-based, starting at motif 1.
    pub observed_order: Vec<usize>,
    /// α per motif (given or calibrated).
    pub alpha: Vec<f64>,
    /// On-time per motif in seconds, measured from the simulation.
    pub durations_s: Vec<f64>,
    /// Period in seconds, measured.
    pub period_s: f64,
    /// Target durations when the config gave `durations_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_durations_s: Option<Vec<f64>>,
    /// Simulations the calibration needed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibration_simulations: Option<usize>,
}

/// The network section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct NetworkSummary {
    /// Number of neurons (motifs).
    pub n: usize,
    /// ε.
    pub epsilon: f64,
    /// Seconds per model time unit.
    pub time_scale_s: f64,
    /// What the pictures' time axes count: "s", or "model units" when the config fixes no
    /// time in seconds (no `time_scale_s`, durations, backend or recording).
    pub time_unit: String,
    /// Integrator and tolerances used.
    pub integrator: String,
    /// How the teacher network was integrated: "full" or "active-set" (`[network]
    /// integration`, with "auto" resolved).
    pub integration: String,
    /// Smallest and largest activity recorded: 0 < x ≤ 1 + ε.
    pub x_range: [f64; 2],
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// mimic version that wrote it.
    pub mimic_version: String,
    /// The config file and its text.
    pub config: ConfigEcho,
    /// Network settings.
    pub network: NetworkSummary,
    /// The teacher.
    pub teacher: TeacherSummary,
    /// The learner, when the config has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub learner: Option<LearnerSummary>,
    /// How the wiring was found.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rewiring: Option<RewiringSummary>,
    /// How the durations were learned.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing: Option<TimingSummary>,
    /// The backend's own sections (`metric` for the robot, `audio` for sound, …).
    #[serde(flatten)]
    pub backend: serde_json::Map<String, serde_json::Value>,
    /// The backend's rows for the table of `report.html`.
    #[serde(skip)]
    pub backend_report: Vec<(String, String)>,
    /// What was heard in `teacher.recording`, and which way the learner learned from it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recording: Option<RecordingSummary>,
    /// With a learner: `learned.toml`, the learned pattern as a config to render, or why there
    /// is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub learned_config: Option<LearnedConfig>,
    /// Why the run stopped: `periods_done`, `end_of_recording`, `interrupted`.
    pub stopped: String,
    /// The time of behaviour the run reached, s.
    pub stopped_at_s: f64,
    /// Periods simulated.
    pub periods: usize,
    /// Files written beside the summary.
    pub files: Vec<String>,
}

/// The learner section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct LearnerSummary {
    /// The learner's final wiring as an order, 1-based, starting at the teacher's first motif.
    pub order: Vec<usize>,
    /// Final couplings γ per motif (the timing rule's, paper eq. 10).
    pub gamma: Vec<f64>,
    /// The couplings learned, which `durations_s` and `learned.toml` use: γ, or — from a
    /// noisy sensor, once the wiring is found — α calibrated to the observed on-times.
    pub alpha: Vec<f64>,
    /// Where `alpha` comes from: "timing rule" or "observed rhythm".
    pub alpha_from: String,
    /// γ0 per motif.
    pub gamma0: Vec<f64>,
    /// On-times of the learner's final network, seconds per motif (`null` when it does not
    /// cycle, e.g. wiring incomplete or some γ_j outside (0, 1)).
    pub durations_s: Option<Vec<f64>>,
    /// Relative error of each learned duration against the teacher's.
    pub duration_errors: Option<Vec<f64>>,
    /// The learner's own estimate of α: the intercepts δ1* of its last period's regressions
    /// (paper App. B); averages out observation noise that the instantaneous γ carries.
    pub alpha_estimate: Option<Vec<f64>>,
    /// Restarts of the learner's own network when extreme γ made it too stiff to follow.
    pub own_network_restarts: usize,
    /// The teacher's period as the learner estimated it from the observations, seconds.
    pub period_estimate_s: Option<f64>,
    /// Final phase: warmup, rewiring, tuning or converged.
    pub phase: String,
    /// Observation rate, Hz.
    pub sample_rate_hz: f64,
    /// The sensor's noise as the learner estimated it from what it observed.
    pub noise: NoiseSummary,
    /// Observation noise added by the run (`[learner] noise`, standard deviation of x); until
    /// this release `learner.noise` held this number.
    pub noise_added: f64,
    /// Noise standard deviation the learner estimated from its observations.
    pub noise_estimate: f64,
    /// Edge threshold in force at the end.
    pub edge_threshold: f64,
    /// Seed.
    pub seed: u64,
}

/// `learner.noise` in `summary.json`: the sensor's noise σ²(x) = a² + b²x² as the learner
/// estimated it ([`learning::NoiseModel`]).
///
/// ```
/// let m = learning::NoiseModel { additive: 0.03, clipped: true, ..Default::default() };
/// let s = mimic::summary::NoiseSummary::from(m);
/// assert!(s.clipped_at_zero && s.additive == 0.03);
/// ```
#[derive(Debug, Clone, Serialize)]
pub struct NoiseSummary {
    /// a: the standard deviation at x = 0 (quantisation included).
    pub additive: f64,
    /// b: the standard deviation per unit of x.
    pub proportional: f64,
    /// True when the readings are clipped at zero.
    pub clipped_at_zero: bool,
    /// Share of the quiet neurons' readings that are exactly zero.
    pub zero_share: f64,
    /// The quiet neurons' level from the censored fit (0 unless clipped).
    pub quiet_level: f64,
    /// The quantisation step, when the readings are on one grid.
    pub quantum: Option<f64>,
    /// Readings the estimate rests on: quiet neurons, the winner's plateau.
    pub readings: [usize; 2],
}

impl From<learning::NoiseModel> for NoiseSummary {
    fn from(m: learning::NoiseModel) -> Self {
        Self {
            additive: m.additive,
            proportional: m.proportional,
            clipped_at_zero: m.clipped,
            zero_share: m.zero_share,
            quiet_level: m.quiet_level,
            quantum: m.quantum,
            readings: [m.readings.0, m.readings.1],
        }
    }
}

/// The rewiring section of `summary.json` (paper Theorems 2–3).
#[derive(Debug, Clone, Serialize)]
pub struct RewiringSummary {
    /// S1 iterations until the wiring was complete (`null` if it never was).
    pub iterations: Option<usize>,
    /// Theorem 3's bound, n − 1.
    pub bound: usize,
    /// Per S1 iteration, the newly confirmed edges as 1-based `[from, to]`.
    pub edges_found: Vec<Vec<[usize; 2]>>,
    /// Per S1 iteration, the largest residual e_j among accepted edges and the smallest among
    /// rejected ones (`null` when there were none): the margin of the decision.
    pub residual_margin: Vec<[Option<f64>; 2]>,
    /// True when the learner's final wiring is the teacher's (W_y = W_x).
    pub converged: bool,
}

/// The timing section of `summary.json` (paper Theorem 1).
#[derive(Debug, Clone, Serialize)]
pub struct TimingSummary {
    /// κ = min_j ⟨p_j⟩ (paper eq. 13) estimated by the learner over its last full period,
    /// per model time unit.
    pub kappa: Option<f64>,
    /// The decay rate of max_j |γ_j − α_j| measured over the tuning phase, per model time unit.
    pub measured_decay_rate: Option<f64>,
    /// max_j |γ_j − α_j| at the end.
    pub max_gamma_error: f64,
    /// Teacher periods until max_j |γ_j − α_j| < 1e-3 for good.
    #[serde(rename = "periods_to_1e-3")]
    pub periods_to_1e_3: Option<f64>,
    /// Teacher periods until every γ_j is in (0, 1) for good.
    pub periods_to_gamma_in_unit_interval: Option<f64>,
    /// Teacher periods until the learner's own network follows the teacher's switches with a
    /// constant phase lag (paper eq. 7).
    pub periods_to_lock: Option<f64>,
    /// That phase lag, seconds.
    pub phase_lag_s: Option<f64>,
}

/// The config echo of a summary.
#[derive(Debug, Clone, Serialize)]
pub struct ConfigEcho {
    /// Path as given.
    pub path: String,
    /// Its text.
    pub text: String,
}

/// One segment in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentSummary {
    /// Motif, 1-based.
    pub motif: usize,
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// The `learned_config` section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct LearnedConfig {
    /// `"learned.toml"`, or `null` when the learner had nothing to render yet.
    pub file: Option<String>,
    /// Why there is no file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why: Option<String>,
}

/// The `recording` section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingSummary {
    /// The file.
    pub file: String,
    /// The rate of what it holds (audio samples, a path's rows), per second, rounded;
    /// `null` for a file of events (MIDI).
    pub sample_rate_hz: Option<u32>,
    /// "activity" (case a) or "segmentation" (case b).
    pub listening: Listening,
    /// Why that case.
    pub why: String,
    /// Median glide between motifs, s.
    pub glide_s: f64,
    /// The order heard, 1-based.
    pub heard_order: Vec<usize>,
    /// Duration per motif heard, s: `rhythm.estimate` says how (the median over the cycles
    /// kept where the take is segmented by [`engine::rhythm`], else the mean).
    pub heard_durations_s: Vec<f64>,
    /// The take's rhythm: `estimate`, `cycles`, `cycles_kept`, `set_aside` (cycle, start_s,
    /// what happened), `out_of_cycle` hand-overs, per-motif `spread_s`, `tempo_drift`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rhythm: Option<engine::rhythm::Rhythm>,
    /// The segmentation.
    pub segments: Vec<SegmentSummary>,
    /// The order seen, 1-based (the same as `heard_order`, by the name a path's reader expects).
    pub seen_order: Vec<usize>,
    /// Mean duration per motif seen, s (the same as `heard_durations_s`).
    pub seen_durations_s: Vec<f64>,
    /// Motifs (1-based) that look or sound alike and cannot be told apart: each segment of
    /// such a group in the cycle was assigned the group's next motif in table order.
    pub look_alike: Vec<Vec<usize>>,
}

impl RecordingSummary {
    /// The summary of what was heard.
    pub fn of(h: &Recognised) -> Self {
        Self {
            file: h.file.display().to_string(),
            sample_rate_hz: h.source_rate_hz.map(|r| r.round() as u32),
            listening: h.listening,
            why: h.why.clone(),
            glide_s: h.glide_s,
            heard_order: h.order.clone(),
            heard_durations_s: h.durations_s.clone(),
            rhythm: h.rhythm.clone(),
            seen_order: h.order.clone(),
            seen_durations_s: h.durations_s.clone(),
            look_alike: h
                .look_alike
                .iter()
                .map(|g| g.iter().map(|m| m + 1).collect())
                .collect(),
            segments: h
                .segments
                .iter()
                .map(|s| SegmentSummary {
                    motif: s.motif + 1,
                    start_s: s.start_s,
                    end_s: s.end_s,
                })
                .collect(),
        }
    }
}

/// The phase as `summary.json` writes it.
pub fn phase_name(p: Phase) -> String {
    match p {
        Phase::Warmup => "warmup".into(),
        Phase::Rewiring { iteration } => format!("rewiring (iteration {iteration})"),
        Phase::Tuning => "tuning".into(),
        Phase::Converged => "converged".into(),
    }
}

/// The learner, rewiring and timing sections of a run with a learner (`first`: the teacher's
/// first motif, 0-based, where the learned order is written from).
pub fn learned_sections(
    epsilon: f64,
    teacher: &Teacher,
    section: &LearnerSection,
    rec: &Recorder,
    outcome: &Outcome,
    l: &Learner,
    first: usize,
) -> (LearnerSummary, RewiringSummary, TimingSummary) {
    let n = teacher.network.len();
    let scale = teacher.time_scale_s;
    let period_s = teacher.period_s();
    let alpha = teacher.network.couplings();
    let sigma = l.sigma().to_vec();
    let wiring_right = sigma.as_slice() == teacher.network.pathway().successors();
    let complete = Pathway::from_successors(sigma.clone())
        .ok()
        .filter(|p| p.is_hamiltonian() && matches!(l.phase(), Phase::Tuning | Phase::Converged));
    // From a noisy sensor the timing rule's γ carries the noise it integrates (Theorem 1's
    // rate bounds how much it forgets); the observed on-times carry little of it. Once the
    // wiring is found, α is calibrated to them instead (DESIGN.md, "Learning from a sensor").
    let rhythm_alpha = complete
        .as_ref()
        .filter(|_| l.noise().is_noisy())
        .and_then(|p| {
            let d = l.observed_durations()?;
            let c = wlc::calibrate(p, &d, epsilon, Some(1.0), &wlc::CalibrateOptions::default());
            c.ok().map(|c| c.alpha)
        });
    let alpha_learned = rhythm_alpha.clone().unwrap_or_else(|| l.gamma().to_vec());
    // The learner's own rhythm, measured afresh from its final network when it can cycle.
    let durations_s = Pathway::from_successors(sigma.clone())
        .ok()
        .filter(|p| p.is_hamiltonian())
        .and_then(|p| {
            Network::new(
                p,
                Couplings::any_finite(alpha_learned.clone()).ok()?,
                epsilon,
            )
            .ok()
        })
        .filter(|_| alpha_learned.iter().all(|g| *g > 0.0 && *g < 1.0))
        .and_then(|net| measure_durations(&net, &wlc::MeasureOptions::default()).ok())
        .map(|d| d.seconds(scale));
    let teacher_d = teacher.durations.seconds(scale);
    let duration_errors = durations_s
        .as_ref()
        .map(|d| d.iter().zip(&teacher_d).map(|(a, b)| (a - b) / b).collect());
    let rewiring_reports: Vec<&learning::IterationReport> = l
        .events()
        .iter()
        .filter(|r| matches!(r.phase, Phase::Rewiring { .. }))
        .collect();
    let edges_found = rewiring_reports
        .iter()
        .map(|r| r.newly_found.iter().map(|&(a, b)| [a + 1, b + 1]).collect())
        .collect();
    let residual_margin = rewiring_reports
        .iter()
        .map(|r| {
            let accepted = |j: usize| !r.wrong.iter().any(|e| e.0 == j);
            let max_true = (0..n)
                .filter(|&j| accepted(j))
                .map(|j| r.fits[j].residual)
                .reduce(f64::max);
            let min_false = (0..n)
                .filter(|&j| !accepted(j))
                .map(|j| r.fits[j].residual)
                .reduce(f64::min);
            [max_true, min_false]
        })
        .collect();
    let max_gamma_error = metrics::max_abs_error(l.gamma(), alpha);
    // Decay rate from the error at the ends of the tuning periods (model units).
    let tuning_points = &rec.tuning_points;
    let measured_decay_rate = metrics::log_slope(tuning_points, 1e-11).map(|s| -s);
    let lock = metrics::lock_time(
        &outcome.teacher_switches,
        &outcome.learner_switches,
        0.02 * period_s,
    );
    let phase_lag_s = lock.and_then(|_| {
        let last = outcome.learner_switches.last()?;
        let t =
            outcome.teacher_switches.iter().rev().find(|t| {
                t.from == last.from && t.to == last.to && t.t <= last.t + 0.02 * period_s
            })?;
        Some(last.t - t.t)
    });
    (
        LearnerSummary {
            order: metrics::order_from(&sigma, first),
            gamma: l.gamma().to_vec(),
            alpha: alpha_learned,
            alpha_from: if rhythm_alpha.is_some() {
                "observed rhythm".into()
            } else {
                "timing rule".into()
            },
            gamma0: rec.gamma0.clone(),
            durations_s,
            duration_errors,
            alpha_estimate: l
                .last_fits()
                .map(|f| f.iter().map(|f| f.intercept).collect()),
            own_network_restarts: outcome.own_network_restarts,
            period_estimate_s: l.period().map(|p| p * scale),
            phase: phase_name(l.phase()),
            sample_rate_hz: section.sample_rate_hz,
            noise: l.noise().into(),
            noise_added: section.noise,
            noise_estimate: l.noise_sd(),
            edge_threshold: l.threshold(),
            seed: section.seed,
        },
        RewiringSummary {
            iterations: l.iterations(),
            bound: n - 1,
            edges_found,
            residual_margin,
            converged: wiring_right && matches!(l.phase(), Phase::Tuning | Phase::Converged),
        },
        TimingSummary {
            kappa: l.kappa(),
            measured_decay_rate,
            max_gamma_error,
            periods_to_1e_3: rec.settled_1e3.since().map(|t| t / period_s),
            periods_to_gamma_in_unit_interval: rec.settled_unit.since().map(|t| t / period_s),
            periods_to_lock: lock.map(|t| t / period_s),
            phase_lag_s,
        },
    )
}
