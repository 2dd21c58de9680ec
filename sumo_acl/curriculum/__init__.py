"""Curricula over the number of SVs: the paper's bandit and its baselines."""

from __future__ import annotations

from sumo_acl.curriculum.bandit import (
    BanditCurriculum,
    InitialWeights,
    initial_weights,
    mixed_softmax,
)
from sumo_acl.curriculum.base import N_ARMS, Curriculum
from sumo_acl.curriculum.progress import ProgressCurriculum
from sumo_acl.curriculum.schedules import FixedCurriculum, ManualCurriculum, RandomCurriculum
from sumo_acl.scenario.schema import CurriculumSettings

#: The paper's five methods, then ours (rd-acppo-lp: the bandit over learning progress).
METHODS = (
    "rd-acppo-exp", "rd-acppo-equal", "random-cppo", "manual-cppo", "fixed-ppo", "rd-acppo-lp",
)  # fmt: skip

__all__ = [
    "METHODS",
    "N_ARMS",
    "BanditCurriculum",
    "Curriculum",
    "FixedCurriculum",
    "ManualCurriculum",
    "ProgressCurriculum",
    "RandomCurriculum",
    "initial_weights",
    "make_curriculum",
    "mixed_softmax",
]


#: The initial weights of each reading of the paper's "Exp" (``[curriculum] exp_reading``).
EXP_READINGS: dict[str, InitialWeights] = {"literal": "exp", "log": "exp-log"}


def make_curriculum(method: str, settings: CurriculumSettings, seed: int) -> Curriculum:
    """The curriculum of a training method, from the scenario's curriculum settings."""
    bandit = {"eta": settings.eta, "n_mab": settings.n_mab, "alpha": settings.alpha,
              "k0": settings.k0, "k1": settings.k1}  # fmt: skip
    if method in ("rd-acppo-exp", "rd-acppo-equal"):
        init = "equal" if method == "rd-acppo-equal" else EXP_READINGS[settings.exp_reading]
        return BanditCurriculum(seed, init=init, **bandit)  # type: ignore[arg-type]
    if method == "rd-acppo-lp":
        init = EXP_READINGS[settings.exp_reading]
        return ProgressCurriculum(seed, init=init, window=settings.lp_window, **bandit)  # type: ignore[arg-type]
    if method == "random-cppo":
        return RandomCurriculum(seed)
    if method == "manual-cppo":
        return ManualCurriculum(seed, settings.manual_schedule)
    if method == "fixed-ppo":
        return FixedCurriculum(seed, settings.fixed_n_sv)
    raise ValueError(f"method {method!r}: allowed: {', '.join(METHODS)}")
