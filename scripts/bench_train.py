"""Training throughput of our PPO against stable-baselines3's PPO on the same SUMO env.

Both learners use the paper's hyperparameters (rollout 2048 steps, minibatch 256, 20 epochs,
gamma 0.9, GAE 0.95, clip 0.2, entropy 0.01, actor 128 / critic 64 tanh, one env, one torch
thread) and train for the same number of env steps; N_sv is drawn uniformly per episode
(our ``random-cppo``; the env's own uniform draw for SB3). Figures: env steps/s including
updates, and seconds per PPO update. SB3 has one optimiser for both networks, so it runs at
the actor's learning rate; that does not change its speed.

    .venv/bin/python scripts/bench_train.py [--steps 8192] [--seed 0]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.ppo import PPO, Rollout
from sumo_acl.scenario import load_scenario
from sumo_acl.train import TrainConfig, Trainer
from sumo_acl.train.envpool import make_env


def ours(steps: int, seed: int) -> tuple[float, float, int]:
    """Our trainer: env steps/s, mean update seconds, steps run."""
    scenario = load_scenario()
    # Episodes are about 13 steps; ask for enough and read the steps actually run.
    episodes = max(1, steps // 13)
    with tempfile.TemporaryDirectory() as tmp:
        trainer = Trainer(
            TrainConfig("random-cppo", episodes=episodes, seed=seed, checkpoint_every=10**9),
            scenario,
            Path(tmp) / "run",
            progress=False,
        )
        start = time.perf_counter()
        summary = trainer.run()
        wall = time.perf_counter() - start
    return summary.steps / wall, ours_update_seconds(seed), summary.steps


def ours_update_seconds(seed: int) -> float:
    """Median of three PPO updates on a full rollout (its cost does not depend on the data)."""
    s = load_scenario().ppo
    ppo = PPO(s, (7, 6), 5, seed)
    rng = np.random.default_rng(seed)
    rollout = Rollout(s.rollout_steps, 1, (7, 6))
    for _ in range(s.rollout_steps):
        obs = rng.normal(size=(1, 7, 6)).astype(np.float32)
        a, logp = ppo.act(obs)
        rollout.add(obs, a, logp, rng.normal(size=1), [float(rng.random() < 0.07)], [0.0], obs)
    times = []
    for _ in range(3):
        start = time.perf_counter()
        ppo.update(rollout)
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def sb3(steps: int, seed: int) -> tuple[float, float, int]:
    """stable-baselines3 PPO: env steps/s, mean update seconds, steps run."""
    from stable_baselines3 import PPO as SB3PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv

    p = load_scenario().ppo
    env = DummyVecEnv([lambda: make_env(SUMO_ENV_ID, load_scenario())])
    model = SB3PPO(
        "MlpPolicy", env, n_steps=p.rollout_steps, batch_size=p.minibatch_size,
        n_epochs=p.epochs, gamma=p.gamma, gae_lambda=p.gae_lambda, clip_range=p.clip,
        ent_coef=p.entropy_coef, max_grad_norm=p.max_grad_norm, learning_rate=p.actor_lr,
        policy_kwargs={"net_arch": {"pi": [p.actor_hidden], "vf": [p.critic_hidden]},
                       "activation_fn": torch.nn.Tanh},
        seed=seed, device="cpu", verbose=0,
    )  # fmt: skip

    class UpdateTimer(BaseCallback):
        """Times the gap between the end of a rollout and the start of the next: the update."""

        def __init__(self) -> None:
            super().__init__()
            self.ended = 0.0
            self.updates: list[float] = []

        def _on_rollout_end(self) -> None:
            self.ended = time.perf_counter()

        def _on_rollout_start(self) -> None:
            if self.ended:
                self.updates.append(time.perf_counter() - self.ended)

        def _on_step(self) -> bool:
            return True

    timer = UpdateTimer()
    start = time.perf_counter()
    model.learn(total_timesteps=steps, callback=timer)
    wall = time.perf_counter() - start
    env.close()
    return model.num_timesteps / wall, float(np.median(timer.updates or [np.nan])), steps


def main() -> None:
    """Run both and print the figures side by side."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=8192, help="env steps per learner")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    torch.set_num_threads(1)
    sps_ours, upd_ours, n_ours = ours(args.steps, args.seed)
    sps_sb3, upd_sb3, n_sb3 = sb3(args.steps, args.seed)
    print(f"{'learner':<28} {'env steps':>9} {'steps/s':>8} {'update s':>9}")
    print(f"{'sumo-acl PPO':<28} {n_ours:>9} {sps_ours:>8.0f} {upd_ours:>9.3f}")
    print(f"{'stable-baselines3 PPO':<28} {n_sb3:>9} {sps_sb3:>8.0f} {upd_sb3:>9.3f}")
    print(f"throughput ours / SB3: {sps_ours / sps_sb3:.2f}x; update time SB3 / ours: "
          f"{upd_sb3 / upd_ours:.2f}x")  # fmt: skip


if __name__ == "__main__":
    main()
