#!/usr/bin/env bash
# A recorded activity that mimic did not make: SciPy (installed with pip in a virtual
# environment) integrates a 5-neuron teacher and writes x(t) as CSV; mimic reads it as
# `[teacher] activity` and must learn the order and α (within 1e-4) and the durations (≤ 0.1 %).
# Usage: tests/activity/scipy_teacher.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/mimic_binary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy
truth=$("$work/venv/bin/python" tests/activity/scipy_teacher.py "$work/x.csv")
cat > "$work/learn.toml" <<TOML
[network]
epsilon = 1e-4

[teacher]
activity = "x.csv"

[learner]
seed = 2

[run]
periods = 16
TOML
"$mimic" run "$work/learn.toml" --quiet --out "$work/out"
python3 - "$work/out/summary.json" "$truth" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
truth = json.loads(sys.argv[2])
order, alpha = truth["order"], truth["alpha"]
learned = s["learner"]["order"]
assert s["recording"]["heard_order"] == order, (s["recording"]["heard_order"], order)
cycle = lambda o: o[o.index(1):] + o[:o.index(1)]  # the order from motif 1: a re-made teacher starts where its take starts
assert cycle(learned) == cycle(order) and s["rewiring"]["converged"], (learned, order)
gamma = s["learner"]["gamma"]
err = max(abs(g - a) for g, a in zip(gamma, alpha))
assert err < 1e-4, (gamma, alpha)
dur = max(abs(e) for e in s["learner"]["duration_errors"])
assert dur < 1e-3, s["learner"]["duration_errors"]
print(f"SciPy's activity learned: order {' → '.join(map(str, learned))} in "
      f"{s['rewiring']['iterations']} iterations, max |γ − α| = {err:.2e}, "
      f"durations within {100 * dur:.3f} %")
PY
