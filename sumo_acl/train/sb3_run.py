"""``sumo-acl train --learner sb3``: stable-baselines3's PPO with a sumo-acl curriculum.

The run folder holds what ``evaluate`` and ``compare`` read from our runs: ``run.toml`` (its
``[train]`` section says ``learner = "sb3"``), ``metrics.csv``, ``policy.pt`` (SB3's actor in
our format: the same greedy actions) and ``snapshots/``; besides them SB3's own ``model.zip``
and its TensorBoard logs in ``tb/``. SB3 runs take no checkpoints, so they cannot be resumed.
SB3 stops mid-rollout at the last episode and drops that partial rollout: the final policy is
the one of the last full rollout's update.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sumo_acl.atomic import atomic_write, atomic_write_text
from sumo_acl.curriculum import make_curriculum
from sumo_acl.integrations import require_sb3
from sumo_acl.ppo import save_policy
from sumo_acl.scenario import Scenario
from sumo_acl.seeds import TRAIN_SEED_LIMIT
from sumo_acl.train.lock import RunLock, holds_run_files
from sumo_acl.train.records import TENSORBOARD_DIR, Progress
from sumo_acl.train.trainer import (
    CONFIG_FILE,
    POLICY_FILE,
    TrainConfig,
    TrainSummary,
    run_config_text,
)

#: The learners ``sumo-acl train`` runs: ours, or stable-baselines3's PPO.
LEARNERS = ("ours", "sb3")
#: SB3's saved model in an SB3 run folder.
SB3_MODEL_FILE = "model.zip"


def sb3_run_config_text(config: TrainConfig, scenario: Scenario, folder: Path) -> str:
    """``run.toml`` of an SB3 run: ours, with ``learner = "sb3"`` first in ``[train]``."""
    text = run_config_text(config, scenario, folder)
    return text.replace("[train]\n", '[train]\nlearner = "sb3"\n', 1)


def train_sb3(
    config: TrainConfig, scenario: Scenario, folder: str | Path, progress: bool = True
) -> TrainSummary:
    """Train SB3's PPO with ``config.method``'s curriculum into ``folder`` (new or empty)."""
    sb3 = require_sb3()
    from stable_baselines3 import PPO as Sb3PPO

    folder = Path(folder)
    kwargs = sb3.sb3_ppo_kwargs(scenario.ppo, config.envs)  # bad settings before any env
    lock = RunLock(folder)
    if folder.is_dir():
        lock.acquire()
        if holds_run_files(folder):
            lock.release()
            raise ValueError(
                f"run folder {folder}: not empty; SB3 runs cannot be resumed, pass another --out"
            )
    curriculum = make_curriculum(config.method, scenario.curriculum, config.seed)
    model_seed, env_seed = (int(x) for x in np.random.SeedSequence(config.seed).generate_state(2))
    torch.set_num_threads(scenario.ppo.torch_threads)
    try:
        env = sb3.make_sb3_env(
            config.backend, scenario, config.envs, seed=env_seed % (TRAIN_SEED_LIMIT - config.envs)
        )
    except BaseException:
        lock.release()
        raise
    bar = None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        lock.acquire()
        atomic_write_text(folder / CONFIG_FILE, sb3_run_config_text(config, scenario, folder))
        model = Sb3PPO(
            "MlpPolicy", env, seed=model_seed, device="cpu", verbose=0,
            tensorboard_log=str(folder / TENSORBOARD_DIR), **kwargs,
        )  # fmt: skip
        bar = Progress(config.episodes, 0, progress)
        start = time.perf_counter()

        def on_episode(row: dict[str, Any]) -> None:
            assert bar is not None
            speed = row["step"] / max(row["wall_s"], 1e-9)
            bar.episode(row["outcome"] == "success", curriculum.probabilities(), speed)

        counter = sb3.CurriculumCallback(
            curriculum, folder, max_episodes=config.episodes, on_episode=on_episode
        )
        callbacks = [counter]
        if config.snapshot_every:
            callbacks.append(sb3.PolicySnapshots(folder, config.snapshot_every, counter))
        model.learn(total_timesteps=2**62, callback=callbacks, tb_log_name="sb3")
        atomic_write(folder / SB3_MODEL_FILE, lambda tmp: model.save(tmp))
        save_policy(sb3.actor_from_sb3(model.policy), folder / POLICY_FILE)
        wall = time.perf_counter() - start
        return TrainSummary(
            counter.episodes, model.num_timesteps, wall, counter.success_rate, counter.faults,
            folder,
        )  # fmt: skip
    finally:
        env.close()
        if bar is not None:
            bar.close()
        lock.release()
