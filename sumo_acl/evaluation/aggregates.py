"""Aggregates of final test success a reviewer can trust, computed with rliable.

Per method, the success rates of its training seeds at each N_sv form a (seeds x N_sv) score
matrix. rliable gives the interquartile mean (IQM) over all of its cells and the probability
of improvement P(X > Y) of one method over another (the chance that a random seed of X beats a
random seed of Y on a random N_sv), each with a stratified-bootstrap 95% interval (seeds
resampled within each N_sv). An ordering is stated only where an interval says so: a
P(X > Y) interval entirely above (or below) 0.5.
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from sumo_acl.evaluation.cells import DRIVER_PREFIX, Group, cell

#: Bootstrap resamples: rliable's default is 50000; 2000 gives the 95% bounds to about 0.01.
REPS = 2000
MAIN_METHOD = "rd-acppo-exp"


@dataclass(frozen=True)
class Estimate:
    """A point estimate with its 95% interval."""

    value: float
    low: float
    high: float


def score_matrix(g: Group, n_svs: Sequence[int]) -> np.ndarray:
    """(seeds, N_sv) success rates of a method's evaluations (one row per training seed)."""
    rows = []
    for e in g.evals:
        row = []
        for n in n_svs:
            c = cell([e], n, "success")
            if c is None:
                raise ValueError(f"{e.folder}: no test episodes at N_sv = {n}")
            row.append(c.seeds.mean)
        rows.append(row)
    return np.asarray(rows, dtype=float)


def scores(groups: Sequence[Group]) -> dict[str, np.ndarray]:
    """Score matrices of the learned methods, over the N_sv every evaluation of them tested.

    Reference drivers have no training seeds and are left out; empty if no N_sv is common.
    """
    learned = [g for g in groups if not g.method.startswith(DRIVER_PREFIX)]
    tested = [{r.n_sv for r in e.records} for g in learned for e in g.evals]
    n_svs = sorted(set.intersection(*tested)) if tested else []
    if not n_svs:
        return {}
    return {g.method: score_matrix(g, n_svs) for g in learned}


@contextlib.contextmanager
def _seeded(seed: int) -> Iterator[np.random.RandomState]:
    """A seeded RandomState for rliable, and numpy's global generator seeded alike.

    rliable 1.2's stratified bootstrap draws its indices from ``np.random`` (the global
    generator), not from the ``random_state`` it is given, so the global state is seeded for
    the call and restored after it; arch's warning about ``random_state`` is silenced.
    """
    saved = np.random.get_state()
    np.random.seed(seed)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="random_state is deprecated")
            yield np.random.RandomState(seed)
    finally:
        np.random.set_state(saved)


def _estimates(point: dict, interval: dict) -> dict[str, Estimate]:
    return {
        k: Estimate(float(point[k][0]), float(interval[k][0][0]), float(interval[k][1][0]))
        for k in point
    }


def iqm(matrices: dict[str, np.ndarray], reps: int = REPS, seed: int = 0) -> dict[str, Estimate]:
    """IQM over seeds x N_sv of each method, with its stratified-bootstrap 95% interval."""
    from rliable import library, metrics

    def func(x: np.ndarray) -> np.ndarray:
        return np.array([metrics.aggregate_iqm(x)])

    with _seeded(seed) as rs:
        point, interval = library.get_interval_estimates(matrices, func, reps=reps, random_state=rs)
    return _estimates(point, interval)


def improvement(
    matrices: dict[str, np.ndarray], of: str = MAIN_METHOD, reps: int = REPS, seed: int = 0
) -> dict[str, Estimate]:
    """P(``of`` > each other method), with its stratified-bootstrap 95% interval."""
    from rliable import library, metrics

    if of not in matrices:
        return {}
    pairs = {m: [matrices[of], x] for m, x in matrices.items() if m != of}
    if not pairs:
        return {}

    def func(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.array([metrics.probability_of_improvement(x, y)])

    with _seeded(seed) as rs:
        point, interval = library.get_interval_estimates(pairs, func, reps=reps, random_state=rs)
    return _estimates(point, interval)


def verdict(p: Estimate) -> str:
    """What a probability-of-improvement interval lets one say."""
    if p.low > 0.5:
        return "better"
    if p.high < 0.5:
        return "worse"
    return "no ordering (the interval spans 0.5)"
