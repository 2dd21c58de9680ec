"""Learning curves: every snapshot of a run tested on the test scenes, resumably, in parallel."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from small import small_ppo

from sumo_acl.cli import main
from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.evaluation import evaluate, summarize
from sumo_acl.evaluation.curves import (
    EVALS_FILE,
    EVALS_SETTINGS_FILE,
    evaluate_snapshots,
    read_evals,
)
from sumo_acl.ppo import load_policy
from sumo_acl.scenario import load_scenario
from sumo_acl.train import TrainConfig, Trainer
from sumo_acl.train.trainer import read_snapshot_index


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    scenario = small_ppo(load_scenario(), rollout_steps=64, minibatch_size=32, epochs=1)
    folder = tmp_path_factory.mktemp("curves") / "run"
    config = TrainConfig("random-cppo", episodes=30, seed=2, snapshot_every=10)
    Trainer(config, scenario, folder, progress=False).run()
    return folder


def test_each_snapshot_tested_like_evaluate_would(run: Path, tmp_path: Path) -> None:
    (run / EVALS_FILE).unlink(missing_ok=True)  # the run is shared: start from no evaluation
    scenario = load_scenario()
    out = evaluate_snapshots(run, SUMO_ENV_ID, scenario, (0, 5), 3, seed=0, jobs=2)
    points = read_evals(out)
    index = read_snapshot_index(run / "snapshots.csv")
    assert [(p.episode, p.step, p.n_sv) for p in points] == [
        (e, s, n) for e, s, _, _ in index for n in (0, 5)
    ]
    # A point is what `evaluate` gives for that snapshot on the same test scenes.
    e, _, _, name = index[1]
    records = evaluate(load_policy(run / "snapshots" / name), SUMO_ENV_ID, scenario, (5,), 3, 0)
    (s,) = summarize(records)
    point = next(p for p in points if (p.episode, p.n_sv) == (e, 5))
    assert point.counts == {o: r.k for o, r in s.rates.items()} and point.episodes == 3
    # Resumable: a missing snapshot is tested again, the others are kept as they are.
    text = out.read_text().splitlines()
    out.write_text("\n".join([text[0], *text[3:]]) + "\n")  # drop the first snapshot's rows
    before = out.stat().st_mtime_ns
    evaluate_snapshots(run, SUMO_ENV_ID, scenario, (0, 5), 3, seed=0, jobs=1)
    assert read_evals(out) == points and out.stat().st_mtime_ns != before
    # Another setting of any kind is refused, naming it: never mixed into the same file.
    import dataclasses

    from sumo_acl.envs import HIGHWAY_ENV_ID

    fixed = dataclasses.replace(
        scenario, traffic=dataclasses.replace(scenario.traffic, mode="fixed")
    )
    for args, named in (
        ((SUMO_ENV_ID, scenario, (0, 5), 4, 0), "episodes = 3 there, 4 here"),
        ((SUMO_ENV_ID, scenario, (0, 6), 3, 0), "n_sv = [0, 5] there, [0, 6] here"),
        ((HIGHWAY_ENV_ID, scenario, (0, 5), 3, 0), f"backend = '{SUMO_ENV_ID}' there"),
        ((SUMO_ENV_ID, scenario, (0, 5), 3, 9), "seed = 0 there, 9 here"),
        ((SUMO_ENV_ID, fixed, (0, 5), 3, 0), "scenario = '"),
    ):
        with pytest.raises(ValueError, match=re.escape(named)):
            evaluate_snapshots(run, *args)
    assert read_evals(out) == points  # untouched
    (run / EVALS_SETTINGS_FILE).unlink()  # an evals.csv of unknown making: refused too
    with pytest.raises(ValueError, match="its settings are unknown"):
        evaluate_snapshots(run, SUMO_ENV_ID, scenario, (0, 5), 3, seed=0)


def test_cli_snapshots_and_its_errors(run: Path, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    (run / EVALS_FILE).unlink(missing_ok=True)
    argv = ["evaluate", "--snapshots", str(run), "--episodes", "2", "--n-sv", "1", "--no-progress"]
    assert main(argv) == 0
    assert len(read_evals(run / EVALS_FILE)) == len(read_snapshot_index(run / "snapshots.csv"))
    assert main([*argv, "--out", str(tmp_path / "x")]) == 2
    assert "--snapshots writes RUN_DIR/evals.csv" in capsys.readouterr().err
    assert main(["evaluate", "--snapshots", str(tmp_path), "--no-progress"]) == 2
    assert "no snapshots in this run folder" in capsys.readouterr().err
    assert main(["evaluate", "--driver", "gap", "--no-progress"]) == 2
    assert "--out: give the output folder" in capsys.readouterr().err
