"""The reward audit: does the scenario's reward rank safe driving above reckless driving?

The reference drivers (``sumo_acl.drivers``) run the same test episodes; per N_sv, each
driver's outcome rates, mean return and mean discounted return from the start state (the
scenario's gamma) show what the reward pays for. Two properties must hold for a learner (and
the paper's return-driven bandit) to be steered towards interaction:

- **safety first**: at every N_sv, a driver that collides more earns less;
- **dense pays**: the safest driver's mean return rises with N_sv, so a bandit that follows
  returns can move to the dense arms.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sumo_acl.envs import ENV_IDS
from sumo_acl.evaluation.episodes import Policy, evaluate
from sumo_acl.scenario import Scenario
from sumo_acl.sim.events import OUTCOMES

#: Two mean returns closer than this are a tie, not an ordering (per-episode units).
TIE = 1e-9


@dataclass(frozen=True)
class AuditRow:
    """One driver at one N_sv on one backend."""

    backend: str
    driver: str
    n_sv: int
    episodes: int
    rates: dict[str, float]
    """Share of the episodes per outcome."""
    mean_return: float
    mean_discounted: float
    mean_time: float | None
    """Mean completion time of the successful episodes, s."""


def run_audit(
    scenario: Scenario,
    drivers: Mapping[str, Policy],
    backends: Sequence[str],
    n_sv_values: Sequence[int],
    episodes: int,
    seed: int = 0,
    split: str = "test",
) -> list[AuditRow]:
    """Run each driver (a callable obs -> action) on the same episodes per backend."""
    rows = []
    for backend in backends:
        for name, driver in drivers.items():
            records = evaluate(
                driver, ENV_IDS[backend], scenario, n_sv_values, episodes, seed,
                gamma=scenario.ppo.gamma, split=split,
            )  # fmt: skip
            for n_sv in n_sv_values:
                group = [r for r in records if r.n_sv == n_sv]
                times = [r.time for r in group if r.outcome == "success"]
                rows.append(
                    AuditRow(
                        backend, name, n_sv, len(group),
                        {o: sum(r.outcome == o for r in group) / len(group) for o in OUTCOMES},
                        float(np.mean([r.ret for r in group])),
                        float(np.mean([r.discounted for r in group])),
                        float(np.mean(times)) if times else None,
                    )
                )  # fmt: skip
    return rows


@dataclass(frozen=True)
class Flag:
    """A violated property."""

    backend: str
    n_sv: int
    kind: str
    """"safety" (on the mean return), "safety-discounted", or "dense"."""
    message: str


def audit_flags(rows: Sequence[AuditRow]) -> list[Flag]:
    """Each violation of safety first and of dense pays.

    Safety first is checked on the mean return and on the mean discounted return (what PPO
    maximises with the scenario's gamma); dense pays on the safest driver's mean return.
    """
    flags = []
    backends = sorted({r.backend for r in rows})
    for backend in backends:
        mine = [r for r in rows if r.backend == backend]
        for n_sv in sorted({r.n_sv for r in mine}):
            at = [r for r in mine if r.n_sv == n_sv]
            for a in at:
                for b in at:
                    if a.rates["collision"] <= b.rates["collision"]:
                        continue
                    for kind, what, ra, rb in (
                        ("safety", "return", a.mean_return, b.mean_return),
                        ("safety-discounted", "discounted return", a.mean_discounted,
                         b.mean_discounted),
                    ):  # fmt: skip
                        if ra > rb + TIE:
                            flags.append(Flag(backend, n_sv, kind, (
                                f"{a.driver} collides more ({100 * a.rates['collision']:.1f}% "
                                f"vs {100 * b.rates['collision']:.1f}%) but its mean {what} is "
                                f"higher than {b.driver}'s ({ra:.2f} vs {rb:.2f})"
                            )))  # fmt: skip
        safest = safest_driver(mine)
        curve = sorted((r.n_sv, r.mean_return) for r in mine if r.driver == safest)
        for (n0, r0), (n1, r1) in itertools.pairwise(curve):
            if r1 < r0 - TIE:
                flags.append(Flag(backend, n1, "dense", (
                    f"the safest driver ({safest}) earns less at N_sv = {n1} than at {n0} "
                    f"({r1:.2f} vs {r0:.2f}): a return-driven bandit is pushed to sparse arms"
                )))  # fmt: skip
    return flags


def safest_driver(rows: Sequence[AuditRow]) -> str:
    """The driver with the lowest mean collision rate over N_sv (ties: more successes)."""
    drivers = sorted({r.driver for r in rows})

    def key(d: str) -> tuple[float, float]:
        mine = [r for r in rows if r.driver == d]
        collision = float(np.mean([r.rates["collision"] for r in mine]))
        return (collision, -float(np.mean([r.rates["success"] for r in mine])))

    return min(drivers, key=key)


def format_audit(rows: Sequence[AuditRow], flags: Sequence[Flag]) -> str:
    """A plain-text table per backend, then the flags (or that there are none)."""
    lines = []
    for backend in sorted({r.backend for r in rows}):
        lines.append(f"{backend}: per N_sv, outcome rates %, mean return, mean discounted return")
        lines.append(
            f"{'driver':>8} {'N_sv':>4} {'ep':>4} {'success':>7} {'collis.':>7} "
            f"{'timeout':>7} {'return':>8} {'disc.':>8} {'t_succ':>6}"
        )
        for r in (r for r in rows if r.backend == backend):
            t = f"{r.mean_time:6.1f}" if r.mean_time is not None else f"{'-':>6}"
            lines.append(
                f"{r.driver:>8} {r.n_sv:>4} {r.episodes:>4} {100 * r.rates['success']:7.1f} "
                f"{100 * r.rates['collision']:7.1f} {100 * r.rates['timeout']:7.1f} "
                f"{r.mean_return:8.2f} {r.mean_discounted:8.2f} {t}"
            )
    verdict = ":" if flags else ": the reward ranks safety first and pays dense arms"
    lines.append(f"{len(flags)} flag{'s' if len(flags) != 1 else ''}{verdict}")
    lines += [f"  {f.backend} N_sv={f.n_sv}: {f.message}" for f in flags]
    return "\n".join(lines)
