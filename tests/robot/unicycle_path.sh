#!/usr/bin/env bash
# A robot path that mimic did not make: plain Python drives a unicycle through the paper's flower
# schedule, seen by a 10 Hz camera with 1 cm noise (tests/robot/unicycle_path.py). mimic reads it
# as `[teacher] path`, recognises the motifs (straight / left / right; M1–M2, M3–M4, M5–M6 look
# alike), and must find the cycle of segments with every duration within 5 %; the learner then
# drives the same path: D(t) down to the camera's noise floor.
# Usage: tests/robot/unicycle_path.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/mimic_binary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
truth=$(python3 tests/robot/unicycle_path.py "$work/poses.csv" 8)
sed -e 's/^order = .*$//' -e 's/^durations_s = .*$/path = "poses.csv"/' configs/robot-flower.toml > "$work/learn.toml"
"$mimic" run "$work/learn.toml" --quiet --out "$work/out"
python3 - "$work/out/summary.json" "$truth" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
truth = json.loads(sys.argv[2])
kind = {1: "S", 2: "S", 3: "L", 4: "L", 5: "R", 6: "R"}      # the flower's motif table
want = [(kind[m], truth["durations"][m - 1]) for m in truth["order"]]
r = s["recording"]
seen = [(kind[m], r["heard_durations_s"][m - 1]) for m in r["heard_order"]]
# The same behaviour up to where the cycle starts (alike motifs may trade numbers).
n = len(want)
matches = [k for k in range(n) if [c for c, _ in seen[k:] + seen[:k]] == [c for c, _ in want]]
errs = None
for k in matches:
    rot = seen[k:] + seen[:k]
    e = max(abs(d - w) / w for (_, d), (_, w) in zip(rot, want))
    errs = e if errs is None else min(errs, e)
assert errs is not None, f"segments {seen} are not the schedule's {want}"
assert errs < 0.05, f"durations {seen} against {want}: {errs:.3f}"
assert s["rewiring"]["converged"], s["rewiring"]
d = s["metric"]["distance_at_period"][-1]
floor = s["metric"]["noise_floor"]
assert d < 1.5 * floor, f"D at the last period {d} against the camera's noise floor {floor}"
print(f"path learned: segments {' '.join(c for c, _ in seen)} with durations within {100 * errs:.1f} %, "
      f"learner order {' → '.join(map(str, s['learner']['order']))}, D at the last period {d:.3f} 1/m "
      f"(noise floor {floor:.3f})")
print("1 passed, 0 failed")
PY
