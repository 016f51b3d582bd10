"""The Python package against the CLI's JSON for the same inputs, its errors, the notebook
and the Dask example. Run from the repository root: `pytest crates/mimic-py/tests`."""
import _thread
import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import mimic

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli():
    """The `mimic` binary: MIMIC_BIN, else the workspace's build, else built here."""
    for candidate in [os.environ.get("MIMIC_BIN"), ROOT / "target/debug/mimic", ROOT / "target/release/mimic"]:
        if candidate and Path(candidate).exists():
            return str(candidate)
    subprocess.run(["cargo", "build", "--quiet"], cwd=ROOT, check=True)
    return str(ROOT / "target/debug/mimic")


def run_cli(cli, *args):
    return subprocess.run([cli, *args], cwd=ROOT, capture_output=True, text=True)


def test_durations_and_calibrate_equal_the_cli_json(cli):
    got = mimic.durations([1, 3, 2], [0.2, 0.6, 0.8], epsilon=1e-5, time_scale_s=0.5)
    want = json.loads(run_cli(cli, "durations", "--order", "1,3,2", "--alpha", "0.2,0.6,0.8",
                              "--epsilon", "1e-5", "--time-scale", "0.5").stdout)
    assert got == want
    got = mimic.calibrate([1, 3, 6, 4, 2, 5], [7.0, 7.1, 4.1, 4.1, 9.4, 11.0])
    want = json.loads(run_cli(cli, "calibrate", "--order", "1,3,6,4,2,5",
                              "--durations", "7.0,7.1,4.1,4.1,9.4,11.0").stdout)
    assert got == want


def test_a_network_stays_positive_bounded_and_follows_its_rhs():
    net = mimic.Network([1, 4, 2, 3], [0.3, 0.5, 0.7, 0.4], epsilon=1e-4)
    t = np.linspace(0, 400, 40001)
    x = net.simulate(t)
    assert x.shape == (40001, 4)
    assert x.min() > 0 and x.max() <= 1 + 1e-4 + 1e-9
    # The dense output's derivative is the right-hand side (central differences, h = 0.01).
    k = 12345
    dx = (x[k + 1] - x[k - 1]) / (t[k + 1] - t[k - 1])
    assert np.allclose(dx, net.rhs(x[k]), rtol=1e-3, atol=1e-7)


def test_observe_many_is_observe_sample_by_sample():
    net = mimic.Network([1, 3, 2], [0.2, 0.6, 0.8])
    t = np.arange(0.05, 1500, 0.05)
    X = net.simulate(t)
    a, b = mimic.Learner(1e-4, [1.6, 0.1, 2.3]), mimic.Learner(1e-4, [1.6, 0.1, 2.3])
    many = a.observe_many(t, X)
    one = [r for r in (b.observe(tk, xk) for tk, xk in zip(t, X)) if r is not None]
    assert many == one == a.reports
    assert a.order == [1, 3, 2] and a.sigma == [2, 0, 1]
    assert np.array_equal(a.gamma, b.gamma)
    assert a.phase in ("tuning", "converged")


def scipy_teacher(order, alpha, eps, periods):
    """The teacher's x(t) integrated by SciPy, sampled every 0.05 model units: (t, X)."""
    n = len(order)
    pred = {order[(k + 1) % n] - 1: order[k] - 1 for k in range(n)}
    rho = np.full((n, n), 2.0)
    for i in range(n):
        rho[i, i] = 1.0
        rho[i, pred[i]] = alpha[pred[i]]
    x0 = np.full(n, eps)
    x0[0] = 1 - (n - 1) * eps
    t_end = periods * mimic.durations(order, list(alpha), eps)["period"]
    sol = solve_ivp(lambda _, x: x * (1 - rho @ x) + eps, (0, t_end), x0, method="DOP853",
                    rtol=1e-10, atol=1e-14, dense_output=True)
    t = np.arange(0.05, t_end, 0.05)
    return t, sol.sol(t).T


def test_a_learner_copies_a_teacher_scipy_integrated():
    order, eps = [1, 4, 6, 2, 5, 3], 1e-4
    n = len(order)
    alpha = np.array([0.3, 0.55, 0.4, 0.7, 0.25, 0.6])
    learner = mimic.Learner(eps, [1.0] * n)
    learner.observe_many(*scipy_teacher(order, alpha, eps, 12))
    assert learner.order == order
    assert learner.iterations <= n - 1
    assert np.abs(learner.gamma - alpha).max() < 1e-3


def test_a_learner_copies_a_teacher_through_proportional_noise():
    # A 7-neuron teacher (SciPy) seen through 0.5 % multiplicative noise: the wiring is found
    # and the noise estimated is the noise added.
    order, eps = [1, 5, 3, 7, 2, 6, 4], 1e-4
    n = len(order)
    alpha = np.array([0.35, 0.6, 0.45, 0.7, 0.3, 0.55, 0.5])
    t, X = scipy_teacher(order, alpha, eps, 30)
    rng = np.random.default_rng(3)
    X = X * (1 + 0.005 * rng.standard_normal(X.shape))
    learner = mimic.Learner(eps, [1.0] * n)
    learner.observe_many(t, X)
    assert learner.order == order, learner.reports[-1]
    assert abs(learner.noise["proportional"] - 0.005) < 5e-4, learner.noise
    assert not learner.noise["clipped_at_zero"]
    truth = mimic.durations(order, list(alpha), eps)["durations"]
    seen = learner.observed_durations
    assert max(abs(a - b) / b for a, b in zip(seen, truth)) < 0.01, (seen, truth)


def test_run_equals_the_cli_run(cli, tmp_path):
    out = tmp_path / "cli"
    assert run_cli(cli, "run", "configs/paper-3-neurons.toml", "--out", str(out), "--quiet").returncode == 0
    want = json.loads((out / "summary.json").read_text())
    r = mimic.run("configs/paper-3-neurons.toml")
    for key in ("network", "teacher", "learner", "rewiring", "timing", "stopped", "periods"):
        assert r.summary[key] == want[key], key
    gamma = np.loadtxt(out / "gamma.csv", delimiter=",", skiprows=1)
    assert np.array_equal(r.gamma, gamma)
    assert r.columns["gamma"][:2] == ["t", "gamma1"]
    assert r.out is None


def test_run_takes_a_dict_and_writes_only_when_asked(tmp_path):
    cfg = {"teacher": {"order": [1, 3, 2], "alpha": [0.2, 0.6, 0.8]},
           "learner": {"seed": 1}, "run": {"periods": 8}}
    r = mimic.run(cfg, out=tmp_path / "o")
    assert r.summary["learner"]["order"] == [1, 3, 2]
    assert (tmp_path / "o" / "summary.json").exists()
    assert r.activity.shape[1] == 4 and r.learner_activity.shape == r.activity.shape
    with pytest.raises(AttributeError, match="teacher_path"):
        r.teacher_path


def test_a_robot_run_has_its_paths():
    r = mimic.run("configs/robot-flower.toml", periods=3)
    assert r.teacher_path.shape == r.learner_path.shape
    assert r.columns["teacher_path"] == ["t", "x", "y", "heading", "motif"]


def test_errors_are_value_errors_with_the_cli_message(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 1.6, 0.8]\n")
    msg = run_cli(cli, "check", str(bad)).stderr.strip().removeprefix("error: ")
    with pytest.raises(ValueError) as e:
        mimic.run(str(bad))
    assert str(e.value) == msg
    assert "teacher.alpha[1]: 1.6 is out of range: allowed the open interval (0, 1)" in msg
    with pytest.raises(ValueError, match="neuron 2 appears more than once"):
        mimic.durations([1, 2, 2], [0.2, 0.6, 0.8])
    with pytest.raises(ValueError, match="--epsilon: 0.7 is out of range"):
        mimic.durations([1, 2, 3], [0.2, 0.6, 0.8], epsilon=0.7)
    with pytest.raises(ValueError, match="X has shape"):
        mimic.Learner(1e-4, [0.5] * 3).observe_many(np.zeros(4), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="times must not decrease"):
        mimic.Network([1, 2, 3], [0.5] * 3).simulate(np.array([0.0, 2.0, 1.0]))
    with pytest.raises(ValueError, match="allowed the open interval"):
        mimic.Network([1, 2, 3], [0.5, 1.5, 0.5])
    with pytest.raises(ValueError, match="--n: 2 is out of range"):
        mimic.sweep([2], 1)
    with pytest.raises(ValueError, match="cannot read config"):
        mimic.run("no/such.toml")


def test_a_long_call_stops_on_ctrl_c():
    net = mimic.Network([1, 3, 2], [0.2, 0.6, 0.8])
    t = np.arange(0, 2e6, 0.05)
    timer = threading.Timer(0.2, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        net.simulate(t)
    timer.join()


def test_sweep_rows_are_the_cli_rows(cli, tmp_path):
    out = tmp_path / "s.csv"
    assert run_cli(cli, "sweep", "--n", "3,5", "--count", "6", "--seed", "2", "--out", str(out),
                   "--quiet").returncode == 0
    rows = mimic.sweep([3, 5], 6, seed=2)
    assert mimic.sweep_csv(rows) == out.read_text()
    assert [(r["n"], r["seed"]) for r in rows] == mimic.sweep_teachers([3, 5], 6, seed=2)


def test_the_dask_example_gives_the_cli_rows(cli, tmp_path):
    want = tmp_path / "cli.csv"
    got = tmp_path / "dask.csv"
    assert run_cli(cli, "sweep", "--n", "3,6", "--count", "8", "--seed", "5", "--out", str(want),
                   "--quiet").returncode == 0
    subprocess.run([sys.executable, "examples/python/dask_sweep.py", "--n", "3,6", "--count", "8",
                    "--seed", "5", "--workers", "2", "--out", str(got)], cwd=ROOT, check=True)
    assert got.read_bytes() == want.read_bytes()


def test_the_quickstart_notebook_runs():
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(ROOT / "examples/python/quickstart.ipynb", as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(ROOT)}}).execute()
    assert any("learned" in o.get("text", "") for c in nb.cells if c.cell_type == "code"
               for o in c.get("outputs", []))
