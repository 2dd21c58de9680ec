"""Adam on one flat parameter buffer, as ``torch.optim.Adam`` with its defaults, and clipping."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import torch


def clip_grad_norm(grad: np.ndarray, max_norm: float) -> float:
    """Scale ``grad`` in place to a 2-norm of at most ``max_norm``; returns the norm before.

    As ``torch.nn.utils.clip_grad_norm_``: the factor is max_norm / (norm + 1e-6), capped at 1.
    """
    norm = math.sqrt(float(np.dot(grad, grad)))
    grad *= min(max_norm / (norm + 1e-6), 1.0)
    return norm


class Adam:
    """Adam (Kingma and Ba 2015) with torch's defaults: betas (0.9, 0.999), eps 1e-8."""

    beta1 = 0.9
    beta2 = 0.999
    eps = 1e-8

    def __init__(self, params: np.ndarray, lr: float) -> None:
        self.params = params
        self.lr = lr
        self.exp_avg = np.zeros_like(params)
        self.exp_avg_sq = np.zeros_like(params)
        self.steps = 0

    def step(self, grad: np.ndarray) -> None:
        """One update of :attr:`params` in place, from ``grad``."""
        self.steps += 1
        self.exp_avg *= self.beta1
        self.exp_avg += (1 - self.beta1) * grad
        self.exp_avg_sq *= self.beta2
        self.exp_avg_sq += (1 - self.beta2) * grad * grad
        step_size = self.lr / (1 - self.beta1**self.steps)
        # Python floats for the scalars: they keep the float32 arrays float32 (NEP 50).
        denom = np.sqrt(self.exp_avg_sq) / math.sqrt(1 - self.beta2**self.steps) + self.eps
        self.params -= step_size * (self.exp_avg / denom)

    def state_dict(self) -> dict[str, Any]:
        """Moments and step count, as tensors (a weights-only checkpoint load takes no numpy)."""
        return {
            "lr": self.lr,
            "steps": self.steps,
            "exp_avg": torch.from_numpy(self.exp_avg.copy()),
            "exp_avg_sq": torch.from_numpy(self.exp_avg_sq.copy()),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`."""
        self.lr = float(state["lr"])
        self.steps = int(state["steps"])
        self.exp_avg[...] = state["exp_avg"].numpy()
        self.exp_avg_sq[...] = state["exp_avg_sq"].numpy()
