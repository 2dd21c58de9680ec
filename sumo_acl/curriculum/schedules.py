"""The paper's baselines: Fixed PPO, Manual CPPO and Random CPPO curricula."""

from __future__ import annotations

import numpy as np

from sumo_acl.curriculum.base import N_ARMS, Curriculum


def one_hot(arm: int) -> np.ndarray:
    """The distribution that always picks ``arm``."""
    p = np.zeros(N_ARMS)
    p[arm] = 1.0
    return p


class FixedCurriculum(Curriculum):
    """Fixed PPO: every episode at the same N_sv (the paper: 6)."""

    def __init__(self, seed: int | None, n_sv: int = N_ARMS - 1) -> None:
        super().__init__(seed)
        if not 0 <= n_sv < N_ARMS:
            raise ValueError(f"n_sv = {n_sv}: must be in 0..{N_ARMS - 1}")
        self.n_sv = n_sv

    def probabilities(self) -> np.ndarray:
        """One-hot at the fixed N_sv."""
        return one_hot(self.n_sv)


class ManualCurriculum(Curriculum):
    """Manual CPPO: N_sv steps up at fixed episode counts, (first episode, N_sv) stages."""

    def __init__(self, seed: int | None, schedule: tuple[tuple[int, int], ...]) -> None:
        super().__init__(seed)
        starts = [s for s, _ in schedule]
        if not starts or starts[0] != 0 or starts != sorted(set(starts)):
            raise ValueError(f"schedule {schedule}: first episodes must start at 0 and increase")
        if any(not 0 <= n < N_ARMS for _, n in schedule):
            raise ValueError(f"schedule {schedule}: N_sv must be in 0..{N_ARMS - 1}")
        self.schedule = tuple(schedule)

    def current_stage(self) -> int:
        """N_sv of the stage that the episodes reported so far have reached."""
        # The first stage starts at episode 0, so some stage has always started.
        return [n for start, n in self.schedule if self.episodes >= start][-1]

    def probabilities(self) -> np.ndarray:
        """One-hot at the current stage's N_sv."""
        return one_hot(self.current_stage())


class RandomCurriculum(Curriculum):
    """Random CPPO: every arm with equal probability."""

    def probabilities(self) -> np.ndarray:
        """Uniform over the arms."""
        return np.full(N_ARMS, 1.0 / N_ARMS)
