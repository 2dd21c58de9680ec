"""What a backend reports of one action period, the episode outcomes, and its fault."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Outcome = Literal["success", "collision", "offroad", "timeout"]
OUTCOMES: tuple[Outcome, ...] = ("success", "collision", "offroad", "timeout")


@dataclass(frozen=True)
class StepEvents:
    """What happened to the EV during one action period."""

    outcome: Outcome | None
    """How the episode ended in this step, or None if it goes on."""
    lane_changed: bool
    """A lane change was made in this step."""
    ego_speed: float
    """EV speed at the end of the step (at the collision, if one happened), m/s."""
    elapsed: float
    """Episode time at the end of the step, s (t_c on success)."""
    hard_braking: int = 0
    """SVs that braked harder than comfortable for the first time this episode, in this step
    (:mod:`~sumo_acl.sim.braking`)."""


class SimulatorFault(RuntimeError):
    """The simulator failed inside an episode (a rejected command, a simulation gone).

    The episode is lost; the env restarts its simulator at the next ``reset``.
    """
