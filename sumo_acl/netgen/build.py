"""Junction spec -> SUMO plain XML (lxml) -> netconvert -> net, routes and sumocfg files.

Everything is built in a temporary folder beside the output folder and moved into place only
when netconvert succeeded and every movement is connected, so a failure leaves no partial files.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from sumo_acl.atomic import build_folder
from sumo_acl.netgen.layout import read_layout
from sumo_acl.netgen.spec import (
    JunctionSpec,
    Movement,
    arm_direction,
    arm_edges,
    arm_lanes,
    in_edge,
    movements,
    out_edge,
)
from sumo_acl.sumo_home import binary, subprocess_env
from sumo_acl.typedconfig import ConfigError, dumps

CENTRE_NODE = "C"
SPEC_FILE = "spec.toml"
NETCONVERT_TIMEOUT_S = 120.0


@dataclass(frozen=True)
class NetworkFiles:
    """Paths of a generated network's files."""

    folder: Path

    @property
    def spec(self) -> Path:
        """The junction spec the network was made from."""
        return self.folder / SPEC_FILE

    @property
    def nodes(self) -> Path:
        """SUMO plain XML nodes."""
        return self.folder / "junction.nod.xml"

    @property
    def edges(self) -> Path:
        """SUMO plain XML edges."""
        return self.folder / "junction.edg.xml"

    @property
    def net(self) -> Path:
        """The netconvert output."""
        return self.folder / "junction.net.xml"

    @property
    def routes(self) -> Path:
        """One route per legal movement."""
        return self.folder / "junction.rou.xml"

    @property
    def sumocfg(self) -> Path:
        """SUMO configuration tying the net and routes together."""
        return self.folder / "junction.sumocfg"

    def all(self) -> list[Path]:
        """Every file of the network."""
        return [self.spec, self.nodes, self.edges, self.net, self.routes, self.sumocfg]


def network_files(folder: str | Path) -> NetworkFiles:
    """The files of the network in ``folder``; a clear error if any is missing."""
    files = NetworkFiles(Path(folder))
    if not files.folder.is_dir():
        what = "no such folder" if not files.folder.exists() else "a file, not a network folder"
        raise FileNotFoundError(
            f"{folder}: {what}; make a network with: sumo-acl network generate --out DIR"
        )
    missing = [p.name for p in files.all() if not p.is_file()]
    if missing:
        raise FileNotFoundError(
            f"{folder}: not a generated network (missing {', '.join(missing)}); "
            "make one with: sumo-acl network generate --out DIR"
        )
    return files


#: Root element of each XML file SUMO reads at start.
_XML_ROOTS = {"net": "net", "routes": "routes", "sumocfg": "configuration"}


def check_network_files(files: NetworkFiles, spec: JunctionSpec) -> None:
    """Check the XML files SUMO will read; a clear ``ValueError`` if one is broken.

    SUMO's reader crashes the whole process (a segmentation fault, SUMO 1.28) on some broken
    networks, for example an edge without lanes, so the files are checked before SUMO sees
    them: well-formed XML with the right root, and in the network every edge of ``spec`` with
    lanes that have shapes, and the centre junction.
    """
    trees = {}
    for attr, root in _XML_ROOTS.items():
        path = getattr(files, attr)
        try:
            trees[attr] = etree.parse(str(path)).getroot()
        except etree.XMLSyntaxError as err:
            raise ValueError(f"network file {path}: not valid XML ({err})") from None
        except OSError as err:  # a folder, or unreadable
            kind = "a folder, not a file" if path.is_dir() else f"cannot read ({err})"
            raise ValueError(f"network file {path}: {kind}") from None
        if trees[attr].tag != root:
            raise ValueError(
                f"network file {path}: root element <{trees[attr].tag}>, expected <{root}>"
            )
    net = trees["net"]
    lanes = {
        e.get("id"): [lane for lane in e.iter("lane") if lane.get("shape")]
        for e in net.iter("edge")
    }
    expected = {}
    for arm in spec.arms:
        lanes_in, lanes_out = arm_lanes(spec, arm)
        expected.update({in_edge(arm.name): lanes_in, out_edge(arm.name): lanes_out})
    broken = [f"{e} ({n} lanes)" for e, n in expected.items() if n and len(lanes.get(e, [])) != n]
    if broken:
        raise ValueError(
            f"network file {files.net}: does not match {files.spec.name}: edges "
            f"{', '.join(broken)} missing or without those lanes with shapes; "
            f"{_remake(spec)}"
        )
    centre = net.find(f"junction[@id='{CENTRE_NODE}']")
    if centre is None:
        raise ValueError(f"network file {files.net}: no centre junction {CENTRE_NODE!r}")
    _check_inputs(files, trees["sumocfg"])
    _check_against_spec(files, spec, net, centre)
    # Every movement through the junction: a connection with an internal lane that exists
    # (SUMO 1.28 crashes on a route whose edges no connection joins), and its route.
    internal = {
        lane.get("id")
        for e in net.iter("edge")
        if e.get("function") == "internal"
        for lane in e.iter("lane")
    }
    vias: dict[tuple[str | None, str | None], list[str | None]] = {}
    for c in net.iter("connection"):
        vias.setdefault((c.get("from"), c.get("to")), []).append(c.get("via"))
    moves = movements(spec)
    unlinked = [m.route_id for m in moves if not any(v in internal for v in vias.get(m.edges, []))]
    if unlinked:
        raise ValueError(
            f"network file {files.net}: no connection through the junction (with its internal "
            f"lane) for the movements {', '.join(unlinked)}; {_remake(spec)}"
        )
    routes = {r.get("id"): (r.get("edges") or "").split() for r in trees["routes"].iter("route")}
    wrong = [m.route_id for m in moves if routes.get(m.route_id) != list(m.edges)]
    if wrong:
        raise ValueError(
            f"network file {files.routes}: the routes {', '.join(wrong)} are missing or not "
            f"the movements' edges; {_remake(spec)}"
        )


def _remake(spec: JunctionSpec) -> str:
    """How to make the network's files again: generate it, or import it again."""
    if spec.source is not None:
        return f"import it again ({spec.source}) with: sumo-acl network import NET --junction ID"
    return "regenerate it with: sumo-acl network generate --spec SPEC --out DIR"


#: How far a network's arm length and speed limit may be from its spec's (the files write
#: two decimals), m and m/s.
SPEC_TOLERANCE = 0.011


def _check_inputs(files: NetworkFiles, config: etree._Element) -> None:
    """The sumocfg must load this folder's net and routes: they are the files checked here."""
    for tag, path in (("net-file", files.net), ("route-files", files.routes)):
        entry = config.find(f"input/{tag}")
        value = None if entry is None else entry.get("value")
        if value != path.name:
            raise ValueError(
                f"network file {files.sumocfg}: <{tag}> is {value!r}, expected {path.name!r} "
                "(SUMO would load another network than the one checked); regenerate it with: "
                "sumo-acl network generate --spec SPEC --out DIR"
            )


def _check_against_spec(
    files: NetworkFiles, spec: JunctionSpec, net: etree._Element, centre: etree._Element
) -> None:
    """The net's junction type, arm lengths and speed limits must be its spec's.

    The envs take these from spec.toml (goals, the observation's bounds, the placement's
    speeds) while SUMO drives on the net: out of step, either would be silently wrong.
    """
    differences = []
    if centre.get("type") != spec.junction_type:
        differences.append(f"junction type {centre.get('type')!r}, spec {spec.junction_type!r}")
    if spec.source is not None:
        # An imported junction's arms are its map's roads, of their own lengths and limits:
        # the spec sums them up (the longest arm, the fastest lane), the net has them.
        _raise_differences(files, spec, differences)
        return
    for arm in spec.arms:
        end = net.find(f"junction[@id='{arm.name}']")
        try:
            if end is None:
                raise ValueError
            length = math.hypot(float(end.get("x", "")), float(end.get("y", "")))
        except ValueError:
            differences.append(f"no end junction {arm.name!r}")
            continue
        if abs(length - spec.arm_length) > SPEC_TOLERANCE:
            differences.append(f"arm {arm.name} {length:.2f} m long, spec {spec.arm_length:g} m")
    edges = set(arm_edges(spec))
    for edge in net.iter("edge"):
        if edge.get("id") not in edges:
            continue
        speeds = {lane.get("speed") for lane in edge.iter("lane")}
        for speed in speeds:
            try:
                off = abs(float(speed or "") - spec.speed_limit) > SPEC_TOLERANCE
            except ValueError:
                off = True
            if off:
                differences.append(
                    f"edge {edge.get('id')} speed {speed}, spec speed_limit {spec.speed_limit:g}"
                )
                break
    _raise_differences(files, spec, differences)


def _raise_differences(files: NetworkFiles, spec: JunctionSpec, differences: list[str]) -> None:
    """One line listing how the net differs from its spec (the first three), if it does."""
    if differences:
        more = f" and {len(differences) - 3} more" if len(differences) > 3 else ""
        raise ValueError(
            f"network file {files.net}: does not match {files.spec.name}: "
            f"{'; '.join(differences[:3])}{more}; {_remake(spec)}"
        )


class NetworkBuildError(RuntimeError):
    """netconvert failed or built a network that lacks a movement."""


def write_xml(root: etree._Element, path: Path) -> None:
    """Write an XML tree with a declaration, indented."""
    etree.ElementTree(root).write(
        str(path), pretty_print=True, xml_declaration=True, encoding="UTF-8"
    )


def _fmt(x: float) -> str:
    # Fixed precision so that regenerating gives the same bytes on every platform.
    text = f"{x:.2f}"
    return "0.00" if text == "-0.00" else text


def _plain_nodes(spec: JunctionSpec) -> etree._Element:
    root = etree.Element("nodes")
    etree.SubElement(root, "node", id=CENTRE_NODE, x="0.00", y="0.00", type=spec.junction_type)
    for arm in spec.arms:
        dx, dy = arm_direction(arm)
        etree.SubElement(
            root,
            "node",
            id=arm.name,
            x=_fmt(dx * spec.arm_length),
            y=_fmt(dy * spec.arm_length),
            type="dead_end",
        )
    return root


def _plain_edges(spec: JunctionSpec) -> etree._Element:
    root = etree.Element("edges")
    common = {"speed": f"{spec.speed_limit:.2f}", "width": f"{spec.lane_width:.2f}"}
    for arm in spec.arms:
        lanes_in, lanes_out = arm_lanes(spec, arm)
        attrs = {**common, "priority": str(arm.priority)}
        if lanes_in:
            etree.SubElement(root, "edge", id=in_edge(arm.name), **{"from": arm.name},
                             to=CENTRE_NODE, numLanes=str(lanes_in), **attrs)  # fmt: skip
        if lanes_out:
            etree.SubElement(root, "edge", id=out_edge(arm.name), **{"from": CENTRE_NODE},
                             to=arm.name, numLanes=str(lanes_out), **attrs)  # fmt: skip
    return root


#: Vehicle types the envs use. Their sizes and limits are set at run time from the scenario;
#: only what SUMO cannot change at run time is fixed here: the SVs' IDM car-following model,
#: and no driver imperfection or speed deviation, so that SUMO draws nothing at random.
VEHICLE_TYPES = {
    "sv": {
        "vClass": "passenger",
        "carFollowModel": "IDM",
        "sigma": "0",
        "speedDev": "0",
        "color": "0,0,1",
    },
    "ego": {
        "vClass": "passenger",
        "carFollowModel": "IDM",
        "sigma": "0",
        "speedDev": "0",
        "color": "1,0,0",
    },
}


def routes_xml(moves: list[Movement]) -> etree._Element:
    """The routes file: the vehicle types, and one route per movement."""
    root = etree.Element("routes")
    for type_id, attrs in VEHICLE_TYPES.items():
        etree.SubElement(root, "vType", id=type_id, **attrs)
    for m in moves:
        route = etree.SubElement(root, "route", id=m.route_id, edges=" ".join(m.edges))
        for key, value in (
            ("origin", m.origin),
            ("destination", m.destination),
            ("movement", m.kind),
        ):
            etree.SubElement(route, "param", key=key, value=value)
    return root


def sumocfg_xml(files: NetworkFiles) -> etree._Element:
    """The SUMO configuration: the net and the routes."""
    root = etree.Element("configuration")
    inputs = etree.SubElement(root, "input")
    etree.SubElement(inputs, "net-file", value=files.net.name)
    etree.SubElement(inputs, "route-files", value=files.routes.name)
    return root


_GENERATED_ON = re.compile(rb"<!-- generated on \S+ by ")


def run_netconvert(files: NetworkFiles, extra: tuple[str, ...] = ()) -> None:
    """Build ``files.net`` from the plain nodes and edges (and ``extra`` options) in place."""
    cmd = [
        str(binary("netconvert")),
        "--node-files", files.nodes.name,
        "--edge-files", files.edges.name,
        *extra,
        "--output-file", files.net.name,
        # Keep the junction centre at (0, 0): our world frame's origin.
        "--offset.disable-normalization",
        # U-turns are not legal movements here.
        "--no-turnarounds",
    ]  # fmt: skip
    try:
        proc = subprocess.run(
            cmd,
            cwd=files.folder,  # relative names keep absolute paths out of the net header
            env=subprocess_env(),
            capture_output=True,
            text=True,
            timeout=NETCONVERT_TIMEOUT_S,
            check=False,
        )
    except subprocess.TimeoutExpired:
        raise NetworkBuildError(f"netconvert took over {NETCONVERT_TIMEOUT_S} s") from None
    if proc.returncode != 0 or not files.net.is_file():
        detail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
        raise NetworkBuildError(f"netconvert failed: {' | '.join(detail)}")
    # The header carries the wall-clock time; drop it so regeneration is byte for byte.
    data = files.net.read_bytes()
    files.net.write_bytes(_GENERATED_ON.sub(b"<!-- generated by ", data, count=1))


def connected_movements(net_file: Path) -> set[tuple[str, str]]:
    """(from edge, to edge) pairs that the net connects through the junction."""
    tree = etree.parse(str(net_file))
    return {
        (c.get("from"), c.get("to"))
        for c in tree.iterfind("connection")
        if not c.get("from", "").startswith(":")
    }


#: The shortest arm edge left beside the junction netconvert builds, m: room for two cars
#: (SUMO cannot depart a vehicle on an edge shorter than it).
MIN_EDGE_M = 10.0


def check_movements(files: NetworkFiles, spec: JunctionSpec, moves: list[Movement]) -> None:
    """Raise NetworkBuildError unless the net connects every movement, on long enough edges."""
    lengths = read_layout(files.net).edge_length
    short = {e: n for e, n in lengths.items() if n < MIN_EDGE_M}
    if short:
        edge, length = min(short.items(), key=lambda item: item[1])
        if spec.source is not None:
            raise NetworkBuildError(
                f"the junction leaves edge {edge} {length:.2f} m of the map's road (at least "
                f"{MIN_EDGE_M:g} m needed)"
            )
        raise NetworkBuildError(
            f"arm_length = {spec.arm_length:g}: the junction leaves edge {edge} {length:.2f} m "
            f"of it (at least {MIN_EDGE_M:g} m needed); lengthen the arms, or give fewer arms "
            "or lanes"
        )
    connected = connected_movements(files.net)
    missing = [m.route_id for m in moves if m.edges not in connected]
    if missing:
        raise NetworkBuildError(
            f"netconvert connected no lane for movements {', '.join(missing)}; "
            "change the arm angles"
        )


def _prepare_output(out: Path) -> Path:
    """Check that ``out`` can be written and return a fresh temporary folder beside it."""
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out}: exists and is not a folder")
    parent = out.parent
    if parent.exists() and not parent.is_dir():
        raise ConfigError(f"--out {out}: {parent} is not a folder")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        return build_folder(out, "tmp")
    except OSError as err:
        raise ConfigError(f"--out {out}: cannot write there ({err.strerror})") from None


def generate(spec: JunctionSpec, out: str | Path) -> NetworkFiles:
    """Generate the network for ``spec`` into the folder ``out`` and return its files.

    Existing network files in ``out`` are replaced, each by an atomic rename; other files
    there are left alone.
    """
    out = Path(out)
    if spec.source is not None:
        raise ConfigError(
            f"spec {spec.name!r} is of an imported junction ({spec.source}): its geometry is "
            "the map's, not the spec's; import it again with: sumo-acl network import"
        )
    tmp = _prepare_output(out)
    try:
        files = NetworkFiles(tmp)
        moves = movements(spec)
        header = (
            "# Junction spec (sumo-acl). Regenerate the network beside it with:\n"
            "#   sumo-acl network generate --spec <this file> --out <this folder>\n"
        )
        files.spec.write_text(header + dumps(spec), encoding="utf-8")
        write_xml(_plain_nodes(spec), files.nodes)
        write_xml(_plain_edges(spec), files.edges)
        write_xml(routes_xml(moves), files.routes)
        write_xml(sumocfg_xml(files), files.sumocfg)
        run_netconvert(files)
        check_movements(files, spec, moves)
        if not out.exists():
            os.rename(tmp, out)  # the whole folder appears at once
            return NetworkFiles(out)
        for path in files.all():
            os.replace(path, out / path.name)
        return NetworkFiles(out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
