"""Report cells: evaluations grouped by method and backends, and the rate of each cell.

A cell is the rate of one outcome at one N_sv over the evaluations of one method: the mean of
the per-seed rates with a 95% t-interval across seeds (each evaluation is one training seed),
and all seeds' episodes pooled with the Wilson 95% interval.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sumo_acl.drivers import DRIVERS
from sumo_acl.evaluation.episodes import EpisodeRecord
from sumo_acl.evaluation.output import EvalSettings
from sumo_acl.evaluation.paper import PAPER_NAMES
from sumo_acl.evaluation.stats import Rate, SeedInterval, t_interval, wilson

#: Backends in the order the report lists them; the first is the main one.
BACKEND_ORDER = ("sumo", "highway")
#: A reference driver's "method" in the tables.
DRIVER_PREFIX = "driver:"


@dataclass(frozen=True)
class EvalResult:
    """One evaluation folder."""

    folder: Path
    settings: EvalSettings
    records: list[EpisodeRecord]

    @property
    def method(self) -> str:
        """The training method, ``driver:NAME`` for a reference driver, or the policy's name."""
        if self.settings.driver:
            return DRIVER_PREFIX + self.settings.driver
        return self.settings.method or Path(self.settings.policy).name

    @property
    def is_reference(self) -> bool:
        """Whether this evaluated a reference driver (no training, no training backend)."""
        return bool(self.settings.driver)

    @property
    def train_backend(self) -> str:
        """The backend the policy was trained on ("?" if unknown)."""
        return self.settings.train_backend or "?"


@dataclass(frozen=True)
class Cell:
    """A rate over the seeds of one method at one N_sv."""

    seeds: SeedInterval
    """Mean of the per-seed rates, with a 95% t-interval."""
    pooled: Rate
    """All seeds' episodes together, with the Wilson 95% interval."""


def rate_of(records: Sequence[EpisodeRecord], outcome: str) -> Rate:
    """The share of ``records`` that ended in ``outcome``, with its Wilson 95% interval."""
    return wilson(sum(r.outcome == outcome for r in records), len(records))


def cell(evals: Sequence[EvalResult], n_sv: int, outcome: str) -> Cell | None:
    """The rate of ``outcome`` at ``n_sv`` over the evaluations (None if none tested it)."""
    groups = [[r for r in e.records if r.n_sv == n_sv] for e in evals]
    groups = [g for g in groups if g]
    if not groups:
        return None
    pooled = [r for g in groups for r in g]
    return Cell(t_interval([rate_of(g, outcome).value for g in groups]), rate_of(pooled, outcome))


def mean_success_time(evals: Sequence[EvalResult], n_sv: int) -> float | None:
    """Mean completion time of the successes at ``n_sv``, s: the mean over the evaluations.

    Each evaluation (training seed) weighs the same; None if none succeeded there.
    """
    per_seed = []
    for e in evals:
        times = [r.time for r in e.records if r.n_sv == n_sv and r.outcome == "success"]
        if times:
            per_seed.append(float(np.mean(times)))
    return float(np.mean(per_seed)) if per_seed else None


def mean_hard_braking(evals: Sequence[EvalResult], n_sv: int) -> float | None:
    """SVs per episode the EV made brake hard at ``n_sv``: the mean over the evaluations.

    Each evaluation (training seed) weighs the same; None if none measured it (older files).
    """
    per_seed = []
    for e in evals:
        counts = [r.hard_braking for r in e.records if r.n_sv == n_sv]
        measured = [c for c in counts if c is not None]
        if measured:
            per_seed.append(float(np.mean(measured)))
    return float(np.mean(per_seed)) if per_seed else None


@dataclass
class Group:
    """The evaluations of one method trained on one backend and tested on another."""

    train_backend: str
    test_backend: str
    method: str
    evals: list[EvalResult] = field(default_factory=list)

    @property
    def n_sv(self) -> list[int]:
        """The N_sv values tested."""
        return sorted({r.n_sv for e in self.evals for r in e.records})


def method_order(methods: Iterable[str]) -> list[str]:
    """The paper's methods in the paper's order, then any others sorted."""
    methods = set(methods)
    return [m for m in PAPER_NAMES if m in methods] + sorted(methods - set(PAPER_NAMES))


def backend_order(backends: Iterable[str]) -> list[str]:
    """The known backends, the main one first, then any others sorted."""
    backends = set(backends)
    return [b for b in BACKEND_ORDER if b in backends] + sorted(backends - set(BACKEND_ORDER))


def group(evals: Sequence[EvalResult]) -> dict[tuple[str, str], list[Group]]:
    """Evaluations by (trained on, tested on), then by method in the paper's order.

    Reference drivers, trained on nothing, follow the methods under every (trained on, tested
    on) pair whose test backend they were run on.
    """
    by: dict[tuple[str, str, str], Group] = {}
    references: dict[tuple[str, str], Group] = {}
    for e in evals:
        if e.is_reference:
            key2 = (e.settings.backend, e.method)
            references.setdefault(key2, Group("-", *key2)).evals.append(e)
            continue
        key = (e.train_backend, e.settings.backend, e.method)
        by.setdefault(key, Group(*key)).evals.append(e)
    pairs = {k[:2] for k in by}
    # A backend only reference drivers were tested on gets a table of its own.
    pairs |= {(test, test) for test, _ in references if all(sb != test for _, sb in pairs)}
    trains = backend_order(k[0] for k in pairs)
    tests = backend_order(k[1] for k in pairs)
    # Same-backend results first (the main one, then the other), then the crossed ones.
    combos = sorted(pairs, key=lambda c: (c[0] != c[1], trains.index(c[0]), tests.index(c[1])))
    drivers = sorted(references, key=lambda k: driver_rank(k[1]))
    out: dict[tuple[str, str], list[Group]] = {}
    for combo in combos:
        methods = method_order(m for (tb, sb, m) in by if (tb, sb) == combo)
        out[combo] = [by[(combo[0], combo[1], m)] for m in methods]
        out[combo] += [references[k] for k in drivers if k[0] == combo[1]]
    return out


def driver_rank(method: str) -> tuple[int, str]:
    """Reference drivers in the order of ``sumo_acl.drivers.DRIVERS``, unknown ones after."""
    name = method.removeprefix(DRIVER_PREFIX)
    return (DRIVERS.index(name) if name in DRIVERS else len(DRIVERS), name)
