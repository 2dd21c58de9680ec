"""The SVs the EV forces to brake harder than comfortable (``info["hard_braking"]``).

A scene where the EV cuts an SV off counts it and the same scene with the EV staying back does
not; the count equals a recount from the simulator's values after every step; the evaluation
files and summaries carry it, and an episodes file from before it still loads.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from contact_recorder import after_each_step
from episode_runner import run_episode
from test_fidelity import FASTER, SLOWER, scene

import sumo_acl
from sumo_acl.evaluation.cells import EvalResult, Group
from sumo_acl.evaluation.episodes import Episode, EpisodeRecord, format_table, summarize
from sumo_acl.evaluation.episodes import run_episode as evaluation_episode
from sumo_acl.evaluation.output import (
    EvalSettings,
    read_episodes,
    summary_columns,
    write_episodes,
    write_summary,
)
from sumo_acl.evaluation.report import hard_braking_table
from sumo_acl.scenario import load_scenario

BACKENDS = {"sumo": sumo_acl.SUMO_ENV_ID, "highway": sumo_acl.HIGHWAY_ENV_ID}
#: Comfortable deceleration of the default scenario's SVs, m/s^2.
DECEL = 4.5
#: Speed limit of the default network, m/s.
SPEED_LIMIT = 13.89
#: Per backend, a seed of ``scene(36.7, 15.0, 7.6)`` whose one SV must give way to an EV that
#: drives on into the junction: (seed, the SV's route).
CUT_OFF = {"sumo": (2, "E_S"), "highway": (4, "W_S")}


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_an_sv_cut_off_by_the_ev_counts_and_not_when_the_ev_stays_back(backend: str) -> None:
    seed, route = CUT_OFF[backend]
    env = gym.make(BACKENDS[backend], scenario=scene(36.7, 15.0, 7.6), hard_braking=True)
    try:
        counts = {}
        for action in (FASTER, SLOWER):
            options = {"n_sv": 1, "task": "straight"}
            steps = run_episode(env, lambda obs, a=action: a, seed=seed, options=options)
            counts[action] = (steps[-1][4]["outcome"], [s[4]["hard_braking"] for s in steps])
        assert env.unwrapped.backend.placements[1].movement.route_id == route
        # The evaluation's record takes the final step's count.
        record = evaluation_episode(env, lambda obs: FASTER, Episode(1, 0, "straight", seed))
    finally:
        env.close()
    outcome, running = counts[FASTER]
    assert outcome == "success"  # it got through by making the SV brake
    assert running[-1] == 1
    assert running == sorted(running) and running[0] == 0  # a running total
    outcome, running = counts[SLOWER]
    assert outcome == "timeout" and running[-1] == 0
    assert record.hard_braking == 1


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_a_reward_that_prices_hard_braking_counts_it_in_training(backend: str) -> None:
    """``reward.hard_braking`` makes a training env (no info count asked) charge each SV."""
    seed, _ = CUT_OFF[backend]
    base = scene(36.7, 15.0, 7.6)
    priced = dataclasses.replace(base, reward=dataclasses.replace(base.reward, hard_braking=-4.0))
    env = gym.make(BACKENDS[backend], scenario=priced)
    try:
        options = {"n_sv": 1, "task": "straight"}
        steps = run_episode(env, lambda obs: FASTER, seed=seed, options=options)
        assert env.unwrapped.backend.braking is True
    finally:
        env.close()
    charged = [s[4]["reward_terms"]["hard_braking"] for s in steps]
    assert steps[-1][4]["outcome"] == "success" and "hard_braking" not in steps[-1][4]
    assert sum(charged) == -4.0 and charged.count(-4.0) == 1  # one SV, charged once
    assert [s[1] for s in steps] == pytest.approx(
        [sum(s[4]["reward_terms"].values()) for s in steps]
    )  # part of the reward


def _near(sv: tuple[float, float], ego: tuple[float, float]) -> bool:
    # The SV's stopping distance from the speed limit at its comfortable deceleration.
    return math.hypot(sv[0] - ego[0], sv[1] - ego[1]) <= SPEED_LIMIT**2 / (2 * DECEL)


def _centre(front: tuple[float, float], angle: float, length: float) -> tuple[float, float]:
    psi = math.radians(90.0 - angle)
    return front[0] - 0.5 * length * math.cos(psi), front[1] - 0.5 * length * math.sin(psi)


def sumo_recount(braked: set[str]) -> AbstractContextManager[None]:
    """After every SUMO step, the SVs below -decel (``getAcceleration``) near the EV."""
    import libsumo

    ego: list[tuple[float, float]] = []  # the EV's last centre: it is gone once arrived

    def count() -> None:
        v = libsumo.vehicle
        ids = v.getIDList()
        if "ego" in ids:
            ego[:] = [_centre(v.getPosition("ego"), v.getAngle("ego"), v.getLength("ego"))]
        for vid in ids:
            if vid != "ego" and v.getAcceleration(vid) < -DECEL - 1e-6:
                centre = _centre(v.getPosition(vid), v.getAngle(vid), v.getLength(vid))
                if _near(centre, ego[0]):
                    braked.add(vid)

    return after_each_step("sumo", count)


@contextmanager
def highway_recount(env: gym.Env, braked: set[int]) -> Iterator[None]:
    """Around every highway-env road step, the SVs whose speed fell by more than decel * dt."""
    from highway_env.road.road import Road

    original = Road.step
    backend = env.unwrapped.backend

    def step(road: Any, dt: float) -> None:
        ego = backend.ego
        before = [(sv, sv.speed, sv.position.copy()) for sv in road.vehicles if sv is not ego]
        at = ego.position.copy()
        original(road, dt)
        for sv, speed, position in before:
            if (sv.speed - speed) / dt < -DECEL - 1e-6 and _near(position, at):
                braked.add(id(sv))

    Road.step = step  # type: ignore[method-assign]
    try:
        yield
    finally:
        Road.step = original  # type: ignore[method-assign]


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_the_count_equals_a_recount_from_the_simulator(backend: str) -> None:
    s = load_scenario()
    steady = dataclasses.replace(s, traffic=dataclasses.replace(s.traffic, mode="steady"))
    env = gym.make(BACKENDS[backend], scenario=steady, hard_braking=True)
    rng = np.random.default_rng(5)
    braked: set[Any] = set()
    recount: Callable[[], Any] = (
        (lambda: sumo_recount(braked))
        if backend == "sumo"
        else lambda: highway_recount(env, braked)
    )
    counts, recounts = [], []
    try:
        with recount():
            for seed in range(12 if backend == "sumo" else 4):
                braked.clear()
                steps = run_episode(
                    env, lambda obs: int(rng.integers(5)), seed=seed, options={"n_sv": 6}
                )
                counts.append(steps[-1][4]["hard_braking"])
                recounts.append(len(braked))
    finally:
        env.close()
    assert counts == recounts
    assert sum(counts) >= 2  # the episodes had some to count


def _record(n_sv: int, hard: int | None) -> EpisodeRecord:
    return EpisodeRecord(n_sv, "left", 2**31, "success", 10.0, 1.0, hard_braking=hard)


def test_episodes_files_keep_the_count_and_old_ones_load(tmp_path: Path) -> None:
    records = [_record(2, 0), _record(2, 3), _record(4, 1)]
    write_episodes(tmp_path / "episodes.csv", records)
    assert read_episodes(tmp_path / "episodes.csv") == records
    old = tmp_path / "old.csv"
    old.write_text(
        "n_sv,task,seed,outcome,time,return,min_ttc,min_pet\n2,left,2147483648,success,10.0,1.0,,\n"
    )
    (loaded,) = read_episodes(old)
    assert loaded.hard_braking is None and loaded.outcome == "success"


def test_the_summary_has_the_mean_count_per_episode(tmp_path: Path) -> None:
    summaries = summarize([_record(2, 0), _record(2, 3), _record(4, 1), _record(5, None)])
    assert [s.hard_braking for s in summaries] == [1.5, 1.0, None]
    table = format_table(summaries).splitlines()
    assert table[0].split()[-1] == "hard_brakes"
    assert [line.split()[-1] for line in table[1:]] == ["1.50", "1.00", "-"]
    write_summary(tmp_path / "summary.csv", summaries)
    lines = (tmp_path / "summary.csv").read_text().splitlines()
    column = summary_columns().index("hard_brakes")
    assert [line.split(",")[column] for line in lines] == ["hard_brakes", "1.5", "1.0", ""]


def test_the_report_table_has_the_mean_over_seeds() -> None:
    settings = EvalSettings("p.pt", "sumo", 2, (2,), 0, False, "s.toml", method="mine")
    measured = Group("sumo", "sumo", "mine", [
        EvalResult(Path("a"), settings, [_record(2, 0), _record(2, 2)]),  # 1 per episode
        EvalResult(Path("b"), settings, [_record(2, 3)]),
    ])  # fmt: skip
    old = Group("sumo", "sumo", "old", [EvalResult(Path("c"), settings, [_record(2, None)])])
    table = hard_braking_table([measured, old])
    assert table is not None
    rows = [line.split("|")[1:-1] for line in table.splitlines()[2:]]
    assert [cells[-1].strip() for cells in rows] == ["2.00", "–"]
    assert hard_braking_table([old]) is None  # no section for files from before the measure


@pytest.mark.parametrize("backend", sorted(BACKENDS))
def test_hard_braking_is_counted_only_when_asked(backend: str) -> None:
    """Training envs whose reward does not price it skip the count (it costs time); info then
    has no such key."""
    base = scene(36.7, 15.0, 7.6)
    unpriced = dataclasses.replace(base, reward=dataclasses.replace(base.reward, hard_braking=0.0))
    env = gym.make(BACKENDS[backend], scenario=unpriced)
    try:
        env.reset(seed=0, options={"n_sv": 1, "task": "straight"})
        info = env.step(4)[4]
        assert env.unwrapped.backend.braking is False
    finally:
        env.close()
    assert "hard_braking" not in info
