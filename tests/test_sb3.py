"""stable-baselines3 with the curricula: the callback, the envs, runs, policy files, eval envs.

All on the real SUMO env (and SB3's real PPO); SubprocVecEnv where the issue asks for it.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import torch
from small import small_ppo
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv
from test_faults import FAULTY_ID
from torch import nn

from sumo_acl.cli import main
from sumo_acl.curriculum import BanditCurriculum, make_curriculum
from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.envs.observation import observation_shape
from sumo_acl.evaluation import evaluate
from sumo_acl.evaluation.output import run_info
from sumo_acl.evaluation.report import _name
from sumo_acl.integrations import SB3_MISSING, require_sb3
from sumo_acl.integrations.sb3 import (
    CurriculumCallback,
    CurriculumOptions,
    actor_from_sb3,
    load_sb3_policy,
    make_sb3_env,
    sb3_ppo_kwargs,
)
from sumo_acl.ppo import load_policy
from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.train import TrainConfig
from sumo_acl.train.records import COLUMNS, WALL_COLUMNS, read_metrics
from sumo_acl.train.sb3_run import SB3_MODEL_FILE, train_sb3
from sumo_acl.typedconfig import dumps

#: The bandit syncs this often here, so that short runs see several syncs.
N_MAB = 7


@pytest.fixture(scope="module")
def scenario() -> Scenario:
    return small_ppo(load_scenario())


def small_model(env: Any, seed: int = 0) -> PPO:
    kwargs = sb3_ppo_kwargs(small_ppo(load_scenario()).ppo, env.num_envs)
    return PPO("MlpPolicy", env, seed=seed, device="cpu", **kwargs)


def replay_draws(rows: list[dict[str, Any]], n_envs: int, seed: int) -> None:
    """Check that each episode ran on the N_sv the callback's one-ahead protocol drew for it."""
    curriculum = BanditCurriculum(seed, n_mab=N_MAB, alpha=0.05)
    current = [curriculum.sample() for _ in range(n_envs)]
    upcoming = [curriculum.sample() for _ in range(n_envs)]
    for row in rows:
        i = row["env"]
        assert row["n_sv"] == current[i], row
        curriculum.update(row["n_sv"], row["return"])
        current[i], upcoming[i] = upcoming[i], curriculum.sample()


def test_callback_with_subprocess_envs_sees_every_episode_once(tmp_path: Path) -> None:
    env = make_sb3_env("sumo", load_scenario(), n_envs=2, seed=5)
    rows: list[dict[str, Any]] = []
    try:
        curriculum = BanditCurriculum(11, n_mab=N_MAB, alpha=0.05)
        callback = CurriculumCallback(curriculum, tmp_path, on_episode=rows.append)
        small_model(env).learn(total_timesteps=1024, callback=callback)
        counters = env.get_attr("episodes_finished")
    finally:
        env.close()
    # Every episode the envs ended was seen once: as a metrics row (no faults here).
    assert callback.faults == 0
    assert callback.episodes == sum(counters) == len(rows) > 2 * N_MAB
    assert [sum(r["env"] == i for r in rows) for i in (0, 1)] == counters
    written = read_metrics(tmp_path / "metrics.csv")
    assert [int(r["episode"]) for r in written] == list(range(len(rows)))
    assert [(int(r["env"]), int(r["n_sv"])) for r in written] == [
        (r["env"], r["n_sv"]) for r in rows
    ]
    assert list(written[0]) == list(COLUMNS)
    replay_draws(rows, 2, 11)
    # The sampling probabilities change only at the bandit's syncs, and they do change there.
    probs = np.array([[r[f"prob_{k}"] for k in range(7)] for r in rows])
    changed = np.flatnonzero(np.any(probs[1:] != probs[:-1], axis=1)) + 1
    assert len(changed) > 0
    assert all((e + 1) % N_MAB == 0 for e in changed)


def test_sb3_run_is_reproducible_from_its_seed(scenario: Scenario, tmp_path: Path) -> None:
    def run(name: str) -> tuple[list[list[str]], dict[str, torch.Tensor]]:
        config = TrainConfig("rd-acppo-exp", episodes=60, seed=3, snapshot_every=20)
        summary = train_sb3(config, scenario, tmp_path / name, progress=False)
        assert summary.episodes == 60
        rows = read_metrics(tmp_path / name / "metrics.csv")
        assert len(rows) == 60
        columns = [c for c in COLUMNS if c not in WALL_COLUMNS]
        return [[r[c] for c in columns] for r in rows], load_policy(
            tmp_path / name / "policy.pt"
        ).state_dict()

    (rows_a, weights_a), (rows_b, weights_b) = run("a"), run("b")
    assert rows_a == rows_b
    assert weights_a.keys() == weights_b.keys()
    assert all(torch.equal(weights_a[k], weights_b[k]) for k in weights_a)
    # The policy learnt: the final weights are not the untrained ones.
    untrained = load_policy(tmp_path / "a" / "snapshots" / "policy_0000000.pt").state_dict()
    assert not all(torch.equal(weights_a[k], untrained[k]) for k in weights_a)
    info = run_info(tmp_path / "a")
    assert info.method == "rd-acppo-exp+sb3"
    assert _name(info.method) == "RD-ACPPO (Exp) with SB3 PPO"


@pytest.fixture(scope="module")
def sb3_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A run of ``sumo-acl train --learner sb3`` of a few thousand env steps."""
    folder = tmp_path_factory.mktemp("sb3")
    scenario_file = folder / "small.toml"
    scenario_file.write_text(dumps(small_ppo(load_scenario(), rollout_steps=512)))
    argv = [
        "train", "--learner", "sb3", "--scenario", str(scenario_file), "--episodes", "250",
        "--seed", "2", "--eval-episodes", "0", "--no-progress", "--out", str(folder / "run"),
    ]  # fmt: skip
    assert main(argv) == 0
    return folder / "run"


def test_sb3_zip_evaluates_as_its_policy_pt(sb3_run: Path, tmp_path: Path) -> None:
    model = PPO.load(sb3_run / SB3_MODEL_FILE, device="cpu")
    actor = load_policy(sb3_run / "policy.pt")
    shape = model.observation_space.shape
    obs = np.random.default_rng(0).normal(size=(512, *shape)).astype(np.float32)
    sb3_actions, _ = model.predict(obs, deterministic=True)
    assert np.array_equal(actor.greedy(obs), sb3_actions)
    assert len(set(sb3_actions.tolist())) > 1  # a policy that has learnt something to compare
    assert np.array_equal(actor_from_sb3(model.policy).greedy(obs), sb3_actions)
    outputs = {}
    for name in (SB3_MODEL_FILE, "policy.pt"):
        out = tmp_path / name
        argv = ["evaluate", "--policy", str(sb3_run / name), "--episodes", "4", "--n-sv",
                "0,3,6", "--no-ssm", "--no-progress", "--out", str(out)]  # fmt: skip
        assert main(argv) == 0
        outputs[name] = (out / "episodes.csv").read_text()
        assert 'method = "rd-acppo-exp+sb3"' in (out / "eval.toml").read_text()
    assert outputs[SB3_MODEL_FILE] == outputs["policy.pt"]
    # From Python: the model itself, and the .zip loaded as a callable, give the same records.
    scenario = load_scenario()
    by_model = evaluate(model, SUMO_ENV_ID, scenario, [3], 3, seed=1)
    by_file = evaluate(load_sb3_policy(sb3_run / SB3_MODEL_FILE), SUMO_ENV_ID, scenario, [3], 3, 1)
    by_actor = evaluate(actor, SUMO_ENV_ID, scenario, [3], 3, seed=1)
    assert by_model == by_file == by_actor


def test_bad_sb3_files_get_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "model.zip"
    bad.write_text("not a zip")
    argv = ["evaluate", "--policy", str(bad), "--out", str(tmp_path / "e"), "--no-progress"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "not a readable stable-baselines3 .zip" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "e").exists()
    with pytest.raises(FileNotFoundError, match="not found"):
        load_sb3_policy(tmp_path / "missing.zip")


class _Touch:
    """Unpickling this creates a file: the stand-in for code a hostile .zip would run."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[Any, tuple[str, str]]:
        return (open, (str(self.marker), "w"))


def test_a_zip_whose_pickle_runs_code_is_loaded_from_its_weights_alone(
    sb3_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import base64
    import json
    import pickle
    import zipfile

    marker = tmp_path / "code-ran"
    hostile = tmp_path / "hostile.zip"
    with zipfile.ZipFile(sb3_run / SB3_MODEL_FILE) as src, zipfile.ZipFile(hostile, "w") as dst:
        for item in src.infolist():
            payload = src.read(item)
            if item.filename == "data":
                data = json.loads(payload)
                evil = base64.b64encode(pickle.dumps(_Touch(marker))).decode()
                for key in ("policy_class", "observation_space", "action_space"):
                    data[key][":serialized:"] = evil
                payload = json.dumps(data).encode()
            dst.writestr(item, payload)
    shape = observation_shape(load_scenario().observation)
    obs = np.random.default_rng(1).normal(size=(256, *shape)).astype(np.float32)
    expected = load_policy(sb3_run / "policy.pt").greedy(obs)
    policy = load_sb3_policy(hostile)
    assert not marker.exists()
    assert np.array_equal(policy.predict(obs, deterministic=True)[0], expected)
    trusted = load_sb3_policy(sb3_run / SB3_MODEL_FILE, trust_pickle=True)  # the honest file
    assert np.array_equal(trusted.predict(obs, deterministic=True)[0], expected)
    out = tmp_path / "e"
    argv = ["evaluate", "--policy", str(hostile), "--episodes", "1", "--n-sv", "0", "--no-ssm",
            "--no-progress", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0 and not marker.exists()
    # Only when asked: SB3's own reading unpickles it, and the file's code runs.
    assert main([*argv[:-1], str(tmp_path / "t"), "--trust-pickle"]) == 2
    assert marker.exists()
    err = capsys.readouterr().err.strip()
    assert (
        err.startswith(f"sumo-acl: error: policy file {hostile}: not a readable")
        and "\n" not in err
    )


@pytest.mark.parametrize("algo", ["a2c", "dqn"])
def test_other_sb3_models_load_from_their_weights_as_sb3_loads_them(
    algo: str, tmp_path: Path
) -> None:
    from stable_baselines3 import A2C, DQN

    env = gym.make(SUMO_ENV_ID)
    if algo == "a2c":  # a policy unlike ours: two layers each, ReLU
        kwargs = {"net_arch": {"pi": [32, 16], "vf": [8]}, "activation_fn": nn.ReLU}
        model: Any = A2C("MlpPolicy", env, seed=3, device="cpu", policy_kwargs=kwargs)
    else:
        model = DQN("MlpPolicy", env, seed=3, device="cpu", policy_kwargs={"net_arch": [24, 12]})
    env.close()
    path = tmp_path / "model.zip"
    model.save(path)
    rows, cols = observation_shape(load_scenario().observation)
    obs = np.random.default_rng(2).normal(size=(256, rows, cols)).astype(np.float32)
    theirs = type(model).load(path, device="cpu").predict(obs, deterministic=True)[0]
    ours = load_sb3_policy(path).predict(obs, deterministic=True)[0]
    assert np.array_equal(ours, theirs) and len(set(theirs.tolist())) > 1
    expected = f"weights for {rows * cols} observation values and 5 actions; the env has "
    with pytest.raises(ValueError, match=expected):
        load_sb3_policy(path, obs_shape=(rows + 1, cols))


def test_sb3_run_folder_rules(
    sb3_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["train", "--learner", "sb3", "--episodes", "5", "--no-progress"]
    assert main([*argv, "--out", str(sb3_run)]) == 2
    assert "not empty; SB3 runs cannot be resumed" in capsys.readouterr().err
    assert main([*argv, "--resume", "--out", str(tmp_path / "r")]) == 2
    assert "--resume: SB3 runs take no checkpoints" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_without_sb3_one_line_says_how_to_install(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)  # import now fails
    with pytest.raises(RuntimeError, match=r"pip install 'sumo-acl\[sb3\]'"):
        require_sb3()
    argv = ["train", "--learner", "sb3", "--out", str(tmp_path / "run"), "--no-progress"]
    assert main(argv) == 2
    assert capsys.readouterr().err.strip() == f"sumo-acl: error: {SB3_MISSING}"
    assert not (tmp_path / "run").exists()


def test_ppo_settings_map_onto_sb3(scenario: Scenario) -> None:
    s = load_scenario().ppo
    kwargs = sb3_ppo_kwargs(s, n_envs=3)
    assert kwargs["n_steps"] == math.ceil(s.rollout_steps / 3)
    kwargs = sb3_ppo_kwargs(s, n_envs=1)
    assert (kwargs["batch_size"], kwargs["n_epochs"]) == (s.minibatch_size, s.epochs)
    assert (kwargs["gamma"], kwargs["gae_lambda"], kwargs["clip_range"]) == (
        s.gamma, s.gae_lambda, s.clip,
    )  # fmt: skip
    assert (kwargs["ent_coef"], kwargs["learning_rate"]) == (s.entropy_coef, s.actor_lr)
    assert kwargs["policy_kwargs"]["net_arch"] == {"pi": [s.actor_hidden], "vf": [s.critic_hidden]}
    env = make_sb3_env("sumo", load_scenario(), n_envs=1)
    try:
        model = PPO("MlpPolicy", env, device="cpu", seed=0, **kwargs)
        # The actor has our layout, so that its weights convert to a policy.pt.
        assert actor_from_sb3(model.policy).shape.hidden == s.actor_hidden
        assert model.policy.optimizer.defaults["eps"] == 1e-8
    finally:
        env.close()
    with pytest.raises(ValueError, match="libsumo runs one simulation per process"):
        make_sb3_env("sumo", n_envs=2, subprocess=False)


# SB3 warns that the training env (in this process) and the eval env (a subprocess) differ.
@pytest.mark.filterwarnings("ignore:Training and eval env are not of the same type")
def test_eval_callback_and_evaluate_policy_with_a_subprocess_eval_env(tmp_path: Path) -> None:
    train_env = make_sb3_env("sumo", load_scenario(), n_envs=1, seed=1)  # SUMO in this process
    try:
        # The way that fails: a second SUMO env in this process.
        with pytest.raises(RuntimeError, match="one simulation per process"):
            make_sb3_env("sumo", load_scenario(), n_envs=1, subprocess=False).reset()
        eval_env = make_sb3_env("sumo", load_scenario(), n_envs=1, seed=9, subprocess=True)
        try:
            model = small_model(train_env)
            evaluator = EvalCallback(
                eval_env, n_eval_episodes=3, eval_freq=256, log_path=str(tmp_path), verbose=0
            )
            curriculum = make_curriculum("rd-acppo-exp", load_scenario().curriculum, 0)
            model.learn(total_timesteps=600, callback=[CurriculumCallback(curriculum), evaluator])
            assert len(evaluator.evaluations_results) == 2  # at steps 256 and 512
            assert all(len(r) == 3 for r in evaluator.evaluations_results)
            assert math.isfinite(evaluator.last_mean_reward)
            assert (tmp_path / "evaluations.npz").is_file()
            mean, _ = evaluate_policy(model, eval_env, n_eval_episodes=2)
            assert math.isfinite(mean)
        finally:
            eval_env.close()
    finally:
        train_env.close()


def test_simulator_faults_end_the_episode_and_skip_the_curriculum(tmp_path: Path) -> None:
    def make() -> gym.Env[Any, Any]:
        return CurriculumOptions(Monitor(gym.make(FAULTY_ID, scenario=load_scenario()).unwrapped))

    env = DummyVecEnv([make])
    rows: list[dict[str, Any]] = []
    try:
        curriculum = BanditCurriculum(4, n_mab=N_MAB, alpha=0.05)
        callback = CurriculumCallback(curriculum, tmp_path, on_episode=rows.append)
        small_model(env).learn(total_timesteps=400, callback=callback)
        (finished,) = env.get_attr("episodes_finished")
    finally:
        env.close()
    assert callback.faults >= 3  # a fault every 97 steps
    assert callback.episodes + callback.faults == finished
    assert curriculum.episodes == callback.episodes == len(rows)
    assert all(r["outcome"] in ("success", "collision", "offroad", "timeout") for r in rows)


def test_callback_drives_the_highway_env_too(tmp_path: Path) -> None:
    env = make_sb3_env("highway", load_scenario(), n_envs=1, seed=2)
    rows: list[dict[str, Any]] = []
    try:
        curriculum = BanditCurriculum(6, n_mab=N_MAB, alpha=0.05)
        callback = CurriculumCallback(curriculum, on_episode=rows.append)
        small_model(env).learn(total_timesteps=128, callback=callback)
        (finished,) = env.get_attr("episodes_finished")
    finally:
        env.close()
    assert len(rows) == finished >= 5
    replay_draws(rows, 1, 6)


def test_a_second_learn_continues_the_metrics(tmp_path: Path) -> None:
    env = make_sb3_env("sumo", load_scenario(), n_envs=1, seed=3)
    try:
        callback = CurriculumCallback(BanditCurriculum(2, n_mab=N_MAB), tmp_path)
        model = small_model(env)
        model.learn(total_timesteps=128, callback=callback)
        first = callback.episodes
        model.learn(total_timesteps=128, callback=callback, reset_num_timesteps=False)
    finally:
        env.close()
    rows = read_metrics(tmp_path / "metrics.csv")
    assert callback.episodes > first > 0
    assert [int(r["episode"]) for r in rows] == list(range(callback.episodes))


@pytest.mark.parametrize("bootstrap", [True, False])
def test_a_terminal_time_out_is_not_bootstrapped_by_sb3(bootstrap: bool) -> None:
    """bootstrap_timeouts = false: the time-out reaches SB3 as terminated, so SB3's PPO (which
    bootstraps what its infos mark "TimeLimit.truncated") does not bootstrap it."""
    base = load_scenario()
    scenario = dataclasses.replace(
        base,
        episode=dataclasses.replace(base.episode, t_max=3.0),
        ppo=dataclasses.replace(base.ppo, bootstrap_timeouts=bootstrap),
    )
    env = make_sb3_env("highway", scenario, n_envs=1)
    try:
        env.reset()
        for _ in range(3):  # slower from the start: a time-out at 3 s
            _, _, dones, infos = env.step(np.array([3]))
        assert dones[0] and infos[0]["outcome"] == "timeout"
        assert infos[0]["TimeLimit.truncated"] is bootstrap
        assert "terminal_observation" in infos[0]
    finally:
        env.close()
