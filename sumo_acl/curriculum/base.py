"""The curriculum interface: pick each episode's N_sv, learn from its return."""

from __future__ import annotations

import abc
from typing import Any

import numpy as np

from sumo_acl.scenario.schema import MAX_SV

#: Arms: N_sv = 0..6.
N_ARMS = MAX_SV + 1


def inverse_cdf(probabilities: np.ndarray, u: float) -> int:
    """The index a uniform draw ``u`` in [0, 1) picks from ``probabilities``.

    Generator.choice(p=...) validates p on every call, which cost more than a whole env step.
    An index of probability 0 is never picked (not even by u = 0), and the min() guards against
    a cumulative sum a rounding error below 1.
    """
    cdf = np.cumsum(probabilities)
    return min(int(np.searchsorted(cdf, u, side="right")), len(probabilities) - 1)


class Curriculum(abc.ABC):
    """Chooses the number of SVs (an arm in 0..6) of each training episode.

    Usable with any RL library: call :meth:`sample` before an episode, :meth:`update` with its
    arm and return after it. Every random draw comes from the curriculum's own seeded
    ``numpy.random.Generator``.
    """

    def __init__(self, seed: int | None = None) -> None:
        if seed is None:
            raise ValueError("seed: a curriculum needs an explicit integer seed")
        self.rng = np.random.default_rng(seed)
        self.episodes = 0
        """Episodes reported through :meth:`update` so far."""

    @abc.abstractmethod
    def probabilities(self) -> np.ndarray:
        """Current sampling distribution over the arms, shape (7,)."""

    def sample(self) -> int:
        """Draw the arm (N_sv) of the next episode."""
        return inverse_cdf(self.probabilities(), self.rng.random())

    def update(self, arm: int, episode_return: float) -> None:
        """Report a finished episode's arm and undiscounted return."""
        if not 0 <= arm < N_ARMS:
            raise ValueError(f"arm {arm}: must be in 0..{N_ARMS - 1}")
        self._update(arm, float(episode_return))
        self.episodes += 1

    def _update(self, arm: int, episode_return: float) -> None:  # noqa: B027
        """Learn from an episode; schedules that do not learn need not override this."""

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to continue exactly where this curriculum is."""
        return {"rng": self.rng.bit_generator.state, "episodes": self.episodes}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`."""
        self.rng.bit_generator.state = state["rng"]
        self.episodes = int(state["episodes"])
