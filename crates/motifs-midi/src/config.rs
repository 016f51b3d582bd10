//! The MIDI backend's `[backend]` table (`kind = "midi"`): typed parameters with their
//! defaults and ranges, every error located.
//!
//! | key | default | range |
//! |---|---|---|
//! | `tempo_bpm` | 120 | 20 ≤ tempo ≤ 300 beats a minute (written in the file; times are kept in seconds) |
//! | `ticks_per_beat` | 480 | 24 to 960 |
//! | `channel` | 1 | 1 to 16 |
//! | `control_rate_hz` | 100 | 1 ≤ rate ≤ 1000 Hz: how often the activity is read |
//! | `min_note_s` | 0.03 | 0 ≤ s ≤ 1: in a recording, notes struck this close are one strike (a chord struck by hand), and shorter segments are flicker, merged |
//! | `wav` | true | also render `teacher.wav`/`learner.wav` through the sound backend's synthesiser |
//! | `sample_rate_hz` | 22050 | 8000 to 96000 Hz, of the WAV files |
//! | `waveform` | `"triangle"` | `"sine"`, `"triangle"`, `"square"`, `"saw"`, of the WAV files |
//! | `[[backend.motifs]]` | — | one per motif: `notes` (1 to 16 MIDI note numbers, 0–127, all different), `velocity` (1–127, default 96), `program` (General MIDI program 0–127, default 0: piano), `name` |

use engine::Spanned;
use engine::config::{BackendTable, Result};
use motifs_audio::Waveform;
use serde::Deserialize;

/// The validated MIDI backend.
#[derive(Debug, Clone, PartialEq)]
pub struct MidiConfig {
    /// One note or chord per motif, motif 1 first.
    pub motifs: Vec<MidiMotif>,
    /// Tempo written in the file, beats a minute.
    pub tempo_bpm: f64,
    /// The file's time resolution.
    pub ticks_per_beat: u16,
    /// MIDI channel, 0-based as in the file (the table's `channel = 1` is 0).
    pub channel: u8,
    /// How often the activity is read, Hz.
    pub control_rate_hz: f64,
    /// In a recording, notes struck this close are one strike, and shorter segments are
    /// flicker, merged into a neighbour, s.
    pub min_note_s: f64,
    /// Render WAV files too.
    pub wav: bool,
    /// The WAV files' sample rate, Hz.
    pub sample_rate_hz: f64,
    /// The WAV files' waveform.
    pub waveform: Waveform,
}

/// One motif: a note or a chord.
#[derive(Debug, Clone, PartialEq)]
pub struct MidiMotif {
    /// MIDI note numbers (60 = middle C), ascending, all different.
    pub notes: Vec<u8>,
    /// Note-on velocity.
    pub velocity: u8,
    /// General MIDI program (instrument).
    pub program: u8,
    /// A name for pictures (default: the notes' names).
    pub name: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMidi {
    #[allow(dead_code)]
    kind: String,
    tempo_bpm: Option<Spanned<f64>>,
    ticks_per_beat: Option<Spanned<i64>>,
    channel: Option<Spanned<i64>>,
    control_rate_hz: Option<Spanned<f64>>,
    min_note_s: Option<Spanned<f64>>,
    wav: Option<bool>,
    sample_rate_hz: Option<Spanned<f64>>,
    waveform: Option<Spanned<String>>,
    motifs: Option<Spanned<Vec<Spanned<RawMotif>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotif {
    notes: Spanned<Vec<Spanned<i64>>>,
    velocity: Option<Spanned<i64>>,
    program: Option<Spanned<i64>>,
    name: Option<String>,
}

const KEYS: &[&str] = &[
    "kind",
    "tempo_bpm",
    "ticks_per_beat",
    "channel",
    "control_rate_hz",
    "min_note_s",
    "wav",
    "sample_rate_hz",
    "waveform",
    "motifs",
];
const MOTIF_KEYS: &[&str] = &["notes", "velocity", "program", "name"];

/// The name of MIDI note `key` (60 → "C4").
///
/// ```
/// assert_eq!(motifs_midi::config::note_name(60), "C4");
/// assert_eq!(motifs_midi::config::note_name(69), "A4");
/// ```
pub fn note_name(key: u8) -> String {
    const NAMES: [&str; 12] = [
        "C", "C#", "D", "D#", "E", "F", "F#", "G", "G#", "A", "A#", "B",
    ];
    format!("{}{}", NAMES[key as usize % 12], i32::from(key) / 12 - 1)
}

impl MidiConfig {
    /// Read and check the `[backend]` table of a MIDI config.
    ///
    /// ```
    /// use engine::config::{BackendTable, Source};
    /// let text = "[backend]\nkind = \"midi\"\n[[backend.motifs]]\nnotes = [60, 64, 67]\n[[backend.motifs]]\nnotes = [62]\nvelocity = 200\n";
    /// let t = BackendTable { source: Source::new("m.toml".as_ref(), text), motifs: Some(2) };
    /// let e = motifs_midi::MidiConfig::parse(&t).unwrap_err();
    /// assert_eq!(e.to_string(), "m.toml:7:12: backend.motifs[1].velocity: 200 is out of range: allowed 1 to 127");
    /// ```
    ///
    /// # Errors
    /// A key of another kind, a value out of range, two motifs of the same notes.
    pub fn parse(table: &BackendTable<'_>) -> Result<Self> {
        table.allow_keys("backend", KEYS, "a MIDI key")?;
        table.allow_keys("backend.motifs", MOTIF_KEYS, "a MIDI motif key")?;
        let raw = table.deserialize::<RawMidi>()?;
        let (src, b) = (table.source, raw.get_ref());
        let list = table.motif_table(&b.motifs, raw.span(), "MIDI")?;
        let mut motifs: Vec<MidiMotif> = Vec::with_capacity(list.len());
        for (j, m) in list.iter().enumerate() {
            let (m, key) = (m.get_ref(), format!("backend.motifs[{j}]"));
            let mut notes: Vec<u8> = src
                .integers(&format!("{key}.notes"), &m.notes, 1..=16, 0..=127)?
                .into_iter()
                .map(|v| v as u8)
                .collect();
            notes.sort_unstable();
            if notes.windows(2).any(|w| w[0] == w[1]) {
                return src.error(
                    m.notes.span(),
                    format!("{key}.notes"),
                    "a note is given twice: each note of a chord once",
                );
            }
            if let Some(k) = motifs.iter().position(|o| o.notes == notes) {
                return src.error(
                    m.notes.span(),
                    format!("{key}.notes"),
                    format!(
                        "the notes of motif {}: motifs must differ to be told apart",
                        k + 1
                    ),
                );
            }
            let name = m.name.clone().unwrap_or_else(|| {
                let names: Vec<String> = notes.iter().map(|&n| note_name(n)).collect();
                names.join("+")
            });
            motifs.push(MidiMotif {
                velocity: src.integer(&format!("{key}.velocity"), &m.velocity, 96, 1..=127)? as u8,
                program: src.integer(&format!("{key}.program"), &m.program, 0, 0..=127)? as u8,
                notes,
                name,
            });
        }
        let waveform = match src.choice(
            "backend.waveform",
            &b.waveform,
            &["triangle", "sine", "square", "saw"],
            "waveform",
            raw.span(),
        )? {
            "sine" => Waveform::Sine,
            "square" => Waveform::Square,
            "saw" => Waveform::Saw,
            _ => Waveform::Triangle,
        };
        Ok(Self {
            motifs,
            tempo_bpm: src.scalar(
                "backend.tempo_bpm",
                &b.tempo_bpm,
                120.0,
                |v| (20.0..=300.0).contains(&v),
                "20 ≤ tempo ≤ 300 beats a minute",
            )?,
            ticks_per_beat: src.integer(
                "backend.ticks_per_beat",
                &b.ticks_per_beat,
                480,
                24..=960,
            )? as u16,
            channel: (src.integer("backend.channel", &b.channel, 1, 1..=16)? - 1) as u8,
            control_rate_hz: src.scalar(
                "backend.control_rate_hz",
                &b.control_rate_hz,
                100.0,
                |v| (1.0..=1000.0).contains(&v),
                "1 ≤ rate ≤ 1000 Hz",
            )?,
            min_note_s: src.scalar(
                "backend.min_note_s",
                &b.min_note_s,
                0.03,
                |v| (0.0..=1.0).contains(&v),
                "0 ≤ s ≤ 1",
            )?,
            wav: b.wav.unwrap_or(true),
            sample_rate_hz: src.scalar(
                "backend.sample_rate_hz",
                &b.sample_rate_hz,
                22050.0,
                |v| (8000.0..=96000.0).contains(&v),
                "8000 ≤ rate ≤ 96000 Hz",
            )?,
            waveform,
        })
    }
}
