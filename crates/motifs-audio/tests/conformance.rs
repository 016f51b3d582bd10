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

/// The plug-in itself: its table, motif counts, reset through its files, its outputs, and
/// its WAV heard back as the teacher's cycle.
#[test]
fn audio_plugin_conforms() {
    let table = r#"[backend]
kind = "audio"
sample_rate_hz = 16000
control_rate_hz = 1000
[[backend.motifs]]
kind = "tone"
hz = 261.63
[[backend.motifs]]
kind = "tone"
hz = 329.63
waveform = "triangle"
[[backend.motifs]]
kind = "vowel"
f0_hz = 180.0
vowel = "a"
[[backend.motifs]]
kind = "tone"
hz = 523.25
"#;
    let scratch = std::env::temp_dir().join(format!("mimic-audio-suite-{}", std::process::id()));
    let report =
        engine::conformance::check_plugin(&motifs_audio::AudioPlugin, table, 4, &scratch).unwrap();
    print!("{report}");
    let _ = std::fs::remove_dir_all(&scratch);
}
