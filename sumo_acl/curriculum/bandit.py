"""The paper's reward-driven bandit (RD-ACPPO section III-B, Eq. 2-6)."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from sumo_acl.curriculum.base import N_ARMS, Curriculum

InitialWeights = Literal["exp", "exp-log", "equal"]
#: The state-dict keys of the sampling and the target bandit's log-weights.
LOG_WEIGHT_KEYS = ("log_weights", "target_log_weights")


def initial_weights(kind: InitialWeights) -> np.ndarray:
    """Paper Eq. (10)-(11): w_i(0) = e^{-2i} ("exp"), -2i ("exp-log") or 1 ("equal").

    The paper's "Exp" w_i = e^{-2i} put literally inside Eq. (2)'s softmax gives nearly equal
    probabilities (0.27, 0.13, 0.12, ...); read as log-weights (softmax(w) proportional to
    e^{-2i}), N_sv = 0 starts at p = 0.72, as the paper's Fig. 3 shows.
    """
    if kind == "exp":
        return np.exp(-2.0 * np.arange(N_ARMS))
    if kind == "exp-log":
        return -2.0 * np.arange(N_ARMS)
    if kind == "equal":
        return np.ones(N_ARMS)
    raise ValueError(f"initial weights {kind!r}: allowed: 'exp', 'exp-log', 'equal'")


def mixed_softmax(weights: np.ndarray, eta: float) -> np.ndarray:
    """Eq. (2): p_i = (1 - eta) e^{w_i} / sum_j e^{w_j} + eta / K."""
    z = np.exp(weights - weights.max())  # shifted for overflow safety; softmax is unchanged
    return (1.0 - eta) * z / z.sum() + eta / len(weights)


class BanditCurriculum(Curriculum):
    """Exponential-weight bandit with epsilon mixing, rescaled rewards and a target bandit.

    The paper's weights ``w`` are log-weights: they enter Eq. (2)'s softmax as e^{w_i}, so they
    can go negative (:attr:`log_weights`, :attr:`target_log_weights`). The sampling bandit's
    give the distribution episodes draw from (:meth:`probabilities`). After an episode on
    arm i with return r, r is rescaled over the history of returns (Eq. 4),
    r_norm = 2 (r - k0 R_min) / (k1 R_max - k0 R_min) - 1, divided by p_i (the probability
    it was sampled with), and the *target* bandit's log-weight grows by alpha * r_hat (Eq. 5).
    Every ``n_mab`` episodes the sampling bandit copies the target's (Eq. 6): in between,
    :meth:`probabilities` stays put. Before the history spans two distinct returns, r_norm is 0.

    In a loop of one's own, with a sync every 100 episodes instead of the paper's 1000::

        bandit = BanditCurriculum(seed=0, init="exp", n_mab=100, alpha=0.01)
        for episode in range(300):
            n_sv = bandit.sample()  # env.reset(options={"n_sv": n_sv}), run the episode
            bandit.update(n_sv, episode_return)
        bandit.probabilities()  # moved at episodes 100, 200 and 300
    """

    def __init__(
        self,
        seed: int | None,
        *,
        init: InitialWeights = "exp",
        eta: float = 0.2,
        n_mab: int = 1000,
        alpha: float = 0.002,
        k0: float = 1.0,
        k1: float = 1.0,
    ) -> None:
        super().__init__(seed)
        if not 0.0 <= eta <= 1.0:
            raise ValueError(f"eta = {eta}: must be in [0, 1]")
        if n_mab < 1:
            raise ValueError(f"n_mab = {n_mab}: must be >= 1")
        self.eta, self.n_mab, self.alpha, self.k0, self.k1 = eta, n_mab, alpha, k0, k1
        self.log_weights = initial_weights(init)
        """The sampling bandit's log-weights (Eq. 2): :meth:`probabilities` is their softmax."""
        self.target_log_weights = self.log_weights.copy()
        """The target bandit's log-weights, grown by every update (Eq. 5)."""
        self.r_min = np.inf
        self.r_max = -np.inf
        self.last_rescaled = 0.0
        """r_hat of the latest update, for logging."""

    def probabilities(self) -> np.ndarray:
        """The sampling bandit's distribution (Eq. 2), the one episodes draw from.

        It moves only every ``n_mab`` episodes, when the sampling bandit copies the target's
        log-weights (Eq. 6); :meth:`target_probabilities` moves with every update.
        """
        return mixed_softmax(self.log_weights, self.eta)

    def target_probabilities(self) -> np.ndarray:
        """Eq. (2) over the target bandit's log-weights: where the next sync will move to."""
        return mixed_softmax(self.target_log_weights, self.eta)

    def rescale(self, episode_return: float) -> float:
        """Eq. (4): r_norm in [-1, 1] over the return history (which must include it)."""
        denominator = self.k1 * self.r_max - self.k0 * self.r_min
        if not np.isfinite(denominator) or denominator == 0.0:
            return 0.0
        return 2.0 * (episode_return - self.k0 * self.r_min) / denominator - 1.0

    def _update(self, arm: int, episode_return: float) -> None:
        self._grow(arm, episode_return)
        self._sync()

    def _grow(self, arm: int, signal: float) -> None:
        """Eq. (4)-(5): the target bandit's weight of ``arm`` grows by alpha r_hat."""
        p = self.probabilities()[arm]
        self.r_min = min(self.r_min, signal)
        self.r_max = max(self.r_max, signal)
        self.last_rescaled = self.rescale(signal) / p
        self.target_log_weights[arm] += self.alpha * self.last_rescaled

    def _sync(self) -> None:
        """Eq. (6): every n_mab episodes (counting the one being reported) the copy."""
        if (self.episodes + 1) % self.n_mab == 0:
            self.log_weights = self.target_log_weights.copy()

    def state_dict(self) -> dict[str, Any]:
        """Log-weights of both bandits, the return history's range, and the base state."""
        return {
            **super().state_dict(),
            "log_weights": self.log_weights.tolist(),
            "target_log_weights": self.target_log_weights.tolist(),
            "r_min": self.r_min,
            "r_max": self.r_max,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict` (or one of a checkpoint from before the log- names)."""
        super().load_state_dict(state)
        legacy = "log_weights" not in state  # keys "weights", "target_weights" until 2026-12-24
        sampling, target = ("weights", "target_weights") if legacy else LOG_WEIGHT_KEYS
        self.log_weights = np.asarray(state[sampling], dtype=float)
        self.target_log_weights = np.asarray(state[target], dtype=float)
        self.r_min, self.r_max = float(state["r_min"]), float(state["r_max"])
