"""The highway-env backend: the only module that imports highway_env.

One :class:`HighwayBackend` builds a highway-env road network of the same junction as the SUMO
network (from the junction spec, plus the junction size and lane connections netconvert chose,
read from the generated ``.net.xml``), places an episode's vehicles with the same draws as the
SUMO backend, and advances highway-env's road one action period at a time.

What it takes from highway-env and what it does not:

* The road, lane geometry, vehicle kinematics, lane-keeping controller, IDM car-following
  and the junction right-of-way rules of ``RegulatedRoad`` (lane priorities; on a tie the
  vehicle behind yields) are highway-env's, with one rule added against their gridlock
  (:mod:`sumo_acl.backends.junction_road`).
* Not its collision test: contacts are the rectangle rule shared with the SUMO backend
  (:mod:`sumo_acl.sim.contact`), tested after every step; highway-env's also flagged the
  overlap it predicted for the next step and pushed the vehicles apart. Nor its EV's
  lateral control in a lane change: the EV is steered along SUMO's lane-change duration.
* Not its intersection env: that one spawns vehicles at random and during the episode,
  removes vehicles near the EV and rewrites IDM constants on the vehicle class for the whole
  process. Here exactly ``n_sv`` SVs are placed at reset, none is added later, an SV leaves
  only at the end of its exit arm (as SUMO ends its route), and every IDM constant is set on
  each vehicle instance.
* No highway-env observation, action or reward classes: the env reads vehicle states directly.

highway-env's plane has y pointing down (its screen convention); the network is built there
with y negated, and states are converted back into the world frame (x east, y north, heading
counter-clockwise from east) at this module's boundary.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
from highway_env import utils
from highway_env.road.lane import AbstractLane, CircularLane, LineType, StraightLane
from highway_env.road.regulation import RegulatedRoad
from highway_env.road.road import LaneIndex, RoadNetwork
from highway_env.vehicle.behavior import IDMVehicle
from highway_env.vehicle.controller import MDPVehicle

from sumo_acl.backends.fast_road import (
    Box,
    FastIDM,
    FastRegulatedRoad,
    box_distance,
    lane_box,
)
from sumo_acl.backends.junction_road import JunctionRoad, PathVehicle
from sumo_acl.backends.turn_lane import TurnLane
from sumo_acl.netgen import JunctionSpec, Movement, movements, network_files
from sumo_acl.netgen.layout import NetLayout, read_layout
from sumo_acl.netgen.spec import arm_direction, arm_lanes, in_edge, out_edge
from sumo_acl.scenario.schema import Scenario
from sumo_acl.sim.braking import hard_braking_limit, hard_braking_radius
from sumo_acl.sim.contact import Outline, rectangles_overlap
from sumo_acl.sim.events import StepEvents
from sumo_acl.sim.physics import (
    LANE_CHANGE_DURATION_S,
    LANE_CHANGE_MAX_HEADING_RAD,
    capped_speed,
    lane_change_min_speed,
)
from sumo_acl.sim.placement import Placement, PlacementDrawer, links_of

#: Lane priority (highway-env's ``RegulatedRoad``: the lower priority yields) of a minor arm's
#: approach, exit, straight and right-turn lanes; its left turns get one less, so that a left
#: turner yields to straight and right-turning traffic, as in highway-env's own intersection.
MINOR_PRIORITY = 1
#: The same for the major road of a ``priority`` junction: its left turns (2) still outrank
#: the minor road's through traffic (1), as SUMO's major-road links do; highway-env's own
#: intersection uses the same levels 3/2/1/0 for its horizontal major road.
MAJOR_PRIORITY = 3
#: Junction types with a major road: the arms of the highest edge priority.
MAJOR_ROAD_TYPES = ("priority", "priority_stop")


def arm_priority(spec: JunctionSpec, arm: str) -> int:
    """Lane priority of an arm's lanes (a left-turn path gets one less)."""
    if spec.junction_type not in MAJOR_ROAD_TYPES:
        return MINOR_PRIORITY  # all arms equal, as at right_before_left
    top = max(a.priority for a in spec.arms)
    if all(a.priority == top for a in spec.arms):
        return MINOR_PRIORITY
    mine = next(a.priority for a in spec.arms if a.name == arm)
    return MAJOR_PRIORITY if mine == top else MINOR_PRIORITY


#: IDM acceleration exponent: SUMO's (and the IDM's standard) value.
IDM_DELTA = 4.0
#: A turn whose heading change is within this many degrees is a straight path.
STRAIGHT_TOLERANCE_DEG = 1.0
#: Tangent lengths of a turn's two ends may differ by this much, m, for one circular arc (a
#: larger difference takes a straight piece too: :class:`~turn_lane.TurnLane`).
ARC_TOLERANCE_M = 1e-6
#: Sideways deceleration, m/s^2, with which the EV eases into the new lane at the end of a
#: lane change: the highest its heading loop follows at 4.5 m/s, keeping the profile close to
#: SUMO's linear one (at 4 m/s^2 it was up to 0.88 m off, at 8 m/s^2 0.81 m).
LANE_CHANGE_LATERAL_DECEL = 8.0


def _lane_change_cruise_speed(offset: float) -> float:
    """Lateral speed, m/s, that covers ``offset`` m in the lane change's duration.

    The easing at the end included: the root of offset / v + v / (2 a) = duration.
    """
    a, d = LANE_CHANGE_LATERAL_DECEL, LANE_CHANGE_DURATION_S
    disc = (a * d) ** 2 - 2.0 * a * offset
    # Offsets too wide for the duration at this easing get the fastest constant speed.
    return a * d - math.sqrt(disc) if disc > 0 else a * d


#: A lane change is over once the EV is within this of the new lane's centre, m.
LANE_CHANGE_DONE_M = 0.05
#: Points per circular lane when drawn.
ARC_DRAW_POINTS = 16
#: highway-env viewer settings for render_mode "human".
VIEWER_CONFIG: dict[str, Any] = {
    "screen_width": 600,
    "screen_height": 600,
    "scaling": 2.8,
    "centering_position": [0.5, 0.5],
    "offscreen_rendering": False,
    "real_time_rendering": False,
    "render_agent": True,
    "show_trajectories": False,
}


def _to_hw(p: np.ndarray) -> np.ndarray:
    """World point -> highway-env plane (y down); the map is its own inverse."""
    return np.array([p[0], -p[1]], dtype=float)


def _node_src(arm: str) -> str:
    return f"{arm}:src"


def _node_stop(arm: str) -> str:
    return f"{arm}:stop"


def _node_exit(arm: str) -> str:
    return f"{arm}:exit"


def _node_sink(arm: str) -> str:
    # Separate from the approach's start node, so that no path leads from an exit back in.
    return f"{arm}:sink"


@dataclass(frozen=True)
class _LaneEnds:
    """A lane's centre line ends and headings in the world frame."""

    start: np.ndarray
    end: np.ndarray
    heading: float
    """Driving direction, radians counter-clockwise from east."""


class _JunctionGeometry:
    """Lane centre lines of a junction spec in the world frame (SUMO's layout)."""

    def __init__(self, spec: JunctionSpec, layout: NetLayout) -> None:
        self.spec = spec
        self.layout = layout

    def _offset(self, lane: int) -> float:
        # SUMO's lane 0 is the rightmost: its centre is farthest from the road's centre line.
        return (self.spec.lanes - lane - 0.5) * self.spec.lane_width

    def approach(self, arm_name: str, lane: int) -> _LaneEnds:
        """The approach lane ``lane`` of an arm, from the arm's end to the stop line."""
        arm = next(a for a in self.spec.arms if a.name == arm_name)
        ux, uy = arm_direction(arm)
        u = np.array([ux, uy])
        right = np.array([-uy, ux])  # right of the direction -u, towards the centre
        setback = self.spec.arm_length - self.layout.edge_length[in_edge(arm_name)]
        off = self._offset(lane) * right
        return _LaneEnds(u * self.spec.arm_length + off, u * setback + off, math.atan2(-uy, -ux))

    def exit(self, arm_name: str, lane: int) -> _LaneEnds:
        """The exit lane ``lane`` of an arm, from the junction out to the arm's end."""
        arm = next(a for a in self.spec.arms if a.name == arm_name)
        ux, uy = arm_direction(arm)
        u = np.array([ux, uy])
        right = np.array([uy, -ux])  # right of the direction u
        setback = self.spec.arm_length - self.layout.edge_length[out_edge(arm_name)]
        off = self._offset(lane) * right
        return _LaneEnds(u * setback + off, u * self.spec.arm_length + off, math.atan2(uy, ux))


def _lane_lines(lane: int, lanes: int) -> tuple[int, int]:
    """highway-env line types (left side, right side) of a lane, for drawing."""
    left = LineType.CONTINUOUS if lane == lanes - 1 else LineType.STRIPED
    right = LineType.CONTINUOUS if lane == 0 else LineType.NONE
    return left, right


def _connector(
    a: _LaneEnds, b: _LaneEnds, width: float, speed: float, priority: int, name: str
) -> AbstractLane:
    """The path from the end of lane ``a`` to the start of lane ``b``, in highway-env's plane.

    A straight lane when the heading does not change; else one circular arc tangent to both
    lanes when the turn is symmetric (SUMO draws a Bezier curve through the same ends: about
    3% longer on the default junction), and a :class:`TurnLane` (a straight piece along the
    longer side, then the arc, or the arc then the piece) when it is not.
    """
    turn = math.remainder(b.heading - a.heading, 2 * math.pi)
    none = (LineType.NONE, LineType.NONE)
    if abs(math.degrees(turn)) <= STRAIGHT_TOLERANCE_DEG:
        return StraightLane(
            _to_hw(a.end),
            _to_hw(b.start),
            width=width,
            line_types=none,
            speed_limit=speed,
            priority=priority,
        )
    da = np.array([math.cos(a.heading), math.sin(a.heading)])
    db = np.array([math.cos(b.heading), math.sin(b.heading)])
    # The lane lines meet at a.end + ta * da = b.start - tb * db; an arc needs ta == tb.
    tangent_a, tangent_b = np.linalg.solve(np.column_stack([da, db]), b.start - a.end)
    if tangent_a <= 0 or tangent_b <= 0:
        raise ValueError(
            f"highway backend: the {name} path cannot join its lanes on this junction (their "
            f"lines cross behind a lane end: tangent lengths {tangent_a:.2f} m and "
            f"{tangent_b:.2f} m)"
        )
    lane = {"width": width, "line_types": none, "speed_limit": speed, "priority": priority}
    if abs(tangent_a - tangent_b) <= ARC_TOLERANCE_M:
        return _arc(a.end, da, turn, float(tangent_a), lane)
    if tangent_a > tangent_b:  # the straight piece first, along the approach's heading
        join = a.end + (tangent_a - tangent_b) * da
        first: AbstractLane = StraightLane(_to_hw(a.end), _to_hw(join), **lane)
        second: AbstractLane = _arc(join, da, turn, float(tangent_b), lane)
    else:  # the arc first, then the straight piece along the exit's heading
        join = b.start - (tangent_b - tangent_a) * db
        first = _arc(a.end, da, turn, float(tangent_a), lane)
        second = StraightLane(_to_hw(join), _to_hw(b.start), **lane)
    return TurnLane(first, second, **lane)  # type: ignore[arg-type]


def _arc(
    start: np.ndarray, direction: np.ndarray, turn: float, tangent: float, lane: dict[str, Any]
) -> CircularLane:
    """The arc from ``start`` (heading ``direction``) turning by ``turn``, tangent ``tangent``.

    Given in our plane, built in highway-env's.
    """
    # A tangent length t is r tan(turn / 2), so r = t / tan(turn / 2). At a right angle that
    # equals t tan(pi / 4), the form used before, which keeps the four-way junction's floats.
    half = abs(turn) / 2
    if math.isclose(half, math.pi / 4, abs_tol=1e-9):
        radius = tangent * math.tan(half)
    else:
        radius = tangent / math.tan(half)
    side = 1.0 if turn > 0 else -1.0  # left turns curve counter-clockwise
    normal = side * np.array([-direction[1], direction[0]])
    centre = start + radius * normal
    phase0 = math.atan2(start[1] - centre[1], start[0] - centre[0])
    # In highway-env's plane (y down) angles change sign, so does the sense of rotation.
    return CircularLane(
        _to_hw(centre), radius, -phase0, -(phase0 + turn), clockwise=turn < 0, **lane
    )


def _path_connections(layout: NetLayout) -> dict[tuple[str, str, int], Any]:
    """(approach edge, exit edge, approach lane) -> the one SUMO lane connection it follows.

    SUMO may connect one approach lane to two exit lanes (a lane that fans out); a highway-env
    path follows one: the exit lane nearest the approach lane's index, the lower on a tie.
    """
    chosen: dict[tuple[str, str, int], Any] = {}
    for c in sorted(layout.connections, key=lambda c: (c.from_edge, c.to_edge, c.from_lane)):
        key = (c.from_edge, c.to_edge, c.from_lane)
        best = chosen.get(key)
        if best is None or (abs(c.to_lane - c.from_lane), c.to_lane) < (
            abs(best.to_lane - best.from_lane), best.to_lane,
        ):  # fmt: skip
            chosen[key] = c
    return chosen


def connector_lanes(layout: NetLayout) -> dict[tuple[str, str, int], tuple[int, int]]:
    """(approach edge, exit edge, approach lane) -> (junction path lane id, exit lane)."""
    out: dict[tuple[str, str, int], tuple[int, int]] = {}
    count: dict[tuple[str, str], int] = {}
    for key, c in sorted(_path_connections(layout).items()):
        k = count.get(key[:2], 0)
        count[key[:2]] = k + 1
        out[key] = (k, c.to_lane)
    return out


def build_network(spec: JunctionSpec, layout: NetLayout) -> RoadNetwork:
    """highway-env road network of the junction: approach, junction and exit lanes.

    Nodes per arm: ``A:src`` -> ``A:stop`` (approach), ``A:stop`` -> ``B:exit`` (one lane per
    SUMO lane connection, ids as in :func:`connector_lanes`) and ``B:exit`` -> ``B:sink``
    (exit). Approach and exit lane ids are SUMO's lane indices (0 the rightmost).
    """
    geo = _JunctionGeometry(spec, layout)
    net = RoadNetwork()
    w, v = spec.lane_width, spec.speed_limit
    priority = {a.name: arm_priority(spec, a.name) for a in spec.arms}

    def straight(arm: str, lane: int, ends: _LaneEnds) -> StraightLane:
        return StraightLane(
            _to_hw(ends.start), _to_hw(ends.end), width=w,
            line_types=_lane_lines(lane, spec.lanes), speed_limit=v, priority=priority[arm],
        )  # fmt: skip

    for arm in spec.arms:
        for lane in range(spec.lanes):
            net.add_lane(
                _node_src(arm.name),
                _node_stop(arm.name),
                straight(arm.name, lane, geo.approach(arm.name, lane)),
            )
    kinds = {m.edges: m for m in movements(spec)}
    by_link = _path_connections(layout)
    # In lane-id order, so that the k-th lane added to a road is its lane k.
    for key, (_, to_lane) in sorted(
        connector_lanes(layout).items(), key=lambda kv: (kv[0][:2], kv[1][0])
    ):
        c, move = by_link[key], kinds[key[:2]]
        lane = _connector(
            geo.approach(move.origin, c.from_lane),
            geo.exit(move.destination, to_lane),
            w,
            c.speed,
            priority[move.origin] - (1 if move.kind == "left" else 0),
            f"{move.route_id} lane {c.from_lane}",
        )
        net.add_lane(_node_stop(move.origin), _node_exit(move.destination), lane)
    for arm in spec.arms:
        for lane in range(spec.lanes):
            net.add_lane(
                _node_exit(arm.name),
                _node_sink(arm.name),
                straight(arm.name, lane, geo.exit(arm.name, lane)),
            )
    return net


#: A lane whose distance lower bound exceeds the best distance so far by more than this, m,
#: is not measured: far above the rounding of the bound.
LOWER_BOUND_MARGIN_M = 1e-9
#: A lane near a road: its index, the lane and the box of :func:`~fast_road.lane_box`.
NearbyLane = tuple[LaneIndex, AbstractLane, Box]


def nearby_roads(net: RoadNetwork) -> dict[tuple[str, str], list[NearbyLane]]:
    """For each road, the lanes a vehicle on it can be closest to next.

    Its own road, the roads leaving its end node and those leaving its start node.
    """
    roads = [(a, b) for a, tos in net.graph.items() for b in tos]
    out = {}
    for a, b in roads:
        near = [(x, y) for x, y in roads if (x, y) == (a, b) or x in (a, b)]
        out[(a, b)] = [
            ((x, y, i), lane, lane_box(lane))
            for x, y in near
            for i, lane in enumerate(net.graph[x][y])
        ]
    return out


class _NearbyLaneSearch:
    """Finds a vehicle's lane among the lanes near its current one, not the whole network.

    highway-env searches every lane of the network for every vehicle in every step, which is
    half of the step's cost here. The lanes next to a vehicle's road hold its closest lane
    whenever it drives on the road; if none is within a lane width the whole network is
    searched, as highway-env does, so the result is the same.
    """

    road: Any
    position: np.ndarray
    heading: float
    lane_index: LaneIndex
    lane: AbstractLane
    history: Any
    nearby: dict[tuple[str, str], list[NearbyLane]]

    def _closest_nearby(self) -> tuple[tuple[LaneIndex, AbstractLane] | None, float]:
        """The nearby lane of the smallest distance (the first in list order on a tie)."""
        best, best_d = None, math.inf
        for index, lane, _ in self.nearby.get(self.lane_index[:2], ()):
            d = lane.distance_with_heading(self.position, self.heading)
            if d < best_d:
                best, best_d = (index, lane), d
        return best, best_d

    def on_state_update(self) -> None:
        """Update the current lane after a move."""
        best, best_d = self._closest_nearby()
        if best is not None and best_d <= best[1].width_at(0.0):
            self.lane_index, self.lane = best
        else:
            self.lane_index = self.road.network.get_closest_lane_index(self.position, self.heading)
            self.lane = self.road.network.get_lane(self.lane_index)
        if self.road.record_history:
            self.history.appendleft(self.create_from(self))  # type: ignore[attr-defined]


class _BoundedLaneSearch(_NearbyLaneSearch):
    """The same search, measuring fewer lanes: the fast backend's.

    The current lane is measured first: it is nearly always the closest, and with its
    distance as the bound the other lanes' boxes (:func:`~fast_road.box_distance`, a lower
    bound of the distance) rule most of them out. Among equal distances the lane first in
    the list wins, as in the search in list order.
    """

    def _closest_nearby(self) -> tuple[tuple[LaneIndex, AbstractLane] | None, float]:
        lanes = self.nearby.get(self.lane_index[:2], ())
        x, y = self.position.tolist()
        first = next((k for k, near in enumerate(lanes) if near[0] == self.lane_index), None)
        best, best_d, best_k = None, math.inf, -1
        if first is not None:
            index, lane, _ = lanes[first]
            d = lane.distance_with_heading(self.position, self.heading)
            if d < best_d:  # as the search in list order, never a NaN distance
                best, best_d, best_k = (index, lane), d, first
        for k, (index, lane, box) in enumerate(lanes):
            if k == first or box_distance(box, x, y) > best_d + LOWER_BOUND_MARGIN_M:
                continue  # measured, or its distance exceeds best_d: it cannot be the closest
            d = lane.distance_with_heading(self.position, self.heading)
            if d < best_d or (d == best_d and k < best_k):
                best, best_d, best_k = (index, lane), d, k
        return best, best_d


class SurroundingVehicle(_NearbyLaneSearch, PathVehicle, IDMVehicle):
    """highway-env's IDM vehicle with the scenario's IDM constants on this instance.

    Setting them on the instance (never the class) keeps every other vehicle and env in the
    process unchanged. Unlike highway-env's, it never reverses: the IDM's braking term could
    otherwise push a nearly stopped car below 0 m/s, which SUMO's IDM does not do.
    """

    def configure(self, scenario: Scenario) -> None:
        """Take IDM constants and size from the scenario (instance attributes)."""
        idm, traffic = scenario.traffic.idm, scenario.traffic
        self.COMFORT_ACC_MAX = idm.accel
        self.COMFORT_ACC_MIN = -idm.decel
        # highway-env clips the IDM's output to +-ACC_MAX; its braking bound is SUMO's
        # emergency deceleration (the free-road term never exceeds COMFORT_ACC_MAX anyway).
        self.ACC_MAX = idm.emergency_decel
        self.TIME_WANTED = idm.tau
        # highway-env measures gaps centre to centre: the standstill gap plus a car length.
        self.DISTANCE_WANTED = idm.min_gap + traffic.length
        self.DELTA = IDM_DELTA
        self.LENGTH, self.WIDTH = traffic.length, traffic.width
        self.diagonal = math.hypot(self.LENGTH, self.WIDTH)

    def step(self, dt: float) -> None:
        """Advance by ``dt`` s; the speed stays at or above 0."""
        super().step(dt)
        self.speed = max(self.speed, 0.0)  # type: ignore[has-type]


class FastSurroundingVehicle(FastIDM, _BoundedLaneSearch, SurroundingVehicle):
    """:class:`SurroundingVehicle` with the fast decision and lane search: same values, sooner."""

    speed: float


class EgoVehicle(_NearbyLaneSearch, PathVehicle, MDPVehicle):
    """The EV: highway-env's kinematics and heading controller, with SUMO's speed semantics.

    A subclass of ``MDPVehicle`` because highway-env's ``RegulatedRoad`` never makes such a
    vehicle yield: the policy alone decides. Its speed goes to the target speed at constant
    acceleration ``accel`` or deceleration ``decel`` (as SUMO's EV in speed mode 6), not by
    highway-env's proportional controller, and the target is capped by the lane's and the
    next lane's limits (:func:`~sumo_acl.sim.physics.capped_speed`). A lane change steers
    along the lateral profile SUMO's ``--lanechange.duration`` drives: one lane width at a
    constant lateral speed over :data:`~sumo_acl.sim.physics.LANE_CHANGE_DURATION_S`.
    """

    lane_change_offset: float | None = None
    """Offset from the target lane's centre when the change began, m (None: no change)."""

    def configure(self, scenario: Scenario, dt: float) -> None:
        """Take limits and size from the scenario (instance attributes); ``dt`` the step, s."""
        ego = scenario.ego
        self.accel, self.decel, self.dt = ego.accel, ego.decel, dt
        self.target_speeds = np.array(ego.target_speeds, dtype=float)
        self.LENGTH, self.WIDTH = ego.length, ego.width
        self.diagonal = math.hypot(self.LENGTH, self.WIDTH)
        self.lane_change_offset = None

    def begin_lane_change(self, target: LaneIndex) -> None:
        """Start steering onto lane ``target`` of the current road."""
        lane = self.road.network.get_lane(target)
        self.lane_change_offset = float(lane.local_coordinates(self.position)[1])
        self.target_lane_index = target

    @property
    def on_road(self) -> bool:
        """On its closest lane, or on the lane it follows.

        In the junction a path overlaps others, and another path may be the closest lane of an
        EV well on its own: highway-env's test (the closest lane only) called that off-road.
        """
        return bool(self.lane.on_lane(self.position)) or bool(
            self.followed_lane().on_lane(self.position)
        )

    def followed_lane(self) -> AbstractLane:
        """The lane the EV drives along.

        Not highway-env's closest lane: inside the junction that may be another path which
        overlaps this one.
        """
        return self.road.network.get_lane(self.target_lane_index)

    def _next_lane(self) -> AbstractLane | None:
        """The lane after the followed one on the route (highway-env drops passed entries)."""
        road = self.target_lane_index[:2]
        route = self.route or []
        for i, index in enumerate(route):
            if index[:2] == road:
                return self.road.network.get_lane(route[i + 1]) if i + 1 < len(route) else None
        return None

    def speed_control(self, target_speed: float) -> float:
        """Acceleration that reaches the capped target as fast as the limits allow, m/s^2."""
        lane, following = self.followed_lane(), self._next_lane()
        s, _ = lane.local_coordinates(self.position)
        # highway-env moves a step at the current speed before the new one applies.
        distance = lane.length - s - 0.5 * self.LENGTH - self.speed * self.dt
        target = capped_speed(
            target_speed,
            lane.speed_limit,
            None if following is None else following.speed_limit,
            distance,
            self.decel,
            self.dt,
        )
        wanted = (target - self.speed) / self.dt
        return float(min(max(wanted, -self.decel), self.accel))

    def _lateral_speed(self, lateral: float) -> float:
        """Lateral speed command, m/s: lane keeping, or a lane change's.

        A lane change runs at constant lateral speed and brakes its sideways motion at
        :data:`LANE_CHANGE_LATERAL_DECEL` into the new lane (a car cannot stop moving sideways
        at once: its heading must turn back).
        """
        if self.lane_change_offset is not None and abs(lateral) < LANE_CHANGE_DONE_M:
            self.lane_change_offset = None
        if self.lane_change_offset is None:
            return -self.KP_LATERAL * lateral
        speed = _lane_change_cruise_speed(abs(self.lane_change_offset))
        ease = math.sqrt(2.0 * LANE_CHANGE_LATERAL_DECEL * abs(lateral))
        return -math.copysign(min(speed, ease), lateral)

    def steering_control(self, target_lane_index: LaneIndex) -> float:
        """highway-env's steering law, with the lateral speed of :meth:`_lateral_speed`."""
        target_lane = self.road.network.get_lane(target_lane_index)
        s, lateral = target_lane.local_coordinates(self.position)
        future_heading = target_lane.heading_at(s + self.speed * self.TAU_PURSUIT)
        lateral_speed = self._lateral_speed(float(lateral))
        heading_command = np.arcsin(np.clip(lateral_speed / utils.not_zero(self.speed), -1, 1))
        heading_ref = future_heading + np.clip(
            heading_command, -LANE_CHANGE_MAX_HEADING_RAD, LANE_CHANGE_MAX_HEADING_RAD
        )
        heading_rate = self.KP_HEADING * utils.wrap_to_pi(heading_ref - self.heading)
        slip = np.arcsin(
            np.clip(self.LENGTH / 2 / utils.not_zero(self.speed) * heading_rate, -1, 1)
        )
        steering = np.arctan(2 * np.tan(slip))
        return float(np.clip(steering, -self.MAX_STEERING_ANGLE, self.MAX_STEERING_ANGLE))


class FastEgoVehicle(_BoundedLaneSearch, EgoVehicle):
    """:class:`EgoVehicle` with the fast lane search: the same values, sooner."""


@dataclass(frozen=True)
class LaneShape:
    """A lane's centre line (world frame) and width, for drawing."""

    points: np.ndarray
    width: float


class _ViewerHost:
    """The few attributes of a highway-env env that its pygame viewer reads."""

    def __init__(self, backend: HighwayBackend) -> None:
        self._backend = backend
        self.config = {**VIEWER_CONFIG, "simulation_frequency": backend.frequency}
        self.observation_type = None
        self.action_type = None

    @property
    def road(self) -> RegulatedRoad:
        return self._backend.road

    @property
    def vehicle(self) -> EgoVehicle | None:
        return None  # the window stays centred on the junction

    def close(self) -> None:
        pass  # the env owns the viewer's life


class HighwayBackend:
    """A highway-env road of the junction, driven one action period at a time."""

    def __init__(
        self,
        scenario: Scenario,
        junction: JunctionSpec,
        human: bool = False,
        fast: bool = True,
        braking: bool = False,
    ) -> None:
        self.scenario = scenario
        # Our exact caches of highway-env's hot paths, or its own road (for the benchmark and
        # the test that both give the same trajectories).
        self._road_class = FastRegulatedRoad if fast else JunctionRoad
        self._sv_class = FastSurroundingVehicle if fast else SurroundingVehicle
        self._ego_class = FastEgoVehicle if fast else EgoVehicle
        self.spec = junction
        files = network_files(scenario.network.dir)
        arm_names = [a.name for a in junction.arms]
        if scenario.network.ego_arm not in arm_names:
            raise ValueError(
                f"network.ego_arm = {scenario.network.ego_arm!r}: not an arm of "
                f"{files.folder}; arms: {', '.join(arm_names)}"
            )
        if human and not os.environ.get("DISPLAY"):
            raise RuntimeError(
                "render_mode='human' opens highway-env's pygame viewer, which needs a display, "
                "and DISPLAY is not set; use render_mode='rgb_array' for headless frames"
            )
        self.layout = read_layout(files.net)
        uniform = all(arm_lanes(junction, a) == (junction.lanes,) * 2 for a in junction.arms)
        if junction.source is None and uniform:
            self.network = build_network(junction, self.layout)
        else:  # an imported junction's map geometry, or arms of their own lanes: SUMO's shapes
            from sumo_acl.backends.shape_road import build_shape_network

            priority = {a.name: arm_priority(junction, a.name) for a in junction.arms}
            self.network = build_shape_network(junction, files.net, self.layout, priority)
        self._nearby = nearby_roads(self.network)
        self._moves = movements(junction)
        self._lanes_to = self.layout.lanes_to()
        self._connectors = connector_lanes(self.layout)
        self._drawer = PlacementDrawer(
            scenario,
            self._lanes_to,
            self.layout.edge_length,
            links_of(self.layout),
            self.layout.edge_speed,
            cut_to_road=junction.source is not None,
        )
        self.dt = scenario.episode.step_length
        self.frequency = round(1.0 / self.dt)
        self._max_steps = scenario.episode.max_sim_steps
        self._min_lc_speed = lane_change_min_speed(junction.lane_width)
        self.road: RegulatedRoad = self._road_class(
            network=self.network, np_random=np.random.default_rng(0)
        )
        self.ego: EgoVehicle | None = None
        self._svs: list[SurroundingVehicle] = []
        self._placements: list[Placement] = []
        self._ego_move: Movement | None = None
        self._speed_index = 0
        self._steps = 0
        self._goal_pos = 0.0
        self._viewer: Any = None
        self._closed = False
        self._steady = scenario.traffic.mode == "steady"
        self._rng: np.random.Generator | None = None
        self._entered = 0
        """SVs that entered during this episode (steady traffic)."""
        self._n_sv = 0
        self._hard_limit = hard_braking_limit(scenario)
        self._hard_radius = hard_braking_radius(scenario, junction.speed_limit)
        self._hard_braked: set[IDMVehicle] = set()
        """SVs that braked harder than comfortable near the EV this episode."""
        self.braking = braking
        """Count the SVs braking hard near the EV (evaluation only: it costs time)."""

    # -- reset ----------------------------------------------------------------------------

    def _route(self, move: Movement, lane: int) -> list[LaneIndex]:
        # Every lane id explicit: highway-env's trajectory prediction mis-indexes an open one
        # where the next road has fewer lanes than the current.
        path, to_lane = self._connectors[(move.edges[0], move.edges[1], lane)]
        return [
            (_node_src(move.origin), _node_stop(move.origin), lane),
            (_node_stop(move.origin), _node_exit(move.destination), path),
            (_node_exit(move.destination), _node_sink(move.destination), to_lane),
        ]

    def _start(self, p: Placement, length: float) -> tuple[LaneIndex, np.ndarray, float]:
        index = (_node_src(p.movement.origin), _node_stop(p.movement.origin), p.lane)
        lane = self.network.get_lane(index)
        s = p.pos - length / 2.0  # front bumper -> centre
        return index, lane.position(s, 0.0), float(lane.heading_at(s))

    def reset(self, rng: np.random.Generator, n_sv: int, task: str) -> None:
        """Start an episode: the EV on its arm with ``task``, and exactly ``n_sv`` SVs."""
        # The same draws, in the same order, as the SUMO backend's first insertion round.
        ego = self._drawer.draw_ego(rng, self._moves, task)
        placed = [ego]
        for i in range(n_sv):
            placed.append(self._drawer.draw_sv(rng, f"sv{i}", self._moves, placed))
        placed = self._drawer.cap_speeds(placed)
        ego_cfg = self.scenario.ego
        # highway-env draws only where a vehicle has no route; seeded anyway, from the reset.
        self.road = self._road_class(
            network=self.network,
            np_random=np.random.default_rng(int(rng.integers(2**63))),
            # IDM leaders are looked for on the next and previous lanes too (highway-env 1.12's
            # option; its intersection-v0 leaves it off): a follower then sees a leader that
            # has entered the junction, as in SUMO, instead of closing in on it.
            neighbour_vehicles_connected_lanes=True,
        )
        index, position, heading = self._start(placed[0], ego_cfg.length)
        ev = self._ego_class(
            self.road,
            position,
            heading=heading,
            speed=placed[0].speed,
            target_lane_index=index,
            route=self._route(ego.movement, ego.lane),
        )
        ev.configure(self.scenario, self.dt)
        ev.nearby = self._nearby
        # Contacts are the backend's rectangle check after each step (the rule SUMO's backend
        # uses): highway-env's own test also flags the overlap it predicts for the next step
        # and pushes the vehicles apart, which ended episodes without a contact.
        ev.check_collisions = False
        self._speed_index = ego_cfg.start_speed_index
        ev.target_speed = ego_cfg.target_speeds[self._speed_index]
        self.road.vehicles.append(ev)
        self._svs = []
        self.ego = ev
        self._ego_move = ego.movement
        self._placements = [placed[0]]
        for p in placed[1:]:
            self._add_sv(p)
        self._rng = rng
        self._entered = 0
        self._n_sv = n_sv
        self._hard_braked = set()
        self._goal_pos = ego_cfg.goal_position(self.layout.edge_length[ego.movement.edges[1]])
        self._steps = 0

    def _add_sv(self, p: Placement) -> None:
        """Put an SV on the road where ``p`` says (at reset, or entering in steady traffic)."""
        index, position, heading = self._start(p, self.scenario.traffic.length)
        sv = self._sv_class(
            self.road,
            position,
            heading=heading,
            speed=p.speed,
            target_lane_index=index,
            target_speed=self.spec.speed_limit,
            route=self._route(p.movement, p.lane),
            enable_lane_change=False,
        )
        sv.configure(self.scenario)
        sv.nearby = self._nearby
        sv.check_collisions = False
        self.road.vehicles.append(sv)
        self._svs.append(sv)
        self._placements.append(p)

    def _approach_positions(self) -> list[tuple[str, int, float, float]]:
        """(edge, lane, front bumper position, speed) of every vehicle on an approach lane."""
        out = []
        for v in self.road.vehicles:
            _from, _to, lane = v.lane_index
            if not _from.endswith(":src"):
                continue
            s, _ = v.lane.local_coordinates(v.position)
            out.append((in_edge(_from[: -len(":src")]), lane, s + v.LENGTH / 2.0, float(v.speed)))
        return out

    def _keep_traffic_steady(self) -> None:
        """Steady traffic: as many new SVs as the scene lacks, at drawn approach arms' ends.

        One whose entry is taken comes at a later step.
        """
        assert self._rng is not None, "reset() first"
        present = sum(v in self.road.vehicles for v in self._svs)
        for _ in range(self._n_sv - present):
            p = self._drawer.draw_entry(
                self._rng, f"sv+{self._entered}", self._moves, self._approach_positions()
            )
            if p is not None:
                self._entered += 1
                self._add_sv(p)

    # -- step -----------------------------------------------------------------------------

    def _lane_target(self, direction: int) -> int | None:
        """The lane a change one lane over would go to, or None where the rule forbids it."""
        ev, move = self.ego, self._ego_move
        assert ev is not None and move is not None
        _from, _to, lane = ev.lane_index
        if _from.endswith(":stop"):
            return None  # inside the junction: no lane change
        if ev.speed < self._min_lc_speed:
            return None  # too slow to move sideways by a lane in the manoeuvre's time
        if ev.lane_change_offset is not None:
            return None  # a change is still under way
        if ev.target_lane_index[:2] != (_from, _to):
            return None  # already steering onto the junction path: committed
        target = lane + direction
        if _from == _node_src(move.origin):
            allowed = self._lanes_to[move.edges]  # only lanes that lead to the EV's exit
        else:
            allowed = tuple(range(len(self.network.graph[_from][_to])))
        return target if target in allowed else None

    def lane_options(self) -> tuple[bool, bool]:
        """Whether a lane change to the left and to the right would start now (not no-ops)."""
        return self._lane_target(+1) is not None, self._lane_target(-1) is not None

    def _lane_change(self, direction: int) -> bool:
        """Steer the EV one lane over; False (a no-op) where the rule forbids it."""
        ev, move = self.ego, self._ego_move
        assert ev is not None and move is not None
        target = self._lane_target(direction)
        if target is None:
            return False
        _from, _to, _ = ev.lane_index
        on_approach = _from == _node_src(move.origin)
        ev.route = self._route(move, target) if on_approach else [(_from, _to, target)]
        ev.begin_lane_change((_from, _to, target))
        return True

    def _arrived(self, v: IDMVehicle | EgoVehicle, front_pos: float, dest: str) -> bool:
        _from, _to, _ = v.lane_index
        if _from != _node_exit(dest):
            return False
        s, _ = v.lane.local_coordinates(v.position)
        return s + v.LENGTH / 2.0 >= front_pos

    def _touches(self) -> bool:
        """Whether the EV's rectangle overlaps another vehicle's after this step."""
        ev = self.ego
        assert ev is not None
        mine = Outline(ev.position[0], ev.position[1], ev.heading, ev.LENGTH, ev.WIDTH)
        return any(
            rectangles_overlap(
                mine, Outline(v.position[0], v.position[1], v.heading, v.LENGTH, v.WIDTH)
            )
            for v in self.road.vehicles
            if v is not ev
        )

    def step(self, action: int) -> StepEvents:
        """Apply ``action`` (0 left, 1 keep, 2 right, 3 slower, 4 faster) for one period."""
        ev, move = self.ego, self._ego_move
        assert ev is not None and move is not None, "reset() first"
        ego_cfg = self.scenario.ego
        lane_changed = False
        if action == 0:
            lane_changed = self._lane_change(+1)  # lane indices grow to the left
        elif action == 2:
            lane_changed = self._lane_change(-1)
        elif action in (3, 4):
            index = self._speed_index + (1 if action == 4 else -1)
            self._speed_index = min(max(index, 0), len(ego_cfg.target_speeds) - 1)
            ev.target_speed = ego_cfg.target_speeds[self._speed_index]
        outcome = None
        # The last period is cut at t_max, so that an episode never runs past it.
        steps = min(self.scenario.episode.steps_per_action, self._max_steps - self._steps)
        counted = len(self._hard_braked)
        for _ in range(steps):
            self.road.act()
            if self.braking:
                self._note_hard_braking()
            self.road.step(self.dt)
            self._steps += 1
            if self._touches():
                outcome = "collision"
                break
            if self._arrived(ev, self._goal_pos, move.destination):
                outcome = "success"
                break
            if not ev.on_road:
                outcome = "offroad"
                break
            self._remove_arrived_svs()
            if self._steady:
                self._keep_traffic_steady()
        return StepEvents(
            outcome=outcome,  # type: ignore[arg-type]
            lane_changed=lane_changed,
            ego_speed=float(ev.speed),
            elapsed=round(self._steps * self.dt, 9),
            hard_braking=len(self._hard_braked) - counted,
        )

    def _note_hard_braking(self) -> None:
        """After ``road.act``: count the SVs near the EV that brake harder than comfortable.

        A car can lose no more than its speed in a step (:meth:`SurroundingVehicle.step` stops
        it at 0 m/s), so a stopped SV whose IDM asks for more braking brakes at 0 m/s^2.
        """
        ev, limit, dt = self.ego, self._hard_limit, self.dt
        assert ev is not None
        for v in self.road.vehicles:
            if (
                v is not ev
                and max(v.action["acceleration"], -v.speed / dt) < limit
                and v not in self._hard_braked
                and math.dist(v.position, ev.position) <= self._hard_radius  # centres
            ):
                self._hard_braked.add(v)

    def _remove_arrived_svs(self) -> None:
        """SVs leave at the end of their exit arm, as SUMO ends their route there."""
        for sv, p in zip(list(self._svs), list(self._placements[1:]), strict=False):
            dest = p.movement.destination
            end = self.layout.edge_length[out_edge(dest)]
            if sv in self.road.vehicles and self._arrived(sv, end, dest):
                self.road.vehicles.remove(sv)

    # -- state ----------------------------------------------------------------------------

    @staticmethod
    def _states(vehicles: list[Any]) -> np.ndarray:
        out = np.empty((len(vehicles), 4))
        for row, v in enumerate(vehicles):
            # highway-env plane (y down) -> world frame.
            psi = math.remainder(-v.heading, 2 * math.pi)
            out[row] = (v.position[0], -v.position[1], v.speed, psi)
        return out

    def ego_state(self) -> np.ndarray:
        """The EV's centre x, y [m], speed [m/s], heading psi [rad] in the world frame."""
        assert self.ego is not None, "reset() first"
        return self._states([self.ego])[0]

    def sv_states(self) -> np.ndarray:
        """(n, 4) states of the SVs still on the road, in SV id order."""
        present = [v for v in self._svs if v in self.road.vehicles]
        return self._states(present)

    def movements(self) -> tuple[Movement | None, list[Movement | None]]:
        """The EV's and the on-road SVs' movements (:meth:`sv_states` order), None if crossed.

        A vehicle on its exit arm has crossed the junction: it has right of way over no one.
        """

        def crossing(v: Any, move: Movement) -> Movement | None:
            return None if v.lane_index[0] == _node_exit(move.destination) else move

        vehicles = self.road.vehicles
        sv_moves = [crossing(v, p.movement)
                    for v, p in zip(self._svs, self._placements[1:], strict=True)
                    if v in vehicles]  # fmt: skip
        return crossing(self.ego, self._placements[0].movement), sv_moves

    @property
    def placements(self) -> list[Placement]:
        """Where this episode's vehicles started."""
        return list(self._placements)

    def lane_shapes(self) -> list[LaneShape]:
        """Every lane's centre line in the world frame, for drawing."""
        shapes = []
        for lane in self.network.lanes_list():
            n = 2 if isinstance(lane, StraightLane) else ARC_DRAW_POINTS
            pts = np.array([_to_hw(lane.position(s, 0.0)) for s in np.linspace(0, lane.length, n)])
            shapes.append(LaneShape(pts, float(lane.width)))
        return shapes

    def vehicle_boxes(self) -> list[tuple[np.ndarray, float, float, bool]]:
        """(centre x, y, speed, psi), length, width, is_ego of every vehicle, for drawing."""
        s = self.scenario
        boxes = [(self.ego_state(), s.ego.length, s.ego.width, True)]
        boxes.extend((st, s.traffic.length, s.traffic.width, False) for st in self.sv_states())
        return boxes

    def show(self) -> None:
        """Draw the road in highway-env's pygame window (render_mode "human")."""
        from highway_env.envs.common.graphics import EnvViewer  # pygame, only when asked

        if self._viewer is None:
            self._viewer = EnvViewer(_ViewerHost(self))
        self._viewer.display()
        self._viewer.handle_events()

    def restart(self) -> None:
        """Drop the vehicles; the next reset rebuilds the scene (the road itself is static)."""
        self.road.vehicles = []

    def close(self) -> None:
        """Release the viewer, if any; safe to call more than once."""
        if self._closed:
            return
        self._closed = True
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
        self.road.vehicles = []
