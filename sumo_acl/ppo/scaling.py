"""Rewards scaled by a running spread of the discounted return, as SB3's ``VecNormalize``.

Episode returns here span about -1166 to +25: a few collision steps set each minibatch's
advantage scale, and ordinary decisions get advantages near 0. Dividing every reward by the
running standard deviation of each env's discounted return (not centred: the sign of a reward
stays) keeps the critic's targets near unit scale while the reward's ranking is unchanged.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: Added to the variance before its square root (a constant return divides by about 1e-4).
EPSILON = 1e-8
#: The prior's weight, with mean 0 and variance 1, as SB3's and Gymnasium's running statistics:
#: the first steps are not divided by a variance of one sample.
PRIOR_COUNT = 1e-4
#: Scaled rewards are clipped to +-this, as SB3's ``VecNormalize`` and Gymnasium's
#: ``NormalizeReward`` recipes do, so that the early, still small spread blows no reward up.
CLIP = 10.0


class ReturnScaler:
    """A running estimate of Var[discounted return] over every env step seen, in step order.

    Each env carries its discounted return ret = gamma * ret + r, reset to 0 when an episode
    ends (or a step is lost); every step's ret updates the running mean and variance (Chan's
    update, from a prior of weight PRIOR_COUNT), and the step's reward is divided by
    sqrt(variance + EPSILON) as it stands after the update, then clipped to +-CLIP.
    """

    def __init__(self, gamma: float, n_envs: int) -> None:
        self.gamma = gamma
        self.returns = [0.0] * n_envs
        self.count = PRIOR_COUNT
        self.mean = 0.0
        self.var = 1.0

    def scale(
        self,
        rewards: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        valid: np.ndarray,
    ) -> np.ndarray:
        """The rewards of a rollout (T, n_envs), scaled; the statistics move on with them."""
        steps, n_envs = rewards.shape
        if n_envs != len(self.returns):
            raise ValueError(f"a rollout of {n_envs} envs for a scaler of {len(self.returns)}")
        r, ends, ok = rewards.tolist(), (terminated + truncated > 0).tolist(), valid.tolist()
        out = np.zeros((steps, n_envs))
        # Python floats, step by step and env by env: the order is the data's, as collected.
        for t in range(steps):
            for e in range(n_envs):
                if not ok[t][e]:
                    self.returns[e] = 0.0
                    continue
                ret = self.gamma * self.returns[e] + r[t][e]
                total = self.count + 1.0
                delta = ret - self.mean
                self.mean += delta / total
                self.var = (self.var * self.count + delta * delta * self.count / total) / total
                self.count = total
                scaled = r[t][e] / math.sqrt(self.var + EPSILON)
                out[t, e] = min(max(scaled, -CLIP), CLIP)
                self.returns[e] = 0.0 if ends[t][e] else ret
        return out

    def state_dict(self) -> dict[str, Any]:
        """The running returns and statistics (plain floats: a weights-only load takes them)."""
        return {"returns": list(self.returns), "count": self.count, "mean": self.mean,
                "var": self.var}  # fmt: skip

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`."""
        self.returns = [float(x) for x in state["returns"]]
        self.count, self.mean, self.var = state["count"], state["mean"], state["var"]
