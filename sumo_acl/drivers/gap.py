"""A rule-based gap-acceptance driver that reads only the observation's 7 vehicle rows.

The EV waits before the junction until no SV will be in the junction box while the EV crosses
it, then goes. Each SV's occupancy of the box is predicted from its row alone (straight-line
motion, speeding up at an assumed acceleration to the speed limit); the EV's own
crossing window from its distance to the box and the speed ladder. Static map knowledge (where
the stop lines are) comes from the network when the driver is made, never from the simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sumo_acl.envs.observation import N_COLS, N_ROWS

LANE_LEFT, KEEP, LANE_RIGHT, SLOWER, FASTER = range(5)


@dataclass(frozen=True)
class GapSettings:
    """Every threshold of the gap-acceptance rule, with its unit."""

    box_half: float = 7.0
    """Distance from the junction centre to the stop lines, m (the box is a square)."""
    position_scale: float = 100.0
    """The observation's position scale, m (``observation.position_scale``; the arm length in
    the approach frame, whose turn by a multiple of 90 degrees keeps the box square to the
    axes)."""
    velocity_scale: float = 20.0
    """The observation's velocity scale, m/s (``observation.velocity_scale``)."""
    ego_frame: bool = False
    """The SV rows are relative to the EV (``observation.frame = "ego"``)."""
    vehicle_length: float = 5.0
    """Length of every vehicle, m."""
    vehicle_width: float = 2.0
    """Width of every vehicle, m."""
    ev_accel: float = 3.0
    """The EV's acceleration when it goes, m/s^2."""
    ev_cross_speed: float = 6.0
    """Slowest speed the EV is assumed to cross the box at, m/s (turns are slow)."""
    ev_path_factor: float = 1.6
    """EV's path through the box over the box's side: a left turn is longer than straight."""
    sv_accel: float = 2.6
    """Acceleration assumed for every SV (it may speed up before the junction), m/s^2."""
    sv_max_speed: float = 13.89
    """Speed an SV accelerates to at most: the speed limit, m/s."""
    sv_cross_speed: float = 4.0
    """Slowest speed an SV is assumed to cross the box at, m/s."""
    margin: float = 1.5
    """Time gap kept before and after each SV's occupancy of the box, s."""
    commit_distance: float = 3.0
    """Closer than this to the box (m), the EV goes on rather than stop inside it."""
    horizon: float = math.inf
    """SVs predicted to reach the box later than this (s) are not waited for: they will find
    the EV in the junction and brake for it (in steady traffic a gap free of every SV to come
    never opens)."""


#: The rule's thresholds tuned for steady traffic (``scripts/studies/gap_search.py --traffic
#: steady``, 40 trials on validation scenes, 2026-12-20;
#: ``reports/2026-12-20-gap_search_steady.txt``): a short margin, and SVs more than 1.4 s from the
#: box not waited for, since they brake for an EV in the junction and a gap free of all SVs to come
#: never opens.
STEADY_TRAFFIC = {
    "margin": 0.17,  # s
    "sv_accel": 2.78,  # m/s^2
    "sv_cross_speed": 4.02,  # m/s
    "commit_distance": 3.8,  # m
    "horizon": 1.4,  # s
}


@dataclass(frozen=True)
class GapAcceptanceDriver:
    """Accelerates through a free gap, slows down (and waits) otherwise."""

    settings: GapSettings = GapSettings()

    def __call__(self, obs: np.ndarray) -> int:
        """The action for one (7, 6) observation."""
        s = self.settings
        # The EV and SV rows (a clock row, if any, comes after them and is not read).
        rows = np.asarray(obs, dtype=np.float64).reshape(-1, N_COLS)[:N_ROWS]
        ego = rows[0]
        if s.ego_frame:  # back to the world frame (on a copy); absent rows stay zero
            rows = rows.copy()
            ego = rows[0]
            present = rows[1:].any(axis=1)
            rows[1:][present, :4] += ego[:4]
        pos = ego[:2] * s.position_scale
        vel = ego[2:4] * s.velocity_scale
        speed = float(np.hypot(*vel))
        to_box = self._distance_to_box(pos)
        leaving = float(pos @ vel) > 0.0
        if to_box <= s.commit_distance or leaving:
            return FASTER  # in or past the junction, or too close to stop: clear it quickly
        enter = _time_to_cover(to_box, speed, s.ev_accel, math.inf)
        crossing = 2 * s.box_half * s.ev_path_factor + s.vehicle_length
        leave = enter + crossing / max(s.ev_cross_speed, speed)
        for row in rows[1:]:
            if not row.any():
                continue  # an absent vehicle's zero row
            window = self._sv_window(row)
            if window is None or window[0] > s.horizon:
                continue
            if window[0] < leave + s.margin and window[1] > enter - s.margin:
                return SLOWER
        return FASTER

    def _distance_to_box(self, pos: np.ndarray) -> float:
        """Gap between a vehicle's front and the box, on a straight arm (negative inside)."""
        s = self.settings
        return float(np.max(np.abs(pos))) - s.box_half - s.vehicle_length / 2

    def _sv_window(self, row: np.ndarray) -> tuple[float, float] | None:
        """When the SV is in the box (start, end) in s from now, or None if it never is."""
        s = self.settings
        pos = row[:2] * s.position_scale
        vel = row[2:4] * s.velocity_scale
        speed = float(np.hypot(*vel))
        half = s.box_half + s.vehicle_length / 2 + s.vehicle_width / 2
        inside = bool(np.all(np.abs(pos) <= half))
        heading = np.array([row[5], row[4]])  # cos psi, sin psi
        if inside:
            return (0.0, (2 * half) / max(speed, s.sv_cross_speed))
        if float(pos @ heading) >= 0.0:
            return None  # outside and facing away from the centre: leaving
        distance = float(np.max(np.abs(pos))) - half
        enter = _time_to_cover(distance, speed, s.sv_accel, max(speed, s.sv_max_speed))
        return (enter, enter + 2 * half / max(speed, s.sv_cross_speed))


def _time_to_cover(distance: float, speed: float, accel: float, top: float) -> float:
    """Time to travel ``distance`` from ``speed`` speeding up at ``accel`` to ``top``, s."""
    if distance <= 0.0:
        return 0.0
    ramp = max(top - speed, 0.0) / accel  # time to reach the top speed
    ramp_distance = speed * ramp + 0.5 * accel * ramp * ramp
    if distance >= ramp_distance:
        return ramp + (distance - ramp_distance) / top
    return (-speed + math.sqrt(speed * speed + 2 * accel * distance)) / accel
