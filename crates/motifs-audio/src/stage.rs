//! Sound on stage: the teacher's and the learner's synthesisers for one run, the WAV files
//! and spectrograms of an audio run, the durations heard back from the learner's converged
//! audio, and recordings read back into what was played.

use crate::config::AudioConfig;
use crate::listen::{Listener, median_glide_s, segments};
use crate::wav::{Audio, encode};
use crate::{Gating, Synth};
use engine::plot::{color, escape};
use engine::plugin::{Backend, Plugin, Recognised, RunFacts, Section, Segment, Stage, StageSetup};
use engine::{OutputDir, WriteError};
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;
use wlc::{DynMotifs, Motifs, ReadActivity};

/// The sound plug-in: `[backend] kind = "audio"`.
#[derive(Debug, Clone, Copy, Default)]
pub struct AudioPlugin;

impl Plugin for AudioPlugin {
    fn kind(&self) -> &'static str {
        "audio"
    }

    fn configure(
        &self,
        table: &engine::config::BackendTable<'_>,
    ) -> Result<Box<dyn Backend>, engine::config::ConfigError> {
        Ok(Box::new(AudioConfig::parse(table)?))
    }

    fn reads_recordings(&self) -> bool {
        true
    }
}

/// Median glide between motifs (s) from which a recording counts as WLC activity: twice the
/// analysis frame, the glide of an abrupt switch.
///
/// Two cases. (a) A recording of a WLC network rendered with amplitude ∝ x_j(t) (`gating =
/// "amplitude"`): x̂(t) glides between motifs like a WLC trajectory, and the learner watches x̂
/// directly. (b) Anything else (abrupt switches, other levels, noise, another program's tones):
/// x̂ is not a WLC trajectory and the paper's rule would learn wrong durations from it, so the
/// recording is segmented into motifs and durations, a WLC teacher that reproduces them is
/// calibrated, and the learner watches that teacher. Measured: a WLC render with amplitude
/// gating and durations of 2–6 s glides for 0.90 s; the sox-made recording and an argmax render
/// of the melody for 0.03 s.
pub const WLC_GLIDE_S: f64 = 2.0 * crate::listen::FRAME_S;

impl Backend for AudioConfig {
    fn motif_count(&self) -> usize {
        self.sounds.len()
    }

    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage> {
        Box::new(SynthStage::new(self, setup.learner))
    }

    fn read_recording(&self, file: &Path) -> Option<Result<Recognised, String>> {
        Some(listen(file, self))
    }

    fn seen_behaviour(&self) -> Option<&'static str> {
        Some("teacher.wav")
    }

    fn live_sensor(
        &self,
        input: &str,
        pcm_rate_hz: Option<f64>,
    ) -> Option<Result<Box<dyn engine::live::LiveSensor>, String>> {
        (input == "pcm").then(|| {
            crate::live::PcmSensor::of_config(self, pcm_rate_hz.unwrap_or(16000.0))
                .map(|s| Box::new(s) as Box<dyn engine::live::LiveSensor>)
        })
    }
}

/// A recording of motifs that are not all pitched (clips, noise): recognised by templates
/// ([`crate::templates`]), segmented, and a WLC teacher calibrated to the order and durations.
fn listen_by_templates(
    file: &Path,
    wav: &crate::wav::Audio,
    cfg: &AudioConfig,
) -> Result<Recognised, String> {
    let n = cfg.sounds.len();
    let at = |why: String| format!("{}: {why}", file.display());
    let segs =
        crate::templates::recognise(&wav.mono_samples(), wav.sample_rate as f64, &cfg.sounds)
            .map_err(at)?;
    let picture = seen_picture(wav, &segs, n);
    Ok(Recognised::of_segments(file, segs, n)
        .map_err(|why| at(format!("{why} (motifs found by their templates)")))?
        .why(format!(
            "recognised by templates (each motif's own sound; mel cepstra every {:.0} ms, a time-warping hidden Markov model decoded by Viterbi); a WLC teacher is calibrated to the order and durations found",
            1e3 * crate::templates::HOP_S
        ))
        .rate_hz(wav.sample_rate as f64)
        .picture(picture, None))
}

/// The recording's spectrogram with the segmentation found in it (`seen.svg`).
fn seen_picture(wav: &crate::wav::Audio, segs: &[Segment], n: usize) -> String {
    spectrogram_svg(
        &[(
            "The recording, with the motifs found in it",
            &wav.mono_samples(),
            segs,
        )],
        wav.sample_rate as f64,
        n,
        None,
    )
}

/// Read `file` and hear which motif of `cfg` plays when.
fn listen(file: &Path, cfg: &AudioConfig) -> Result<Recognised, String> {
    let wav = crate::wav::read(file).map_err(|e| e.to_string())?;
    let pitched = cfg
        .sounds
        .iter()
        .all(|s| matches!(s, crate::Sound::Tone { .. } | crate::Sound::Vowel { .. }));
    if !pitched {
        return listen_by_templates(file, &wav, cfg);
    }
    let listener = Listener {
        sounds: cfg.sounds.clone(),
    };
    let trace = listener.read_activity(&wav).map_err(|e| match e {
        wlc::WlcError::Unreadable { why, .. } => why,
        other => other.to_string(),
    })?;
    let n = cfg.sounds.len();
    unheard_sound(&wav, &trace, n).map_err(|why| format!("{}: {why}", file.display()))?;
    let segs = segments(&trace, 0.1, 0.03);
    let picture = seen_picture(&wav, &segs, n);
    let heard = Recognised::of_segments(file, segs, n)
        .map_err(|why| format!("{}: {why} (motifs heard)", file.display()))?
        .rate_hz(wav.sample_rate as f64)
        .picture(picture, None);
    let glide = median_glide_s(&trace);
    Ok(if glide >= WLC_GLIDE_S {
        heard.observed(trace, 1.0 / crate::listen::HOP_S, glide).why(format!(
            "motifs glide into each other over {glide:.2} s (≥ {WLC_GLIDE_S:.2} s): a WLC activity, observed directly"
        ))
    } else {
        heard.glide(glide).why(format!(
            "motifs switch within {glide:.2} s (< {WLC_GLIDE_S:.2} s): abrupt switches, not a WLC trajectory the learner could follow; segmented, and a WLC teacher calibrated to the durations"
        ))
    })
}

/// Refuse a recording in which loud stretches match none of the motifs: a motif missing from
/// the table would otherwise be merged into its neighbours and learned as a wrong rhythm.
/// A frame is loud above a quarter of the recording's 95th-percentile RMS, and unheard when no
/// motif reaches 0.1 (the segmentation's floor); 0.1 s of such frames in a row is refused.
fn unheard_sound(
    wav: &crate::wav::Audio,
    trace: &wlc::ActivityTrace,
    n: usize,
) -> Result<(), String> {
    let mono = wav.mono_samples();
    let rate = wav.sample_rate as f64;
    let (len, hop) = (
        (crate::listen::FRAME_S * rate).round() as usize,
        ((crate::listen::HOP_S * rate).round() as usize).max(1),
    );
    let rms: Vec<f64> = (0..trace.x.len())
        .map(|k| {
            let frame = &mono[(k * hop).min(mono.len())..(k * hop + len).min(mono.len())];
            (frame.iter().map(|v| (*v as f64).powi(2)).sum::<f64>() / frame.len().max(1) as f64)
                .sqrt()
        })
        .collect();
    let mut sorted = rms.clone();
    sorted.sort_by(f64::total_cmp);
    let loud = 0.25 * sorted.get(sorted.len() * 95 / 100).copied().unwrap_or(0.0);
    let frames_needed = (0.1 / crate::listen::HOP_S).round() as usize;
    let mut run = 0;
    for (k, x) in trace.x.iter().enumerate() {
        let heard = x.iter().fold(0.0f64, |m, v| m.max(*v));
        if rms[k] > loud && loud > 0.0 && heard < 0.1 {
            run += 1;
            if run >= frames_needed {
                let at = trace.t[k + 1 - run];
                return Err(format!(
                    "loud sound from {at:.2} s on matches none of the {n} motifs: a motif missing from [[backend.motifs]], or another sound? (each motif's sound must be listed)"
                ));
            }
        } else {
            run = 0;
        }
    }
    Ok(())
}

/// The report's caption of `spectrogram.svg`.
const SPECTROGRAM_CAPTION: &str = "Teacher (A) and learner (B) sound as log-frequency spectrograms (frequency against time, darker is louder), with the motifs heard in them as a stripe underneath.";

/// The synthesisers of a run: the teacher's and, with a learner, the learner's.
#[derive(Debug, Clone)]
pub struct SynthStage {
    cfg: AudioConfig,
    /// The teacher's.
    pub teacher: Synth,
    /// The learner's.
    pub learner: Option<Synth>,
}

impl SynthStage {
    /// Synthesisers for `cfg`, at its control rate.
    pub fn new(cfg: &AudioConfig, learner: bool) -> Self {
        let make = || {
            Synth::new(cfg.sounds.clone(), cfg.gating, cfg.sample_rate_hz)
                .with_control_rate(cfg.control_rate_hz)
        };
        Self {
            cfg: cfg.clone(),
            teacher: make(),
            learner: learner.then(make),
        }
    }
}

impl Stage for SynthStage {
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>) {
        (
            &mut self.teacher,
            self.learner.as_mut().map(|s| s as &mut dyn DynMotifs),
        )
    }

    fn finish(
        self: Box<Self>,
        facts: &RunFacts,
        out: &mut OutputDir,
    ) -> Result<Option<Section>, WriteError> {
        let summary = write_audio_outputs(out, &self, facts)?;
        let heard = match (
            &summary.learner_converged_order,
            &summary.learner_converged_duration_errors,
        ) {
            (Some(order), Some(errors)) => format!(
                "order {}; duration errors {}",
                order
                    .iter()
                    .map(|m| m.to_string())
                    .collect::<Vec<_>>()
                    .join(" → "),
                errors
                    .iter()
                    .map(|e| format!("{:+.3} %", 100.0 * e))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            _ => "nothing heard: the learner did not converge, or its motifs have no pitch to hear"
                .to_string(),
        };
        Ok(Some(
            Section::new("audio", serde_json::to_value(summary).unwrap_or_default())
                .row("heard in learner_converged.wav", heard)
                .caption("spectrogram.svg", SPECTROGRAM_CAPTION),
        ))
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

/// Segment mono audio into motifs (silence below 0.1 of full scale, runs under 30 ms merged);
/// `None` for sounds that cannot be recognised (noise, clips) or too short a recording.
pub fn heard_segments(samples: &[f32], rate: f64, sounds: &[crate::Sound]) -> Option<Vec<Segment>> {
    let trace = crate::listen::activity(samples, rate, sounds).ok()?;
    Some(segments(&trace, 0.1, 0.03))
}

fn wav(
    dir: &mut OutputDir,
    name: &str,
    cfg: &AudioConfig,
    samples: &[f32],
) -> Result<(), WriteError> {
    let audio = Audio::mono(cfg.sample_rate_hz as u32, samples.to_vec());
    let bytes = encode(&audio, cfg.wav_format).map_err(|e| WriteError {
        path: dir.root().join(name),
        source: std::io::Error::other(e.to_string()),
    })?;
    dir.write(name, &bytes)
}

/// Write the WAVs and the spectrogram; return the audio section.
fn write_audio_outputs(
    dir: &mut OutputDir,
    stage: &SynthStage,
    facts: &RunFacts,
) -> Result<AudioSummary, WriteError> {
    let cfg = &stage.cfg;
    let converged_from_s = facts.learner_converged_at_s;
    let teacher_durations = &facts.teacher_durations_s;
    let first = facts.first_motif;
    let rate = cfg.sample_rate_hz;
    let empty = Vec::new();
    let ts = stage.teacher.behaviour();
    let ls = stage.learner.as_ref().map_or(&empty, |s| s.behaviour());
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
        if let Some(segs) = heard_segments(tail, rate, &cfg.sounds) {
            heard = engine::rhythm::rhythm(&segs, n).ok().map(|r| {
                let order: Vec<usize> = r.order.iter().map(|m| m - 1).collect();
                (order, r.durations_s)
            });
        }
    }
    let pitched = cfg
        .sounds
        .iter()
        .all(|s| matches!(s, crate::Sound::Tone { .. } | crate::Sound::Vowel { .. }));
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

/// Axes of a spectrogram panel at `(x, y, w, h)` spanning `dur` seconds and 80 Hz – 6 kHz on a
/// log scale: frequency ticks (100 Hz … 5 kHz) and time ticks with their titles.
fn spectrogram_axes(svg: &mut String, (x, y, w, h): (f64, f64, f64, f64), dur: f64) {
    let octaves = (6000.0f64 / 80.0).ln();
    for (f, label) in [
        (100.0, "100"),
        (200.0, "200"),
        (500.0, "500"),
        (1000.0, "1k"),
        (2000.0, "2k"),
        (5000.0, "5k"),
    ] {
        let py = y + h * (1.0 - (f / 80.0f64).ln() / octaves);
        let _ = write!(
            svg,
            r##"<line x1="{:.1}" y1="{py:.1}" x2="{x:.1}" y2="{py:.1}" stroke="#444"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{label}</text>"##,
            x - 4.0,
            x - 6.0,
            py + 4.0
        );
    }
    let _ = write!(
        svg,
        r#"<text transform="translate(16,{:.1}) rotate(-90)" font-size="12" text-anchor="middle">frequency (Hz)</text>"#,
        y + h / 2.0
    );
    for t in engine::plot::ticks(0.0, dur, 8) {
        let px = x + t / dur.max(1e-9) * w;
        let _ = write!(
            svg,
            r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="#444"/><text x="{px:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"##,
            y + h + 14.0,
            y + h + 18.0,
            y + h + 30.0,
            engine::plot::tick_label(t)
        );
    }
    let _ = write!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">time (s)</text>"#,
        x + w / 2.0,
        y + h + 48.0
    );
}

/// The legend of the stripe's colours: one swatch per motif from `(x, y)`, as many rows as
/// `height` holds (then "⋮ k more" and the last motif).
fn motif_legend(svg: &mut String, x: f64, y: f64, height: f64, n: usize) {
    let rows = ((height / 16.0).floor() as usize).max(2);
    let shown: Vec<Option<usize>> = if n <= rows {
        (0..n).map(Some).collect()
    } else {
        (0..rows - 2).map(Some).chain([None, Some(n - 1)]).collect()
    };
    for (row, motif) in shown.into_iter().enumerate() {
        let ly = y + 16.0 * row as f64;
        let _ = match motif {
            Some(m) => write!(
                svg,
                r#"<g class="legend-entry"><rect x="{x:.1}" y="{:.1}" width="12" height="10" fill="{}"/><text x="{:.1}" y="{ly:.1}" font-size="11">motif {}</text></g>"#,
                ly - 9.0,
                color(m, n),
                x + 18.0,
                m + 1
            ),
            None => write!(
                svg,
                r#"<g class="legend-entry"><text x="{:.1}" y="{ly:.1}" font-size="11">⋮ {} more</text></g>"#,
                x + 18.0,
                n + 1 - rows
            ),
        };
    }
}

/// Log-frequency spectrograms (Goertzel at 48 frequencies from 80 Hz to 6 kHz, darker is
/// louder) with the heard motif segmentation as a stripe under each, axes with ticks and
/// titles, and a legend of the stripe's motifs.
pub fn spectrogram_svg(
    panels: &[(&str, &[f32], &[Segment])],
    rate: f64,
    n: usize,
    mark_s: Option<f64>,
) -> String {
    let (w, ph, bins, cols) = (1100.0, 250.0, 48usize, 360usize);
    let h = ph * panels.len() as f64;
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>"#
    );
    let freqs: Vec<f64> = (0..bins)
        .map(|b| 80.0 * (6000.0f64 / 80.0).powf(b as f64 / (bins - 1) as f64))
        .collect();
    for (p, (title, samples, segs)) in panels.iter().enumerate() {
        let oy = p as f64 * ph;
        // Left: frequency ticks and the axis title; right: the legend of motifs.
        let (ox, pw, sh) = (72.0, w - 72.0 - 150.0, ph - 90.0);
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
            r##"<rect class="plot-area" x="{ox}" y="{:.1}" width="{pw}" height="{sh}" fill="none" stroke="#444"/>"##,
            oy + 28.0,
        );
        spectrogram_axes(&mut svg, (ox, oy + 28.0, pw, sh), dur);
        motif_legend(&mut svg, ox + pw + 12.0, oy + 38.0, sh, n);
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
    }
    svg.push_str("</svg>\n");
    svg
}
