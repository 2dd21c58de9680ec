"""Reference drivers that a learned EV is judged against, on the same test episodes.

``keep`` and ``faster`` press one action forever (blind drivers); ``gap`` is a rule-based
gap-acceptance driver reading only the observation, and ``gap-steady`` the same rule with its
thresholds tuned for steady traffic (it accepts shorter gaps). Each is a callable obs -> action, as
:func:`sumo_acl.evaluation.evaluate` takes.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from sumo_acl.drivers.constant import ConstantDriver
from sumo_acl.drivers.gap import STEADY_TRAFFIC, GapAcceptanceDriver, GapSettings
from sumo_acl.scenario import Scenario

#: The reference drivers by name.
DRIVERS = ("keep", "faster", "gap", "gap-steady")

__all__ = [
    "DRIVERS",
    "ConstantDriver",
    "GapAcceptanceDriver",
    "GapSettings",
    "gap_settings",
    "make_driver",
]


def gap_settings(scenario: Scenario) -> GapSettings:
    """The gap rule's settings for a scenario: its scales, vehicle size, EV limits, stop lines."""
    from sumo_acl.envs.intersection import is_family, resolve_ego_arm
    from sumo_acl.netgen import network_files

    if is_family(scenario):  # the rule reads one network's stop lines
        raise ValueError(
            f"network.dir = {scenario.network.dir}: a junction family; the gap drivers (and "
            "the reward audit) run on one network at a time: give a scenario on one member"
        )
    from sumo_acl.netgen.layout import read_layout
    from sumo_acl.netgen.spec import in_edge, load_spec

    scenario, _ = resolve_ego_arm(scenario)  # the env's arm, where the scenario's is absent
    files = network_files(scenario.network.dir)
    spec = load_spec(files.spec)
    approach = read_layout(files.net).edge_length[in_edge(scenario.network.ego_arm)]
    return GapSettings(
        box_half=spec.arm_length - approach,
        position_scale=(
            spec.arm_length
            if scenario.observation.frame == "approach"
            else scenario.observation.position_scale
        ),
        velocity_scale=scenario.observation.velocity_scale,
        ego_frame=scenario.observation.frame == "ego",
        vehicle_length=scenario.ego.length,
        vehicle_width=scenario.ego.width,
        ev_accel=scenario.ego.accel,
        sv_accel=scenario.traffic.idm.accel,
        sv_max_speed=spec.speed_limit,
    )


def make_driver(name: str, scenario: Scenario) -> Callable[[np.ndarray], int]:
    """A reference driver by name (see :data:`DRIVERS`)."""
    if name == "keep":
        return ConstantDriver(1)
    if name == "faster":
        return ConstantDriver(4)
    if name == "gap":
        return GapAcceptanceDriver(gap_settings(scenario))
    if name == "gap-steady":
        return GapAcceptanceDriver(dataclasses.replace(gap_settings(scenario), **STEADY_TRAFFIC))
    raise ValueError(f"driver {name!r}: allowed: {', '.join(DRIVERS)}")
