"""What SUMO's SSM device costs the SUMO env, and a check that it changes nothing.

The same episodes (N_sv = 6, a seeded random policy) run with and without ``ssm=True``,
alternately ``--rounds`` times each; prints env steps per CPU second of this process (libsumo
runs in it; CPU time, unlike wall time, does not count other jobs on a shared machine) and
whether the observations were identical.

    .venv/bin/python scripts/bench_ssm.py            # --episodes 150 --rounds 2
"""

from __future__ import annotations

import argparse
import math
import time

import gymnasium as gym
import numpy as np

import sumo_acl


def run(ssm: bool, episodes: int) -> tuple[float, np.ndarray, float]:
    env = gym.make(sumo_acl.SUMO_ENV_ID, ssm=ssm, disable_env_checker=True).unwrapped
    rng = np.random.default_rng(1)
    observations, steps, measured = [], 0, 0
    start = time.process_time()
    for episode in range(episodes):
        env.reset(seed=episode, options={"n_sv": 6})
        while True:
            obs, _, terminated, truncated, info = env.step(int(rng.integers(5)))
            observations.append(obs)
            steps += 1
            if terminated or truncated:
                break
        if ssm and math.isfinite(info["ssm"].min_ttc):
            measured += 1
    wall = time.process_time() - start
    env.close()
    return steps / wall, np.stack(observations), measured / episodes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=150)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    speeds: dict[bool, list[float]] = {False: [], True: []}
    reference = None
    same = True
    share = 0.0
    for _ in range(args.rounds):
        for ssm in (False, True):
            speed, obs, measured = run(ssm, args.episodes)
            speeds[ssm].append(speed)
            share = measured if ssm else share
            if reference is None:
                reference = obs
            same = same and np.array_equal(reference, obs)
    for ssm in (False, True):
        runs = ", ".join(f"{s:.0f}" for s in speeds[ssm])
        print(f"{'with SSM' if ssm else 'without SSM':>12}: {runs} env steps per CPU s")
    ratio = np.mean(speeds[False]) / np.mean(speeds[True])
    print(f"SSM slows the env by {ratio:.2f}x; episodes with a TTC measured: {share:.0%}; "
          f"observations identical with and without: {same}")  # fmt: skip


if __name__ == "__main__":
    main()
