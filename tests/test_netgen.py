from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import sumolib
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sumo_acl.netgen import ArmSpec, JunctionSpec, generate, load_spec, movements, network_files
from sumo_acl.typedconfig import ConfigError


def read_net(folder: Path) -> sumolib.net.Net:
    return sumolib.net.readNet(str(network_files(folder).net), withInternal=True)


def assert_all_movements(folder: Path, spec: JunctionSpec) -> None:
    net = read_net(folder)
    for m in movements(spec):
        src, dst = (net.getEdge(e) for e in m.edges)
        assert dst in src.getOutgoing(), f"{m.route_id} not connected"


def test_default_network_structure(cross4: Path) -> None:
    spec = JunctionSpec()
    net = read_net(cross4)
    centre = net.getNode("C")
    assert centre.getType() == "priority"
    # East-west is the major road: its links have right of way, the EV's south arm yields.

    def states(src: str, dst: str) -> set[str]:
        conns = net.getEdge(f"{src}_in").getOutgoing()[net.getEdge(f"{dst}_out")]
        return {c.getState() for c in conns}

    assert states("E", "W") == states("W", "E") == {"M"}
    assert all(states("S", d) == {"m"} for d in "NWE")
    assert all(states("N", d) == {"m"} for d in "SWE")
    assert not net.getTrafficLights()
    x, y = centre.getCoord()
    assert abs(x) < 1e-6 and abs(y) < 1e-6  # junction centre is the world origin
    normal_edges = [e for e in net.getEdges() if e.getFunction() != "internal"]
    assert sorted(e.getID() for e in normal_edges) == sorted(
        f"{a}_{d}" for a in "ENWS" for d in ("in", "out")
    )
    assert all(e.getLaneNumber() == spec.lanes for e in normal_edges)
    for e in normal_edges:
        for lane in e.getLanes():
            assert lane.getWidth() == pytest.approx(3.5)
            assert lane.getSpeed() == pytest.approx(13.89)
    moves = movements(spec)
    assert len(moves) == 12
    kinds = {(m.origin, m.destination): m.kind for m in moves}
    assert kinds[("S", "N")] == "straight"
    assert kinds[("S", "W")] == "left"
    assert kinds[("S", "E")] == "right"
    assert sorted(m.kind for m in moves).count("left") == 4
    assert_all_movements(cross4, spec)
    # No U-turn connections.
    for a in "ENWS":
        assert net.getEdge(f"{a}_out") not in net.getEdge(f"{a}_in").getOutgoing()


def test_lane_use_rightmost_right_leftmost_left(cross4: Path) -> None:
    net = read_net(cross4)
    lanes = net.getEdge("S_in").getLanes()
    right_targets = {c.getTo().getID() for c in lanes[0].getOutgoing()}
    left_targets = {c.getTo().getID() for c in lanes[1].getOutgoing()}
    assert "E_out" in right_targets and "W_out" not in right_targets
    assert "W_out" in left_targets and "E_out" not in left_targets


def test_committed_default_network_regenerates_byte_for_byte(repo: Path, tmp_path: Path) -> None:
    committed = repo / "networks" / "cross4"
    spec = load_spec(committed / "spec.toml")
    assert spec == JunctionSpec()
    out = generate(spec, tmp_path / "regen")
    for path in out.all():
        assert path.read_bytes() == (committed / path.name).read_bytes(), path.name


def test_libsumo_drives_every_route_to_arrival(cross4: Path) -> None:
    import libsumo

    files = network_files(cross4)
    libsumo.start(
        [
            "sumo",
            "-c",
            str(files.sumocfg),
            "--no-step-log",
            "--no-warnings",
            "--time-to-teleport",
            "-1",
            "--collision.check-junctions",
        ]
    )
    try:
        routes = libsumo.route.getIDList()
        assert len(routes) == 12
        for i, route in enumerate(routes):
            libsumo.vehicle.add(f"v_{route}", route, depart=str(8.0 * i))
        arrived: set[str] = set()
        while libsumo.simulation.getTime() < 600 and len(arrived) < 12:
            libsumo.simulationStep()
            arrived.update(libsumo.simulation.getArrivedIDList())
            assert not libsumo.simulation.getCollidingVehiclesIDList()
        assert arrived == {f"v_{r}" for r in routes}
    finally:
        libsumo.close()


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    lanes=st.integers(1, 3),
    arm_length=st.floats(30.0, 400.0),
    lane_width=st.floats(2.5, 5.0),
    speed=st.floats(3.0, 35.0),
    junction_type=st.sampled_from(["right_before_left", "priority", "allway_stop"]),
)
def test_valid_specs_build_with_every_movement(
    tmp_path_factory: pytest.TempPathFactory,
    lanes: int,
    arm_length: float,
    lane_width: float,
    speed: float,
    junction_type: str,
) -> None:
    spec = JunctionSpec(
        lanes=lanes,
        arm_length=round(arm_length, 2),
        lane_width=round(lane_width, 2),
        speed_limit=round(speed, 2),
        junction_type=junction_type,  # type: ignore[arg-type]
    )
    folder = generate(spec, tmp_path_factory.mktemp("h") / "net").folder
    net = read_net(folder)
    assert net.getNode("C").getType() == junction_type
    assert all(e.getLaneNumber() == lanes for e in net.getEdges() if e.getFunction() != "internal")
    assert_all_movements(folder, spec)


@pytest.mark.parametrize(
    "arms",
    [
        (ArmSpec("E", 0.0), ArmSpec("W", 180.0), ArmSpec("S", 270.0)),
        tuple(ArmSpec(f"A{i}", 72.0 * i) for i in range(5)),
    ],
    ids=["tee", "five"],
)
def test_arm_count_and_angles_are_data(tmp_path: Path, arms: tuple[ArmSpec, ...]) -> None:
    spec = JunctionSpec(name="custom", arms=arms)
    folder = generate(spec, tmp_path / "net").folder
    assert len(movements(spec)) == len(arms) * (len(arms) - 1)
    assert_all_movements(folder, spec)


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "sumo_acl.cli", *args], capture_output=True, text=True, check=False
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--lanes", "0"], "lanes = 0: must be >= 1"),
        (["--arm-length", "-10"], "arm_length = -10.0: must be >= 30.0"),
        (
            ["--junction-type", "roundabout_magic"],
            "junction_type = 'roundabout_magic': not allowed",
        ),
        (["--junction-type", "unregulated"], "allowed: 'right_before_left'"),
        (["--arms", "E:0:2,W"], "'W' is not name:angle or name:angle:priority"),
        (["--arms", "E:0:2,W:west"], "in 'W:west' the angle must be a number"),
        (["--arms", "E:0:2,W:400"], "arms[1].angle = 400.0: must be < 360.0"),
        (["--arms", "E:0,W:180"], "arms: 2 given; a junction needs at least 3 arms"),
    ],
)
def test_bad_spec_from_cli_is_exit_2_and_writes_nothing(
    tmp_path: Path, args: list[str], message: str
) -> None:
    out = tmp_path / "out"
    proc = run_cli("network", "generate", *args, "--out", str(out))
    assert proc.returncode == 2
    assert message in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_bad_spec_file_names_the_key(tmp_path: Path) -> None:
    spec_file = tmp_path / "spec.toml"
    spec_file.write_text("lanes = 2\nlane_widht = 3.0\n")
    proc = run_cli("network", "generate", "--spec", str(spec_file), "--out", str(tmp_path / "o"))
    assert proc.returncode == 2
    assert "lane_widht: unknown key" in proc.stderr
    assert not (tmp_path / "o").exists()


def test_unwritable_output_folder(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    proc = run_cli("network", "generate", "--out", str(blocker / "net"))
    assert proc.returncode == 2
    assert "is a file, not a folder" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_cli_generate_applies_overrides(tmp_path: Path) -> None:
    out = tmp_path / "three"
    proc = run_cli("network", "generate", "--lanes", "3", "--arm-length", "150", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    spec = load_spec(out / "spec.toml")
    assert (spec.lanes, spec.arm_length) == (3, 150.0)
    assert read_net(out).getEdge("S_in").getLaneNumber() == 3


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"arms": (ArmSpec("E", 0.0), ArmSpec("W", 180.0))}, "at least 3 arms"),
        ({"arms": (ArmSpec("E", 0.0), ArmSpec("E", 120.0), ArmSpec("S", 240.0))}, "unique"),
        ({"arms": (ArmSpec("E", 0.0), ArmSpec("X", 10.0), ArmSpec("S", 240.0))}, "closer than"),
        ({"name": "../evil"}, "name = '../evil'"),
    ],
)
def test_spec_invariants(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        JunctionSpec(**kwargs)  # type: ignore[arg-type]


def test_network_files_missing_is_clear(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="not a generated network"):
        network_files(tmp_path)


def test_arms_from_the_command_line_make_a_t_junction(tmp_path: Path) -> None:
    """``--arms "E:0:2,W:180:2,S:270:1"``: the major road E-W, the EV's S arm the minor one."""
    out = tmp_path / "tee"
    proc = run_cli("network", "generate", "--arms", "E:0:2, W:180:2, S:270", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    spec = load_spec(out / "spec.toml")
    assert [(a.name, a.angle, a.priority) for a in spec.arms] == [
        ("E", 0.0, 2), ("W", 180.0, 2), ("S", 270.0, 1),
    ]  # fmt: skip
    net = sumolib.net.readNet(str(network_files(out).net))
    assert {e.getID() for e in net.getEdges()} >= {"E_in", "W_in", "S_in"}
