//! The synthesiser passes the backend conformance suite with every kind of sound (oscillator
//! phases, the noise generator and the clip position must all be restored by `reset`).

use motifs_audio::{Gating, Sound, Synth, Waveform};

fn sounds() -> Vec<Sound> {
    let clip: Vec<f32> = (0..800).map(|i| ((i as f32) * 0.05).sin() * 0.5).collect();
    vec![
        Sound::tone(220.0, Waveform::Triangle, 8000.0),
        Sound::Vowel {
            f0_hz: 120.0,
            formants: vec![(730.0, 90.0), (1090.0, 110.0)],
        },
        Sound::Noise { decay_s: 0.05 },
        Sound::Clip {
            samples: clip,
            sample_rate: 16000.0,
            looped: true,
            stretch_s: 1.0,
        },
    ]
}

#[test]
fn synth_conforms_with_argmax_gating() {
    engine::conformance::check(
        |_| Synth::new(sounds(), Gating::Argmax { crossfade_s: 0.02 }, 16000.0),
        4,
    )
    .unwrap();
}

#[test]
fn synth_conforms_with_amplitude_gating_at_its_own_control_rate() {
    engine::conformance::check(
        |_| Synth::new(sounds(), Gating::Amplitude, 16000.0).with_control_rate(500.0),
        4,
    )
    .unwrap();
}
