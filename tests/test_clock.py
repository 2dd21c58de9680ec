"""The [ours] clock row (``observation.clock``, on in ``scenarios/paper.toml``): the share of the
episode left, on both backends, through training and evaluation; off, the observation is the
paper's 7 x 6."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from small import small_ppo
from tracks import load_fixed

from sumo_acl.cli import main
from sumo_acl.drivers import make_driver
from sumo_acl.envs import ENV_IDS
from sumo_acl.ppo import load_policy
from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.typedconfig import dumps


def with_clock(on: bool) -> Scenario:
    base = load_fixed()  # the vehicle rows and the clock only
    return dataclasses.replace(base, observation=dataclasses.replace(base.observation, clock=on))


def test_the_committed_scenario_has_the_clock() -> None:
    assert load_scenario().observation.clock


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_the_clock_row_counts_the_episode_down_to_zero(backend: str) -> None:
    scenario = with_clock(True)
    t_max = scenario.episode.t_max
    # With Gymnasium's passive checker, which the ids leave off by default.
    env = gym.make(ENV_IDS[backend], scenario=scenario, disable_env_checker=False)
    gap = make_driver("gap", scenario)
    try:
        obs, _ = env.reset(seed=4, options={"n_sv": 0, "task": "left"})
        assert obs.shape == (8, 6) and env.observation_space.contains(obs)
        np.testing.assert_array_equal(obs[7], [1, 0, 0, 0, 0, 0])
        first = obs[:7].copy()
        assert gap(obs) == gap(obs[:7])  # the rule reads the vehicle rows only
        while True:  # standing still, alone: the episode runs to its time-out
            obs, _, terminated, truncated, info = env.step(3)
            assert env.observation_space.contains(obs)
            assert obs[7, 0] == np.float32(max(0.0, 1.0 - info["time"] / t_max))
            if terminated or truncated:
                break
        assert truncated and info["outcome"] == "timeout" and obs[7, 0] == 0.0
    finally:
        env.close()
    plain = gym.make(ENV_IDS[backend], scenario=with_clock(False))
    try:
        obs, _ = plain.reset(seed=4, options={"n_sv": 0, "task": "left"})
        assert obs.shape == (7, 6)
        np.testing.assert_array_equal(obs, first)  # the clock changes nothing else
    finally:
        plain.close()


def test_a_clock_policy_trains_and_is_tested_only_with_the_clock(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario_file = tmp_path / "clock.toml"
    scenario_file.write_text(dumps(small_ppo(with_clock(True))))
    plain_file = tmp_path / "plain.toml"
    plain_file.write_text(dumps(with_clock(False)))
    run = tmp_path / "run"
    argv = ["train", "--scenario", str(scenario_file), "--episodes", "30", "--seed", "1",
            "--eval-episodes", "0", "--no-progress", "--out", str(run)]  # fmt: skip
    assert main(argv) == 0
    assert load_policy(run / "policy.pt").shape.obs_shape == (8, 6)
    test = ["evaluate", "--policy", str(run / "policy.pt"), "--episodes", "2", "--n-sv", "0,3",
            "--no-ssm", "--no-progress"]  # fmt: skip
    assert main([*test, "--scenario", str(scenario_file), "--out", str(tmp_path / "e")]) == 0
    capsys.readouterr()
    assert main([*test, "--scenario", str(plain_file), "--out", str(tmp_path / "f")]) == 2
    err = capsys.readouterr().err
    assert "observation (8, 6)" in err and "the env has observation (7, 6)" in err
