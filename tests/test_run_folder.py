"""Run folders a scheduler can trust: resume from nothing, one writer, complete scenarios."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from small import small_ppo

from sumo_acl.cli import main
from sumo_acl.ppo import load_policy
from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.train.lock import LOCK_FILE, FolderLockedError, RunLock
from sumo_acl.train.records import COLUMNS, WALL_COLUMNS, read_metrics
from sumo_acl.typedconfig import ConfigError, dumps


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper scenario with small PPO updates, so that short runs update often."""
    path = tmp_path_factory.mktemp("scenario") / "tiny.toml"
    path.write_text(dumps(small_ppo(load_scenario())))
    return path


def train_argv(scenario_file: Path, out: Path, episodes: int, every: int) -> list[str]:
    return [
        "train", "--scenario", str(scenario_file), "--episodes", str(episodes), "--seed", "4",
        "--checkpoint-every", str(every), "--snapshot-every", "20", "--eval-episodes", "0",
        "--no-progress", "--out", str(out),
    ]  # fmt: skip


def spawn(argv: list[str]) -> subprocess.Popen[bytes]:
    code = f"import sys; from sumo_acl.cli import main; sys.exit(main({argv!r}))"
    return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.DEVNULL)


def wait_for(condition: object, proc: subprocess.Popen[bytes], what: str) -> None:
    deadline = time.monotonic() + 120
    while not condition():  # type: ignore[operator]
        assert proc.poll() is None, f"the run ended before {what}"
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.02)


def rows(folder: Path) -> int:
    try:
        return len(read_metrics(folder / "metrics.csv"))
    except (FileNotFoundError, ValueError):
        return 0


def same_run(a: Path, b: Path) -> None:
    """Two run folders hold the same run: rows (but wall clock), policy, snapshots."""

    def seeded(folder: Path) -> list[list[str]]:
        return [[r[c] for c in COLUMNS if c not in WALL_COLUMNS] for r in read_metrics(folder)]

    assert seeded(a / "metrics.csv") == seeded(b / "metrics.csv")
    torch.testing.assert_close(
        load_policy(a / "policy.pt").state_dict(), load_policy(b / "policy.pt").state_dict(),
        rtol=0, atol=0,
    )  # fmt: skip
    assert sorted(p.name for p in (a / "snapshots").iterdir()) == sorted(
        p.name for p in (b / "snapshots").iterdir()
    )


@pytest.mark.slow
def test_resume_after_a_kill_before_the_first_checkpoint_starts_over(
    scenario_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    # One checkpoint, at the end. Rows reach the file in buffer-sized batches (about 50), so
    # the run must be long enough to be killed well before it ends.
    argv = train_argv(scenario_file, cut, episodes=400, every=1000)
    proc = spawn(argv)
    wait_for(lambda: rows(cut) >= 30, proc, "30 episodes were written")
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (cut / "checkpoint.pt").exists()
    assert (cut / "snapshots").is_dir() and rows(cut) >= 30  # what the killed run left
    left = rows(cut)
    capsys.readouterr()
    assert main([*argv, "--resume"]) == 0  # as a scheduler reruns it: --resume included
    out = capsys.readouterr().out.splitlines()
    assert out[0] == (
        f"--resume: no checkpoint in {cut}; starting the run from the beginning "
        f"(dropping {left} episode rows)"
    )
    assert main(train_argv(scenario_file, whole, episodes=400, every=1000)) == 0
    same_run(whole, cut)
    assert rows(cut) == 400


def test_resume_of_a_run_never_started(
    scenario_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "new"
    assert main([*train_argv(scenario_file, out, episodes=4, every=2), "--resume"]) == 0
    assert capsys.readouterr().out.startswith(f"--resume: no checkpoint in {out}; starting the")
    assert rows(out) == 4


def test_resume_refuses_a_folder_that_holds_no_run(
    scenario_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("my own file")
    assert main([*train_argv(scenario_file, out, episodes=4, every=2), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "holds no checkpoint, and files no run writes (notes.txt)" in err
    assert err.count("\n") == 1
    assert (out / "notes.txt").read_text() == "my own file"  # nothing removed


def test_a_second_writer_is_refused_with_the_holders_pid(
    scenario_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    argv = train_argv(scenario_file, out, episodes=4000, every=10)
    proc = spawn(argv)
    try:
        wait_for(lambda: (out / "checkpoint.pt").exists(), proc, "a checkpoint was taken")
        for extra in ([], ["--resume"]):  # a second start, or a scheduler's restart
            assert main([*argv, *extra]) == 2
            err = capsys.readouterr().err
            assert f"run folder {out}: being written by pid {proc.pid}" in err
            assert err.count("\n") == 1
        # Readers take no lock: the policy can be evaluated while the run writes.
        policy = out / "policy.pt"
        evaluate = ["evaluate", "--policy", str(policy), "--scenario", str(scenario_file)]
        evaluate += ["--episodes", "1", "--n-sv", "0", "--out", str(tmp_path / "eval")]
        assert main(evaluate) == 0
        os.kill(proc.pid, signal.SIGKILL)  # the kernel drops the lock with the process
        proc.wait()
        after = RunLock(out)
        after.acquire()
        after.release()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_the_lock_is_exclusive_and_released(tmp_path: Path) -> None:
    first, second = RunLock(tmp_path), RunLock(tmp_path)
    first.acquire()
    first.acquire()  # idempotent
    assert (tmp_path / LOCK_FILE).read_text() == f"{os.getpid()}\n"
    with pytest.raises(FolderLockedError, match=f"being written by pid {os.getpid()};"):
        second.acquire()
    assert not second.held
    first.release()
    second.acquire()
    assert second.held
    second.release()


@pytest.mark.parametrize(
    ("text", "missing"),
    [
        ("", "missing [network], [traffic], [ego], [episode], [observation], [reward], [ppo], "
             "[curriculum];"),
        ('[network]\ndir = "x"\n', "missing network.ego_arm, [traffic],"),
    ],
)  # fmt: skip
def test_a_scenario_file_must_name_every_section_and_setting(
    tmp_path: Path, text: str, missing: str
) -> None:
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    message = str(err.value)
    assert message.startswith(f"{path}: {missing}")
    assert "start from a copy of scenarios/paper.toml" in message and "\n" not in message


def test_a_scenario_missing_one_reward_value_is_refused(tmp_path: Path) -> None:
    # The library's defaults are not the paper scenario's: a left-out value would silently
    # be another reward.
    full = dumps(load_scenario())
    assert Scenario().reward.alpha4 != load_scenario().reward.alpha4
    path = tmp_path / "s.toml"
    path.write_text("\n".join(x for x in full.splitlines() if not x.startswith("alpha4 ")))
    with pytest.raises(ConfigError, match=r"missing reward\.alpha4;"):
        load_scenario(path)


def test_cli_empty_scenario_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    assert main(["train", "--scenario", os.devnull, "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"sumo-acl: error: {os.devnull}: missing [network],")
    assert err.count("\n") == 1
    assert not out.exists()


@pytest.mark.slow
def test_a_sweep_task_retried_after_a_kill_before_its_first_checkpoint_starts_over(
    scenario_file: Path, tmp_path: Path
) -> None:
    from sumo_acl.sweep.plan import TrainJob
    from sumo_acl.sweep.tasks import train_task

    def job(folder: Path) -> TrainJob:
        return TrainJob(
            scenario=str(scenario_file), backend="sumo", method="random-cppo", seed=2,
            episodes=400, checkpoint_every=1000, folder=str(folder),
        )  # fmt: skip

    cut = tmp_path / "cut"
    code = (
        "from sumo_acl.sweep.tasks import train_task; from sumo_acl.sweep.plan import TrainJob; "
        f"train_task(TrainJob(**{dataclasses.asdict(job(cut))!r}))"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.DEVNULL)
    wait_for(lambda: rows(cut) >= 20, proc, "20 episodes were written")
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (cut / "checkpoint.pt").exists()
    assert train_task(job(cut))["episodes"] == 400  # the retry, as Ray would run it
    train_task(job(tmp_path / "whole"))
    assert rows(cut) == 400
    same_run(tmp_path / "whole", cut)
