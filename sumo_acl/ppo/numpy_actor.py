"""The actor's forward pass and action draw in numpy, for the processes that collect rollouts.

A rollout worker steps one env and picks one action at a time; torch's per-call overhead is
about 20x the cost of these tiny networks at batch size 1, and the worker need not load torch
at all. The weights are a float64 copy of the torch actor's, taken after each update.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sumo_acl.ppo.masking import lane_mask

#: The hidden activations a policy may use (the names of :mod:`sumo_acl.ppo.policy`).
ACTIVATIONS = ("tanh", "relu")


@dataclass(frozen=True)
class NumpyActor:
    """One hidden layer: logits = w2 · act(w1 · obs + b1) + b2, in float64."""

    w1: np.ndarray
    b1: np.ndarray
    w2: np.ndarray
    b2: np.ndarray
    activation: str
    lanes_at: int | None = None
    """Flat index of the observation's lanes row with ``mask_actions``: no-op lane changes
    masked (:mod:`sumo_acl.ppo.masking`); None: no mask."""

    def __post_init__(self) -> None:
        if self.activation not in ACTIVATIONS:
            raise ValueError(f"activation {self.activation!r}: allowed: {', '.join(ACTIVATIONS)}")

    def log_probs(self, obs: np.ndarray) -> np.ndarray:
        """Log-probabilities of the actions, (batch, n_actions), for a batch of observations."""
        flat = obs.reshape(len(obs), self.w1.shape[1])
        hidden = flat @ self.w1.T + self.b1
        hidden = np.tanh(hidden) if self.activation == "tanh" else np.maximum(hidden, 0)
        logits = hidden @ self.w2.T + self.b2
        if self.lanes_at is not None:
            logits = logits + lane_mask(flat, self.lanes_at, logits.shape[1])
        shifted = logits - logits.max(axis=1, keepdims=True)
        return shifted - np.log(np.exp(shifted).sum(axis=1, keepdims=True))

    def sample(self, obs: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Actions drawn by the uniforms ``u`` (one per observation) and their log-probs.

        Inverse-CDF sampling: the action is the number of cumulative probabilities below u.
        The last one is left out: it is 1 up to rounding, and u < 1 always picks some action.
        """
        log_p = self.log_probs(obs)
        cdf = np.exp(log_p[:, :-1]).cumsum(axis=1)
        actions = (cdf < u[:, None]).sum(axis=1)
        return actions.astype(np.int64), log_p[np.arange(len(obs)), actions].astype(np.float32)
