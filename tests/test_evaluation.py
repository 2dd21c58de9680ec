"""Evaluation on the envs: SUMO's safety measures and the evaluate command."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

import sumo_acl
from sumo_acl.cli import main, parse_n_sv
from sumo_acl.envs.observation import observation_shape
from sumo_acl.evaluation import eval_seeds
from sumo_acl.evaluation.output import read_episodes, read_settings, run_info
from sumo_acl.ppo import save_policy
from sumo_acl.ppo.policy import Actor, PolicyShape
from sumo_acl.scenario import load_scenario
from sumo_acl.seeds import is_training_seed

SLOWER, FASTER = 3, 4
#: The scripted EV of the near-miss episode slows down when an SV is this close, m.
NEAR_M = 15.0


def _scripted_episode(env: gym.Env, seed: int, n_sv: int) -> tuple[dict, list[np.ndarray]]:
    """The EV goes straight, slows down while an SV is near, speeds up otherwise."""
    obs, _ = env.reset(seed=seed, options={"n_sv": n_sv, "task": "straight"})
    scale = env.unwrapped.scenario.observation.position_scale
    trajectory = [obs]
    while True:
        present = np.abs(obs[1:]).sum(axis=1) > 0
        gaps = np.hypot(*(obs[1:, :2] - obs[0, :2]).T) * scale
        near = present.any() and gaps[present].min() < NEAR_M
        obs, _, terminated, truncated, info = env.step(SLOWER if near else FASTER)
        trajectory.append(obs)
        if terminated or truncated:
            return info, trajectory


def test_ssm_of_a_near_miss_and_of_an_empty_junction(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.chdir(tmp_path)  # SUMO would write ssm_ego.xml here if it wrote a file
    env = gym.make(sumo_acl.SUMO_ENV_ID, ssm=True)
    try:
        # Seed 25: one SV crosses just ahead; the EV slows, lets it pass and goes on behind it.
        info, with_ssm = _scripted_episode(env, 25, 1)
        assert info["outcome"] == "success"
        m = info["ssm"]
        assert 0.0 < m.min_ttc < 3.0  # a conflict by SUMO's default TTC threshold
        assert 0.0 < m.min_pet < 2.0
        info, _ = _scripted_episode(env, 25, 0)
        assert info["outcome"] == "success"
        assert math.isnan(info["ssm"].min_ttc) and math.isnan(info["ssm"].min_pet)
    finally:
        env.close()
    assert list(tmp_path.iterdir()) == []
    # The device only observes: the same episode without it is the same, step for step.
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    try:
        info, without = _scripted_episode(env, 25, 1)
        assert "ssm" not in info
    finally:
        env.close()
    assert len(with_ssm) == len(without)
    assert all(np.array_equal(a, b) for a, b in zip(with_ssm, without, strict=True))


@pytest.mark.parametrize(
    ("text", "values"),
    [("0-6", (0, 1, 2, 3, 4, 5, 6)), ("0,3,6", (0, 3, 6)), ("4", (4,)), ("5,0-1", (0, 1, 5))],
)
def test_n_sv_ranges_and_lists(text: str, values: tuple[int, ...]) -> None:
    assert parse_n_sv(text) == values


def _policy(path: Path, obs_shape: tuple[int, ...] | None = None) -> Path:
    """An untrained actor saved to ``path``, by default for the paper scenario's observation."""
    shape = obs_shape or observation_shape(load_scenario().observation)
    actor = Actor(PolicyShape(shape, 5, 8, "tanh"), torch.Generator().manual_seed(0))
    save_policy(actor, path)
    return path


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--n-sv", "7"], "--n-sv '7': 7 is not in 0..6"),
        (["--n-sv", "a-b"], "--n-sv 'a-b': give a range"),
        (["--n-sv", "3-1"], "--n-sv '3-1': give a range"),
        (["--n-sv", ""], "--n-sv '': give a range"),
        (["--policy", "missing.pt"], "missing.pt: not found"),
        (["--policy", "other.pt"], "observation (5, 6) and 5 actions; the env has"),
        (["--policy", "notes.txt"], "not a readable torch file"),
    ],
)
def test_evaluate_errors_are_one_line(
    args: list[str],
    message: str,
    tmp_path: Path,
    monkeypatch,
    capsys,  # type: ignore[no-untyped-def]
) -> None:
    monkeypatch.chdir(tmp_path)
    _policy(tmp_path / "good.pt")
    _policy(tmp_path / "other.pt", obs_shape=(5, 6))
    (tmp_path / "notes.txt").write_text("not a policy")
    argv = ["evaluate", "--policy", "good.pt", "--out", "ev", "--no-progress", *args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("sumo-acl: error: ") and err.count("\n") == 1
    assert message in err
    assert not (tmp_path / "ev").exists()


def test_evaluate_writes_every_episode_the_summary_and_settings(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    run = tmp_path / "results" / "sumo" / "fixed-ppo" / "seed3"
    policy = _policy(run / "policy.pt")
    out = tmp_path / "ev"
    argv = ["evaluate", "--policy", str(policy), "--episodes", "3", "--n-sv", "0,5"]
    assert main([*argv, "--seed", "4", "--out", str(out), "--no-progress"]) == 0
    assert "TTC<3s %" in capsys.readouterr().out
    records = read_episodes(out / "episodes.csv")
    assert [(r.n_sv, r.task) for r in records] == [
        (n, t) for n in (0, 5) for t in ("left", "straight", "right")
    ]
    assert [r.seed for r in records] == [*eval_seeds(4, 0, 3), *eval_seeds(4, 5, 3)]
    # Each N_sv its own scenes, none of them a training scene.
    assert not {r.seed for r in records[:3]} & {r.seed for r in records[3:]}
    assert not any(is_training_seed(r.seed) for r in records)
    assert all(math.isnan(r.min_ttc) for r in records if r.n_sv == 0)
    summary = (out / "summary.csv").read_text().splitlines()
    assert summary[0].startswith("n_sv,episodes,success_k,success,success_low,success_high")
    assert [line.split(",")[:2] for line in summary[1:]] == [["0", "3"], ["5", "3"]]
    saved = read_settings(out / "eval.toml")
    assert (saved.method, saved.train_seed, saved.train_backend) == ("fixed-ppo", 3, "sumo")
    assert (saved.backend, saved.n_sv, saved.seed, saved.ssm) == ("sumo", (0, 5), 4, True)
    assert saved.policy == str(policy.resolve())
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary left


def test_run_info_from_run_toml_or_path(tmp_path: Path) -> None:
    run = tmp_path / "anything"
    run.mkdir()
    (run / "run.toml").write_text(
        '[train]\nmethod = "random-cppo"\nbackend = "highway"\nseed = 7\n'
    )
    info = run_info(run)
    assert (info.method, info.seed, info.backend) == ("random-cppo", 7, "highway")
    assert info.network is None
    (run / "run.toml").write_text(
        '[train]\nmethod = "random-cppo"\nbackend = "sumo"\nseed = 7\n'
        '[network]\ndir = "/x/networks/families/default"\n'
    )
    assert run_info(run).network == "default"  # the network or family it trained on
    info = run_info(tmp_path / "highway" / "manual-cppo" / "seed2")
    assert (info.method, info.seed, info.backend) == ("manual-cppo", 2, "highway")
    assert run_info(tmp_path / "x").method is None


def test_records_in_memory_are_those_the_episodes_file_holds(tmp_path: Path) -> None:
    """What evaluate prints (from its records) and what a report reads back from episodes.csv
    are the same numbers: an env's time such as 8.700000000000001 is kept as the file keeps it,
    so a mean on a rounding edge rounds the same way in both."""
    from sumo_acl.drivers import make_driver
    from sumo_acl.envs import SUMO_ENV_ID
    from sumo_acl.evaluation import evaluate, summarize
    from sumo_acl.evaluation.output import write_episodes

    scenario = load_scenario()
    records = evaluate(make_driver("faster", scenario), SUMO_ENV_ID, scenario, [0, 2], 6, 0)
    path = tmp_path / "episodes.csv"
    write_episodes(path, records)
    assert read_episodes(path) == records
    assert summarize(read_episodes(path)) == summarize(records)
    assert all(r.time == round(r.time, 6) and r.ret == round(r.ret, 6) for r in records)
