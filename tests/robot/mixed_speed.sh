#!/usr/bin/env bash
# Paths whose motifs move at different speeds and radii, made without mimic (plain Python:
# tests/robot/mixed_speed_path.py, a 10 Hz camera with 1 cm noise): mimic must recognise the
# order and every duration within 3 %, for three random motif tables.
# Usage: tests/robot/mixed_speed.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/mimic_binary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for seed in 1 2 3; do
  truth=$(python3 tests/robot/mixed_speed_path.py "$work/$seed" --seed "$seed" --n 5)
  "$mimic" run "$work/$seed/learn.toml" --quiet --out "$work/$seed/out"
  python3 - "$work/$seed/out/summary.json" "$truth" "$seed" <<'PY'
import json, sys
s, truth, seed = json.load(open(sys.argv[1])), json.loads(sys.argv[2]), sys.argv[3]
r = s["recording"]
assert r["heard_order"] == truth["order"], (r["heard_order"], truth["order"])
errs = [(h - w) / w for h, w in zip(r["heard_durations_s"], truth["durations_s"])]
assert max(map(abs, errs)) < 0.03, errs
speeds = [m["v"] for m in truth["table"]]
print(f"mixed-speed table {seed} (speeds {speeds} m/s): order right, duration errors "
      f"{' '.join(f'{100 * e:+.2f}' for e in errs)} %")
PY
done
