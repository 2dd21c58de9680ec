"""The EV's tasks come from the loaded network: a T junction's stem has no straight."""

from __future__ import annotations

import dataclasses
from collections import Counter
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sumo_acl
from sumo_acl.envs.intersection import TASKS
from sumo_acl.netgen import JunctionSpec, generate
from sumo_acl.netgen.spec import ArmSpec, arm_tasks
from sumo_acl.scenario import Scenario, load_scenario

T_ARMS = (ArmSpec("E", 0.0, priority=2), ArmSpec("W", 180.0, priority=2), ArmSpec("S", 270.0))


@pytest.fixture(scope="module")
def t_scenario(tmp_path_factory: pytest.TempPathFactory) -> Scenario:
    """The default scenario on a three-arm junction whose EV arm S is the stem."""
    folder = generate(JunctionSpec(name="t3", arms=T_ARMS), tmp_path_factory.mktemp("t") / "t3")
    base = load_scenario()
    return dataclasses.replace(base, network=dataclasses.replace(base.network, dir=folder.folder))


def test_arm_tasks_follow_the_movements() -> None:
    assert arm_tasks(JunctionSpec(), "S") == TASKS
    spec = JunctionSpec(arms=T_ARMS)
    assert arm_tasks(spec, "S") == ("left", "right")
    assert arm_tasks(spec, "E") == ("left", "straight")  # driving west, S is on the left
    assert arm_tasks(spec, "W") == ("straight", "right")


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_t_junction_runs_each_task_with_exact_n_sv(t_scenario: Scenario, backend: str) -> None:
    env = gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=t_scenario)
    try:
        assert env.unwrapped.tasks == ("left", "right")
        for task in ("left", "right"):
            for n_sv in (0, 4):
                _, info = env.reset(seed=3, options={"n_sv": n_sv, "task": task})
                assert info["task"] == task
                assert len(env.unwrapped.backend.sv_states()) == n_sv
                steps = 0
                while True:
                    _, _, terminated, truncated, info = env.step(1)
                    steps += 1
                    if terminated or truncated:
                        break
                assert info["outcome"] in ("success", "collision", "timeout")
                if n_sv == 0:
                    assert info["outcome"] == "success"  # alone, kept at 9 m/s
        drawn = Counter(env.reset(seed=s)[1]["task"] for s in range(40))
        assert set(drawn) == {"left", "right"}
        with pytest.raises(
            ValueError, match=r"'straight': allowed on this network \(arm S\): left, right"
        ):
            env.reset(seed=0, options={"task": "straight"})
    finally:
        env.close()


def test_default_task_draws_unchanged_on_the_four_arm_junction() -> None:
    """On cross4 the EV has all three tasks, drawn as before (one integer of the env's RNG)."""
    env = gym.make(sumo_acl.HIGHWAY_ENV_ID)
    try:
        assert env.unwrapped.tasks == TASKS
        for seed in range(10):
            _, info = env.reset(seed=seed, options={"n_sv": 0})
            rng = np.random.default_rng(seed)  # Gymnasium's seeding of np_random
            assert info["task"] == TASKS[int(rng.integers(len(TASKS)))]
    finally:
        env.close()


def test_evaluate_on_a_t_junction_alternates_its_tasks(t_scenario: Scenario) -> None:
    from sumo_acl.drivers import make_driver
    from sumo_acl.evaluation import evaluate

    records = evaluate(make_driver("gap", t_scenario), sumo_acl.SUMO_ENV_ID, t_scenario, [2], 4, 0)
    assert [r.task for r in records] == ["left", "right", "left", "right"]
    assert all(r.n_sv == 2 for r in records)
    assert {r.outcome for r in records} <= {"success", "collision", "timeout"}


def spoke_spec(n: int) -> JunctionSpec:
    """A junction of ``n`` arms at equal angles, the EV's arm S at 270 degrees."""
    arms = tuple(
        ArmSpec("S" if i == 0 else f"A{i}", (270.0 + 360.0 / n * i) % 360.0) for i in range(n)
    )
    return JunctionSpec(name=f"spokes{n}", arms=arms)


@pytest.mark.parametrize("backend", ["sumo", "highway"])
@pytest.mark.parametrize("arms", [5, 6])
def test_five_and_six_arm_junctions_run_each_task_with_exact_n_sv(
    tmp_path: Path, arms: int, backend: str
) -> None:
    """Arms off right angles: the highway backend refused these before its TurnLane."""
    folder = generate(spoke_spec(arms), tmp_path / "net").folder
    base = load_scenario()
    scenario = dataclasses.replace(base, network=dataclasses.replace(base.network, dir=folder))
    env = gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=scenario)
    try:
        assert env.unwrapped.tasks == TASKS
        for task in TASKS:
            for n_sv in (0, 5):
                _, info = env.reset(seed=7, options={"n_sv": n_sv, "task": task})
                assert len(env.unwrapped.backend.sv_states()) == n_sv
                while True:
                    _, _, terminated, truncated, info = env.step(1)
                    if terminated or truncated:
                        break
                assert info["outcome"] in ("success", "collision", "timeout")
                if n_sv == 0:
                    assert info["outcome"] == "success", (task, info)
    finally:
        env.close()
