"""MIDI takes that mimic did not make, written by mido (an independent MIDI library).

The progression of configs/midi-chords.toml — a bass note and four chords, played in the order
1 → 3 → 5 → 2 → 4 with the lengths 0.50, 0.75, 0.50, 1.00, 0.75 s — in files as sequencers
write them:

  type1   a type 1 file: the tempo map in track 0 (120, then 90, then 150 beats a minute),
          the notes in track 1; every note released by a note-on at velocity 0, a short rest
          (staccato) after each, a chord's notes struck up to 12 ms apart (as a hand strikes
          them), 8 cycles, 384 ticks a beat;
  type0   one track (type 0), ticks of SMPTE time (25 frames of 40 ticks: milliseconds),
          note-offs as note-off events, mido's running status;
  mistakes  as type1, with one chord skipped in cycle 3 and one held twice as long in cycle 5;
  unknown   as type1 with a sixth chord (D minor) that no motif of the config plays;
  legato    as type1, but each chord held 60 ms into the next (its notes the next chord
            strikes again released just before it does).

Usage: make_takes.py KIND OUT.mid — prints the truth (order, durations) as JSON.
"""

import json
import sys

import mido

ORDER = [1, 3, 5, 2, 4]
DURATIONS = {1: 0.50, 2: 0.75, 3: 0.50, 4: 1.00, 5: 0.75}
CHORDS = {1: [36], 2: [60, 64, 67], 3: [57, 60, 64], 4: [53, 57, 60], 5: [55, 59, 62, 65]}
UNKNOWN = [50, 53, 57]  # D minor: in no motif
TPB = 384
# (second at which a tempo starts, beats a minute)
TEMPI = [(0.0, 120.0), (6.0, 90.0), (17.0, 150.0)]


def schedule(kind):
    """(start s, end s, notes) of every note group, in time order."""
    out, t = [], 0.0
    for cycle in range(8):
        for k, m in enumerate(ORDER):
            d = DURATIONS[m]
            if kind == "mistakes" and cycle == 3 and m == 5:
                continue  # skipped: the next motif comes early
            if kind == "mistakes" and cycle == 5 and m == 2:
                d *= 2  # held twice as long
            notes = CHORDS[m]
            if kind == "unknown" and cycle == 4 and k == 2:
                notes = UNKNOWN
            out.append((t, t + d, notes))
            t += d
    return out


def ticks_of(seconds):
    """Seconds to ticks through the tempo map."""
    ticks, prev_s, prev_bpm = 0.0, 0.0, TEMPI[0][1]
    for at, bpm in TEMPI[1:]:
        if seconds <= at:
            break
        ticks += (at - prev_s) * prev_bpm / 60.0 * TPB
        prev_s, prev_bpm = at, bpm
    return round(ticks + (seconds - prev_s) * prev_bpm / 60.0 * TPB)


def events(kind, tick_of, off_as_note_on):
    """(tick, order, message) of the notes: a chord's notes a little apart, a rest after."""
    ev = []
    groups = schedule(kind)
    for g, (start, end, notes) in enumerate(groups):
        following = groups[g + 1][2] if g + 1 < len(groups) else []
        for i, key in enumerate(notes):
            spread = 0.004 * ((g + i) % 4)  # 0 to 12 ms: struck by hand
            on = tick_of(start + spread)
            if kind == "legato":  # held over the next chord's strike, unless struck again
                off = tick_of(end - 0.001 if key in following else end + 0.06)
            else:
                off = tick_of(end - 0.04)  # a 40 ms rest before the next
            ev.append((on, 1, mido.Message("note_on", note=key, velocity=90, channel=0)))
            release = (
                mido.Message("note_on", note=key, velocity=0, channel=0)
                if off_as_note_on
                else mido.Message("note_off", note=key, velocity=64, channel=0)
            )
            ev.append((off, 0, release))
    ev.sort(key=lambda e: (e[0], e[1]))
    return ev


def track_of(ev, first=()):
    track = mido.MidiTrack(list(first))
    now = 0
    for tick, _, msg in ev:
        track.append(msg.copy(time=tick - now))
        now = tick
    track.append(mido.MetaMessage("end_of_track", time=0))
    return track


def main():
    kind, out = sys.argv[1], sys.argv[2]
    if kind == "type0":
        # SMPTE: the header's division is -25 (frames a second) and 40 ticks a frame.
        mid = mido.MidiFile(type=0, ticks_per_beat=TPB)
        mid.tracks.append(track_of(events(kind, lambda s: round(s * 1000), False)))
        mid.save(out)
        with open(out, "r+b") as f:  # mido writes metrical time only: set the SMPTE division
            f.seek(12)
            f.write(bytes([(256 - 25) & 0xFF, 40]))
    else:
        mid = mido.MidiFile(type=1, ticks_per_beat=TPB)
        tempo = mido.MidiTrack()
        now = 0
        for at, bpm in TEMPI:
            tick = ticks_of(at)
            tempo.append(mido.MetaMessage("set_tempo", tempo=mido.bpm2tempo(bpm), time=tick - now))
            now = tick
        tempo.append(mido.MetaMessage("end_of_track", time=0))
        mid.tracks.append(tempo)
        program = [mido.Message("program_change", program=0, channel=0, time=0)]
        mid.tracks.append(track_of(events(kind, ticks_of, True), program))
        mid.save(out)
    print(json.dumps({"order": ORDER, "durations_s": [DURATIONS[m] for m in range(1, 6)]}))


if __name__ == "__main__":
    main()
