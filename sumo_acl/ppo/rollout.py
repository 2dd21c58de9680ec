"""The on-policy rollout of parallel envs that one PPO update learns from."""

from __future__ import annotations

import numpy as np


class Rollout:
    """Preallocated arrays of shape (steps, n_envs, ...), filled one env step at a time.

    ``next_obs`` keeps the observation each step led to, before any reset, so that the value
    of a time-out's final state can be bootstrapped. ``valid`` is 0 for a slot with no real
    transition (an env step lost to a simulator fault): the update skips it.
    """

    def __init__(self, steps: int, n_envs: int, obs_shape: tuple[int, ...]) -> None:
        self.capacity = steps
        self.n_envs = n_envs
        self.obs = np.zeros((steps, n_envs, *obs_shape), dtype=np.float32)
        self.next_obs = np.zeros_like(self.obs)
        self.actions = np.zeros((steps, n_envs), dtype=np.int64)
        self.log_probs = np.zeros((steps, n_envs), dtype=np.float32)
        # float64, numpy's default: rewards and the episode-end flags enter GAE as floats.
        self.rewards = np.zeros((steps, n_envs))
        self.terminated = np.zeros((steps, n_envs))
        self.truncated = np.zeros((steps, n_envs))
        self.valid = np.ones((steps, n_envs), dtype=bool)
        self.size = 0

    @property
    def full(self) -> bool:
        """Whether every step slot is filled."""
        return self.size == self.capacity

    def add(
        self,
        obs: np.ndarray,
        actions: np.ndarray,
        log_probs: np.ndarray,
        rewards: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        next_obs: np.ndarray,
        valid: np.ndarray | None = None,
    ) -> None:
        """Store one step of every env (``valid`` False where an env has no transition)."""
        if self.full:
            raise RuntimeError("rollout is full; update and clear it first")
        t = self.size
        self.obs[t] = obs
        self.actions[t] = actions
        self.log_probs[t] = log_probs
        self.rewards[t] = rewards
        self.terminated[t] = terminated
        self.truncated[t] = truncated
        self.next_obs[t] = next_obs
        self.valid[t] = True if valid is None else valid
        self.size += 1

    def put(
        self,
        env: int,
        obs: np.ndarray,
        actions: np.ndarray,
        log_probs: np.ndarray,
        rewards: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        next_obs: np.ndarray,
        valid: np.ndarray,
    ) -> None:
        """Store env ``env``'s steps of a whole rollout at once (a rollout worker's part).

        The rollout counts as full once every env's column is put; :meth:`keep` shortens it.
        """
        if len(actions) != self.capacity:
            raise ValueError(f"{len(actions)} steps for a rollout of {self.capacity}")
        self.obs[:, env] = obs
        self.actions[:, env] = actions
        self.log_probs[:, env] = log_probs
        self.rewards[:, env] = rewards
        self.terminated[:, env] = terminated
        self.truncated[:, env] = truncated
        self.next_obs[:, env] = next_obs
        self.valid[:, env] = valid
        self.size = self.capacity

    def keep(self, steps: int) -> None:
        """Keep only the first ``steps`` steps of every env (the run ended inside the rollout)."""
        if not 0 <= steps <= self.size:
            raise ValueError(f"keep {steps} steps: the rollout holds {self.size}")
        self.size = steps

    def clear(self) -> None:
        """Forget the stored steps (the arrays are reused)."""
        self.size = 0
