#!/usr/bin/env bash
# Learning from what sensors report, on data mimic did not make (numpy and SciPy in a virtual
# environment): a 7-neuron activity with 2 % proportional noise, with 3 % additive noise clipped
# at zero, and with a flicker at every hand-over (tests/activity/noisy_teacher.py); and a played
# melody with a skipped note, a swap and a held note (tests/audio/played_melody.py), and one that
# sox plays with a note skipped and one held twice as long (sox installed when missing). Each must
# be learned: the wiring, and the durations within 2 % of the clean ones (the melody's within
# 3 %: its ±5 % jitter); the melody's three mistakes set aside and named in summary.json.
# Usage: tests/sensor_takes.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
source tests/mimic_binary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy
py="$work/venv/bin/python"
for case in "proportional 0.02" "additive 0.03" "flicker 0.03"; do
  set -- $case
  dir="$work/$1"; mkdir -p "$dir"
  truth=$("$py" tests/activity/noisy_teacher.py "$dir/x.csv" --n 7 --seed 4 --kind "$1" --level "$2")
  printf '[network]\nepsilon = 1e-4\n[teacher]\nactivity = "x.csv"\n[learner]\nseed = 2\n[run]\nperiods = 12\n' > "$dir/learn.toml"
  "$mimic" run "$dir/learn.toml" --quiet --out "$dir/out"
  python3 - "$dir/out/summary.json" "$truth" "$1 $2" <<'PY'
import json, sys
s, truth, label = json.load(open(sys.argv[1])), json.loads(sys.argv[2]), sys.argv[3]
l = s["learner"]
cycle = lambda o: o[o.index(1):] + o[:o.index(1)]  # the order from motif 1: a re-made teacher starts where its take starts
assert cycle(l["order"]) == cycle(truth["order"]) and s["rewiring"]["converged"], (l["order"], truth["order"])
errs = [abs(a - b) / b for a, b in zip(l["durations_s"], truth["durations_s"])]
assert max(errs) < 0.02, errs
noise = l["noise"]
print(f"{label}: wiring in {s['rewiring']['iterations']} iterations, durations within "
      f"{100 * max(errs):.2f} % (α from the {l['alpha_from']}); noise estimated: additive "
      f"{noise['additive']:.4f}, proportional {noise['proportional']:.4f}, clipped {noise['clipped_at_zero']}")
PY
done
truth=$("$py" tests/audio/played_melody.py "$work/melody.wav")
sed "s|^recording = .*|recording = \"$work/melody.wav\"|" configs/audio-from-recording.toml > "$work/melody.toml"
"$mimic" run "$work/melody.toml" --quiet --out "$work/melody"
python3 - "$work/melody/summary.json" "$truth" <<'PY'
import json, sys
s, truth = json.load(open(sys.argv[1])), json.loads(sys.argv[2])
r = s["recording"]["rhythm"]
cycle = lambda o: o[o.index(1):] + o[:o.index(1)]  # the order from motif 1: a re-made teacher starts where its take starts
assert cycle(s["learner"]["order"]) == cycle(truth["order"]), s["learner"]["order"]
errs = [abs(a - b) / b for a, b in zip(s["learner"]["durations_s"], truth["durations_s"])]
# The player's ±5 % jitter alone leaves a median over 7 cycles about 1.5 % from the clean note.
assert max(errs) < 0.03, errs
aside = {a["cycle"]: a["what"] for a in r["set_aside"]}
assert len(aside) == 3, r["set_aside"]
whats = " | ".join(aside.values())
for word in ("skipped", "swapped", "held"):
    assert word in whats, r["set_aside"]
print(f"played melody: order {s['learner']['order']}, durations within {100 * max(errs):.2f} % of "
      f"the clean ones ({r['estimate']}, {r['cycles_kept']} of {r['cycles']} cycles kept); set "
      f"aside: {whats}; tempo drift {100 * r['tempo_drift']:+.2f} %")
PY
# The same kind of take from sox: six tones, 10 cycles, motif 3 skipped in cycle 4 and motif 5
# held twice as long in cycle 7.
if ! command -v sox >/dev/null 2>&1; then
  apt-get update -qq && apt-get install -y -qq sox >/dev/null
fi
hz=(261.63 329.63 392.00 440.00 523.25 587.33)
dur=(0.40 0.20 0.30 0.20 0.60 0.30)
files=()
k=0
for cycle in 1 2 3 4 5 6 7 8 9 10; do
  for m in 1 4 2 6 3 5; do
    [ "$cycle" = 4 ] && [ "$m" = 3 ] && continue
    d=${dur[$((m-1))]}
    [ "$cycle" = 7 ] && [ "$m" = 5 ] && d=1.20
    f="$work/sox$k.wav"
    sox -n -r 22050 -b 16 -c 1 "$f" synth "$d" sine "${hz[$((m-1))]}" vol 0.6
    files+=("$f")
    k=$((k+1))
  done
done
sox "${files[@]}" "$work/sox-take.wav"
sed "s|^recording = .*|recording = \"$work/sox-take.wav\"|" configs/audio-from-recording.toml > "$work/sox.toml"
"$mimic" run "$work/sox.toml" --quiet --out "$work/sox"
python3 - "$work/sox/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
want = [0.40, 0.20, 0.30, 0.20, 0.60, 0.30]
r = s["recording"]["rhythm"]
cycle = lambda o: o[o.index(1):] + o[:o.index(1)]  # the order from motif 1: a re-made teacher starts where its take starts
assert cycle(s["learner"]["order"]) == [1, 4, 2, 6, 3, 5], s["learner"]["order"]
errs = [abs(a - b) / b for a, b in zip(s["learner"]["durations_s"], want)]
assert max(errs) < 0.02, errs
whats = sorted(a["what"] for a in r["set_aside"])
assert len(whats) == 2 and any("skipped" in w for w in whats) and any("held" in w for w in whats), r["set_aside"]
print(f"sox take: order right, durations within {100 * max(errs):.2f} %; set aside: {' | '.join(whats)}")
print("5 passed, 0 failed")
PY
