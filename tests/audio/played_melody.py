"""A melody as a person plays it, made without mimic: numpy synthesises six sine tones in the
order 1 → 4 → 2 → 6 → 3 → 5 over 12 cycles with ±5 % timing jitter and three mistakes — a note
skipped (cycle 3: motif 2), two neighbours swapped (cycle 6: motifs 6 and 3), a note held twice
as long (cycle 9: motif 5) — at 22.05 kHz with a little white noise, and writes a 16-bit WAV.

Usage: played_melody.py OUT.wav; prints the clean durations and the mistakes as JSON.
"""
import json
import sys
import wave

import numpy as np

RATE = 22050
HZ = [261.63, 329.63, 392.00, 440.00, 523.25, 587.33]
DUR = [0.40, 0.20, 0.30, 0.20, 0.60, 0.30]
ORDER = [1, 4, 2, 6, 3, 5]
rng = np.random.default_rng(7)
notes = []
for cycle in range(1, 13):
    seq = list(ORDER)
    if cycle == 3:
        seq.remove(2)
    if cycle == 6:
        k = seq.index(6)
        seq[k], seq[k + 1] = seq[k + 1], seq[k]
    for m in seq:
        d = DUR[m - 1] * (1.0 + rng.uniform(-0.05, 0.05))
        if cycle == 9 and m == 5:
            d *= 2.0
        notes.append((m, d))
phase = 0.0
chunks = []
for m, d in notes:
    t = np.arange(int(round(d * RATE))) / RATE
    chunks.append(0.6 * np.sin(phase + 2 * np.pi * HZ[m - 1] * t))
    phase += 2 * np.pi * HZ[m - 1] * len(t) / RATE
signal = np.concatenate(chunks) + 0.02 * rng.standard_normal(sum(len(c) for c in chunks))
pcm = np.clip(signal * 32767, -32768, 32767).astype("<i2")
with wave.open(sys.argv[1], "wb") as w:
    w.setnchannels(1)
    w.setsampwidth(2)
    w.setframerate(RATE)
    w.writeframes(pcm.tobytes())
print(json.dumps({"order": ORDER, "durations_s": DUR,
                  "mistakes": {"3": "motif 2 skipped", "6": "motifs 6 and 3 swapped",
                               "9": "motif 5 held"}}))
