"""What netconvert decided about a generated network, read back without SUMO.

The spec fixes arms, lanes, lane width and arm length; netconvert then decides how far from
the centre each approach stops (the junction's size) and which lane connects to which. Other
simulators of the same junction (the highway-env backend) read those decisions here instead
of guessing netconvert's rules.
"""

from __future__ import annotations

from dataclasses import dataclass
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


@dataclass(frozen=True)
class NetLayout:
    """Edge lengths and lane connections of a generated network."""

    edge_length: dict[str, float]
    """Length of every normal (not junction-internal) edge, m."""
    connections: tuple[Connection, ...]
    """Every lane link from an approach edge to an exit edge."""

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
    internal: dict[str, tuple[float, float]] = {}
    for edge in root.iterfind("edge"):
        lanes = edge.findall("lane")
        if edge.get("function") == "internal":
            for lane in lanes:
                internal[lane.get("id")] = (float(lane.get("speed")), float(lane.get("length")))
        elif lanes:
            lengths[edge.get("id")] = float(lanes[0].get("length"))
    connections = []
    for c in root.iterfind("connection"):
        if c.get("from", "").startswith(":") or c.get("via") is None:
            continue  # internal-to-normal links repeat the normal ones
        speed, length = internal[c.get("via")]
        connections.append(
            Connection(
                c.get("from"),
                c.get("to"),
                int(c.get("fromLane")),
                int(c.get("toLane")),
                speed,
                length,
                c.get("state") == "M",
            )
        )
    return NetLayout(lengths, tuple(connections))
