"""The 7 x 6 observation, shared by both backends.

Row 0 is the EV, rows 1..6 the SVs nearest the EV first, zero rows for absent vehicles.
Columns: x, y, vx, vy, sin(psi), cos(psi) in the world frame (origin at the junction centre,
x east, y north, psi counter-clockwise from east), positions divided by the position scale and
velocities by the velocity scale.
"""

from __future__ import annotations

import numpy as np

from sumo_acl.scenario.schema import MAX_SV, ObservationSettings

#: Rows: the EV and up to MAX_SV SVs.
N_ROWS = MAX_SV + 1
#: Columns of a row.
COLUMNS = ("x", "y", "vx", "vy", "sin_psi", "cos_psi")
N_COLS = len(COLUMNS)


def kinematic_rows(states: np.ndarray) -> np.ndarray:
    """Turn (n, 4) rows of centre x, y [m], speed [m/s], heading psi [rad] into (n, 6) rows."""
    x, y, speed, psi = states.T
    cos, sin = np.cos(psi), np.sin(psi)
    return np.stack([x, y, speed * cos, speed * sin, sin, cos], axis=1)


def build_observation(
    ego: np.ndarray, svs: np.ndarray, settings: ObservationSettings
) -> np.ndarray:
    """The float32 (7, 6) observation from the EV's and the SVs' (x, y, speed, psi) states.

    ``ego`` has shape (4,), ``svs`` shape (n, 4) with n <= 6, in any order.
    """
    if svs.shape[0] > MAX_SV:
        raise ValueError(f"{svs.shape[0]} SVs given; the observation holds at most {MAX_SV}")
    obs = np.zeros((N_ROWS, N_COLS), dtype=np.float32)
    rows = kinematic_rows(np.vstack([ego[None, :], svs]))
    dist = np.hypot(svs[:, 0] - ego[0], svs[:, 1] - ego[1])
    # Stable sort: ties keep the backend's order, so the observation is deterministic.
    rows[1:] = rows[1:][np.argsort(dist, kind="stable")]
    rows[:, 0:2] /= settings.position_scale
    rows[:, 2:4] /= settings.velocity_scale
    obs[: rows.shape[0]] = rows
    return obs
