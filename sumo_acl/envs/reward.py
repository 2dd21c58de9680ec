"""The paper's reward (Eq. 8-9) as named terms, from a step's :class:`StepEvents`."""

from __future__ import annotations

from sumo_acl.scenario.schema import RewardSettings
from sumo_acl.sim.events import StepEvents

#: Names of the reward terms, as they appear in ``info["reward_terms"]``.
TERMS = ("success", "collision", "timeout", "offroad", "lane_change", "living")


def efficiency(elapsed: float, t_max: float, mode: str) -> float:
    """f(t_c): the remaining fraction 1 - t_c/t_max, or the paper's literal t_c/t_max."""
    fraction = min(max(elapsed / t_max, 0.0), 1.0)
    return 1.0 - fraction if mode == "remaining" else fraction


def reward_terms(
    events: StepEvents, n_sv: int, t_max: float, settings: RewardSettings
) -> dict[str, float]:
    """Each term of r = r_S + r_C + r_TO + r_OfR + r_LC + r_l for one step."""
    n2 = float(n_sv * n_sv)
    out = events.outcome
    return {
        "success": (
            settings.alpha1 * efficiency(events.elapsed, t_max, settings.efficiency) * n2
            + settings.alpha2
            if out == "success"
            else 0.0
        ),
        "collision": (
            settings.alpha3 * events.ego_speed * n2 + settings.alpha4 if out == "collision" else 0.0
        ),
        "timeout": settings.timeout if out == "timeout" else 0.0,
        "offroad": settings.offroad if out == "offroad" else 0.0,
        "lane_change": settings.lane_change if events.lane_changed else 0.0,
        # Survival: every step that does not end in a crash or off the road.
        "living": settings.living if out not in ("collision", "offroad") else 0.0,
    }
