#!/usr/bin/env bash
# Learning from MIDI files that mimic did not make (Python's mido, in a virtual environment;
# tests/midi/make_takes.py): a type 1 file with a tempo map of three tempi, running status and
# note-on velocity 0 as note-off; a type 0 file in SMPTE time; a take with a skipped and a held
# chord; one played legato (each chord held into the next); a take with a chord no motif plays.
# The first four must give the order and the
# durations within 2 % (the mistakes set aside and named), the last a located refusal; a type
# 2 file, bytes that are no MIDI file and a FIFO are refused. And the other way: the
# teacher.mid and learner.mid mimic writes are read by mido, at the durations of the run.
# Usage: tests/midi/mido_takes.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/mimic_binary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check mido
py="$work/venv/bin/python"
config() {  # config FILE.mid OUT.toml: the shipped config reading FILE.mid
  sed "s|^recording = .*|recording = \"$1\"|" configs/midi-from-recording.toml > "$2"
}
# The shipped recording is the type 1 take, byte for byte.
"$py" tests/midi/make_takes.py type1 "$work/shipped.mid" > /dev/null
cmp "$work/shipped.mid" configs/recordings/mido-progression.mid
for kind in type1 type0 mistakes legato; do
  truth=$("$py" tests/midi/make_takes.py "$kind" "$work/$kind.mid")
  config "$work/$kind.mid" "$work/$kind.toml"
  "$mimic" run "$work/$kind.toml" --quiet --out "$work/out-$kind"
  python3 - "$work/out-$kind/summary.json" "$truth" "$kind" <<'PY'
import json, sys
s, truth, kind = json.load(open(sys.argv[1])), json.loads(sys.argv[2]), sys.argv[3]
r, l = s["recording"], s["learner"]
cycle = lambda o: o[o.index(1):] + o[:o.index(1)]
assert cycle(r["heard_order"]) == truth["order"], (r["heard_order"], truth["order"])
assert cycle(l["order"]) == truth["order"] and s["rewiring"]["converged"], l["order"]
errs = [abs(a - b) / b for a, b in zip(l["durations_s"], truth["durations_s"])]
assert max(errs) < 0.02, (l["durations_s"], truth["durations_s"])
aside = r["rhythm"]["set_aside"]
if kind == "mistakes":
    what = " ".join(a["what"] for a in aside)
    assert len(aside) == 2 and "held" in what, aside
else:
    assert not aside, aside
print(f"mido {kind}: order {l['order']}, durations within {100 * max(errs):.2f} %, {len(aside)} cycle(s) set aside; {r['why'][:60]}…")
PY
done
# What mimic wrote, read by mido: teacher.mid plays the teacher's motifs at its durations.
"$py" - "$work/out-type1" <<'PY'
import json, statistics, sys, mido
out = sys.argv[1]
s = json.load(open(f"{out}/summary.json"))
chords = {(36,): 1, (60, 64, 67): 2, (57, 60, 64): 3, (53, 57, 60): 4, (55, 59, 62, 65): 5}
for who in ["teacher", "learner"]:
    t, groups = 0.0, []
    for msg in mido.MidiFile(f"{out}/{who}.mid"):  # seconds, through the file's tempo
        t += msg.time
        if msg.type == "note_on" and msg.velocity > 0:
            if groups and abs(groups[-1][0] - t) < 1e-6:
                groups[-1][1].append(msg.note)
            else:
                groups.append((t, [msg.note]))
    motifs = [chords[tuple(sorted(g[1]))] for g in groups]
    if who == "teacher":
        on = {m: [] for m in chords.values()}
        for (a, _), (b, _), m in zip(groups, groups[1:], motifs):
            on[m].append(b - a)
        got = [statistics.median(on[m]) for m in sorted(on)]
        want = s["teacher"]["durations_s"]
        assert all(abs(g - w) / w < 0.01 for g, w in zip(got, want)), (got, want)
print(f"mido reads teacher.mid at the teacher's durations (within 1 %) and learner.mid ({len(groups)} chords)")
PY
# A chord no motif plays: refused, located, naming the notes and when.
"$py" tests/midi/make_takes.py unknown "$work/unknown.mid" > /dev/null
config "$work/unknown.mid" "$work/unknown.toml"
if msg=$("$mimic" check "$work/unknown.toml" 2>&1); then echo "a chord of no motif was accepted"; exit 1; fi
echo "$msg" | grep -q "teacher.recording: .*the notes D3, F3, A3 (50, 53, 57) sounding from" || { echo "unexpected: $msg"; exit 1; }
# A type 2 file, bytes that are no MIDI file, a FIFO: refused with what is allowed.
"$py" - "$work/type2.mid" <<'PY'
import sys, mido
mid = mido.MidiFile(type=2)
for key in (60, 62):
    mid.tracks.append(mido.MidiTrack([mido.Message("note_on", note=key, velocity=90, time=0), mido.Message("note_off", note=key, time=480)]))
mid.save(sys.argv[1])
PY
printf 'MThd not really' > "$work/garbage.mid"
mkfifo "$work/fifo.mid"
for bad in "type2.mid:allowed type 0 or 1" "garbage.mid:not a Standard MIDI File" "fifo.mid:not a regular file"; do
  file=${bad%%:*} want=${bad#*:}
  config "$work/$file" "$work/bad.toml"
  if msg=$(timeout 20 "$mimic" check "$work/bad.toml" 2>&1); then echo "$file was accepted"; exit 1; fi
  echo "$msg" | grep -q "$want" || { echo "unexpected for $file: $msg"; exit 1; }
done
echo "mido MIDI takes: 10 passed, 0 failed"
