"""An activity x(t) made without mimic: SciPy integrates the paper's generalized Lotka–Volterra
network (eq. 3–4) for a 5-neuron teacher and writes it as mimic's `[teacher] activity` CSV.

    x_i' = x_i (1 − Σ_j ρ_ij x_j) + ε,  ρ_ii = 1,  ρ_{σ(j), j} = α_j,  ρ_ij = 2 otherwise

(σ(j): the neuron after j in the order). Usage: scipy_teacher.py OUT.csv; prints the order and
α as JSON for the test to compare with what mimic learns.
"""
import json
import sys

import numpy as np
from scipy.integrate import solve_ivp

ORDER = [1, 4, 2, 5, 3]
ALPHA = [0.35, 0.6, 0.25, 0.5, 0.7]   # per neuron: α_j is the coupling of edge j → σ(j)
EPS = 1e-4
RATE_HZ = 20.0                          # one model time unit = 1 s
T_END = 1300.0                          # about 16 periods

n = len(ORDER)
succ = {ORDER[k] - 1: ORDER[(k + 1) % n] - 1 for k in range(n)}
rho = np.full((n, n), 2.0)
np.fill_diagonal(rho, 1.0)
for j, i in succ.items():
    rho[i, j] = ALPHA[j]


def rhs(_t, x):
    return x * (1.0 - rho @ x) + EPS


x0 = np.full(n, EPS)
x0[ORDER[0] - 1] = 1.0 - (n - 1) * EPS
t = np.arange(0.0, T_END, 1.0 / RATE_HZ)
sol = solve_ivp(rhs, (0.0, T_END), x0, method="DOP853", t_eval=t, rtol=1e-11, atol=1e-15)
assert sol.success, sol.message
with open(sys.argv[1], "w") as f:
    f.write("t," + ",".join(f"x{j + 1}" for j in range(n)) + "\n")
    for k, tk in enumerate(sol.t):
        f.write(f"{tk:.6f}," + ",".join(repr(float(v)) for v in sol.y[:, k]) + "\n")
print(json.dumps({"order": ORDER, "alpha": ALPHA}))
