"""The paper's test results (RD-ACPPO, Tables I and II; highway-env, 200 episodes per N_sv).

Table I gives success, collision and time-out at N_sv = 0; Table II success and collision at
N_sv = 1..6 only. There the time-out rate is not printed; :func:`paper_rates` derives it as
100 - success - collision (0 everywhere but Fixed PPO at N_sv = 1, 3.0).
"""

from __future__ import annotations

#: Methods in the paper's table order, with the paper's names.
PAPER_NAMES = {
    "fixed-ppo": "Fixed PPO",
    "manual-cppo": "Manual CPPO",
    "random-cppo": "Random CPPO",
    "rd-acppo-equal": "RD-ACPPO (Equal)",
    "rd-acppo-exp": "RD-ACPPO (Exp)",
}

#: Display names of the methods that are ours, not the paper's.
OUR_NAMES = {"rd-acppo-lp": "RD-ACPPO (LP, ours)"}
#: Display names of the learners besides ours (``sumo-acl train --learner``).
LEARNER_NAMES = {"sb3": "SB3 PPO"}
#: Joins a method and another learner in a method key: ``rd-acppo-exp+sb3``.
LEARNER_MARK = "+"


def method_name(method: str) -> str:
    """A method key's display name: "RD-ACPPO (Exp)", "RD-ACPPO (Exp) with SB3 PPO", ..."""
    base, mark, learner = method.partition(LEARNER_MARK)
    name = PAPER_NAMES.get(base) or OUR_NAMES.get(base, base)
    return f"{name} with {LEARNER_NAMES.get(learner, learner)}" if mark else name


#: Success %, N_sv = 0..6.
PAPER_SUCCESS = {
    "fixed-ppo": (77.5, 92.5, 83.5, 75.5, 73.5, 67.5, 64.5),
    "manual-cppo": (100, 99.5, 87.5, 80.5, 76.5, 73, 70.5),
    "random-cppo": (100, 98, 85.5, 79, 75, 70, 67.5),
    "rd-acppo-equal": (100, 100, 92, 85.5, 82.5, 79, 75),
    "rd-acppo-exp": (100, 100, 93.5, 86.5, 81.5, 79, 75.5),
}
#: Collision %, N_sv = 0..6.
PAPER_COLLISION = {
    "fixed-ppo": (0, 4.5, 16.5, 24.5, 26.5, 32.5, 35.5),
    "manual-cppo": (0, 0.5, 12.5, 19.5, 23.5, 27, 29.5),
    "random-cppo": (0, 2, 14.5, 21, 25, 30, 32.5),
    "rd-acppo-equal": (0, 0, 8, 14.5, 17.5, 21, 25),
    "rd-acppo-exp": (0, 0, 6.5, 13.5, 18.5, 21, 24.5),
}
#: Time-out % at N_sv = 0 (Table I).
PAPER_TIMEOUT_0 = {
    "fixed-ppo": 22.5,
    "manual-cppo": 0,
    "random-cppo": 0,
    "rd-acppo-equal": 0,
    "rd-acppo-exp": 0,
}


def paper_rates(method: str, outcome: str, n_sv: int) -> float | None:
    """The paper's rate in % (None for a method, outcome or N_sv it does not report)."""
    if method not in PAPER_NAMES or not 0 <= n_sv <= 6:
        return None
    success, collision = PAPER_SUCCESS[method][n_sv], PAPER_COLLISION[method][n_sv]
    if outcome == "success":
        return float(success)
    if outcome == "collision":
        return float(collision)
    if outcome == "timeout":
        return float(PAPER_TIMEOUT_0[method]) if n_sv == 0 else round(100 - success - collision, 1)
    return None
