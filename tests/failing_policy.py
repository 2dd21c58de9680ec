"""Test helper: a policy that raises, picklable by a worker process without loading torch."""

from __future__ import annotations

import numpy as np


class Raises:
    """A policy that raises ``error`` on its first observation."""

    def __init__(self, error: Exception) -> None:
        self.error = error

    def __call__(self, obs: np.ndarray) -> int:
        """Raise the error."""
        raise self.error
