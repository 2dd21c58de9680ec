"""Sample efficiency from learning curves: test success of each snapshot against training.

A run's ``evals.csv`` (``sumo-acl evaluate --snapshots``) gives, per snapshot, the outcome
counts at each N_sv tested. Its curve is the mean success over those N_sv (each N_sv weighs the
same) and the success at N_sv = 6, against training episodes and env steps. The efficiency of
a method is, per threshold, the training episodes (and env steps) its seeds needed to first
reach that mean success, with a 95% t-interval across seeds; a seed that never reached it is
counted, not averaged in.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sumo_acl.evaluation.curves import CurvePoint
from sumo_acl.evaluation.stats import t_interval

#: Mean test success thresholds of the efficiency table.
THRESHOLDS = (0.90, 0.95)
DENSEST = 6


@dataclass(frozen=True)
class Curve:
    """One run's learning curve, one entry per snapshot in training order."""

    episodes: np.ndarray
    steps: np.ndarray
    mean_success: np.ndarray
    """Mean over the N_sv tested of each N_sv's success rate."""
    success_densest: np.ndarray
    """Success rate at N_sv = 6 (NaN where it was not tested)."""


def curve(points: Sequence[CurvePoint]) -> Curve:
    """The curve of one run's ``evals.csv`` points; every snapshot must test the same N_sv."""
    by: dict[tuple[int, int], dict[int, float]] = {}
    for p in points:
        by.setdefault((p.episode, p.step), {})[p.n_sv] = p.counts["success"] / p.episodes
    if not by:
        raise ValueError("no evaluation points")
    keys = sorted(by)
    tested = {frozenset(by[k]) for k in keys}
    if len(tested) != 1:
        raise ValueError("the snapshots were tested on different N_sv; evaluate them anew")
    return Curve(
        np.array([k[0] for k in keys]),
        np.array([k[1] for k in keys]),
        np.array([np.mean(list(by[k].values())) for k in keys]),
        np.array([by[k].get(DENSEST, np.nan) for k in keys]),
    )


def first_reach(c: Curve, threshold: float) -> tuple[int, int] | None:
    """(episodes, env steps) of the first snapshot at or above ``threshold``, else None."""
    hits = np.flatnonzero(c.mean_success >= threshold - 1e-12)
    if not hits.size:
        return None
    return int(c.episodes[hits[0]]), int(c.steps[hits[0]])


@dataclass(frozen=True)
class Reach:
    """A method's seeds against one threshold."""

    seeds: int
    reached: int
    episodes: tuple[float, float | None, float | None] | None
    """Mean, 95% t-interval low and high of the episodes of the seeds that reached it."""
    steps: tuple[float, float | None, float | None] | None


def reach(curves: Sequence[Curve], threshold: float) -> Reach:
    """How many seeds reached ``threshold``, and when (over those that did)."""
    hits = [h for h in (first_reach(c, threshold) for c in curves) if h is not None]
    if not hits:
        return Reach(len(curves), 0, None, None)
    e = t_interval([float(h[0]) for h in hits])
    s = t_interval([float(h[1]) for h in hits])
    return Reach(len(curves), len(hits), (e.mean, e.low, e.high), (s.mean, s.low, s.high))


def _number(x: tuple[float, float | None, float | None]) -> str:
    mean, low, high = x
    if low is None or high is None:
        return f"{mean:,.0f}"
    return f"{mean:,.0f} [{max(low, 0.0):,.0f}, {high:,.0f}]"


def format_reach(r: Reach) -> str:
    """A table cell: episodes and env steps, or "not reached" with the count of seeds."""
    if r.episodes is None or r.steps is None:
        return f"not reached (0 of {r.seeds} seeds)"
    text = f"{_number(r.episodes)} ep. / {_number(r.steps)} steps"
    if r.reached < r.seeds:
        text = f"not reached by {r.seeds - r.reached} of {r.seeds} seeds; the others: {text}"
    return text


def efficiency_rows(
    curves: Mapping[str, Sequence[Curve]], thresholds: Sequence[float] = THRESHOLDS
) -> list[tuple[str, list[str]]]:
    """(method, one cell per threshold) in the mapping's order."""
    return [(m, [format_reach(reach(cs, t)) for t in thresholds]) for m, cs in curves.items()]


def on_grid(
    curves: Sequence[Curve], values: str, x: str = "episodes"
) -> tuple[np.ndarray, np.ndarray]:
    """Each seed's curve interpolated on a common grid of ``x`` (up to the shortest run).

    ``values`` is "mean_success" or "success_densest"; returns (grid, (seeds, grid) values).
    """
    end = min(float(getattr(c, x)[-1]) for c in curves)
    start = max(float(getattr(c, x)[0]) for c in curves)
    grid = np.linspace(start, end, 101)
    rows = [np.interp(grid, getattr(c, x), getattr(c, values)) for c in curves]
    return grid, np.stack(rows)
