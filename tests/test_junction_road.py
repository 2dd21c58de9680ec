"""highway-env's junction without its gridlock (sumo_acl.backends.junction_road)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from highway_env.vehicle.controller import ControlledVehicle
from highway_env.vehicle.kinematics import Vehicle

import sumo_acl
from sumo_acl.backends.fast_road import PREDICTION_TIMES

#: Test scenes (N_sv = 6, the EV held back) in which SVs stood still until t_max: with
#: highway-env's prediction and gap (the first six), without the rule that a vehicle does not
#: yield to its follower (the next three), and without the rule for mutual leaders (the last
#: three). Found with ``scripts/studies/fidelity_audit.py gridlock`` on the code without each fix.
GRIDLOCK_SCENES = [
    4142281963, 2619864289, 4114688906, 2734756776, 3705019083, 3738533048,
    4246648469, 3184423533, 3005105722,
    2305175541, 2159715637, 4053788913,
]  # fmt: skip
#: An SV standing still this long (action periods) outside a queue behind the EV is stuck.
STUCK_PERIODS = 8
SLOWER = 3


@pytest.fixture(scope="module", params=[True, False], ids=["fast", "stock"])
def env(request: pytest.FixtureRequest) -> gym.Env:
    e = gym.make(sumo_acl.HIGHWAY_ENV_ID, fast=request.param)
    yield e
    e.close()


def queued_behind(road: object, v: object, ev: object) -> bool:
    """Whether ``v``'s chain of IDM leaders reaches the EV."""
    for _ in range(8):
        v = road.neighbour_vehicles(v)[0]  # type: ignore[attr-defined]
        if v is None:
            return False
        if v is ev:
            return True
    return False


@pytest.mark.parametrize("seed", GRIDLOCK_SCENES)
def test_svs_do_not_gridlock_while_the_ev_waits(env: gym.Env, seed: int) -> None:
    env.reset(seed=seed, options={"n_sv": 6})
    backend = env.unwrapped.backend
    still: dict[int, int] = {}
    longest = 0
    while True:
        _, _, terminated, truncated, _ = env.step(SLOWER)
        road, ev = backend.road, backend.ego
        for v in road.vehicles:
            if v is ev:
                continue
            stopped = v.speed < 0.05 and not queued_behind(road, v, ev)
            still[id(v)] = still.get(id(v), 0) + 1 if stopped else 0
            longest = max(longest, still[id(v)])
        if terminated or truncated:
            break
    assert longest < STUCK_PERIODS, f"an SV stood still for {longest} s"
    assert truncated, "the held-back EV reached the end of the episode"


def _sv_at_its_stop_line(env: gym.Env, seed: int) -> ControlledVehicle:
    """An SV moved to 1 m before the end of its approach lane, stopped, its route advanced
    there as highway-env does within half a car length of a lane's end."""
    env.reset(seed=seed, options={"n_sv": 2})
    backend = env.unwrapped.backend
    sv = backend._svs[0]
    approach = backend.network.get_lane(sv.lane_index)
    sv.position = approach.position(approach.length - 1.0, 0.0)
    sv.heading = approach.heading_at(approach.length - 1.0)
    sv.speed = 0.0
    sv.follow_road()
    assert sv.lane_index[:2] not in [r[:2] for r in sv.route], "the route kept the lane"
    return sv


def test_a_vehicle_predicts_its_path_from_where_it_is(env: gym.Env) -> None:
    sv = _sv_at_its_stop_line(env, seed=5)
    positions, _ = sv.predict_trajectory_constant_speed(PREDICTION_TIMES)
    assert max(float(np.linalg.norm(p - sv.position)) for p in positions) < 1e-9  # stopped
    sv.speed = 4.0
    positions, _ = sv.predict_trajectory_constant_speed(PREDICTION_TIMES)
    first = float(np.linalg.norm(positions[0] - sv.position))
    assert first == pytest.approx(4.0 * PREDICTION_TIMES[0], abs=0.05)
    # highway-env's own prediction lays the approach-lane distance along the rest of the
    # route: the fault this replaces.
    stock, _ = ControlledVehicle.predict_trajectory_constant_speed(sv, PREDICTION_TIMES)
    assert float(np.linalg.norm(stock[0] - sv.position)) > 20.0


def test_idm_gap_to_a_leader_on_the_exit_is_measured_along_the_path(env: gym.Env) -> None:
    sv = _sv_at_its_stop_line(env, seed=5)
    backend = env.unwrapped.backend
    other = backend._svs[1]
    path_lane, exit_lane = (backend.network.get_lane(i) for i in sv.route[:2])
    other.position = exit_lane.position(40.0, 0.0)
    other.heading = exit_lane.heading_at(40.0)
    want = 1.0 + path_lane.length + 40.0  # rest of the approach, the junction path, 40 m on
    assert sv.lane_distance_to(other) == pytest.approx(want, abs=0.2)
    # highway-env's projects the leader onto the approach lane: the fault this replaces.
    assert abs(Vehicle.lane_distance_to(sv, other) - want) > 10.0
    # On its own lane, highway-env's value.
    other.position = sv.lane.position(sv.lane.length - 30.0, 0.0)
    assert sv.lane_distance_to(other) == Vehicle.lane_distance_to(sv, other)
