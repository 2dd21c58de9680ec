"""The observation, shared by both backends: 7 x 6 vehicle rows and the extra rows that are on.

Row 0 is the EV, rows 1..6 the SVs nearest the EV first, zero rows for absent vehicles; with
the [ours] option ``clock = true`` row 7 holds the share of the episode left in its first column,
and with the [ours] option ``right_of_way = true`` the next row holds, for each SV row, 1 or 0.5
when the EV's movement must yield to that SV's (1: the SV's link never yields; 0 otherwise, for
absent SVs, and once either vehicle has crossed the junction); the SV rows then come in groups
by that value, highest first, each group nearest first. With the [ours] option
``arrival = true`` a last row holds, for each SV row, the time it needs to reach its stop line
over :data:`ARRIVAL_HORIZON` (1 for absent SVs and SVs that have crossed). With the [ours] option
``lanes = true`` a last row holds 1 in column 0 (1) when a lane change to the left (right) would
start now, 0 when that action is a no-op.
Columns: x, y, vx, vy, sin(psi), cos(psi) in the world frame (origin at the junction centre,
x east, y north, psi counter-clockwise from east), positions divided by the position scale and
velocities by the velocity scale. With the [ours] option ``frame = "ego"``, the SV rows' x, y,
vx, vy are those minus the EV's (relative position and velocity, as highway-env's kinematics
observation with ``absolute=False``); the EV row and every heading stay in the world frame.
With the [ours] option ``frame = "approach"``, every row is first turned about the junction
centre by the angle that makes the EV's arm point south (positions, velocities and headings),
and positions are divided by the network's arm length: a policy then sees every junction from
its own approach, at its own size. On the default junction (EV arm south, 100 m arms) it is the
world frame exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sumo_acl.scenario.schema import MAX_SV, ObservationSettings

#: Rows: the EV and up to MAX_SV SVs (and the clock row with ``clock = true``).
N_ROWS = MAX_SV + 1
#: Columns of a row.
COLUMNS = ("x", "y", "vx", "vy", "sin_psi", "cos_psi")
N_COLS = len(COLUMNS)


#: The arrival row's time scale, s: an SV this far away in time or more reads 1.
ARRIVAL_HORIZON = 10.0
#: The slowest speed the arrival time assumes, m/s: a standing SV reads a finite time.
ARRIVAL_MIN_SPEED = 1.0


def observation_shape(settings: ObservationSettings) -> tuple[int, int]:
    """(rows, columns): 7 x 6, plus a row each for the clock, right of way, arrival, lanes."""
    extra = (
        int(settings.clock) + int(settings.right_of_way) + int(settings.arrival)
        + int(settings.lanes)
    )  # fmt: skip
    return (N_ROWS + extra, N_COLS)


def right_of_way_row(settings: ObservationSettings) -> int | None:
    """Index of the right-of-way row, or None without it (after the clock)."""
    return N_ROWS + int(settings.clock) if settings.right_of_way else None


def arrival_row(settings: ObservationSettings) -> int | None:
    """Index of the arrival row, or None without it (the last row)."""
    if not settings.arrival:
        return None
    return N_ROWS + int(settings.clock) + int(settings.right_of_way)


def lanes_row(settings: ObservationSettings) -> int | None:
    """Index of the lanes row, or None without it (the last row)."""
    if not settings.lanes:
        return None
    return observation_shape(settings)[0] - 1


def describe_rows(settings: ObservationSettings) -> list[tuple[str, str]]:
    """What each row of the observation holds: (row or rows, meaning), in order."""
    turned = "turned so that the EV's arm points south"
    ego = turned if settings.frame == "approach" else "world frame"
    frame = {"world": "world frame", "ego": "relative to the EV (x, y, vx, vy)"}.get(
        settings.frame, turned
    )
    rows = [
        ("0", f"the EV: x, y, vx, vy, sin psi, cos psi ({ego})"),
        (f"1-{MAX_SV}", f"the SVs, nearest the EV first, zeros where absent ({frame})"),
    ]
    extra = {
        "clock": "clock: column 0 holds the share of the episode left",
        "right_of_way": (
            "right of way: column j is 1 (0.5) when the EV must yield to SV row j's priority "
            "(yielding) link, else 0; the SV rows come in groups by it"
        ),
        "arrival": (
            f"arrival: column j is SV row j's time to its stop line / {ARRIVAL_HORIZON:g} s "
            "(1: absent or crossed)"
        ),
        "lanes": "lanes: column 0 (1) is 1 when a lane change left (right) would start now",
    }
    index = N_ROWS
    for name, meaning in extra.items():
        if getattr(settings, name):
            rows.append((str(index), meaning))
            index += 1
    return rows


def arrival_value(distance: float | None, speed: float) -> float:
    """The arrival row's value for an SV ``distance`` m before its stop line (None: crossed)."""
    if distance is None:
        return 1.0
    seconds = max(distance, 0.0) / max(speed, ARRIVAL_MIN_SPEED)
    return min(seconds / ARRIVAL_HORIZON, 1.0)


@dataclass(frozen=True)
class ApproachFrame:
    """The turn (about the junction centre) and the scale of the ``approach`` frame."""

    turn: float
    """Radians added to every angle: the EV's arm then points south."""
    scale: float
    """Positions are divided by this, m: the network's arm length."""


def approach_frame(arm_angle_deg: float, arm_length: float) -> ApproachFrame:
    """The approach frame of an EV on the arm at ``arm_angle_deg`` (from east, ccw)."""
    # 270 - angle in degrees, wrapped into [0, 360) so that the default arm (S, 270) turns by
    # exactly 0 and its observation equals the world frame's.
    return ApproachFrame(math.radians((270.0 - arm_angle_deg) % 360.0), arm_length)


def _turned(state: list[float], cos: float, sin: float, turn: float) -> list[float]:
    x, y, speed, psi = state
    return [cos * x - sin * y, sin * x + cos * y, speed, psi + turn]


def build_observation(
    ego: np.ndarray,
    svs: np.ndarray,
    settings: ObservationSettings,
    approach: ApproachFrame | None = None,
    time_left: float | None = None,
    yields: list[float] | None = None,
    arrivals: list[float] | None = None,
    lanes: tuple[bool, bool] | None = None,
) -> np.ndarray:
    """The float32 (7, 6) observation from the EV's and the SVs' (x, y, speed, psi) states.

    ``ego`` has shape (4,), ``svs`` shape (n, 4) with n <= 6, in any order; ``approach`` is
    required with ``settings.frame == "approach"``, ``time_left`` (the share of the episode
    left, clipped to [0, 1]) with ``settings.clock``, which adds it as an eighth row; ``yields``
    (per SV, in ``svs`` order: above 0 when the EV must yield to it) with ``right_of_way``,
    the values of the right-of-way row, each in the column of its SV's row; the SV rows then
    come in groups by that value, highest first, each group nearest first; ``arrivals`` (per
    SV, in ``svs`` order, :func:`arrival_value`) with ``arrival``, likewise; ``lanes``
    (whether a lane change left, right would start) with ``lanes``. Built row
    by row in plain Python: at 7 x 6, numpy's per-call cost outweighs its arithmetic
    (measured: about 30 us a call with array operations, a third of that this way).
    """
    if svs.shape[0] > MAX_SV:
        raise ValueError(f"{svs.shape[0]} SVs given; the observation holds at most {MAX_SV}")
    ps, vs = settings.position_scale, settings.velocity_scale
    state, others = ego.tolist(), svs.tolist()
    if settings.frame == "approach":
        if approach is None:
            raise ValueError('frame = "approach" needs the network\'s ApproachFrame')
        # A turn by 0 (the default junction) is exact: cos 0 = 1.0 and sin 0 = 0.0.
        c, s, turn = math.cos(approach.turn), math.sin(approach.turn), approach.turn
        state = _turned(state, c, s, turn)
        others = [_turned(r, c, s, turn) for r in others]
        ps = approach.scale
    ex, ey, ev, epsi = state
    # Stable sort: ties keep the backend's order, so the observation is deterministic.
    distance = [math.hypot(x - ex, y - ey) for x, y, _, _ in others]
    order = sorted(range(len(others)), key=distance.__getitem__)
    if settings.right_of_way:
        if yields is None or len(yields) != len(order):
            raise ValueError("right_of_way = true needs one yield flag per SV (yields)")
        # The SVs the EV must yield to first: row 1 is then always the nearest of them, and a
        # policy learns what to do about it in one place, not in each of six rows.
        order.sort(key=lambda i: -yields[i])
    cos, sin = math.cos(epsi), math.sin(epsi)
    evx, evy = ev * cos, ev * sin
    rows = [(ex / ps, ey / ps, evx / vs, evy / vs, sin, cos)]
    # The origin of the SV rows: the junction centre, or the EV (position and velocity).
    ox, oy, ovx, ovy = (ex, ey, evx, evy) if settings.frame == "ego" else (0.0, 0.0, 0.0, 0.0)
    for i in order:  # the SV rows in that order, with no list rebuilt for it
        x, y, speed, psi = others[i]
        cos, sin = math.cos(psi), math.sin(psi)
        rows.append(
            ((x - ox) / ps, (y - oy) / ps, (speed * cos - ovx) / vs, (speed * sin - ovy) / vs,
             sin, cos)
        )  # fmt: skip
    obs = np.zeros(observation_shape(settings), dtype=np.float32)
    obs[: len(rows)] = rows
    if settings.clock:
        if time_left is None:
            raise ValueError("clock = true needs the share of the episode left (time_left)")
        obs[N_ROWS, 0] = min(max(time_left, 0.0), 1.0)
    row = right_of_way_row(settings)
    if row is not None:
        obs[row, : len(order)] = [yields[i] for i in order]
    row = arrival_row(settings)
    if row is not None:
        if arrivals is None or len(arrivals) != len(order):
            raise ValueError("arrival = true needs one arrival value per SV (arrivals)")
        obs[row] = 1.0  # absent SVs never arrive
        obs[row, : len(order)] = [arrivals[i] for i in order]
    row = lanes_row(settings)
    if row is not None:
        if lanes is None:
            raise ValueError("lanes = true needs the EV's lane-change options (lanes)")
        obs[row, :2] = lanes
    return obs
