"""The learner's tolerance to what sensors report: for each n, noise kind and level, the share of
random teachers whose wiring and durations (every motif within 2 % of the clean on-times) mimic
learns from an activity that SciPy integrated and a sensor model corrupted
(tests/activity/noisy_teacher.py; none of it is mimic code).

    python3 benches/tolerance.py [--teachers 20] [--out target/tolerance] [--grid full|quick] [--jobs N]
                                [--kinds proportional,additive,quantised,flicker]

Needs numpy and scipy (benches/tolerance.sh makes a virtual environment) and a release build of
mimic (MIMIC=path, default target/release/mimic). Writes tolerance.csv (one row per teacher:
the noise added, the noise the learner estimated, the iterations, the worst duration error)
and prints the table as Markdown.
"""
import argparse
import csv
import json
import multiprocessing
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
GENERATOR = os.path.join(ROOT, "tests", "activity", "noisy_teacher.py")

GRIDS = {
    "full": {
        7: [("proportional", [0.005, 0.01, 0.02, 0.05]),
            ("additive", [0.01, 0.03, 0.05]),
            ("quantised", [2.0 ** -12, 2.0 ** -8]),
            ("flicker", [0.01, 0.03])],
        13: [("proportional", [0.02]),
             ("additive", [0.03]),
             ("quantised", [2.0 ** -12]),
             ("flicker", [0.03])],
    },
    "quick": {
        7: [("proportional", [0.02]), ("additive", [0.03])],
    },
}


def one(args):
    n, kind, level, seed, mimic, root = args
    work = os.path.join(root, f"{n}-{kind}-{level}-{seed}")
    os.makedirs(work, exist_ok=True)
    csv = os.path.join(work, "x.csv")
    periods = 12 if n <= 7 else 20
    truth = json.loads(subprocess.check_output(
        [sys.executable, GENERATOR, csv, "--n", str(n), "--seed", str(seed), "--kind", kind,
         "--level", repr(level), "--periods", str(periods)]))
    with open(os.path.join(work, "learn.toml"), "w") as f:
        f.write(f'[network]\nepsilon = 1e-4\n[teacher]\nactivity = "x.csv"\n'
                f'[learner]\nseed = 2\n[run]\nperiods = {periods}\n')
    out = os.path.join(work, "out")
    run = subprocess.run([mimic, "run", os.path.join(work, "learn.toml"), "--quiet", "--out", out],
                         capture_output=True, text=True)
    row = {"n": n, "kind": kind, "level": level, "seed": seed, "exit": run.returncode,
           "wiring": False, "worst_duration_error": None, "iterations": None,
           "additive_est": None, "proportional_est": None, "clipped_est": None,
           "alpha_from": None}
    if run.returncode == 2:
        row["error"] = run.stderr.strip().splitlines()[-1][:200]
        return row
    s = json.load(open(os.path.join(out, "summary.json")))
    learner = s["learner"]
    row["wiring"] = learner["order"] == truth["order"] and s["rewiring"]["converged"]
    row["iterations"] = s["rewiring"]["iterations"]
    d = learner.get("durations_s")
    if d:
        row["worst_duration_error"] = max(
            abs(a - b) / b for a, b in zip(d, truth["durations_s"]))
    noise = learner["noise"]
    row["additive_est"] = noise["additive"]
    row["proportional_est"] = noise["proportional"]
    row["clipped_est"] = noise["clipped_at_zero"]
    row["alpha_from"] = learner.get("alpha_from")
    return row


def learned(row):
    return row["wiring"] and row["worst_duration_error"] is not None \
        and row["worst_duration_error"] <= 0.02


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--teachers", type=int, default=20)
    ap.add_argument("--out", default=os.path.join(ROOT, "target", "tolerance"))
    ap.add_argument("--grid", default="full", choices=sorted(GRIDS))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--kinds", default="", help="only these noise kinds (comma-separated)")
    a = ap.parse_args()
    mimic = os.environ.get("MIMIC", os.path.join(ROOT, "target", "release", "mimic"))
    os.makedirs(a.out, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as work, multiprocessing.Pool(a.jobs) as pool:
        for n, kinds in GRIDS[a.grid].items():
            for kind, levels in kinds:
                if a.kinds and kind not in a.kinds.split(","):
                    continue
                for level in levels:
                    batch = pool.map(one, [(n, kind, level, seed, mimic, work)
                                           for seed in range(1, a.teachers + 1)])
                    rows.extend(batch)
                    ok = sum(learned(r) for r in batch)
                    print(f"n {n} {kind} {level:g}: {ok}/{len(batch)}", file=sys.stderr)
    keys = ["n", "kind", "level", "seed", "exit", "wiring", "iterations", "worst_duration_error",
            "additive_est", "proportional_est", "clipped_est", "alpha_from", "error"]
    with open(os.path.join(a.out, "tolerance.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in rows:
            w.writerow(["" if r.get(k) is None else r.get(k) for k in keys])
    print("| n | noise | level | learned | wiring | worst duration error (median) | noise estimated (median) |")
    print("|---|---|---|---|---|---|---|")
    groups = {}
    for r in rows:
        groups.setdefault((r["n"], r["kind"], r["level"]), []).append(r)
    for (n, kind, level), g in groups.items():
        errs = sorted(r["worst_duration_error"] for r in g if r["worst_duration_error"] is not None)
        med = f"{100 * errs[len(errs) // 2]:.2f} %" if errs else "—"
        est_key = "proportional_est" if kind == "proportional" else "additive_est"
        ests = sorted(r[est_key] for r in g if r[est_key] is not None)
        est = f"{ests[len(ests) // 2]:.3g}" if ests else "—"
        lvl = f"2^{round(__import__('math').log2(level))}" if kind == "quantised" else f"{100 * level:g} %"
        print(f"| {n} | {kind} | {lvl} | {sum(learned(r) for r in g)}/{len(g)} | "
              f"{sum(r['wiring'] for r in g)}/{len(g)} | {med} | {est} |")


if __name__ == "__main__":
    main()
