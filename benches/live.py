"""Latency and CPU of `mimic live` at n = 13: a 10 Hz camera's poses and 16 kHz audio, each
streamed by a plain-Python producer paced at PACE × real time (default 10) into
`mimic live --clock stream`, so observations arrive spaced as a live sensor spaces them.

Latency: from an observation's arrival (read off the pipe) to the learner's command that
followed it (`live.latency_ms` in summary.json: median, p99, max). CPU share: the live
process's user + system time per second of stream (resource.getrusage of the child).

Usage: python3 benches/live.py [MIMIC_BINARY] [--pace X] [--seconds S]
Writes target/bench-live.csv beside the table it prints.
"""
import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
p = argparse.ArgumentParser()
p.add_argument("mimic", nargs="?", default=os.path.join(root, "target/release/mimic"))
p.add_argument("--pace", type=float, default=10.0)
p.add_argument("--seconds", type=float, default=900.0, help="stream seconds of the pose case")
a = p.parse_args()

MOTIFS_13 = [(0.1, 0.0), (0.1, 0.3), (0.1, -0.3), (0.1, 0.6), (0.1, -0.6),
                   (0.2, 0.0), (0.2, 0.3), (0.2, -0.3), (0.2, 0.6), (0.2, -0.6),
                   (0.2, 0.9), (0.2, -0.9), (0.3, 0.0)]


def robot_config():
    rows = []
    for v, w in MOTIFS_13:
        if w == 0.0:
            rows.append(f'[[backend.motifs]]\nkind = "straight"\nspeed_mps = {v}\n')
        else:
            side = "left" if w > 0 else "right"
            rows.append(f'[[backend.motifs]]\nkind = "{side}"\nspeed_mps = {v}\nradius_m = {v / abs(w)}\n')
    return ("[network]\nepsilon = 1e-4\ntime_scale_s = 0.3\n[teacher]\nlive = \"poses\"\n"
            "[learner]\nseed = 5\nsample_rate_hz = 100\n[backend]\nkind = \"robot\"\n"
            "control_rate_hz = 50\ncamera_rate_hz = 10\n" + "".join(rows))


TONES = [261.63 * 2 ** (k / 12) for k in range(0, 26, 2)][:13]
AUDIO_ORDER = [1, 5, 9, 13, 4, 8, 12, 3, 7, 11, 2, 6, 10]
AUDIO_DURATIONS = [0.30, 0.25, 0.40, 0.35, 0.30, 0.45, 0.25, 0.30, 0.50, 0.35, 0.40, 0.30, 0.25]


def audio_config():
    rows = "".join(f'[[backend.motifs]]\nkind = "tone"\nhz = {f:.2f}\nwaveform = "sine"\n' for f in TONES)
    return ("[network]\nepsilon = 1e-4\ntime_scale_s = 0.015\n[teacher]\nlive = \"pcm\"\n"
            "pcm_rate_hz = 16000\n[learner]\nseed = 5\nsample_rate_hz = 1000\n[backend]\n"
            "kind = \"audio\"\nsample_rate_hz = 16000\ncontrol_rate_hz = 1000\n" + rows)


def run(name, cfg_text, producer):
    work = tempfile.mkdtemp(prefix="mimic-bench-live-")
    cfg = os.path.join(work, "live.toml")
    with open(cfg, "w") as f:
        f.write(cfg_text)
    out = os.path.join(work, "out")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    live = subprocess.Popen([a.mimic, "live", cfg, "--clock", "stream", "--out", out, "--quiet"],
                            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL)
    producer(live.stdin)
    live.stdin.close()
    live.wait()
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    s = json.load(open(os.path.join(out, "summary.json")))
    lv = s["live"]
    return {
        "case": name, "stream_s": lv["stream_s"], "wall_s": wall, "observations": lv["observations"],
        "latency_median_ms": lv["latency_ms"]["median"], "latency_p99_ms": lv["latency_ms"]["p99"],
        "latency_max_ms": lv["latency_ms"]["max"], "cpu_share": cpu / lv["stream_s"],
        "order": s["learner"]["order"], "converged": s["rewiring"]["converged"],
        "iterations": s["rewiring"]["iterations"], "exit": live.returncode,
    }


def poses(pipe):
    proc = subprocess.Popen([sys.executable, os.path.join(root, "tests/live/pose_stream.py"),
                             "--table", "thirteen", "--pace", str(a.pace),
                             "--periods", str(int(a.seconds / 68) + 1)],
                            stdout=pipe, stderr=subprocess.DEVNULL)
    proc.wait()


def pcm(pipe):
    rate, block = 16000, 160
    phase = [0.0] * 13
    t0 = time.monotonic()
    written = 0
    for _ in range(12):
        for m in AUDIO_ORDER:
            n = int(AUDIO_DURATIONS[m - 1] * rate)
            w = 2 * math.pi * TONES[m - 1] / rate
            buf = bytearray()
            for k in range(n):
                buf += int(12000 * math.sin(phase[m - 1] + w * k)).to_bytes(2, "little", signed=True)
            phase[m - 1] += w * n
            for i in range(0, len(buf), 2 * block):
                due = t0 + written / rate / a.pace
                wait = due - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
                pipe.write(buf[i:i + 2 * block])
                pipe.flush()
                written += block


rows = [run("poses n=13, 10 Hz camera", robot_config(), poses),
        run("pcm n=13, 16 kHz", audio_config(), pcm)]
keys = list(rows[0])
os.makedirs(os.path.join(root, "target"), exist_ok=True)
with open(os.path.join(root, "target/bench-live.csv"), "w") as f:
    f.write(",".join(keys) + "\n")
    for r in rows:
        f.write(",".join(json.dumps(r[k]).replace(",", " ") for k in keys) + "\n")
print(f"pace {a.pace}× real time")
for r in rows:
    print(f"{r['case']:28s} stream {r['stream_s']:7.1f} s  latency median {r['latency_median_ms']:.3f} ms "
          f"p99 {r['latency_p99_ms']:.3f} ms max {r['latency_max_ms']:.1f} ms  CPU {100 * r['cpu_share']:.2f} % "
          f"of a core  converged {r['converged']} in {r['iterations']} iterations (exit {r['exit']})")
