"""A robot's path made without mimic: a unicycle driven through the paper's flower schedule
(order M1 → M3 → M6 → M4 → M2 → M5, on-times 7.0, 7.1, 4.1, 4.1, 9.4, 11.0 s; straight at
0.1 m/s, turns on a 17 cm radius), integrated exactly per motif, seen by a camera at 10 Hz with
1 cm of Gaussian noise, written as mimic's `[teacher] path` CSV (t, x, y). Plain Python.

Usage: unicycle_path.py OUT.csv [PERIODS]; prints the schedule as JSON for the test.
"""
import json
import math
import random
import sys

ORDER = [1, 3, 6, 4, 2, 5]
DURATIONS = {1: 7.0, 2: 7.1, 3: 4.1, 4: 4.1, 5: 9.4, 6: 11.0}
V, R = 0.1, 0.17
TURN = {1: 0.0, 2: 0.0, 3: V / R, 4: V / R, 5: -V / R, 6: -V / R}
RATE_HZ, NOISE_M = 10.0, 0.01

periods = int(sys.argv[2]) if len(sys.argv) > 2 else 8
rng = random.Random(7)
# The motif schedule: (start, motif), from a point 2.5 s into motif 1.
schedule, t = [], -2.5
for _ in range(periods):
    for m in ORDER:
        schedule.append((t, m))
        t += DURATIONS[m]
end = t


def pose_at(time):
    """The exact unicycle pose at `time`, integrating arc by arc from the first motif."""
    x, y, th = 2.0, 2.0, 0.0
    for k, (start, m) in enumerate(schedule):
        stop = schedule[k + 1][0] if k + 1 < len(schedule) else end
        a, b = max(start, 0.0), min(stop, time)
        if b <= a:
            if start >= time:
                break
            continue
        dt, w = b - a, TURN[m]
        if w == 0.0:
            x, y = x + V * dt * math.cos(th), y + V * dt * math.sin(th)
        else:
            x += V / w * (math.sin(th + w * dt) - math.sin(th))
            y -= V / w * (math.cos(th + w * dt) - math.cos(th))
            th += w * dt
    return x, y


with open(sys.argv[1], "w") as f:
    f.write("t,x,y\n")
    k = 0
    while k / RATE_HZ < end:
        tk = k / RATE_HZ
        x, y = pose_at(tk)
        f.write(f"{tk:.1f},{x + rng.gauss(0, NOISE_M):.5f},{y + rng.gauss(0, NOISE_M):.5f}\n")
        k += 1
print(json.dumps({"order": ORDER, "durations": [DURATIONS[m] for m in range(1, 7)]}))
