//! A MIDI file back to its motifs: which motif's notes are struck when, segmented, and the
//! cycle and durations the engine reads from the segments.
//!
//! The notes struck within `min_note_s` of one another are one strike (a chord's notes struck
//! by hand a little apart). A strike is the motif whose notes it strikes, or failing that the
//! one motif it shares more than half of their notes together with (Jaccard similarity > ½: a
//! four-note chord with a note missed is still its motif; C major and A minor, which share two
//! of four notes, are told apart, and a set as close to two motifs is neither); a strike of
//! only the notes that change (the others held) is the motif of what sounds after it. A motif
//! lasts from its strike to the next strike of another motif, as a WLC neuron is on from one
//! switch to the next: rests, notes held over into the next motif (legato) and repeated
//! strikes of the same chord do not move a boundary. A strike of no motif is a grace note,
//! unless what it sounds matches no motif for 0.1 s or more: then it is refused.

use crate::config::{MidiConfig, note_name};
use crate::smf::Note;
use engine::plugin::{Recognised, Segment};
use std::path::Path;

/// The largest MIDI file read, bytes (64 MiB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Notes matching no motif for this long are another sound, s.
const UNKNOWN_S: f64 = 0.1;

/// Read the MIDI file `file` into what the learner learns from.
///
/// # Errors
/// As [`crate::smf::read`]; notes that match no motif; a take that does not show every motif
/// and two cycles of them; each naming the file.
pub fn recognise(file: &Path, cfg: &MidiConfig) -> Result<Recognised, String> {
    let name = file.display();
    // A song is kilobytes, a long performance a few megabytes; parsed, a file takes several
    // times its size: past this it is not a performance to learn from.
    engine::input::check_file(file, MAX_FILE_BYTES)?;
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

/// The segments of a file's notes: one per strike of a motif's notes (see the module docs).
///
/// # Errors
/// Notes matching no motif for 0.1 s or more.
pub fn segments(notes: &[Note], cfg: &MidiConfig) -> Result<Vec<Segment>, String> {
    let mut notes: Vec<&Note> = notes.iter().filter(|n| n.end_s > n.start_s).collect();
    notes.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
    let window = cfg.min_note_s;
    let keys = |set: &mut Vec<u8>| {
        set.sort_unstable();
        set.dedup();
    };
    // The notes still on, kept as the strikes go by: what sounds at an instant is among them,
    // so a long file costs notes × notes held, not notes².
    let mut held: Vec<&Note> = Vec::new();
    let mut runs: Vec<Segment> = Vec::new();
    let mut k = 0;
    while k < notes.len() {
        // A strike: the onsets within `min_note_s` of its first (a chord struck by hand).
        let t0 = notes[k].start_s;
        let mut j = k;
        while j < notes.len() && notes[j].start_s - t0 <= window {
            j += 1;
        }
        let next = notes.get(j).map_or_else(
            || notes.iter().map(|n| n.end_s).fold(t0, f64::max),
            |n| n.start_s,
        );
        let mut struck: Vec<u8> = notes[k..j].iter().map(|n| n.key).collect();
        keys(&mut struck);
        // What was struck, else what sounds once the strike is done (a chord changed by
        // striking only the notes that change, the others held).
        let ta = (notes[j - 1].start_s + window).min(next - 1e-9).max(t0);
        held.extend(&notes[k..j]);
        held.retain(|n| n.end_s > ta);
        let mut after: Vec<u8> = held.iter().map(|n| n.key).collect();
        keys(&mut after);
        match motif_of(&struck, cfg).or_else(|| motif_of(&after, cfg)) {
            Some(m) if runs.last().is_some_and(|r| r.motif == m) => {}
            Some(m) => runs.push(Segment {
                motif: m,
                start_s: t0,
                end_s: next,
            }),
            None if next - t0 >= UNKNOWN_S
                && !after.is_empty()
                && motif_of(&after, cfg).is_none() =>
            {
                let names: Vec<String> = struck.iter().map(|&k| note_name(k)).collect();
                return Err(format!(
                    "the notes {} ({}) sounding from {t0:.3} s to {next:.3} s match none of the {} motifs: a motif missing from [[backend.motifs]], or another part? (each motif's notes must be listed)",
                    names.join(", "),
                    struck
                        .iter()
                        .map(u8::to_string)
                        .collect::<Vec<_>>()
                        .join(", "),
                    cfg.motifs.len()
                ));
            }
            None => {} // a grace note, or a note in passing: the motif before goes on
        }
        if let Some(r) = runs.last_mut() {
            r.end_s = next;
        }
        k = j;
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
