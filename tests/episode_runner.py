"""Test helper: run one episode of an env with a policy, every step kept."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np


def run_episode(env: gym.Env, policy: Callable[[np.ndarray], int], **reset: Any) -> list[tuple]:
    """Reset with ``reset`` and step until the episode ends; (obs, reward, term, trunc, info)s."""
    obs, _ = env.reset(**reset)
    steps = []
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        steps.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            return steps
