"""``evaluate --policy`` tests a policy on the scenario its run trained on, unless told."""

from __future__ import annotations

from pathlib import Path

import pytest
from small import small_ppo
from tracks import load_fixed

from sumo_acl.cli import main
from sumo_acl.evaluation.output import read_settings, run_scenario
from sumo_acl.typedconfig import ConfigError, dumps


def test_evaluate_reads_the_runs_own_scenario(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fixed = small_ppo(load_fixed())  # the 8 x 6 observation: not the paper scenario's 10 x 6
    scenario_file = tmp_path / "fixed.toml"
    scenario_file.write_text(dumps(fixed))
    run = tmp_path / "run"
    train = ["train", "--scenario", str(scenario_file), "--episodes", "4", "--eval-episodes", "0",
             "--no-progress", "--out", str(run)]  # fmt: skip
    assert main(train) == 0
    assert run_scenario(run) == fixed
    capsys.readouterr()
    test = ["evaluate", "--policy", str(run / "policy.pt"), "--episodes", "1", "--n-sv", "0,2",
            "--no-ssm", "--no-progress"]  # fmt: skip
    assert main([*test, "--out", str(tmp_path / "own")]) == 0
    printed = capsys.readouterr().out
    assert f"scenario: {run.resolve() / 'run.toml'}" in printed and "note:" not in printed
    settings = read_settings(tmp_path / "own" / "eval.toml")
    assert settings.scenario == str(run.resolve() / "run.toml") and settings.traffic == "fixed"
    # Overridden: another traffic is tested, and said.
    assert main([*test, "--traffic", "steady", "--out", str(tmp_path / "steady")]) == 0
    assert "note: tested with another traffic than the policy trained with" in (
        capsys.readouterr().out
    )
    # The paper scenario's observation is another one: refused in one line, as before.
    assert main([*test, "--scenario", "scenarios/paper.toml", "--out", str(tmp_path / "p")]) == 2
    assert "the env has observation (10, 6)" in capsys.readouterr().err


def test_a_policy_without_run_toml_takes_the_default(tmp_path: Path) -> None:
    assert run_scenario(tmp_path) is None
    (tmp_path / "run.toml").write_text('[train]\nmethod = "x"\n[traffic]\nmode = "sideways"\n')
    with pytest.raises(ConfigError, match=r"run\.toml: traffic\.mode = 'sideways'"):
        run_scenario(tmp_path)


def test_a_run_folder_moved_with_its_network_still_finds_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """run.toml names the network relative to the run folder (as a scenario file does), so a
    run committed or moved together with its networks tests on its own junction; a run.toml
    that names it absolutely (older runs) still resumes."""
    import dataclasses
    import re
    import shutil

    from sumo_acl.train import TrainConfig, Trainer

    tee = Path(__file__).resolve().parents[1] / "networks" / "families" / "heldout" / "heldout-000"
    project = tmp_path / "a"
    shutil.copytree(tee, project / "networks" / "t3")
    base = small_ppo(load_fixed())
    scenario = dataclasses.replace(
        base, network=dataclasses.replace(base.network, dir=str(project / "networks" / "t3"))
    )
    run = project / "results" / "run"
    config = TrainConfig("random-cppo", episodes=3, seed=1)
    Trainer(config, scenario, run, progress=False).run()
    text = (run / "run.toml").read_text()
    assert 'dir = "../../networks/t3"' in text
    moved = tmp_path / "b"
    shutil.move(project, moved)
    found = run_scenario(moved / "results" / "run")
    assert found is not None and found.network.dir == str(moved / "networks" / "t3")
    policy = moved / "results" / "run" / "policy.pt"
    test = ["evaluate", "--policy", str(policy), "--episodes", "2", "--n-sv", "0", "--no-ssm",
            "--no-progress", "--out", str(tmp_path / "e")]  # fmt: skip
    assert main(test) == 0
    assert "(network " not in capsys.readouterr().out
    # The older form, an absolute folder: the same settings, so --resume takes the run on.
    old = re.sub(r'dir = "[^"]*"', f'dir = "{moved / "networks" / "t3"}"', text)
    (moved / "results" / "run" / "run.toml").write_text(old)
    moved_scenario = dataclasses.replace(scenario, network=found.network)
    longer = dataclasses.replace(config, episodes=5)
    done = Trainer(longer, moved_scenario, moved / "results" / "run", resume=True, progress=False)
    assert done.run().episodes == 5
