"""Generalised advantage estimation over a rollout of parallel envs."""

from __future__ import annotations

import numpy as np


def gae(
    rewards: np.ndarray,
    values: np.ndarray,
    next_values: np.ndarray,
    terminated: np.ndarray,
    truncated: np.ndarray,
    gamma: float,
    lam: float,
    bootstrap_timeouts: bool = True,
    valid: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Advantages and value targets, arrays of shape (T, n_envs).

    ``values[t]`` is V(s_t); ``next_values[t]`` is V(s_{t+1}) of the state the step led to
    (for a finished episode: its final observation, before the auto-reset). A terminated step
    has no future. A truncated step (time-out) keeps V(s_{t+1}) in its TD error when
    ``bootstrap_timeouts`` (the episode was cut, not ended), and is treated as terminal
    otherwise; either way the advantage does not run on into the next episode. A slot whose
    ``valid`` is False holds no transition (a step lost to a simulator fault): its advantage
    is 0 and nothing flows through it, so the steps before it keep only their own TD errors.
    """
    steps = rewards.shape[0]
    advantages = np.zeros_like(rewards, dtype=np.float64)
    last = np.zeros(rewards.shape[1])
    for t in reversed(range(steps)):
        alive = 1.0 - terminated[t]
        if not bootstrap_timeouts:
            alive = alive * (1.0 - truncated[t])
        delta = rewards[t] + gamma * next_values[t] * alive - values[t]
        episode_goes_on = (1.0 - terminated[t]) * (1.0 - truncated[t])
        last = delta + gamma * lam * episode_goes_on * last
        if valid is not None:
            last = np.where(valid[t], last, 0.0)
        advantages[t] = last
    return advantages, advantages + values
