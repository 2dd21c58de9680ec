"""The right-of-way row: the junction's yield table, read back, and the flags in the observation."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import sumolib

import sumo_acl
from sumo_acl.envs.observation import observation_shape
from sumo_acl.netgen import network_files
from sumo_acl.netgen.layout import read_layout
from sumo_acl.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
HELDOUT = REPO / "networks" / "families" / "heldout"
#: heldout-000 is a T: E-W the major road, the EV's arm S the minor one. Who must let whom go
#: first there, by the rules of the road (a minor road yields to the major road's traffic it
#: crosses or joins; the major road's left turn yields to oncoming through traffic).
T_YIELDS = {
    ("S", "W"): {("E", "W"), ("E", "S"), ("W", "E")},  # minor left: crosses both directions
    ("S", "E"): {("W", "E")},  # minor right: joins the eastbound lane
    ("E", "S"): {("W", "E")},  # major left: across the oncoming through traffic
    ("E", "W"): set(),
    ("W", "E"): set(),
    ("W", "S"): set(),
}


def _edges(move: tuple[str, str]) -> tuple[str, str]:
    return f"{move[0]}_in", f"{move[1]}_out"


def test_the_t_junctions_yield_table_is_the_rules_of_the_road() -> None:
    table = read_layout(network_files(HELDOUT / "heldout-000").net).yields_to()
    want = {_edges(m): {_edges(o) for o in others} for m, others in T_YIELDS.items()}
    assert {k: set(v) for k, v in table.items()} == want


@pytest.mark.parametrize("net", ["cross4", *(f"heldout-{k:03d}" for k in range(6))])
def test_link_indices_and_yields_agree_with_sumolib(net: str, cross4: Path) -> None:
    """Every link's index, and every pair's "must yield", as sumolib reads the same file."""
    folder = cross4 if net == "cross4" else HELDOUT / net
    path = network_files(folder).net
    layout = read_layout(path)
    sumo_net = sumolib.net.readNet(str(path))
    centre = next(n for n in sumo_net.getNodes() if n.getType() not in ("dead_end", "internal"))
    conns = {}
    for c in layout.connections:
        lane = sumo_net.getEdge(c.from_edge).getLane(c.from_lane)
        (conn,) = [
            o
            for o in lane.getOutgoing()
            if (o.getTo().getID(), o.getToLane().getIndex()) == (c.to_edge, c.to_lane)
        ]
        assert c.index == centre.getLinkIndex(conn)
        conns[c.index] = conn
    assert sorted(conns) == list(range(len(layout.connections)))
    forbidden = 0
    for c in layout.connections:
        for k, other in conns.items():
            yields = centre.forbids(other, conns[c.index])
            assert (k in c.yields_to) == yields, (net, c.index, k)
            forbidden += yields
    assert forbidden > 0  # every junction here has conflicts someone must yield in


def _scenario(traffic: str = "fixed") -> object:
    base = load_scenario(REPO / "scenarios" / "family.toml")
    return dataclasses.replace(
        base,
        network=dataclasses.replace(base.network, dir=str(HELDOUT / "heldout-000")),
        traffic=dataclasses.replace(base.traffic, mode=traffic),
    )


@pytest.mark.parametrize("traffic", ["fixed", "steady"])
@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_the_row_flags_exactly_the_svs_the_ev_must_yield_to(backend: str, traffic: str) -> None:
    """On the T, from the minor arm: every step's row against the table above, each flag in
    the column of its SV's row (those flagged first), and zeros past the SVs present."""
    scenario = _scenario(traffic)
    env = gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=scenario)
    try:
        flagged = unflagged = 0
        for seed, task in ((0, "left"), (1, "right"), (2, "left")):
            obs, _ = env.reset(seed=seed, options={"n_sv": 6, "task": task})
            for _ in range(30):
                inner = env.unwrapped.backend
                ego_move, moves = inner.movements()
                assert (ego_move.origin, ego_move.kind) == ("S", task)
                states, ego = inner.sv_states(), inner.ego_state()
                assert len(moves) == len(states)
                rule = T_YIELDS[(ego_move.origin, ego_move.destination)]
                want = [float((m.origin, m.destination) in rule) for m in moves]
                # Those the EV must yield to first, each group nearest first.
                order = sorted(
                    range(len(states)),
                    key=lambda i: (
                        -want[i],
                        math.hypot(states[i][0] - ego[0], states[i][1] - ego[1]),
                    ),
                )
                row = obs[-1]
                # heldout-000's EV arm is S, so the approach frame is the world frame scaled
                # by the arm length: each SV row is the SV the order names.
                scale = env.unwrapped.junction.arm_length
                for k, i in enumerate(order):
                    np.testing.assert_allclose(obs[1 + k, :2] * scale, states[i][:2], atol=1e-3)
                np.testing.assert_array_equal(row[: len(order)], [want[i] for i in order])
                assert not row[len(order) :].any()
                assert env.observation_space.contains(obs)
                flagged += int(sum(want))
                unflagged += len(want) - int(sum(want))
                obs, _, terminated, truncated, _ = env.step(1)
                if terminated or truncated:
                    break
        assert flagged > 0 and unflagged > 0  # both kinds of SV were seen
    finally:
        env.close()


def test_the_paper_scenario_has_no_right_of_way_row() -> None:
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    try:
        obs, _ = env.reset(seed=0, options={"n_sv": 3})
        assert obs.shape == observation_shape(load_scenario().observation) == (8, 6)
    finally:
        env.close()
