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
from sumo_acl.envs.observation import observation_shape, right_of_way_row
from sumo_acl.netgen import load_spec, network_files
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


#: The T's priority links: the major road's through and right-turn traffic.
T_MAJOR = {("E", "W"), ("W", "E"), ("W", "S")}


def test_the_t_junctions_yield_table_is_the_rules_of_the_road() -> None:
    layout = read_layout(network_files(HELDOUT / "heldout-000").net)
    want = {_edges(m): {_edges(o) for o in others} for m, others in T_YIELDS.items()}
    assert {k: set(v) for k, v in layout.yields_to().items()} == want
    assert layout.major_movements() == {_edges(m) for m in T_MAJOR}


def test_through_traffic_yields_to_the_arm_on_its_right_at_right_before_left() -> None:
    """heldout-001 is a four-arm right-before-left junction (arms S, E, N, W counter-clockwise):
    each arm's straight movement lets every movement from the arm on its right go first."""
    folder = HELDOUT / "heldout-001"
    assert load_spec(network_files(folder).spec).junction_type == "right_before_left"
    table = read_layout(network_files(folder).net).yields_to()
    on_right = {"S": "E", "E": "N", "N": "W", "W": "S"}
    across = {"S": "N", "N": "S", "E": "W", "W": "E"}
    for arm, right in on_right.items():
        from_right = {m for m in table if m[0] == f"{right}_in"}
        assert len(from_right) == 3
        assert table[(f"{arm}_in", f"{across[arm]}_out")] == from_right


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


def _value(move: tuple[str, str], rule: set[tuple[str, str]]) -> float:
    """The row's value for an SV on ``move`` still to cross, by the T's tables above."""
    if move not in rule:
        return 0.0
    return 1.0 if move in T_MAJOR else 0.5


def _on_arm(spec: object, state: np.ndarray) -> tuple[str, str] | None:
    """(arm, "in" or "out") of a vehicle plainly on an arm, 20 m or more from the centre,
    heading along it; None within 20 m of the centre (perhaps in the junction)."""
    x, y, _, psi = state
    for arm in spec.arms:  # type: ignore[attr-defined]
        dx, dy = math.cos(math.radians(arm.angle)), math.sin(math.radians(arm.angle))
        along, across = x * dx + y * dy, abs(x * dy - y * dx)
        if along > 20.0 and across < 10.0:
            heading = math.cos(psi) * dx + math.sin(psi) * dy
            if abs(heading) > 0.9:
                return arm.name, "out" if heading > 0 else "in"
    return None


@pytest.mark.parametrize("traffic", ["fixed", "steady"])
@pytest.mark.parametrize("backend", ["sumo", "highway"])
def test_the_row_flags_exactly_the_svs_the_ev_must_yield_to(backend: str, traffic: str) -> None:
    """On the T, from the minor arm, every step: an SV on its approach is flagged as the table
    above says (1 on a priority link, 0.5 on one that yields too), one out on its exit arm
    never (it has crossed), nor any once the EV is out on its own; the flagged SVs' rows come
    first (1, then 0.5), each group nearest first; zeros past them."""
    scenario = _scenario(traffic)
    env = gym.make(sumo_acl.envs.ENV_IDS[backend], scenario=scenario)
    seen = {"flagged": 0, "approach, not flagged": 0, "crossed, once owed": 0, "ev out": 0}
    try:
        spec = env.unwrapped.junction
        scale = spec.arm_length  # EV arm S: the approach frame is the world frame, scaled
        for seed, task in ((0, "left"), (1, "right"), (2, "left")):
            obs, _ = env.reset(seed=seed, options={"n_sv": 6, "task": task})
            ego_move = env.unwrapped.backend.movements()[0]
            assert ego_move is not None and (ego_move.origin, ego_move.kind) == ("S", task)
            rule = T_YIELDS[(ego_move.origin, ego_move.destination)]
            for _ in range(30):
                inner = env.unwrapped.backend
                states, ego = inner.sv_states(), inner.ego_state()
                ego_now, moves = inner.movements()
                assert len(moves) == len(states)
                row, n = obs[right_of_way_row(scenario.observation)], len(states)
                assert not row[n:].any()
                assert env.observation_space.contains(obs)
                # Each SV row is one of the SVs: match them by position.
                rows = [
                    int(np.argmin(np.hypot(*(states[:, :2] - obs[1 + k, :2] * scale).T)))
                    for k in range(n)
                ]
                assert sorted(rows) == list(range(n))
                ego_out = _on_arm(spec, ego) == (ego_move.destination, "out")
                if ego_out:
                    assert ego_now is None and not row.any()
                    seen["ev out"] += 1
                for k, i in enumerate(rows):
                    where = _on_arm(spec, states[i])
                    flag = row[k]
                    if where is not None and where[1] == "out":
                        assert moves[i] is None and flag == 0.0
                        if where[0] != "S" and any(o[1] == where[0] for o in rule):
                            seen["crossed, once owed"] += 1
                    elif where is not None and not ego_out:  # on its approach
                        m = moves[i]
                        assert m is not None and m.origin == where[0]
                        move = (m.origin, m.destination)
                        assert flag == _value(move, rule)
                        seen["flagged" if flag else "approach, not flagged"] += 1
                    else:
                        assert flag in (0.0, 0.5, 1.0)
                flags = [
                    (-row[k], math.hypot(*(states[i][:2] - ego[:2]))) for k, i in enumerate(rows)
                ]
                assert flags == sorted(flags)  # flagged first, each group nearest first
                obs, _, terminated, truncated, _ = env.step(4 if seed == 1 else 1)
                if terminated or truncated:
                    break
        assert all(seen.values()), seen  # every case was met
    finally:
        env.close()


def test_the_paper_scenario_has_no_right_of_way_row() -> None:
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    try:
        obs, _ = env.reset(seed=0, options={"n_sv": 3})
        # The vehicles, the clock, the arrival and the lanes rows: no right-of-way row.
        settings = load_scenario().observation
        assert obs.shape == observation_shape(settings) == (10, 6)
        assert not settings.right_of_way and right_of_way_row(settings) is None
    finally:
        env.close()
