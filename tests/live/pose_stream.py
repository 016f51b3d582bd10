"""A robot's poses streamed as a camera would report them, made without mimic: a unicycle
driven through a motif schedule (each motif a speed and a turn rate, integrated exactly), seen
at 10 Hz with Gaussian position noise, one JSON line per frame on standard output. Plain Python.

Usage: pose_stream.py [--table flower|thirteen] [--periods P] [--pace X] [--faults] [--csv]
  --pace X    X seconds of stream per second of wall clock (0: as fast as the pipe takes them)
  --faults    a malformed line, a repeated and a backward time stamp, and 5 s without poses
The schedule (order, durations, the table's classes) is printed as JSON on standard error.
"""
import argparse
import json
import math
import random
import sys
import time

TABLES = {
    # The paper's flower: M1 → M3 → M6 → M4 → M2 → M5 (straight 0.1 m/s, turns on 17 cm).
    "flower": {
        "motifs": [(0.1, 0.0), (0.1, 0.0), (0.1, 0.1 / 0.17), (0.1, 0.1 / 0.17),
                   (0.1, -0.1 / 0.17), (0.1, -0.1 / 0.17)],
        "order": [1, 3, 6, 4, 2, 5],
        "durations": [7.0, 7.1, 4.1, 4.1, 9.4, 11.0],
        "noise": 0.01,
    },
    # Thirteen motifs, each its own motion (speed, turn rate), for the latency benchmark.
    "thirteen": {
        "motifs": [(0.1, 0.0), (0.1, 0.3), (0.1, -0.3), (0.1, 0.6), (0.1, -0.6),
                   (0.2, 0.0), (0.2, 0.3), (0.2, -0.3), (0.2, 0.6), (0.2, -0.6),
                   (0.2, 0.9), (0.2, -0.9), (0.3, 0.0)],
        "order": [1, 6, 2, 11, 7, 3, 12, 8, 4, 13, 9, 5, 10],
        "durations": [4.0, 5.0, 6.0, 4.5, 5.5, 4.2, 6.5, 5.2, 4.8, 6.2, 5.8, 4.4, 5.6],
        "noise": 0.01,
    },
}

p = argparse.ArgumentParser()
p.add_argument("--table", default="flower", choices=sorted(TABLES))
p.add_argument("--periods", type=int, default=9)
p.add_argument("--pace", type=float, default=0.0)
p.add_argument("--faults", action="store_true")
p.add_argument("--csv", action="store_true")
a = p.parse_args()
table = TABLES[a.table]
rng = random.Random(11)
rate, noise = 10.0, table["noise"]
schedule = [m for _ in range(a.periods) for m in table["order"]]
print(json.dumps({"order": table["order"], "durations": table["durations"],
                  "motifs": table["motifs"]}), file=sys.stderr)
x, y, th = 2.0, 2.0, 0.0
t, k, step = 0.0, 0, 1.0 / rate
start = time.monotonic()
out = sys.stdout
if a.csv:
    out.write("t,x,y\n")
# The schedule's switch times, 2.5 s into the first motif.
ends, acc = [], -2.5
for m in schedule:
    acc += table["durations"][m - 1]
    ends.append(acc)
seg = 0
while seg < len(schedule):
    # Integrate exactly over [t, t + step], across switches.
    a0, a1 = t, t + step
    while a0 < a1 and seg < len(schedule):
        b = min(a1, ends[seg])
        v, w = table["motifs"][schedule[seg] - 1]
        dt = b - a0
        if w == 0.0:
            x, y = x + v * dt * math.cos(th), y + v * dt * math.sin(th)
        else:
            x += v / w * (math.sin(th + w * dt) - math.sin(th))
            y -= v / w * (math.cos(th + w * dt) - math.cos(th))
            th += w * dt
        a0 = b
        if b >= ends[seg]:
            seg += 1
    t, k = a1, k + 1
    if a.pace > 0:
        due = start + t / a.pace
        wait = due - time.monotonic()
        if wait > 0:
            time.sleep(wait)
    if a.faults and 200 <= k < 250:
        continue  # 5 s without poses
    px, py = x + rng.gauss(0, noise), y + rng.gauss(0, noise)
    line = f"{t:.1f},{px:.5f},{py:.5f}\n" if a.csv else \
        f'{{"t": {t:.1f}, "x": {px:.5f}, "y": {py:.5f}}}\n'
    out.write(line)
    if a.faults and k == 100:
        out.write("not a pose\n")
        out.write(line)  # the same time stamp again
        out.write(line.replace(f"{t:.1f}", f"{t - 3.0:.1f}", 1))  # back in time
    try:
        out.flush()
    except BrokenPipeError:
        break
