"""A real SUMO network read without SUMO, and which of its junctions the envs can use.

A network from a map (netconvert's OpenStreetMap import, or any ``.net.xml``) is read with
lxml: its junctions, its car edges and lanes with their shapes, and its connections. Each
unsignalized junction is described by its arms (the roads that meet there, grouped by the
node at their other end), the car lanes of each arm, and how much road there is before and
after it, followed through intermediate nodes; a junction the envs cannot use says why.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from sumo_acl.netgen.spec import MIN_ARM_SEPARATION_DEG

#: The junction types the envs drive (unsignalized, with rules SUMO checks).
USABLE_TYPES = ("priority", "right_before_left", "left_before_right", "priority_stop",
                "allway_stop")  # fmt: skip
#: The most arms an imported junction may have (the observation is built for a few arms).
MAX_ARMS = 5
#: Road before the stop line an approach is followed for, m: as a generated arm's (100 m to
#: the centre), enough for the EV's start range and the SVs' spawn range of every scenario.
APPROACH_WANTED = 100.0
#: Road after the junction an exit is followed for, m.
EXIT_WANTED = 100.0
#: The least road before the stop line on the EV's arm, m: the EV starts up to 60 m before
#: it (``ego.start_distance``), a car length more.
MIN_EGO_APPROACH = 65.0
#: The least road before the stop line on any approach an SV enters by, m: one car and gap.
MIN_APPROACH = 12.0
#: The least road after the junction on any exit, m: the goal is 25 m along the exit
#: (``ego.exit_distance``), and a car length and two steps' travel more.
MIN_EXIT = 35.0
#: A predecessor or successor edge continues an arm if it turns by at most this much, degrees.
CONTINUE_TOLERANCE_DEG = 45.0
#: Where an arm's direction is measured: this far from the junction along its road, m.
ARM_DIRECTION_AT = 20.0
#: Compass names by direction from the junction (degrees counter-clockwise from east).
COMPASS = ("E", "NE", "N", "NW", "W", "SW", "S", "SE")
#: SV placements the approaches other than the EV's must have room for: the scenarios put up
#: to 6 SVs at once, drawn at random places, which fill about 60% of the room.
MIN_SV_ROOM = 10
#: The spawn range of the scenarios, m before the stop line, and the spacing of two SVs.
SPAWN_RANGE = (5.0, 60.0)
SPAWN_SPACING = 12.0
#: A car's length, m.
CAR_LENGTH = 5.0
#: Vehicle classes whose lanes a car can drive: a map's service road open to delivery vans
#: only is a road all the same (the import opens it to every vehicle), a footway is not.
CAR_CLASSES = frozenset({"passenger", "private", "delivery", "taxi", "evehicle", "emergency",
                         "authority", "hov", "custom1", "custom2"})  # fmt: skip


class RealNetError(ValueError):
    """A network file, or a junction in it, that cannot be used; the message says why."""


@dataclass(frozen=True)
class Lane:
    """One lane of a normal edge."""

    id: str
    index: int
    speed: float
    length: float
    width: float
    shape: tuple[tuple[float, float], ...]
    car: bool
    """Whether it is a road lane a car can drive (:data:`CAR_CLASSES`)."""


@dataclass(frozen=True)
class Edge:
    """A normal (not junction-internal) edge."""

    id: str
    from_node: str
    to_node: str
    priority: int
    lanes: tuple[Lane, ...]
    shape: tuple[tuple[float, float], ...]
    """The edge's centre line (its lanes' mean where the file gives no shape)."""

    @property
    def car_lanes(self) -> tuple[Lane, ...]:
        """The lanes a car may use."""
        return tuple(lane for lane in self.lanes if lane.car)

    @property
    def length(self) -> float:
        """Length of the edge's lanes, m (SUMO's, which may differ from the shape's)."""
        return max(lane.length for lane in self.lanes)


@dataclass(frozen=True)
class Connection:
    """A lane-to-lane link through a junction."""

    from_edge: str
    to_edge: str
    from_lane: int
    to_lane: int
    via: str | None
    direction: str
    state: str


@dataclass(frozen=True)
class Junction:
    """A node of the network."""

    id: str
    type: str
    x: float
    y: float
    shape: tuple[tuple[float, float], ...]


@dataclass
class RealNet:
    """The parts of a ``.net.xml`` an import needs."""

    path: Path
    junctions: dict[str, Junction]
    edges: dict[str, Edge]
    connections: list[Connection]
    location: dict[str, str] = field(default_factory=dict)
    """The ``<location>`` element's attributes (offset, projection, boundaries)."""

    def __post_init__(self) -> None:
        self._in: dict[str, list[Edge]] = {}
        self._out: dict[str, list[Edge]] = {}
        for e in self.edges.values():
            if e.car_lanes:
                self._in.setdefault(e.to_node, []).append(e)
                self._out.setdefault(e.from_node, []).append(e)
        self._links: dict[tuple[str, str], list[Connection]] = {}
        for c in self.connections:
            self._links.setdefault((c.from_edge, c.to_edge), []).append(c)

    def incoming(self, node: str) -> list[Edge]:
        """Car edges that end at ``node``."""
        return self._in.get(node, [])

    def outgoing(self, node: str) -> list[Edge]:
        """Car edges that start at ``node``."""
        return self._out.get(node, [])

    def links(self, from_edge: str, to_edge: str) -> list[Connection]:
        """Connections from one edge to another."""
        return self._links.get((from_edge, to_edge), [])


def _points(text: str | None) -> tuple[tuple[float, float], ...]:
    if not text:
        return ()
    out = []
    for pair in text.split():
        x, y = pair.split(",")[:2]
        out.append((float(x), float(y)))
    return tuple(out)


def _allows_car(lane: etree._Element) -> bool:
    allow, disallow = lane.get("allow"), lane.get("disallow")
    if allow is not None:
        classes = set(allow.split())
        return bool(classes & CAR_CLASSES) or "all" in classes
    if disallow is not None:
        classes = set(disallow.split())
        return not classes >= CAR_CLASSES and "all" not in classes
    return True


def read_real_net(path: str | Path) -> RealNet:
    """Read a SUMO ``.net.xml``; a :class:`RealNetError` naming the file if it cannot be."""
    path = Path(path)
    if not path.is_file():
        what = "a folder, not a network file" if path.is_dir() else "no such file"
        raise RealNetError(f"{path}: {what}")
    try:
        root = etree.parse(str(path), etree.XMLParser(huge_tree=False)).getroot()
    except etree.XMLSyntaxError as err:
        raise RealNetError(f"{path}: not valid XML ({err})") from None
    except OSError as err:
        raise RealNetError(f"{path}: cannot read ({err})") from None
    if root.tag != "net":
        raise RealNetError(f"{path}: root element <{root.tag}>, expected <net> (a SUMO network)")
    try:
        junctions = {
            j.get("id"): Junction(
                j.get("id"),
                j.get("type", ""),
                float(j.get("x")),
                float(j.get("y")),
                _points(j.get("shape")),
            )
            for j in root.iter("junction")
            if j.get("type") != "internal"
        }
        edges: dict[str, Edge] = {}
        for e in root.iter("edge"):
            if e.get("function") in ("internal", "crossing", "walkingarea", "connector"):
                continue
            lanes = tuple(
                Lane(
                    lane.get("id"),
                    int(lane.get("index")),
                    float(lane.get("speed")),
                    float(lane.get("length")),
                    float(lane.get("width", 3.2)),
                    _points(lane.get("shape")),
                    _allows_car(lane),
                )
                for lane in e.iter("lane")
            )
            if not lanes:
                continue
            shape = _points(e.get("shape")) or _mean_shape(lanes)
            edges[e.get("id")] = Edge(e.get("id"), e.get("from"), e.get("to"),
                                      int(e.get("priority", -1)), lanes, shape)  # fmt: skip
        connections = [
            Connection(
                c.get("from"),
                c.get("to"),
                int(c.get("fromLane")),
                int(c.get("toLane")),
                c.get("via"),
                c.get("dir", ""),
                c.get("state", ""),
            )
            for c in root.iter("connection")
            if c.get("from") in edges and c.get("to") in edges
        ]
    except (TypeError, ValueError) as err:
        raise RealNetError(
            f"{path}: a junction, edge, lane or connection is malformed ({err})"
        ) from None
    if not junctions or not edges:
        raise RealNetError(f"{path}: no junctions or no edges: not a road network")
    location = root.find("location")
    return RealNet(path, junctions, edges, connections,
                   dict(location.attrib) if location is not None else {})  # fmt: skip


def _mean_shape(lanes: tuple[Lane, ...]) -> tuple[tuple[float, float], ...]:
    """The middle lane's shape: an edge's centre line where the file gives none."""
    return lanes[len(lanes) // 2].shape


def polyline_length(shape: tuple[tuple[float, float], ...]) -> float:
    """Length of a polyline, m."""
    return sum(math.dist(a, b) for a, b in itertools.pairwise(shape))


def point_along(shape: tuple[tuple[float, float], ...], distance: float) -> tuple[float, float]:
    """The point ``distance`` m along a polyline (its end if it is shorter)."""
    left = distance
    for a, b in itertools.pairwise(shape):
        d = math.dist(a, b)
        if d >= left and d > 0:
            t = left / d
            return a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
        left -= d
    return shape[-1]


def heading(a: tuple[float, float], b: tuple[float, float]) -> float:
    """Direction from a to b, degrees counter-clockwise from east, in [0, 360)."""
    return math.degrees(math.atan2(b[1] - a[1], b[0] - a[0])) % 360.0


#: Length over which a road's direction at one of its ends is taken, m: a map's last shape
#: segment can be a few decimetres long and point anywhere.
END_SPAN = 10.0


def start_heading(shape: tuple[tuple[float, float], ...]) -> float:
    """A road's direction where it starts, over its first :data:`END_SPAN` m."""
    return heading(shape[0], point_along(shape, END_SPAN))


def end_heading(shape: tuple[tuple[float, float], ...]) -> float:
    """A road's direction where it ends, over its last :data:`END_SPAN` m."""
    back = tuple(reversed(shape))
    return heading(point_along(back, END_SPAN), back[0])


def _turn(h_in: float, h_out: float) -> float:
    """Heading change from one direction to another, degrees, in (-180, 180]."""
    t = (h_out - h_in) % 360.0
    return t - 360.0 if t > 180.0 else t


@dataclass(frozen=True)
class Arm:
    """A road that meets the junction: its edges at the junction and the road beyond."""

    angle: float
    """Direction from the junction to the arm, degrees counter-clockwise from east."""
    neighbour: str
    """The node at the other end of the arm's edges at the junction."""
    in_edges: tuple[str, ...]
    """The approach, from far to near: the edge at the junction last (empty: one-way out)."""
    out_edges: tuple[str, ...]
    """The exit, from near to far: the edge at the junction first (empty: one-way in)."""
    lanes_in: int
    lanes_out: int
    approach: float
    """Road before the stop line followed upstream, m (up to :data:`APPROACH_WANTED`)."""
    exit: float
    """Road after the junction followed downstream, m (up to :data:`EXIT_WANTED`)."""
    priority: int
    road_in: tuple[tuple[float, float], ...] = ()
    """The approach's car centre line on the map, far end first, ending at the stop line."""
    road_out: tuple[tuple[float, float], ...] = ()
    """The exit's car centre line on the map, from the junction outwards."""


@dataclass(frozen=True)
class JunctionReport:
    """One junction as the scan sees it."""

    id: str
    type: str
    arms: tuple[Arm, ...]
    usable: bool
    reason: str | None
    """Why the envs cannot use it (None: they can)."""

    def as_dict(self) -> dict[str, object]:
        """A JSON-ready dict."""
        return {
            "id": self.id,
            "type": self.type,
            "usable": self.usable,
            "reason": self.reason,
            "arms": [
                {
                    "angle": round(a.angle, 1),
                    "neighbour": a.neighbour,
                    "in_edges": list(a.in_edges),
                    "out_edges": list(a.out_edges),
                    "lanes_in": a.lanes_in,
                    "lanes_out": a.lanes_out,
                    "approach_m": round(a.approach, 1),
                    "exit_m": round(a.exit, 1),
                    "priority": a.priority,
                }
                for a in self.arms
            ],
        }


def _follow(net: RealNet, edge: Edge, wanted: float, upstream: bool) -> list[str]:
    """The road through ``edge`` followed away from the junction, up to ``wanted`` m.

    Upstream (an approach ending with ``edge``: its predecessors, returned far to near) or
    downstream (an exit starting with it: its successors, near to far); each next edge the one
    connected to the last that continues it most nearly straight, within
    :data:`CONTINUE_TOLERANCE_DEG`, through a node not yet passed.
    """
    chain, total, seen = [edge.id], edge.length, {edge.to_node, edge.from_node}
    current = edge
    while total < wanted:
        node = current.from_node if upstream else current.to_node
        here = start_heading(current.shape) if upstream else end_heading(current.shape)
        best, best_turn = None, CONTINUE_TOLERANCE_DEG
        for other in net.incoming(node) if upstream else net.outgoing(node):
            far = other.from_node if upstream else other.to_node
            linked = (
                net.links(other.id, current.id) if upstream else net.links(current.id, other.id)
            )
            if far in seen or not linked:
                continue
            there = end_heading(other.shape) if upstream else start_heading(other.shape)
            turn = abs(_turn(there, here) if upstream else _turn(here, there))
            if turn <= best_turn:
                best, best_turn = other, turn
        if best is None:
            break
        chain.append(best.id)
        total += best.length
        seen.add(best.from_node if upstream else best.to_node)
        current = best
    return chain[::-1] if upstream else chain


#: A road is cut where it comes back towards the junction by more than this, m.
TURN_BACK = 5.0


def car_centre(edge: Edge) -> list[tuple[float, float]]:
    """The middle of an edge's car lanes: their outer lanes' shapes averaged point by point."""
    lanes = edge.car_lanes
    first, last = lanes[0].shape, lanes[-1].shape
    if len(first) == len(last):
        return [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in zip(first, last, strict=True)]
    return list(lanes[len(lanes) // 2].shape)


def arm_road(
    net: RealNet,
    edges: list[str],
    centre: tuple[float, float],
    wanted: float,
    backwards: bool = False,
) -> tuple[tuple[float, float], ...]:
    """The car centre line of a chain of edges from the junction outwards, as far as it goes.

    ``edges`` from the junction outwards (an approach's reversed, with ``backwards``: each edge
    is then walked against its direction). Cut at ``wanted`` m, at the first bend sharper than
    :data:`CONTINUE_TOLERANCE_DEG` (over :data:`END_SPAN` m each side), and where the road
    comes back towards the junction by more than :data:`TURN_BACK` m: a road beyond such a
    place is not this arm's any more, and netconvert cannot build it as one edge.
    """
    points: list[tuple[float, float]] = []
    for edge_id in edges:
        shape = car_centre(net.edges[edge_id])
        for p in reversed(shape) if backwards else shape:
            if not points or math.dist(points[-1], p) > 0.1:
                points.append(p)
    if len(points) < 2:
        return tuple(points)
    out, run, farthest = [points[0]], 0.0, math.dist(points[0], centre)
    for k in range(1, len(points)):
        a, b = out[-1], points[k]
        step = math.dist(a, b)
        if run + step >= wanted:
            t = (wanted - run) / step
            out.append((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))
            break
        if len(out) >= 2:
            # The direction arriving at a against the one leaving it.
            before = end_heading(tuple(out))
            after = start_heading((a, *points[k:]))
            if abs(_turn(before, after)) > CONTINUE_TOLERANCE_DEG:
                break
        if math.dist(b, centre) < farthest - TURN_BACK:
            break
        farthest = max(farthest, math.dist(b, centre))
        out.append(b)
        run += step
    return tuple(out)


def junction_arms(net: RealNet, node: str) -> list[Arm]:
    """The car arms of ``node``, counter-clockwise from east.

    An arm is the car edges between ``node`` and one neighbouring node, in either direction;
    its direction is measured :data:`ARM_DIRECTION_AT` m out along its road.
    """
    centre = net.junctions[node]
    by_neighbour: dict[str, dict[str, list[Edge]]] = {}
    for e in net.incoming(node):
        by_neighbour.setdefault(e.from_node, {"in": [], "out": []})["in"].append(e)
    for e in net.outgoing(node):
        by_neighbour.setdefault(e.to_node, {"in": [], "out": []})["out"].append(e)
    arms = []
    for neighbour, edges in by_neighbour.items():
        ins, outs = edges["in"], edges["out"]
        if len(ins) > 1 or len(outs) > 1:
            raise RealNetError(f"junction {node}: parallel edges to {neighbour}")
        in_chain = _follow(net, ins[0], APPROACH_WANTED, upstream=True) if ins else []
        out_chain = _follow(net, outs[0], EXIT_WANTED, upstream=False) if outs else []
        origin = (centre.x, centre.y)
        road_out = arm_road(net, out_chain, origin, EXIT_WANTED)
        road_in = tuple(reversed(arm_road(net, in_chain[::-1], origin, APPROACH_WANTED, True)))
        approach, exit_ = polyline_length(road_in), polyline_length(road_out)
        if outs:
            point = point_along(outs[0].shape, ARM_DIRECTION_AT)
        else:
            reverse = tuple(reversed(ins[0].shape))
            point = point_along(reverse, ARM_DIRECTION_AT)
        arms.append(Arm(
            angle=heading((centre.x, centre.y), point),
            neighbour=neighbour,
            in_edges=tuple(in_chain),
            out_edges=tuple(out_chain),
            lanes_in=len(ins[0].car_lanes) if ins else 0,
            lanes_out=len(outs[0].car_lanes) if outs else 0,
            approach=approach,
            exit=exit_,
            priority=max(e.priority for e in ins + outs),
            road_in=road_in,
            road_out=road_out,
        ))  # fmt: skip
    return sorted(arms, key=lambda a: a.angle)


def compass_names(angles: list[float]) -> list[str]:
    """Each direction's compass name; a second arm in a sector gets a digit (``N2``)."""
    names: list[str] = []
    for angle in angles:
        base = COMPASS[round((angle % 360.0) / 45.0) % 8]
        name, k = base, 2
        while name in names:
            name, k = f"{base}{k}", k + 1
        names.append(name)
    return names


def default_ego_arm(arms: tuple[Arm, ...], names: list[str]) -> str:
    """The minor approach: the lowest priority among approaches long enough for the EV.

    Between equals, the one that points most nearly south on the map (then the first).
    """
    candidates = [k for k, a in enumerate(arms) if a.in_edges and a.approach >= MIN_EGO_APPROACH]
    low = min(arms[k].priority for k in candidates)
    best = min(
        (k for k in candidates if arms[k].priority == low),
        key=lambda k: abs(((arms[k].angle - 270.0 + 180.0) % 360.0) - 180.0),
    )
    return names[best]


def sv_room(arms: tuple[Arm, ...], ego: int) -> int:
    """SV placements the approaches other than arm ``ego`` have room for.

    The spawn range is cut to each approach's road, places :data:`SPAWN_SPACING` apart.
    """
    room = 0
    for k, arm in enumerate(arms):
        if k == ego or not arm.in_edges:
            continue
        far = min(SPAWN_RANGE[1], arm.approach - CAR_LENGTH)
        if far >= SPAWN_RANGE[0]:
            room += arm.lanes_in * (int((far - SPAWN_RANGE[0]) // SPAWN_SPACING) + 1)
    return room


def judge(net: RealNet, node: str) -> JunctionReport:
    """Whether the envs can use ``node``, and if not, why (the first reason found)."""
    junction = net.junctions[node]
    kind = junction.type
    if kind not in USABLE_TYPES:
        why = "signalized" if kind.startswith("traffic_light") else "not a junction the envs drive"
        return JunctionReport(node, kind, (), False, f"type {kind}: {why} (usable: "
                              f"{', '.join(USABLE_TYPES)})")  # fmt: skip
    try:
        arms = tuple(junction_arms(net, node))
    except RealNetError as err:
        return JunctionReport(node, kind, (), False, str(err).split(": ", 1)[1])

    def no(reason: str) -> JunctionReport:
        return JunctionReport(node, kind, arms, False, reason)

    if not arms:
        return no("no car lanes at this node")
    if len(arms) < 3:
        return no(f"{len(arms)} car arm(s): a junction needs at least 3")
    if len(arms) > MAX_ARMS:
        return no(f"{len(arms)} car arms: at most {MAX_ARMS}")
    angles = [a.angle for a in arms]
    gaps = [b - a for a, b in itertools.pairwise(angles)] + [angles[0] + 360 - angles[-1]]
    if min(gaps) < MIN_ARM_SEPARATION_DEG:
        return no(f"arms {min(gaps):.0f} degrees apart: at least {MIN_ARM_SEPARATION_DEG:g}")
    moves = [
        c for c in net.connections
        if c.from_edge in {a.in_edges[-1] for a in arms if a.in_edges}
        and c.to_edge in {a.out_edges[0] for a in arms if a.out_edges}
        and c.direction not in ("t", "T")
    ]  # fmt: skip
    if not moves:
        return no("no car movement through it")
    if any(c.via is None for c in moves):
        return no("no junction-internal lanes (the network was built with --no-internal-links)")
    entering = [a for a in arms if a.in_edges]
    short = [a for a in entering if a.approach < MIN_APPROACH]
    if short:
        a = short[0]
        return no(f"the approach from {a.neighbour} has {a.approach:.0f} m of road: at least "
                  f"{MIN_APPROACH:g}")  # fmt: skip
    exits = [a for a in arms if a.out_edges]
    short = [a for a in exits if a.exit < MIN_EXIT]
    if short:
        a = short[0]
        return no(f"the exit to {a.neighbour} has {a.exit:.0f} m of road: at least {MIN_EXIT:g}")
    if len(entering) < 2:
        return no("one approach only: no SV would cross the EV's way")
    if not any(a.approach >= MIN_EGO_APPROACH for a in entering):
        return no(f"no approach of {MIN_EGO_APPROACH:g} m for the EV's start range")
    names = compass_names([a.angle for a in arms])
    ego = names.index(default_ego_arm(arms, names))
    room = sv_room(arms, ego)
    if room < MIN_SV_ROOM:
        return no(f"room for {room} SV placements on the approaches other than the EV's: at "
                  f"least {MIN_SV_ROOM}")  # fmt: skip
    return JunctionReport(node, kind, arms, True, None)


def scan(net: RealNet) -> list[JunctionReport]:
    """Every unsignalized-looking junction of the network (not dead ends or geometry nodes)."""
    out = []
    for node, junction in sorted(net.junctions.items()):
        if junction.type in ("dead_end", "internal"):
            continue
        degree = {e.from_node for e in net.incoming(node)} | {e.to_node for e in net.outgoing(node)}
        if len(degree) < 3 and junction.type in USABLE_TYPES:
            continue  # a bend or a change of road: not a junction
        out.append(judge(net, node))
    return out


#: netconvert's options for an OpenStreetMap file, as SUMO's OpenStreetMap import page
#: recommends: geometry nodes removed, ramps guessed, clustered nodes joined into one junction,
#: signals guessed and joined (so that a signalized junction is known as one).
OSM_OPTIONS = ("--geometry.remove", "--ramps.guess", "--junctions.join", "--tls.guess-signals",
               "--tls.discard-simple", "--tls.join", "--tls.default-type", "actuated")  # fmt: skip


def convert_osm(osm: str | Path, net: Path) -> None:
    """Build the SUMO network ``net`` from the OpenStreetMap file ``osm`` with netconvert."""
    import subprocess

    from sumo_acl.sumo_home import binary, subprocess_env

    osm = Path(osm)
    if not osm.is_file():
        raise RealNetError(f"--osm {osm}: {'a folder' if osm.is_dir() else 'no such file'}")
    cmd = [str(binary("netconvert")), "--osm-files", str(osm.resolve()), *OSM_OPTIONS,
           "--output-file", str(net)]  # fmt: skip
    try:
        proc = subprocess.run(cmd, env=subprocess_env(), capture_output=True, text=True,
                              timeout=600, check=False)  # fmt: skip
    except subprocess.TimeoutExpired:
        raise RealNetError(f"--osm {osm}: netconvert took over 600 s") from None
    if proc.returncode != 0 or not net.is_file():
        detail = " | ".join((proc.stderr or proc.stdout).strip().splitlines()[-2:])
        raise RealNetError(f"--osm {osm}: netconvert could not read it ({detail})")
