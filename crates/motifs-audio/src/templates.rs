//! Any motif sound recognised in a recording by templates: each motif's own sound (its clip, or
//! the synthesiser's render of the motif alone) is its template, compared frame by frame with
//! the recording on mel-frequency cepstra, and a hidden Markov model finds which template plays
//! where and when it changes.
//!
//! - **Features.** 25 ms Hann frames every 10 ms, a real FFT (realfft), 26 mel bands from
//!   100 Hz to 8 kHz (or Nyquist), log energies floored 30 dB under the file's loudest band (so
//!   that silence is silence at any level), and cepstral coefficients c1…c12 of their DCT. c0,
//!   the loudness, is left out: a motif played softer is the same motif.
//! - **Model.** One state per template frame. Inside a motif the alignment may stay on a frame,
//!   advance one or skip one (time-warping: spoken syllables vary in length), and wraps from the
//!   last frame to the first (a looped clip, as the `clip` motif plays it); a switch enters
//!   another motif at its first frames for a penalty. Emission cost: squared cepstral distance
//!   over twice the median best-match distance.
//! - **Decoding.** Viterbi over all frames: each frame is labelled with a motif; runs of labels
//!   are the segments, at the frame hop's resolution (10 ms).

use crate::listen::Segment;
use crate::synth::{Gating, Sound, Synth};
use realfft::RealFftPlanner;

/// Analysis frame, s.
pub const FRAME_S: f64 = 0.025;
/// Hop between frames, s: the resolution of every switch found.
pub const HOP_S: f64 = 0.010;
const BANDS: usize = 26;
const CEPSTRA: usize = 12;
/// The cost (in units of the typical match cost) of starting another motif.
const SWITCH_COST: f64 = 12.0;
/// The cost of holding or skipping a template frame (time-warping), against advancing by one.
const WARP_COST: f64 = 0.3;
/// Above this ratio of the typical best-match distance to the templates' spread, no template
/// is in the recording (measured: 0.03 for espeak syllables in noise, 0.36 for white noise, 0.86
/// for a sine against syllable templates).
const NOT_FOUND_RATIO: f64 = 0.2;
/// How long a tone, vowel or noise template is rendered, s.
const SYNTH_TEMPLATE_S: f64 = 0.3;

type Frame = [f64; CEPSTRA];

/// Mel-frequency cepstra c1…c12 of `samples` (mono) at `rate`, one frame every [`HOP_S`].
///
/// ```
/// let rate = 16000.0;
/// let tone: Vec<f32> = (0..16000).map(|k| (6.283 * 440.0 * k as f64 / rate).sin() as f32).collect();
/// let frames = motifs_audio::templates::cepstra(&tone, rate);
/// assert_eq!(frames.len(), 98);
/// // A steady tone: every frame alike.
/// let d: f64 = frames[10].iter().zip(&frames[50]).map(|(a, b)| (a - b).powi(2)).sum();
/// assert!(d < 1e-6);
/// ```
pub fn cepstra(samples: &[f32], rate: f64) -> Vec<[f64; 12]> {
    let frame = ((FRAME_S * rate).round() as usize).max(16);
    let hop = ((HOP_S * rate).round() as usize).max(1);
    if samples.len() < frame {
        return Vec::new();
    }
    let size = frame.next_power_of_two();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(size);
    let window: Vec<f64> = (0..frame)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / frame as f64).cos())
        .collect();
    let filters = mel_filters(size, rate);
    let (mut input, mut spectrum) = (fft.make_input_vec(), fft.make_output_vec());
    let mut energies: Vec<[f64; BANDS]> = Vec::new();
    let mut start = 0;
    while start + frame <= samples.len() {
        input.iter_mut().for_each(|v| *v = 0.0);
        for (i, w) in window.iter().enumerate() {
            input[i] = samples[start + i] as f64 * w;
        }
        // The lengths come from the plan: the transform cannot fail.
        let _ = fft.process(&mut input, &mut spectrum);
        let power: Vec<f64> = spectrum.iter().map(|c| c.norm_sqr()).collect();
        let mut bands = [0.0; BANDS];
        for (b, filter) in filters.iter().enumerate() {
            bands[b] = filter.iter().map(|&(bin, w)| w * power[bin]).sum();
        }
        energies.push(bands);
        start += hop;
    }
    let loudest = energies
        .iter()
        .flat_map(|b| b.iter())
        .fold(0.0f64, |a, &b| a.max(b));
    let floor = (loudest * 1e-3).max(1e-30);
    energies
        .iter()
        .map(|bands| {
            let logs: Vec<f64> = bands.iter().map(|e| (e + floor).ln()).collect();
            let mut c = [0.0; CEPSTRA];
            for (k, ck) in c.iter_mut().enumerate() {
                let q = (k + 1) as f64;
                *ck = logs
                    .iter()
                    .enumerate()
                    .map(|(b, l)| {
                        l * (std::f64::consts::PI * q * (b as f64 + 0.5) / BANDS as f64).cos()
                    })
                    .sum::<f64>()
                    * (2.0 / BANDS as f64).sqrt();
            }
            c
        })
        .collect()
}

/// Triangular mel filters over the FFT bins: per band, (bin, weight) pairs.
fn mel_filters(size: usize, rate: f64) -> Vec<Vec<(usize, f64)>> {
    let mel = |f: f64| 2595.0 * (1.0 + f / 700.0).log10();
    let hz = |m: f64| 700.0 * (10f64.powf(m / 2595.0) - 1.0);
    let (lo, hi) = (mel(100.0), mel(8000.0f64.min(0.5 * rate * 0.95)));
    let edges: Vec<f64> = (0..BANDS + 2)
        .map(|k| hz(lo + (hi - lo) * k as f64 / (BANDS + 1) as f64))
        .collect();
    let bin_hz = rate / size as f64;
    (0..BANDS)
        .map(|b| {
            let (left, centre, right) = (edges[b], edges[b + 1], edges[b + 2]);
            (0..=size / 2)
                .filter_map(|bin| {
                    let f = bin as f64 * bin_hz;
                    let w = if f > left && f <= centre {
                        (f - left) / (centre - left)
                    } else if f > centre && f < right {
                        (right - f) / (right - centre)
                    } else {
                        0.0
                    };
                    (w > 0.0).then_some((bin, w))
                })
                .collect()
        })
        .collect()
}

/// Each motif's template: its clip, or the synthesiser's render of the motif alone.
fn template(sound: &Sound, rate: f64) -> Vec<Frame> {
    let samples: Vec<f32> = match sound {
        Sound::Clip {
            samples,
            sample_rate,
            looped: true,
            ..
        } if (*sample_rate - rate).abs() < 1e-9 => samples.clone(),
        other => {
            let seconds = match other {
                Sound::Clip {
                    samples,
                    sample_rate,
                    looped,
                    stretch_s,
                } => {
                    if *looped {
                        samples.len() as f64 / sample_rate
                    } else {
                        *stretch_s
                    }
                }
                _ => SYNTH_TEMPLATE_S,
            };
            let mut synth = Synth::new(
                vec![other.clone()],
                Gating::Argmax { crossfade_s: 1e-3 },
                rate,
            );
            let steps = (seconds * 1000.0).ceil() as usize;
            for _ in 0..steps {
                wlc::Motifs::advance(&mut synth, &[1.0], 1e-3);
            }
            wlc::Motifs::behaviour(&synth).clone()
        }
    };
    cepstra(&samples, rate)
}

/// Which motif plays in every frame of `samples` (mono, at `rate`): the segments, each at least
/// one frame long, in time order.
///
/// # Errors
/// A recording shorter than one frame, a motif whose sound is shorter than one frame, or a
/// recording in which no template is found (every frame far from every template).
pub fn recognise(samples: &[f32], rate: f64, sounds: &[Sound]) -> Result<Vec<Segment>, String> {
    let frames = cepstra(samples, rate);
    if frames.is_empty() {
        return Err(format!(
            "is shorter than one analysis frame ({:.0} ms)",
            1e3 * FRAME_S
        ));
    }
    let templates: Vec<Vec<Frame>> = sounds.iter().map(|s| template(s, rate)).collect();
    if let Some(m) = templates.iter().position(Vec::is_empty) {
        return Err(format!(
            "motif {}'s sound is shorter than one analysis frame ({:.0} ms): it cannot be recognised",
            m + 1,
            1e3 * FRAME_S
        ));
    }
    let dist =
        |f: &Frame, g: &Frame| -> f64 { f.iter().zip(g).map(|(a, b)| (a - b).powi(2)).sum() };
    // The typical match: the median over frames of the best distance to any template frame.
    let mut best: Vec<f64> = frames
        .iter()
        .map(|f| {
            templates
                .iter()
                .flatten()
                .map(|g| dist(f, g))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    best.sort_by(f64::total_cmp);
    let typical = best[best.len() / 2].max(1e-6);
    // Every template frame of every motif far from the recording: no template is found.
    let spread: f64 = {
        let all: Vec<&Frame> = templates.iter().flatten().collect();
        let centre: Frame =
            std::array::from_fn(|k| all.iter().map(|f| f[k]).sum::<f64>() / all.len() as f64);
        all.iter().map(|f| dist(f, &centre)).sum::<f64>() / all.len() as f64
    };
    // A recording of these motifs matches some template frame closely at most frames; one of
    // other sounds lies as far from every template as the templates lie from each other.
    let ratio = typical / spread.max(1e-6);
    if ratio > NOT_FOUND_RATIO {
        return Err(format!(
            "none of the {} motif sounds is found in it: its frames lie {ratio:.2} of the templates' own spread from the nearest template frame (a recording of these motifs lies within {NOT_FOUND_RATIO})",
            sounds.len()
        ));
    }
    let labels = viterbi(&frames, &templates, |f, g| dist(f, g) / (2.0 * typical));
    let mut segments: Vec<Segment> = Vec::new();
    for (k, &m) in labels.iter().enumerate() {
        let t = k as f64 * HOP_S;
        match segments.last_mut() {
            Some(s) if s.motif == m => s.end_s = t + HOP_S,
            _ => segments.push(Segment {
                motif: m,
                start_s: t,
                end_s: t + HOP_S,
            }),
        }
    }
    Ok(merge_short(segments))
}

/// Segments shorter than this many frames are the decoder hesitating at a switch (a plosive,
/// a breath), not a motif: their time goes to their neighbours.
const MIN_SEGMENT_FRAMES: f64 = 4.0;

/// [`MIN_SEGMENT_FRAMES`]: each too-short inner segment is split between its neighbours at its
/// middle; neighbours of one motif join.
fn merge_short(segments: Vec<Segment>) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::with_capacity(segments.len());
    let mut k = 0;
    while k < segments.len() {
        let s = segments[k];
        let short = s.end_s - s.start_s < MIN_SEGMENT_FRAMES * HOP_S - 1e-9;
        if short && !out.is_empty() && k + 1 < segments.len() {
            let mid = 0.5 * (s.start_s + s.end_s);
            let next = segments[k + 1];
            let last = out.last_mut().expect("a segment before");
            if last.motif == next.motif {
                last.end_s = next.end_s;
            } else {
                last.end_s = mid;
                out.push(Segment {
                    start_s: mid,
                    ..next
                });
            }
            k += 2;
            continue;
        }
        match out.last_mut() {
            Some(last) if last.motif == s.motif => last.end_s = s.end_s,
            _ => out.push(s),
        }
        k += 1;
    }
    out
}

/// The motif of every frame, by Viterbi over the template-frame states (see the module docs).
fn viterbi(
    frames: &[Frame],
    templates: &[Vec<Frame>],
    cost: impl Fn(&Frame, &Frame) -> f64,
) -> Vec<usize> {
    let offsets: Vec<usize> = templates
        .iter()
        .scan(0, |acc, t| {
            let at = *acc;
            *acc += t.len();
            Some(at)
        })
        .collect();
    let states = offsets
        .last()
        .map_or(0, |o| o + templates[templates.len() - 1].len());
    let motif_of: Vec<usize> = (0..templates.len())
        .flat_map(|m| std::iter::repeat_n(m, templates[m].len()))
        .collect();
    let mut score: Vec<f64> = (0..states)
        .map(|s| {
            let m = motif_of[s];
            cost(&frames[0], &templates[m][s - offsets[m]])
        })
        .collect();
    // Per frame and state: the state it came from.
    let mut back: Vec<Vec<u32>> = Vec::with_capacity(frames.len());
    back.push((0..states as u32).collect());
    for f in &frames[1..] {
        // The best state of each motif, for switches into the others.
        let best_of: Vec<(usize, f64)> = (0..templates.len())
            .map(|m| {
                (offsets[m]..offsets[m] + templates[m].len())
                    .map(|s| (s, score[s]))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("a template has frames")
            })
            .collect();
        let mut next = vec![0.0; states];
        let mut from = vec![0u32; states];
        for m in 0..templates.len() {
            let (o, len) = (offsets[m], templates[m].len());
            let switch_in = best_of
                .iter()
                .enumerate()
                .filter(|(other, _)| *other != m)
                .map(|(_, b)| *b)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            for (k, frame) in templates[m].iter().enumerate() {
                let s = o + k;
                let mut choice = (s, score[s] + WARP_COST);
                let mut consider = |c: (usize, f64)| {
                    if c.1 < choice.1 {
                        choice = c;
                    }
                };
                let prev = o + (k + len - 1) % len; // advancing, wrapping at the loop
                consider((prev, score[prev]));
                if len > 2 {
                    let skip = o + (k + len - 2) % len;
                    consider((skip, score[skip] + WARP_COST));
                }
                if k < 3
                    && let Some((b, v)) = switch_in
                {
                    consider((b, v + SWITCH_COST));
                }
                next[s] = choice.1 + cost(f, frame);
                from[s] = choice.0 as u32;
            }
        }
        score = next;
        back.push(from);
    }
    let mut s = (0..states)
        .min_by(|&a, &b| score[a].total_cmp(&score[b]))
        .unwrap_or(0);
    let mut labels = vec![0; frames.len()];
    for k in (0..frames.len()).rev() {
        labels[k] = motif_of[s];
        s = back[k][s] as usize;
    }
    labels
}
