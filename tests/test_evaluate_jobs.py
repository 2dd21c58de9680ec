"""evaluate with jobs: one evaluation's episodes in worker processes give one process's records."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from failing_policy import Raises

from sumo_acl.cli import main
from sumo_acl.drivers import make_driver
from sumo_acl.envs import ENV_IDS, SUMO_ENV_ID
from sumo_acl.envs.observation import observation_shape
from sumo_acl.evaluation import evaluate
from sumo_acl.ppo.policy import Actor, PolicyShape
from sumo_acl.scenario import load_scenario

#: The tiny budget of every test: 3 episodes at each of these N_sv, evaluation seed 5 (whose
#: SUMO episodes include measured TTC and PET, so the safety measures are compared too).
N_SV, EPISODES, SEED = (0, 3, 6), 3, 5


def _actor() -> Actor:
    shape = observation_shape(load_scenario().observation)
    # Seed 1: successes, time-outs and a collision in the tests' SUMO episodes.
    return Actor(PolicyShape(shape, 5, 8, "tanh"), torch.Generator().manual_seed(1))


@pytest.mark.parametrize("who", ["policy", "driver"])
@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_two_jobs_give_the_records_of_one_process(backend: str, who: str) -> None:
    scenario = load_scenario()
    policy = _actor() if who == "policy" else make_driver("gap", scenario)
    ssm = backend == "sumo"
    seen: dict[int, list] = {1: [], 2: []}
    runs = {}
    for jobs in (1, 2):
        runs[jobs] = evaluate(
            policy, ENV_IDS[backend], scenario, N_SV, EPISODES, SEED,
            on_episode=seen[jobs].append, ssm=ssm, gamma=scenario.ppo.gamma, jobs=jobs,
        )  # fmt: skip
    # The same records in the same order, NaNs included (math.nan, as one process makes them).
    assert runs[2] == runs[1]
    assert [(r.n_sv, r.task) for r in runs[2]] == [
        (n, t) for n in N_SV for t in ("left", "straight", "right")
    ]
    assert all(math.isfinite(r.discounted) for r in runs[2])
    if ssm:
        assert any(math.isfinite(r.min_ttc) for r in runs[2])
    # Every episode reached on_episode in this process, in the order they finished.
    assert seen[1] == runs[1]
    assert sorted(map(repr, seen[2])) == sorted(map(repr, runs[2]))


def _sb3_zip(path: Path) -> Path:
    """An untrained SB3 PPO model for the paper scenario's observation, saved to ``path``."""
    from stable_baselines3 import PPO

    class Spaces(gym.Env):  # only the spaces: PPO is never trained here
        observation_space = gym.spaces.Box(
            -np.inf, np.inf, observation_shape(load_scenario().observation), np.float32
        )
        action_space = gym.spaces.Discrete(5)

    PPO("MlpPolicy", Spaces(), n_steps=64, batch_size=64, seed=0, device="cpu").save(path)
    return path


def test_cli_two_jobs_write_the_files_of_one(tmp_path: Path) -> None:
    # An SB3 .zip (our policy.pt is an Actor, as above), with SUMO's safety measures.
    policy = _sb3_zip(tmp_path / "model.zip")
    argv = ["evaluate", "--policy", str(policy), "--episodes", str(EPISODES), "--n-sv",
            ",".join(map(str, N_SV)), "--seed", str(SEED), "--no-progress"]  # fmt: skip
    for jobs in (1, 2):
        assert main([*argv, "--jobs", str(jobs), "--out", str(tmp_path / f"jobs{jobs}")]) == 0
    one, two = tmp_path / "jobs1", tmp_path / "jobs2"
    assert sorted(p.name for p in two.iterdir()) == ["episodes.csv", "eval.toml", "summary.csv"]
    for name in ("episodes.csv", "summary.csv"):
        assert (two / name).read_bytes() == (one / name).read_bytes()

    def settings(folder: Path) -> list[str]:  # all but the wall-clock time
        lines = (folder / "eval.toml").read_text().splitlines()
        return [line for line in lines if not line.startswith("wall_s")]

    assert settings(two) == settings(one)
    assert len(settings(one)) == len((one / "eval.toml").read_text().splitlines()) - 1


@pytest.mark.parametrize(
    ("error", "code", "message"),
    [
        (ZeroDivisionError("no gap"), 1, "ZeroDivisionError: no gap"),
        (ValueError("a bad input"), 2, "a bad input"),  # a user's error: as from one process
    ],
)
def test_a_worker_error_is_one_line_and_nothing_is_written(
    error: Exception,
    code: int,
    message: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setattr("sumo_acl.drivers.make_driver", lambda name, scenario: Raises(error))
    out = tmp_path / "ev"
    # More jobs than episodes: two processes.
    argv = ["evaluate", "--driver", "gap", "--episodes", "2", "--n-sv", "1", "--no-ssm",
            "--jobs", "4", "--no-progress", "--out", str(out)]  # fmt: skip
    assert main(argv) == code
    err = capsys.readouterr().err
    assert err.startswith("sumo-acl: error: ") and err.count("\n") == 1
    assert message in err
    if code == 1:
        assert "evaluation worker failed at N_sv 1, episode " in err
    assert not out.exists()


def test_a_policy_that_does_not_pickle_is_refused_before_any_process() -> None:
    with pytest.raises(TypeError, match="cannot be sent to worker processes"):
        evaluate(lambda obs: 1, SUMO_ENV_ID, load_scenario(), (0,), 2, SEED, jobs=2)
