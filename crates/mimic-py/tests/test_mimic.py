"""The Python package against the CLI's JSON for the same inputs, its errors, the notebook
and the Dask example. Run from the repository root: `pytest crates/mimic-py/tests`."""
import json
import os
import pickle
import subprocess
import sys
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
    # Three periods are too few to learn six motifs: the run is taken as it is.
    r = mimic.run("configs/robot-flower.toml", periods=3, require_learned=False)
    assert r.summary["rewiring"]["converged"] is False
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


@pytest.mark.parametrize("folder", ["examples/python", "crates"])
def test_the_quickstart_notebook_runs_from_any_folder(folder):
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(ROOT / "examples/python/quickstart.ipynb", as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(ROOT / folder)}}).execute()
    assert any("learned" in o.get("text", "") for c in nb.cells if c.cell_type == "code"
               for o in c.get("outputs", []))


def test_a_fresh_learner_has_no_order_until_the_wiring_is_learned():
    l = mimic.Learner(1e-4, [0.5] * 3)
    assert l.order is None and l.wiring == [1, 2, 3] and l.network is None and l.kappa is None
    net = mimic.Network([1, 3, 2], [0.2, 0.6, 0.8])
    t = np.arange(0.05, 3000, 0.05)
    x = net.simulate(t)
    seen = []
    for k in range(0, len(t), 2000):
        l.observe_many(t[k:k + 2000], x[k:k + 2000])
        seen.append((l.phase, l.order, l.wiring))
    # While rewiring, the wiring under test shows in `wiring`, never in `order`.
    assert all(order is None for phase, order, _ in seen if phase.startswith(("warmup", "rewiring")))
    assert all(order == [1, 3, 2] for phase, order, _ in seen if phase in ("tuning", "converged"))
    assert l.order == [1, 3, 2]
    learned = l.network
    assert learned == mimic.Network([1, 3, 2], list(l.gamma), 1e-4)
    assert np.abs(np.array(learned.alpha) - [0.2, 0.6, 0.8]).max() < 1e-3


@pytest.mark.parametrize("noise", [0.01, 0.02, 0.03, 0.05])
def test_phase_order_period_and_kappa_agree_at_every_noise_level(noise):
    order, eps = [1, 4, 6, 2, 5, 3], 1e-4
    alpha = np.array([0.3, 0.55, 0.4, 0.7, 0.25, 0.6])
    t, X = scipy_teacher(order, alpha, eps, 25)
    X = X * (1 + noise * np.random.default_rng(7).standard_normal(X.shape))
    l = mimic.Learner(eps, [1.0] * 6)
    l.observe_many(t, X)
    true_period = mimic.durations(order, list(alpha), eps)["period"]
    if l.phase in ("tuning", "converged"):
        assert l.order == order
        assert l.kappa is not None and l.kappa > 0
        assert abs(l.period - true_period) / true_period < 0.02, (l.period, true_period)
    else:
        assert l.order is None and l.kappa is None and l.network is None
    assert abs(l.noise["proportional"] - noise) < 0.2 * noise, l.noise


def test_a_learner_runs_its_own_network_when_asked():
    net = mimic.Network([1, 3, 2], [0.2, 0.6, 0.8])
    t = np.arange(0.05, 1500, 0.05)
    l = mimic.Learner(1e-4, [1.6, 0.1, 2.3], own_activity=True)
    assert l.y is None
    l.observe_many(t, net.simulate(t))
    times, Y = l.activity
    assert np.array_equal(times, t) and Y.shape == (len(t), 3) and Y.dtype == np.float64
    assert np.array_equal(l.y, Y[-1])
    assert Y.min() > 0
    # While an edge is wrong γ may leave (0, 1) and y pass 1 (DESIGN.md); once tuning, the
    # bound of a WLC network holds.
    tuning = next(r["t_end"] for r in l.reports if r["phase"] == "tuning")
    assert Y[times > tuning].max() <= 1 + 1e-4 + 1e-9
    # Once learned, y follows the teacher's order: its winners cycle 1 → 3 → 2.
    late = Y[len(t) // 2:].argmax(axis=1)
    switches = late[np.flatnonzero(np.diff(late)) + 1]
    assert all((a, b) in {(0, 2), (2, 1), (1, 0)} for a, b in zip(switches, switches[1:]))
    with pytest.raises(ValueError, match="own_activity=True"):
        mimic.Learner(1e-4, [0.5] * 3).activity


def test_networks_learners_and_runs_pickle():
    net = mimic.Network([1, 3, 2], [0.2, 0.6, 0.8], epsilon=2e-4)
    back = pickle.loads(pickle.dumps(net))
    assert back == net and back.epsilon == 2e-4
    t = np.arange(0.05, 1500, 0.05)
    X = net.simulate(t)
    half = len(t) // 2
    whole, resumed = mimic.Learner(2e-4, [0.5] * 3), mimic.Learner(2e-4, [0.5] * 3)
    whole.observe_many(t, X)
    resumed.observe_many(t[:half], X[:half])
    resumed = pickle.loads(pickle.dumps(resumed))
    resumed.observe_many(t[half:], X[half:])
    assert resumed.reports == whole.reports and np.array_equal(resumed.gamma, whole.gamma)
    with pytest.raises(ValueError, match="does not come after the last time observed"):
        resumed.observe(t[0], X[0])
    r = mimic.run("configs/paper-3-neurons.toml", periods=6)
    r2 = pickle.loads(pickle.dumps(r))
    assert r2.summary == r.summary and np.array_equal(r2.gamma, r.gamma) and r2.columns == r.columns


def test_a_run_that_did_not_learn_raises_with_its_result(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    cfg = {"teacher": {"order": [1, 4, 2, 5, 3], "alpha": [0.3, 0.5, 0.4, 0.6, 0.35]},
           "learner": {"seed": 1}, "run": {"periods": 1}}
    with pytest.raises(mimic.NotLearnedError, match="require_learned=False") as e:
        mimic.run(cfg)
    assert isinstance(e.value, RuntimeError)
    assert e.value.result.summary["rewiring"]["converged"] is False
    taken = mimic.run(cfg, require_learned=False)
    assert taken.summary["rewiring"]["converged"] is False
    assert list(tmp_path.iterdir()) == [], "a run without out= left its folder"
