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
    steps, n_envs = rewards.shape
    alive = 1.0 - terminated
    if not bootstrap_timeouts:
        alive = alive * (1.0 - truncated)
    delta = rewards + gamma * next_values * alive - values
    carry = gamma * lam * ((1.0 - terminated) * (1.0 - truncated))
    advantages = np.zeros((steps, n_envs))
    # The recursion itself on Python floats: a numpy call per step costs more than the step.
    for env in range(n_envs):
        d, c = delta[:, env].tolist(), carry[:, env].tolist()
        v = [True] * steps if valid is None else valid[:, env].tolist()
        column = []
        last = 0.0
        for t in range(steps - 1, -1, -1):
            last = d[t] + c[t] * last if v[t] else 0.0
            column.append(last)
        advantages[:, env] = column[::-1]
    return advantages, advantages + values
