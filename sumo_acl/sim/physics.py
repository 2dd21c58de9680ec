"""What the EV can physically do, the same on both backends: curve speeds and lane changes.

* Speed: the commanded (ladder) speed is capped by the speed limit of the lane the EV is on and
  by the speed from which it can still brake to the next lane's limit (a turn's limit is lower:
  it stands for the curvature) at :data:`CURVE_DECEL_FRACTION` of its deceleration.
* Lane changes: a sideways move of one lane width over :data:`LANE_CHANGE_DURATION_S`: at a
  constant lateral speed on SUMO (``--lanechange.duration``); on highway-env the kinematic car
  is steered along a profile of the same duration that eases into the new lane. A car cannot
  move sideways faster than its speed times the sine of its heading offset, so a change is
  refused (a no-op) below :func:`lane_change_min_speed`.
"""

from __future__ import annotations

import math

#: Duration of a lane change, s: a manoeuvre, not SUMO's former 3.5 m jump in one 0.1 s step;
#: a little quicker than highway-env's former lane keeping (a median 1.9 s to within 0.1 m of
#: the new lane, measured by ``scripts/studies/fidelity_audit.py physics``).
LANE_CHANGE_DURATION_S = 1.5
#: Largest angle between the EV's heading and its lane during a lane change, rad
#: (highway-env's controller clips its heading command at the same pi/4).
LANE_CHANGE_MAX_HEADING_RAD = math.pi / 4
#: Share of the EV's deceleration it uses to slow down for the next lane's limit: comfortable
#: braking, which leaves room for the discrete steps to track the profile.
CURVE_DECEL_FRACTION = 0.5


def lane_change_lateral_speed(lane_width: float) -> float:
    """Sideways speed of a lane change, m/s."""
    return lane_width / LANE_CHANGE_DURATION_S


def lane_change_min_speed(lane_width: float) -> float:
    """Speed, m/s, below which the EV cannot make the lateral speed of a lane change."""
    return lane_change_lateral_speed(lane_width) / math.sin(LANE_CHANGE_MAX_HEADING_RAD)


def approach_speed(next_limit: float, distance: float, decel: float, dt: float) -> float:
    """Highest speed, m/s, held for one step of ``dt`` s, that still reaches ``next_limit``.

    ``distance`` (m) is left to the next lane at the start of the step; with braking at
    ``decel`` (m/s^2) after the step, the speed at the next lane is at most ``next_limit``:
    the positive root of v^2 + 2 a dt v = v_next^2 + 2 a d.
    """
    a_dt = decel * dt
    d = max(distance, 0.0)
    return -a_dt + math.sqrt(a_dt * a_dt + next_limit * next_limit + 2.0 * decel * d)


def capped_speed(
    target: float,
    limit: float,
    next_limit: float | None,
    distance: float,
    decel: float,
    dt: float,
) -> float:
    """``target`` capped by this lane's ``limit`` and the approach to the next lane's."""
    cap = min(target, limit)
    if next_limit is not None and next_limit < cap:
        cap = min(cap, approach_speed(next_limit, distance, CURVE_DECEL_FRACTION * decel, dt))
    return max(cap, 0.0)
