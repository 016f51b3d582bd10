"""mimic: one machine learns a sequence of behaviours by watching another.

Winner-less-competition (WLC) networks, the learner of Calvo Tapia, Tyukin & Makarov
(Phys. Rev. E 97, 052308, 2018), runs of TOML configs and sweeps, from NumPy. Orders are
1-based like configs; `gamma[j]`/`alpha[j]` belong to motif j + 1; `sigma` is 0-based like
NumPy indexes. Arrays may be of any real dtype and any strides, or lists and pandas objects
(anything `np.asarray` takes); outputs are float64 arrays. Bad input raises ValueError with
the message the `mimic` CLI gives, in Python words. Long calls release the GIL and stop on
Ctrl-C with KeyboardInterrupt. Network, Learner and Run pickle.

>>> import mimic
>>> mimic.durations([1, 3, 2], [0.2, 0.6, 0.8])["observed_order"]
[1, 3, 2]
"""
from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class NotLearnedError(RuntimeError):
    """A run whose learner did not find the teacher's order within its periods (the CLI's exit
    status 1); raised by `run` unless `require_learned=False`."""

    result: "Run"
    """The run as it is, for a look at what was learned."""

def durations(
    order: Sequence[int], alpha: Sequence[float], epsilon: float = 1e-4, time_scale_s: float = 1.0
) -> dict[str, Any]:
    """On-times and period of a network: the keys of `mimic durations`.

    >>> d = durations([1, 2, 3], [0.2, 0.6, 0.8])
    >>> round(d["period"], 1)
    60.7
    """

def calibrate(
    order: Sequence[int],
    durations_s: Sequence[float],
    epsilon: float = 1e-4,
    time_scale_s: Optional[float] = None,
) -> dict[str, Any]:
    """α (and the time scale when not given) for target on-times: the keys of `mimic calibrate`.

    >>> c = calibrate([1, 3, 6, 4, 2, 5], [7.0, 7.1, 4.1, 4.1, 9.4, 11.0])
    >>> sorted(c)[:3]
    ['alpha', 'durations', 'epsilon']
    """

class Network:
    """A WLC network (paper eq. 3–4): a motif order (1-based), α per motif, ε.

    >>> net = Network([1, 3, 2], [0.2, 0.6, 0.8])
    >>> net.simulate(np.linspace(0, 100, 5)).shape
    (5, 3)
    """

    n: int
    order: list[int]
    alpha: list[float]
    epsilon: float
    def __init__(self, order: Sequence[int], alpha: Sequence[float], epsilon: float = 1e-4) -> None: ...
    def simulate(self, t: npt.ArrayLike, x0: Optional[npt.ArrayLike] = None) -> npt.NDArray[np.float64]:
        """x at the times `t` (model units, finite, non-decreasing, ≥ 0, at most 1e8), shape
        (len(t), n), from `x0` (default: the order's first motif on). DOP853 in ln x with dense
        output. Stops on Ctrl-C."""
    def rhs(self, x: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """dx/dt = x ⊙ (1 − ρx) + ε (paper eq. 3)."""
    def __eq__(self, other: object) -> bool: ...

class Learner:
    """The learner of paper sec. IV: observes x(t), rewires σ in at most n − 1 periods and
    tunes γ → α (Theorems 1–3).

    >>> net = Network([1, 3, 2], [0.2, 0.6, 0.8])
    >>> t = np.arange(0, 2000, 0.05)
    >>> learner = Learner(1e-4, [1.6, 0.1, 2.3])
    >>> _ = learner.observe_many(t, net.simulate(t))
    >>> learner.order
    [1, 3, 2]
    """

    sigma: list[int]
    """Each neuron's successor, 0-based."""
    order: Optional[list[int]]
    """The learned cycle (1-based, from motif 1); None until the wiring is learned."""
    wiring: Optional[list[int]]
    """The wiring under test as a cycle when it is one, else None: not yet the learned order."""
    network: Optional[Network]
    """The learned network (order, α = γ, ε); None until the wiring is learned."""
    y: Optional[npt.NDArray[np.float64]]
    """The learner's own activity at the last time observed (own_activity=True only)."""
    activity: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]
    """(t, Y): its own activity at every time observed (own_activity=True only)."""
    gamma: npt.NDArray[np.float64]
    phase: str
    reports: list[dict[str, Any]]
    iterations: Optional[int]
    kappa: Optional[float]
    """κ = min_j ⟨p_j⟩ of the last interval (paper eq. 13), once the wiring is learned."""
    period: Optional[float]
    noise: dict[str, Any]
    """The sensor's noise as estimated: additive, proportional, clipped_at_zero, zero_share,
    quiet_level, quantum, readings (the keys of summary.json's learner.noise)."""
    observed_durations: Optional[list[float]]
    thresholds: list[float]
    def __init__(
        self,
        epsilon: float,
        gamma0: npt.ArrayLike,
        initial_order: Optional[Sequence[int]] = None,
        own_activity: bool = False,
    ) -> None: ...
    def observe(self, t: float, x: npt.ArrayLike) -> Optional[dict[str, Any]]:
        """One observation at model time `t` (finite, after every time observed before); the
        report of an interval that ended, else None."""
    def observe_many(self, t: npt.ArrayLike, X: npt.ArrayLike) -> list[dict[str, Any]]:
        """A whole recording (t strictly increasing, after every time observed before; X of
        shape len(t) × n) in one call, the GIL released; the reports. Stops on Ctrl-C."""

class Run:
    """A finished run: `summary` (summary.json), `arrays` (each CSV output by file stem, also
    as attributes: activity, gamma, learner_activity, teacher_path, …) and `columns`."""

    summary: dict[str, Any]
    arrays: dict[str, npt.NDArray[np.float64]]
    columns: dict[str, list[str]]
    out: Optional[str]
    def __getattr__(self, name: str) -> npt.NDArray[np.float64]: ...

def run(
    config: Union[str, PathLike, dict[str, Any]],
    out: Optional[Union[str, PathLike]] = None,
    periods: Optional[int] = None,
    seed: Optional[int] = None,
    require_learned: bool = True,
) -> Run:
    """Run a config (a path, or a dict with the TOML's structure, NumPy values taken); outputs
    are written only when `out` is given (else to a temporary folder, removed on every way
    out). A run that did not learn the order raises NotLearnedError (with the run as its
    `result`) unless `require_learned=False`. Ctrl-C raises KeyboardInterrupt.

    >>> r = run({"teacher": {"order": [1, 3, 2], "alpha": [0.2, 0.6, 0.8]}, "learner": {}})
    >>> r.summary["learner"]["order"], r.gamma.shape[1]
    ([1, 3, 2], 5)
    """

def sweep(
    n: Sequence[int],
    count: int,
    seed: int = 0,
    alpha_min: float = 0.1,
    alpha_max: float = 0.9,
    epsilon: float = 1e-4,
    dt: float = 0.1,
) -> list[dict[str, Any]]:
    """Random teachers learned in parallel: one dict per teacher, the columns of `mimic sweep`.
    On Ctrl-C the KeyboardInterrupt's `rows` holds the rows finished."""

def sweep_teachers(n: Sequence[int], count: int, seed: int = 0) -> list[tuple[int, int]]:
    """The (n, teacher seed) pairs of a sweep, in row order: hand them out one by one."""

def sweep_teacher(
    n: int,
    teacher_seed: int,
    alpha_min: float = 0.1,
    alpha_max: float = 0.9,
    epsilon: float = 1e-4,
    dt: float = 0.1,
) -> dict[str, Any]:
    """One sweep teacher's row."""

def sweep_csv(
    rows: Sequence[dict[str, Any]],
    alpha_min: float = 0.1,
    alpha_max: float = 0.9,
    epsilon: float = 1e-4,
    dt: float = 0.1,
) -> str:
    """The CSV `mimic sweep --out` writes for the rows of a whole sweep (in row order) made
    with these options, byte for byte."""
