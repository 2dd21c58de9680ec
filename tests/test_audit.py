"""The reward audit: its flags on hand-made rows, and the command on SUMO."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from sumo_acl.cli import main
from sumo_acl.evaluation.audit import AuditRow, audit_flags, format_audit, safest_driver


def row(driver: str, n_sv: int, collision: float, ret: float, disc: float) -> AuditRow:
    rates = {"success": 1 - collision, "collision": collision, "offroad": 0.0, "timeout": 0.0}
    return AuditRow("sumo", driver, n_sv, 10, rates, ret, disc, 12.0)


def test_flags_a_riskier_driver_that_earns_more_and_a_falling_safe_return() -> None:
    rows = [
        row("gap", 0, 0.0, 10.0, 3.0), row("gap", 1, 0.0, 12.0, 2.0), row("gap", 2, 0.0, 11.0, 2.5),
        row("faster", 0, 0.0, 10.0, 3.0), row("faster", 1, 0.2, 11.0, 4.0),
        row("faster", 2, 0.3, 15.0, 1.0),
    ]  # fmt: skip
    assert safest_driver(rows) == "gap"
    flags = audit_flags(rows)
    got = sorted((f.n_sv, f.kind) for f in flags)
    # N_sv 1: faster earns less but more discounted; N_sv 2: more, less discounted, and gap's
    # return fell from 12 to 11.
    assert got == [(1, "safety-discounted"), (2, "dense"), (2, "safety")]
    text = format_audit(rows, flags)
    assert "3 flags:" in text and "faster collides more (30.0% vs 0.0%)" in text
    # Equal collision rates never flag, whatever the returns.
    assert audit_flags([row("a", 0, 0.1, 1.0, 1.0), row("b", 0, 0.1, 9.0, 9.0)]) == []
    fine = [row("gap", n, 0.0, 10.0 + n, 3.0) for n in range(3)]
    assert audit_flags(fine) == [] and "0 flags: the reward ranks safety first" in format_audit(
        fine, []
    )


def test_reward_audit_command_runs_every_driver(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["reward-audit", "--backend", "sumo", "--episodes", "3", "--n-sv", "0,6"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    table = [
        ln.split() for ln in out.splitlines() if ln.split()[:1] in (["keep"], ["faster"], ["gap"])
    ]
    assert [(t[0], t[1], t[2]) for t in table] == [
        (d, n, "3") for d in ("keep", "faster", "gap") for n in ("0", "6")
    ]
    # Alone on the junction every driver succeeds; the discounted return is below the return.
    for t in table[::2]:
        assert float(t[3]) == 100.0 and float(t[7]) < float(t[6])


def test_reward_audit_bad_backend(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reward-audit", "--backend", "carla"]) == 2
    assert "--backend 'carla': give one or more of highway, sumo" in capsys.readouterr().err


def test_the_fixed_track_ranks_safety_first_and_pays_dense_arms_on_sumo(repo: Path) -> None:
    """The reference drivers on SUMO under scenarios/fixed.toml (the reward's own search)."""
    from sumo_acl.drivers import DRIVERS, make_driver
    from sumo_acl.evaluation.audit import run_audit
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario(repo / "scenarios" / "fixed.toml")
    drivers = {name: make_driver(name, scenario) for name in DRIVERS}
    rows = run_audit(scenario, drivers, ["sumo"], range(7), 30, seed=0)
    safest = safest_driver(rows)
    assert safest == "gap"
    for n_sv in range(7):
        at = {r.driver: r for r in rows if r.n_sv == n_sv}
        for other in at.values():
            if other.rates["collision"] > at[safest].rates["collision"]:
                # (a) on the return and on the discounted return PPO maximises with gamma
                assert at[safest].mean_return > other.mean_return, (n_sv, other.driver)
                assert at[safest].mean_discounted > other.mean_discounted, (n_sv, other.driver)
    # The blind drivers do collide at N_sv >= 3 on these scenes, so (a) is not vacuous there.
    assert all(r.rates["collision"] > 0 for r in rows if r.driver == "faster" and r.n_sv >= 3)
    # (b) the safe driver's mean return rises with N_sv: the bandit can follow it to dense arms.
    curve = [r.mean_return for r in sorted(rows, key=lambda r: r.n_sv) if r.driver == safest]
    assert all(b > a for a, b in itertools.pairwise(curve)), curve
    assert audit_flags(rows) == []


def test_in_steady_traffic_the_reward_never_pays_a_collision_for_nothing(repo: Path) -> None:
    """scenarios/paper.toml (steady traffic): where a driver collides more and arrives no more
    often than another, it earns less (return and discounted return). Waiting out the traffic
    is no longer safe and free: ``gap`` times out where ``gap-steady`` arrives, and the reward
    may prefer the latter despite a few collisions (the audit's "safety" flag then fires)."""
    from sumo_acl.drivers import DRIVERS, make_driver
    from sumo_acl.evaluation.audit import run_audit
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario(repo / "scenarios" / "paper.toml")
    assert scenario.traffic.mode == "steady"
    drivers = {name: make_driver(name, scenario) for name in DRIVERS}
    rows = run_audit(scenario, drivers, ["sumo"], (0, 3, 6), 20, seed=0)
    compared = 0
    for n_sv in (0, 3, 6):
        at = {r.driver: r for r in rows if r.n_sv == n_sv}
        for a in at.values():
            for b in at.values():
                worse = a.rates["collision"] > b.rates["collision"]
                if worse and a.rates["success"] <= b.rates["success"]:
                    compared += 1
                    assert a.mean_return < b.mean_return, (n_sv, a.driver, b.driver)
                    assert a.mean_discounted < b.mean_discounted, (n_sv, a.driver, b.driver)
    assert compared >= 3  # faster and keep collide without arriving more often
