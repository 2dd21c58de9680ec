"""What netconvert decided about a generated network, read back without SUMO.

The spec fixes arms, lanes, lane width and arm length; netconvert then decides how far from
the centre each approach stops (the junction's size) and which lane connects to which. Other
simulators of the same junction (the highway-env backend) read those decisions here instead
of guessing netconvert's rules.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree


@dataclass(frozen=True)
class Connection:
    """One lane-to-lane link through the junction."""

    from_edge: str
    to_edge: str
    from_lane: int
    to_lane: int
    speed: float
    """Speed limit of the junction-internal lane, m/s (lower on tight turns)."""
    length: float
    """Length of SUMO's junction-internal lane, m."""
    major: bool = False
    """A priority link (netconvert's state "M"): a vehicle on it never has to yield."""
    index: int = -1
    """The link's index in the junction's right-of-way table (-1: not read)."""
    yields_to: frozenset[int] = frozenset()
    """Indices of the links a vehicle on this one must let go first (the junction's
    ``<request response=...>`` bits: priority road, right before left, all-way stop)."""


@dataclass(frozen=True)
class NetLayout:
    """Edge lengths and lane connections of a generated network."""

    edge_length: dict[str, float]
    """Length of every normal (not junction-internal) edge, m."""
    connections: tuple[Connection, ...]
    """Every lane link from an approach edge to an exit edge."""
    edge_speed: dict[str, float] = field(default_factory=dict)
    """Speed limit of every normal edge (its first lane's), m/s."""
    stop_radius: dict[str, float] = field(default_factory=dict)
    """Per normal edge, the distance from the junction centre (the origin) to the middle of
    its lanes' ends, m: an approach's stop line."""

    def yields_to(self) -> dict[tuple[str, str], frozenset[tuple[str, str]]]:
        """Per movement (approach edge, exit edge): the movements it must yield to.

        A movement yields to another when any of its lane links must let any of the other's
        go first; a movement absent from the junction's table yields to none.
        """
        edges = {c.index: (c.from_edge, c.to_edge) for c in self.connections}
        result: dict[tuple[str, str], set[tuple[str, str]]] = {}
        for c in self.connections:
            mine = result.setdefault((c.from_edge, c.to_edge), set())
            mine.update(edges[i] for i in c.yields_to if i in edges)
        return {k: frozenset(v) for k, v in result.items()}

    def major_movements(self) -> frozenset[tuple[str, str]]:
        """Movements (approach edge, exit edge) whose every lane link is a priority link."""
        links: dict[tuple[str, str], bool] = {}
        for c in self.connections:
            key = (c.from_edge, c.to_edge)
            links[key] = links.get(key, True) and c.major
        return frozenset(k for k, major in links.items() if major)

    def lanes_to(self) -> dict[tuple[str, str], tuple[int, ...]]:
        """Lanes of each approach edge that connect to each exit edge, ascending."""
        result: dict[tuple[str, str], set[int]] = {}
        for c in self.connections:
            result.setdefault((c.from_edge, c.to_edge), set()).add(c.from_lane)
        return {k: tuple(sorted(v)) for k, v in result.items()}


def read_layout(net_file: str | Path) -> NetLayout:
    """Read edge lengths and lane connections from a ``.net.xml`` file."""
    root = etree.parse(str(net_file)).getroot()
    lengths: dict[str, float] = {}
    radius: dict[str, float] = {}
    speeds: dict[str, float] = {}
    internal: dict[str, tuple[float, float]] = {}
    for edge in root.iterfind("edge"):
        lanes = edge.findall("lane")
        if edge.get("function") == "internal":
            for lane in lanes:
                internal[lane.get("id")] = (float(lane.get("speed")), float(lane.get("length")))
        elif lanes:
            lengths[edge.get("id")] = float(lanes[0].get("length"))
            speeds[edge.get("id")] = float(lanes[0].get("speed"))
            ends = [lane.get("shape", "").split()[-1:] for lane in lanes]
            points = [tuple(map(float, e[0].split(",")[:2])) for e in ends if e]
            if points:
                x = sum(p[0] for p in points) / len(points)
                y = sum(p[1] for p in points) / len(points)
                radius[edge.get("id")] = math.hypot(x, y)
    links = [c for c in root.iterfind("connection")
             if not c.get("from", "").startswith(":") and c.get("via") is not None]  # fmt: skip
    # (internal-to-normal links repeat the normal ones)
    index, response = _link_table(root, links)
    connections = []
    for c in links:
        speed, length = internal[c.get("via")]
        k = index.get((c.get("from"), c.get("fromLane"), c.get("via")), -1)
        bits = response.get(k, "")
        connections.append(
            Connection(
                c.get("from"),
                c.get("to"),
                int(c.get("fromLane")),
                int(c.get("toLane")),
                speed,
                length,
                c.get("state") == "M",
                k,
                # The bits run from the highest index (first) down to index 0 (last).
                frozenset(i for i, bit in enumerate(reversed(bits)) if bit == "1"),
            )
        )
    return NetLayout(lengths, tuple(connections), speeds, radius)


def _link_table(
    root: etree._Element, links: list[etree._Element]
) -> tuple[dict[tuple[str, str, str], int], dict[int, str]]:
    """The junction's link indices and their ``response`` bits.

    SUMO numbers a junction's links over its incoming lanes in ``incLanes`` order and, within
    a lane, in the order its connections are written (as sumolib's ``Node.getLinkIndex``).
    """
    for junction in root.iterfind("junction"):
        if junction.get("type") in ("internal", "dead_end"):
            continue
        by_lane: dict[str, list[etree._Element]] = {}
        for c in links:
            by_lane.setdefault(f"{c.get('from')}_{c.get('fromLane')}", []).append(c)
        index: dict[tuple[str, str, str], int] = {}
        for lane in junction.get("incLanes", "").split():
            for c in by_lane.get(lane, []):
                index[(c.get("from"), c.get("fromLane"), c.get("via"))] = len(index)
        requests = junction.iterfind("request")
        response = {int(r.get("index")): r.get("response", "") for r in requests}
        return index, response
    return {}, {}
