"""Our PPO against stable-baselines3's PPO, both driven by the same curriculum, on the SUMO env.

Both learners get the scenario's PPO settings (SB3's through ``sb3_ppo_kwargs``, see
docs/own-learner.md for the three it cannot express), one env, one torch thread, and the method's
curriculum (by default RD-ACPPO (Exp)'s bandit; ``CurriculumCallback`` for SB3). Ours trains
``--episodes`` episodes; SB3 then trains for the same number of env steps (rounded up to whole
rollouts, as SB3 learns). Figures: env steps/s including updates, the median seconds of a PPO
update, and each greedy policy's success on the test scenes (``--test-episodes`` per N_sv = 0..6,
Wilson 95%): one seed each, so the success figures are a sanity check, not a comparison of methods.

    .venv/bin/python scripts/bench_train.py [--episodes 8000] [--method rd-acppo-exp] [--seed 0]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sumo_acl.curriculum import make_curriculum
from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.evaluation import evaluate
from sumo_acl.evaluation.episodes import Policy, summarize
from sumo_acl.ppo import PPO, Rollout, load_policy
from sumo_acl.scenario import load_scenario
from sumo_acl.train import TrainConfig, Trainer


def ours(episodes: int, method: str, seed: int) -> tuple[float, int, Policy]:
    """Our trainer: env steps/s, steps run, the trained actor."""
    with tempfile.TemporaryDirectory() as tmp:
        config = TrainConfig(method, episodes=episodes, seed=seed, checkpoint_every=10**9)
        trainer = Trainer(config, load_scenario(), Path(tmp) / "run", progress=False)
        start = time.perf_counter()
        summary = trainer.run()
        wall = time.perf_counter() - start
        actor = load_policy(Path(tmp) / "run" / "policy.pt")
    return summary.steps / wall, summary.steps, actor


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


def sb3(steps: int, method: str, seed: int) -> tuple[float, float, int, Any]:
    """SB3 PPO with the curriculum: env steps/s, median update s, steps run, the model."""
    from stable_baselines3 import PPO as SB3PPO
    from stable_baselines3.common.callbacks import BaseCallback

    from sumo_acl.integrations.sb3 import CurriculumCallback, make_sb3_env, sb3_ppo_kwargs

    scenario = load_scenario()
    env = make_sb3_env("sumo", scenario, n_envs=1, seed=seed)
    model = SB3PPO(
        "MlpPolicy", env, seed=seed, device="cpu", verbose=0, **sb3_ppo_kwargs(scenario.ppo, 1)
    )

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
    curriculum = CurriculumCallback(make_curriculum(method, scenario.curriculum, seed))
    start = time.perf_counter()
    model.learn(total_timesteps=steps, callback=[curriculum, timer])
    wall = time.perf_counter() - start
    env.close()
    return model.num_timesteps / wall, float(np.median(timer.updates or [np.nan])), steps, model


def success(policy: Policy, episodes: int, seed: int) -> tuple[str, str]:
    """Mean success % over N_sv 0..6 and success % [Wilson 95%] at N_sv = 6, test scenes."""
    summaries = summarize(evaluate(policy, SUMO_ENV_ID, load_scenario(), range(7), episodes, seed))
    mean = 100 * np.mean([s.rates["success"].value for s in summaries])
    six = summaries[-1].rates["success"]
    return f"{mean:.1f}", f"{100 * six.value:.1f} [{100 * six.low:.1f}, {100 * six.high:.1f}]"


def main() -> None:
    """Run both and print the figures side by side."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=8000, help="our trainer's episodes")
    parser.add_argument("--method", default="rd-acppo-exp", help="the curriculum of both")
    parser.add_argument("--test-episodes", type=int, default=100, help="test episodes per N_sv")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    torch.set_num_threads(1)
    sps_ours, n_ours, actor = ours(args.episodes, args.method, args.seed)
    upd_ours = ours_update_seconds(args.seed)
    sps_sb3, upd_sb3, _, model = sb3(n_ours, args.method, args.seed)
    n_sb3 = model.num_timesteps
    rows = [
        ("sumo-acl PPO", n_ours, sps_ours, upd_ours, *success(actor, args.test_episodes, 0)),
        ("stable-baselines3 PPO", n_sb3, sps_sb3, upd_sb3, *success(model, args.test_episodes, 0)),
    ]
    print(f"method {args.method}, seed {args.seed}; test: {args.test_episodes} episodes per N_sv")
    print(f"{'learner':<24} {'env steps':>9} {'steps/s':>8} {'update s':>9} "
          f"{'success % 0..6':>14} {'success % at N_sv=6':>22}")  # fmt: skip
    for name, n, sps, upd, mean, six in rows:
        print(f"{name:<24} {n:>9} {sps:>8.0f} {upd:>9.3f} {mean:>14} {six:>22}")
    print(f"throughput ours / SB3: {sps_ours / sps_sb3:.2f}x; update time SB3 / ours: "
          f"{upd_sb3 / upd_ours:.2f}x")  # fmt: skip


if __name__ == "__main__":
    main()
