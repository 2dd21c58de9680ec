"""The highway backend's fast paths (sumo_acl.backends.fast_road) against highway-env's own."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sumo_acl
from sumo_acl.scenario import load_scenario


def trajectory(env: gym.Env, seed: int, n_sv: int) -> list:
    """Every observation, reward and outcome of one random-action episode, and after every
    step the backend's float64 states of every vehicle (finer than the float32 observation)."""
    obs, _ = env.reset(seed=seed, options={"n_sv": n_sv})
    backend = env.unwrapped.backend
    rng = np.random.default_rng(seed)
    out = [obs.tobytes()]
    while True:
        obs, reward, terminated, truncated, info = env.step(
            int(rng.choice(5, p=[0.15, 0.3, 0.15, 0.15, 0.25]))
        )
        out.append((obs.tobytes(), reward, info.get("outcome")))
        out.append((backend.ego_state().tobytes(), backend.sv_states().tobytes()))
        out.append([v.lane_index for v in backend.road.vehicles])
        out.append(
            [
                (getattr(v, "is_yielding", False), v.target_speed, getattr(v, "yield_timer", None))
                for v in backend.road.vehicles
            ]
        )
        if terminated or truncated:
            return out


@pytest.mark.parametrize("junction", ["default", "right_before_left"])
def test_fast_road_gives_the_same_trajectories_bit_for_bit(junction: str, tmp_path: Path) -> None:
    scenario = load_scenario()
    if junction != "default":
        from sumo_acl.netgen import JunctionSpec, generate

        folder = generate(JunctionSpec(junction_type=junction), tmp_path / junction).folder
        scenario = dataclasses.replace(
            scenario, network=dataclasses.replace(scenario.network, dir=folder)
        )
    stock = gym.make(sumo_acl.HIGHWAY_ENV_ID, scenario=scenario, fast=False)
    fast = gym.make(sumo_acl.HIGHWAY_ENV_ID, scenario=scenario, fast=True)
    try:
        from sumo_acl.backends.fast_road import FastRegulatedRoad
        from sumo_acl.backends.junction_road import JunctionRoad

        fast.reset(seed=0)
        stock.reset(seed=0)
        assert type(fast.unwrapped.backend.road) is FastRegulatedRoad
        assert type(stock.unwrapped.backend.road) is JunctionRoad
        yielded = outcomes = 0
        for seed in range(4):
            for n_sv in (3, 6):
                a = trajectory(stock, seed, n_sv)
                b = trajectory(fast, seed, n_sv)
                assert a == b, f"seed {seed}, N_sv {n_sv}: the trajectories differ"
                yielded += sum(any(y for y, _, _ in step) for step in a[4::4])
                outcomes += 1
        # The episodes exercised the regulation the fast road re-implements.
        assert yielded > 0
        assert outcomes == 8
    finally:
        stock.close()
        fast.close()


def test_neighbour_vehicles_match_highway_env_on_every_lane() -> None:
    """For every vehicle and every lane of the network (not only its own), the fast search
    finds the same leader and follower as highway-env's."""
    from highway_env.road.regulation import RegulatedRoad

    env = gym.make(sumo_acl.HIGHWAY_ENV_ID)
    try:
        backend = env.unwrapped.backend
        env.reset(seed=3, options={"n_sv": 6})
        rng = np.random.default_rng(3)
        lanes = [
            (a, b, i)
            for a, tos in backend.network.graph.items()
            for b, ls in tos.items()
            for i in range(len(ls))
        ]
        checked = found = 0
        for _ in range(12):
            env.step(int(rng.integers(5)))
            road = backend.road
            for v in road.vehicles:
                for index in lanes:
                    got = road._neighbours(v, index)
                    want = RegulatedRoad.neighbour_vehicles(road, v, index)
                    assert got == want, (index, v)
                    checked += 1
                    found += sum(x is not None for x in got)
        assert checked > 1000 and found > 100
    finally:
        env.close()


def test_lane_boxes_hold_every_point_on_the_lane() -> None:
    """on_lane_box holds every position on_lane(margin=1) accepts; box_distance never exceeds
    the lane distance it bounds."""
    from sumo_acl.backends.fast_road import box_distance, lane_box, on_lane_box

    env = gym.make(sumo_acl.HIGHWAY_ENV_ID)
    try:
        net = env.unwrapped.backend.network
        rng = np.random.default_rng(0)
        inside = 0
        for lane in net.lanes_list():
            box, centre = on_lane_box(lane), lane_box(lane)
            assert box is not None and centre is not None
            # Points around the lane, many of them on it, some just outside.
            s = rng.uniform(-lane.VEHICLE_LENGTH - 3, lane.length + lane.VEHICLE_LENGTH + 3, 400)
            lat = rng.uniform(-lane.width - 3, lane.width + 3, 400)
            for si, li in zip(s, lat, strict=True):
                p = lane.position(si, li)
                x, y = float(p[0]), float(p[1])
                if lane.on_lane(p, margin=1):
                    inside += 1
                    assert box[0] <= x <= box[1] and box[2] <= y <= box[3]
                heading = float(rng.uniform(-np.pi, np.pi))
                assert box_distance(centre, x, y) <= lane.distance_with_heading(p, heading) + 1e-9
        assert inside > 1000
    finally:
        env.close()
