//! A MIDI file back to its motifs: which motif's notes sound when, segmented, and the cycle
//! and durations the engine reads from the segments.
//!
//! Between any two note events the notes sounding are a set; it is the motif whose notes it
//! is, or failing that the one motif it shares most notes with, when they share more than
//! half of their notes together (Jaccard similarity > ½: a four-note chord with a note missed
//! is still its motif; C major and A minor, which share two of four notes, are told apart, and
//! a set as close to two motifs is neither). A rest (nothing sounding) belongs
//! to the motif before it, so a motif lasts from its onset to the next motif's, as a WLC
//! neuron is on from one switch to the next. Stretches shorter than `min_note_s` are flicker
//! at a hand-over (a chord's notes struck a little apart) and merged into a neighbour; notes
//! that match no motif for 0.1 s or more are refused.

use crate::config::{MidiConfig, note_name};
use crate::smf::Note;
use engine::plugin::{Recognised, Segment};
use std::path::Path;

/// Notes matching no motif for this long are another sound, s.
const UNKNOWN_S: f64 = 0.1;

/// Read the MIDI file `file` into what the learner learns from.
///
/// # Errors
/// As [`crate::smf::read`]; notes that match no motif; a take that does not show every motif
/// and two cycles of them; each naming the file.
pub fn recognise(file: &Path, cfg: &MidiConfig) -> Result<Recognised, String> {
    let name = file.display();
    let bytes = std::fs::read(file).map_err(|e| format!("cannot read {name}: {e}"))?;
    let read = crate::smf::read(&bytes).map_err(|e| format!("{name}: {e}"))?;
    let segments = segments(&read.notes, cfg).map_err(|e| format!("{name}: {e}"))?;
    let picture = crate::roll::seen_svg(&read.notes, &segments, cfg);
    let heard = Recognised::of_segments(file, segments, cfg.motifs.len())
        .map_err(|e| format!("{name}: {e}"))?;
    Ok(heard
        .why(format!(
            "a MIDI file (type {}, {} track(s), {} tempo event(s)): the notes sounding matched to each motif's notes, each motif from its onset to the next's; a WLC teacher is calibrated to the order and durations",
            read.format, read.tracks, read.tempo_changes
        ))
        .picture(picture, Some(SEEN_CAPTION.into())))
}

/// The report's caption of what was recognised in a MIDI file.
const SEEN_CAPTION: &str = "What was recognised in the MIDI file: its notes as a piano roll (pitch against time), each coloured by the motif it was matched to (grey: matched to none), and the segmentation into motifs as a stripe underneath, coloured as the legend's motifs. Where the take was read as a rhythm, two panels under it: each cycle's period (red: cycles set aside, listed in `summary.json`'s `recording.rhythm.set_aside`) and each motif's on-times over the cycles kept with its median (dashed).";

/// The motif whose notes `sounding` are (see the module docs); `None` for no motif.
///
/// ```
/// let cfg = motifs_midi::MidiConfig::example(&[&[60, 64, 67], &[57, 60, 64], &[55, 59, 62, 65]]);
/// use motifs_midi::recognise::motif_of;
/// assert_eq!(motif_of(&[60, 64, 67], &cfg), Some(0));
/// assert_eq!(motif_of(&[59, 62, 65], &cfg), Some(2)); // G7 without its root
/// assert_eq!(motif_of(&[60, 64], &cfg), None); // as much C major as A minor
/// assert_eq!(motif_of(&[50, 53, 57], &cfg), None); // D minor
/// ```
pub fn motif_of(sounding: &[u8], cfg: &MidiConfig) -> Option<usize> {
    let score = |notes: &[u8]| {
        let shared = sounding.iter().filter(|k| notes.contains(k)).count();
        shared as f64 / (sounding.len() + notes.len() - shared) as f64
    };
    let scores: Vec<f64> = cfg.motifs.iter().map(|m| score(&m.notes)).collect();
    let best = scores.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mut at_best = (0..scores.len()).filter(|&j| scores[j] == best);
    match (at_best.next(), at_best.next()) {
        (Some(j), None) if best > 0.5 => Some(j),
        _ => None, // too little in common, or as much with two motifs: no motif
    }
}

/// The segments of a file's notes.
///
/// # Errors
/// Notes matching no motif for 0.1 s or more.
pub fn segments(notes: &[Note], cfg: &MidiConfig) -> Result<Vec<Segment>, String> {
    // A sweep over the note events (offs before ons at one instant): the notes sounding
    // between two instants are the keys with a note on.
    let mut events: Vec<(f64, bool, u8)> = notes
        .iter()
        .filter(|n| n.end_s > n.start_s)
        .flat_map(|n| [(n.start_s, true, n.key), (n.end_s, false, n.key)])
        .collect();
    events.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let mut on = [0u32; 128];
    let mut runs: Vec<Segment> = Vec::new();
    for (k, &(t, starts, key)) in events.iter().enumerate() {
        let slot = &mut on[usize::from(key & 0x7f)];
        *slot = if starts {
            *slot + 1
        } else {
            slot.saturating_sub(1)
        };
        let Some(&(next, _, _)) = events.get(k + 1) else {
            break;
        };
        if next <= t {
            continue;
        }
        let (a, b) = (t, next);
        let sounding: Vec<u8> = (0..128u8).filter(|&k| on[usize::from(k)] > 0).collect();
        let motif = if sounding.is_empty() {
            None
        } else {
            let m = motif_of(&sounding, cfg);
            if m.is_none() && b - a >= UNKNOWN_S {
                let names: Vec<String> = sounding.iter().map(|&k| note_name(k)).collect();
                return Err(format!(
                    "the notes {} ({}) sounding from {a:.3} s to {b:.3} s match none of the {} motifs: a motif missing from [[backend.motifs]], or another part? (each motif's notes must be listed)",
                    names.join(", "),
                    sounding
                        .iter()
                        .map(u8::to_string)
                        .collect::<Vec<_>>()
                        .join(", "),
                    cfg.motifs.len()
                ));
            }
            m
        };
        match (runs.last_mut(), motif) {
            (Some(r), Some(m)) if r.motif == m => r.end_s = b,
            (Some(r), None) => r.end_s = b,
            (_, Some(m)) => runs.push(Segment {
                motif: m,
                start_s: a,
                end_s: b,
            }),
            (None, None) => {}
        }
    }
    // Flicker merged into the stretch before it, then equal neighbours fused.
    let mut out: Vec<Segment> = Vec::with_capacity(runs.len());
    for s in runs {
        match out.last_mut() {
            Some(prev) if s.end_s - s.start_s < cfg.min_note_s || prev.motif == s.motif => {
                prev.end_s = s.end_s;
            }
            _ => out.push(s),
        }
    }
    Ok(out)
}
