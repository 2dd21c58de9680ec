"""The junction spec: the data a junction network is generated from, and its movements."""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from sumo_acl.typedconfig import ConfigError, load_file, setting

#: Unsignalized SUMO node types in which vehicles yield by rule and SUMO still checks junction
#: collisions. ``unregulated`` (nobody yields, no junction collisions) and ``traffic_light``
#: are deliberately not offered.
JunctionType = Literal[
    "right_before_left", "left_before_right", "priority", "priority_stop", "allway_stop"
]

MovementKind = Literal["left", "straight", "right"]

#: A turn whose heading change is within this many degrees of zero counts as straight.
STRAIGHT_TOLERANCE_DEG = 45.0
#: Arms closer than this (degrees) would overlap at the junction.
MIN_ARM_SEPARATION_DEG = 30.0
#: The most arms a junction has: each arm widens the junction, which eats its arms from the
#: centre (12 arms of 30 m left approaches of 0.13 m, on which SUMO cannot depart a car).
MAX_ARMS = 8

_NAME = re.compile(r"[A-Za-z][A-Za-z0-9]*")
#: The most lanes an arm has in one direction.
MAX_LANES = 4
_NETWORK_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")
#: The longest network or arm name: a folder and file name, and a part of SUMO ids.
MAX_NAME = 64


@dataclass(frozen=True)
class ArmSpec:
    """One arm of the junction."""

    name: str
    """Arm id, used in edge and route ids (letters and digits, starting with a letter)."""
    angle: float = setting(ge=0.0, lt=360.0)
    """Direction from the junction centre to the arm's end, degrees counter-clockwise from east."""
    priority: int = setting(1, ge=1, le=100)
    """Road priority of the arm's edges; at a ``priority`` junction the highest pair is major."""
    lanes_in: int | None = setting(None, ge=0, le=MAX_LANES)
    """Lanes of the arm's approach (None: the junction's ``lanes``; 0: a one-way exit arm)."""
    lanes_out: int | None = setting(None, ge=0, le=MAX_LANES)
    """Lanes of the arm's exit (None: the junction's ``lanes``; 0: a one-way approach arm)."""

    def __post_init__(self) -> None:
        # fullmatch: "$" would let a final newline through
        if not _NAME.fullmatch(self.name) or len(self.name) > MAX_NAME:
            raise ConfigError(
                f"arm name {self.name!r}: must be letters and digits, starting with a letter "
                f"(at most {MAX_NAME})"
            )
        if self.lanes_in == 0 and self.lanes_out == 0:
            raise ConfigError(f"arm {self.name}: lanes_in and lanes_out are both 0 (no road)")


#: East-west is the major road, as in highway-env's intersection and the paper's scene: the EV
#: comes from the south on the minor road and must find gaps in the crossing traffic.
DEFAULT_ARMS = (
    ArmSpec("E", 0.0, priority=2),
    ArmSpec("N", 90.0),
    ArmSpec("W", 180.0, priority=2),
    ArmSpec("S", 270.0),
)


def check_network_name(name: str) -> None:
    """Raise ``ConfigError`` unless ``name`` can name a network (and its folder)."""
    if not _NETWORK_NAME.fullmatch(name):  # fullmatch: "$" would let a final newline through
        raise ConfigError(
            f"name = {name!r}: must be letters, digits, '-' or '_', starting with a letter or digit"
        )
    if len(name) > MAX_NAME:  # a folder's name; the system's limit is 255 bytes
        raise ConfigError(f"name = {name[:20]!r}...: {len(name)} characters; at most {MAX_NAME}")


@dataclass(frozen=True)
class JunctionSpec:
    """An unsignalized junction of straight arms meeting at the origin (SUMO metres)."""

    name: str = "cross4"
    """Network name (letters, digits, ``-`` and ``_``)."""
    lanes: int = setting(2, ge=1, le=MAX_LANES)
    """Lanes per direction on every arm."""
    lane_width: float = setting(3.5, ge=2.5, le=5.0)
    """Lane width, m."""
    arm_length: float = setting(100.0, ge=30.0, le=1000.0)
    """Distance from the junction centre to the arm's outer end, m."""
    speed_limit: float = setting(13.89, gt=0.0, le=40.0)
    """Speed limit on every lane, m/s."""
    junction_type: JunctionType = "priority"
    """SUMO node type of the centre junction (an unsignalized one)."""
    arms: tuple[ArmSpec, ...] = DEFAULT_ARMS
    """The arms; four at right angles by default."""
    source: str | None = None
    """Where an imported junction comes from (``sumo-acl network import``); None: generated
    from this spec. An imported network keeps its map's geometry, which the spec only sums up
    (straight arms of ``arm_length`` it has not), so it cannot be generated again from it."""
    absent_movements: tuple[str, ...] | None = None
    """Movements (route ids ``ORIGIN_DESTINATION``) the junction does not allow: an imported
    one's map has no connection for them (a banned turn). None: every arm to every other."""

    def __post_init__(self) -> None:
        check_network_name(self.name)
        if len(self.arms) < 3:
            raise ConfigError(f"arms: {len(self.arms)} given; a junction needs at least 3 arms")
        if len(self.arms) > MAX_ARMS:
            raise ConfigError(
                f"arms: {len(self.arms)} given; a junction here has at most {MAX_ARMS}"
            )
        names = [a.name for a in self.arms]
        if len(set(names)) != len(names) or "C" in names:
            raise ConfigError(f"arms: names {names} must be unique and not 'C' (the centre)")
        angles = sorted(a.angle for a in self.arms)
        gaps = [b - a for a, b in itertools.pairwise(angles)]
        gaps.append(angles[0] + 360.0 - angles[-1])
        if min(gaps) < MIN_ARM_SEPARATION_DEG:
            raise ConfigError(
                f"arms: angles {angles} are closer than {MIN_ARM_SEPARATION_DEG} degrees"
            )


@dataclass(frozen=True)
class Movement:
    """A legal way through the junction: in on one arm, out on another (no U-turns)."""

    origin: str
    destination: str
    kind: MovementKind

    @property
    def route_id(self) -> str:
        """Id of this movement's route in the routes file."""
        return f"{self.origin}_{self.destination}"

    @property
    def edges(self) -> tuple[str, str]:
        """The incoming and outgoing edge ids."""
        return in_edge(self.origin), out_edge(self.destination)


def arm_lanes(spec: JunctionSpec, arm: ArmSpec) -> tuple[int, int]:
    """Lanes of the arm's approach and exit (0: that direction has no edge)."""
    lanes_in = spec.lanes if arm.lanes_in is None else arm.lanes_in
    lanes_out = spec.lanes if arm.lanes_out is None else arm.lanes_out
    return lanes_in, lanes_out


def arm_edges(spec: JunctionSpec) -> list[str]:
    """Every edge of the network, arm by arm: the approach, then the exit, where they exist."""
    out = []
    for arm in spec.arms:
        lanes_in, lanes_out = arm_lanes(spec, arm)
        out += [in_edge(arm.name)] if lanes_in else []
        out += [out_edge(arm.name)] if lanes_out else []
    return out


def in_edge(arm: str) -> str:
    """Id of the edge driving from the arm's end towards the junction."""
    return f"{arm}_in"


def out_edge(arm: str) -> str:
    """Id of the edge driving from the junction out to the arm's end."""
    return f"{arm}_out"


def turn_angle(origin: ArmSpec, destination: ArmSpec) -> float:
    """Heading change of a movement in degrees, counter-clockwise positive, in (-180, 180]."""
    heading_in = origin.angle + 180.0  # driving from the arm's end towards the centre
    turn = (destination.angle - heading_in) % 360.0
    return turn - 360.0 if turn > 180.0 else turn


def movements(spec: JunctionSpec) -> list[Movement]:
    """Every legal movement, in arm order: from each arm to each other arm."""
    result = []
    absent = set(spec.absent_movements or ())
    for origin in spec.arms:
        if arm_lanes(spec, origin)[0] == 0:
            continue  # a one-way exit: nobody enters by it
        for destination in spec.arms:
            if destination.name == origin.name or arm_lanes(spec, destination)[1] == 0:
                continue
            if f"{origin.name}_{destination.name}" in absent:
                continue
            turn = turn_angle(origin, destination)
            kind: MovementKind
            if abs(turn) <= STRAIGHT_TOLERANCE_DEG:
                kind = "straight"
            else:
                kind = "left" if turn > 0 else "right"
            result.append(Movement(origin.name, destination.name, kind))
    return result


#: Movement kinds in the order the env's tasks take them.
KINDS: tuple[MovementKind, ...] = ("left", "straight", "right")


def arm_tasks(spec: JunctionSpec, arm: str) -> tuple[MovementKind, ...]:
    """The kinds of movement from ``arm`` on this junction, in :data:`KINDS` order.

    A T junction's stem has no straight, for example.
    """
    kinds = {m.kind for m in movements(spec) if m.origin == arm}
    return tuple(k for k in KINDS if k in kinds)


def arm_direction(arm: ArmSpec) -> tuple[float, float]:
    """Unit vector from the junction centre towards the arm's end."""
    rad = math.radians(arm.angle)
    return math.cos(rad), math.sin(rad)


def load_spec(path: str | Path) -> JunctionSpec:
    """Read and validate a junction spec TOML file."""
    return load_file(JunctionSpec, path)
