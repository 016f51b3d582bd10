"""A robot path with motifs of different speeds and radii, made without mimic: a random motif table
(straight, left and right at 0.05–0.2 m/s on radii of 0.1–1 m), a random cycle of on-times of
3–12 s, a unicycle integrated exactly per motif, seen by a 10 Hz camera with 1 cm of Gaussian
noise. Plain Python.

Usage: mixed_speed_path.py DIR [--seed S] [--n N] [--periods P]
Writes DIR/poses.csv (t, x, y) and DIR/learn.toml (the motif table as mimic's robot backend,
`[teacher] path = "poses.csv"`); prints the truth as JSON (order, durations, table).
"""
import argparse
import json
import math
import os
import random

ap = argparse.ArgumentParser()
ap.add_argument("dir")
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--n", type=int, default=5)
ap.add_argument("--periods", type=int, default=8)
a = ap.parse_args()
rng = random.Random(a.seed)
RATE_HZ, NOISE_M = 10.0, 0.01

# A table whose motifs all move differently (no two alike): speeds at least 0.03 m/s apart, or
# turn rates at least 0.1 rad/s apart.
table = []
while len(table) < a.n:
    kind = rng.choice(["straight", "left", "right"])
    v = round(rng.uniform(0.05, 0.2), 3)
    r = round(rng.uniform(0.1, 1.0), 2)
    w = 0.0 if kind == "straight" else (v / r if kind == "left" else -v / r)
    if all(abs(v - t["v"]) > 0.03 or abs(w - t["w"]) > 0.1 for t in table):
        table.append({"kind": kind, "v": v, "r": r, "w": w})
order = [1] + rng.sample(range(2, a.n + 1), a.n - 1)
durations = [round(rng.uniform(3.0, 12.0), 2) for _ in range(a.n)]

schedule, t = [], -0.4 * durations[0]
for _ in range(a.periods):
    for m in order:
        schedule.append((t, m))
        t += durations[m - 1]
end = t


def pose_at(time):
    x, y, th = 0.0, 0.0, 0.0
    for k, (start, m) in enumerate(schedule):
        stop = schedule[k + 1][0] if k + 1 < len(schedule) else end
        lo, hi = max(start, 0.0), min(stop, time)
        if hi <= lo:
            if start >= time:
                break
            continue
        dt, v, w = hi - lo, table[m - 1]["v"], table[m - 1]["w"]
        if w == 0.0:
            x, y = x + v * dt * math.cos(th), y + v * dt * math.sin(th)
        else:
            x += v / w * (math.sin(th + w * dt) - math.sin(th))
            y -= v / w * (math.cos(th + w * dt) - math.cos(th))
            th += w * dt
    return x, y


os.makedirs(a.dir, exist_ok=True)
with open(os.path.join(a.dir, "poses.csv"), "w") as f:
    f.write("t,x,y\n")
    k = 0
    while k / RATE_HZ < end:
        x, y = pose_at(k / RATE_HZ)
        f.write(f"{k / RATE_HZ:.1f},{x + rng.gauss(0, NOISE_M):.5f},{y + rng.gauss(0, NOISE_M):.5f}\n")
        k += 1
with open(os.path.join(a.dir, "learn.toml"), "w") as f:
    f.write('[network]\nepsilon = 1e-4\n\n[teacher]\npath = "poses.csv"\n\n[learner]\nseed = 3\n'
            'sample_rate_hz = 20\n\n[backend]\nkind = "robot"\ncamera_rate_hz = 10\n'
            'camera_noise_m = 0.01\n')
    for m in table:
        f.write(f'\n[[backend.motifs]]\nkind = "{m["kind"]}"\nspeed_mps = {m["v"]}\n')
        if m["kind"] != "straight":
            f.write(f'radius_m = {m["r"]}\n')
    f.write(f"\n[run]\nperiods = {a.n + 4}\n")
print(json.dumps({"order": order, "durations_s": durations, "table": table}))
