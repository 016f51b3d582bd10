"""Durations of paths whose motifs move at different speeds and radii: for each seed a random
motif table (straight / left / right at 0.05–0.2 m/s on radii of 0.1–1 m, on-times of 3–12 s;
tests/robot/mixed_speed_path.py, plain Python), a unicycle seen by a 10 Hz camera with 1 cm
noise; mimic recognises the path and the heard durations are compared with the schedule's.

    python3 benches/mixed_speed.py [--tables 20] [--n 5]

Prints one line per table and the share of motifs within 3 %; needs a release build of mimic
(MIMIC=path, default target/release/mimic).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--tables", type=int, default=20)
ap.add_argument("--n", type=int, default=5)
a = ap.parse_args()
mimic = os.environ.get("MIMIC", os.path.join(ROOT, "target", "release", "mimic"))
errors, refused = [], 0
with tempfile.TemporaryDirectory() as work:
    for seed in range(1, a.tables + 1):
        d = os.path.join(work, str(seed))
        truth = json.loads(subprocess.check_output(
            [sys.executable, os.path.join(ROOT, "tests", "robot", "mixed_speed_path.py"), d,
             "--seed", str(seed), "--n", str(a.n)]))
        run = subprocess.run([mimic, "run", os.path.join(d, "learn.toml"), "--quiet", "--out",
                              os.path.join(d, "out")], capture_output=True, text=True)
        if run.returncode == 2:
            refused += 1
            print(f"table {seed}: refused: {run.stderr.strip()[-160:]}")
            continue
        r = json.load(open(os.path.join(d, "out", "summary.json")))["recording"]
        errs = [(h - w) / w for h, w in zip(r["heard_durations_s"], truth["durations_s"])]
        errors += errs
        speeds = [m["v"] for m in truth["table"]]
        print(f"table {seed}: order {'right' if r['heard_order'] == truth['order'] else 'WRONG'}, "
              f"errors {' '.join(f'{100 * e:+.2f}' for e in errs)} % "
              f"(durations {truth['durations_s']} s, speeds {speeds} m/s)")
within = sum(abs(e) <= 0.03 for e in errors)
errors.sort(key=abs)
print(f"{within}/{len(errors)} motifs within 3 % over {a.tables - refused} tables "
      f"({refused} refused); median |error| {100 * abs(errors[len(errors) // 2]):.2f} %, "
      f"worst {100 * abs(errors[-1]):.2f} %")
