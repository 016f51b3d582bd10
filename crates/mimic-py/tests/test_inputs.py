"""Bad input: every refusal is a ValueError in Python words (argument names, never CLI flags,
binding internals or made-up file locations), and NumPy conventions: any real dtype, any
strides, lists and pandas objects are taken; outputs are float64 arrays."""
import re

import numpy as np
import pandas as pd
import pytest

import mimic

NET = mimic.Network([1, 3, 2], [0.2, 0.6, 0.8])
T = np.arange(0.05, 400, 0.05)
X = NET.simulate(T)

# Words the messages must never carry: CLI flags, binding internals, a dict's made-up file.
LEAKS = re.compile(r"--[a-z]|[a-z]-(min|max)\b|Can't extract|dimensionality mismatch|type mismatch|\.toml:\d|<dict>")


def learner():
    return mimic.Learner(1e-4, [0.5] * 3)


def fed(*chunks):
    """A learner that observed these (t, X) chunks before."""
    l = learner()
    for t, x in chunks:
        l.observe_many(t, x)
    return l


BAD = {
    # time axes a learner must refuse
    "decreasing t": (lambda: learner().observe_many(T[::-1], X), r"^t\[1\] = 399.9\d* does not come after t\[0\] = 399.95\d*: times must increase strictly"),
    "NaN in t": (lambda: learner().observe_many(np.where(T == T[5], np.nan, T), X), r"^t\[5\] = NaN is not a finite number"),
    "shuffled t": (lambda: learner().observe_many(np.random.default_rng(1).permutation(T), X),
                   r"does not come after"),
    "repeated t": (lambda: learner().observe_many(np.repeat(T[:10], 2), np.repeat(X[:10], 2, 0)),
                   r"^t\[1\] = 0.05 does not come after t\[0\] = 0.05"),
    "a chunk back in time": (lambda: fed((T[:100], X[:100])).observe_many(T[50:150], X[50:150]),
                             r"^t\[0\] = 2.55 does not come after the last time observed, 5: time must increase across calls"),
    "observe back in time": (lambda: fed((T[:100], X[:100])).observe(T[10], X[10]),
                             r"does not come after the last time observed"),
    "infinite t": (lambda: learner().observe(np.inf, X[0]), r"t = inf is not a finite number"),
    "NaN in X": (lambda: learner().observe_many(T[:3], [[0.5, np.nan, 0.5]] * 3), r"^X\[0, 1\] = NaN is not a finite number"),
    "X of the wrong width": (lambda: learner().observe_many(T[:4], np.zeros((4, 2))),
                             r"X has shape \(4, 2\): allowed \(4, 3\)"),
    "X one-dimensional": (lambda: learner().observe_many(T[:4], np.zeros(4)), r"X has shape \(4,\)"),
    "x of the wrong length": (lambda: learner().observe(1.0, [0.5, 0.5]), r"x has 2 entries: allowed 3"),
    "a string for t": (lambda: learner().observe_many("0123", X[:4]), r"^t: a str is not a sequence"),
    "gamma0 with NaN": (lambda: mimic.Learner(1e-4, [0.5, np.nan, 0.5]), r"^gamma0\[1\] = NaN is not a finite number"),
    "initial_order out of range": (lambda: mimic.Learner(1e-4, [0.5] * 3, initial_order=[1, 2, 4]),
                                   r"initial_order: motif 4 is out of range"),
    # networks and their integration
    "simulate to infinity": (lambda: NET.simulate(np.array([0, np.inf])), r"^t\[1\] = inf is not a finite number"),
    "simulate a billion units": (lambda: NET.simulate(np.array([0, 1e9])),
                                 r"t reaches 1000000000: allowed at most 1e8 model units"),
    "simulate backwards": (lambda: NET.simulate(np.array([0.0, 2.0, 1.0])), r"must not decrease"),
    "simulate too many values": (lambda: NET.simulate(np.broadcast_to(np.float64(1.0), (1 << 27,))),
                                 r"past the limit"),
    "alpha out of range": (lambda: mimic.Network([1, 2, 3], [0.5, 1.5, 0.5]), r"allowed the open interval"),
    "order repeats a neuron": (lambda: mimic.durations([1, 2, 2], [0.2, 0.6, 0.8]),
                               r"neuron 2 appears more than once"),
    "order of fractions": (lambda: mimic.durations([1, 2.5, 3], [0.2, 0.6, 0.8]), r"^order"),
    "order as a string": (lambda: mimic.durations("123", [0.2, 0.6, 0.8]), r"^order: a str"),
    "epsilon out of range": (lambda: mimic.durations([1, 2, 3], [0.2, 0.6, 0.8], epsilon=0.7),
                             r"^epsilon: 0.7 is out of range"),
    "time scale of zero": (lambda: mimic.durations([1, 2, 3], [0.2, 0.6, 0.8], time_scale_s=0),
                           r"^time_scale_s: 0 is out of range"),
    "calibrate a negative duration": (lambda: mimic.calibrate([1, 2, 3], [1.0, -2.0, 1.0]),
                                      r"^durations_s: entry 2"),
    "too many motifs for epsilon": (lambda: mimic.calibrate(list(range(1, 1501)), [5.0] * 1500),
                                    r"^epsilon: no switching within"),
    "durations of a settling network": (lambda: mimic.durations(list(range(1, 1501)), [0.5] * 1500),
                                        r"^alpha/epsilon: no switching within"),
    # runs and sweeps
    "negative periods": (lambda: mimic.run("configs/paper-3-neurons.toml", periods=-1),
                         r"^periods = -1 is out of range: allowed 1..=100000"),
    "fractional periods": (lambda: mimic.run("configs/paper-3-neurons.toml", periods=2.5), r"^periods"),
    "negative seed": (lambda: mimic.run("configs/paper-3-neurons.toml", seed=-3), r"^seed = -3 is out of range"),
    "a config of the wrong type": (lambda: mimic.run(42), r"^config: expected a path"),
    "no such config": (lambda: mimic.run("no/such.toml"), r"cannot read config"),
    "a dict config out of range": (
        lambda: mimic.run({"teacher": {"order": [1, 3, 2], "alpha": [0.2, 1.6, 0.8]}, "learner": {}}),
        r"""config\["teacher"\]\["alpha"\]\[1\]: 1.6 is out of range"""),
    "a dict config with an unknown key": (
        lambda: mimic.run({"teacher": {"order": [1, 3, 2], "alpha": [0.2, 0.6, 0.8], "alfa": 1}}),
        r"""config\["teacher"\].*alfa"""),
    "sweep of 2 neurons": (lambda: mimic.sweep([2], 1), r"^n: size 2 is out of range: allowed 3..="),
    "sweep count -1": (lambda: mimic.sweep([3], -1), r"^count = -1 is out of range"),
    "sweep alpha range reversed": (lambda: mimic.sweep([3], 1, alpha_min=0.8, alpha_max=0.2), r"^alpha_min/alpha_max: \(0.8, 0.2\) is out of range: allowed 0 < alpha_min < alpha_max < 1"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_input_is_a_value_error_in_python_words(case):
    call, pattern = BAD[case]
    with pytest.raises(ValueError) as e:
        call()
    msg = str(e.value)
    assert re.search(pattern, msg), msg
    assert not LEAKS.search(msg), msg


def test_the_errors_are_the_cli_messages_in_python_words():
    with pytest.raises(ValueError) as e:
        mimic.durations([1, 2, 3], [0.2, 0.6], epsilon=1e-4)
    assert str(e.value) == "alpha: has 2 entries but order has 3 motifs"


def reports_of(t, x):
    l = learner()
    return l.observe_many(t, x), l


def test_any_real_dtype_strides_lists_and_pandas_give_the_same_learning():
    want, l = reports_of(T, X)
    assert l.order == [1, 3, 2]
    strided = np.column_stack([T, X])  # t as a strided column, as r.activity[:, 0] is
    frame = pd.DataFrame(X, columns=["x1", "x2", "x3"])
    for t, x in [
        (strided[:, 0], strided[:, 1:]),
        (pd.Series(T), frame),
        (list(T), X.tolist()),
        (T, np.asfortranarray(X)),
    ]:
        assert reports_of(t, x)[0] == want
    # float32 and integer inputs are converted (they are other numbers, so other learning).
    got, l32 = reports_of(T.astype(np.float32), X.astype(np.float32))
    assert l32.order == [1, 3, 2]
    assert l32.gamma.dtype == np.float64
    ints = mimic.Network(np.array([1, 3, 2], dtype=np.int8), np.array([0.2, 0.6, 0.8], np.float32))
    assert ints.order == [1, 3, 2]
    x = ints.simulate(np.arange(10, dtype=np.int32))
    assert x.dtype == np.float64 and x.shape == (10, 3)
    assert np.array_equal(NET.rhs([0.5, 0.25, 0.25]), NET.rhs(np.array([0.5, 0.25, 0.25], np.float32)))


def test_a_run_activity_column_feeds_a_learner():
    r = mimic.run("configs/paper-3-neurons.toml", periods=6)  # ε = 1e-5
    l = mimic.Learner(1e-5, [0.5] * 3)
    l.observe_many(r.activity[:, 0], r.activity[:, 1:])
    assert l.order == r.summary["learner"]["order"]


def test_a_dict_config_takes_numpy_scalars_and_arrays():
    cfg = {"teacher": {"order": np.array([1, 3, 2]), "alpha": np.array([0.2, 0.6, 0.8])},
           "learner": {"seed": np.int64(1), "gamma0": np.float32(0.5) * np.ones(3)},
           "run": {"periods": np.uint16(6)}}
    plain = {"teacher": {"order": [1, 3, 2], "alpha": [0.2, 0.6, 0.8]},
             "learner": {"seed": 1, "gamma0": [0.5, 0.5, 0.5]}, "run": {"periods": 6}}
    assert mimic.run(cfg).summary == mimic.run(plain).summary
