"""Reference drivers: the gap rule on hand-built observations, and evaluation of a driver."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from tracks import FIXED_TOML, load_fixed

from sumo_acl.cli import main
from sumo_acl.drivers import DRIVERS, ConstantDriver, GapAcceptanceDriver, GapSettings, make_driver
from sumo_acl.drivers.gap import FASTER, SLOWER, STEADY_TRAFFIC
from sumo_acl.evaluation import eval_seeds
from sumo_acl.evaluation.output import read_episodes, read_settings
from sumo_acl.scenario import load_scenario

S = GapSettings(box_half=11.0)
NORTH, WEST, EAST, SOUTH = math.pi / 2, math.pi, 0.0, -math.pi / 2


def obs(*vehicles: tuple[float, float, float, float]) -> np.ndarray:
    """(x, y, speed, psi) in metres, m/s and radians -> the scaled 7 x 6 observation."""
    out = np.zeros((7, 6), dtype=np.float32)
    for i, (x, y, v, psi) in enumerate(vehicles):
        vx, vy = v * math.cos(psi) / 20, v * math.sin(psi) / 20
        out[i] = [x / 100, y / 100, vx, vy, math.sin(psi), math.cos(psi)]
    return out


EV_WAITING = (1.75, -20.0, 4.5, NORTH)  # front 6.5 m before the box


def test_goes_on_an_empty_junction_and_when_inside_or_leaving() -> None:
    gap = GapAcceptanceDriver(S)
    assert gap(obs(EV_WAITING)) == FASTER
    fast_sv = (30.0, 1.75, 13.0, WEST)  # would block, but the EV is already in the box
    assert gap(obs((1.75, -9.0, 6.0, NORTH), fast_sv)) == FASTER
    assert gap(obs((1.75, 30.0, 9.0, NORTH), fast_sv)) == FASTER  # out on the north arm


def test_waits_for_an_sv_that_reaches_the_box_while_the_ev_crosses() -> None:
    gap = GapAcceptanceDriver(S)
    # An SV on the major road 25 m from the box at 12 m/s is in it in about 1.6-3.7 s.
    assert gap(obs(EV_WAITING, (36.0 + 2.5, 1.75, 12.0, WEST))) == SLOWER
    # SVs leaving the junction do not count, whatever their speed.
    assert gap(obs(EV_WAITING, (-20.0, 1.75, 12.0, WEST), (1.75, 40.0, 12.0, NORTH))) == FASTER
    # An SV inside the box blocks it.
    assert gap(obs(EV_WAITING, (2.0, -1.75, 3.0, EAST))) == SLOWER
    # A stopped SV at the stop line may start at any moment.
    assert gap(obs(EV_WAITING, (15.0, 1.75, 0.0, WEST))) == SLOWER
    # With a short crossing (a fast EV, a tight margin) a far SV leaves a gap, a near one not.
    brisk = GapAcceptanceDriver(GapSettings(box_half=11.0, ev_cross_speed=12.0, margin=0.5))
    fast_ev = (1.75, -20.0, 12.0, NORTH)
    assert brisk(obs(fast_ev, (95.0, 1.75, 8.0, WEST))) == FASTER
    assert brisk(obs(fast_ev, (40.0, 1.75, 8.0, WEST))) == SLOWER


def test_absent_rows_are_ignored_whatever_their_position() -> None:
    gap = GapAcceptanceDriver(S)
    o = obs(EV_WAITING)
    assert not o[1:].any()
    assert gap(o) == FASTER


def test_blind_drivers_and_names() -> None:
    scenario = load_scenario()
    o = obs(EV_WAITING, (20.0, 1.75, 12.0, WEST))
    assert make_driver("keep", scenario)(o) == 1 == ConstantDriver(1)(np.zeros((7, 6)))
    assert make_driver("faster", scenario)(o) == 4
    gap = make_driver("gap", scenario)
    assert isinstance(gap, GapAcceptanceDriver)
    # The stop lines of the default network lie 11 m from the centre (netconvert's corners).
    assert gap.settings.box_half == pytest.approx(11.0, abs=0.5)
    assert DRIVERS == ("keep", "faster", "gap", "gap-steady")
    with pytest.raises(ValueError, match=r"driver 'fast': allowed: keep, faster, gap, gap-steady$"):
        make_driver("fast", scenario)
    steady = make_driver("gap-steady", scenario)
    assert isinstance(steady, GapAcceptanceDriver)
    assert steady.settings == dataclasses.replace(gap.settings, **STEADY_TRAFFIC)


def test_svs_beyond_the_horizon_are_not_waited_for() -> None:
    # About 3 s from the box: waited for with no horizon, not with a 1.4 s one.
    sv = (36.0 + 2.5, 1.75, 12.0, WEST)
    assert GapAcceptanceDriver(S)(obs(EV_WAITING, sv)) == SLOWER
    short = GapAcceptanceDriver(dataclasses.replace(S, horizon=1.4))
    assert short(obs(EV_WAITING, sv)) == FASTER
    # An SV inside the box, or about to enter it, is still waited for.
    assert short(obs(EV_WAITING, (2.0, -1.75, 3.0, EAST))) == SLOWER
    assert short(obs(EV_WAITING, (12.0 + 2.5, 1.75, 12.0, WEST))) == SLOWER


def test_the_steady_traffic_rule_gets_through_traffic_that_never_clears() -> None:
    """In steady traffic the default rule waits for a gap that never opens; the tuned one goes."""
    from sumo_acl.envs import SUMO_ENV_ID
    from sumo_acl.evaluation import evaluate

    base = load_scenario()
    scenario = dataclasses.replace(base, traffic=dataclasses.replace(base.traffic, mode="steady"))
    outcomes = {}
    for name in ("gap", "gap-steady"):
        records = evaluate(make_driver(name, scenario), SUMO_ENV_ID, scenario, [5], 8, seed=3,
                           split="validation")  # fmt: skip
        outcomes[name] = [r.outcome for r in records]
    assert outcomes["gap-steady"].count("success") >= 6
    assert outcomes["gap"].count("success") <= 3
    assert "collision" not in outcomes["gap"]


def test_evaluate_a_driver_on_the_same_scenes_as_a_policy(tmp_path: Path) -> None:
    out = tmp_path / "gap"
    argv = ["evaluate", "--driver", "gap", "--episodes", "3", "--n-sv", "0,4", "--seed", "7",
            "--scenario", str(FIXED_TOML)]  # fmt: skip
    assert main([*argv, "--out", str(out), "--no-progress", "--no-ssm"]) == 0
    records = read_episodes(out / "episodes.csv")
    assert [r.seed for r in records] == [*eval_seeds(7, 0, 3), *eval_seeds(7, 4, 3)]
    assert [r.task for r in records[:3]] == ["left", "straight", "right"]
    settings = read_settings(out / "eval.toml")
    assert (settings.driver, settings.policy, settings.method) == ("gap", "driver:gap", None)
    assert all(r.outcome == "success" for r in records)


def test_evaluate_takes_any_callable() -> None:
    from sumo_acl.envs import SUMO_ENV_ID
    from sumo_acl.evaluation import evaluate

    scenario = load_scenario()
    plain = evaluate(lambda obs: 4, SUMO_ENV_ID, scenario, [2], 3, seed=1)
    named = evaluate(make_driver("faster", scenario), SUMO_ENV_ID, scenario, [2], 3, seed=1)
    assert plain == named and len(plain) == 3
    with pytest.raises(TypeError, match="an Actor or a callable obs -> action"):
        evaluate("faster", SUMO_ENV_ID, scenario, [2], 3, seed=1)  # type: ignore[arg-type]


def test_the_gap_rule_drives_the_same_in_either_observation_frame() -> None:
    """With frame = "ego" the rule undoes the offset: same actions, same episodes."""
    import dataclasses

    from sumo_acl.envs import SUMO_ENV_ID
    from sumo_acl.evaluation import evaluate

    scenario = load_fixed()  # fixed traffic: the rule succeeds in every episode
    ego = dataclasses.replace(
        scenario, observation=dataclasses.replace(scenario.observation, frame="ego")
    )
    assert make_driver("gap", ego) == GapAcceptanceDriver(
        dataclasses.replace(make_driver("gap", scenario).settings, ego_frame=True)  # type: ignore[attr-defined]
    )
    world_runs = evaluate(make_driver("gap", scenario), SUMO_ENV_ID, scenario, [3, 6], 6, seed=2)
    ego_runs = evaluate(make_driver("gap", ego), SUMO_ENV_ID, ego, [3, 6], 6, seed=2)
    assert ego_runs == world_runs
    assert {r.outcome for r in world_runs} == {"success"}
    # A waiting EV's observation with an SV near the box: the rule sees the same SV.
    sv = (-20.0, -1.75, 10.0, EAST)
    world_obs = obs(EV_WAITING, sv)
    ego_obs = world_obs.copy()
    ego_obs[1, :4] -= world_obs[0, :4]
    rule = GapAcceptanceDriver(dataclasses.replace(S, ego_frame=True))
    assert GapAcceptanceDriver(S)(world_obs) == rule(ego_obs) == SLOWER


def test_evaluate_on_validation_scenes_is_marked_and_kept_out_of_the_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from sumo_acl.evaluation.episodes import validation_seeds

    out = tmp_path / "val"
    argv = ["evaluate", "--driver", "faster", "--episodes", "2", "--n-sv", "3", "--no-ssm"]
    assert main([*argv, "--split", "validation", "--out", str(out), "--no-progress"]) == 0
    assert [r.seed for r in read_episodes(out / "episodes.csv")] == list(validation_seeds(0, 3, 2))
    assert read_settings(out / "eval.toml").split == "validation"
    assert main(["compare", str(out), "--out", str(tmp_path / "rep"), "--no-trace"]) == 2
    assert "an evaluation on validation scenes (for tuning)" in capsys.readouterr().err
    assert not (tmp_path / "rep" / "report.md").exists()
    snap = ["evaluate", "--snapshots", str(tmp_path), "--split", "validation"]
    assert main(snap) == 2
    assert "--split: --snapshots tests on the test scenes only" in capsys.readouterr().err
