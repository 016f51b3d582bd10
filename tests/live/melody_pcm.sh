#!/usr/bin/env bash
# The melody of configs/audio-melody.toml (1 → 4 → 2 → 6 → 3 → 5: C4 E4 G4 A4 C5 D5, triangle
# waves, 0.40 0.20 0.30 0.20 0.60 0.30 s) played by sox as raw 16-bit mono PCM at 16 kHz on
# standard output, CYCLES times (default 20). Usage: tests/live/melody_pcm.sh [CYCLES]
set -euo pipefail
freq=(0 261.63 329.63 392.00 440.00 523.25 587.33)
dur=(0 0.40 0.20 0.30 0.20 0.60 0.30)
for k in $(seq "${1:-20}"); do
  for m in 1 4 2 6 3 5; do
    sox -n -r 16000 -b 16 -e signed -c 1 -t raw - synth "${dur[$m]}" triangle "${freq[$m]}" vol 0.5
  done
done
