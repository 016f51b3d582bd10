//! The audio backend: clicks, WAV round trips and malformed files, every sound kind, listening.

use motifs_audio::listen::{activity, segments};
use motifs_audio::wav::{Audio, SampleFormat, decode, encode};
use motifs_audio::{Gating, Sound, Synth, Waveform};
use wlc::{Couplings, Motifs, Network, Pathway, initial_state};

const RATE: f64 = 44100.0;

fn tones() -> Vec<Sound> {
    [261.63, 329.63, 392.0]
        .iter()
        .map(|&hz| Sound::tone(hz, Waveform::Triangle, RATE / 2.0))
        .collect()
}

fn render(sounds: Vec<Sound>, gating: Gating, seconds: f64) -> Vec<f32> {
    let net = Network::new(
        Pathway::from_order(&[1, 3, 2]).unwrap(),
        Couplings::teacher(vec![0.3, 0.5, 0.6]).unwrap(),
        1e-4,
    )
    .unwrap();
    let mut synth = Synth::new(sounds, gating, RATE);
    engine::perform(net, &initial_state(3, 0, 1e-4), &mut synth, seconds, 0.02).unwrap();
    synth.behaviour().clone()
}

#[test]
fn no_clicks_at_switches() {
    // Tones switched every 0.5 s (argmax gating, the default 40 ms crossfade): the largest
    // sample-to-sample step within 50 ms of a switch is no larger than the largest inside them.
    let mut synth = Synth::new(tones(), Gating::Argmax { crossfade_s: 0.04 }, RATE);
    let sequence = [0usize, 2, 1, 0, 1, 2, 0, 2, 1];
    for &j in &sequence {
        let mut x = [0.0; 3];
        x[j] = 1.0;
        for _ in 0..500 {
            synth.advance(&x, 0.001);
        }
    }
    let audio = synth.behaviour();
    let step = |k: usize| (audio[k + 1] - audio[k]).abs();
    let half = (0.5 * RATE) as usize;
    let near =
        |k: usize| (1..sequence.len()).any(|m| k.abs_diff(m * half) < (0.05 * RATE) as usize);
    let (mut at_switch, mut inside) = (0.0f32, 0.0f32);
    for k in 0..audio.len() - 1 {
        if near(k) {
            at_switch = at_switch.max(step(k));
        } else {
            inside = inside.max(step(k));
        }
    }
    assert!(
        at_switch <= inside,
        "switch step {at_switch} > tone step {inside}"
    );
    // Without a crossfade a switch does click.
    let mut hard = Synth::new(
        tones(),
        Gating::Argmax {
            crossfade_s: 1.0 / RATE,
        },
        RATE,
    );
    for &j in &sequence {
        let mut x = [0.0; 3];
        x[j] = 1.0;
        for _ in 0..500 {
            hard.advance(&x, 0.001);
        }
    }
    let h = hard.behaviour();
    let hard_step = (0..h.len() - 1)
        .filter(|&k| near(k))
        .map(|k| (h[k + 1] - h[k]).abs())
        .fold(0.0, f32::max);
    assert!(hard_step > 1.2 * inside, "{hard_step} vs {inside}");
}

#[test]
fn wav_round_trips_formats_and_channels() {
    let mono: Vec<f32> = (0..1000).map(|k| (k as f32 * 0.01).sin() * 0.5).collect();
    for channels in [1u16, 2] {
        let samples: Vec<f32> = mono
            .iter()
            .flat_map(|&v| std::iter::repeat_n(v, channels as usize))
            .collect();
        let audio = Audio {
            sample_rate: 22050,
            channels,
            samples,
        };
        for format in [SampleFormat::Pcm16, SampleFormat::Float32] {
            let back = decode(&encode(&audio, format).unwrap(), "t").unwrap();
            assert_eq!(
                (back.sample_rate, back.channels, back.samples.len()),
                (22050, channels, audio.samples.len())
            );
            let tol = if format == SampleFormat::Pcm16 {
                1.0 / 32768.0
            } else {
                0.0
            };
            assert!(
                back.samples
                    .iter()
                    .zip(&audio.samples)
                    .all(|(a, b)| (a - b).abs() <= tol)
            );
            assert_eq!(back.to_mono().len(), 1000);
        }
    }
}

#[test]
fn malformed_and_unsupported_wavs_are_rejected() {
    let err = decode(b"RIFF\\x00\\x00garbage", "bad.wav")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("bad.wav: not a readable WAV file"), "{err}");
    let good = encode(&Audio::mono(8000, vec![0.1; 100]), SampleFormat::Pcm16).unwrap();
    let err = decode(&good[..30], "cut.wav").unwrap_err().to_string();
    assert!(err.contains("cut.wav"), "{err}");
    // 8-bit PCM is valid WAV but not a format we read.
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: 8000,
        bits_per_sample: 8,
        sample_format: hound::SampleFormat::Int,
    };
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut w = hound::WavWriter::new(&mut buf, spec).unwrap();
        for _ in 0..10 {
            w.write_sample(0i8).unwrap();
        }
        w.finalize().unwrap();
    }
    let err = decode(buf.get_ref(), "u8.wav").unwrap_err().to_string();
    assert!(
        err.contains("unsupported WAV format (1 channels, 8-bit Int)"),
        "{err}"
    );
}

#[test]
fn every_sound_kind_renders_finite_bounded_audio() {
    let clip: Vec<f32> = (0..2205).map(|k| (k as f32 * 0.05).sin()).collect();
    let sounds = vec![
        Sound::Vowel {
            f0_hz: 120.0,
            formants: vec![(730.0, 90.0), (1090.0, 110.0), (2440.0, 120.0)],
        },
        Sound::Noise { decay_s: 0.05 },
        Sound::Clip {
            samples: clip,
            sample_rate: 22050.0,
            looped: true,
            stretch_s: 1.0,
        },
    ];
    for gating in [Gating::Argmax { crossfade_s: 0.01 }, Gating::Amplitude] {
        let audio = render(sounds.clone(), gating, 4.0);
        assert_eq!(audio.len(), (4.0 * RATE) as usize);
        assert!(audio.iter().all(|v| v.is_finite() && v.abs() <= 1.0));
        assert!(audio.iter().map(|v| v.abs()).fold(0.0, f32::max) > 0.05);
    }
}

#[test]
fn vowels_are_heard_back_with_their_durations() {
    let sounds = vec![
        Sound::Vowel {
            f0_hz: 110.0,
            formants: vec![(730.0, 90.0), (1090.0, 110.0)],
        },
        Sound::Vowel {
            f0_hz: 165.0,
            formants: vec![(270.0, 60.0), (2290.0, 100.0)],
        },
        Sound::Vowel {
            f0_hz: 220.0,
            formants: vec![(300.0, 60.0), (870.0, 100.0)],
        },
    ];
    let mut synth = Synth::new(sounds.clone(), Gating::Argmax { crossfade_s: 0.01 }, RATE);
    // Three cycles of 1 → 3 → 2 lasting 0.3, 0.5, 0.4 s.
    for _ in 0..4 {
        for (j, d) in [(0usize, 0.3), (2, 0.4), (1, 0.5)] {
            let mut x = [0.0; 3];
            x[j] = 1.0;
            for _ in 0..(d * 1000.0) as usize {
                synth.advance(&x, 0.001);
            }
        }
    }
    let trace = activity(synth.behaviour(), RATE, &sounds).unwrap();
    let r = engine::rhythm::rhythm(&segments(&trace, 0.1, 0.03), 3).unwrap();
    let (order, durations) = (r.order, r.durations_s);
    assert_eq!(order, vec![1, 3, 2]);
    for (d, want) in durations.iter().zip([0.3, 0.5, 0.4]) {
        assert!((d - want).abs() < 0.005, "{durations:?}");
    }
}
