//! Standard MIDI Files: a performance written as a type 0 file, and any type 0 or 1 file read
//! back into the notes it sounds, in seconds (tempo changes, running status, note-on at
//! velocity 0 as note-off, SMPTE time).

use crate::config::MidiConfig;
use crate::device::Played;
use midly::num::{u4, u7, u15, u24, u28};
use midly::{Format, Header, MetaMessage, MidiMessage, Smf, Timing, TrackEvent, TrackEventKind};

/// A file's default tempo, µs a beat (120 beats a minute), until its first tempo event.
const DEFAULT_TEMPO_US: f64 = 500_000.0;

/// `played` as a type 0 Standard MIDI File: the tempo, then for each stretch its program
/// (when it changes) and its notes on, and off where the next begins.
///
/// ```
/// use motifs_midi::{Played, smf};
/// let cfg = motifs_midi::MidiConfig::example(&[&[60], &[64, 67]]);
/// let played = [Played { motif: 0, start_s: 0.0, end_s: 0.5 }, Played { motif: 1, start_s: 0.5, end_s: 1.0 }];
/// let bytes = smf::write(&played, &cfg).unwrap();
/// let notes = smf::read(&bytes).unwrap().notes;
/// assert_eq!(notes.len(), 3);
/// assert!((notes[2].start_s - 0.5).abs() < 1e-3 && (notes[2].end_s - 1.0).abs() < 1e-3);
/// ```
///
/// # Errors
/// The encoder's (a file past the format's limits), in words.
pub fn write(played: &[Played], cfg: &MidiConfig) -> Result<Vec<u8>, String> {
    let ticks_per_s = f64::from(cfg.ticks_per_beat) * cfg.tempo_bpm / 60.0;
    let tick = |t: f64| (t.max(0.0) * ticks_per_s).round() as u64;
    let channel = u4::new(cfg.channel);
    let midi = |message| TrackEventKind::Midi { channel, message };
    // (tick, event) in time order; at one tick, notes off before notes on.
    let mut events: Vec<(u64, TrackEventKind<'static>)> = vec![(
        0,
        TrackEventKind::Meta(MetaMessage::Tempo(u24::new(
            (60e6 / cfg.tempo_bpm).round() as u32
        ))),
    )];
    let mut program = None;
    for p in played {
        let m = &cfg.motifs[p.motif];
        let (on, off) = (tick(p.start_s), tick(p.end_s));
        if off <= on {
            continue; // shorter than a tick: a note on and off at once would hang
        }
        if program != Some(m.program) {
            events.push((
                on,
                midi(MidiMessage::ProgramChange {
                    program: u7::new(m.program),
                }),
            ));
            program = Some(m.program);
        }
        for &key in &m.notes {
            let key = u7::new(key);
            events.push((
                on,
                midi(MidiMessage::NoteOn {
                    key,
                    vel: u7::new(m.velocity),
                }),
            ));
            events.push((
                off,
                midi(MidiMessage::NoteOff {
                    key,
                    vel: u7::new(64),
                }),
            ));
        }
    }
    let is_off = |k: &TrackEventKind| {
        matches!(
            k,
            TrackEventKind::Midi {
                message: MidiMessage::NoteOff { .. },
                ..
            }
        )
    };
    // Stable: each stretch's program before its notes.
    events.sort_by_key(|(t, k)| (*t, !is_off(k)));
    let end = events.last().map_or(0, |e| e.0);
    events.push((end, TrackEventKind::Meta(MetaMessage::EndOfTrack)));
    let mut now = 0;
    let track: Vec<TrackEvent> = events
        .into_iter()
        .map(|(t, kind)| {
            let delta = u28::new((t - now) as u32);
            now = t;
            TrackEvent { delta, kind }
        })
        .collect();
    let mut smf = Smf::new(Header::new(
        Format::SingleTrack,
        Timing::Metrical(u15::new(cfg.ticks_per_beat)),
    ));
    smf.tracks.push(track);
    let mut bytes = Vec::new();
    smf.write_std(&mut bytes).map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// One note of a file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Note {
    /// MIDI note number.
    pub key: u8,
    /// Channel, 0-based.
    pub channel: u8,
    /// Note-on velocity.
    pub velocity: u8,
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// What a file holds, in seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Notes {
    /// Every note, by start.
    pub notes: Vec<Note>,
    /// The file's format: 0 or 1.
    pub format: u8,
    /// Its tracks.
    pub tracks: usize,
    /// Tempo events in it.
    pub tempo_changes: usize,
}

/// Read a type 0 or 1 Standard MIDI File into its notes. A note still on at the end of its
/// track ends there; a note struck again while on ends where it is struck again.
///
/// # Errors
/// Bytes that are no Standard MIDI File, a type 2 file (independent patterns, no one time
/// line), a file without notes; in words.
pub fn read(bytes: &[u8]) -> Result<Notes, String> {
    let smf = Smf::parse(bytes).map_err(|e| format!("not a Standard MIDI File: {e}"))?;
    let format = match smf.header.format {
        Format::SingleTrack => 0,
        Format::Parallel => 1,
        Format::Sequential => {
            return Err("a type 2 MIDI file (independent sequences, no common time line): allowed type 0 or 1".into());
        }
    };
    // The tempo map, from every track (type 1 keeps it in the first, by convention).
    let mut tempos: Vec<(u64, f64)> = Vec::new();
    for track in &smf.tracks {
        let mut tick = 0u64;
        for e in track {
            tick += u64::from(e.delta.as_int());
            if let TrackEventKind::Meta(MetaMessage::Tempo(us)) = e.kind {
                tempos.push((tick, f64::from(us.as_int())));
            }
        }
    }
    tempos.sort_by_key(|t| t.0);
    let clock = Clock::new(smf.header.timing, &tempos);
    let mut notes = Vec::new();
    for track in &smf.tracks {
        let mut tick = 0u64;
        let mut open: Vec<(u8, u8, u8, u64)> = Vec::new(); // channel, key, velocity, tick on
        for e in track {
            tick += u64::from(e.delta.as_int());
            let TrackEventKind::Midi { channel, message } = e.kind else {
                continue;
            };
            let (channel, (key, on)) = match message {
                MidiMessage::NoteOn { key, vel } => {
                    (channel.as_int(), (key.as_int(), vel.as_int()))
                }
                MidiMessage::NoteOff { key, .. } => (channel.as_int(), (key.as_int(), 0)),
                _ => continue,
            };
            if let Some(k) = open.iter().position(|o| o.0 == channel && o.1 == key) {
                let (_, _, velocity, from) = open.remove(k);
                notes.push(clock.note(channel, key, velocity, from, tick));
            }
            if on > 0 {
                open.push((channel, key, on, tick));
            }
        }
        for (channel, key, velocity, from) in open {
            notes.push(clock.note(channel, key, velocity, from, tick));
        }
    }
    if notes.is_empty() {
        return Err("holds no notes".into());
    }
    notes.sort_by(|a, b| a.start_s.total_cmp(&b.start_s).then(a.key.cmp(&b.key)));
    Ok(Notes {
        notes,
        format,
        tracks: smf.tracks.len(),
        tempo_changes: tempos.len(),
    })
}

/// Ticks to seconds: metrical time through the tempo map, or SMPTE time.
struct Clock {
    /// (tick, seconds at that tick, seconds a tick from there).
    pieces: Vec<(u64, f64, f64)>,
}

impl Clock {
    fn new(timing: Timing, tempos: &[(u64, f64)]) -> Self {
        match timing {
            Timing::Timecode(fps, sub) => Self {
                pieces: vec![(
                    0,
                    0.0,
                    1.0 / (f64::from(fps.as_f32()) * f64::from(sub.max(1))),
                )],
            },
            Timing::Metrical(tpb) => {
                let per_beat = f64::from(tpb.as_int().max(1));
                let mut pieces = vec![(0, 0.0, DEFAULT_TEMPO_US * 1e-6 / per_beat)];
                for &(tick, us) in tempos {
                    let (t0, s0, rate) = *pieces.last().expect("one piece at least");
                    let at = s0 + (tick - t0) as f64 * rate;
                    if tick == t0 {
                        pieces.pop();
                    }
                    pieces.push((tick, at, us * 1e-6 / per_beat));
                }
                Self { pieces }
            }
        }
    }

    fn seconds(&self, tick: u64) -> f64 {
        let k = self
            .pieces
            .partition_point(|p| p.0 <= tick)
            .saturating_sub(1);
        let (t0, s0, rate) = self.pieces[k];
        s0 + (tick - t0) as f64 * rate
    }

    fn note(&self, channel: u8, key: u8, velocity: u8, from: u64, to: u64) -> Note {
        Note {
            key,
            channel,
            velocity,
            start_s: self.seconds(from),
            end_s: self.seconds(to),
        }
    }
}
