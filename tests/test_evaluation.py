"""Evaluation: rates and intervals, seed ranges, SUMO's safety measures, the evaluate command."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

import sumo_acl
from sumo_acl.cli import main, parse_n_sv
from sumo_acl.evaluation import EpisodeRecord, eval_seeds, summarize, wilson
from sumo_acl.evaluation.episodes import check_eval_seeds
from sumo_acl.evaluation.output import read_episodes, read_settings, run_info
from sumo_acl.evaluation.stats import savgol, t_interval
from sumo_acl.ppo import save_policy
from sumo_acl.ppo.policy import Actor, PolicyShape
from sumo_acl.seeds import TRAIN_SEED_LIMIT, is_training_seed

SLOWER, FASTER = 3, 4
#: The scripted EV of the near-miss episode slows down when an SV is this close, m.
NEAR_M = 15.0


def rec(n_sv: int, outcome: str, time: float = 10.0, **kw: float) -> EpisodeRecord:
    return EpisodeRecord(n_sv, "left", TRAIN_SEED_LIMIT, outcome, time, 1.0, **kw)


def test_rates_and_wilson_against_hand_counts() -> None:
    records = [rec(2, "success", 10.0)] * 7 + [rec(2, "collision")] * 2 + [rec(2, "timeout")]
    records += [rec(0, "success", 12.0)] * 4
    by_n = {s.n_sv: s for s in summarize(records)}
    s2 = by_n[2]
    assert s2.episodes == 10
    assert [s2.rates[o].k for o in ("success", "collision", "offroad", "timeout")] == [7, 2, 0, 1]
    assert s2.rates["success"].value == pytest.approx(0.7)
    # Wilson 95% by hand: (p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n), z = 1.96.
    assert (s2.rates["success"].low, s2.rates["success"].high) == pytest.approx(
        (0.39677, 0.89220), abs=1e-4
    )
    assert (s2.rates["offroad"].low, s2.rates["offroad"].high) == pytest.approx(
        (0.0, 0.27753), abs=1e-4
    )
    assert s2.mean_success_time == pytest.approx(10.0)
    assert by_n[0].rates["success"].low == pytest.approx(0.51010, abs=1e-4)  # 4 of 4
    assert wilson(0, 0).value == 0.0
    with pytest.raises(ValueError, match="0 <= k <= n"):
        wilson(3, 2)


def test_safety_aggregates_count_conflicts_below_the_thresholds() -> None:
    nan = math.nan
    records = [
        rec(1, "success", min_ttc=1.0, min_pet=0.5),
        rec(1, "success", min_ttc=4.0, min_pet=3.0),
        rec(1, "collision", min_ttc=0.0, min_pet=nan),
        rec(1, "success"),
    ]
    (s,) = summarize(records, ssm=True)
    assert s.ttc is not None and s.pet is not None
    assert (s.ttc.measured, s.ttc.median, s.ttc.conflicts.k, s.ttc.conflicts.n) == (3, 1.0, 2, 4)
    assert (s.pet.measured, s.pet.median, s.pet.conflicts.k) == (2, 1.75, 1)
    assert summarize(records)[0].ttc is None


def test_t_interval_and_savgol_by_hand() -> None:
    s = t_interval([0.8, 0.9, 1.0])
    assert s.mean == pytest.approx(0.9)
    assert (s.low, s.high) == pytest.approx(
        (0.9 - 4.303 * 0.1 / math.sqrt(3), 0.9 + 0.24844), abs=1e-4
    )
    assert t_interval([0.5]).low is None
    x = np.arange(60.0)
    cubic = 0.01 * x**3 - x**2 + 3
    assert np.allclose(savgol(cubic, 11, 3), cubic)  # a cubic fits itself, ends included
    noisy = np.random.default_rng(0).normal(size=500)
    assert savgol(noisy, 51, 3).std() < 0.3 * noisy.std()


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_sv=st.integers(0, 6))
def test_evaluation_seeds_never_training_seeds(seed: int, n_sv: int) -> None:
    seeds = eval_seeds(seed, n_sv, 20)
    assert not any(is_training_seed(int(s)) for s in seeds)
    assert len(set(seeds.tolist())) == 20


def test_a_training_seed_cannot_be_an_evaluation_seed() -> None:
    with pytest.raises(ValueError, match="training range"):
        check_eval_seeds([TRAIN_SEED_LIMIT + 3, 17])
    check_eval_seeds([TRAIN_SEED_LIMIT, 2**32 - 1])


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


def _policy(path: Path, obs_shape: tuple[int, ...] = (7, 6)) -> Path:
    actor = Actor(PolicyShape(obs_shape, 5, 8, "tanh"), torch.Generator().manual_seed(0))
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
    info = run_info(tmp_path / "highway" / "manual-cppo" / "seed2")
    assert (info.method, info.seed, info.backend) == ("manual-cppo", 2, "highway")
    assert run_info(tmp_path / "x").method is None
