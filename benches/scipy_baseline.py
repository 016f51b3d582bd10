#!/usr/bin/env python3
"""Side-by-side: the same WLC teacher integrated by SciPy's solve_ivp (DOP853) and by mimic.

Cycle 1→…→n, α spread over [0.2, 0.8], ε = 1e-5, from the same point on the limit cycle.
SciPy integrates x with rtol 1e-8 (atol 1e-13, so that x ~ ε is resolved too); mimic integrates
ln x with its default pair (DOP853). Both runs' motif-1 onset times are checked to agree to
1e-5 relative, and both are compared with a reference from mimic's *other* pair (DOPRI5 at
1e-12), so that the errors, not just the tolerances, are compared. Printed per case:

* the ratio at the same rtol (1e-8 for both), and
* the ratio at equal accuracy: mimic at the loosest rtol of a ladder whose onset error is no
  larger than SciPy's,

for mimic's full integrator and for its active set (`wlc::ActiveSetSolver`), against one
SciPy run per case.

mimic's wall time is the shortest of 3 runs (10 for short cases) of the integration alone;
SciPy's is one run.
Installs SciPy with pip when it is missing.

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
LADDER = [1e-8, 2e-8, 5e-8, 1e-7, 2e-7, 5e-7, 1e-6]


def mimic(n, periods, rtol=RTOL, method="dop853", repeats=None, integration="full"):
    # Short runs are repeated more: their shortest time is the one free of the machine's noise.
    repeats = repeats or (10 if n * periods <= 10_000 else 3)
    out = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "--example", "integrate_periods", "--",
         str(n), str(periods), str(EPS), str(rtol), str(repeats), method, integration],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def max_rel(a, b):
    assert len(a) == len(b), f"{len(a)} onsets vs {len(b)}"
    return max(abs(p - q) / q for p, q in zip(a, b))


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
    # The start state sits at an onset, which the event finder may report.
    onsets = [t for t in sol.t_events[0] if t > 1e-6 * m["period"]]
    return onsets, wall, sol.nfev


def equal_accuracy(n, periods, ref, s_err, integration):
    """mimic at the loosest rtol of the ladder whose onset error is no larger than SciPy's."""
    equal = mimic(n, periods, integration=integration)
    for rtol in LADDER[1:]:
        trial = mimic(n, periods, rtol, integration=integration)
        trial["rtol"] = rtol
        if max_rel(trial["onsets"], ref) > s_err:
            break
        equal = trial
    return equal


def main():
    cases = [tuple(int(v) for v in a.split(":")) for a in sys.argv[1:]] or [(13, 100), (1000, 1)]
    print("| n | periods | integration | SciPy DOP853 rtol 1e-8 (s) | its error "
          "| mimic rtol 1e-8 (s) | its error | ratio "
          "| mimic at equal accuracy: rtol, (s), error | ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n, periods in cases:
        ref = None
        for integration in ["full", "active-set"]:
            m = mimic(n, periods, integration=integration)
            if ref is None:
                s_on, s_wall, _ = scipy_run(m, periods)
                ref = mimic(n, periods, 1e-12, "dopri5", repeats=1)["onsets"]
                s_err = max_rel(s_on, ref)
            agree = max_rel(s_on, m["onsets"])
            assert agree < 1e-5, f"n = {n}: SciPy and mimic onsets differ by {agree:.1e} relative"
            m_err = max_rel(m["onsets"], ref)
            equal = equal_accuracy(n, periods, ref, s_err, integration)
            e_err = max_rel(equal["onsets"], ref)
            print(f"| {n} | {periods} | {integration} | {s_wall:.3f} | {s_err:.1e} "
                  f"| {m['wall_s']:.4f} | {m_err:.1e} | {s_wall / m['wall_s']:.0f}× "
                  f"| {equal.get('rtol', RTOL):.0e}, {equal['wall_s']:.4f}, {e_err:.1e} "
                  f"| {s_wall / equal['wall_s']:.0f}× |", flush=True)


if __name__ == "__main__":
    main()
