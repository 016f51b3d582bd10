#!/usr/bin/env python3
"""Side-by-side: the same WLC teacher integrated by SciPy's solve_ivp (DOP853) and by mimic.

Cycle 1→…→n, α spread over [0.2, 0.8], ε = 1e-5, from the same point on the limit cycle,
rtol 1e-8. Checks that both give the same onset times of motif 1 (to ~1e-5 relative) and
prints the wall-time ratio. Installs SciPy with pip when it is missing.

    python3 benches/scipy_baseline.py            # n = 13 (100 periods) and n = 1000 (1 period)
    python3 benches/scipy_baseline.py 13:100 100:10
"""
import json, subprocess, sys, time

try:
    import numpy as np
    from scipy.integrate import solve_ivp
except ImportError:
    subprocess.check_call([sys.executable, "-m", "pip", "install", "--quiet", "scipy"])
    import numpy as np
    from scipy.integrate import solve_ivp

EPS, RTOL = 1e-5, 1e-8


def mimic(n, periods, rtol=RTOL):
    out = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "--example", "integrate_periods", "--",
         str(n), str(periods), str(EPS), str(rtol)],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def max_rel(a, b):
    k = min(len(a), len(b))
    return max(abs(p - q) / q for p, q in zip(a[:k], b[:k]))


def scipy_run(m, periods):
    n = m["n"]
    alpha = np.array(m["alpha"])
    pred = np.roll(np.arange(n), 1)  # cycle 1→2→…→n: predecessor of i is i−1
    a_pred = alpha[pred]

    def rhs(_t, x):
        rho_x = 2.0 * x.sum() - x - (2.0 - a_pred) * x[pred]
        return x * (1.0 - rho_x) + EPS

    def onset(_t, x):  # motif 1 overtakes motif n
        return x[0] - x[n - 1]
    onset.direction = 1.0

    t_end = (periods + 0.5) * m["period"]
    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_end), np.array(m["x0"]), method="DOP853",
                    rtol=RTOL, atol=1e-13, events=onset)
    wall = time.perf_counter() - start
    return list(sol.t_events[0]), wall, sol.nfev


def main():
    cases = [tuple(int(v) for v in a.split(":")) for a in sys.argv[1:]] or [(13, 100), (1000, 1)]
    print("| n | periods | SciPy DOP853 (s) | mimic (s) | ratio | onsets SciPy vs mimic | SciPy error | mimic error |")
    print("|---|---|---|---|---|---|---|---|")
    for n, periods in cases:
        m = mimic(n, periods)
        s_on, s_wall, _ = scipy_run(m, periods)
        # Motif 1's onsets; the start state sits at one, which the event finder may report.
        s_on = [t for t in s_on if t > 1e-6 * m["period"]]
        diff = max_rel(s_on, m["onsets"])
        # Errors against a tight mimic reference (1e-12), where that is affordable.
        errs = "– | –"
        if n <= 100:
            ref = mimic(n, periods, 1e-12)["onsets"]
            errs = f"{max_rel(s_on, ref):.1e} | {max_rel(m['onsets'], ref):.1e}"
        print(f"| {n} | {periods} | {s_wall:.3f} | {m['wall_s']:.4f} | {s_wall / m['wall_s']:.0f}× | {diff:.1e} | {errs} |")


if __name__ == "__main__":
    main()
