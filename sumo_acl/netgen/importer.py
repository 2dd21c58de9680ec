"""One junction of a real map as a network folder both envs load, with the map's geometry.

The junction's car arms (:func:`sumo_acl.netgen.real.junction_arms`) become one approach and
one exit edge each, named as on a generated network (``S_in``, ``S_out``, ...), whose shape is
the map's road followed through intermediate nodes; the junction keeps its map shape, its type,
its lane-to-lane connections and, from the edges' priority ranks, its right of way. The whole
map is turned and moved so that the junction is at the origin and the EV's approach comes from
the south, as on every generated network: a rigid motion, so every shape and distance is the
map's. Upstream of the edge at the junction, an approach keeps that edge's lane count (the
road's own may differ further out: ``source.toml`` says where).
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from sumo_acl.atomic import FolderSwap, check_out
from sumo_acl.netgen.build import (
    CENTRE_NODE,
    NetworkFiles,
    check_movements,
    check_network_files,
    network_files,
    routes_xml,
    run_netconvert,
    sumocfg_xml,
    write_xml,
)
from sumo_acl.netgen.layout import read_layout
from sumo_acl.netgen.real import (
    MIN_EGO_APPROACH,
    MIN_SV_ROOM,
    Arm,
    RealNet,
    RealNetError,
    compass_names,
    default_ego_arm,
    judge,
    read_real_net,
    sv_room,
)
from sumo_acl.netgen.spec import (
    MAX_LANES,
    ArmSpec,
    JunctionSpec,
    in_edge,
    movements,
    out_edge,
)
from sumo_acl.typedconfig import dumps

#: The file of an imported folder that says where it comes from.
SOURCE_FILE = "source.toml"
#: The plain connections file of an imported folder.
CONNECTIONS_FILE = "junction.con.xml"
#: Attribution of the map data and of the network built from it.
ATTRIBUTION = (
    "Map data (c) OpenStreetMap contributors, ODbL 1.0 (https://www.openstreetmap.org/copyright); "
    "network built with Eclipse SUMO (EPL-2.0)"
)
#: Lane widths the spec accepts, m (a map's may be outside: they are clipped, and said).
LANE_WIDTH_RANGE = (2.5, 5.0)
#: Points of a road closer than this are one, m.
POINT_TOLERANCE = 0.1


@dataclass(frozen=True)
class _Motion:
    """The rigid motion that puts the junction at the origin, the EV's arm to the south."""

    x0: float
    y0: float
    turn_deg: float

    def __call__(self, p: tuple[float, float]) -> tuple[float, float]:
        c, s = math.cos(math.radians(self.turn_deg)), math.sin(math.radians(self.turn_deg))
        dx, dy = p[0] - self.x0, p[1] - self.y0
        return c * dx - s * dy, s * dx + c * dy


def _fmt_points(points: list[tuple[float, float]]) -> str:
    return " ".join(f"{x:.2f},{y:.2f}" for x, y in points)


def _rank(priorities: list[int]) -> dict[int, int]:
    """Each map priority's rank from 1: the right of way depends only on their order."""
    return {p: k + 1 for k, p in enumerate(sorted(set(priorities)))}


def _network_name(source: Path, junction: str) -> str:
    """A network name from the map's folder or file and the junction id."""
    stem = source.parent.name if source.stem in ("osm", "net") else source.stem.split(".")[0]
    return re.sub(r"[^A-Za-z0-9_-]+", "-", f"{stem}-{junction}").strip("-")[:80]


def import_junction(
    source: str | Path,
    junction: str,
    out: str | Path,
    ego_arm: str | None = None,
    name: str | None = None,
) -> NetworkFiles:
    """Import ``junction`` of the SUMO network ``source`` into the network folder ``out``.

    ``ego_arm`` is the arm the EV starts on, by its compass name on the map (``sumo-acl
    network scan`` lists them; default: :func:`default_ego_arm`). A junction the envs cannot
    use, or an arm it lacks, is a :class:`RealNetError`; ``out`` is written whole or not at all.
    """
    source, out = Path(source), Path(out)
    check_out(out, "a network", ours=lambda folder: (folder / SOURCE_FILE).is_file())
    net = read_real_net(source)
    if junction not in net.junctions:
        raise RealNetError(
            f"{source}: no junction {junction!r}; `sumo-acl network scan {source}` lists the "
            "usable ones"
        )
    report = judge(net, junction)
    if not report.usable:
        raise RealNetError(f"{source}: junction {junction}: {report.reason}")
    arms = report.arms
    map_names = compass_names([a.angle for a in arms])
    if ego_arm is None:
        ego_arm = default_ego_arm(arms, map_names)
    if ego_arm not in map_names:
        raise RealNetError(
            f"--ego-arm {ego_arm!r}: junction {junction} has no such arm; its arms: "
            f"{', '.join(map_names)}"
        )
    ego = arms[map_names.index(ego_arm)]
    if not ego.in_edges or ego.approach < MIN_EGO_APPROACH:
        raise RealNetError(
            f"--ego-arm {ego_arm}: its approach has {ego.approach:.0f} m of road; the EV needs "
            f"{MIN_EGO_APPROACH:g} m"
        )
    room = sv_room(arms, arms.index(ego))
    if room < MIN_SV_ROOM:
        raise RealNetError(
            f"--ego-arm {ego_arm}: the other approaches have room for {room} SV placements; "
            f"at least {MIN_SV_ROOM}"
        )
    centre = net.junctions[junction]
    motion = _Motion(centre.x, centre.y, 270.0 - ego.angle)
    angles = [(a.angle + motion.turn_deg) % 360.0 for a in arms]
    angles[arms.index(ego)] = 270.0  # exactly, not by float arithmetic
    # The EV's arm is named first, so it is "S" and another arm in its sector "S2".
    k = arms.index(ego)
    order = [k] + [j for j in range(len(arms)) if j != k]
    named = compass_names([angles[j] for j in order])
    names = [named[order.index(j)] for j in range(len(arms))]
    if name is None:
        name = _network_name(source, junction)
    swap = FolderSwap(out)
    try:
        files = NetworkFiles(swap.tmp)
        spec, notes = _build(net, report.id, arms, names, angles, motion, name, source, swap.tmp)
        _write_source(swap.tmp / SOURCE_FILE, source, junction, arms, names, map_names,
                      ego_arm, motion, notes)  # fmt: skip
        check_network_files(files, spec)
        swap.commit()
    except BaseException:
        swap.discard()
        raise
    return network_files(out)


def _build(
    net: RealNet,
    junction: str,
    arms: tuple[Arm, ...],
    names: list[str],
    angles: list[float],
    motion: _Motion,
    name: str,
    source: Path,
    folder: Path,
) -> tuple[JunctionSpec, list[str]]:
    """Write the spec and plain files into ``folder`` and build the network; the notes."""
    files = NetworkFiles(folder)
    notes: list[str] = []
    rank = _rank([a.priority for a in arms])
    real = net.junctions[junction]
    nodes = etree.Element("nodes")
    centre = {"id": CENTRE_NODE, "x": "0.00", "y": "0.00", "type": real.type}
    if real.shape:
        centre["shape"] = _fmt_points([motion(p) for p in real.shape])
    etree.SubElement(nodes, "node", **centre)
    edges = etree.Element("edges")
    widths, speeds = [], []
    arm_specs = []
    for arm, arm_name, angle in zip(arms, names, angles, strict=True):
        lanes = {}
        for direction, chain in (("in", arm.in_edges), ("out", arm.out_edges)):
            if not chain:
                lanes[direction] = 0
                continue
            at_junction = net.edges[chain[-1] if direction == "in" else chain[0]]
            car = at_junction.car_lanes
            if len(car) > MAX_LANES:
                raise RealNetError(
                    f"junction {junction}: the arm to {arm.neighbour} has {len(car)} car lanes; "
                    f"at most {MAX_LANES}"
                )
            lanes[direction] = len(car)
            widths += [lane.width for lane in car]
            speeds += [lane.speed for lane in car]
            shape = [motion(p) for p in (arm.road_in if direction == "in" else arm.road_out)]
            end = f"{arm_name}_{direction}_end"
            far = shape[0] if direction == "in" else shape[-1]
            etree.SubElement(nodes, "node", id=end, x=f"{far[0]:.2f}", y=f"{far[1]:.2f}",
                             type="dead_end")  # fmt: skip
            ends = {"from": end, "to": CENTRE_NODE} if direction == "in" else {
                "from": CENTRE_NODE, "to": end}  # fmt: skip
            inner = shape[1:] if direction == "in" else shape[:-1]
            etree.SubElement(
                edges, "edge",
                id=in_edge(arm_name) if direction == "in" else out_edge(arm_name),
                **ends, numLanes=str(len(car)), speed=f"{max(lane.speed for lane in car):.2f}",
                width=f"{_clip_width(car[0].width):.2f}", priority=str(rank[arm.priority]),
                spreadType="center", shape=_fmt_points(inner),
            )  # fmt: skip
            widest = max(len(net.edges[e].car_lanes) for e in chain)
            if widest != len(car):
                notes.append(
                    f"{arm_name} {direction}: the road has up to {widest} car lanes away from the "
                    f"junction; imported with the {len(car)} it has at the junction"
                )
        arm_specs.append(ArmSpec(arm_name, round(angle, 2), rank[arm.priority],
                                 lanes_in=lanes["in"], lanes_out=lanes["out"]))  # fmt: skip
        if arm.in_edges and arm.approach < 60.0 + 5.0:
            notes.append(
                f"{arm_name} in: {arm.approach:.0f} m of road before the stop line: SVs start "
                "at most that far out"
            )
    for w in widths:
        if not LANE_WIDTH_RANGE[0] <= w <= LANE_WIDTH_RANGE[1]:
            notes.append(
                f"a lane {w:.2f} m wide on the map is imported {_clip_width(w):.2f} m wide"
            )
            break
    cons = etree.Element("connections")
    by_real = {}
    for arm, arm_name in zip(arms, names, strict=True):
        if arm.in_edges:
            by_real[arm.in_edges[-1]] = ("in", arm_name)
        if arm.out_edges:
            by_real[arm.out_edges[0]] = ("out", arm_name)
    linked = set()
    for c in net.connections:
        a, b = by_real.get(c.from_edge), by_real.get(c.to_edge)
        if not a or not b or a[0] != "in" or b[0] != "out" or a[1] == b[1]:
            continue
        from_lanes = [lane.index for lane in net.edges[c.from_edge].car_lanes]
        to_lanes = [lane.index for lane in net.edges[c.to_edge].car_lanes]
        if c.from_lane not in from_lanes or c.to_lane not in to_lanes:
            continue  # a bicycle or bus lane's link
        etree.SubElement(cons, "connection", **{"from": in_edge(a[1])}, to=out_edge(b[1]),
                         fromLane=str(from_lanes.index(c.from_lane)),
                         toLane=str(to_lanes.index(c.to_lane)))  # fmt: skip
        linked.add(f"{a[1]}_{b[1]}")
    radius = max(
        math.hypot(*motion(p)) for arm in arms for road in (arm.road_in, arm.road_out) for p in road
    )
    spec = JunctionSpec(
        name=name,
        lanes=max(max(s.lanes_in or 0, s.lanes_out or 0) for s in arm_specs),
        lane_width=round(_clip_width(sum(widths) / len(widths)), 2),
        arm_length=round(min(max(radius, 30.0), 1000.0), 2),
        speed_limit=round(max(speeds), 2),
        junction_type=real.type,  # type: ignore[arg-type]
        arms=tuple(arm_specs),
        source=f"{source.name} junction {junction}",
    )
    everything = {m.route_id for m in movements(spec)}
    absent = tuple(sorted(everything - linked))
    spec = JunctionSpec(**{**spec.__dict__, "absent_movements": absent or None})
    header = (
        "# Junction spec (sumo-acl) of an imported junction: a summary of the map's geometry\n"
        f"# in {SOURCE_FILE}, not something to generate from. Import it again with:\n"
        f"#   sumo-acl network import {source.name} --junction {junction} --out <this folder>\n"
    )
    files.spec.write_text(header + dumps(spec), encoding="utf-8")
    write_xml(nodes, files.nodes)
    write_xml(edges, files.edges)
    write_xml(cons, folder / CONNECTIONS_FILE)
    moves = movements(spec)
    write_xml(routes_xml(moves), files.routes)
    write_xml(sumocfg_xml(files), files.sumocfg)
    run_netconvert(files, ("--connection-files", CONNECTIONS_FILE))
    check_movements(files, spec, moves)
    _check_lengths(files, junction, arms, names)
    return spec, notes


#: How far an imported edge's length may fall short of its road's, m: the junction's area
#: (its road ends at the stop line, netconvert's edge where the junction shape begins).
LENGTH_TOLERANCE = 10.0


def _check_lengths(files: NetworkFiles, junction: str, arms: tuple[Arm, ...],
                   names: list[str]) -> None:  # fmt: skip
    """Refuse a built network whose edges are not as long as the map's roads.

    netconvert shortens an edge whose shape it cannot follow (a road that doubles back on
    itself, say); such a network would not be the map's junction.
    """
    built = read_layout(files.net).edge_length
    for arm, arm_name in zip(arms, names, strict=True):
        for edge, road in ((in_edge(arm_name), arm.approach), (out_edge(arm_name), arm.exit)):
            if edge in built and built[edge] < road - LENGTH_TOLERANCE:
                raise RealNetError(
                    f"junction {junction}: netconvert built {edge} {built[edge]:.0f} m long from "
                    f"{road:.0f} m of the map's road; not imported"
                )


def _clip_width(width: float) -> float:
    return min(max(width, LANE_WIDTH_RANGE[0]), LANE_WIDTH_RANGE[1])


def _write_source(
    path: Path,
    source: Path,
    junction: str,
    arms: tuple[Arm, ...],
    names: list[str],
    map_names: list[str],
    ego_arm: str,
    motion: _Motion,
    notes: list[str],
) -> None:
    """``source.toml``: the map, the junction, how it was moved, each arm's real edges."""
    digest = hashlib.sha256(source.read_bytes()).hexdigest()
    lines = [
        "# Where this imported junction comes from (sumo-acl network import).",
        f'network = "{source.name}"',
        f'sha256 = "{digest}"',
        f'junction = "{junction}"',
        f'ego_arm = "{ego_arm}"  # the EV\'s arm by its compass name on the map; named S here',
        f"origin = [{motion.x0:.2f}, {motion.y0:.2f}]  # the junction's position on the map",
        f"turn_deg = {motion.turn_deg % 360.0:.4f}  # the map turned about it so the EV's arm is S",
        f'attribution = "{ATTRIBUTION}"',
        "notes = [" + ", ".join(f'"{n}"' for n in notes) + "]",
    ]
    for arm, arm_name, map_name in zip(arms, names, map_names, strict=True):
        lines += [
            "",
            "[[arms]]",
            f'name = "{arm_name}"',
            f'map_name = "{map_name}"',
            f'neighbour = "{arm.neighbour}"',
            "in_edges = [" + ", ".join(f'"{e}"' for e in arm.in_edges) + "]",
            "out_edges = [" + ", ".join(f'"{e}"' for e in arm.out_edges) + "]",
            f"approach_m = {arm.approach:.1f}",
            f"exit_m = {arm.exit:.1f}",
        ]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
