"""The highway backend's junction geometry on any generated junction, and the EV's road test."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from highway_env.road.lane import CircularLane, StraightLane
from highway_env.vehicle.kinematics import Vehicle
from tracks import load_fixed

import sumo_acl
from sumo_acl.backends.highway import build_network
from sumo_acl.backends.turn_lane import TurnLane
from sumo_acl.netgen import load_spec, network_files
from sumo_acl.netgen.layout import read_layout

REPO = Path(__file__).resolve().parents[1]
NETWORKS = [REPO / "networks" / "cross4", *sorted((REPO / "networks" / "families").glob("*/*-00*"))]


@pytest.mark.parametrize("folder", NETWORKS, ids=lambda p: p.name)
def test_every_junction_path_joins_its_approach_and_exit_lanes(folder: Path) -> None:
    """Each path starts where its approach lane ends and ends where an exit lane starts, in
    that lane's heading. Before the TurnLane the backend refused every family member (arms off
    right angles: turns that are not symmetric cannot be one circular arc)."""
    files = network_files(folder)
    net = build_network(load_spec(files.spec), read_layout(files.net))
    turns = pieces = 0
    for a, tos in net.graph.items():
        if not a.endswith(":stop"):
            continue
        ends = [lane.position(lane.length, 0) for lane in net.graph[a.replace(":stop", ":src")][a]]
        for b, lanes in tos.items():
            exits = net.graph[b][b.replace(":exit", ":sink")]
            for lane in lanes:
                start, end = lane.position(0, 0), lane.position(lane.length, 0)
                assert min(float(np.linalg.norm(start - e)) for e in ends) < 1e-9
                gap, exit_lane = min(
                    ((float(np.linalg.norm(end - x.position(0, 0))), x) for x in exits),
                    key=lambda g: g[0],
                )
                assert gap < 1e-9, (a, b, gap)
                kink = lane.heading_at(lane.length) - exit_lane.heading_at(0)
                assert abs(math.remainder(kink, math.tau)) < 1e-9, (a, b, kink)
                turns += isinstance(lane, (CircularLane, TurnLane))
                if isinstance(lane, TurnLane):
                    pieces += 1
                    assert_smooth(lane)
    assert turns > 0
    if folder.name.startswith(("default", "heldout")):
        assert pieces > 0  # their arms are off right angles: some turns are not symmetric


def assert_smooth(lane: TurnLane) -> None:
    """Position and heading continuous at the join; local_coordinates inverts position."""
    before, after = lane.join - 1e-7, lane.join + 1e-7
    assert float(np.linalg.norm(lane.position(before, 0.8) - lane.position(after, 0.8))) < 1e-5
    assert abs(math.remainder(lane.heading_at(before) - lane.heading_at(after), math.tau)) < 1e-6
    for s in np.linspace(0.0, lane.length, 23):
        for r in (-1.5, 0.0, 1.5):
            got = lane.local_coordinates(lane.position(float(s), r))
            assert np.allclose(got, (s, r), atol=1e-9), (s, r, got)


def test_a_turn_lane_refuses_pieces_that_do_not_join() -> None:
    first = StraightLane([0.0, 0.0], [10.0, 0.0])
    with pytest.raises(ValueError, match="do not join"):
        TurnLane(first, StraightLane([10.0, 1.0], [20.0, 1.0]), 3.0, (0, 0), 10.0, 0)
    with pytest.raises(ValueError, match="do not join"):
        TurnLane(first, StraightLane([10.0, 0.0], [10.0, 10.0]), 3.0, (0, 0), 10.0, 0)


Y_SPEC = """name = "y120"
lanes = 2
lane_width = 3.5
arm_length = 100.0
speed_limit = 13.89
junction_type = "priority"
[[arms]]
name = "E"
angle = 30.0
priority = 2
[[arms]]
name = "W"
angle = 150.0
priority = 2
[[arms]]
name = "S"
angle = 270.0
priority = 1
"""


def test_a_symmetric_y_junction_joins_its_lanes_and_runs_on_both_backends(tmp_path: Path) -> None:
    """Arms at 30, 150 and 270 degrees: every turn is by 60 or 120 degrees, symmetric, so each
    is one arc. Before the radius fix its paths ended metres off their exit lanes."""
    import dataclasses

    from sumo_acl.drivers import make_driver
    from sumo_acl.netgen import generate
    from sumo_acl.netgen.spec import load_spec as load

    (tmp_path / "spec.toml").write_text(Y_SPEC)
    folder = generate(load(tmp_path / "spec.toml"), tmp_path / "y").folder
    test_every_junction_path_joins_its_approach_and_exit_lanes(Path(folder))
    base = load_fixed()
    scenario = dataclasses.replace(base, network=dataclasses.replace(base.network, dir=str(folder)))
    outcomes = {}
    for env_id in (sumo_acl.SUMO_ENV_ID, sumo_acl.HIGHWAY_ENV_ID):
        env, gap = gym.make(env_id, scenario=scenario), make_driver("gap", scenario)
        try:
            got = []
            for seed in range(12):
                obs, _ = env.reset(seed=seed, options={"n_sv": 2})
                while True:
                    obs, _, terminated, truncated, info = env.step(gap(obs))
                    if terminated or truncated:
                        break
                got.append(info["outcome"])
            outcomes[env_id] = got
        finally:
            env.close()
    assert all(o == ["success"] * 12 for o in outcomes.values()), outcomes


def test_the_ev_on_its_path_is_on_the_road_where_another_path_is_closer(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A random-policy episode (seed 63, cross4) in which the EV, on its own junction path,
    is nearest another path it overlaps: highway-env's test (its nearest lane only) ends the
    episode off-road; ours also accepts the lane it follows, and the episode goes on."""
    from sumo_acl.backends.highway import EgoVehicle

    def outcome() -> str:
        env = gym.make(sumo_acl.HIGHWAY_ENV_ID)
        try:
            rng = np.random.default_rng(63)
            env.reset(seed=63, options={"n_sv": 63 % 7})
            while True:
                _, _, terminated, truncated, info = env.step(int(rng.integers(5)))
                if terminated or truncated:
                    return str(info["outcome"])
        finally:
            env.close()

    ours = outcome()
    monkeypatch.setattr(EgoVehicle, "on_road", Vehicle.on_road)
    assert outcome() == "offroad" != ours
