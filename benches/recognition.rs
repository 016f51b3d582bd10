//! Recognition speed: a 10-minute 44.1 kHz recording of six clip motifs recognised by templates
//! (`motifs_audio::templates::recognise`), and a one-hour robot path at 10 Hz recognised into
//! the flower's motifs (`motifs_robot::recognise::recognise`, reading the CSV included).
//! `cargo bench --bench recognition`.

use criterion::{Criterion, criterion_group, criterion_main};
use engine::config::{BackendTable, Source};
use motifs_audio::Sound;
use motifs_robot::RobotConfig;
use std::hint::black_box;

const RATE: f64 = 44100.0;

/// Six 0.3 s clips of distinct spectra: tones, chirps and filtered noise.
fn clips() -> Vec<Vec<f32>> {
    let len = (0.3 * RATE) as usize;
    let mut seed = 1u64;
    let mut noise = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed as f64 / u64::MAX as f64) * 2.0 - 1.0
    };
    (0..6)
        .map(|m| {
            let mut low = 0.0;
            (0..len)
                .map(|i| {
                    let t = i as f64 / RATE;
                    let v = match m {
                        0 => (std::f64::consts::TAU * 300.0 * t).sin(),
                        1 => (std::f64::consts::TAU * (500.0 + 3000.0 * t) * t).sin(),
                        2 => (std::f64::consts::TAU * 1800.0 * t).sin() * (t * 20.0).sin(),
                        3 => {
                            low += 0.05 * (noise() - low);
                            4.0 * low
                        }
                        4 => noise() * 0.5,
                        _ => (std::f64::consts::TAU * 2500.0 * t).sin().signum() * 0.3,
                    };
                    (0.5 * v) as f32
                })
                .collect()
        })
        .collect()
}

fn recording(clips: &[Vec<f32>], seconds: f64) -> Vec<f32> {
    let order = [0, 3, 1, 5, 2, 4];
    let durations = [0.8, 0.5, 1.0, 0.6, 0.9, 0.7];
    let mut out = Vec::with_capacity((seconds * RATE) as usize);
    'fill: loop {
        for &m in &order {
            let n = (durations[m] * RATE) as usize;
            for i in 0..n {
                out.push(clips[m][i % clips[m].len()]);
                if out.len() as f64 >= seconds * RATE {
                    break 'fill;
                }
            }
        }
    }
    out
}

fn audio(c: &mut Criterion) {
    let clips = clips();
    let sounds: Vec<Sound> = clips
        .iter()
        .map(|s| Sound::Clip {
            samples: s.clone(),
            sample_rate: RATE,
            looped: true,
            stretch_s: 0.0,
        })
        .collect();
    let rec = recording(&clips, 600.0);
    let mut g = c.benchmark_group("recognise");
    g.sample_size(10);
    g.bench_function("templates_10_min_44k1", |b| {
        b.iter(|| {
            let segs = motifs_audio::templates::recognise(black_box(&rec), RATE, &sounds).unwrap();
            assert!(segs.len() > 600);
            segs
        })
    });
    g.finish();
}

/// The flower's motif table and a one-hour path through its schedule at 10 Hz with 1 cm noise.
fn path(c: &mut Criterion) {
    let mut table = String::from("kind = \"robot\"\ncamera_noise_m = 0.01\n");
    for (kind, turn) in [
        ("straight", ""),
        ("straight", ""),
        ("left", "radius_m = 0.17\n"),
        ("left", "radius_m = 0.17\n"),
        ("right", "radius_m = 0.17\n"),
        ("right", "radius_m = 0.17\n"),
    ] {
        table.push_str(&format!(
            "[[motifs]]\nkind = \"{kind}\"\nspeed_mps = 0.1\n{turn}"
        ));
    }
    let text = table.replace("[[motifs]]", "[[backend.motifs]]");
    let text = format!("[backend]\n{text}");
    let cfg = RobotConfig::parse(&BackendTable {
        source: Source::new("bench.toml".as_ref(), &text),
        motifs: Some(6),
    })
    .unwrap();
    let order = [0usize, 2, 5, 3, 1, 4];
    let durations = [7.0, 7.1, 4.1, 4.1, 9.4, 11.0];
    let (v, r) = (0.1, 0.17);
    let turn = [0.0, 0.0, v / r, v / r, -v / r, -v / r];
    // The schedule's switch times, then the exact unicycle pose (arc by arc) every 0.1 s.
    let mut schedule = Vec::new();
    let mut t = 0.0;
    while t < 3600.0 {
        for &m in &order {
            schedule.push((t, m));
            t += durations[m];
        }
    }
    let mut seed = 7u64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut gauss = move || {
        let (a, b) = (uniform().max(1e-300), uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    let (mut x, mut y, mut th) = (2.0f64, 2.0f64, 0.0f64);
    let mut csv = String::from("t,x,y\n");
    let mut k = 0usize;
    for (i, &(start, m)) in schedule.iter().enumerate() {
        let stop = schedule.get(i + 1).map_or(t, |s| s.0);
        while (k as f64) * 0.1 < stop && k < 36_000 {
            let dt = k as f64 * 0.1 - start;
            let w = turn[m];
            let (px, py) = if w == 0.0 {
                (x + v * dt * th.cos(), y + v * dt * th.sin())
            } else {
                (
                    x + v / w * ((th + w * dt).sin() - th.sin()),
                    y - v / w * ((th + w * dt).cos() - th.cos()),
                )
            };
            csv.push_str(&format!(
                "{:.1},{:.5},{:.5}\n",
                k as f64 * 0.1,
                px + 0.01 * gauss(),
                py + 0.01 * gauss()
            ));
            k += 1;
        }
        let dt = stop - start;
        let w = turn[m];
        if w == 0.0 {
            (x, y) = (x + v * dt * th.cos(), y + v * dt * th.sin());
        } else {
            x += v / w * ((th + w * dt).sin() - th.sin());
            y -= v / w * ((th + w * dt).cos() - th.cos());
            th += w * dt;
        }
    }
    let file = std::env::temp_dir().join(format!("mimic-bench-path-{}.csv", std::process::id()));
    std::fs::write(&file, csv).unwrap();
    let mut g = c.benchmark_group("recognise");
    g.sample_size(10);
    g.bench_function("path_1_hour_10hz", |b| {
        b.iter(|| motifs_robot::recognise::recognise(black_box(&file), &cfg).unwrap())
    });
    g.finish();
    let _ = std::fs::remove_file(&file);
}

criterion_group!(benches, audio, path);
criterion_main!(benches);
