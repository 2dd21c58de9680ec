"""Which member of a junction family each training episode runs on (ours, not the paper's).

The paper's bandit chooses N_sv; on a family the member is a second choice. ``uniform`` leaves
it to the env (a member per episode from the env's seeded generator, as before). ``failures``
draws members in proportion to how often their recent episodes failed (``collisions``: ended
in a collision or off the road), mixed with a uniform share, in the spirit of prioritized
level replay (Jiang et al., 2021): a family's few hard members (the EV on a minor road) would
otherwise get as few episodes as each easy one.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from sumo_acl.curriculum.base import inverse_cdf
from sumo_acl.scenario.schema import CurriculumSettings

#: A member's failure score before its first episode: unvisited members are drawn early.
UNSEEN_SCORE = 1.0
#: The outcomes each ``members`` draw counts as a failure.
FAILURES = {
    "failures": frozenset({"collision", "offroad", "timeout"}),
    "collisions": frozenset({"collision", "offroad"}),
}


class MemberSampler:
    """Draws family members by their recent failure rate, mixed with a uniform share.

    p_i = (1 - mix) s_i / sum_j s_j + mix / M, where s_i is an exponential moving average
    (step ``rate``) of member i's failures (1 for an episode whose outcome is in ``failures``,
    0 otherwise), starting at :data:`UNSEEN_SCORE`. When every score is 0 the draw is uniform.
    """

    def __init__(
        self,
        names: Sequence[str],
        seed: int,
        mix: float = 0.5,
        rate: float = 0.02,
        failures: frozenset[str] = FAILURES["failures"],
    ) -> None:
        if not names:
            raise ValueError("names: a member sampler needs at least one member")
        if len(set(names)) != len(names):
            raise ValueError(f"names {list(names)}: member names must be distinct")
        if not 0.0 <= mix <= 1.0:
            raise ValueError(f"mix = {mix}: must be in [0, 1]")
        if not 0.0 < rate <= 1.0:
            raise ValueError(f"rate = {rate}: must be in (0, 1]")
        self.names = tuple(names)
        self.mix, self.rate, self.failures = mix, rate, failures
        self.scores = np.full(len(names), UNSEEN_SCORE)
        self.rng = np.random.default_rng(seed)
        self._index = {name: i for i, name in enumerate(self.names)}

    def probabilities(self) -> np.ndarray:
        """The current draw distribution over ``names``."""
        m = len(self.names)
        total = self.scores.sum()
        prioritized = self.scores / total if total > 0 else np.full(m, 1.0 / m)
        return (1.0 - self.mix) * prioritized + self.mix / m

    def sample(self) -> str:
        """The member of the next episode."""
        return self.names[inverse_cdf(self.probabilities(), self.rng.random())]

    def update(self, name: str, outcome: str) -> None:
        """Report a finished episode on member ``name`` and how it ended."""
        if name not in self._index:
            raise ValueError(f"member {name!r}: not one of {', '.join(self.names)}")
        i = self._index[name]
        failed = 1.0 if outcome in self.failures else 0.0
        self.scores[i] += self.rate * (failed - self.scores[i])

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to continue exactly where this sampler is."""
        return {"rng": self.rng.bit_generator.state, "scores": self.scores.tolist()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`."""
        scores = np.asarray(state["scores"], dtype=float)
        if scores.shape != self.scores.shape:
            raise ValueError(
                f"member sampler state: {scores.size} scores for {len(self.names)} members"
            )
        self.rng.bit_generator.state = state["rng"]
        self.scores = scores


def make_member_sampler(
    settings: CurriculumSettings, names: Sequence[str], seed: int
) -> MemberSampler | None:
    """The sampler ``settings.members`` names; None when the env draws members (``uniform``)."""
    if settings.members == "uniform":
        return None
    if settings.members in FAILURES:
        return MemberSampler(
            names, seed, settings.member_mix, settings.member_rate, FAILURES[settings.members]
        )
    allowed = ", ".join(repr(k) for k in ("uniform", *FAILURES))
    raise ValueError(f"members = {settings.members!r}: allowed: {allowed}")
