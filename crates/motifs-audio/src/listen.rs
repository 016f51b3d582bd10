//! Listening: from a recording back to which motif sounds when, an activity estimate x̂(t),
//! and a segmentation into motifs and durations.
//!
//! Each pitched motif is recognised by its own partials: per frame (100 ms, hop 10 ms) the
//! Goertzel algorithm measures the amplitude at every partial frequency, and the motif's
//! amplitude estimate is their least-squares combination with the motif's own partial
//! weights. The window is a 4-term Blackman–Harris (side lobes below −92 dB), so a loud motif
//! leaks almost nothing into another's estimate: the quiet neurons of a WLC network sit at
//! x ~ ε and must not be buried. For a recording that mimic rendered with amplitude ∝ x_j(t) this *is* x_j(t).

use crate::synth::Sound;
use wlc::ActivityTrace;

/// Frame length and hop, s.
pub const FRAME_S: f64 = 0.100;
/// Hop between frames, s.
pub const HOP_S: f64 = 0.010;

/// Why a recording cannot be listened to.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ListenError {
    /// A motif without partials (noise, clip) cannot be recognised by pitch.
    #[error(
        "motif {motif} is a {kind}: only tone and vowel motifs can be recognised in a recording"
    )]
    Unrecognisable {
        /// 1-based motif.
        motif: usize,
        /// Its kind.
        kind: &'static str,
    },
    /// Too short to hold a frame.
    #[error("the recording is {seconds:.3} s long: at least {FRAME_S} s needed")]
    TooShort {
        /// Its length.
        seconds: f64,
    },
}

/// Goertzel amplitude of frequency `f` in a windowed frame (one chain: the reference
/// [`goertzel_many`] is tested against).
#[cfg(test)]
fn goertzel(frame: &[f64], f: f64, rate: f64) -> f64 {
    let w = std::f64::consts::TAU * f / rate;
    let c = 2.0 * w.cos();
    let (mut s1, mut s2) = (0.0, 0.0);
    for &x in frame {
        let s0 = x + c * s1 - s2;
        s2 = s1;
        s1 = s0;
    }
    let power = s1 * s1 + s2 * s2 - c * s1 * s2;
    power.max(0.0).sqrt()
}

/// Goertzel amplitudes of every frequency in `freqs` into `out`, four recurrences per pass
/// over the frame (independent chains the CPU overlaps; each chain's arithmetic is
/// the one-chain recurrence's, so the numbers are the same bit for bit).
fn goertzel_many(frame: &[f64], freqs: &[f64], rate: f64, out: &mut [f64]) {
    for (fs, os) in freqs.chunks(4).zip(out.chunks_mut(4)) {
        let mut c = [0.0f64; 4];
        for (ci, &f) in c.iter_mut().zip(fs) {
            *ci = 2.0 * (std::f64::consts::TAU * f / rate).cos();
        }
        let (mut s1, mut s2) = ([0.0f64; 4], [0.0f64; 4]);
        for &x in frame {
            for i in 0..4 {
                let s0 = x + c[i] * s1[i] - s2[i];
                s2[i] = s1[i];
                s1[i] = s0;
            }
        }
        for (i, o) in os.iter_mut().enumerate() {
            let power = s1[i] * s1[i] + s2[i] * s2[i] - c[i] * s1[i] * s2[i];
            *o = power.max(0.0).sqrt();
        }
    }
}

/// Per-motif partials (Hz, weight) used for recognition.
fn signatures(sounds: &[Sound], nyquist: f64) -> Result<Vec<Vec<(f64, f64)>>, ListenError> {
    sounds
        .iter()
        .enumerate()
        .map(|(j, s)| match s {
            Sound::Tone { .. } | Sound::Vowel { .. } => Ok(s.partials_for_listening(nyquist)),
            Sound::Noise { .. } => Err(ListenError::Unrecognisable {
                motif: j + 1,
                kind: "noise burst",
            }),
            Sound::Clip { .. } => Err(ListenError::Unrecognisable {
                motif: j + 1,
                kind: "clip",
            }),
        })
        .collect()
}

/// The per-frame estimate: one frame of audio (100 ms, Blackman–Harris windowed) into each
/// motif's amplitude, the least-squares combination of its partials' Goertzel amplitudes.
///
/// ```
/// use motifs_audio::listen::FrameListener;
/// use motifs_audio::{Sound, Waveform};
/// let sounds = vec![Sound::tone(330.0, Waveform::Sine, 8000.0), Sound::tone(440.0, Waveform::Sine, 8000.0)];
/// let listener = FrameListener::new(&sounds, 16000.0).unwrap();
/// let frame: Vec<f32> = (0..listener.len())
///     .map(|k| (0.5 * (std::f64::consts::TAU * 440.0 * k as f64 / 16000.0).sin()) as f32)
///     .collect();
/// let mut x = vec![0.0; 2];
/// listener.estimate(&frame, &mut x);
/// assert!(x[0] < 0.02 && (x[1] - 0.5 / 0.8).abs() < 0.05, "{x:?}");
/// ```
#[derive(Debug, Clone)]
pub struct FrameListener {
    signatures: Vec<Vec<(f64, f64)>>,
    // Every motif's partial frequencies in one list, for one pass of the frame.
    freqs: Vec<f64>,
    window: Vec<f64>,
    unit: f64,
    rate: f64,
    hop: usize,
}

impl FrameListener {
    /// A listener for `sounds` at `rate` Hz.
    ///
    /// # Errors
    /// A motif without partials (noise, clip).
    pub fn new(sounds: &[Sound], rate: f64) -> Result<Self, ListenError> {
        let signatures = signatures(sounds, 0.5 * rate)?;
        let len = ((FRAME_S * rate).round() as usize).max(1);
        let window: Vec<f64> = (0..len)
            .map(|i| {
                // 4-term Blackman–Harris: side lobes below −92 dB.
                let a = std::f64::consts::TAU * i as f64 / len as f64;
                0.35875 - 0.48829 * a.cos() + 0.14128 * (2.0 * a).cos() - 0.01168 * (3.0 * a).cos()
            })
            .collect();
        // A unit sine through this window gives Goertzel amplitude Σw/2.
        let unit = window.iter().sum::<f64>() / 2.0;
        let freqs = signatures.iter().flatten().map(|p| p.0).collect();
        Ok(Self {
            signatures,
            freqs,
            window,
            unit,
            rate,
            hop: ((HOP_S * rate).round() as usize).max(1),
        })
    }

    /// Samples per frame.
    pub fn len(&self) -> usize {
        self.window.len()
    }

    /// Never empty (a frame has at least one sample).
    pub fn is_empty(&self) -> bool {
        self.window.is_empty()
    }

    /// Samples between frames.
    pub fn hop(&self) -> usize {
        self.hop
    }

    /// Each motif's amplitude in `frame` (at least [`FrameListener::len`] samples; the first
    /// that many are read) into `x`.
    pub fn estimate(&self, frame: &[f32], x: &mut [f64]) {
        let windowed: Vec<f64> = frame
            .iter()
            .zip(&self.window)
            .map(|(&s, &w)| f64::from(s) * w)
            .collect();
        let mut amplitudes = vec![0.0; self.freqs.len()];
        goertzel_many(&windowed, &self.freqs, self.rate, &mut amplitudes);
        let mut at = 0;
        for (o, partials) in x.iter_mut().zip(&self.signatures) {
            // Least squares: amplitude a with measured A_k ≈ 0.8 · a · w_k.
            let (mut num, mut den) = (0.0, 0.0);
            for &(_, w) in partials {
                num += w * amplitudes[at] / self.unit;
                den += w * w;
                at += 1;
            }
            *o = num / (0.8 * den.max(1e-300));
        }
    }
}

/// The activity estimate x̂(t) of a mono recording at `rate` Hz, one value per motif per hop.
///
/// ```
/// use motifs_audio::{listen::activity, Gating, Sound, Synth, Waveform};
/// use wlc::Motifs;
/// let sounds = vec![Sound::tone(330.0, Waveform::Sine, 8000.0), Sound::tone(440.0, Waveform::Sine, 8000.0)];
/// let mut synth = Synth::new(sounds.clone(), Gating::Amplitude, 16000.0);
/// for _ in 0..500 { synth.advance(&[0.7, 0.2], 0.001); }
/// let trace = activity(synth.behaviour(), 16000.0, &sounds).unwrap();
/// let mid = &trace.x[trace.x.len() / 2];
/// assert!((mid[0] - 0.7).abs() < 0.02 && (mid[1] - 0.2).abs() < 0.02, "{mid:?}");
/// ```
///
/// # Errors
/// Unrecognisable motifs or a recording shorter than a frame.
pub fn activity(
    samples: &[f32],
    rate: f64,
    sounds: &[Sound],
) -> Result<ActivityTrace, ListenError> {
    let listener = FrameListener::new(sounds, rate)?;
    let (len, hop) = (listener.len(), listener.hop());
    if samples.len() < len {
        return Err(ListenError::TooShort {
            seconds: samples.len() as f64 / rate,
        });
    }
    let mut trace = ActivityTrace::default();
    let mut start = 0;
    while start + len <= samples.len() {
        let mut x = vec![0.0; sounds.len()];
        listener.estimate(&samples[start..start + len], &mut x);
        trace.t.push((start + len / 2) as f64 / rate);
        trace.x.push(x);
        start += hop;
    }
    Ok(trace)
}

/// The listener as a [`wlc::ReadActivity`]: reads audio made with `sounds` back into x̂(t).
///
/// ```
/// use motifs_audio::listen::Listener;
/// use motifs_audio::wav::Audio;
/// use motifs_audio::{Gating, Sound, Synth, Waveform};
/// use wlc::{Motifs, ReadActivity};
/// let sounds = vec![Sound::tone(440.0, Waveform::Sine, 8000.0), Sound::tone(660.0, Waveform::Sine, 8000.0)];
/// let mut synth = Synth::new(sounds.clone(), Gating::Amplitude, 16000.0);
/// for _ in 0..500 { synth.advance(&[0.1, 0.9], 0.001); }
/// let audio = Audio::mono(16000, synth.behaviour().clone());
/// let trace = Listener { sounds }.read_activity(&audio).unwrap();
/// assert!(trace.x[10][1] > 0.8);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Listener {
    /// The motif sounds to listen for, motif 1 first.
    pub sounds: Vec<Sound>,
}

impl wlc::ReadActivity for Listener {
    type Behaviour = crate::wav::Audio;

    fn read_activity(&self, audio: &crate::wav::Audio) -> wlc::Result<ActivityTrace> {
        activity(
            &audio.mono_samples(),
            audio.sample_rate as f64,
            &self.sounds,
        )
        .map_err(|e| wlc::WlcError::Unreadable {
            what: "a recording",
            why: e.to_string(),
        })
    }
}

pub use engine::plugin::Segment;
/// Segmenting an activity estimate is the engine's, shared by every backend.
pub use engine::rhythm::segments;

/// How long the recording takes to glide from one motif to the next: the median length (s) of
/// the runs of frames in which the loudest motif is between 15 % and 85 % of its typical
/// on-level (the median loudest estimate, so the volume does not matter). An abrupt switch
/// glides for about one analysis frame ([`FRAME_S`]); a WLC network, rendered with amplitude
/// ∝ x_j, for as long as its transitions take.
pub fn median_glide_s(trace: &ActivityTrace) -> f64 {
    let peaks: Vec<f64> = trace
        .x
        .iter()
        .map(|x| x.iter().cloned().fold(0.0, f64::max))
        .collect();
    if peaks.is_empty() {
        return 0.0;
    }
    let mut sorted = peaks.clone();
    let mid = sorted.len() / 2;
    let (_, level, _) = sorted.select_nth_unstable_by(mid, f64::total_cmp);
    let level = level.max(1e-12);
    let mut runs = Vec::new();
    let mut run = 0usize;
    for m in &peaks {
        if *m > 0.15 * level && *m < 0.85 * level {
            run += 1;
        } else if run > 0 {
            runs.push(run);
            run = 0;
        }
    }
    if runs.is_empty() {
        return 0.0;
    }
    let mid = runs.len() / 2;
    let (_, r, _) = runs.select_nth_unstable(mid);
    *r as f64 * HOP_S
}

#[cfg(test)]
mod tests {
    #[test]
    fn four_chains_at_once_give_the_one_chain_numbers() {
        let frame: Vec<f64> = (0..1600)
            .map(|k| ((k * 7919) % 1000) as f64 / 1000.0 - 0.5)
            .collect();
        let freqs = [261.63, 329.63, 392.0, 440.0, 523.25, 587.33, 1000.0];
        let mut many = [0.0; 7];
        super::goertzel_many(&frame, &freqs, 16000.0, &mut many);
        for (&f, &m) in freqs.iter().zip(&many) {
            assert_eq!(super::goertzel(&frame, f, 16000.0).to_bits(), m.to_bits());
        }
    }
}
