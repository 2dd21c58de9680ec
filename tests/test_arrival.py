"""The arrival row in the envs: each SV's time to its stop line, against the simulators' lanes.

The row's own arithmetic and order are in tests/test_observation.py (simulator-free, so that
mutation testing runs them).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import sumo_acl
from sumo_acl.envs.observation import arrival_row, arrival_value
from sumo_acl.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
#: Four arms at uneven angles (357, 81, 173, 270 degrees), one lane: every stop line differs.
SKEWED = REPO / "networks" / "families" / "heldout" / "heldout-002"


def _simulator_distance(backend: object, k: int) -> float | None:
    """SV k's front to its stop line from the simulator's own lane (None: on its exit arm)."""
    if hasattr(backend, "road"):  # highway-env: its lanes run src -> stop -> exit -> sink
        v = [v for v in backend._svs if v in backend.road.vehicles][k]  # type: ignore[attr-defined]
        start, end, _ = v.lane_index
        if start.endswith(":exit"):
            return None
        if not (start.endswith(":src") and end.endswith(":stop")):
            return -1.0  # in the junction
        lane = backend.road.network.get_lane(v.lane_index)  # type: ignore[attr-defined]
        return lane.length - lane.local_coordinates(v.position)[0] - v.LENGTH / 2
    import libsumo

    v = backend._svs[k]  # type: ignore[attr-defined]
    lane = libsumo.vehicle.getLaneID(v)
    if lane.startswith(":"):
        return -1.0
    if "_out" in lane:
        return None
    return libsumo.lane.getLength(lane) - libsumo.vehicle.getLanePosition(v)  # the front's


@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_each_step_the_row_is_the_simulators_distance_over_the_svs_speed(backend: str) -> None:
    """On a skewed junction, every step: each SV row's arrival value is that of the distance
    the simulator itself has the SV's front from its stop line (on SUMO its lane position; on
    highway-env its lane coordinate), at its speed; SVs in the junction 0, crossed ones 1."""
    base = load_scenario(REPO / "scenarios" / "family.toml")
    scenario = dataclasses.replace(
        base,
        network=dataclasses.replace(base.network, dir=str(SKEWED)),
        observation=dataclasses.replace(base.observation, arrival=True),
    )
    env = gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=scenario)
    seen = {"approaching": 0, "inside": 0, "crossed": 0}
    try:
        inner = env.unwrapped
        turn = inner._approach.turn
        c, s = np.cos(turn), np.sin(turn)
        for seed in range(3):
            obs, _ = env.reset(seed=seed, options={"n_sv": 6})
            for _ in range(30):
                backend_ = inner.backend
                states = backend_.sv_states()
                assert env.observation_space.contains(obs)
                world = states[:, :2] @ np.array([[c, s], [-s, c]])  # into the approach frame
                row = obs[arrival_row(scenario.observation)]
                assert np.all(row[len(states) :] == 1.0)
                for k_row in range(len(states)):
                    # The SV in this row: matched by position.
                    scaled = world / inner.junction.arm_length
                    i = int(np.argmin(np.hypot(*(scaled - obs[1 + k_row, :2]).T)))
                    d = _simulator_distance(backend_, i)
                    expected = arrival_value(d, float(states[i, 2]))
                    assert row[k_row] == pytest.approx(expected, abs=0.02), (seed, i, d)
                    kind = "crossed" if d is None else "inside" if d < 0 else "approaching"
                    seen[kind] += 1
                obs, _, terminated, truncated, _ = env.step(4 if seed else 1)
                if terminated or truncated:
                    break
        assert all(seen.values()), seen
    finally:
        env.close()
