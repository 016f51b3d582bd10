//! Audio render speed: seconds of audio per second of wall time. `cargo bench --bench audio`.
//! The activity is precomputed, so this times the synthesiser alone.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use motifs_audio::{Gating, Sound, Synth, Waveform};
use std::hint::black_box;
use wlc::{Couplings, Motifs, Network, Pathway, Solver, Tolerances, initial_state};

const SECONDS: f64 = 10.0;

fn activity() -> Vec<Vec<f64>> {
    let net = Network::new(
        Pathway::from_order(&[1, 4, 2, 6, 3, 5]).unwrap(),
        Couplings::teacher(vec![0.6, 0.3, 0.5, 0.3, 0.75, 0.5]).unwrap(),
        1e-4,
    )
    .unwrap();
    let mut solver =
        Solver::new(net, 0.0, &initial_state(6, 0, 1e-4), Tolerances::default()).unwrap();
    let mut x = vec![0.0; 6];
    (0..(SECONDS * 1000.0) as usize)
        .map(|k| {
            solver.sample(k as f64 * 0.001 / 0.02, &mut x).unwrap();
            x.clone()
        })
        .collect()
}

fn render(c: &mut Criterion) {
    let xs = activity();
    let hz = [261.63, 329.63, 392.0, 440.0, 523.25, 587.33];
    let mut g = c.benchmark_group("render_10s_audio_44k1");
    g.throughput(Throughput::Elements((SECONDS * 44100.0) as u64));
    g.sample_size(20);
    for (name, wave, gating) in [
        (
            "triangle_argmax",
            Waveform::Triangle,
            Gating::Argmax { crossfade_s: 0.03 },
        ),
        ("triangle_amplitude", Waveform::Triangle, Gating::Amplitude),
        (
            "sine_argmax",
            Waveform::Sine,
            Gating::Argmax { crossfade_s: 0.03 },
        ),
    ] {
        let sounds: Vec<Sound> = hz.iter().map(|&f| Sound::tone(f, wave, 22050.0)).collect();
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut synth = Synth::new(sounds.clone(), gating, 44100.0);
                for x in &xs {
                    synth.advance(x, 0.001);
                }
                black_box(synth.behaviour().len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);
