"""A sensor's view of a teacher, made without mimic: SciPy integrates a random n-neuron teacher
(the paper's eq. 3–4) and a sensor model corrupts x(t) the way real sensors do.

    x_i' = x_i (1 − Σ_j ρ_ij x_j) + ε,  ρ_ii = 1,  ρ_{σ(j), j} = α_j,  ρ_ij = 2 otherwise

Sensor kinds (LEVEL is a fraction):
  clean         the integrated x(t) as it is
  proportional  x (1 + LEVEL·N(0,1)): an envelope follower, a photodiode
  additive      x + LEVEL·N(0,1), clipped at zero as a real sensor clips
  quantised     x rounded to steps of LEVEL (LEVEL = 2⁻⁸: an 8-bit sensor), plus 0.1·LEVEL noise
  flicker       additive noise of LEVEL, clipped, plus at every hand-over a burst of 3 samples in
                which the two neurons' readings are swapped (the sensor flickers there)

Usage: noisy_teacher.py OUT.csv --n N --seed S --kind KIND --level L [--rate HZ] [--periods P]
Prints the truth as JSON: order, α, the clean durations (s) measured from the integrated x.
"""
import argparse
import json

import numpy as np
from scipy.integrate import solve_ivp

EPS = 1e-4


def teacher(n, rng):
    order = [1] + list(rng.permutation(np.arange(2, n + 1)))
    alpha = rng.uniform(0.2, 0.8, n)
    return [int(v) for v in order], [float(a) for a in alpha]


def integrate(order, alpha, rate, periods_wanted):
    n = len(order)
    succ = {order[k] - 1: order[(k + 1) % n] - 1 for k in range(n)}
    rho = np.full((n, n), 2.0)
    np.fill_diagonal(rho, 1.0)
    for j, i in succ.items():
        rho[i, j] = alpha[j]

    def rhs(_t, x):
        return x * (1.0 - rho @ x) + EPS

    x0 = np.full(n, EPS)
    x0[order[0] - 1] = 1.0 - (n - 1) * EPS
    # A first pass measures the period, the second covers the periods wanted.
    t_end = 400.0 * n
    while True:
        t = np.arange(0.0, t_end, 1.0 / rate)
        sol = solve_ivp(rhs, (0.0, t_end), x0, method="DOP853", t_eval=t,
                        rtol=1e-10, atol=1e-14)
        assert sol.success, sol.message
        segs = segments(sol.t, sol.y.T)
        first = [s for s in segs if s[0] == order[0] - 1]
        if len(first) >= periods_wanted + 2:
            cut = first[periods_wanted + 1][1]
            keep = sol.t <= cut
            return sol.t[keep], sol.y.T[keep], segs
        t_end *= 2.0


def segments(t, x):
    """(neuron, start, end) runs of the largest x, switches dated at the crossing."""
    out = []
    on = int(np.argmax(x[0]))
    start = t[0]
    for k in range(1, len(t)):
        lead = int(np.argmax(x[k]))
        if lead != on:
            a = x[k - 1][lead] - x[k - 1][on]
            b = x[k][lead] - x[k][on]
            at = t[k - 1] + (t[k] - t[k - 1]) * (-a / (b - a))
            out.append((on, start, at))
            on, start = lead, at
    out.append((on, start, t[-1]))
    return out


def corrupt(t, x, kind, level, rng, segs):
    if kind == "clean":
        return x
    if kind == "proportional":
        return x * (1.0 + level * rng.standard_normal(x.shape))
    if kind == "additive":
        return np.maximum(x + level * rng.standard_normal(x.shape), 0.0)
    if kind == "quantised":
        noisy = x + 0.1 * level * rng.standard_normal(x.shape)
        return np.maximum(np.round(noisy / level) * level, 0.0)
    if kind == "flicker":
        y = np.maximum(x + level * rng.standard_normal(x.shape), 0.0)
        h = t[1] - t[0]
        for (a, _s, end), (b, _s2, _e2) in zip(segs, segs[1:]):
            k = int(round(end / h))
            for m in range(k - 1, min(k + 2, len(t))):
                if 0 <= m:
                    y[m, a], y[m, b] = y[m, b], y[m, a]
        return y
    raise SystemExit(f"unknown kind {kind}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--n", type=int, default=7)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--kind", default="clean")
    ap.add_argument("--level", type=float, default=0.0)
    ap.add_argument("--rate", type=float, default=20.0)
    ap.add_argument("--periods", type=int, default=12)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    order, alpha = teacher(a.n, rng)
    t, x, segs = integrate(order, alpha, a.rate, a.periods)
    # Clean durations: the mean on-times of the complete runs.
    sums, counts = np.zeros(a.n), np.zeros(a.n)
    for j, s, e in segs[1:-1]:
        if e <= t[-1]:
            sums[j] += e - s
            counts[j] += 1
    durations = list(sums / np.maximum(counts, 1))
    y = corrupt(t, x, a.kind, a.level, rng, segs)
    with open(a.out, "w") as f:
        f.write("t," + ",".join(f"x{j + 1}" for j in range(a.n)) + "\n")
        for k, tk in enumerate(t):
            f.write(f"{tk:.6f}," + ",".join(repr(float(v)) for v in y[k]) + "\n")
    print(json.dumps({"order": order, "alpha": alpha, "durations_s": durations,
                      "noise": {"kind": a.kind, "level": a.level}}))


if __name__ == "__main__":
    main()
