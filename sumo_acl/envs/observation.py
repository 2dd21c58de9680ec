"""The 7 x 6 observation, shared by both backends.

Row 0 is the EV, rows 1..6 the SVs nearest the EV first, zero rows for absent vehicles.
Columns: x, y, vx, vy, sin(psi), cos(psi) in the world frame (origin at the junction centre,
x east, y north, psi counter-clockwise from east), positions divided by the position scale and
velocities by the velocity scale. With the [ours] option ``frame = "ego"``, the SV rows' x, y,
vx, vy are those minus the EV's (relative position and velocity, as highway-env's kinematics
observation with ``absolute=False``); the EV row and every heading stay in the world frame.
"""

from __future__ import annotations

import math

import numpy as np

from sumo_acl.scenario.schema import MAX_SV, ObservationSettings

#: Rows: the EV and up to MAX_SV SVs.
N_ROWS = MAX_SV + 1
#: Columns of a row.
COLUMNS = ("x", "y", "vx", "vy", "sin_psi", "cos_psi")
N_COLS = len(COLUMNS)


def build_observation(
    ego: np.ndarray, svs: np.ndarray, settings: ObservationSettings
) -> np.ndarray:
    """The float32 (7, 6) observation from the EV's and the SVs' (x, y, speed, psi) states.

    ``ego`` has shape (4,), ``svs`` shape (n, 4) with n <= 6, in any order. Built row by row
    in plain Python: at 7 x 6, numpy's per-call cost outweighs its arithmetic (measured: about
    30 us a call with array operations, a third of that this way).
    """
    if svs.shape[0] > MAX_SV:
        raise ValueError(f"{svs.shape[0]} SVs given; the observation holds at most {MAX_SV}")
    ps, vs = settings.position_scale, settings.velocity_scale
    ex, ey, ev, epsi = ego.tolist()
    others = svs.tolist()
    # Stable sort: ties keep the backend's order, so the observation is deterministic.
    others.sort(key=lambda r: math.hypot(r[0] - ex, r[1] - ey))
    cos, sin = math.cos(epsi), math.sin(epsi)
    evx, evy = ev * cos, ev * sin
    rows = [(ex / ps, ey / ps, evx / vs, evy / vs, sin, cos)]
    # The origin of the SV rows: the junction centre, or the EV (position and velocity).
    ox, oy, ovx, ovy = (ex, ey, evx, evy) if settings.frame == "ego" else (0.0, 0.0, 0.0, 0.0)
    for x, y, speed, psi in others:
        cos, sin = math.cos(psi), math.sin(psi)
        rows.append(
            ((x - ox) / ps, (y - oy) / ps, (speed * cos - ovx) / vs, (speed * sin - ovy) / vs,
             sin, cos)
        )  # fmt: skip
    obs = np.zeros((N_ROWS, N_COLS), dtype=np.float32)
    obs[: len(rows)] = rows
    return obs
