//! A teacher that is a recording: what the learner hears in it, and which way it learns.
//!
//! Two cases. (a) A recording of a WLC network rendered with amplitude ∝ x_j(t) (mimic's
//! `gating = "amplitude"`): the activity estimate x̂(t) glides between motifs like a WLC
//! trajectory, and the learner watches x̂ directly. (b) Anything else (abrupt switches, other
//! levels, noise, another program's tones): x̂ is not a WLC trajectory and the paper's rule would
//! learn wrong durations from it, so the recording is segmented into motifs and durations, a
//! WLC teacher that reproduces them is calibrated, and the learner watches that teacher.
//! The choice is made from how long the recording glides between motifs (the median run of
//! frames whose loudest motif is between 15 % and 85 % of its on-level): an abrupt switch glides
//! for about one 100 ms analysis frame, so a median glide of 0.2 s or more is case (a).
//! Measured: a WLC render with amplitude gating and durations of 2–6 s glides for 0.90 s; the
//! sox-made recording and an argmax render of the melody for 0.03 s.

use crate::config::{AudioBackend, TeacherConfig, TeacherRhythm};
use motifs_audio::listen::{FRAME_S, Segment, activity, median_glide_s, rhythm, segments};
use serde::Serialize;
use std::path::{Path, PathBuf};
use wlc::{ActivityTrace, Pathway};

/// Median glide between motifs (s) from which a recording counts as WLC activity: twice the
/// analysis frame, the glide of an abrupt switch.
pub const WLC_GLIDE_S: f64 = 2.0 * FRAME_S;

/// How the learner learns from a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Listening {
    /// Case (a): the learner observes x̂(t) itself.
    Activity,
    /// Case (b): segmentation → calibrated WLC teacher → the learner observes it.
    Segmentation,
}

/// What was heard in a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Heard {
    /// The file.
    pub file: PathBuf,
    /// The teacher recovered: order and per-motif durations (seconds).
    pub teacher: TeacherConfig,
    /// x̂(t), one frame per 10 ms.
    pub trace: ActivityTrace,
    /// The motif segmentation.
    pub segments: Vec<Segment>,
    /// Median glide between motifs, s.
    pub glide_s: f64,
    /// Which case.
    pub listening: Listening,
    /// The recording's sample rate, Hz.
    pub sample_rate: u32,
}

/// Read and listen to `file` with the motif sounds of `audio`.
///
/// # Errors
/// A message for the config error: unreadable file, unrecognisable motifs, no complete cycle.
pub fn listen(file: &Path, audio: &AudioBackend) -> Result<Heard, String> {
    let wav = motifs_audio::wav::read(file).map_err(|e| e.to_string())?;
    let mono = wav.to_mono();
    let rate = wav.sample_rate as f64;
    let trace = activity(&mono, rate, &audio.sounds).map_err(|e| e.to_string())?;
    let n = audio.sounds.len();
    let segs = segments(&trace, 0.1, 0.03);
    let Some((order0, durations)) = rhythm(&segs, n) else {
        let heard: Vec<String> = segs
            .iter()
            .take(24)
            .map(|s| (s.motif + 1).to_string())
            .collect();
        return Err(format!(
            "no complete cycle through all {n} motifs heard in {} (heard {} segments: {} …); the recording must hold at least one full cycle between a first and a last partial one",
            file.display(),
            segs.len(),
            heard.join(" ")
        ));
    };
    // Written from the lowest motif, as orders are everywhere else.
    let mut order: Vec<i64> = order0.iter().map(|&j| j as i64 + 1).collect();
    let lowest = (0..order.len()).min_by_key(|&k| order[k]).unwrap_or(0);
    order.rotate_left(lowest);
    let pathway = Pathway::from_order(&order).map_err(|e| e.to_string())?;
    let glide = median_glide_s(&trace);
    Ok(Heard {
        file: file.to_path_buf(),
        teacher: TeacherConfig {
            order: order.iter().map(|&j| j as usize).collect(),
            pathway,
            rhythm: TeacherRhythm::Durations(durations),
        },
        trace,
        segments: segs,
        glide_s: glide,
        listening: if glide >= WLC_GLIDE_S {
            Listening::Activity
        } else {
            Listening::Segmentation
        },
        sample_rate: wav.sample_rate,
    })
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

/// The `recording` section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingSummary {
    /// The file.
    pub file: String,
    /// Its sample rate, Hz.
    pub sample_rate_hz: u32,
    /// "activity" (case a) or "segmentation" (case b).
    pub listening: Listening,
    /// Why that case.
    pub why: String,
    /// Median glide between motifs, s.
    pub glide_s: f64,
    /// The order heard, 1-based.
    pub heard_order: Vec<usize>,
    /// Mean duration per motif heard, s.
    pub heard_durations_s: Vec<f64>,
    /// The segmentation.
    pub segments: Vec<SegmentSummary>,
}

impl RecordingSummary {
    /// The summary of what was heard.
    pub fn of(h: &Heard) -> Self {
        let why = match h.listening {
            Listening::Activity => format!(
                "motifs glide into each other over {:.2} s (≥ {WLC_GLIDE_S:.2} s): a WLC activity, observed directly",
                h.glide_s
            ),
            Listening::Segmentation => format!(
                "motifs switch within {:.2} s (< {WLC_GLIDE_S:.2} s): abrupt switches, not a WLC trajectory the learner could follow; segmented, and a WLC teacher calibrated to the durations",
                h.glide_s
            ),
        };
        Self {
            file: h.file.display().to_string(),
            sample_rate_hz: h.sample_rate,
            listening: h.listening,
            why,
            glide_s: h.glide_s,
            heard_order: h.teacher.order.clone(),
            heard_durations_s: match &h.teacher.rhythm {
                TeacherRhythm::Durations(d) => d.clone(),
                TeacherRhythm::Alpha(_) => Vec::new(),
            },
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
