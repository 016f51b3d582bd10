//! The audio backend in a run: both networks rendered as sound, WAV outputs, the durations
//! heard back from the learner's converged audio, and spectrograms.

use crate::config::AudioBackend;
use crate::error::{MimicError, Result};
use crate::output::OutputDir;
use crate::plot::{color, escape};
use motifs_audio::listen::{Segment, activity, rhythm, segments};
use motifs_audio::wav::{Audio, encode};
use motifs_audio::{Gating, Synth};
use serde::Serialize;
use std::fmt::Write;
use wlc::Motifs;

/// The two synthesisers of a pair.
#[derive(Debug, Clone)]
pub struct SynthPair {
    /// The teacher's.
    pub teacher: Synth,
    /// The learner's.
    pub learner: Synth,
}

impl SynthPair {
    /// Synthesisers for `cfg`.
    pub fn new(cfg: &AudioBackend) -> Self {
        let make = || Synth::new(cfg.sounds.clone(), cfg.gating, cfg.sample_rate_hz);
        Self {
            teacher: make(),
            learner: make(),
        }
    }

    /// Render one observation sample of both networks; `dt` in seconds.
    pub fn observe(&mut self, x: &[f64], y: &[f64], dt: f64) {
        self.teacher.advance(x, dt);
        self.learner.advance(y, dt);
    }
}

/// The `audio` section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct AudioSummary {
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// "argmax" or "amplitude".
    pub gating: String,
    /// Seconds of audio written per file.
    pub seconds: f64,
    /// Where `learner_converged.wav` starts (the learner's own convergence), s; `null` if it
    /// never converged (the file is then not written).
    pub converged_from_s: Option<f64>,
    /// Per-motif durations heard in `learner_converged.wav` itself (segmented from the audio).
    pub learner_converged_durations_s: Option<Vec<f64>>,
    /// Their relative errors against the teacher's durations.
    pub learner_converged_duration_errors: Option<Vec<f64>>,
    /// The order heard in `learner_converged.wav`, 1-based from the teacher's first motif.
    pub learner_converged_order: Option<Vec<usize>>,
}

/// Segment mono audio into motifs (silence below 0.1 of full scale, runs under 30 ms merged).
///
/// # Errors
/// Unrecognisable motifs (noise, clips) or too short a recording.
pub fn heard_segments(
    samples: &[f32],
    rate: f64,
    cfg_sounds: &[motifs_audio::Sound],
) -> Result<Vec<Segment>> {
    let trace = activity(samples, rate, cfg_sounds).map_err(|e| MimicError::Flag {
        flag: "recording",
        message: e.to_string(),
    })?;
    Ok(segments(&trace, 0.1, 0.03))
}

fn wav(dir: &mut OutputDir, name: &str, cfg: &AudioBackend, samples: &[f32]) -> Result<()> {
    let audio = Audio::mono(cfg.sample_rate_hz as u32, samples.to_vec());
    let bytes = encode(&audio, cfg.wav_format).map_err(|e| MimicError::Write {
        path: dir.root().join(name),
        source: std::io::Error::other(e.to_string()),
    })?;
    dir.write(name, &bytes)
}

/// Write the WAVs and the spectrogram; return the audio section.
///
/// # Errors
/// An output that cannot be written.
pub fn write_audio_outputs(
    dir: &mut OutputDir,
    cfg: &AudioBackend,
    pair: &SynthPair,
    converged_from_s: Option<f64>,
    teacher_durations: &[f64],
    first: usize,
) -> Result<AudioSummary> {
    let rate = cfg.sample_rate_hz;
    let (ts, ls) = (pair.teacher.behaviour(), pair.learner.behaviour());
    wav(dir, "teacher.wav", cfg, ts)?;
    if !ls.is_empty() {
        wav(dir, "learner.wav", cfg, ls)?;
    }
    let n = cfg.sounds.len();
    let mut heard = None;
    if let Some(t0) = converged_from_s {
        let start = ((t0 * rate) as usize).min(ls.len());
        let tail = &ls[start..];
        wav(dir, "learner_converged.wav", cfg, tail)?;
        if let Ok(segs) = heard_segments(tail, rate, &cfg.sounds) {
            heard = rhythm(&segs, n);
        }
    }
    let pitched = cfg.sounds.iter().all(|s| {
        matches!(
            s,
            motifs_audio::Sound::Tone { .. } | motifs_audio::Sound::Vowel { .. }
        )
    });
    let teacher_segs = if pitched {
        heard_segments(ts, rate, &cfg.sounds).unwrap_or_default()
    } else {
        Vec::new()
    };
    let learner_segs = if pitched {
        heard_segments(ls, rate, &cfg.sounds).unwrap_or_default()
    } else {
        Vec::new()
    };
    let svg = spectrogram_svg(
        &[
            ("A  teacher audio", ts, &teacher_segs),
            ("B  learner audio", ls, &learner_segs),
        ],
        rate,
        n,
        converged_from_s,
    );
    dir.write("spectrogram.svg", svg.as_bytes())?;
    Ok(AudioSummary {
        sample_rate_hz: rate,
        gating: match cfg.gating {
            Gating::Argmax { .. } => "argmax".into(),
            Gating::Amplitude => "amplitude".into(),
        },
        seconds: ts.len() as f64 / rate,
        converged_from_s,
        learner_converged_duration_errors: heard.as_ref().map(|(_, d)| {
            d.iter()
                .zip(teacher_durations)
                .map(|(a, b)| (a - b) / b)
                .collect()
        }),
        learner_converged_order: heard.as_ref().map(|(o, _)| {
            let k = o.iter().position(|&m| m == first).unwrap_or(0);
            let mut r: Vec<usize> = o.iter().map(|m| m + 1).collect();
            r.rotate_left(k);
            r
        }),
        learner_converged_durations_s: heard.map(|(_, d)| d),
    })
}

/// Log-frequency spectrograms (Goertzel at 48 frequencies from 80 Hz to 6 kHz) with the heard
/// motif segmentation as a stripe under each.
pub fn spectrogram_svg(
    panels: &[(&str, &[f32], &[Segment])],
    rate: f64,
    n: usize,
    mark_s: Option<f64>,
) -> String {
    let (w, ph, bins, cols) = (1100.0, 230.0, 48usize, 360usize);
    let h = ph * panels.len() as f64;
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>"#
    );
    let freqs: Vec<f64> = (0..bins)
        .map(|b| 80.0 * (6000.0f64 / 80.0).powf(b as f64 / (bins - 1) as f64))
        .collect();
    for (p, (title, samples, segs)) in panels.iter().enumerate() {
        let oy = p as f64 * ph;
        let (ox, pw, sh) = (60.0, w - 80.0, ph - 70.0);
        let dur = samples.len() as f64 / rate;
        let _ = write!(
            svg,
            r#"<text x="{ox}" y="{:.1}" font-size="14" font-weight="bold">{}</text>"#,
            oy + 18.0,
            escape(title)
        );
        let frame = ((0.03 * rate) as usize).max(16);
        let mut levels = vec![vec![0.0f64; bins]; cols];
        for (c, col) in levels.iter_mut().enumerate() {
            let start = (c as f64 / cols as f64 * samples.len() as f64) as usize;
            if start + frame > samples.len() {
                continue;
            }
            let chunk: Vec<f64> = samples[start..start + frame]
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    v as f64 * (0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / frame as f64).cos())
                })
                .collect();
            for (b, &f) in freqs.iter().enumerate() {
                let wv = std::f64::consts::TAU * f / rate;
                let cc = 2.0 * wv.cos();
                let (mut s1, mut s2) = (0.0, 0.0);
                for &x in &chunk {
                    let s0 = x + cc * s1 - s2;
                    s2 = s1;
                    s1 = s0;
                }
                col[b] = (s1 * s1 + s2 * s2 - cc * s1 * s2).max(0.0).sqrt() / (frame as f64 / 4.0);
            }
        }
        let (cw, bh) = (pw / cols as f64, sh / bins as f64);
        for (c, col) in levels.iter().enumerate() {
            for (b, &v) in col.iter().enumerate() {
                // dB over a 60 dB range, drawn dark on light.
                let db = (20.0 * v.max(1e-6).log10()).clamp(-60.0, 0.0);
                let shade = (255.0 * (-db / 60.0)).round() as u8;
                if shade < 250 {
                    let _ = write!(
                        svg,
                        r#"<rect x="{:.1}" y="{:.1}" width="{:.2}" height="{:.2}" fill="rgb({shade},{shade},{shade})"/>"#,
                        ox + c as f64 * cw,
                        oy + 28.0 + (bins - 1 - b) as f64 * bh,
                        cw + 0.3,
                        bh + 0.3
                    );
                }
            }
        }
        let _ = write!(
            svg,
            r##"<rect x="{ox}" y="{:.1}" width="{pw}" height="{sh}" fill="none" stroke="#444"/><text x="8" y="{:.1}" font-size="10">6 kHz</text><text x="8" y="{:.1}" font-size="10">80 Hz</text>"##,
            oy + 28.0,
            oy + 36.0,
            oy + 28.0 + sh
        );
        for s in segs.iter() {
            let x0 = ox + s.start_s / dur * pw;
            let _ = write!(
                svg,
                r#"<rect x="{x0:.1}" y="{:.1}" width="{:.2}" height="10" fill="{}"/>"#,
                oy + 32.0 + sh,
                ((s.end_s - s.start_s) / dur * pw).max(0.3),
                color(s.motif, n)
            );
        }
        if let Some(m) = mark_s.filter(|_| p == 1) {
            let x = ox + m / dur * pw;
            let _ = write!(
                svg,
                r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#d62728" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="11" fill="#d62728">converged</text>"##,
                oy + 28.0,
                oy + 44.0 + sh,
                x + 4.0,
                oy + 40.0
            );
        }
        let _ = write!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{dur:.1} s</text>"#,
            ox + pw,
            oy + sh + 60.0
        );
    }
    svg.push_str("</svg>\n");
    svg
}
