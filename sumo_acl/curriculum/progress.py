"""RD-ACPPO (LP) [ours]: the paper's bandit fed each arm's learning progress, not its return.

Under a reward that prices collisions high, the learner's return falls with N_sv while it
still collides on dense arms, so the paper's return-driven bandit (:mod:`.bandit`) moves to
the easy arms and stays there (the report's Fig. 3, and `scripts/studies/arm_shares.py`).
Teacher-student curricula (Matiisen et al., 2017) instead sample where the return *changes*.
This method keeps every piece of the paper's bandit (Eq. 2 mixing, Eq. 4 rescaling, Eq. 5
importance-weighted growth, Eq. 6 target copies) and changes only the signal: after an
episode on arm i, the signal is arm i's learning progress

    LP_i = | mean(last W returns on arm i) - mean(the W returns on arm i before those) |,

and no signal at all (no weight change, no entry in Eq. 4's range) until the arm has 2W
returns, so an arm is not pushed down for being rarely sampled. An arm the learner has
mastered (constant returns) has LP near 0 and loses weight; an arm where returns still move,
up or down, gains it. With W returns per window, noise alone spreads the difference of the
two means by sigma_i sqrt(2 / W) (sigma_i: the spread of the arm's returns; |LP| averages 0.8
of that), so arms whose outcomes still vary are favoured as well: here, the arms where the
learner still collides.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from sumo_acl.curriculum.bandit import BanditCurriculum, InitialWeights
from sumo_acl.curriculum.base import N_ARMS


class ProgressCurriculum(BanditCurriculum):
    """The paper's bandit over learning progress (see the module docstring)."""

    def __init__(
        self,
        seed: int | None,
        *,
        window: int = 100,
        init: InitialWeights = "exp",
        eta: float = 0.2,
        n_mab: int = 1000,
        alpha: float = 0.002,
        k0: float = 1.0,
        k1: float = 1.0,
    ) -> None:
        super().__init__(seed, init=init, eta=eta, n_mab=n_mab, alpha=alpha, k0=k0, k1=k1)
        if window < 1:
            raise ValueError(f"window = {window}: must be >= 1")
        self.window = window
        self.history: list[deque[float]] = [deque(maxlen=2 * window) for _ in range(N_ARMS)]

    def progress(self, arm: int) -> float | None:
        """LP of ``arm`` over its recorded returns (None before it has two full windows)."""
        returns = self.history[arm]
        if len(returns) < 2 * self.window:
            return None
        values = np.asarray(returns)
        return float(abs(values[self.window :].mean() - values[: self.window].mean()))

    def _update(self, arm: int, episode_return: float) -> None:
        self.history[arm].append(episode_return)
        lp = self.progress(arm)
        if lp is not None:
            self._grow(arm, lp)
        self._sync()

    def state_dict(self) -> dict[str, Any]:
        """The bandit's state and each arm's recent returns."""
        return {**super().state_dict(), "history": [list(h) for h in self.history]}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`."""
        super().load_state_dict(state)
        self.history = [deque(h, maxlen=2 * self.window) for h in state["history"]]
