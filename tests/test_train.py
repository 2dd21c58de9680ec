"""The training loop on the real SUMO env: determinism, the curriculum in the loop, resume."""

from __future__ import annotations

import dataclasses
import itertools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch
from recording_env import record_envs, run_interrupted

from sumo_acl.cli import main
from sumo_acl.curriculum import make_curriculum
from sumo_acl.envs import ENV_IDS
from sumo_acl.ppo import load_policy
from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.seeds import TRAIN_SEED_LIMIT
from sumo_acl.train import TrainConfig, Trainer
from sumo_acl.train.records import COLUMNS, WALL_COLUMNS, read_metrics
from sumo_acl.train.trainer import read_snapshot_index
from sumo_acl.typedconfig import dumps

N_MAB = 10


def tiny(scenario: Scenario) -> Scenario:
    """Small updates and a fast-syncing bandit, so that short runs exercise everything."""
    return dataclasses.replace(
        scenario,
        ppo=dataclasses.replace(scenario.ppo, rollout_steps=128, minibatch_size=64, epochs=2),
        curriculum=dataclasses.replace(scenario.curriculum, n_mab=N_MAB, alpha=0.05),
    )


@pytest.fixture(scope="module")
def scenario() -> Scenario:
    return tiny(load_scenario())


def seed_columns(rows: list[dict[str, str]]) -> list[list[str]]:
    return [[r[c] for c in COLUMNS if c not in WALL_COLUMNS] for r in rows]


def train(scenario: Scenario, folder: Path, **kw: object) -> list[dict[str, str]]:
    config = TrainConfig(**{"method": "rd-acppo-exp", "episodes": 60, "seed": 5, **kw})  # type: ignore[arg-type]
    Trainer(config, scenario, folder, progress=False).run()
    return read_metrics(folder / "metrics.csv")


def test_same_seed_same_run_and_the_curriculum_in_the_loop(
    scenario: Scenario, tmp_path: Path
) -> None:
    a = train(scenario, tmp_path / "a")
    b = train(scenario, tmp_path / "b")
    assert seed_columns(a) == seed_columns(b)
    assert len(a) == 60 and list(a[0]) == list(COLUMNS)
    assert [int(r["episode"]) for r in a] == list(range(60))
    assert {r["outcome"] for r in a} <= {"success", "collision", "offroad", "timeout"}
    assert {r["task"] for r in a} == {"left", "straight", "right"}
    # The bandit syncs every N_MAB episodes: the logged probabilities change only there.
    probs = np.array([[float(r[f"prob_{i}"]) for i in range(7)] for r in a])
    np.testing.assert_allclose(probs.sum(axis=1), 1.0, atol=1e-5)
    changes = [e for e in range(1, 60) if not np.allclose(probs[e], probs[e - 1])]
    assert changes and all((e + 1) % N_MAB == 0 for e in changes)
    c = train(scenario, tmp_path / "c", seed=6)
    assert seed_columns(c) != seed_columns(a)
    torch.testing.assert_close(
        load_policy(tmp_path / "a" / "policy.pt").state_dict(),
        load_policy(tmp_path / "b" / "policy.pt").state_dict(),
        rtol=0,
        atol=0,
    )


def test_training_seeds_and_the_returns_the_curriculum_learns_from(
    scenario: Scenario, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Env seeds stay in the training range; the curriculum sees each undiscounted return."""
    envs = record_envs(monkeypatch)
    folder = tmp_path / "run"
    rows = train(scenario, folder, episodes=40)
    (env,) = envs
    seeds = [seed for seed, _ in env.resets]
    # 40 episodes from [0, 2^32) would all fall below 2^31 with probability 2^-40.
    # The worker fills its rollout past the run's 40th episode; the run learns from 40.
    seeds = seeds[:40]
    assert len(seeds) == 40 and all(0 <= s < TRAIN_SEED_LIMIT for s in seeds)
    assert len(set(seeds)) == 40
    # The return column is the sum of the episode's step rewards (not discounted, not the last).
    returns = [float(r["return"]) for r in rows]
    np.testing.assert_allclose(returns, [sum(e) for e in env.episodes[:40]], atol=1e-6)
    assert any(len(e) > 1 and sum(e) != e[-1] for e in env.episodes[:40])
    # The bandit in the checkpoint equals a fresh bandit fed each row's N_sv and its episode's
    # return (the exact sum: metrics.csv rounds to 6 decimals, which the bandit's 1/p and
    # rescaling by the return range turn into differences above rtol 1e-12).
    state = torch.load(folder / "checkpoint.pt", weights_only=True)["curriculum"]
    replay = make_curriculum("rd-acppo-exp", scenario.curriculum, seed=5)
    for r, e in zip(rows, env.episodes[:40], strict=True):
        replay.update(int(r["n_sv"]), sum(e))
    expected = replay.state_dict()
    for key in ("log_weights", "target_log_weights", "r_min", "r_max", "episodes"):
        np.testing.assert_allclose(state[key], expected[key], rtol=1e-12)
    assert (state["r_min"], state["r_max"]) == pytest.approx((min(returns), max(returns)))


def test_resuming_a_finished_run_reports_its_success_rate(
    scenario: Scenario, tmp_path: Path
) -> None:
    config = TrainConfig("random-cppo", episodes=30, seed=4)
    done = Trainer(config, scenario, tmp_path / "run", progress=False).run()
    rows = read_metrics(tmp_path / "run" / "metrics.csv")
    rate = sum(r["outcome"] == "success" for r in rows) / len(rows)
    assert done.success_rate_last == pytest.approx(rate) and 0 < rate < 1
    again = Trainer(config, scenario, tmp_path / "run", resume=True, progress=False).run()
    assert (again.episodes, again.steps) == (done.episodes, done.steps)
    assert again.success_rate_last == pytest.approx(rate)


def test_baseline_curricula_pick_their_arms(scenario: Scenario, tmp_path: Path) -> None:
    fixed = train(scenario, tmp_path / "fixed", method="fixed-ppo", episodes=12)
    assert {r["n_sv"] for r in fixed} == {"6"}
    manual_scenario = dataclasses.replace(
        scenario,
        curriculum=dataclasses.replace(scenario.curriculum, manual_schedule=((0, 0), (5, 3))),
    )
    manual = train(manual_scenario, tmp_path / "manual", method="manual-cppo", episodes=30)
    # An episode draws from the curriculum as it stood when the rollout holding its first step
    # began: N_sv 3 once 5 episodes had ended before that rollout (128 steps, one env).
    first_steps = [0] + [int(r["step"]) for r in manual[:-1]]
    ended = [int(r["step"]) for r in manual]
    expected = [
        3 if sum(e <= first // 128 * 128 for e in ended) >= 5 else 0 for first in first_steps
    ]
    assert [int(r["n_sv"]) for r in manual] == expected
    assert expected[:5] == [0] * 5 and expected[-1] == 3


def test_subprocess_env_matches_the_in_process_env(scenario: Scenario, tmp_path: Path) -> None:
    config = TrainConfig("random-cppo", episodes=25, seed=2)
    Trainer(config, scenario, tmp_path / "local", progress=False, subprocess=False).run()
    Trainer(config, scenario, tmp_path / "sub", progress=False, subprocess=True).run()
    local = read_metrics(tmp_path / "local" / "metrics.csv")
    sub = read_metrics(tmp_path / "sub" / "metrics.csv")
    assert seed_columns(local) == seed_columns(sub)


def test_two_workers_are_reproducible_and_resume_to_the_uninterrupted_end(
    scenario: Scenario, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    rows = train(scenario, tmp_path / "a", envs=2, episodes=40, checkpoint_every=10)
    assert {r["env"] for r in rows} == {"0", "1"}
    assert [int(r["episode"]) for r in rows] == list(range(40))
    assert seed_columns(train(scenario, tmp_path / "b", envs=2, episodes=40)) == seed_columns(rows)
    # The two workers run other episodes than one worker does (their own seeds).
    assert seed_columns(train(scenario, tmp_path / "one", episodes=40)) != seed_columns(rows)

    config = TrainConfig("rd-acppo-exp", episodes=40, seed=5, envs=2, checkpoint_every=10)
    run_interrupted(monkeypatch, Trainer(config, scenario, tmp_path / "cut", progress=False).run, 3)
    state = torch.load(tmp_path / "cut" / "checkpoint.pt", weights_only=True)
    assert 0 < state["episodes"] < 40
    # A worker was mid-episode: the resume replays its running episode.
    assert any(w["episode"] is not None and w["episode"]["actions"] for w in state["workers"])
    Trainer(config, scenario, tmp_path / "cut", resume=True, progress=False).run()
    assert seed_columns(read_metrics(tmp_path / "cut" / "metrics.csv")) == seed_columns(rows)
    torch.testing.assert_close(
        load_policy(tmp_path / "a" / "policy.pt").state_dict(),
        load_policy(tmp_path / "cut" / "policy.pt").state_dict(), rtol=0, atol=0,
    )  # fmt: skip


def run_cli(folder: Path, scenario_file: Path, *extra: str) -> subprocess.Popen[bytes]:
    args = ["train", "--scenario", str(scenario_file), "--episodes", "400", "--seed", "3"]
    args += ["--checkpoint-every", "40", "--snapshot-every", "70", "--eval-episodes", "0"]
    args += ["--no-progress"]
    args += ["--out", str(folder), *extra]
    code = f"import sys; from sumo_acl.cli import main; sys.exit(main({args!r}))"
    return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.DEVNULL)


def checkpointed_episodes(folder: Path) -> int:
    try:
        return int(torch.load(folder / "checkpoint.pt", weights_only=True)["episodes"])
    except (FileNotFoundError, RuntimeError, EOFError):
        return -1  # not there yet (a checkpoint appears by rename, never half-written)


@pytest.mark.slow
def test_run_killed_at_several_points_resumes_to_the_uninterrupted_end(
    scenario: Scenario, tmp_path: Path
) -> None:
    scenario_file = tmp_path / "tiny.toml"
    scenario_file.write_text(dumps(scenario))
    whole = run_cli(tmp_path / "whole", scenario_file)
    cut = tmp_path / "cut"
    # Kill at three points: right at a checkpoint, a little after, well into a rollout (the
    # delays are short: a tiny run in steady traffic trains about 300 episodes a second).
    for after_episodes, delay in ((40, 0.0), (120, 0.05), (200, 0.1)):
        proc = run_cli(cut, scenario_file, *(["--resume"] if cut.exists() else []))
        deadline = time.monotonic() + 120
        while checkpointed_episodes(cut) < after_episodes and time.monotonic() < deadline:
            assert proc.poll() is None, "the run ended before it was killed"
            time.sleep(0.02)
        time.sleep(delay)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        state = torch.load(cut / "checkpoint.pt", weights_only=True)
        assert not state["complete"], "the run finished before it was killed"
        # The CSV holds at least every row the checkpoint counts (rows past it are redone).
        assert len(read_metrics(cut / "metrics.csv")) >= state["episodes"]
    assert whole.wait() == 0
    assert run_cli(cut, scenario_file, "--resume").wait() == 0
    a, b = read_metrics(tmp_path / "whole" / "metrics.csv"), read_metrics(cut / "metrics.csv")
    assert [int(r["episode"]) for r in b] == list(range(400))  # no torn or duplicated row
    assert all(None not in r.values() and len(r) == len(COLUMNS) for r in b)
    assert seed_columns(a) == seed_columns(b)
    torch.testing.assert_close(
        load_policy(tmp_path / "whole" / "policy.pt").state_dict(),
        load_policy(cut / "policy.pt").state_dict(),
        rtol=0,
        atol=0,
    )
    assert not [p for p in cut.iterdir() if p.name.startswith(".")]  # no temporary left
    # The same snapshots, at the same episodes and steps, with the same weights.
    whole_index = read_snapshot_index(tmp_path / "whole" / "snapshots.csv")
    cut_index = read_snapshot_index(cut / "snapshots.csv")
    assert [r[:2] + r[3:] for r in whole_index] == [r[:2] + r[3:] for r in cut_index]
    for *_, name in whole_index:
        torch.testing.assert_close(
            load_policy(tmp_path / "whole" / "snapshots" / name).state_dict(),
            load_policy(cut / "snapshots" / name).state_dict(), rtol=0, atol=0,
        )  # fmt: skip
    assert not [p for p in (cut / "snapshots").iterdir() if p.name.startswith(".")]


def test_snapshots_of_the_policy_during_training(scenario: Scenario, tmp_path: Path) -> None:
    rows = train(scenario, tmp_path / "run", episodes=60, snapshot_every=20)
    index = read_snapshot_index(tmp_path / "run" / "snapshots.csv")
    episodes = [e for e, *_ in index]
    # The untrained policy, then the first update at least 20 episodes after the last, the end.
    assert episodes[0] == 0 and episodes[-1] == 60 and len(episodes) >= 4
    assert all(b - a >= 20 for a, b in itertools.pairwise(episodes[:-1]))
    # Env steps at a snapshot: past the last finished episode's end, before the next one's.
    ends = [int(r["step"]) for r in rows]
    for e, step, *_ in index[1:]:
        assert ends[e - 1] <= step and (e == len(ends) or step < ends[e])
    final = load_policy(tmp_path / "run" / "snapshots" / index[-1][3]).state_dict()
    torch.testing.assert_close(final, load_policy(tmp_path / "run" / "policy.pt").state_dict())
    first = load_policy(tmp_path / "run" / "snapshots" / index[0][3]).state_dict()
    assert not torch.equal(first["net.0.weight"], final["net.0.weight"])
    none = tmp_path / "none"
    train(scenario, none, episodes=10, snapshot_every=0)
    assert not (none / "snapshots").exists() and not (none / "snapshots.csv").exists()


@pytest.mark.parametrize("backend", sorted(ENV_IDS))
def test_cli_train_smoke(
    backend: str, scenario: Scenario, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario_file = tmp_path / "tiny.toml"
    scenario_file.write_text(dumps(scenario))
    out = tmp_path / "run"
    argv = ["train", "--backend", backend, "--scenario", str(scenario_file), "--episodes", "6"]
    argv += ["--eval-episodes", "2", "--out", str(out), "--no-progress"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "trained 6 episodes" in text
    table = text.split("hard_brakes\n")[1].strip().splitlines()
    assert [line.split()[0] for line in table] == [str(k) for k in range(7)]
    assert all(line.split()[1] == "2" for line in table)
    assert len(read_metrics(out / "metrics.csv")) == 6
    assert sorted(p.name for p in out.iterdir()) == [
        "checkpoint.pt", "metrics.csv", "policy.pt", "run.lock", "run.toml", "snapshots",
        "snapshots.csv", "tb",
    ]  # fmt: skip
    assert any((out / "tb").iterdir())
    # The same command again: the folder is taken.
    assert main(argv) == 2
    assert "not empty; pass --resume" in capsys.readouterr().err
    # Resuming a finished run does nothing more, apart from clearing a killed write's leftover.
    (out / ".checkpoint.pt.x1y2").write_bytes(b"half")
    assert main([*argv, "--resume"]) == 0
    assert not (out / ".checkpoint.pt.x1y2").exists()
    assert len(read_metrics(out / "metrics.csv")) == 6


def test_resume_refuses_other_settings_naming_them(
    scenario: Scenario, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario_file = tmp_path / "tiny.toml"
    scenario_file.write_text(dumps(scenario))
    out = tmp_path / "run"
    argv = ["train", "--scenario", str(scenario_file), "--episodes", "4", "--out", str(out)]
    argv += ["--eval-episodes", "0", "--no-progress"]
    assert main(argv) == 0
    assert main([*argv, "--seed", "9", "--episodes", "6", "--resume"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        f"sumo-acl: error: --resume: this command's settings differ from {out / 'run.toml'}: "
        "train.episodes = 4 there, 6 here; train.seed = 0 there, 9 here; resume with the run's "
        "own (only --episodes may change, to extend the run)"
    )
    assert main([*argv, "--episodes", "3", "--resume"]) == 2  # not shorter than trained
    assert capsys.readouterr().err.strip() == (
        f"sumo-acl: error: --episodes 3: the run in {out} has trained 4 episodes already; give "
        "at least 4"
    )
    assert "episodes = 4" in (out / "run.toml").read_text()  # refused: nothing rewritten
    with pytest.raises(SystemExit) as exit_info:
        main([*argv, "--method", "nope"])
    assert exit_info.value.code == 2


@pytest.mark.parametrize("envs", [1, 2])
def test_resume_with_more_episodes_ends_where_the_longer_run_ends(
    scenario: Scenario, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, envs: int
) -> None:
    """A finished 30-episode run extended to 70, and one stopped early and taken to 70, end
    exactly as an uninterrupted 70-episode run: metrics, policy, snapshots, run.toml."""
    kw = {"envs": envs, "snapshot_every": 15, "checkpoint_every": 10}
    whole = tmp_path / "whole"
    rows = train(scenario, whole, episodes=70, **kw)
    short = tmp_path / "short"
    train(scenario, short, episodes=30, **kw)
    state = torch.load(short / "checkpoint.pt", weights_only=True)
    assert state["complete"] and state["last_rollout"]["episodes"] < 30
    assert read_snapshot_index(short / "snapshots.csv")[-1][0] == 30  # the cut-short end's
    config = TrainConfig("rd-acppo-exp", episodes=70, seed=5, **kw)  # type: ignore[arg-type]
    stopped = tmp_path / "stopped"
    cut = dataclasses.replace(config, episodes=40)
    run_interrupted(monkeypatch, Trainer(cut, scenario, stopped, progress=False).run, 3)
    assert not torch.load(stopped / "checkpoint.pt", weights_only=True)["complete"]
    for folder in (short, stopped):
        Trainer(config, scenario, folder, resume=True, progress=False).run()
        assert seed_columns(read_metrics(folder / "metrics.csv")) == seed_columns(rows)
        torch.testing.assert_close(
            load_policy(whole / "policy.pt").state_dict(),
            load_policy(folder / "policy.pt").state_dict(), rtol=0, atol=0,
        )  # fmt: skip
        assert (folder / "run.toml").read_text() == (whole / "run.toml").read_text()
        index = read_snapshot_index(folder / "snapshots.csv")
        expected = read_snapshot_index(whole / "snapshots.csv")
        assert [r[:2] + r[3:] for r in index] == [r[:2] + r[3:] for r in expected]
        assert sorted(p.name for p in (folder / "snapshots").iterdir()) == [r[3] for r in expected]


def test_the_cli_trains_as_long_as_the_library_by_default() -> None:
    """`sumo-acl train` spells TrainConfig's episode count out; the two must not drift."""
    from sumo_acl.cli import build_parser
    from sumo_acl.sweep.config import TrainSweep
    from sumo_acl.train import TrainConfig

    args = build_parser().parse_args(["train"])
    assert args.episodes == TrainConfig.episodes == TrainSweep().episodes


def test_tensorboard_holds_every_episode_s_scalars_and_each_update_s(
    scenario: Scenario, tmp_path: Path
) -> None:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    rows = train(scenario, tmp_path / "run", episodes=30)
    events = EventAccumulator(str(tmp_path / "run" / "tb"))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    assert {"episode/return", "episode/n_sv", "episode/success", "loss/actor"} <= tags
    for tag, column in (("episode/return", "return"), ("episode/n_sv", "n_sv"),
                        ("curriculum/prob_6", "prob_6")):  # fmt: skip
        scalars = events.Scalars(tag)
        assert [s.step for s in scalars] == list(range(30))
        np.testing.assert_allclose([s.value for s in scalars], [float(r[column]) for r in rows],
                                   rtol=1e-6, atol=1e-6)  # fmt: skip
    success = [s.value for s in events.Scalars("episode/success")]
    assert success == [float(r["outcome"] == "success") for r in rows]


def test_a_checkpoint_of_an_older_version_is_refused_in_one_line(
    scenario: Scenario, tmp_path: Path
) -> None:
    config = TrainConfig("rd-acppo-exp", episodes=5, seed=1, checkpoint_every=1)
    Trainer(config, scenario, tmp_path / "run", progress=False).run()
    path = tmp_path / "run" / "checkpoint.pt"
    state = torch.load(path, weights_only=True)
    for version, message in ((1, r"version 1, from an older sumo-acl whose runs this one cannot "
                              r"continue \(it reads version 2\); start the run again"),
                             (99, r"version 99 unknown$")):  # fmt: skip
        torch.save({**state, "version": version}, path)
        with pytest.raises(ValueError, match=message):
            Trainer(config, scenario, tmp_path / "run", resume=True, progress=False)


def test_a_run_that_fails_before_its_first_checkpoint_leaves_nothing(
    scenario: Scenario, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Its files go (and its folder, if it made it): the same command then runs, not "not
    empty; pass --resume" (a placement that cannot fit failed in the first rollout so)."""
    from sumo_acl.train.workers import WorkerPool

    def fails(self: WorkerPool) -> object:
        raise ValueError("placement: 6 SVs do not fit")

    config = TrainConfig("rd-acppo-exp", episodes=20, seed=5)
    made, kept = tmp_path / "new", tmp_path / "empty"
    kept.mkdir()
    with monkeypatch.context() as patch:
        patch.setattr(WorkerPool, "finish", fails)
        for folder in (made, kept):
            with pytest.raises(ValueError, match="do not fit"):
                Trainer(config, scenario, folder, progress=False).run()
    assert not made.exists() and list(kept.iterdir()) == []
    rows = seed_columns(train(scenario, made, episodes=20))
    assert rows == seed_columns(train(scenario, tmp_path / "again", episodes=20))
