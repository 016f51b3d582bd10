//! A performance as sound, through the sound backend's synthesiser: one [`Synth`] per voice
//! of the largest chord (voice k plays each motif's k-th note, or nothing), driven by the
//! motif on at each control tick, mixed and scaled by each motif's velocity.

use crate::config::MidiConfig;
use crate::device::Played;
use engine::wlc::Motifs;
use motifs_audio::wav::{Audio, SampleFormat, encode};
use motifs_audio::{Gating, Sound, Synth};

/// The frequency of MIDI note `key`, equal temperament at A4 = 440 Hz.
///
/// ```
/// assert_eq!(motifs_midi::sound::hz(69), 440.0);
/// assert!((motifs_midi::sound::hz(60) - 261.626).abs() < 1e-3);
/// ```
pub fn hz(key: u8) -> f64 {
    440.0 * 2f64.powf((f64::from(key) - 69.0) / 12.0)
}

/// The samples of `played` at the config's sample rate.
pub fn samples(played: &[Played], cfg: &MidiConfig) -> Vec<f32> {
    let n = cfg.motifs.len();
    let rate = cfg.sample_rate_hz;
    let end = played.last().map_or(0.0, |p| p.end_s);
    let voices = cfg.motifs.iter().map(|m| m.notes.len()).max().unwrap_or(1);
    let dt = 1.0 / cfg.control_rate_hz;
    let ticks = (end / dt).round() as usize;
    // Past the end (the last tick's rounding), the last motif goes on.
    let last = played.last().map_or(0, |p| p.motif);
    let motif_at = |t: f64| crate::device::motif_at(played, t).unwrap_or(last);
    let mut mix: Vec<f32> = Vec::new();
    for v in 0..voices {
        let sounds: Vec<Sound> = cfg
            .motifs
            .iter()
            .map(|m| match m.notes.get(v) {
                Some(&key) => Sound::tone(hz(key), cfg.waveform, 0.5 * rate),
                None => Sound::Tone {
                    hz: 440.0,
                    partials: vec![0.0],
                },
            })
            .collect();
        let mut synth = Synth::new(sounds, Gating::Argmax { crossfade_s: 0.01 }, rate)
            .with_control_rate(cfg.control_rate_hz);
        let mut x = vec![1e-4; n];
        for k in 0..ticks {
            let m = motif_at((k as f64 + 0.5) * dt);
            x[m] = 1.0;
            synth.advance(&x, dt);
            x[m] = 1e-4;
        }
        let out = synth.behaviour();
        if mix.is_empty() {
            mix = vec![0.0; out.len()];
        }
        for (a, b) in mix.iter_mut().zip(out) {
            *a += b / voices as f32;
        }
    }
    for (i, s) in mix.iter_mut().enumerate() {
        let velocity = cfg.motifs[motif_at(i as f64 / rate)].velocity;
        *s *= f32::from(velocity) / 127.0;
    }
    mix
}

/// `played` as a 16-bit WAV file.
///
/// # Errors
/// The encoder's, in words.
pub fn wav(played: &[Played], cfg: &MidiConfig) -> Result<Vec<u8>, String> {
    let audio = Audio::mono(cfg.sample_rate_hz as u32, samples(played, cfg));
    encode(&audio, SampleFormat::Pcm16).map_err(|e| e.to_string())
}
