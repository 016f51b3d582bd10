#!/usr/bin/env python3
"""The README's "Sampling and noise" table: the flower robot's rhythm learned from noisy samples.

The teacher of configs/robot-flower.toml (order 1,3,6,4,2,5, durations 7.0 … 11.0 s) without a
backend, watched for 10 periods at 100 Hz and at 20 Hz with Gaussian noise of standard
deviation s on every observed x_j, seeds 1–3 (the seed draws γ0 and the noise). Prints, per s:
how many runs found the order at each rate, the rewiring iterations, and the largest relative
duration error at 100 Hz over the runs that found the order.

    python3 benches/noise_table.py            # builds mimic in release mode first
"""
import json, pathlib, subprocess, tempfile

NOISE = [0.0, 1e-3, 1e-2, 2e-2, 3e-2, 5e-2]
RATES = [100, 20]
SEEDS = [1, 2, 3]

CONFIG = """[network]
epsilon = 1e-4
[teacher]
order = [1, 3, 6, 4, 2, 5]
durations_s = [7.0, 7.1, 4.1, 4.1, 9.4, 11.0]
[learner]
seed = {seed}
sample_rate_hz = {rate}
noise = {noise}
[run]
periods = 10
"""


def run(tmp, noise, rate, seed):
    cfg = pathlib.Path(tmp) / f"n{noise}-r{rate}-s{seed}.toml"
    cfg.write_text(CONFIG.format(seed=seed, rate=rate, noise=noise))
    out = pathlib.Path(tmp) / cfg.stem
    # Exit 1 means "the learner did not find the order": the summary is written all the same.
    subprocess.run(["target/release/mimic", "run", str(cfg), "--out", str(out), "--quiet"],
                   check=False, capture_output=True)
    s = json.loads((out / "summary.json").read_text())
    found = s["rewiring"]["converged"] and s["learner"]["order"] == s["teacher"]["order"]
    errors = s["learner"].get("duration_errors") or []
    return found, s["rewiring"]["iterations"], max((abs(e) for e in errors), default=float("nan"))


def main():
    subprocess.run(["cargo", "build", "--quiet", "--release"], check=True)
    print("| noise s | order found (100 Hz / 20 Hz) | iterations | max duration error (100 Hz) |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for noise in NOISE:
            found, iterations, worst = {}, set(), 0.0
            for rate in RATES:
                results = [run(tmp, noise, rate, seed) for seed in SEEDS]
                found[rate] = sum(r[0] for r in results)
                for ok, it, err in results:
                    if ok:
                        iterations.add(it)
                        if rate == 100:
                            worst = max(worst, err)
            its = "—" if not iterations else (
                str(min(iterations)) if len(iterations) == 1 else f"{min(iterations)}–{max(iterations)}")
            err = f"{worst:.1e}" if found[100] else "—"
            print(f"| {noise:g} | {found[100]}/3 · {found[20]}/3 | {its} | {err} |", flush=True)


if __name__ == "__main__":
    main()
