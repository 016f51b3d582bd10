#!/usr/bin/env bash
# `mimic live` on streams mimic did not make, faster than real time (--clock stream):
#  1. a plain-Python unicycle's poses through the flower schedule, 10 Hz, 1 cm camera noise,
#     with a malformed line, a repeated and a backward time stamp and 5 s without poses;
#  2. the melody played by sox as raw 16-bit PCM through a pipe;
#  3. a stream unusable from the start (poses in millimetres) exits 2.
# Usage: tests/live/live.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/mimic_binary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

python3 tests/live/pose_stream.py --faults --periods 9 2> "$work/truth.json" \
  | "$mimic" live configs/robot-flower-live.toml --clock stream --out "$work/poses" --quiet > "$work/commands.jsonl"
python3 - "$work/poses/summary.json" "$work/truth.json" "$work/commands.jsonl" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
truth = json.load(open(sys.argv[2]))
kind = {1: "S", 2: "S", 3: "L", 4: "L", 5: "R", 6: "R"}
want = [(kind[m], truth["durations"][m - 1]) for m in truth["order"]]
c = s["live"]["cycle_seen"]
seen = [(kind[m], c["durations_s"][m - 1]) for m in c["order"]]
errs = [max(abs(d - w) / w for (_, d), (_, w) in zip(seen[k:] + seen[:k], want))
        for k in range(6) if [a for a, _ in seen[k:] + seen[:k]] == [a for a, _ in want]]
assert errs, f"cycle seen {seen} is not the schedule {want}"
assert min(errs) < 0.05, f"durations {seen} against {want}"
assert s["learner"]["order"] == c["order"], (s["learner"]["order"], c["order"])
assert s["rewiring"]["converged"], s["rewiring"]
f = s["live"]["faults"]
assert (f["malformed"], f["repeated"], f["back_in_time"], f["gaps"]) == (1, 1, 1, 1), f
assert abs(f["longest_gap_s"] - 5.1) < 1e-6, f
lines = [json.loads(l) for l in open(sys.argv[3])]
assert len(lines) > 1000 and {"linear_x", "angular_z", "motif"} <= set(lines[0]), lines[:2]
print(f"poses: cycle {' '.join(a for a, _ in seen)} within {100 * min(errs):.1f} %, learner "
      f"{s['learner']['order']} in {s['rewiring']['iterations']} iterations, watching from "
      f"{s['live']['learner_watching_from_s']:.1f} s; faults {f['malformed']} malformed, "
      f"{f['repeated']} repeated, {f['back_in_time']} back, {f['gaps']} gap of {f['longest_gap_s']:.1f} s")
PY

if ! command -v sox >/dev/null; then
  apt-get update -qq >/dev/null && apt-get install -y -qq sox >/dev/null
fi
bash tests/live/melody_pcm.sh 20 | "$mimic" live configs/audio-melody-live.toml --clock stream --out "$work/melody" --quiet > /dev/null
python3 - "$work/melody/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
c = s["live"]["cycle_seen"]
assert c["order"] == [1, 4, 2, 6, 3, 5], c
want = [0.40, 0.20, 0.30, 0.20, 0.60, 0.30]
err = max(abs(d - w) for d, w in zip(c["durations_s"], want))
assert err < 0.02, (c["durations_s"], want)
assert s["learner"]["order"] == [1, 4, 2, 6, 3, 5] and s["rewiring"]["converged"], s["rewiring"]
assert "learner.wav" in s["files"], s["files"]
print(f"pcm from sox: melody {c['order']} durations within {1000 * err:.0f} ms, learner converged "
      f"in {s['rewiring']['iterations']} iterations")
PY

status=0
# A robot seen in millimetres: 0.1 m/s reads as 100 "m/s".
for k in $(seq 0 40); do echo "{\"t\": $k.0, \"x\": $((2000 + 100 * k)).0, \"y\": 1000.0}"; done > "$work/mm.jsonl"
"$mimic" live configs/robot-flower-live.toml --clock stream --out "$work/mm" < "$work/mm.jsonl" \
  > /dev/null 2> "$work/mm.err" || status=$?
[ "$status" = 2 ] || { echo "poses in millimetres: exit $status, wanted 2"; cat "$work/mm.err"; exit 1; }
grep -q "must be in metres" "$work/mm.err" || { cat "$work/mm.err"; exit 1; }
[ ! -e "$work/mm" ] || { echo "an unusable stream wrote $work/mm"; exit 1; }
echo "unusable stream: exit 2, $(head -c 160 "$work/mm.err")"
echo "3 passed, 0 failed"
