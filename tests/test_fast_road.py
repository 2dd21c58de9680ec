"""The highway backend's fast paths (sumo_acl.backends.fast_road) against highway-env's own."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from tracks import load_fixed

import sumo_acl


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


REPO = Path(__file__).resolve().parents[1]
#: A family junction with arms off right angles: some of its paths are TurnLanes.
SKEWED = REPO / "networks" / "families" / "default" / "default-000"


@pytest.mark.parametrize("junction", ["default", "right_before_left", "skewed"])
def test_fast_road_gives_the_same_trajectories_bit_for_bit(junction: str, tmp_path: Path) -> None:
    scenario = load_fixed()
    if junction == "skewed":
        scenario = dataclasses.replace(
            scenario, network=dataclasses.replace(scenario.network, dir=str(SKEWED))
        )
    elif junction != "default":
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

    env = gym.make(sumo_acl.HIGHWAY_ENV_ID, scenario=load_fixed())  # 12 steps in one episode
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


def fast_scenes(seed: int, steps: int, folder: Path | None = None) -> Iterator[Any]:
    """The fast backend after each of ``steps`` random actions (a new episode when one ends)."""
    scenario = load_fixed()
    if folder is not None:
        scenario = dataclasses.replace(
            scenario, network=dataclasses.replace(scenario.network, dir=str(folder))
        )
    env = gym.make(sumo_acl.HIGHWAY_ENV_ID, scenario=scenario)
    try:
        rng = np.random.default_rng(seed)
        env.reset(seed=seed, options={"n_sv": 6})
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(
                int(rng.choice(5, p=[0.1, 0.3, 0.1, 0.1, 0.4]))
            )
            yield env.unwrapped.backend  # type: ignore[attr-defined]
            if terminated or truncated:
                seed += 1
                env.reset(seed=seed, options={"n_sv": 6})
    finally:
        env.close()


def test_cached_projections_equal_highway_envs_for_the_current_positions() -> None:
    """Every lane's remembered projection of every vehicle equals the lane class's own
    ``local_coordinates`` at the vehicle's current position, also after a position changes in
    place (the same array, new values) and for 0.0 against -0.0."""
    from sumo_acl.backends.fast_road import PROJECTIONS_KEPT

    checked = 0
    for backend in fast_scenes(5, 20):
        lanes = backend.network.lanes_list()
        for v in backend.road.vehicles:
            for lane in lanes:
                assert "local_coordinates" in vars(lane)  # the fast road's memo is in use
                want = type(lane).local_coordinates(lane, v.position)
                assert lane.local_coordinates(v.position) == want
                checked += 1
        # In place: the memo must not answer for the old values.
        v = backend.road.vehicles[-1]
        lane = v.lane
        before = lane.local_coordinates(v.position)
        v.position += 0.5
        after = lane.local_coordinates(v.position)
        assert after == type(lane).local_coordinates(lane, v.position) and after != before
        v.position -= 0.5
    assert checked > 1000
    signed = [np.array([0.0, -0.0]), np.array([-0.0, 0.0])]
    for position in signed * 2:
        want = type(lane).local_coordinates(lane, position)
        got = lane.local_coordinates(position)
        assert [np.copysign(1.0, g) for g in got] == [np.copysign(1.0, w) for w in want]
    for k in range(3 * PROJECTIONS_KEPT):  # the memo forgets, and stays right
        position = np.array([float(k), 1.0])
        assert lane.local_coordinates(position) == type(lane).local_coordinates(lane, position)


@pytest.mark.parametrize("folder", [None, SKEWED], ids=["cross4", "skewed"])
def test_predicted_paths_equal_highway_envs_prediction(folder: Path | None) -> None:
    """The one-pass prediction equals ``predict_trajectory_constant_speed`` bit for bit for
    every vehicle in every scene, on straight, circular and (skewed junction) TurnLane paths."""
    from highway_env.road.lane import CircularLane

    from sumo_acl.backends.fast_road import PREDICTION_TIMES, predict_along_path
    from sumo_acl.backends.turn_lane import TurnLane

    kinds: set[type] = set()
    for backend in fast_scenes(7, 40, folder):
        for v in backend.road.vehicles:
            positions, headings = v.predict_trajectory_constant_speed(PREDICTION_TIMES)
            xy, heads = predict_along_path(v, PREDICTION_TIMES.tolist())
            assert np.array(positions).tobytes() == xy.tobytes()
            assert np.array(headings, dtype=float).tobytes() == np.array(heads).tobytes()
            kinds.update(type(backend.network.get_lane(index)) for index in v._path())
    assert CircularLane in kinds or TurnLane in kinds
    if folder is not None:
        assert TurnLane in kinds


def test_conflict_rectangles_and_checks_equal_highway_envs() -> None:
    """A :class:`Rectangle` pair intersects exactly when highway-env's
    ``rotated_rectangles_intersect`` says so (also touching, or a hair apart), and the fast
    conflict check of every vehicle pair (cached predictions and rectangles) equals
    ``RegulatedRoad.is_conflict_possible``."""
    from highway_env import utils
    from highway_env.road.regulation import RegulatedRoad

    from sumo_acl.backends.fast_road import EDGE_MARGIN_M, Rectangle

    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(3000):
        a = (rng.uniform(-3, 3, 2), rng.uniform(1, 8), rng.uniform(0.5, 3), rng.uniform(-4, 4))
        b = (rng.uniform(-3, 3, 2), rng.uniform(1, 8), rng.uniform(0.5, 3), rng.uniform(-4, 4))
        want = utils.rotated_rectangles_intersect(a, b)
        assert Rectangle(*a).intersects(Rectangle(*b)) == want
        hits += want
    assert 300 < hits < 2700
    # Touching and nearly touching: decided by highway-env's own test, within the margin.
    for angle in (0.0, np.pi / 2, 0.3):
        for gap in (0.0, 1e-12, -1e-12, 1e-9, 0.5 * EDGE_MARGIN_M, 2 * EDGE_MARGIN_M):
            direction = np.array([np.cos(angle), np.sin(angle)])
            a = (np.array([3.0, -2.0]), 4.0, 2.0, angle)
            b = (a[0] + (4.0 + gap) * direction, 4.0, 2.0, angle)
            want = utils.rotated_rectangles_intersect(a, b)
            assert Rectangle(*a).intersects(Rectangle(*b)) == want, (angle, gap)
    conflicts = pairs = 0
    for backend in fast_scenes(2, 40):
        road = backend.road
        road._predicted = {}  # a fresh rules check: nothing remembered from another scene
        n = len(road.vehicles)
        for i in range(n):
            for j in range(i + 1, n):
                want = bool(RegulatedRoad.is_conflict_possible(road.vehicles[i], road.vehicles[j]))
                assert road._conflicting(i, j) == want, (i, j)
                conflicts += want
                pairs += 1
        road._predicted = None
    assert pairs > 300 and conflicts > 0


def test_remembered_leaders_follow_every_move() -> None:
    """With the memos open, the leader search equals highway-env's in every scene, and after a
    vehicle moves (in place, its array's values changed) the memos are not used for it."""
    from highway_env.road.regulation import RegulatedRoad

    checked = moved = 0
    for backend in fast_scenes(4, 30):
        road = backend.road
        for step in range(2):
            road._open_memos()
            try:
                for v in road.vehicles:
                    for index in {v.lane_index, v.target_lane_index}:
                        got = road._neighbours(v, index)
                        assert got == RegulatedRoad.neighbour_vehicles(road, v, index)
                        checked += 1
            finally:
                road._open = False
            if step == 0:  # move the first SV 4 m along its heading, then ask again
                sv = road.vehicles[1] if len(road.vehicles) > 1 else road.vehicles[0]
                sv.position += 4.0 * sv.direction
                moved += 1
        sv.position -= 4.0 * sv.direction
    assert checked > 300 and moved > 10
