"""A newcomer's five first tasks, each run as the docs show it (with short budgets).

1. train on a T junction of one's own; 2. test a committed policy on both backends; 3. drive
the SUMO env from Python; 4. use the bandit in one's own loop; 5. find what each observation
row and reward term means. None may print a traceback.
"""

from __future__ import annotations

import itertools
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sumo_acl.evaluation.output import read_episodes, read_settings
from sumo_acl.train.records import read_metrics

ROOT = Path(__file__).resolve().parents[1]


def sumo_acl(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``sumo-acl ARGS`` as a user runs it; no traceback in any case."""
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    proc = subprocess.run(
        [sys.executable, "-c", code, *args], cwd=cwd, capture_output=True, text=True, timeout=600
    )
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc


def test_train_on_a_t_junction_of_one_s_own(tmp_path: Path) -> None:
    made = sumo_acl(
        "network", "generate", "--arms", "E:0:2,W:180:2,S:270:1", "--name", "tee", "--out",
        "my_tee", cwd=tmp_path,
    )  # fmt: skip
    assert made.returncode == 0, made.stderr
    trained = sumo_acl(
        "train", "--scenario", str(ROOT / "scenarios" / "paper.toml"), "--network", "my_tee",
        "--episodes", "3", "--eval-episodes", "1", "--no-progress", "--out", "runs/my_tee",
        cwd=tmp_path,
    )  # fmt: skip
    assert trained.returncode == 0, trained.stderr
    assert "note:" not in trained.stdout  # S is the EV's arm, as the scenario says
    run = tmp_path / "runs" / "my_tee"
    assert 'dir = "../../my_tee"' in (run / "run.toml").read_text()
    assert {r["task"] for r in read_metrics(run / "metrics.csv")} <= {"left", "right"}
    # Its test table: one episode at each N_sv 0..6.
    table = trained.stdout.split("hard_brakes\n")[1].strip().splitlines()
    assert [line.split()[:2] for line in table] == [[str(n), "1"] for n in range(7)]


def test_a_committed_policy_on_both_backends(tmp_path: Path) -> None:
    policy = ROOT / "results" / "sumo" / "rd-acppo-exp" / "seed0" / "policy.pt"
    for backend in ("highway", "sumo"):
        out = tmp_path / backend
        done = sumo_acl(
            "evaluate", "--policy", str(policy), "--backend", backend, "--episodes", "1",
            "--n-sv", "0,6", "--no-progress", "--out", str(out), cwd=tmp_path,
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        # Tested on the track it trained on (its run.toml), without being told.
        assert f"scenario: {policy.parent / 'run.toml'}" in done.stdout
        assert "note:" not in done.stdout
        settings = read_settings(out / "eval.toml")
        assert (settings.method, settings.backend, settings.traffic) == (
            "rd-acppo-exp", backend, "fixed",
        )  # fmt: skip
        assert [r.n_sv for r in read_episodes(out / "episodes.csv")] == [0, 6]


def test_drive_the_sumo_env_from_python() -> None:
    import gymnasium as gym

    import sumo_acl  # noqa: F401  (registers the env ids)

    env = gym.make("sumo_acl/SumoIntersection-v0")  # scenario=scenarios/paper.toml
    obs, info = env.reset(seed=0, options={"n_sv": 4, "task": "left"})
    assert env.observation_space.contains(obs) and obs.shape == (10, 6)
    assert (info["n_sv"], info["task"]) == (4, "left")
    obs, reward, terminated, truncated, info = env.step(1)  # 1: keep
    assert env.observation_space.contains(obs) and np.isfinite(reward)
    assert not terminated and not truncated
    env.close()


def test_the_bandit_in_one_s_own_loop() -> None:
    """docs/own-learner.md's loop: the sampling bandit moves at its syncs only."""
    import gymnasium as gym

    import sumo_acl  # noqa: F401
    from sumo_acl.curriculum import BanditCurriculum

    bandit = BanditCurriculum(seed=0, init="exp", n_mab=2, alpha=0.05)
    seen = [bandit.probabilities()]
    env = gym.make("sumo_acl/SumoIntersection-v0")
    env.action_space.seed(0)  # the random actions too: the same returns on every run
    for episode in range(4):
        n_sv = bandit.sample()
        env.reset(seed=episode, options={"n_sv": n_sv})
        done, episode_return = False, 0.0
        while not done:
            _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            episode_return, done = episode_return + float(reward), terminated or truncated
        bandit.update(n_sv, episode_return)
        seen.append(bandit.probabilities())
    env.close()
    moved = [not np.array_equal(a, b) for a, b in itertools.pairwise(seen)]
    assert moved == [False, True, False, True]  # at episodes 2 and 4: the syncs


@pytest.mark.parametrize("name", ["paper", "family", "fixed"])
def test_what_each_row_and_reward_term_means(name: str, tmp_path: Path) -> None:
    from sumo_acl.envs.observation import observation_shape
    from sumo_acl.envs.reward import TERMS
    from sumo_acl.scenario import load_scenario

    scenario_file = ROOT / "scenarios" / f"{name}.toml"
    shown = sumo_acl("describe", "--scenario", str(scenario_file), cwd=tmp_path)
    assert shown.returncode == 0, shown.stderr
    lines = shown.stdout.splitlines()
    rows, _ = observation_shape(load_scenario(scenario_file).observation)
    described = [line.split(":")[0].split()[-1] for line in lines if line.startswith("  row")]
    numbers = [n for part in described for n in _expand(part)]
    assert numbers == list(range(rows))
    terms = [line.split(":")[0].strip() for line in lines[lines.index(_reward_head(lines)) + 1 :]]
    assert terms == list(TERMS)


def _expand(part: str) -> list[int]:
    low, _, high = part.partition("-")
    return list(range(int(low), int(high or low) + 1))


def _reward_head(lines: list[str]) -> str:
    return next(line for line in lines if line.startswith("reward"))
