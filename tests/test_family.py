"""Junction families: seeded draws within the ranges, generation, the committed default."""

from __future__ import annotations

import csv
import dataclasses
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sumo_acl
from sumo_acl.netgen import load_spec, network_files
from sumo_acl.netgen.family import (
    FAMILY_FILE,
    FamilySpec,
    draw_specs,
    generate_family,
    load_family,
    members,
)
from sumo_acl.netgen.spec import arm_tasks
from sumo_acl.scenario import load_scenario
from sumo_acl.typedconfig import ConfigError


def test_draws_are_seeded_within_the_ranges_and_keep_the_ev_arm() -> None:
    family = FamilySpec(name="f", lanes=(1, 2), arm_length=(60.0, 80.0))
    specs = draw_specs(family, 40, seed=5)
    assert specs == draw_specs(family, 40, seed=5)
    assert specs[:10] == draw_specs(family, 10, seed=5)  # a prefix of a larger draw
    assert specs != draw_specs(family, 40, seed=6)
    assert [s.name for s in specs[:3]] == ["f-000", "f-001", "f-002"]
    counts = {len(s.arms) for s in specs}
    assert counts == {3, 4}
    for s in specs:
        arms = {a.name: a for a in s.arms}
        assert arms["S"].angle == 270.0
        assert all(0.0 <= a.angle < 360.0 for a in s.arms)
        assert 1 <= s.lanes <= 2 and 60.0 <= s.arm_length <= 80.0
        assert 3.0 <= s.lane_width <= 3.75 and 10.0 <= s.speed_limit <= 13.89
        assert s.junction_type in family.junction_types
        for name, nominal in (("E", 0.0), ("W", 180.0), ("N", 90.0)):
            if name in arms:
                off = (arms[name].angle - nominal + 180.0) % 360.0 - 180.0
                assert abs(off) <= family.angle_jitter + 1e-9
        if len(s.arms) == 3:
            assert set(arms) == {"E", "W", "S"}
            assert arm_tasks(s, "S") == ("left", "right")
        if s.junction_type != "priority":
            assert {a.priority for a in s.arms} == {1}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"lanes": [3, 1]}, "lanes = \\[3, 1\\]: the low end is above the high end"),
        ({"arms": [3, 5]}, "arms"),
        ({"angle_jitter": 40.0}, "angle_jitter"),
        ({"junction_types": []}, "junction_types"),
        ({"junction_types": ["traffic_light"]}, "junction_types"),
    ],
)
def test_bad_family_spec_is_a_clear_error(data: dict, message: str) -> None:
    from sumo_acl.typedconfig import load

    with pytest.raises(ConfigError, match=message):
        load(FamilySpec, data)


def test_cli_generates_a_family_and_each_member_runs_on_sumo(tmp_path: Path) -> None:
    spec = tmp_path / "fam.toml"
    spec.write_text('name = "tiny"\nlanes = [1, 2]\n')
    out = tmp_path / "tiny"
    cmd = [sys.executable, "-m", "sumo_acl.cli", "network", "family", "--spec", str(spec),
           "--count", "3", "--seed", "2", "--out", str(out)]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, check=True)
    assert "3 junction networks" in done.stdout
    folders = members(out)
    assert [f.name for f in folders] == ["tiny-000", "tiny-001", "tiny-002"]
    assert load_family(out / FAMILY_FILE) == load_family(spec)
    base = load_scenario()
    for folder, drawn in zip(folders, draw_specs(load_family(spec), 3, 2), strict=True):
        assert load_spec(network_files(folder).spec) == drawn
        scenario = dataclasses.replace(base, network=dataclasses.replace(base.network, dir=folder))
        env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=scenario)
        try:
            for task in env.unwrapped.tasks:
                env.reset(seed=1, options={"n_sv": 4, "task": task})
                assert len(env.unwrapped.backend.sv_states()) == 4
                while True:
                    _, _, terminated, truncated, info = env.step(1)
                    if terminated or truncated:
                        break
                assert info["outcome"] in ("success", "collision", "timeout")
        finally:
            env.close()
    bad = subprocess.run(
        [*cmd[:7], "--count", "0", "--out", str(tmp_path / "none")], capture_output=True, text=True
    )
    assert bad.returncode == 2
    (line,) = bad.stderr.strip().splitlines()
    assert line.startswith("sumo-acl network family: error: argument --count: 0: must be 1..10000")
    assert not (tmp_path / "none").exists()


@pytest.mark.parametrize(("split", "count", "seed"), [("default", 48, 0), ("heldout", 6, 1)])
def test_committed_families_are_their_specs_draws(
    repo: Path, split: str, count: int, seed: int
) -> None:
    folder = repo / "networks" / "families" / split
    family = load_family(repo / "networks" / "families" / f"{split}.toml")
    assert load_family(folder / FAMILY_FILE) == family
    drawn = draw_specs(family, count, seed)
    assert [load_spec(network_files(m).spec) for m in members(folder)] == drawn


def test_held_out_junctions_differ_from_the_training_ones(repo: Path) -> None:
    root = repo / "networks" / "families"

    def shapes(split: str) -> set[tuple]:
        specs = [load_spec(network_files(m).spec) for m in members(root / split)]
        return {(s.lanes, s.lane_width, s.arm_length, s.speed_limit, s.arms) for s in specs}

    train, held = shapes("default"), shapes("heldout")
    assert len(train) == 48 and len(held) == 6 and not train & held


def test_generate_family_rejects_a_zero_count(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="count = 0"):
        generate_family(FamilySpec(), 0, 0, tmp_path / "x")


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_start_speeds_above_the_network_limit_are_a_clear_error(
    tmp_path: Path, backend: str
) -> None:
    """Before, SUMO refused the EV's insertion deep inside reset ("Departure speed ... too
    high"); now the env says which setting exceeds which limit, when it is made."""
    from sumo_acl.netgen import JunctionSpec, generate

    folder = generate(JunctionSpec(name="slow", speed_limit=8.0), tmp_path / "slow").folder
    base = load_scenario()
    scenario = dataclasses.replace(base, network=dataclasses.replace(base.network, dir=folder))
    with pytest.raises(
        ValueError, match=r"the EV's start speed\) = 9.0 m/s: above the network's speed limit 8.0"
    ):
        gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=scenario)


def test_evaluate_tests_on_another_network(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Train here, test there: ``evaluate --network`` runs the same test on a held-out junction
    (a T: arms E, W, S) and records it; a folder that holds no network is one line, exit 2."""
    from sumo_acl.cli import main
    from sumo_acl.evaluation.output import read_settings

    repo = Path(__file__).resolve().parents[1]
    tee = repo / "networks" / "families" / "heldout" / "heldout-000"
    out = tmp_path / "eval"
    argv = ["evaluate", "--driver", "gap", "--episodes", "3", "--n-sv", "0,2", "--no-ssm"]
    assert main([*argv, "--network", str(tee), "--out", str(out)]) == 0
    settings = read_settings(out / "eval.toml")
    assert settings.network == str(tee.resolve())
    rows = (out / "episodes.csv").read_text().splitlines()
    header = rows[0].split(",")
    tasks = {r.split(",")[header.index("task")] for r in rows[1:]}
    assert len(rows) == 1 + 6 and tasks <= {"left", "right"}  # no straight on from S on the T
    # The same test on the scenario's own network has all three tasks and no network entry.
    assert main([*argv, "--out", str(tmp_path / "own")]) == 0
    own = read_settings(tmp_path / "own" / "eval.toml")
    assert own.network is None and own.traffic == "steady"  # the scenario's own traffic
    assert main([*argv, "--traffic", "fixed", "--out", str(tmp_path / "fixed")]) == 0
    assert read_settings(tmp_path / "fixed" / "eval.toml").traffic == "fixed"
    capsys.readouterr()
    assert main([*argv, "--network", str(tmp_path), "--out", str(tmp_path / "bad")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"sumo-acl: error: {tmp_path}: not a generated network") and (
        err.count("\n") == 1
    )
    assert not (tmp_path / "bad").exists()


def family_scenario(split: str = "default") -> object:
    repo = Path(__file__).resolve().parents[1]
    base = load_scenario()
    folder = repo / "networks" / "families" / split
    return dataclasses.replace(base, network=dataclasses.replace(base.network, dir=str(folder)))


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_an_env_on_a_family_draws_a_member_per_episode_from_its_seed(backend: str) -> None:
    """On both backends: before the TurnLane, highway-env refused every member of the family."""
    scenario = family_scenario()
    env = gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=scenario)
    try:
        seen = []
        for seed in range(12):
            obs, info = env.reset(seed=seed, options={"n_sv": 3})
            member = env.unwrapped.junction
            assert info["network"] == member.name
            assert info["task"] in arm_tasks(member, "S") == env.unwrapped.tasks
            assert env.observation_space.contains(obs)
            assert len(env.unwrapped.backend.sv_states()) == 3  # exact N_sv on every member
            while True:  # a whole episode on the member
                obs, _, terminated, truncated, step_info = env.step(4)
                if terminated or truncated:
                    break
            assert step_info["outcome"] in ("success", "collision", "timeout", "offroad")
            seen.append((info["network"], info["task"], obs.tobytes()))
        assert len({name for name, _, _ in seen}) >= 5  # members vary from episode to episode
        again = [env.reset(seed=s, options={"n_sv": 3})[1]["network"] for s in range(12)]
        assert again == [name for name, _, _ in seen]  # the same seed, the same member
        with pytest.raises(ValueError, match="a junction family; evaluate on one network"):
            from sumo_acl.evaluation import evaluate

            evaluate(lambda obs: 4, sumo_acl.SUMO_ENV_ID, scenario, [0], 1, 0)
    finally:
        env.close()


def test_training_on_a_family_is_seeded_and_records_each_episodes_task(tmp_path: Path) -> None:
    from small import small_ppo

    from sumo_acl.train import TrainConfig, Trainer
    from sumo_acl.train.records import read_metrics

    tiny = small_ppo(family_scenario())  # type: ignore[arg-type]
    config = TrainConfig(method="random-cppo", episodes=24, seed=3, checkpoint_every=8)
    runs = []
    for name in ("a", "b"):
        Trainer(config, tiny, tmp_path / name, progress=False).run()
        runs.append(read_metrics(tmp_path / name / "metrics.csv"))
    keep = [c for c in runs[0][0] if c != "wall_s"]
    assert [[r[c] for c in keep] for r in runs[0]] == [[r[c] for c in keep] for r in runs[1]]
    assert {r["task"] for r in runs[0]} <= {"left", "straight", "right"}
    assert len({r["task"] for r in runs[0]}) >= 2


def test_approach_frame_is_the_world_frame_on_the_default_junction() -> None:
    """On cross4 (EV arm S at 270 degrees, 100 m arms) the two frames give the same bytes;
    with the EV on the east arm, the approach frame sees it arrive from the south."""
    base = load_scenario()
    approach = dataclasses.replace(
        base, observation=dataclasses.replace(base.observation, frame="approach")
    )
    for backend in (sumo_acl.SUMO_ENV_ID, sumo_acl.HIGHWAY_ENV_ID):
        got = []
        for scenario in (base, approach):
            env = gym.make(backend, scenario=scenario)
            obs, _ = env.reset(seed=3, options={"n_sv": 5})
            steps = [obs] + [env.step(4)[0] for _ in range(4)]
            env.close()
            got.append(np.stack(steps))
        assert got[0].tobytes() == got[1].tobytes(), backend
    east = dataclasses.replace(approach, network=dataclasses.replace(base.network, ego_arm="E"))
    env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=east)
    obs, _ = env.reset(seed=3, options={"n_sv": 0})
    env.close()
    x, y, _, _, sin, _ = obs[0]
    assert y < -0.25 and abs(x) < 0.1 and sin == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_the_network_option_picks_the_member(backend: str) -> None:
    """The trainer's member draw reaches the env as ``options["network"]``."""
    from sumo_acl.envs.intersection import network_members

    scenario = family_scenario("heldout")
    env = gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=scenario)
    try:
        names = env.unwrapped.members
        assert names == network_members(scenario)  # type: ignore[arg-type]
        assert names == tuple(f"heldout-{k:03d}" for k in range(6))
        for name in (names[3], names[0], names[0], names[5]):
            _, info = env.reset(seed=1, options={"n_sv": 2, "network": name})
            assert info["network"] == env.unwrapped.junction.name == name
            assert info["task"] in arm_tasks(env.unwrapped.junction, "S")
            assert len(env.unwrapped.backend.sv_states()) == 2
        with pytest.raises(ValueError, match="reset option network = 'nope': allowed: heldout-000"):
            env.reset(seed=1, options={"network": "nope"})
    finally:
        env.close()


def test_training_draws_members_by_failures_and_resumes_the_draw(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With ``members = "failures"`` the trainer chooses each episode's member by the sampler's
    probabilities and reports each outcome to it: replaying the members and outcomes through a
    fresh sampler ends in the checkpoint's state, and a killed run resumes to it. One network
    is a clear error."""
    import torch
    from recording_env import record_envs, run_interrupted
    from small import small_ppo

    from sumo_acl.curriculum.members import MemberSampler
    from sumo_acl.envs.intersection import network_members
    from sumo_acl.train import TrainConfig, Trainer
    from sumo_acl.train.records import read_metrics

    base = small_ppo(family_scenario("heldout"))  # type: ignore[arg-type]
    curriculum = dataclasses.replace(base.curriculum, members="failures", member_rate=0.3)
    scenario = dataclasses.replace(base, curriculum=curriculum)
    config = TrainConfig(method="random-cppo", episodes=30, seed=4, checkpoint_every=10)
    with monkeypatch.context() as patch:
        envs = record_envs(patch)
        Trainer(config, scenario, tmp_path / "run", progress=False).run()
    (env,) = envs
    rows = read_metrics(tmp_path / "run" / "metrics.csv")
    state = torch.load(tmp_path / "run" / "checkpoint.pt", weights_only=False)
    # Every episode ran on the member the trainer chose, and the sampler heard its outcome:
    # replaying the members and outcomes through a fresh sampler ends in the checkpoint's.
    members = [options["network"] for _, options in env.resets[:30]]
    assert env.outcomes[:30] == [r["outcome"] for r in rows]
    replica = MemberSampler(network_members(scenario), 0, 0.5, 0.3)
    for member, outcome in zip(members, env.outcomes[:30], strict=True):
        replica.update(member, outcome)
    np.testing.assert_allclose(state["members"]["scores"], replica.scores, rtol=0, atol=0)
    assert any(s != 1.0 for s in replica.scores)
    assert len(set(members)) > 1
    # Killed after its second checkpoint and resumed, the run ends as the whole one: the
    # sampler's scores come back from the checkpoint, the workers' draws with their state.
    cut = tmp_path / "cut"
    run_interrupted(monkeypatch, Trainer(config, scenario, cut, progress=False).run, 3)
    kept = torch.load(cut / "checkpoint.pt", weights_only=False)["episodes"]
    assert 10 <= kept < 30
    Trainer(config, scenario, cut, resume=True, progress=False).run()
    resumed = torch.load(cut / "checkpoint.pt", weights_only=False)["members"]
    assert resumed["scores"] == state["members"]["scores"]
    keep = [c for c in rows[0] if c != "wall_s"]
    assert [[r[c] for c in keep] for r in read_metrics(cut / "metrics.csv")] == [
        [r[c] for c in keep] for r in rows
    ]
    one = dataclasses.replace(scenario, network=load_scenario().network)
    with pytest.raises(ValueError, match=r"curriculum\.members = 'failures': needs a junction"):
        Trainer(config, one, tmp_path / "one", progress=False).run()
    assert not (tmp_path / "one" / "metrics.csv").exists()


def test_an_ego_arm_the_network_lacks_falls_back_to_its_minor_arm(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The scenario's ego_arm ("N") on a T junction of arms E, W (major) and S (minor): the EV
    starts on S, said in one line; an --ego-arm the network lacks is a one-line error."""
    import gymnasium as gym

    from sumo_acl.cli import main
    from sumo_acl.envs.intersection import resolve_ego_arm
    from sumo_acl.typedconfig import dumps

    tee = Path(__file__).resolve().parents[1] / "networks" / "families" / "heldout" / "heldout-000"
    base = load_scenario()
    scenario = dataclasses.replace(
        base, network=dataclasses.replace(base.network, dir=str(tee), ego_arm="N")
    )
    resolved, notice = resolve_ego_arm(scenario)
    assert resolved.network.ego_arm == "S" and notice is not None and "\n" not in notice
    assert "has no such arm (its arms: E, W, S); the EV starts on its minor arm 'S'" in notice
    assert resolve_ego_arm(resolved) == (resolved, None)
    with pytest.warns(UserWarning, match="the EV starts on its minor arm 'S'"):
        env = gym.make("sumo_acl/HighwayIntersection-v0", scenario=scenario)
    assert env.unwrapped.scenario.network.ego_arm == "S"
    assert env.unwrapped.tasks == ("left", "right")
    env.close()
    path = tmp_path / "north.toml"
    path.write_text(dumps(scenario))
    common = ["--scenario", str(path), "--no-progress"]
    train = ["train", "--episodes", "2", "--eval-episodes", "0", "--out", str(tmp_path / "run")]
    assert main([*train, *common]) == 0
    out = capsys.readouterr().out
    assert "note: network.ego_arm = 'N': the network" in out
    assert 'ego_arm = "S"' in (tmp_path / "run" / "run.toml").read_text()
    evaluate = ["evaluate", "--driver", "keep", "--episodes", "2", "--n-sv", "0"]
    for arm, code in (("N", 2), ("E", 0)):
        out_dir = tmp_path / f"e{arm}"
        argv = [*evaluate, "--out", str(out_dir), "--ego-arm", arm, *common]
        assert main(argv) == code
        captured = capsys.readouterr()
        if code == 2:
            err = captured.err.strip()
            assert err == (
                f"sumo-acl: error: --ego-arm 'N': the network {tee} has no such arm; its arms: "
                "E, W, S"
            )
            assert not out_dir.exists()
        else:
            assert "note:" not in captured.out  # asked for: no fallback to note
            with open(out_dir / "episodes.csv") as f:
                tasks = {row["task"] for row in csv.DictReader(f)}
            assert tasks == set(arm_tasks(load_spec(tee / "spec.toml"), "E")) != {"left", "right"}


def test_train_takes_a_network_folder_and_a_traffic_mode(tmp_path: Path) -> None:
    """``train --network DIR --traffic fixed``: the run trains on that junction, in that
    traffic, and its run.toml says so; episodes only get the T's tasks (no straight on)."""
    import tomllib
    from small import small_ppo

    from sumo_acl.cli import main
    from sumo_acl.train.records import read_metrics
    from sumo_acl.typedconfig import dumps

    tee = Path(__file__).resolve().parents[1] / "networks" / "families" / "heldout" / "heldout-000"
    small = tmp_path / "small.toml"
    small.write_text(dumps(small_ppo(load_scenario())))
    run = tmp_path / "run"
    argv = ["train", "--scenario", str(small), "--network", str(tee), "--traffic", "fixed",
            "--episodes", "6", "--eval-episodes", "0", "--no-progress",
            "--out", str(run)]  # fmt: skip
    assert main(argv) == 0
    recorded = tomllib.loads((run / "run.toml").read_text())
    assert (run / recorded["network"]["dir"]).resolve() == tee.resolve()  # relative to the run
    assert recorded["traffic"]["mode"] == "fixed"
    tasks = {row["task"] for row in read_metrics(run / "metrics.csv")}
    assert tasks and tasks <= {"left", "right"}


def test_a_family_regenerated_into_its_folder_replaces_it_whole(tmp_path: Path) -> None:
    """``--count 1 --seed 7`` over a folder made with ``--count 3 --seed 5``: one member, the
    new one, and nothing else left beside it; a folder that is no family is refused."""
    from sumo_acl.netgen import load_spec
    from sumo_acl.netgen.family import (
        FAMILY_FILE,
        FamilySpec,
        draw_specs,
        generate_family,
        members,
    )

    out = tmp_path / "fam"
    assert len(generate_family(FamilySpec(), 3, 5, out)) == 3
    assert len(members(out)) == 3
    one = generate_family(FamilySpec(), 1, 7, out)
    assert members(out) == [f.folder for f in one] and one[0].folder.parent == out
    assert "1 members drawn with seed 7" in (out / FAMILY_FILE).read_text()
    assert sorted(p.name for p in out.iterdir()) == sorted([FAMILY_FILE, one[0].folder.name])
    assert load_spec(one[0].spec) == draw_specs(FamilySpec(), 1, 7)[0]  # the new draw
    assert draw_specs(FamilySpec(), 3, 5)[0] != draw_specs(FamilySpec(), 1, 7)[0]  # not the old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fam"]  # no temporary left
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("keep me")
    with pytest.raises(ValueError, match="holds other files than a junction family"):
        generate_family(FamilySpec(), 1, 7, other)
    assert [p.name for p in other.iterdir()] == ["notes.txt"]
