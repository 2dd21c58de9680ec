"""Junctions of real maps: the scan, the import with the map's geometry, the SUMO env on them.

The maps are the OpenStreetMap-derived city networks the eclipse-sumo wheel ships
(``tools/game/bs3d/bs.net.xml``, Braunschweig, and ``tools/game/A10KW/osm.net.xml``).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from lxml import etree
from test_hostile import files_under, refused

import sumo_acl
from sumo_acl.cli import main
from sumo_acl.netgen import load_spec, network_files
from sumo_acl.netgen.importer import SOURCE_FILE, import_junction
from sumo_acl.netgen.real import (
    MIN_EGO_APPROACH,
    RealNetError,
    compass_names,
    judge,
    read_real_net,
    scan,
)
from sumo_acl.netgen.spec import ArmSpec, JunctionSpec, movements
from sumo_acl.scenario import load_scenario
from sumo_acl.sumo_home import sumo_home

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

GAME = sumo_home() / "tools" / "game"
BS = GAME / "bs3d" / "bs.net.xml"
A10 = GAME / "A10KW" / "osm.net.xml"
#: Junctions of the two maps: a 4-arm priority one, a 4-arm right-before-left one, a T with a
#: one-way arm, a signalized cluster, a node of footways only, a dead end.
CROSS, RBL, ONE_WAY = "269964106", "34814866", "276419026"
SIGNALS = "cluster_104171179_28142770_28298581_28298587"
NO_CARS, DEAD_END = "1356130726", "1234643850"


@pytest.fixture(scope="module")
def bs() -> object:
    return read_real_net(BS)


@pytest.fixture(scope="module")
def imported(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("real") / "cross"
    import_junction(BS, CROSS, out)
    return out


def _points(text: str) -> list[tuple[float, float]]:
    return [(float(x), float(y)) for x, y in (p.split(",")[:2] for p in text.split())]


def _distance_to_polyline(p: tuple[float, float], line: list[tuple[float, float]]) -> float:
    best = math.inf
    for a, b in itertools.pairwise(line):
        ax, ay, bx, by = *a, *b
        dx, dy = bx - ax, by - ay
        t = 0.0 if dx == dy == 0 else ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)
        t = min(max(t, 0.0), 1.0)
        best = min(best, math.dist(p, (ax + t * dx, ay + t * dy)))
    return best


def test_scan_finds_both_junction_types_and_says_why_not(bs: object) -> None:
    reports = {r.id: r for r in scan(bs)}  # type: ignore[arg-type]
    assert reports[CROSS].usable and reports[CROSS].type == "priority"
    assert len(reports[CROSS].arms) == 4
    assert reports[RBL].usable and reports[RBL].type == "right_before_left"
    assert not reports[SIGNALS].usable
    assert reports[SIGNALS].reason.startswith("type traffic_light: signalized")
    assert NO_CARS not in reports  # footways only: not a junction of car roads
    for r in reports.values():  # a reason exactly when unusable
        assert (r.reason is None) == r.usable
        assert all(a.approach <= 100.0 + 1e-6 and a.exit <= 100.0 + 1e-6 for a in r.arms)
    both = scan(read_real_net(A10)) + list(reports.values())
    usable = [r for r in both if r.usable]
    kinds = {(r.type, len(r.arms)) for r in usable}
    assert len(usable) >= 16
    assert {("priority", 3), ("priority", 4), ("right_before_left", 3),
            ("right_before_left", 4), ("right_before_left", 5)} <= kinds  # fmt: skip


def test_scan_cli_prints_a_table_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    assert main(["network", "scan", str(BS)]) == 0
    out = capsys.readouterr().out.splitlines()
    row = next(line for line in out if line.startswith(CROSS))
    assert "priority" in row and row.rstrip().endswith("yes")
    assert out[-1].startswith("15 of 79 junctions usable")
    assert main(["network", "scan", str(BS), "--json"]) == 0
    data = {j["id"]: j for j in json.loads(capsys.readouterr().out)}
    assert data[CROSS]["usable"] is True and len(data[CROSS]["arms"]) == 4
    assert data[SIGNALS]["reason"].startswith("type traffic_light")


def test_an_import_keeps_the_map_s_shapes_moved_rigidly(imported: Path, bs: object) -> None:
    """Every imported lane near the junction lies on the map's lane, moved back."""
    source = tomllib.loads((imported / SOURCE_FILE).read_text())
    assert source["junction"] == CROSS and "OpenStreetMap" in source["attribution"]
    assert "EPL-2.0" in source["attribution"]
    x0, y0 = source["origin"]
    c, s = math.cos(math.radians(-source["turn_deg"])), math.sin(math.radians(-source["turn_deg"]))

    def back(p: tuple[float, float]) -> tuple[float, float]:
        return (c * p[0] - s * p[1] + x0, s * p[0] + c * p[1] + y0)

    root = etree.parse(str(imported / "junction.net.xml")).getroot()
    lanes = {ln.get("id"): _points(ln.get("shape")) for ln in root.iter("lane")}
    checked = 0
    for arm in source["arms"]:
        for ours, theirs in ((f"{arm['name']}_in", arm["in_edges"][-1:]),
                             (f"{arm['name']}_out", arm["out_edges"][:1])):  # fmt: skip
            if not theirs:
                continue
            real = bs.edges[theirs[0]]  # type: ignore[attr-defined]
            for k, lane in enumerate(real.car_lanes):
                shape = lanes[f"{ours}_{k}"]
                # The part within 15 m of the junction: the map's own edge there.
                near = [p for p in shape if math.hypot(*p) < 15.0]
                for p in near:
                    assert _distance_to_polyline(back(p), list(lane.shape)) < 0.6, (ours, k, p)
                checked += len(near)
    assert checked >= 8
    spec = load_spec(imported / "spec.toml")
    assert spec.source == f"bs.net.xml junction {CROSS}"
    ego = next(a for a in spec.arms if a.name == "S")
    assert ego.angle == 270.0  # the map turned so that the EV comes from the south
    assert source["ego_arm"] in compass_names([0.0, 90.0, 180.0, 270.0, 45.0, 135.0, 225.0, 315.0])


def test_every_imported_movement_is_a_continuous_path(imported: Path) -> None:
    """Approach lane end, junction lane, exit lane start: joined within 10 cm."""
    root = etree.parse(str(imported / "junction.net.xml")).getroot()
    lanes = {ln.get("id"): _points(ln.get("shape")) for ln in root.iter("lane")}
    spec = load_spec(imported / "spec.toml")
    joined = set()
    for con in root.iter("connection"):
        via = con.get("via")
        if con.get("from").startswith(":") or via is None:
            continue
        start = lanes[f"{con.get('from')}_{con.get('fromLane')}"]
        end = lanes[f"{con.get('to')}_{con.get('toLane')}"]
        inner = lanes[via]
        # A junction lane may be split in two (an internal stop): follow it to the exit lane.
        tail = next((c.get("via") for c in root.iter("connection")
                     if c.get("from") == via.rsplit("_", 1)[0] and c.get("via")), None)  # fmt: skip
        last = lanes[tail] if tail else inner
        assert math.dist(start[-1], inner[0]) < 0.1
        assert math.dist(last[-1], end[0]) < 0.1
        joined.add(f"{con.get('from')[:-3]}_{con.get('to')[:-4]}")
    assert joined == {m.route_id for m in movements(spec)}


def test_the_sumo_env_drives_an_imported_junction_reproducibly(imported: Path) -> None:
    import dataclasses

    scenario = load_scenario()
    scenario = dataclasses.replace(
        scenario, network=dataclasses.replace(scenario.network, dir=str(imported))
    )

    def run(seed: int) -> list[np.ndarray]:
        env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=scenario)
        try:
            obs, _ = env.reset(seed=seed, options={"n_sv": 6})
            assert env.unwrapped.backend.placements[0].movement.origin == "S"
            seen = [obs]
            while True:
                obs, _, terminated, truncated, info = env.step(2)  # keep
                assert env.observation_space.contains(obs)
                seen.append(obs)
                if terminated or truncated:
                    assert info["outcome"] in ("success", "collision", "timeout")
                    return seen
        finally:
            env.close()

    first, again = run(3), run(3)
    assert len(first) == len(again)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    assert np.count_nonzero(first[0][1:7, 0]) == 6  # six SVs present


def test_one_way_arms_and_absent_movements_are_kept(tmp_path: Path, bs: object) -> None:
    out = tmp_path / "t"
    import_junction(BS, ONE_WAY, out)
    spec = load_spec(out / "spec.toml")
    report = judge(bs, ONE_WAY)  # type: ignore[arg-type]
    one_way = [a for a in report.arms if not a.in_edges or not a.out_edges]
    assert one_way, "the junction was chosen for its one-way arm"
    lanes = {(a.lanes_in, a.lanes_out) for a in spec.arms}
    assert any(0 in pair for pair in lanes)
    routes = {m.route_id for m in movements(spec)}
    assert routes and not routes & set(spec.absent_movements or ())
    for m in movements(spec):  # no movement enters by an exit-only arm or leaves by an entry
        origin = next(a for a in spec.arms if a.name == m.origin)
        destination = next(a for a in spec.arms if a.name == m.destination)
        assert origin.lanes_in != 0 and destination.lanes_out != 0


def test_a_generated_spec_can_have_lanes_per_arm_and_a_one_way_arm(tmp_path: Path) -> None:
    from sumo_acl.netgen import generate

    spec = JunctionSpec(
        name="mixed", lanes=2,
        arms=(ArmSpec("E", 0.0, 2), ArmSpec("N", 90.0, 1, lanes_in=0, lanes_out=1),
              ArmSpec("W", 180.0, 2, lanes_in=1), ArmSpec("S", 270.0, 1)),
    )  # fmt: skip
    files = generate(spec, tmp_path / "mixed")
    root = etree.parse(str(files.net)).getroot()
    counts = {e.get("id"): len(e.findall("lane")) for e in root.iter("edge")
              if not e.get("id").startswith(":")}  # fmt: skip
    assert counts == {"E_in": 2, "E_out": 2, "N_out": 1, "W_in": 1, "W_out": 2, "S_in": 2,
                      "S_out": 2}  # fmt: skip
    assert not any(m.origin == "N" for m in movements(spec))
    import dataclasses

    scenario = load_scenario()
    scenario = dataclasses.replace(
        scenario, network=dataclasses.replace(scenario.network, dir=str(files.folder))
    )
    assert _same_scene_on_both(scenario, seed=1, n_sv=3)[0].movement.origin == "S"


def _same_scene_on_both(scenario: object, seed: int, n_sv: int) -> list:  # type: ignore[type-arg]
    """Reset both backends on one scene; their placements must be the same."""
    placed = []
    for env_id in (sumo_acl.SUMO_ENV_ID, sumo_acl.HIGHWAY_ENV_ID):
        env = gym.make(env_id, scenario=scenario)
        try:
            env.reset(seed=seed, options={"n_sv": n_sv})
            placed.append(env.unwrapped.backend.placements)
            for _ in range(3):  # and it drives
                assert np.all(np.isfinite(env.step(3)[0]))
        finally:
            env.close()
    assert placed[0] == placed[1]
    return placed[0]


def _route_lengths_sumo(folder: Path) -> dict[str, float]:
    """Each movement's length on SUMO: its approach lane, junction lanes and exit lane."""
    root = etree.parse(str(folder / "junction.net.xml")).getroot()
    length = {ln.get("id"): float(ln.get("length")) for ln in root.iter("lane")}
    after = {f"{c.get('from')}_{c.get('fromLane')}": c.get("via") for c in root.iter("connection")
             if c.get("from", "").startswith(":") and c.get("via")}  # fmt: skip
    out = {}
    for c in root.iter("connection"):
        if c.get("from", "").startswith(":") or not c.get("via"):
            continue
        total, lane = length[f"{c.get('from')}_{c.get('fromLane')}"], c.get("via")
        total += length[lane]
        while lane in after:
            lane = after[lane]
            total += length[lane]
        total += length[f"{c.get('to')}_{c.get('toLane')}"]
        out[f"{c.get('from')}:{c.get('fromLane')}>{c.get('to')}:{c.get('toLane')}"] = total
    return out


def test_both_backends_build_the_imported_junction_alike(imported: Path) -> None:
    """The same route lengths within 1%, and the same scene has the same SVs on both."""
    import dataclasses

    scenario = load_scenario()
    scenario = dataclasses.replace(
        scenario, network=dataclasses.replace(scenario.network, dir=str(imported))
    )
    env = gym.make(sumo_acl.HIGHWAY_ENV_ID, scenario=scenario)
    try:
        backend = env.unwrapped.backend
        net = backend.network
        sumo_lengths = _route_lengths_sumo(imported)
        checked = 0
        for move in backend._moves:
            for lane in backend._lanes_to[move.edges]:
                route = backend._route(move, lane)
                highway = sum(net.get_lane(index).length for index in route)
                key = f"{move.edges[0]}:{lane}>{move.edges[1]}:{route[-1][2]}"
                assert highway == pytest.approx(sumo_lengths[key], rel=0.01), key
                checked += 1
        assert checked >= len(backend._moves)
    finally:
        env.close()
    for seed in range(3):
        _same_scene_on_both(scenario, seed=seed, n_sv=6)


def test_generate_refuses_an_imported_junction_in_one_line(
    imported: Path, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    refused(["network", "generate", "--spec", str(imported / "spec.toml"), "--out",
             str(tmp_path / "g")], "imported junction", capsys, tmp_path)  # fmt: skip


OSM_EMPTY = """<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6">
 <node id="1" lat="52.27" lon="10.52"/>
 <node id="2" lat="52.271" lon="10.52"/>
 <way id="10"><nd ref="1"/><nd ref="2"/><tag k="highway" v="residential"/></way>
</osm>
"""


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--junction", SIGNALS], "type traffic_light: signalized"),
        (["--junction", "nope"], "no junction 'nope'"),
        (["--junction", NO_CARS], "no car lanes at this node"),
        (["--junction", CROSS, "--ego-arm", "Q"], "--ego-arm 'Q'"),
    ],
)
def test_bad_imports_are_refused_in_one_line(
    argv: list[str], expected: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "o"
    refused(["network", "import", str(BS), *argv, "--out", str(out)], expected, capsys, tmp_path)


def test_bad_network_files_are_refused_in_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    cut = tmp_path / "cut.net.xml"
    cut.write_bytes(BS.read_bytes()[:20000])  # a truncated download
    folder = tmp_path / "work"
    folder.mkdir()
    refused(["network", "scan", str(cut)], "not valid XML", capsys, folder)
    refused(["network", "import", str(cut), "--junction", CROSS, "--out", str(folder / "o")],
            "not valid XML", capsys, folder)  # fmt: skip
    dead = ["network", "import", str(A10), "--junction", DEAD_END, "--out", str(folder / "o")]
    refused(dead, "type dead_end", capsys, folder)
    refused(["network", "scan"], "give a network file NET or --osm", capsys, folder)
    refused(["network", "scan", "--osm", str(tmp_path / "missing.osm")], "no such file", capsys,
            folder)  # fmt: skip
    osm = tmp_path / "road.osm"
    osm.write_text(OSM_EMPTY)
    refused(["network", "scan", "--osm", str(osm)], "no junction of three or more", capsys, folder)
    refused(["network", "import", "--osm", str(osm), "--junction", "7", "--out",
             str(folder / "o")], f"--osm {osm}: no junction '7'", capsys, folder)  # fmt: skip


def test_an_import_replaces_its_folder_whole_and_refuses_a_foreign_one(tmp_path: Path) -> None:
    out = tmp_path / "j"
    import_junction(BS, CROSS, out)
    (out / "stale.txt").write_text("x")
    import_junction(BS, RBL, out)
    assert not (out / "stale.txt").exists()
    assert tomllib.loads((out / SOURCE_FILE).read_text())["junction"] == RBL
    network_files(out)  # every file there
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep")
    before = files_under(foreign)
    with pytest.raises(Exception, match="holds other files"):
        import_junction(BS, CROSS, foreign)
    assert files_under(foreign) == before
    with pytest.raises(RealNetError, match="no junction"):
        import_junction(BS, "x", tmp_path / "none")
    assert not (tmp_path / "none").exists()


def test_the_ev_arm_is_long_enough_on_every_usable_junction(bs: object) -> None:
    for r in scan(bs):  # type: ignore[arg-type]
        if r.usable:
            assert max(a.approach for a in r.arms if a.in_edges) >= MIN_EGO_APPROACH


REAL = Path(__file__).resolve().parents[1] / "networks" / "real"


def test_the_committed_suite_has_both_types_and_parts_that_do_not_overlap() -> None:
    from sumo_acl.netgen.family import load_family, members

    parts = {part: members(REAL / part) for part in ("train", "heldout")}
    assert sum(len(m) for m in parts.values()) >= 16 and len(parts["heldout"]) >= 4
    seen: dict[str, str] = {}
    kinds = set()
    for part, folders in parts.items():
        assert load_family(REAL / part / "family.toml").source is not None
        for folder in folders:
            source = tomllib.loads((folder / SOURCE_FILE).read_text())
            key = f"{source['network']}:{source['junction']}"
            assert key not in seen, f"{key} in both {seen.get(key)} and {part}"
            seen[key] = part
            assert "OpenStreetMap contributors" in source["attribution"]
            spec = load_spec(folder / "spec.toml")
            kinds.add((spec.junction_type, len(spec.arms)))
    assert {t for t, _ in kinds} == {"priority", "right_before_left"}
    assert {n for _, n in kinds} >= {3, 4}


def test_a_committed_member_is_what_the_import_makes_again(tmp_path: Path) -> None:
    """Byte for byte: the suite can be rebuilt from the maps on this machine."""
    folder = sorted(p for p in (REAL / "heldout").iterdir() if p.is_dir())[0]
    source = tomllib.loads((folder / SOURCE_FILE).read_text())
    path = GAME / ("bs3d" if source["network"] == "bs.net.xml" else "A10KW") / source["network"]
    again = import_junction(path, source["junction"], tmp_path / folder.name, name=folder.name)
    for name in ("spec.toml", "junction.nod.xml", "junction.edg.xml", "junction.con.xml",
                 "junction.net.xml", "junction.rou.xml", SOURCE_FILE):  # fmt: skip
        assert (again.folder / name).read_bytes() == (folder / name).read_bytes(), name


def test_the_sumo_env_trains_on_the_real_suite_as_a_family() -> None:
    import dataclasses

    scenario = load_scenario()
    scenario = dataclasses.replace(
        scenario, network=dataclasses.replace(scenario.network, dir=str(REAL / "train"))
    )
    env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=scenario)
    try:
        names = set()
        for seed in range(4):
            _, info = env.reset(seed=seed, options={"n_sv": 4})
            names.add(info["network"])
            for _ in range(3):
                obs, *_ = env.step(3)
                assert np.all(np.isfinite(obs))
        assert len(names) >= 2  # members drawn
    finally:
        env.close()


def test_placements_on_a_short_road_stay_on_it_spaced_and_below_its_limit() -> None:
    """The cut range, the draw among free stretches after many misses, and the speed cap."""
    from sumo_acl.netgen.spec import Movement
    from sumo_acl.sim.placement import PlacementDrawer

    scenario = load_scenario()
    move = Movement("E", "W", "straight")
    lanes_to = {move.edges: (0,)}
    drawer = PlacementDrawer(scenario, lanes_to, {"E_in": 40.0}, {}, {"E_in": 8.33},
                             cut_to_road=True)  # fmt: skip
    rng = np.random.default_rng(0)
    taken: list = []  # type: ignore[type-arg]
    # 40 m of road: front bumpers between 5 m and 35 m along it; two always fit 12 m apart.
    for k in range(2):
        taken.append(drawer.draw(rng, f"sv{k}", [move], (5.0, 60.0), (4.0, 10.0), 5.0, taken))
    spacing = scenario.traffic.min_spacing
    positions = sorted(p.pos for p in taken)
    assert all(5.0 <= x <= 35.0 for x in positions) and positions[1] - positions[0] >= spacing
    assert all(p.speed <= 8.33 for p in taken)
    # One place left, 3 cm wide (22.99-23.02): found, by the draws or among the free stretches.
    two = [
        dataclasses.replace(taken[0], vehicle=f"x{k}", pos=x) for k, x in enumerate((10.99, 35.02))
    ]
    for seed in range(5):
        p = drawer.draw(np.random.default_rng(seed), "late", [move], (5.0, 60.0), 6.0, 5.0, two)
        assert 22.99 - 1e-9 <= p.pos <= 23.02 + 1e-9
    full = [dataclasses.replace(taken[0], vehicle=f"x{k}", pos=5.0 + 11.9 * k) for k in range(4)]
    with pytest.raises(RuntimeError, match="could not place"):
        drawer.draw(rng, "late", [move], (5.0, 60.0), (4.0, 10.0), 5.0, full)
    # Uncut (a generated network's), a start beyond the road begins at its far end.
    clamped = PlacementDrawer(scenario, lanes_to, {"E_in": 40.0}, {})
    p = clamped.draw(np.random.default_rng(1), "sv", [move], (50.0, 60.0), 6.0, 5.0, [])
    assert p.pos == 5.0 and p.speed == 6.0
