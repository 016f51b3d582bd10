//! Standard MIDI Files byte by byte: what the reader must take from files other programs write.

use motifs_midi::smf;

/// A type 0 file at 96 ticks a beat: note 60 on at 0 (120 beats a minute), released by a
/// note-on at velocity 0 in running status after one beat; the tempo halves (60 beats a
/// minute); note 62 on, again in running status, released by a note-off one beat later.
fn bytes() -> Vec<u8> {
    let track: Vec<u8> = vec![
        0x00, 0xFF, 0x51, 0x03, 0x07, 0xA1, 0x20, // tempo 500 000 µs a beat
        0x00, 0x90, 60, 100, // note on 60
        0x60, 60, 0, // running status: note on 60 at velocity 0 = off, at tick 96
        0x00, 0xFF, 0x51, 0x03, 0x0F, 0x42, 0x40, // tempo 1 000 000 µs a beat
        0x00, 0x90, 62, 90, // note on 62 at tick 96
        0x60, 0x80, 62, 64, // note off 62 at tick 192
        0x00, 0xFF, 0x2F, 0x00, // end of track
    ];
    let mut b = b"MThd\x00\x00\x00\x06\x00\x00\x00\x01\x00\x60MTrk".to_vec();
    b.extend_from_slice(&(track.len() as u32).to_be_bytes());
    b.extend_from_slice(&track);
    b
}

#[test]
fn tempo_changes_running_status_and_velocity_zero_offs_are_read_in_seconds() {
    let read = smf::read(&bytes()).unwrap();
    assert_eq!((read.format, read.tracks, read.tempo_changes), (0, 1, 2));
    let spans: Vec<(u8, f64, f64)> = read
        .notes
        .iter()
        .map(|n| (n.key, n.start_s, n.end_s))
        .collect();
    assert_eq!(spans, [(60, 0.0, 0.5), (62, 0.5, 1.5)]);
    assert_eq!(read.notes[1].velocity, 90);
}

#[test]
fn smpte_time_counts_frames_and_ticks() {
    let mut b = bytes();
    b[12] = (256 - 25) as u8; // 25 frames a second
    b[13] = 40; // 40 ticks a frame: a tick is 1 ms
    let read = smf::read(&b).unwrap();
    let spans: Vec<(u8, f64, f64)> = read
        .notes
        .iter()
        .map(|n| (n.key, n.start_s, n.end_s))
        .collect();
    assert_eq!(spans, [(60, 0.0, 0.096), (62, 0.096, 0.192)]);
}

#[test]
fn what_is_not_a_playable_file_is_refused_in_words() {
    let mut type2 = bytes();
    type2[9] = 2;
    assert!(
        smf::read(&type2)
            .unwrap_err()
            .contains("allowed type 0 or 1")
    );
    assert!(
        smf::read(b"RIFF....WAVE")
            .unwrap_err()
            .starts_with("not a Standard MIDI File")
    );
    let silent =
        b"MThd\x00\x00\x00\x06\x00\x00\x00\x01\x00\x60MTrk\x00\x00\x00\x04\x00\xFF\x2F\x00";
    assert_eq!(smf::read(silent).unwrap_err(), "holds no notes");
}

#[test]
fn what_mimic_writes_it_reads_back() {
    let cfg = motifs_midi::MidiConfig::example(&[&[36], &[60, 64, 67], &[57, 60, 64]]);
    let played: Vec<motifs_midi::Played> = (0..9)
        .map(|k| motifs_midi::Played {
            motif: [0, 2, 1][k % 3],
            start_s: 0.4 * k as f64,
            end_s: 0.4 * (k + 1) as f64,
        })
        .collect();
    let notes = smf::read(&smf::write(&played, &cfg).unwrap())
        .unwrap()
        .notes;
    let segments = motifs_midi::recognise::segments(&notes, &cfg).unwrap();
    let motifs: Vec<usize> = segments.iter().map(|s| s.motif).collect();
    assert_eq!(motifs, [0, 2, 1, 0, 2, 1, 0, 2, 1]);
    // Whole ticks at 480 a beat and 120 beats a minute: 1/960 s.
    assert!(
        segments
            .iter()
            .zip(&played)
            .all(|(s, p)| (s.start_s - p.start_s).abs() < 1.1e-3)
    );
}

/// A chord changed by striking only the note that changes (the others held), a chord held
/// over into the next (legato), a repeated strike and a grace note: boundaries at the strikes.
#[test]
fn strikes_set_the_boundaries() {
    let cfg = motifs_midi::MidiConfig::example(&[&[60, 64, 67], &[57, 60, 64], &[36]]);
    let note = |key, start_s, end_s| smf::Note {
        key,
        channel: 0,
        velocity: 90,
        start_s,
        end_s,
    };
    let notes = [
        note(60, 0.0, 2.0), // C major …
        note(64, 0.005, 2.0),
        note(67, 0.01, 1.0),
        note(57, 1.0, 2.0), // … to A minor by striking A alone
        note(36, 2.0, 2.5), // the bass, held 0.1 s into …
        note(60, 2.4, 3.0), // … C major again
        note(64, 2.4, 3.0),
        note(67, 2.4, 3.0),
        note(62, 2.6, 2.65), // a grace note of no motif
        note(60, 2.8, 3.2),  // C major struck again: the same motif goes on
        note(64, 2.8, 3.2),
        note(67, 2.8, 3.2),
    ];
    let segs = motifs_midi::recognise::segments(&notes, &cfg).unwrap();
    let got: Vec<(usize, f64, f64)> = segs.iter().map(|s| (s.motif, s.start_s, s.end_s)).collect();
    assert_eq!(
        got,
        [(0, 0.0, 1.0), (1, 1.0, 2.0), (2, 2.0, 2.4), (0, 2.4, 3.2)]
    );
}
