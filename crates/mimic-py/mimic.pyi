"""mimic: one machine learns a sequence of behaviours by watching another.

Winner-less-competition (WLC) networks, the learner of Calvo Tapia, Tyukin & Makarov
(Phys. Rev. E 97, 052308, 2018), runs of TOML configs and sweeps, from NumPy. Orders are
1-based like configs; `gamma[j]`/`alpha[j]` belong to motif j + 1; `sigma` is 0-based like
NumPy indexes. Bad input raises ValueError with the message the `mimic` CLI gives.

>>> import mimic
>>> mimic.durations([1, 3, 2], [0.2, 0.6, 0.8])["observed_order"]
[1, 3, 2]
"""
from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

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
    def simulate(
        self, t: npt.NDArray[np.float64], x0: Optional[Sequence[float]] = None
    ) -> npt.NDArray[np.float64]:
        """x at the times `t` (model units, non-decreasing, ≥ 0), shape (len(t), n), from `x0`
        (default: the order's first motif on). DOP853 in ln x with dense output."""
    def rhs(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """dx/dt = x ⊙ (1 − ρx) + ε (paper eq. 3)."""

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
    order: Optional[list[int]]
    gamma: npt.NDArray[np.float64]
    phase: str
    reports: list[dict[str, Any]]
    iterations: Optional[int]
    kappa: Optional[float]
    period: Optional[float]
    noise: dict[str, Any]
    """The sensor's noise as estimated: additive, proportional, clipped_at_zero, zero_share,
    quiet_level, quantum, readings (the keys of summary.json's learner.noise)."""
    observed_durations: Optional[list[float]]
    thresholds: list[float]
    def __init__(
        self, epsilon: float, gamma0: Sequence[float], initial_order: Optional[Sequence[int]] = None
    ) -> None: ...
    def observe(self, t: float, x: npt.NDArray[np.float64]) -> Optional[dict[str, Any]]:
        """One observation at model time `t`; the report of an interval that ended, else None."""
    def observe_many(
        self, t: npt.NDArray[np.float64], X: npt.NDArray[np.float64]
    ) -> list[dict[str, Any]]:
        """A whole recording (len(t) × n) in one call, the GIL released; the reports."""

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
) -> Run:
    """Run a config (a path, or a dict with the TOML's structure); outputs are written only
    when `out` is given.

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
    """Random teachers learned in parallel: one dict per teacher, the columns of `mimic sweep`."""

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
