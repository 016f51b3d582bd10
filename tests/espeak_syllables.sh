#!/usr/bin/env bash
# Spoken syllables learned from a recording: espeak-ng (installed with apt-get when missing)
# speaks "ba di ku mo pe" to WAV files that are the clip motifs; a recording of the same
# syllables spoken slower and lower, in another order (1 → 3 → 5 → 2 → 4) and rhythm, each looped
# and trimmed to its duration as the clip motif plays it, with white noise added, is recognised by
# templates and learned: the order right and every duration within 5 % — from the WAV and from
# sox's FLAC, Ogg/Vorbis and MP3 of it. Then the run's learned.toml is rendered with tones in
# place of the syllables, and the tones are heard back with the same rhythm.
# Usage: tests/espeak_syllables.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
need=()
command -v espeak-ng >/dev/null 2>&1 || need+=(espeak-ng)
command -v sox >/dev/null 2>&1 || need+=(sox)
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi
if ! sox -h 2>&1 | grep "AUDIO FILE FORMATS" | grep -qw mp3; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libsox-fmt-mp3 >/dev/null
fi
source tests/mimic_binary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
mkdir clips
syl=(ba di ku mo pe)
dur=(0.8 0.5 1.0 0.6 0.9)          # seconds, per motif
order=(1 3 5 2 4)
trim_silence() { sox "$1" "$2" silence 1 0.01 1% reverse silence 1 0.01 1% reverse; }
for s in "${syl[@]}"; do
  espeak-ng -w "raw-$s.wav" "$s"
  trim_silence "raw-$s.wav" "clips/$s.wav"
  # The recording's voice: slower (150 words a minute against 175) and lower (pitch 35 against 50).
  espeak-ng -s 150 -p 35 -w "spoken-$s.wav" "$s"
  trim_silence "spoken-$s.wav" "said-$s.wav"
done
files=()
k=0
for cycle in 1 2 3 4 5 6; do
  for m in "${order[@]}"; do
    sox "said-${syl[$((m-1))]}.wav" "seg$k.wav" repeat 6 trim 0 "${dur[$((m-1))]}"
    files+=("seg$k.wav")
    k=$((k+1))
  done
done
sox "${files[@]}" spoken.wav
sox -n -r "$(sox --i -r spoken.wav)" -b 16 -c 1 noise.wav synth "$(sox --i -D spoken.wav)" whitenoise vol 0.02
sox -m spoken.wav noise.wav recording.wav
motifs() {  # the [backend] motif table: the syllable clips
  for s in "${syl[@]}"; do printf '[[backend.motifs]]\nkind = "clip"\npath = "clips/%s.wav"\n' "$s"; done
}
check() {  # check SUMMARY LABEL: order and durations heard
  python3 - "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
want = [0.8, 0.5, 1.0, 0.6, 0.9]
r = s["recording"]
assert r["heard_order"] == [1, 3, 5, 2, 4], r["heard_order"]
errs = [abs(d - w) / w for d, w in zip(r["heard_durations_s"], want)]
assert max(errs) < 0.05, (r["heard_durations_s"], want)
cycle = lambda o: o[o.index(1):] + o[:o.index(1)]  # the order from motif 1: a re-made teacher starts where its take starts
assert cycle(s["learner"]["order"]) == [1, 3, 5, 2, 4], s["learner"]["order"]
print(f"espeak-ng syllables ({sys.argv[2]}): order {' → '.join(map(str, r['heard_order']))}, "
      f"durations within {100 * max(errs):.2f} % ({r['why'][:28]}…)")
PY
}
for ext in wav flac ogg mp3; do
  [ "$ext" = wav ] || sox recording.wav "recording.$ext"
  { printf '[teacher]\nrecording = "recording.%s"\n[learner]\nseed = 1\n[backend]\nkind = "audio"\nsample_rate_hz = 22050\n' "$ext"; motifs; printf '[run]\nperiods = 12\n'; } > "learn-$ext.toml"
  "$mimic" run "learn-$ext.toml" --quiet --out "out-$ext"
  check "out-$ext/summary.json" "$ext"
done
# learned.toml with tones in place of the syllables: rendered, then heard back.
tones=(261.63 329.63 392.00 440.00 523.25)
{
  sed '/^\[backend\]/,$d' out-wav/learned.toml
  printf '[backend]\nkind = "audio"\nsample_rate_hz = 22050\n'
  for hz in "${tones[@]}"; do printf '[[backend.motifs]]\nkind = "tone"\nhz = %s\n' "$hz"; done
} > tones.toml
"$mimic" render tones.toml --quiet --out rendered
{
  printf '[teacher]\nrecording = "rendered/teacher.wav"\n[learner]\nseed = 1\n[backend]\nkind = "audio"\nsample_rate_hz = 22050\n'
  for hz in "${tones[@]}"; do printf '[[backend.motifs]]\nkind = "tone"\nhz = %s\n' "$hz"; done
  printf '[run]\nperiods = 12\n'
} > hear.toml
"$mimic" run hear.toml --quiet --out heard
check heard/summary.json "learned.toml rendered with tones"
# A recording of none of the motifs (white noise) is refused, and nothing is learned from it.
sox -n -r 22050 -b 16 -c 1 hiss.wav synth 8 whitenoise vol 0.3
{ printf '[teacher]\nrecording = "hiss.wav"\n[learner]\nseed = 1\n[backend]\nkind = "audio"\nsample_rate_hz = 22050\n'; motifs; } > hiss.toml
if msg=$("$mimic" run hiss.toml --quiet --out hiss-out 2>&1); then
  echo "a recording of white noise was learned"; exit 1
fi
echo "$msg" | grep -q "none of the 5 motif sounds is found in it" || { echo "unexpected: $msg"; exit 1; }
[ ! -e hiss-out ] || { echo "a refused recording left outputs"; exit 1; }
echo "white noise against the syllables: refused (${msg#*: })"
# One cycle and a half only (fewer than two periods), and a recording without motif 4: refused.
sox "${files[@]:0:8}" short.wav
{ printf '[teacher]\nrecording = "short.wav"\n[learner]\nseed = 1\n[backend]\nkind = "audio"\nsample_rate_hz = 22050\n'; motifs; } > short.toml
msg=$("$mimic" check short.toml 2>&1) && { echo "a recording of 1.6 periods was accepted"; exit 1; }
echo "$msg" | grep -q "a recording needs at least two periods" || { echo "unexpected: $msg"; exit 1; }
echo "1.6 periods: refused (${msg##*: })"
without=()
for f in "${files[@]}"; do case "$f" in seg4.wav|seg9.wav|seg14.wav|seg19.wav|seg24.wav|seg29.wav) ;; *) without+=("$f") ;; esac; done
sox "${without[@]}" without.wav
{ printf '[teacher]\nrecording = "without.wav"\n[learner]\nseed = 1\n[backend]\nkind = "audio"\nsample_rate_hz = 22050\n'; motifs; } > without.toml
msg=$("$mimic" check without.toml 2>&1) && { echo "a recording without motif 4 was accepted"; exit 1; }
echo "$msg" | grep -q "motif 4 is never found in it" || { echo "unexpected: $msg"; exit 1; }
echo "without motif 4: refused (${msg#*without.wav: })"
echo "8 passed, 0 failed"
