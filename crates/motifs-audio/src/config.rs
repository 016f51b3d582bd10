//! The sound backend's `[backend]` table (`kind = "audio"`): typed parameters with their
//! defaults and ranges, every error located.
//!
//! | key | default | range |
//! |---|---|---|
//! | `sample_rate_hz` | 44100 | 8000 ≤ rate ≤ 192000 Hz |
//! | `control_rate_hz` | 1000 | 1 ≤ rate ≤ 48000 Hz: how often the activity is read |
//! | `gating` | `"argmax"` | `"argmax"` (crossfaded) or `"amplitude"` (∝ x_j) |
//! | `crossfade_s` | 0.04 | 0 < crossfade ≤ 1 s |
//! | `wav_format` | `"pcm16"` | `"pcm16"` or `"float32"` |
//! | `[[backend.motifs]]` | — | one per motif: `tone`, `vowel`, `noise` or `clip` (see `configs/README.md`) |

use crate::synth::{DEFAULT_CONTROL_RATE_HZ, Gating, Sound, Waveform};
use crate::wav::SampleFormat;
use engine::config::{BackendTable, Result, Source};
use serde::Deserialize;
use toml::Spanned;

/// The lowest pitch a tone or vowel may have: the bottom of human hearing. Below it a tone is
/// felt, not heard, and no sound card or ear resolves its period within a motif.
pub const LOWEST_AUDIBLE_HZ: f64 = 20.0;

/// A clip whose loudest sample is at most this (−80 dBFS: a few steps of 16-bit audio) is
/// silence.
pub const SILENT_PEAK: f64 = 1e-4;

/// The validated sound backend.
#[derive(Debug, Clone, PartialEq)]
pub struct AudioConfig {
    /// One sound per motif, motif 1 first.
    pub sounds: Vec<Sound>,
    /// The motif kinds as written.
    pub motif_kinds: Vec<String>,
    /// Argmax with crossfade, or amplitude ∝ x_j.
    pub gating: Gating,
    /// Audio sample rate, Hz.
    pub sample_rate_hz: f64,
    /// How often the synthesiser reads the activity, Hz.
    pub control_rate_hz: f64,
    /// WAV sample format written.
    pub wav_format: SampleFormat,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAudio {
    #[allow(dead_code)]
    kind: String,
    sample_rate_hz: Option<Spanned<f64>>,
    control_rate_hz: Option<Spanned<f64>>,
    gating: Option<Spanned<String>>,
    crossfade_s: Option<Spanned<f64>>,
    wav_format: Option<Spanned<String>>,
    motifs: Option<Spanned<Vec<Spanned<RawMotif>>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotif {
    kind: Spanned<String>,
    hz: Option<Spanned<f64>>,
    waveform: Option<Spanned<String>>,
    harmonics: Option<Spanned<Vec<Spanned<f64>>>>,
    f0_hz: Option<Spanned<f64>>,
    vowel: Option<Spanned<String>>,
    formants: Option<Spanned<Vec<Spanned<[f64; 2]>>>>,
    decay_s: Option<Spanned<f64>>,
    path: Option<Spanned<String>>,
    stretch_s: Option<Spanned<f64>>,
}

const KEYS: &[&str] = &[
    "kind",
    "sample_rate_hz",
    "control_rate_hz",
    "gating",
    "crossfade_s",
    "wav_format",
    "motifs",
];
const MOTIF_KEYS: &[&str] = &[
    "kind",
    "hz",
    "waveform",
    "harmonics",
    "f0_hz",
    "vowel",
    "formants",
    "decay_s",
    "path",
    "stretch_s",
];

/// Peterson & Barney (1952) adult male formants F1, F2, F3 with 60–120 Hz bandwidths.
fn vowel_formants(vowel: &str) -> Option<Vec<(f64, f64)>> {
    Some(match vowel {
        "a" => vec![(730.0, 90.0), (1090.0, 110.0), (2440.0, 120.0)],
        "e" => vec![(530.0, 80.0), (1840.0, 100.0), (2480.0, 120.0)],
        "i" => vec![(270.0, 60.0), (2290.0, 100.0), (3010.0, 120.0)],
        "o" => vec![(570.0, 80.0), (840.0, 100.0), (2410.0, 120.0)],
        "u" => vec![(300.0, 60.0), (870.0, 100.0), (2240.0, 120.0)],
        _ => return None,
    })
}

impl AudioConfig {
    /// Read and check the `[backend]` table of an audio config (clips are read here, relative
    /// to the config's folder).
    ///
    /// ```
    /// use engine::config::{BackendTable, Source};
    /// let text = "[backend]\nkind = \"audio\"\n[[backend.motifs]]\nkind = \"tone\"\nhz = 440.0\n";
    /// let t = BackendTable { source: Source::new("a.toml".as_ref(), text), motifs: Some(1) };
    /// let cfg = motifs_audio::AudioConfig::parse(&t).unwrap();
    /// assert_eq!(cfg.sample_rate_hz, 44100.0);
    /// let bad = text.replace("hz = 440.0", "hz = 440.0\nspeed_mps = 0.1");
    /// let t = BackendTable { source: Source::new("a.toml".as_ref(), &bad), motifs: Some(1) };
    /// assert!(motifs_audio::AudioConfig::parse(&t).unwrap_err().to_string()
    ///     .starts_with("a.toml:6:1: backend.motifs[0].speed_mps: not an audio motif key"));
    /// ```
    ///
    /// # Errors
    /// A key of another kind, a value out of range, an unreadable clip.
    pub fn parse(table: &BackendTable<'_>) -> Result<Self> {
        table.allow_keys("backend", KEYS, "an audio key")?;
        table.allow_keys("backend.motifs", MOTIF_KEYS, "an audio motif key")?;
        let raw = table.deserialize::<RawAudio>()?;
        let src = table.source;
        let b = raw.get_ref();
        let rate = src.scalar(
            "backend.sample_rate_hz",
            &b.sample_rate_hz,
            44100.0,
            |v| (8000.0..=192000.0).contains(&v),
            "8000 ≤ rate ≤ 192000 Hz",
        )?;
        let control_rate_hz = src.scalar(
            "backend.control_rate_hz",
            &b.control_rate_hz,
            DEFAULT_CONTROL_RATE_HZ,
            |v| (1.0..=48000.0).contains(&v),
            "1 ≤ rate ≤ 48000 Hz",
        )?;
        let crossfade = src.scalar(
            "backend.crossfade_s",
            &b.crossfade_s,
            0.04,
            |v| v > 0.0 && v <= 1.0,
            "0 < crossfade ≤ 1 s",
        )?;
        let gating = match src.choice(
            "backend.gating",
            &b.gating,
            &["argmax", "amplitude"],
            "gating",
            raw.span(),
        )? {
            "amplitude" => Gating::Amplitude,
            _ => Gating::Argmax {
                crossfade_s: crossfade,
            },
        };
        let wav_format = match src.choice(
            "backend.wav_format",
            &b.wav_format,
            &["pcm16", "float32"],
            "format",
            raw.span(),
        )? {
            "float32" => SampleFormat::Float32,
            _ => SampleFormat::Pcm16,
        };
        let list = table.motif_table(&b.motifs, raw.span(), "audio")?;
        let mut sounds = Vec::with_capacity(list.len());
        let mut kinds = Vec::with_capacity(list.len());
        for (j, m) in list.iter().enumerate() {
            sounds.push(sound(&src, j, m, 0.5 * rate)?);
            kinds.push(m.get_ref().kind.get_ref().clone());
        }
        Ok(Self {
            sounds,
            motif_kinds: kinds,
            gating,
            sample_rate_hz: rate,
            control_rate_hz,
            wav_format,
        })
    }
}

fn sound(src: &Source<'_>, j: usize, m: &Spanned<RawMotif>, nyquist: f64) -> Result<Sound> {
    let raw = m.get_ref();
    let key = format!("backend.motifs[{j}]");
    let need = |v: &Option<Spanned<f64>>, name: &str| -> Result<f64> {
        match v {
            Some(x) => {
                let val = *x.get_ref();
                if (LOWEST_AUDIBLE_HZ..nyquist).contains(&val) {
                    Ok(val)
                } else {
                    src.error(
                        x.span(),
                        format!("{key}.{name}"),
                        format!(
                            "{} is out of range: allowed {LOWEST_AUDIBLE_HZ} ≤ Hz < {nyquist} (audible, and below half the sample rate)",
                            // As written, unless that takes hundreds of digits (5e-324).
                            if (1e-6..1e15).contains(&val.abs()) {
                                val.to_string()
                            } else {
                                engine::output::number(val)
                            }
                        ),
                    )
                }
            }
            None => src.error(m.span(), format!("{key}.{name}"), "missing"),
        }
    };
    let takes: &[&str] = match raw.kind.get_ref().as_str() {
        "tone" => &["hz", "waveform", "harmonics"],
        "vowel" => &["f0_hz", "vowel", "formants"],
        "noise" => &["decay_s"],
        "clip" => &["path", "stretch_s"],
        _ => &[],
    };
    let given = [
        ("hz", raw.hz.as_ref().map(Spanned::span)),
        ("waveform", raw.waveform.as_ref().map(Spanned::span)),
        ("harmonics", raw.harmonics.as_ref().map(Spanned::span)),
        ("f0_hz", raw.f0_hz.as_ref().map(Spanned::span)),
        ("vowel", raw.vowel.as_ref().map(Spanned::span)),
        ("formants", raw.formants.as_ref().map(Spanned::span)),
        ("decay_s", raw.decay_s.as_ref().map(Spanned::span)),
        ("path", raw.path.as_ref().map(Spanned::span)),
        ("stretch_s", raw.stretch_s.as_ref().map(Spanned::span)),
    ];
    if !takes.is_empty() {
        for (name, span) in given.iter().cloned() {
            if let Some(span) = span
                && !takes.contains(&name)
            {
                return src.error(
                    span,
                    format!("{key}.{name}"),
                    format!(
                        "means nothing for a {:?} motif: it takes {}",
                        raw.kind.get_ref(),
                        takes.join(", ")
                    ),
                );
            }
        }
    }
    for (a, b) in [("waveform", "harmonics"), ("vowel", "formants")] {
        let span_of = |n: &str| given.iter().find(|g| g.0 == n).and_then(|g| g.1.clone());
        if let (Some(_), Some(span)) = (span_of(a), span_of(b)) {
            return src.error(
                span,
                format!("{key}.{b}"),
                format!("give {a} or {b}, not both"),
            );
        }
    }
    Ok(match raw.kind.get_ref().as_str() {
        "tone" => {
            let hz = need(&raw.hz, "hz")?;
            match &raw.harmonics {
                Some(h) => {
                    let partials: Vec<f64> = h.get_ref().iter().map(|v| *v.get_ref()).collect();
                    let audible = partials.iter().all(|a| a.is_finite() && *a >= 0.0)
                        && partials.iter().any(|a| *a > 0.0)
                        && partials.iter().all(|a| *a <= 1e6);
                    if !audible {
                        return src.error(
                            h.span(),
                            format!("{key}.harmonics"),
                            format!("{partials:?} cannot sound: allowed amplitudes 0 ≤ a ≤ 1e6, at least one > 0, fundamental first"),
                        );
                    }
                    Sound::Tone { hz, partials }
                }
                None => {
                    let waveform = match src.choice(
                        &format!("{key}.waveform"),
                        &raw.waveform,
                        &["sine", "square", "saw", "triangle"],
                        "waveform",
                        m.span(),
                    )? {
                        "square" => Waveform::Square,
                        "saw" => Waveform::Saw,
                        "triangle" => Waveform::Triangle,
                        _ => Waveform::Sine,
                    };
                    Sound::tone(hz, waveform, nyquist)
                }
            }
        }
        "vowel" => {
            let f0_hz = need(&raw.f0_hz, "f0_hz")?;
            let formants = match (&raw.formants, &raw.vowel) {
                (Some(f), _) => {
                    let formants: Vec<(f64, f64)> = f
                        .get_ref()
                        .iter()
                        .map(|p| (p.get_ref()[0], p.get_ref()[1]))
                        .collect();
                    let ok = !formants.is_empty()
                        && formants
                            .iter()
                            .all(|&(c, b)| c > 0.0 && c < nyquist && b > 0.0 && b.is_finite());
                    if !ok {
                        return src.error(
                            f.span(),
                            format!("{key}.formants"),
                            format!("{formants:?} cannot sound: allowed at least one [centre_hz, bandwidth_hz] with 0 < centre < {nyquist} and bandwidth > 0"),
                        );
                    }
                    formants
                }
                (None, Some(v)) => match vowel_formants(v.get_ref()) {
                    Some(f) => f,
                    None => {
                        return src.error(
                            v.span(),
                            format!("{key}.vowel"),
                            format!(
                                "{:?} is not a vowel: allowed a, e, i, o, u (or give formants = [[hz, bandwidth], …])",
                                v.get_ref()
                            ),
                        );
                    }
                },
                (None, None) => {
                    return src.error(
                        m.span(),
                        format!("{key}.vowel"),
                        "missing: give vowel = \"a\" … or formants = [[hz, bandwidth], …]",
                    );
                }
            };
            Sound::Vowel { f0_hz, formants }
        }
        "noise" => Sound::Noise {
            decay_s: src.scalar(
                &format!("{key}.decay_s"),
                &raw.decay_s,
                0.0,
                |v| (0.0..=10.0).contains(&v),
                "0 ≤ decay ≤ 10 s (0: steady)",
            )?,
        },
        "clip" => {
            let Some(p) = &raw.path else {
                return src.error(
                    m.span(),
                    format!("{key}.path"),
                    "missing: the WAV file the motif plays",
                );
            };
            let audio = match crate::wav::read(&src.resolve(p.get_ref())) {
                Ok(a) => a,
                Err(e) => return src.error(p.span(), format!("{key}.path"), e.to_string()),
            };
            let rate = audio.sample_rate;
            let samples = audio.into_mono();
            if samples.is_empty() || rate == 0 || samples.iter().any(|v| !v.is_finite()) {
                return src.error(
                    p.span(),
                    format!("{key}.path"),
                    format!(
                        "{}: cannot sound: {} samples at {} Hz{}: allowed a clip with samples, a rate > 0 and finite values",
                        p.get_ref(),
                        samples.len(),
                        rate,
                        if samples.iter().any(|v| !v.is_finite()) { ", some not finite" } else { "" }
                    ),
                );
            }
            let peak = samples.iter().fold(0.0f32, |m, v| m.max(v.abs()));
            if f64::from(peak) <= SILENT_PEAK {
                return src.error(
                    p.span(),
                    format!("{key}.path"),
                    format!(
                        "{}: is silent (peak {:.1} dBFS, at most {} dBFS): a motif no one can hear cannot be told from the others; allowed a clip that sounds",
                        p.get_ref(),
                        20.0 * f64::from(peak).max(1e-12).log10(),
                        20.0 * SILENT_PEAK.log10()
                    ),
                );
            }
            let stretch_s = raw.stretch_s.as_ref().map(|s| *s.get_ref());
            if let Some(s) = stretch_s.filter(|s| !(*s > 0.0 && s.is_finite())) {
                return src.error(
                    m.span(),
                    format!("{key}.stretch_s"),
                    format!("{s} is out of range: allowed a duration > 0 s"),
                );
            }
            Sound::Clip {
                samples,
                sample_rate: rate as f64,
                looped: stretch_s.is_none(),
                stretch_s: stretch_s.unwrap_or(1.0),
            }
        }
        "straight" | "left" | "right" | "spin" => {
            return src.error(
                raw.kind.span(),
                format!("{key}.kind"),
                format!(
                    "{:?} is a robot motif: allowed for audio tone, vowel, noise, clip",
                    raw.kind.get_ref()
                ),
            );
        }
        other => {
            return src.error(
                raw.kind.span(),
                format!("{key}.kind"),
                format!("{other:?} is not a sound: allowed tone, vowel, noise, clip"),
            );
        }
    })
}
