"""Blind reference drivers: one action on every step, whatever the observation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ConstantDriver:
    """Presses ``action`` on every step (``keep`` = 1, ``faster`` = 4)."""

    action: int

    def __call__(self, obs: np.ndarray) -> int:
        """The same action for any observation."""
        return self.action
