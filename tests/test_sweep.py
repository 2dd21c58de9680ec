"""Sweeps on local Ray: the same outputs as the sequential commands, retries, skipping."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from test_train import seed_columns, tiny

from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.evaluation import evaluate, output
from sumo_acl.evaluation.report import discover
from sumo_acl.ppo import load_policy
from sumo_acl.scenario import load_scenario
from sumo_acl.sweep.config import load_sweep
from sumo_acl.sweep.plan import EvalShard, TrainJob
from sumo_acl.sweep.tasks import eval_task, train_task
from sumo_acl.train import TrainConfig, Trainer
from sumo_acl.train.records import read_metrics
from sumo_acl.typedconfig import dumps

ray = pytest.importorskip("ray")
from sumo_acl.sweep.driver import run_sweep  # noqa: E402

SWEEP = """
out = "sweep"
scenarios = ["tiny.toml"]
retries = 2

[train]
methods = ["fixed-ppo", "random-cppo"]
seeds = [4]
backends = ["sumo"]
episodes = 12
checkpoint_every = 6

[evaluate]
backends = ["sumo"]
episodes = 3
n_sv = [0, 5]
seed = 7
ssm = false
"""


@pytest.fixture(scope="module")
def local_ray() -> Any:
    # Two workers, as on this machine.
    ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR")
    yield ray
    ray.shutdown()


@pytest.fixture
def sweep_file(tmp_path: Path) -> Path:
    (tmp_path / "tiny.toml").write_text(dumps(tiny(load_scenario())))
    (tmp_path / "bad.toml").write_text("[ppo]\ngamma = 7.0\n")
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP)
    return path


def test_sweep_equals_the_sequential_commands_and_skips_when_done(
    local_ray: Any, sweep_file: Path, tmp_path: Path
) -> None:
    config = load_sweep(sweep_file)
    report = run_sweep(config, progress=False)
    assert not report.failed and not report.retried
    assert len(report.trained) == 2 and len(report.evaluated) == 2
    scenario = load_scenario(tmp_path / "tiny.toml")
    for method in ("fixed-ppo", "random-cppo"):
        swept = tmp_path / "sweep" / "tiny" / "sumo" / method / "seed4"
        alone = tmp_path / "alone" / method
        Trainer(TrainConfig(method, episodes=12, seed=4, checkpoint_every=6), scenario, alone,
                progress=False).run()  # fmt: skip
        assert seed_columns(read_metrics(swept / "metrics.csv")) == seed_columns(
            read_metrics(alone / "metrics.csv")
        )
        # As `sumo-acl evaluate --episodes 3 --n-sv 0,5 --seed 7 --no-ssm` writes it.
        records = evaluate(load_policy(alone / "policy.pt"), SUMO_ENV_ID, scenario, [0, 5], 3, 7)
        settings = output.EvalSettings(str(alone), "sumo", 3, (0, 5), 7, False, "tiny.toml")
        output.write_evaluation(alone / "eval", records, settings)
        evaluated = tmp_path / "sweep" / "tiny" / "eval" / "sumo" / "sumo" / method / "seed4"
        for name in (output.EPISODES_FILE, output.SUMMARY_FILE):
            assert (evaluated / name).read_bytes() == (alone / "eval" / name).read_bytes()
        saved = output.read_settings(evaluated / output.SETTINGS_FILE)
        # The run's network, as evaluate records it (run.toml names it relative to the run).
        assert (saved.method, saved.train_network) == (method, "cross4")
        # In the run's scenario's traffic (paper.toml's steady), as evaluate records it; the
        # sweeps before 2026-12-24 wrote "fixed" here.
        assert saved.traffic == scenario.traffic.mode == "steady"
    again = run_sweep(config, progress=False)
    assert again.work_done == 0 and again.episodes == 0
    assert len(again.skipped) == 4
    # compare reads the sweep's folders as they are.
    evals, runs = discover([tmp_path / "sweep"])
    assert sorted(e.settings.method for e in evals) == ["fixed-ppo", "random-cppo"]
    assert sorted(r.method for r in runs) == ["fixed-ppo", "random-cppo"]


# The flaky tasks fail on their first attempt only: a marker file beside the sweep folder
# (tmp/sweep/tiny/sumo/METHOD/seed4 -> tmp/marks) remembers the attempt.


def flaky_train(job: TrainJob) -> dict[str, Any]:
    mark = Path(job.folder).parents[4] / "marks" / f"train-{job.method}"
    if not mark.exists():
        mark.write_text("failed once")
        raise RuntimeError("injected failure")
    return train_task(job)


def crashing_eval(shard: EvalShard) -> list[Any]:
    mark = Path(shard.job.folder).parents[6] / "marks" / f"eval-{shard.job.run.method}-{shard.n_sv}"
    if not mark.exists():
        mark.write_text("crashed once")
        os._exit(1)  # the worker process dies, as on a SUMO segfault
    return eval_task(shard)


def test_failed_tasks_are_retried_and_reported(
    local_ray: Any, sweep_file: Path, tmp_path: Path
) -> None:
    marks = tmp_path / "marks"
    marks.mkdir()
    # Ray's workers do not see this test module: ship these functions by value.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    config = load_sweep(sweep_file)
    report = run_sweep(config, progress=False, train_fn=flaky_train, eval_fn=crashing_eval)
    assert not report.failed
    assert len(report.trained) == 2 and len(report.evaluated) == 2
    assert sum("injected failure" in r for r in report.retried) == 2
    assert sum(r.startswith("evaluate") for r in report.retried) == 4  # 2 runs x 2 shards
    # No retries left: the failure is reported, the other run's results are kept.
    for mark in marks.iterdir():
        mark.unlink()
    (marks / "train-random-cppo").write_text("random-cppo will not fail")
    out = tmp_path / "sweep2"
    sweep_file.write_text(SWEEP.replace('out = "sweep"', 'out = "sweep2"').replace(
        "retries = 2", "retries = 0"))  # fmt: skip
    report = run_sweep(load_sweep(sweep_file), progress=False, train_fn=flaky_train)
    assert report.failed == [
        "train tiny/sumo/fixed-ppo/seed4: RuntimeError: injected failure",
        "evaluate tiny/sumo/fixed-ppo/seed4 on sumo: not run, its training failed",
    ]
    assert report.trained == ["train tiny/sumo/random-cppo/seed4"]
    assert [p.parts[-3] for p in out.glob("tiny/sumo/*/seed4/policy.pt")] == ["random-cppo"]
    assert len(report.evaluated) == 1


def test_without_ray_sweep_says_how_to_install(tmp_path: Path) -> None:
    code = (
        "import sys; sys.modules['ray'] = None; from sumo_acl.cli import main; "
        "sys.exit(main(sys.argv[1:]))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code, "sweep", "--config", str(tmp_path / "none.toml")],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "sumo-acl: error: sweeps run on Ray, which is not installed; install it with: "
        "pip install 'sumo-acl[ray]'"
    ]


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (('methods = ["fixed-ppo", "random-cppo"]', 'methods = ["ppo"]'), "train.methods[0]"),
        (("seeds = [4]", "seeds = []"), "train.seeds: empty"),
        (
            ('backends = ["sumo"]\nepisodes = 12', 'backends = ["carla"]\nepisodes = 12'),
            "train.backends[0] = 'carla'",
        ),
        (("episodes = 3", "episodes = 0"), "evaluate.episodes = 0"),
        (("retries = 2", "retry = 2"), "retry"),
        (("seeds = [4]\n", ""), "[train] must name seeds (what the sweep runs)"),
        (
            ('scenarios = ["tiny.toml"]', 'scenarios = ["nowhere.toml"]'),
            "nowhere.toml: no such file",
        ),
        (
            ('scenarios = ["tiny.toml"]', 'scenarios = ["bad.toml"]'),
            "bad.toml: ppo.gamma = 7.0: must be <= 1.0",
        ),
        (
            (
                "checkpoint_every = 6",
                'checkpoint_every = 6\nhighway_methods = ["fixed-ppo", "manual-cppo"]',
            ),
            "train.highway_methods: manual-cppo not in train.methods; allowed: fixed-ppo",
        ),
    ],
)
def test_bad_sweep_files_get_one_line(
    sweep_file: Path, change: tuple[str, str], expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from sumo_acl.cli import main

    assert change[0] in SWEEP
    sweep_file.write_text(SWEEP.replace(*change))
    assert main(["sweep", "--config", str(sweep_file)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("sumo-acl: error: ") and expected in err and "\n" not in err


def test_highway_methods_train_a_subset_on_highway(sweep_file: Path) -> None:
    from sumo_acl.sweep.plan import plan

    text = SWEEP.replace(
        'backends = ["sumo"]\nepisodes = 12', 'backends = ["sumo", "highway"]\nepisodes = 12'
    )
    sweep_file.write_text(
        text.replace(
            "checkpoint_every = 6", 'checkpoint_every = 6\nhighway_methods = ["random-cppo"]'
        )
    )
    runs, evals = plan(load_sweep(sweep_file))
    assert [(r.backend, r.method) for r in runs] == [
        ("sumo", "fixed-ppo"), ("sumo", "random-cppo"), ("highway", "random-cppo"),
    ]  # fmt: skip
    assert len(evals) == 3  # one evaluation backend per run
    sweep_file.write_text(text)  # empty: every method on every backend
    assert len(plan(load_sweep(sweep_file))[0]) == 4


def test_highway_runs_train_their_own_episode_count(sweep_file: Path) -> None:
    from sumo_acl.sweep.plan import plan

    text = SWEEP.replace(
        'backends = ["sumo"]\nepisodes = 12', 'backends = ["sumo", "highway"]\nepisodes = 12'
    )
    sweep_file.write_text(
        text.replace("checkpoint_every = 6", "checkpoint_every = 6\nhighway_episodes = 5")
    )
    runs = plan(load_sweep(sweep_file))[0]
    assert {(r.backend, r.episodes) for r in runs} == {("sumo", 12), ("highway", 5)}
    sweep_file.write_text(text)  # unset: the same count on both
    assert {r.episodes for r in plan(load_sweep(sweep_file))[0]} == {12}


def test_ray_cpus_is_for_local_ray_only(
    sweep_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from sumo_acl.cli import main

    sweep_file.write_text(SWEEP)
    args = ["sweep", "--config", str(sweep_file), "--ray-address", "10.0.0.1:6379"]
    assert main([*args, "--ray-cpus", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "sumo-acl: error: --ray-cpus: for local Ray only; a cluster has the CPUs it has"
    with pytest.raises(SystemExit) as exit_info:  # argparse's own refusal
        main(["sweep", "--config", str(sweep_file), "--ray-cpus", "0"])
    assert exit_info.value.code == 2
    assert "--ray-cpus" in capsys.readouterr().err


def test_an_empty_sweep_file_runs_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Not the default full sweep (6 methods x 3 seeds x 20,000 episodes): one line, exit 2."""
    from sumo_acl.cli import main

    empty = tmp_path / "empty.toml"
    empty.write_text("")
    assert main(["sweep", "--config", str(empty)]) == 2
    err = capsys.readouterr().err.strip()
    assert "[train] must name methods, seeds, episodes" in err and "\n" not in err
    assert not (tmp_path / "runs").exists()
