#!/usr/bin/env bash
# Learning from a recording that mimic did not make: sox (an independent program) plays six
# sine tones at the melody's pitches in the order 1 → 4 → 2 → 6 → 3 → 5 with abrupt switches,
# at 22.05 kHz with a little white noise; mimic must hear the order and the durations (≤ 5 %),
# from the WAV and from sox's FLAC, Ogg/Vorbis and MP3 of it.
# Usage: tests/sox_recording.sh [OUTPUT.wav]  (installs sox with apt-get when it is missing)
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v sox >/dev/null 2>&1; then
  apt-get update -qq && apt-get install -y -qq sox >/dev/null
fi
# MP3 output needs sox's LAME format module.
if ! sox -h 2>&1 | grep "AUDIO FILE FORMATS" | grep -qw mp3; then
  (apt-get install -y -qq libsox-fmt-mp3 >/dev/null 2>&1 || { apt-get update -qq && apt-get install -y -qq libsox-fmt-mp3 >/dev/null; })
fi
out=${1:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
hz=(261.63 329.63 392.00 440.00 523.25 587.33)     # motif 1..6
dur=(0.40 0.20 0.30 0.20 0.60 0.30)                # seconds, per motif
order=(1 4 2 6 3 5)
files=()
k=0
for cycle in 1 2 3 4 5 6; do
  for m in "${order[@]}"; do
    f="$work/seg$k.wav"
    sox -n -r 22050 -b 16 -c 1 "$f" synth "${dur[$((m-1))]}" sine "${hz[$((m-1))]}" vol 0.6
    files+=("$f")
    k=$((k+1))
  done
done
sox "${files[@]}" "$work/tones.wav"
len=$(sox --i -D "$work/tones.wav")
sox -n -r 22050 -b 16 -c 1 "$work/noise.wav" synth "$len" whitenoise vol 0.02
sox -m "$work/tones.wav" "$work/noise.wav" "$work/recording.wav"
if [ -n "$out" ]; then
  cp "$work/recording.wav" "$out"
  exit 0
fi
learn() {  # learn.sh FILE LABEL: learn from the recording FILE and check order and durations
  local cfg="$work/from-$2.toml"
  sed "s|^recording = .*|recording = \"$1\"|" configs/audio-from-recording.toml > "$cfg"
  cargo run --quiet -- run "$cfg" --out "$work/out-$2" --quiet
  python3 - "$work/out-$2/summary.json" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
want = {1: 0.40, 2: 0.20, 3: 0.30, 4: 0.20, 5: 0.60, 6: 0.30}
r = s["recording"]
assert r["listening"] == "segmentation", r["why"]
order = s["learner"]["order"]
cycle = lambda o: o[o.index(1):] + o[:o.index(1)]  # the order from motif 1: a re-made teacher starts where its take starts
assert cycle(order) == [1, 4, 2, 6, 3, 5], order
errs = [abs(d - want[j + 1]) / want[j + 1] for j, d in enumerate(s["learner"]["durations_s"])]
assert max(errs) < 0.05, errs
print(f"sox recording ({sys.argv[2]}): order {order}, durations within {100 * max(errs):.2f} %, heard as {r['listening']}")
PY
}
learn "$work/recording.wav" wav
# The same recording as FLAC, Ogg/Vorbis and MP3 (decoded by symphonia).
for ext in flac ogg mp3; do
  sox "$work/recording.wav" "$work/recording.$ext"
  learn "$work/recording.$ext" "$ext"
done
# The same recording against a table that lacks motif 6: refused, never learned as a rhythm.
cfg="$work/from-wav.toml"
five="$work/five.toml"
awk '/^\[\[backend.motifs\]\]/{k++} k<6' "$cfg" > "$five"
if msg=$(cargo run --quiet -- check "$five" 2>&1); then
  echo "a recording with a sound missing from the motif table was accepted"; exit 1
fi
echo "$msg" | grep -q "matches none of the 5 motifs" || { echo "unexpected: $msg"; exit 1; }
# Something that is no audio file at all: refused with the formats allowed.
printf 'not audio' > "$work/noise.flac"
sed "s|^recording = .*|recording = \"$work/noise.flac\"|" configs/audio-from-recording.toml > "$work/bad.toml"
if msg=$(cargo run --quiet -- check "$work/bad.toml" 2>&1); then
  echo "a file that is no audio was accepted"; exit 1
fi
echo "$msg" | grep -q "allowed WAV, FLAC, Ogg/Vorbis or MP3" || { echo "unexpected: $msg"; exit 1; }
echo "4 passed, 0 failed"
