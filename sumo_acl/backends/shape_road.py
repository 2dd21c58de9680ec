"""highway-env lanes built from SUMO's lane shapes: for junctions whose geometry is a map's.

A generated junction's highway-env road is rebuilt from its spec (straight arms, arcs through
the junction: :func:`sumo_acl.backends.highway.build_network`). An imported junction has the
map's bending roads and junction, which no spec describes; there every lane is
:class:`ShapeLane`, the polyline SUMO's network file gives it: approach and exit lanes their
own shapes, each path through the junction the chain of SUMO's internal lanes it follows. The
road's nodes and lane ids are those of the spec-built road, so the backend drives both alike.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from highway_env.road.lane import AbstractLane, LineType
from highway_env.road.road import RoadNetwork
from lxml import etree

from sumo_acl.netgen.layout import NetLayout
from sumo_acl.netgen.spec import JunctionSpec, arm_lanes, in_edge, movements, out_edge

#: Points of a shape closer than this are one, m.
POINT_TOLERANCE = 1e-3


class ShapeLane(AbstractLane):
    """A lane along a polyline (highway-env's plane), projected exactly onto its segments.

    highway-env's own ``PolyLane`` samples its curve every metre and projects in a Python loop
    over the samples; this one projects onto the segments themselves in numpy.
    """

    def __init__(
        self,
        points: np.ndarray,
        width: float,
        line_types: tuple[LineType, LineType],
        speed_limit: float,
        priority: int,
        forbidden: bool = False,
    ) -> None:
        pts = [np.asarray(points[0], dtype=float)]
        for p in np.asarray(points, dtype=float)[1:]:
            if math.dist(p, pts[-1]) > POINT_TOLERANCE:
                pts.append(p)
        if len(pts) < 2:
            raise ValueError("a shape lane needs two distinct points")
        self.points = np.array(pts)
        seg = np.diff(self.points, axis=0)
        self._seg_len = np.hypot(seg[:, 0], seg[:, 1])
        self._dir = seg / self._seg_len[:, None]
        self._s0 = np.concatenate(([0.0], np.cumsum(self._seg_len)[:-1]))
        self._heading = np.arctan2(self._dir[:, 1], self._dir[:, 0])
        self.length = float(self._seg_len.sum())
        self._segments = [
            (float(p[0]), float(p[1]), float(d[0]), float(d[1]), float(n), float(s0))
            for p, d, n, s0 in zip(
                self.points[:-1], self._dir, self._seg_len, self._s0, strict=True
            )
        ]
        self.width = width
        self.line_types = line_types
        self.forbidden = forbidden
        self.speed_limit = speed_limit
        self.priority = priority
        self.start = self.points[0]
        self.end = self.points[-1]

    def _segment(self, longitudinal: float) -> int:
        k = int(np.searchsorted(self._s0, longitudinal, side="right")) - 1
        return min(max(k, 0), len(self._s0) - 1)

    def position(self, longitudinal: float, lateral: float) -> np.ndarray:
        """The point ``longitudinal`` m along the lane, ``lateral`` m to its left."""
        k = self._segment(longitudinal)
        d = self._dir[k]
        p = self.points[k] + (longitudinal - self._s0[k]) * d
        return p + lateral * np.array([-d[1], d[0]])

    def heading_at(self, longitudinal: float) -> float:
        """The lane's heading there (its segment's)."""
        return float(self._heading[self._segment(longitudinal)])

    def width_at(self, longitudinal: float) -> float:
        """The lane's width (the same all along)."""
        return self.width

    def local_coordinates(self, position: np.ndarray) -> tuple[float, float]:
        """(longitudinal, lateral) of the lane's nearest point.

        Beyond its ends, along its first or last segment. A plain loop over the few segments:
        numpy's per-call cost is larger than the work here.
        """
        x, y = float(position[0]), float(position[1])
        segments = self._segments
        best, best_k, best_t = math.inf, 0, 0.0
        for k, (ax, ay, dx, dy, length, _) in enumerate(segments):
            rx, ry = x - ax, y - ay
            t = rx * dx + ry * dy
            c = 0.0 if t < 0.0 else (length if t > length else t)
            ox, oy = rx - c * dx, ry - c * dy
            d2 = ox * ox + oy * oy
            if d2 < best:
                best, best_k, best_t = d2, k, t
        ax, ay, dx, dy, length, s0 = segments[best_k]
        lat = dx * (y - ay) - dy * (x - ax)
        last = len(segments) - 1
        if not ((best_k == 0 and best_t < 0.0) or (best_k == last and best_t > length)):
            best_t = 0.0 if best_t < 0.0 else (length if best_t > length else best_t)
        return s0 + best_t, lat


def _points(text: str) -> list[tuple[float, float]]:
    return [(float(x), float(y)) for x, y in (p.split(",")[:2] for p in text.split())]


def _hw(points: list[tuple[float, float]]) -> np.ndarray:
    """World points -> highway-env's plane (y down)."""
    return np.array([(x, -y) for x, y in points], dtype=float)


def build_shape_network(
    spec: JunctionSpec, net_file: Path, layout: NetLayout, priority: dict[str, int]
) -> RoadNetwork:
    """The junction's highway-env road from SUMO's lane shapes (nodes as the spec-built road's).

    ``priority`` is each arm's road priority in highway-env's terms; a left turn's path gets
    one less, as on the spec-built road.
    """
    from sumo_acl.backends.highway import (
        _lane_lines,
        _node_exit,
        _node_sink,
        _node_src,
        _node_stop,
        _path_connections,
        connector_lanes,
    )

    root = etree.parse(str(net_file)).getroot()
    shapes = {lane.get("id"): _points(lane.get("shape", "")) for lane in root.iter("lane")}
    widths = {
        lane.get("id"): float(lane.get("width", spec.lane_width)) for lane in root.iter("lane")
    }
    speeds = {lane.get("id"): float(lane.get("speed")) for lane in root.iter("lane")}
    # An internal lane may lead to another (a turn that waits inside the junction).
    after: dict[str, str] = {}
    for c in root.iter("connection"):
        if c.get("from", "").startswith(":") and c.get("via"):
            after[f"{c.get('from')}_{c.get('fromLane')}"] = c.get("via")
    net = RoadNetwork()

    def add(a: str, b: str, lane_id: str, lanes: int, index: int, arm: str) -> None:
        net.add_lane(a, b, ShapeLane(
            _hw(shapes[lane_id]), widths[lane_id], _lane_lines(index, lanes), speeds[lane_id],
            priority[arm],
        ))  # fmt: skip

    for arm in spec.arms:
        lanes_in = arm_lanes(spec, arm)[0]
        for k in range(lanes_in):
            add(_node_src(arm.name), _node_stop(arm.name), f"{in_edge(arm.name)}_{k}", lanes_in,
                k, arm.name)  # fmt: skip
    kinds = {m.edges: m for m in movements(spec)}
    by_link = _path_connections(layout)
    vias = {
        (c.get("from"), c.get("to"), int(c.get("fromLane")), int(c.get("toLane"))): c.get("via")
        for c in root.iter("connection")
        if not c.get("from", "").startswith(":") and c.get("via")
    }
    none = (LineType.NONE, LineType.NONE)
    for key, _ in sorted(connector_lanes(layout).items(), key=lambda kv: (kv[0][:2], kv[1][0])):
        c, move = by_link[key], kinds[key[:2]]
        lane_id = vias[(c.from_edge, c.to_edge, c.from_lane, c.to_lane)]
        points = list(shapes[lane_id])
        while lane_id in after:  # the rest of the path through the junction
            lane_id = after[lane_id]
            points += shapes[lane_id]
        path = ShapeLane(
            _hw(points), widths[lane_id], none, c.speed,
            priority[move.origin] - (1 if move.kind == "left" else 0),
        )  # fmt: skip
        net.add_lane(_node_stop(move.origin), _node_exit(move.destination), path)
    for arm in spec.arms:
        lanes_out = arm_lanes(spec, arm)[1]
        for k in range(lanes_out):
            add(_node_exit(arm.name), _node_sink(arm.name), f"{out_edge(arm.name)}_{k}",
                lanes_out, k, arm.name)  # fmt: skip
    return net
