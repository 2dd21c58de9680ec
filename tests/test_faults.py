"""Simulator faults inside an episode: caught at the backend, the env restarts, training goes on.

The faults are real: the test env closes libsumo's simulation underneath itself, or removes the
EV behind the backend's back, so that the next libsumo call fails as it would in the field.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import gymnasium as gym
import libsumo
import numpy as np
import pytest
from test_train import tiny

import sumo_acl
from sumo_acl.envs.observation import observation_shape
from sumo_acl.envs.sumo_env import SumoIntersectionEnv
from sumo_acl.scenario import load_scenario
from sumo_acl.sim.events import SimulatorFault
from sumo_acl.train import TrainConfig, Trainer
from sumo_acl.train import trainer as trainer_module
from sumo_acl.train.records import read_metrics

#: Every this many step calls, the faulty env breaks its simulation before stepping.
FAULT_EVERY = 97


class FaultySumoEnv(SumoIntersectionEnv):
    """The SUMO env, sabotaged: odd faults close the simulation, even ones remove the EV."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.calls = 0

    def step(self, action: Any) -> Any:
        self.calls += 1
        if self.calls % FAULT_EVERY == 0:
            if (self.calls // FAULT_EVERY) % 2:
                libsumo.close()
            else:
                libsumo.vehicle.remove("ego")
        return super().step(action)


if "FaultySumo-v0" not in gym.registry:
    gym.register("FaultySumo-v0", entry_point=FaultySumoEnv)
#: "module:id" makes Gymnasium import this module first, also in a spawned subprocess.
FAULTY_ID = "test_faults:FaultySumo-v0"


def episode(env: gym.Env, seed: int) -> np.ndarray:
    obs, _ = env.reset(seed=seed, options={"n_sv": 4, "task": "left"})
    frames = [obs]
    while True:
        obs, _, terminated, truncated, _ = env.step(1)
        frames.append(obs)
        if terminated or truncated:
            return np.array(frames)


@pytest.mark.parametrize("sabotage", ["close", "remove_ego"])
def test_env_survives_a_fault_and_restarts_identically(sabotage: str) -> None:
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    try:
        before = episode(env, 3)
        env.reset(seed=9, options={"n_sv": 6})
        env.step(1)
        if sabotage == "close":
            libsumo.close()
            message = "SUMO failed during a step: A network was not yet constructed"
        else:
            libsumo.vehicle.remove("ego")
            message = "SUMO failed during a step: Vehicle 'ego' is not known"
        with pytest.raises(SimulatorFault, match=message):
            env.step(1)
        with pytest.raises(RuntimeError, match="finished episode"):
            env.step(1)  # the lost episode is over
        assert env.unwrapped.faults == 1
        np.testing.assert_array_equal(episode(env, 3), before)  # a restarted, identical sim
    finally:
        env.close()


def test_a_fault_during_reset_is_retried_on_a_fresh_simulation() -> None:
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    try:
        before = episode(env, 4)
        libsumo.close()  # the next reset's first libsumo call fails
        np.testing.assert_array_equal(episode(env, 4), before)
        assert env.unwrapped.faults == 1
    finally:
        env.close()


@pytest.mark.parametrize("envs", [1, 2])
def test_training_goes_on_through_faults(
    envs: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capfd: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(trainer_module.ENV_IDS, "sumo", FAULTY_ID)
    scenario = tiny(load_scenario())
    config = TrainConfig("rd-acppo-exp", episodes=40, seed=1, envs=envs)
    summary = Trainer(config, scenario, tmp_path / "run", progress=False).run()
    rows = read_metrics(tmp_path / "run" / "metrics.csv")
    assert summary.episodes == len(rows) == 40
    assert [int(r["episode"]) for r in rows] == list(range(40))
    # Each env faults on every FAULT_EVERY-th step call; a faulted call is not a step.
    per_env_calls = (summary.steps + summary.faults) / envs
    assert summary.faults >= envs * int(per_env_calls // FAULT_EVERY) >= 1
    err = capfd.readouterr().err
    assert err.count("simulator fault, episode discarded") == summary.faults
    assert "SUMO failed during a step" in err


def test_a_fault_leaves_the_worker_s_rollout_part_consistent() -> None:
    """The lost step is masked out; the episode's previous step ends it as a truncation."""
    from sumo_acl.ppo import PPO
    from sumo_acl.train.collect import DrawPlan, RolloutWorker, make_env

    scenario = tiny(load_scenario())
    settings = dataclasses.replace(scenario.ppo, minibatch_size=16, epochs=1)
    env = make_env(FAULTY_ID, scenario)
    worker = RolloutWorker(env, (0, 0), (0, 1, 0))
    ppo = PPO(settings, observation_shape(scenario.observation), 5, seed=0)
    plan = DrawPlan(np.full(7, 1 / 7), ("left", "straight", "right"))
    try:
        part = worker.collect(2 * FAULT_EVERY, plan, ppo.numpy_actor())
    finally:
        worker.close()
    lost = [t for t in range(2 * FAULT_EVERY) if not part.valid[t]]
    assert lost == [FAULT_EVERY - 1, 2 * FAULT_EVERY - 1] == [e.t for e in part.lost]
    for t in lost:
        assert part.terminated[t] == 1.0 and part.rewards[t] == 0.0
        # The episode running at the fault ends at its previous step, unless that step was
        # an episode's own end already.
        before = [f.t for f in part.finished]
        assert part.truncated[t - 1] == 1.0 or t - 1 in before
    # After the fault, a new episode starts: its first observation is a reset's.
    t = lost[0] + 1
    assert part.valid[t] and not np.array_equal(part.obs[t], part.next_obs[t - 1])
    assert sum(f.length for f in part.finished) <= int(part.valid.sum())
