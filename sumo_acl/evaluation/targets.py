"""The project's targets, checked on the report's main table (SUMO, means over seeds).

- RD-ACPPO (Exp): success >= 97% at every N_sv and collisions <= 2% at N_sv = 6;
- every learned method at least 15 points above the ``faster`` driver's success at N_sv = 6;
- RD-ACPPO (Exp) level with the ``gap`` rule at every N_sv (its mean success not below the
  lower end of the rule's Wilson interval), and quicker wherever the rule waits (its mean
  completion time more than a second above its own at N_sv = 0);
- at N_sv = 6, at most 24.5% of RD-ACPPO (Exp)'s episodes with a minimum TTC below 3 s (half of
  the 49% before the reward was re-chosen).

A target whose data is missing (no such method, no driver row, no SSM) is "not checked".

The steady track's targets (:func:`check_steady_targets`, traffic that never clears):

- RD-ACPPO (Exp)'s success at every N_sv at least every reference driver's (its mean over
  seeds not below the lower end of the driver's Wilson interval);
- its mean success over N_sv at least 95%, and collisions at most 3% at every N_sv;
- no more SVs made to brake hard per episode (mean over N_sv) than the best rule (of the gap
  rules, the one with the highest mean success).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from sumo_acl.evaluation.cells import (
    DRIVER_PREFIX,
    Group,
    cell,
    mean_hard_braking,
    mean_success_time,
    rate_of,
)
from sumo_acl.evaluation.episodes import TTC_CONFLICT_S

MAIN_METHOD = "rd-acppo-exp"
MIN_SUCCESS = 0.97
MAX_COLLISION_6 = 0.02
ABOVE_FASTER_6 = 0.15
#: The rule "waits" at an N_sv where its mean time exceeds its own at N_sv = 0 by this, s.
WAITING_S = 1.0
MAX_TTC_SHARE_6 = 0.245
#: The targets speak of every N_sv.
ALL_N_SV = tuple(range(7))
#: Steady track: mean success over N_sv, and collisions at every N_sv.
STEADY_MEAN_SUCCESS = 0.95
STEADY_MAX_COLLISION = 0.03
#: The rules the steady track's hard-braking target compares with (the best of them).
GAP_RULES = ("gap", "gap-steady")


@dataclass(frozen=True)
class TargetCheck:
    """One target: what it asks, the figures it was judged on, and whether it is met."""

    target: str
    figures: str
    met: bool | None
    """None: the data to check it is missing."""


def _by_method(groups: Sequence[Group]) -> dict[str, Group]:
    return {g.method: g for g in groups}


def _success(g: Group, n_sv: int) -> float | None:
    c = cell(g.evals, n_sv, "success")
    return None if c is None else c.seeds.mean


def _pct(x: float) -> str:
    return f"{100 * x:.1f}"


def check_targets(groups: Sequence[Group]) -> list[TargetCheck]:
    """Each target's check on one (trained on, tested on) table's groups."""
    by = _by_method(groups)
    main = by.get(MAIN_METHOD)
    n_svs = sorted({n for g in groups for n in g.n_sv})
    return [_success_target(main), _faster_target(by), _gap_target(main, by, n_svs),
            _ttc_target(main)]  # fmt: skip


def _success_target(main: Group | None) -> TargetCheck:
    what = "RD-ACPPO (Exp): success ≥ 97% at every N_sv, collisions ≤ 2% at N_sv = 6"
    missing = [n for n in ALL_N_SV if main is None or n not in main.n_sv]
    if main is None or missing:
        return TargetCheck(what, f"no RD-ACPPO (Exp) evaluation at N_sv {missing}", None)
    success = {n: _success(main, n) for n in ALL_N_SV}
    collision = cell(main.evals, 6, "collision")
    assert collision is not None  # 6 is in main.n_sv
    worst = min((s, n) for n, s in success.items() if s is not None)
    met = worst[0] >= MIN_SUCCESS and collision.seeds.mean <= MAX_COLLISION_6
    figures = (f"lowest success {_pct(worst[0])}% (N_sv = {worst[1]}); collisions at 6: "
               f"{_pct(collision.seeds.mean)}%")  # fmt: skip
    return TargetCheck(what, figures, met)


def _faster_target(by: dict[str, Group]) -> TargetCheck:
    what = "every learned method ≥ 15 points above the *faster* driver at N_sv = 6"
    faster = by.get(DRIVER_PREFIX + "faster")
    learned = [g for m, g in by.items() if not m.startswith(DRIVER_PREFIX) and 6 in g.n_sv]
    if faster is None or 6 not in faster.n_sv or not learned:
        return TargetCheck(what, "no *faster* driver row or no learned method at N_sv = 6", None)
    base = _success(faster, 6)
    assert base is not None
    margins = {g.method: (_success(g, 6) or 0.0) - base for g in learned}
    worst = min(margins, key=lambda m: margins[m])
    figures = (f"*faster* {_pct(base)}%; smallest margin {_pct(margins[worst])} points "
               f"({worst})")  # fmt: skip
    return TargetCheck(what, figures, margins[worst] >= ABOVE_FASTER_6 - 1e-12)


def _gap_target(main: Group | None, by: dict[str, Group], n_svs: list[int]) -> TargetCheck:
    what = ("RD-ACPPO (Exp) level with the *gap* rule at every N_sv (within its Wilson "
            "interval), quicker where the rule waits")  # fmt: skip
    gap = by.get(DRIVER_PREFIX + "gap")
    if main is None or gap is None:
        return TargetCheck(what, "no RD-ACPPO (Exp) or no *gap* driver row", None)
    below, slower, compared = [], [], 0
    rule_base = mean_success_time(gap.evals, 0)
    for n in n_svs:
        mine = _success(main, n)
        records = [r for e in gap.evals for r in e.records if r.n_sv == n]
        if mine is None or not records:
            continue
        compared += 1
        if mine < rate_of(records, "success").low - 1e-12:
            below.append(n)
        rule_t, my_t = mean_success_time(gap.evals, n), mean_success_time(main.evals, n)
        waits = rule_t is not None and rule_base is not None and rule_t > rule_base + WAITING_S
        if waits and (my_t is None or not my_t < rule_t):  # type: ignore[operator]
            slower.append(n)
    if not compared:
        return TargetCheck(what, "no N_sv tested by both", None)
    figures = (f"below the rule's interval at N_sv {below or 'none'}; not quicker where the "
               f"rule waits at N_sv {slower or 'none'}")  # fmt: skip
    return TargetCheck(what, figures, not below and not slower)


def _ttc_target(main: Group | None) -> TargetCheck:
    what = "RD-ACPPO (Exp): ≤ 24.5% of episodes at N_sv = 6 with minimum TTC < 3 s"
    if main is None or not all(e.settings.ssm for e in main.evals):
        return TargetCheck(what, "no RD-ACPPO (Exp) evaluation with SSM", None)
    records = [r for e in main.evals for r in e.records if r.n_sv == 6]
    if not records:
        return TargetCheck(what, "no RD-ACPPO (Exp) episode at N_sv = 6", None)
    close = sum(math.isfinite(r.min_ttc) and r.min_ttc < TTC_CONFLICT_S for r in records)
    share = close / len(records)
    return TargetCheck(what, f"{_pct(share)}% of {len(records)} episodes", share <= MAX_TTC_SHARE_6)


def check_steady_targets(groups: Sequence[Group]) -> list[TargetCheck]:
    """The steady track's targets on one (trained on, tested on) table's groups."""
    by = _by_method(groups)
    main = by.get(MAIN_METHOD)
    missing = [n for n in ALL_N_SV if main is None or n not in main.n_sv]
    if main is None or missing:
        note = f"no RD-ACPPO (Exp) evaluation at N_sv {missing}"
        return [TargetCheck(what, note, None) for what in _STEADY_TARGETS]
    return [_drivers_target(main, by), _steady_success_target(main), _braking_target(main, by)]


_STEADY_TARGETS = (
    "RD-ACPPO (Exp): success at every N_sv ≥ every reference driver's (within its Wilson interval)",
    "RD-ACPPO (Exp): mean success over N_sv ≥ 95%, collisions ≤ 3% at every N_sv",
    "RD-ACPPO (Exp): SVs made to brake hard per episode ≤ the best gap rule's",
)


def _drivers_target(main: Group, by: dict[str, Group]) -> TargetCheck:
    drivers = {m: g for m, g in by.items() if m.startswith(DRIVER_PREFIX)}
    if not drivers:
        return TargetCheck(_STEADY_TARGETS[0], "no reference driver row", None)
    below = []
    for name, g in sorted(drivers.items()):
        for n in ALL_N_SV:
            records = [r for e in g.evals for r in e.records if r.n_sv == n]
            mine = _success(main, n)
            if records and mine is not None and mine < rate_of(records, "success").low - 1e-12:
                below.append(f"{name.removeprefix(DRIVER_PREFIX)} at {n}")
    figures = f"below a driver's interval: {', '.join(below) or 'nowhere'}"
    return TargetCheck(_STEADY_TARGETS[0], figures, not below)


def _steady_success_target(main: Group) -> TargetCheck:
    success = [_success(main, n) or 0.0 for n in ALL_N_SV]
    collisions = {n: c.seeds.mean for n in ALL_N_SV if (c := cell(main.evals, n, "collision"))}
    mean = sum(success) / len(success)
    worst = max(collisions, key=lambda n: collisions[n])
    figures = (f"mean success {_pct(mean)}%; most collisions {_pct(collisions[worst])}% "
               f"(N_sv = {worst})")  # fmt: skip
    met = mean >= STEADY_MEAN_SUCCESS - 1e-12 and collisions[worst] <= STEADY_MAX_COLLISION + 1e-12
    return TargetCheck(_STEADY_TARGETS[1], figures, met)


def _mean_over_n_sv(values: list[float | None]) -> float | None:
    known = [v for v in values if v is not None]
    return sum(known) / len(known) if len(known) == len(values) else None


def _braking_target(main: Group, by: dict[str, Group]) -> TargetCheck:
    rules = [by[DRIVER_PREFIX + r] for r in GAP_RULES if DRIVER_PREFIX + r in by]
    mine = _mean_over_n_sv([mean_hard_braking(main.evals, n) for n in ALL_N_SV])
    if not rules or mine is None:
        return TargetCheck(_STEADY_TARGETS[2], "no gap rule row or no hard-braking count", None)

    def mean_success(g: Group) -> float:
        return sum(_success(g, n) or 0.0 for n in ALL_N_SV) / len(ALL_N_SV)

    best = max(rules, key=mean_success)
    theirs = _mean_over_n_sv([mean_hard_braking(best.evals, n) for n in ALL_N_SV])
    if theirs is None:
        return TargetCheck(_STEADY_TARGETS[2], "the best rule has no hard-braking count", None)
    name = best.method.removeprefix(DRIVER_PREFIX)
    figures = f"{mine:.2f} against {theirs:.2f} ({name}, the best rule)"
    return TargetCheck(_STEADY_TARGETS[2], figures, mine <= theirs + 1e-12)


def format_targets(checks: Sequence[TargetCheck]) -> str:
    """A markdown table: target, figures, met / not met / not checked."""
    verdict = {True: "met", False: "**not met**", None: "not checked"}
    lines = ["| target | figures | |", "|---|---|---|"]
    lines += [f"| {c.target} | {c.figures} | {verdict[c.met]} |" for c in checks]
    return "\n".join(lines)
