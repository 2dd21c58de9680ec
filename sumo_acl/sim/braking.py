"""Responsibility, measured: the SVs the EV made brake harder than their comfortable deceleration.

Every 0.1 s simulation step each backend reads every SV's acceleration as its simulator
applied it (SUMO: ``VAR_ACCELERATION``; highway-env: the IDM's ``action["acceleration"]``, but
no more braking than the speed a car has left). An SV counts once per episode, at the first
step in which it brakes harder than comfortable (below :func:`hard_braking_limit`) with the EV
near: their centres within :func:`hard_braking_radius`.

Why "near": SVs brake hard for each other too. At N_sv = 6 in steady traffic (measured
2026-12-22 on the scenario of commit d807fef, goal at the exit arm's end; 50 episodes, seeds
1000-1049), SVs braking hard per episode, SUMO / highway-env:

=============================================  ============  =================
EV                                             every SV      near the EV
=============================================  ============  =================
stops on its approach (always "slower")        5.12 / 9.26   0.00 / 0.00
always "faster"                                2.30 / 4.48   0.84 / 1.82
=============================================  ============  =================

No counterfactual episode is run: an SV braking hard near the EV for another SV counts too.
"""

from __future__ import annotations

from sumo_acl.scenario.schema import Scenario

#: Deceleration beyond the comfortable one that counts as harder, m/s^2: float noise only.
HARD_BRAKING_MARGIN = 1e-6


def hard_braking_limit(scenario: Scenario) -> float:
    """The acceleration, m/s^2, below which an SV brakes harder than comfortable."""
    return -(scenario.traffic.idm.decel + HARD_BRAKING_MARGIN)


def hard_braking_radius(scenario: Scenario, speed_limit: float) -> float:
    """Distance between the centres, m, within which the EV takes an SV's hard braking.

    An SV's stopping distance from the speed limit at its comfortable deceleration (21.4 m at
    13.89 m/s): an EV farther off leaves it room to stop comfortably.
    """
    return speed_limit * speed_limit / (2.0 * scenario.traffic.idm.decel)
