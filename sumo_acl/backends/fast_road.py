"""highway-env's hot paths, cached or leaner: the same results, sooner.

Profiled on the default junction at N_sv = 6 (``scripts/bench_env.py``), most of a highway
step went to methods of highway-env 1.12 that recompute what does not change between their
calls, or spend their time in numpy's per-call overhead on single numbers. What the fast road
(``fast=True``) keeps, and why each kept value is the one highway-env would compute:

* Lane projections (:func:`cache_projections`). Within a step highway-env projects a vehicle
  onto the same lane many times (the lane search, ``follow_road``, the steering law, the
  leader search, the IDM gap, the path prediction): each lane of the fast road's network
  remembers ``local_coordinates`` per position, about two calls in three being answered
  from it. A projection is a function of the lane (which never changes) and the position
  alone, and the key is the position's exact bytes (0.0 and -0.0 differ), so an answer is
  the very value the lane computed for that position; a memo forgets all past
  :data:`PROJECTIONS_KEPT` entries.
* Leader searches (``RegulatedRoad.neighbour_vehicles``, each SV's IDM leader every
  simulation step, and again in the rules' checks). A search depends on the positions of
  the vehicles and the list of vehicles only: its result is kept per (vehicle, lane) for as
  long as the scene (every vehicle, by identity, and the bytes of its position) is the one
  it was made in. The scene is compared when the vehicles start deciding (``act``) and when
  the rules are checked, and the memos are used only inside those two, when nobody moves;
  each vehicle's projection onto each lane is made once per scene. A vehicle outside a
  lane's box (the region ``on_lane(margin=1)`` accepts, padded), or outside all the
  searched lanes' boxes, is not projected: it cannot be on those lanes.
* Conflict prediction (``enforce_road_rules``, twice a second). highway-env predicts both
  vehicles' paths for every pair, each path 6 times at N_sv = 6: here once per check, all
  11 times in one pass (:func:`predict_along_path`) with highway-env's operations in its
  order on floats (the same correctly rounded float64 sums and products).
* Conflict rectangles (:class:`Rectangle`). Each vehicle's rectangle at each predicted time
  is built once per check, not once per pair. The distance pre-check and the rectangle test
  are decided on floats when each distance is farther than 1e-6 m from its bound (the
  rounding differences to highway-env's numpy arithmetic are of 1e-13 m), by highway-env's
  own functions otherwise; a pair whose path boxes are farther apart is skipped.
* ``IDMVehicle``'s decision clips single numbers with ``np.clip`` six times per vehicle and
  step: :class:`FastIDM` clips them with ``min`` and ``max`` (the same value).
* The backend's own lane search per vehicle and step skips a lane whose centre line is
  farther than the best distance found (:func:`box_distance`, a lower bound).

Every value these return is one highway-env's code computes, from the same inputs, by the
same operations, and every decision taken on floats is one highway-env's arithmetic takes
too: trajectories stay equal bit for bit (``tests/test_fast_road.py`` runs both roads side
by side on three junctions, and holds each memo against highway-env's own function on the
same state). The installed package is not modified: the lanes' memos are attributes of the
fast road's own lanes, and the rest lives in this module's subclasses.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from highway_env import utils
from highway_env.road.lane import AbstractLane, CircularLane, StraightLane
from highway_env.road.road import LaneIndex, RoadNetwork
from highway_env.vehicle.kinematics import Vehicle
from highway_env.vehicle.objects import Landmark

from sumo_acl.backends.junction_road import JunctionRoad, PathVehicle
from sumo_acl.backends.turn_lane import TurnLane

#: highway-env's prediction times in ``RegulatedRoad.is_conflict_possible`` (its defaults
#: horizon 3 s, step 0.25 s).
PREDICTION_TIMES = np.arange(0.25, 3, 0.25)
#: The same times as floats (the same values), s.
PREDICTION_TIMES_LIST: list[float] = PREDICTION_TIMES.tolist()
#: A pair (or one of its times) is skipped only if its predicted positions are farther apart
#: than the pre-check distance by this much, m, and a time is tested without the pre-check
#: only if they are nearer by this much: far above the rounding differences between the
#: floats and ``np.linalg.norm`` (some 1e-13 m), so that both decide as the pre-check would.
SKIP_MARGIN_M = 1e-6
#: ``neighbour_vehicles``' lateral margin around a lane (highway-env's ``on_lane(margin=1)``).
ON_LANE_MARGIN_M = 1.0


#: An axis-aligned box (x min, x max, y min, y max), or None for no bound.
Box = tuple[float, float, float, float] | None
#: A lane a leader search looks at: the lane, the offset of its coordinates, its box.
SearchedLane = tuple[AbstractLane, float, Box]
#: No bound: every position is in this box.
UNBOUNDED = (-math.inf, math.inf, -math.inf, math.inf)


class Prediction:
    """A vehicle's trajectory predicted by highway-env, its box, and its rectangles at each time.

    ``xy[k]`` and ``headings[k]`` are highway-env's predicted position and heading at
    ``PREDICTION_TIMES[k]`` (``points[k]``: the position as floats); ``box`` holds every
    position. The conflict rectangle at time ``k`` (1.5 length x 0.9 width, as
    ``RegulatedRoad.is_conflict_possible`` draws it) is made once, on first use, by
    :meth:`rectangle`.
    """

    __slots__ = ("_rectangles", "box", "headings", "length", "points", "width", "xy")

    def __init__(self, xy: np.ndarray, headings: Any, length: float, width: float) -> None:
        self.xy, self.headings = xy, headings
        self.points: list[tuple[float, float]] = [(p[0], p[1]) for p in xy.tolist()]
        xs, ys = [p[0] for p in self.points], [p[1] for p in self.points]
        self.box = (min(xs), max(xs), min(ys), max(ys))
        self.length, self.width = length, width
        self._rectangles: dict[int, Rectangle] = {}

    def rectangle(self, k: int) -> Rectangle:
        """The conflict rectangle at time ``k``, as highway-env's check draws it."""
        found = self._rectangles.get(k)
        if found is None:
            found = self._rectangles[k] = Rectangle(
                self.xy[k], 1.5 * self.length, 0.9 * self.width, self.headings[k]
            )
        return found


#: The rectangle test is decided on floats only for points farther than this from an edge,
#: m: far above the rounding differences (some 1e-13 m here) between those floats and
#: highway-env's numpy arithmetic, which may fuse a product and a sum; nearer, highway-env's
#: own test decides.
EDGE_MARGIN_M = 1e-6


class Rectangle:
    """A rotated rectangle of ``highway_env.utils`` (centre, length, width, angle).

    ``utils.rotated_rectangles_intersect(a, b)`` asks whether one of nine points of either
    (corners, edge midpoints, centre: ``rect_corners``) is in the other, as
    ``point_in_rotated_rectangle`` computes it. :meth:`intersects` computes the same points
    and tests on floats, once per rectangle, and answers from them when every point it relies
    on is farther than :data:`EDGE_MARGIN_M` from an edge (the floats and numpy's values
    cannot then disagree on its side); otherwise it asks highway-env's function.
    """

    __slots__ = ("angle", "center", "cos", "length", "points", "sin", "width", "x", "y")

    def __init__(self, center: np.ndarray, length: float, width: float, angle: float) -> None:
        self.center, self.length, self.width, self.angle = center, length, width, angle
        self.x, self.y = float(center[0]), float(center[1])
        self.cos, self.sin = math.cos(angle), math.sin(angle)
        half_l, half_w = length / 2, width / 2
        c, s, x, y = self.cos, self.sin, self.x, self.y
        self.points = [  # rect_corners' rotation [[c, -s], [s, c]] of each point, then the shift
            (x + c * u - s * v, y + s * u + c * v)
            for u, v in (
                (-half_l, -half_w),
                (-half_l, half_w),
                (half_l, half_w),
                (half_l, -half_w),
                (0.0, 0.0),
                (-half_l, 0.0),
                (half_l, 0.0),
                (0.0, -half_w),
                (0.0, half_w),
            )
        ]

    def _point_inside(self, other: Rectangle) -> bool | None:
        """``utils.has_corner_inside(self, other)``, or None if too near an edge to tell."""
        c, s, x, y = other.cos, other.sin, other.x, other.y
        half_l, half_w, m = other.length / 2, other.width / 2, EDGE_MARGIN_M
        unsure = False
        for px, py in self.points:
            dx, dy = px - x, py - y
            # point_in_rotated_rectangle: the same rotation [[c, -s], [s, c]] of the offset
            u, v = c * dx - s * dy, s * dx + c * dy
            if abs(u) < half_l - m and abs(v) < half_w - m:
                return True
            if not (abs(u) > half_l + m or abs(v) > half_w + m):
                unsure = True  # near an edge (or not a number)
        return None if unsure else False

    def intersects(self, other: Rectangle) -> bool:
        """``utils.rotated_rectangles_intersect(self, other)``."""
        mine = self._point_inside(other)
        if mine:
            return True
        theirs = other._point_inside(self)
        if theirs:
            return True
        if mine is False and theirs is False:
            return False
        return bool(
            utils.rotated_rectangles_intersect(
                (self.center, self.length, self.width, self.angle),
                (other.center, other.length, other.width, other.angle),
            )
        )


def predict_along_path(vehicle: PathVehicle, times: list[float]) -> tuple[np.ndarray, list[Any]]:
    """:meth:`PathVehicle.predict_trajectory_constant_speed` for all ``times`` at once.

    Positions (n, 2) and headings. Per time, the operations of highway-env's
    ``RoadNetwork.position_heading_along_route`` and its lanes' ``position`` and
    ``heading_at``, in their order, on floats: numpy's sums and products of float64 are
    the same correctly rounded IEEE operations as Python's, and the cosines and sines of the
    circular lanes' points are numpy's, in one call (numpy applies them element by element).
    """
    network = vehicle.road.network
    graph, current = network.graph, vehicle.lane_index
    lanes = []
    for index in vehicle._path():
        if index[2] is None:  # position_heading_along_route's guess: the current lane id
            lane_id = current[2] if current[2] < len(graph[current[0]][current[1]]) else 0
            index = (index[0], index[1], lane_id)
        lanes.append(network.get_lane(index))
    last = len(lanes) - 1
    s = vehicle.lane.local_coordinates(vehicle.position)[0]
    speed = vehicle.speed  # type: ignore[attr-defined]
    pieces: list[tuple[Any, Any]] = []
    for t in times:
        longitudinal = s + speed * t
        k = 0
        while k < last and longitudinal > lanes[k].length:  # its walk along the route
            longitudinal -= lanes[k].length
            k += 1
        lane = lanes[k]
        while type(lane) is TurnLane:  # TurnLane.position and heading_at: the piece's
            if longitudinal < lane.join:
                lane = lane.first
            else:
                lane, longitudinal = lane.second, longitudinal - lane.join
        pieces.append((lane, longitudinal))
    lateral = 0  # position_heading_along_route's lateral coordinate
    phis = [
        lane.direction * longitudinal / lane.radius + lane.start_phase
        for lane, longitudinal in pieces
        if type(lane) is CircularLane
    ]
    cosines, sines = np.cos(phis).tolist(), np.sin(phis).tolist()
    points, headings = [], []
    arc = 0
    for lane, longitudinal in pieces:
        if type(lane) is StraightLane:
            (x0, y0), (dx, dy), (lx, ly) = _straight(lane)
            points.append(
                (x0 + longitudinal * dx + lateral * lx, y0 + longitudinal * dy + lateral * ly)
            )
            headings.append(lane.heading)
        elif type(lane) is CircularLane:
            cx, cy = _center(lane)
            ring = lane.radius - lateral * lane.direction
            points.append((cx + ring * cosines[arc], cy + ring * sines[arc]))
            headings.append(phis[arc] + np.pi / 2 * lane.direction)
            arc += 1
        else:
            points.append(tuple(lane.position(longitudinal, lateral).tolist()))
            headings.append(lane.heading_at(longitudinal))
    return np.array(points), headings


def _straight(lane: StraightLane) -> tuple[tuple[float, float], ...]:
    """A straight lane's start, direction and lateral direction, as floats (read once)."""
    found = vars(lane).get("_floats")
    if found is None:
        vectors = (lane.start, lane.direction, lane.direction_lateral)
        found = lane._floats = tuple((float(v[0]), float(v[1])) for v in vectors)
    return found


def _center(lane: CircularLane) -> tuple[float, float]:
    """A circular lane's centre, as floats (read once)."""
    found = vars(lane).get("_floats")
    if found is None:
        found = lane._floats = (float(lane.center[0]), float(lane.center[1]))
    return found


def on_lane_box(lane: AbstractLane) -> Box:
    """A box holding every position ``lane.on_lane(p, margin=1)`` accepts (None: unknown shape).

    The box is (x min, x max, y min, y max), padded by ``SKIP_MARGIN_M``.

    A straight lane accepts a rectangle: longitudinal -VEHICLE_LENGTH..length +
    VEHICLE_LENGTH, lateral within half its width plus the margin. A circular lane accepts
    only points whose distance from its centre is within half its width plus the margin of
    its radius (its longitudinal range is not used: the box is that of the whole ring).
    """
    reach = lane.width_at(0.0) / 2 + ON_LANE_MARGIN_M + SKIP_MARGIN_M
    if type(lane) is StraightLane:
        ahead, side = lane.direction, lane.direction_lateral
        corners = [
            lane.start + s * ahead + lat * side
            for s in (-lane.VEHICLE_LENGTH - SKIP_MARGIN_M, lane.length + lane.VEHICLE_LENGTH)
            for lat in (-reach, reach)
        ]
        xs, ys = [float(c[0]) for c in corners], [float(c[1]) for c in corners]
        pad = SKIP_MARGIN_M
        return min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad
    if type(lane) is CircularLane:
        r = lane.radius + reach
        cx, cy = float(lane.center[0]), float(lane.center[1])
        return cx - r, cx + r, cy - r, cy + r
    return None


def lane_box(lane: AbstractLane) -> Box:
    """A box holding the lane's centre line (a circular lane's whole circle); None: unknown."""
    if type(lane) is StraightLane:
        (x0, y0), (x1, y1) = lane.start.tolist(), lane.end.tolist()
        return min(x0, x1), max(x0, x1), min(y0, y1), max(y0, y1)
    if type(lane) is CircularLane:
        cx, cy = lane.center.tolist()
        return cx - lane.radius, cx + lane.radius, cy - lane.radius, cy + lane.radius
    points = getattr(lane, "points", None)  # a ShapeLane: its polyline's box
    if isinstance(points, np.ndarray):
        (x0, y0), (x1, y1) = points.min(axis=0).tolist(), points.max(axis=0).tolist()
        return x0, x1, y0, y1
    return None


def box_distance(box: Box, x: float, y: float) -> float:
    """Euclidean distance from (x, y) to ``box`` (0 inside it; 0 for no box).

    A lower bound of highway-env's ``AbstractLane.distance_with_heading`` for the box of
    :func:`lane_box`: its |lateral| plus the longitudinal overshoot past either end is at
    least the distance to the nearest point of the centre line, and its heading term is >= 0.
    """
    if box is None:
        return 0.0
    dx = box[0] - x if x < box[0] else (x - box[1] if x > box[1] else 0.0)
    dy = box[2] - y if y < box[2] else (y - box[3] if y > box[3] else 0.0)
    return math.sqrt(dx * dx + dy * dy)


#: Projections a lane keeps before it forgets them all: a few simulation steps' worth at
#: N_sv = 6, so that memory stays bounded over an episode of any length.
PROJECTIONS_KEPT = 256
_FLOAT64 = np.dtype(np.float64)


def cached_local_coordinates(lane: AbstractLane) -> Any:
    """``lane.local_coordinates``, remembered per exact position.

    A lane's projection of a position depends on nothing but the two (the lane does not
    change): the memo's key is the position's bytes, so that no two positions share an entry
    (not even 0.0 and -0.0, which compare equal), and a hit returns the very tuple the lane's
    own method returned. Anything but a float64 pair is projected afresh.
    """
    compute = type(lane).local_coordinates
    memo: dict[bytes, tuple[float, float]] = {}

    def local_coordinates(position: Any) -> tuple[float, float]:
        if (
            type(position) is not np.ndarray
            or position.dtype is not _FLOAT64
            or position.shape != (2,)
        ):
            return compute(lane, position)
        key = position.tobytes()
        found = memo.get(key)
        if found is None:
            if len(memo) >= PROJECTIONS_KEPT:
                memo.clear()
            found = memo[key] = compute(lane, position)
        return found

    return local_coordinates


def cache_projections(network: RoadNetwork) -> None:
    """Give every lane of ``network`` a :func:`cached_local_coordinates` (once per lane).

    An instance attribute, which every highway-env call ``lane.local_coordinates(...)`` (the
    lane's ``on_lane``, ``after_end``, ``distance_with_heading``, the controllers, the
    leader search) finds before the class's method; the class is not touched, so a road built
    on another network (``fast=False``) runs highway-env's own.
    """
    for lane in network.lanes_list():
        if "local_coordinates" not in vars(lane):
            lane.local_coordinates = cached_local_coordinates(lane)


class FastRegulatedRoad(JunctionRoad):
    """:class:`JunctionRoad` with exact caches of its leader search and conflict prediction."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if self.network is not None:
            cache_projections(self.network)
        self._connected: dict[
            tuple[LaneIndex, bool], tuple[list[SearchedLane], tuple[float, float, float, float]]
        ] = {}
        self._predicted: dict[int, Prediction] | None = None
        # The scene (every vehicle and its position) the memos below were made in, and whether
        # they are in use: only while the vehicles decide (act) or the rules are checked,
        # when nobody moves.
        self._scene: tuple[Any, ...] = ()
        self._open = False
        self._movers: list[tuple[Any, float, float]] = []
        """The vehicles the leader search looks at (highway-env's skips landmarks), and their
        positions as floats (for the lane boxes)."""
        self._on: dict[tuple[int, int], Any] = {}
        """(id(lane), id(vehicle)) -> its coordinate along the lane, None if it is off it."""
        self._leaders: dict[tuple[int, bytes, LaneIndex], tuple[Any, tuple[Any, Any]]] = {}
        """(id(vehicle), its position, lane) -> (vehicle, its leader and follower there)."""

    def _open_memos(self) -> None:
        """Use the memos from here on, emptied first if any vehicle moved, came or left.

        The scene holds the vehicles themselves (compared by identity) and the bytes of their
        positions: the memos are kept only while every one of them is the same.
        """
        scene = tuple(x for v in self.vehicles + self.objects for x in (v, v.position.tobytes()))
        if scene != self._scene:
            self._scene = scene
            self._movers = self._moving()
            self._on = {}
            self._leaders = {}
        self._open = True

    def act(self) -> None:
        """Decide every vehicle's action (highway-env's), no vehicle moving meanwhile."""
        self._open_memos()
        try:
            super().act()
        finally:
            self._open = False

    def _moving(self) -> list[tuple[Any, float, float]]:
        """The vehicles and objects but landmarks, with their positions as floats."""
        return [
            (v, *v.position.tolist())
            for v in self.vehicles + self.objects
            if not isinstance(v, Landmark)
        ]

    def _project(self, lane: AbstractLane, v: Any) -> Any:
        """The longitudinal coordinate of ``v`` on ``lane``, None if it is off the lane.

        highway-env's ``local_coordinates`` and ``on_lane(margin=1)``, once per (lane,
        vehicle) while the memos are open.
        """
        key = (id(lane), id(v))
        if self._open and key in self._on:
            return self._on[key]
        position = v.position
        s, lateral = lane.local_coordinates(position)
        hit = s if lane.on_lane(position, s, lateral, margin=1) else None
        if self._open:
            self._on[key] = hit
        return hit

    def _lanes_searched(
        self, lane_index: LaneIndex
    ) -> tuple[list[SearchedLane], tuple[float, float, float, float]]:
        """The lanes a leader search on ``lane_index`` looks at, in highway-env's order.

        The lane and, with connected lanes on, its next and previous lanes, each with the
        offset that turns its longitudinal coordinate into the lane's and its
        :func:`on_lane_box`; and the box holding all those boxes (:data:`UNBOUNDED` if one
        lane has none).
        """
        key = (lane_index, self.neighbour_vehicles_connected_lanes)
        found = self._connected.get(key)
        if found is not None:
            return found
        graph = self.network.graph
        lane = self.network.get_lane(lane_index)
        lanes_offsets: list[tuple[AbstractLane, float]] = [(lane, 0)]
        if self.neighbour_vehicles_connected_lanes:
            _from, _to, _id = lane_index
            for lanes in graph.get(_to, {}).values():
                if lanes:
                    lanes_offsets.append(
                        (lanes[_id] if _id < len(lanes) else lanes[0], lane.length)
                    )
            for tos in graph.values():
                lanes = tos.get(_from) if _from in tos else None
                if lanes:
                    before = lanes[_id] if _id < len(lanes) else lanes[0]
                    lanes_offsets.append((before, -before.length))
        searched = [(ln, offset, on_lane_box(ln)) for ln, offset in lanes_offsets]
        boxes = [box for _, _, box in searched]
        union: tuple[float, float, float, float] = UNBOUNDED
        if all(box is not None for box in boxes):
            union = (
                min(b[0] for b in boxes),  # type: ignore[index]
                max(b[1] for b in boxes),  # type: ignore[index]
                min(b[2] for b in boxes),  # type: ignore[index]
                max(b[3] for b in boxes),  # type: ignore[index]
            )
        found = self._connected[key] = (searched, union)
        return found

    def _neighbours(self, vehicle: Any, lane_index: LaneIndex | None) -> tuple[Any, Any]:
        """highway-env's leader and follower search, once per vehicle and lane in a scene.

        A vehicle outside a lane's box is not projected onto it.
        """
        lane_index = lane_index or vehicle.lane_index
        if not lane_index:
            return None, None
        leaders = self._leaders if self._open else None
        if leaders is not None:
            key = (id(vehicle), vehicle.position.tobytes(), lane_index)
            found = leaders.get(key)
            if found is not None and found[0] is vehicle:
                return found[1]
        searched, (x0, x1, y0, y1) = self._lanes_searched(lane_index)
        s = searched[0][0].local_coordinates(vehicle.position)[0]
        s_front = s_rear = None
        v_front = v_rear = None
        for v, x, y in self._movers if self._open else self._moving():
            if v is vehicle or not (x0 <= x <= x1 and y0 <= y <= y1):
                continue  # outside every searched lane's box: on none of them
            for lane, offset, box in searched:
                if box is not None and not (box[0] <= x <= box[1] and box[2] <= y <= box[3]):
                    continue  # cannot be on this lane
                s_v = self._project(lane, v)
                if s_v is None:
                    continue
                s_v += offset
                if s <= s_v and (s_front is None or s_v <= s_front):
                    s_front, v_front = s_v, v
                if s_v < s and (s_rear is None or s_v > s_rear):
                    s_rear, v_rear = s_v, v
                break  # the first lane it is on decides, as in highway-env
        if leaders is not None:
            leaders[key] = (vehicle, (v_front, v_rear))
        return v_front, v_rear

    def _leader_without(self, vehicle: Any, lane_index: LaneIndex | None, skipped: Any) -> Any:
        """:class:`JunctionRoad`'s search without ``skipped``, made afresh.

        Without ``skipped`` the road is not the scene the memos hold.
        """
        was_open, self._open = self._open, False
        try:
            return super()._leader_without(vehicle, lane_index, skipped)
        finally:
            self._open = was_open

    def enforce_road_rules(self) -> None:
        """:class:`JunctionRoad`'s rules, each vehicle's trajectory predicted once per call."""
        self._predicted = {}
        self._open_memos()
        try:
            super().enforce_road_rules()
        finally:
            self._predicted = None
            self._open = False

    def _prediction(self, i: int) -> Prediction:
        """Vehicle ``i``'s constant-speed trajectory, made once per ``enforce_road_rules``."""
        predicted = self._predicted
        assert predicted is not None, "only inside enforce_road_rules"
        found = predicted.get(i)
        if found is None:
            v = self.vehicles[i]
            if isinstance(v, PathVehicle):
                xy, headings = predict_along_path(v, PREDICTION_TIMES_LIST)
            else:
                positions, heads = v.predict_trajectory_constant_speed(PREDICTION_TIMES)
                xy, headings = np.array(positions), list(heads)
            found = predicted[i] = Prediction(xy, headings, v.LENGTH, v.WIDTH)
        return found

    def _conflicting(self, i: int, j: int) -> bool:
        """``RegulatedRoad.is_conflict_possible`` on the cached predictions."""
        return self._conflict(self.vehicles[i], self._prediction(i), self._prediction(j))

    @staticmethod
    def _conflict(v1: Any, p1: Prediction, p2: Prediction) -> bool:
        """``RegulatedRoad.is_conflict_possible`` on predictions made beforehand."""
        length = v1.LENGTH
        reach = length + SKIP_MARGIN_M
        # The boxes of the two predicted paths: no two positions are nearer than the boxes.
        (a0, a1, a2, a3), (b0, b1, b2, b3) = p1.box, p2.box
        dx, dy = max(b0 - a1, a0 - b1, 0.0), max(b2 - a3, a2 - b3, 0.0)
        if dx * dx + dy * dy > reach * reach:
            return False
        sure = length - SKIP_MARGIN_M
        for k, ((x1, y1), (x2, y2)) in enumerate(zip(p1.points, p2.points, strict=True)):
            dx, dy = x2 - x1, y2 - y1
            d2 = dx * dx + dy * dy
            if d2 > reach * reach:
                continue  # highway-env's pre-check skips it
            if d2 >= sure * sure and np.linalg.norm(p2.xy[k] - p1.xy[k]) > length:
                continue  # too near the pre-check's bound to tell on floats: its own test
            if p1.rectangle(k).intersects(p2.rectangle(k)):
                return True
        return False


def _clip(x: Any, low: float, high: float) -> Any:
    """``np.clip`` of a scalar without its array machinery (the same value: it rounds nothing)."""
    return min(max(x, low), high)


class FastIDM:
    """highway-env 1.12's ``IDMVehicle`` decision, with scalar clipping.

    ``act``, ``steering_control`` and ``acceleration`` for a vehicle that never changes lane
    by itself: a third of those methods' time went to ``np.clip`` on single numbers. Every
    other operation is highway-env's, in its order, so the values are the same.
    """

    road: Any
    position: np.ndarray
    heading: float
    speed: float
    lane: Any
    lane_index: LaneIndex
    target_lane_index: LaneIndex
    crashed: bool
    enable_lane_change: bool
    KP_LATERAL: float
    KP_HEADING: float
    TAU_PURSUIT: float
    LENGTH: float
    MAX_STEERING_ANGLE: float
    ACC_MAX: float
    COMFORT_ACC_MAX: float
    DELTA: float

    def act(self, action: Any = None) -> None:
        """Steer along the target lane and follow the leader by the IDM."""
        if self.crashed:
            return
        assert not self.enable_lane_change, "FastIDM vehicles do not change lane by themselves"
        self.follow_road()  # type: ignore[attr-defined]
        steering = _clip(
            self.steering_control(self.target_lane_index),
            -self.MAX_STEERING_ANGLE,
            self.MAX_STEERING_ANGLE,
        )
        front, rear = self.road.neighbour_vehicles(self, self.lane_index)
        acceleration = self.acceleration(self, front, rear)
        if self.lane_index != self.target_lane_index:
            front, rear = self.road.neighbour_vehicles(self, self.target_lane_index)
            acceleration = min(acceleration, self.acceleration(self, front, rear))
        acceleration = _clip(acceleration, -self.ACC_MAX, self.ACC_MAX)
        self.action = {"steering": steering, "acceleration": acceleration}

    def steering_control(self, target_lane_index: LaneIndex) -> float:
        """highway-env's lane-keeping steering law."""
        lane = self.road.network.get_lane(target_lane_index)
        s, lateral = lane.local_coordinates(self.position)
        future_heading = lane.heading_at(s + self.speed * self.TAU_PURSUIT)
        lateral_speed = -self.KP_LATERAL * lateral
        heading_command = np.arcsin(_clip(lateral_speed / utils.not_zero(self.speed), -1, 1))
        heading_ref = future_heading + _clip(heading_command, -np.pi / 4, np.pi / 4)
        heading_rate = self.KP_HEADING * utils.wrap_to_pi(heading_ref - self.heading)
        slip = np.arcsin(_clip(self.LENGTH / 2 / utils.not_zero(self.speed) * heading_rate, -1, 1))
        steering = np.arctan(2 * np.tan(slip))
        return float(_clip(steering, -self.MAX_STEERING_ANGLE, self.MAX_STEERING_ANGLE))

    def acceleration(
        self, ego_vehicle: Any, front_vehicle: Any = None, rear_vehicle: Any = None
    ) -> float:
        """The IDM's acceleration of ``ego_vehicle`` behind ``front_vehicle``."""
        if not ego_vehicle or not isinstance(ego_vehicle, Vehicle):
            return 0
        target = getattr(ego_vehicle, "target_speed", 0)
        if ego_vehicle.lane and ego_vehicle.lane.speed_limit is not None:
            target = _clip(target, 0, ego_vehicle.lane.speed_limit)
        acceleration = self.COMFORT_ACC_MAX * (
            1 - np.power(max(ego_vehicle.speed, 0) / abs(utils.not_zero(target)), self.DELTA)
        )
        if front_vehicle:
            d = ego_vehicle.lane_distance_to(front_vehicle)
            acceleration -= self.COMFORT_ACC_MAX * np.power(
                self.desired_gap(ego_vehicle, front_vehicle) / utils.not_zero(d),  # type: ignore[attr-defined]
                2,
            )
        return acceleration
