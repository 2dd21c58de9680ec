"""The paper's reward (Eq. 8-9) as named terms, from a step's :class:`.StepEvents`."""

from __future__ import annotations

from sumo_acl.scenario.schema import RewardSettings
from sumo_acl.sim.events import StepEvents

#: Names of the reward terms, as they appear in ``info["reward_terms"]``.
TERMS = ("success", "collision", "timeout", "offroad", "lane_change", "living", "hard_braking")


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
        # [ours] Responsibility: the SVs this step made brake hard (counted once per episode).
        "hard_braking": settings.hard_braking * events.hard_braking,
    }


def describe_terms(settings: RewardSettings) -> list[tuple[str, str]]:
    """What each reward term pays, with the scenario's constants: (term, meaning)."""
    f = "1 - t/t_max" if settings.efficiency == "remaining" else "t/t_max"
    return [
        ("success", f"{settings.alpha1:g} f N^2 {_plus(settings.alpha2)} on arriving (f = {f}, "
                    "N = N_sv)"),
        ("collision", f"{settings.alpha3:g} v N^2 {_plus(settings.alpha4)} on a collision (v: "
                      "the EV's speed, m/s)"),
        ("timeout", f"{settings.timeout:g} at t_max without arriving"),
        ("offroad", f"{settings.offroad:g} on leaving the road"),
        ("lane_change", f"{settings.lane_change:g} for each lane change made"),
        ("living", f"{settings.living:g} each step that ends neither in a collision nor off "
                   "the road"),
        ("hard_braking", f"{settings.hard_braking:g} for each SV the EV makes brake harder "
                         "than comfortable"),
    ]  # fmt: skip


def _plus(value: float) -> str:
    """``+ 5.91`` or ``- 291``: a constant added in a formula."""
    return f"{'-' if value < 0 else '+'} {abs(value):g}"
