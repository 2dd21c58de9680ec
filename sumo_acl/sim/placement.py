"""Where an episode's vehicles start: drawn the same way, from the same draws, on every backend.

Both backends draw the EV's and the SVs' placements with :class:`PlacementDrawer`, in the same
order, so one seed gives one starting scene on SUMO and on highway-env (unless SUMO refuses an
insertion and a placement is drawn again).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from sumo_acl.netgen import Movement
from sumo_acl.netgen.layout import NetLayout
from sumo_acl.scenario.schema import Scenario

EGO_ID = "ego"
#: Draws of a steady-traffic entry before every entry is taken for this step.
ENTRY_DRAWS = 50
#: Placement draws per vehicle before the spacing is declared impossible.
MAX_PLACEMENT_DRAWS = 1000
#: Distance, m, an SV placed near a junction keeps for stopping before the stop line.
STOP_MARGIN = 1.0
#: Gap, m, an SV placed behind another keeps beyond the bound below: SUMO's IDM secure gap at
#: insertion is larger than it (measured at N_sv = 6: without it 19 of 300 resets needed a
#: second insertion round, with 1 m 6 of 600, with 2 m none of 1000).
FOLLOW_MARGIN = 2.0
#: A vehicle on a priority link that turns onto a slower junction lane is inserted by SUMO
#: (1.28, IDM) above that lane's limit only from this far before the stop line, m, and then
#: as if slowing at :data:`TURN_APPROACH_DECEL_SHARE` of its deceleration (measured by
#: bisecting the highest insertable speed at 1.5-60 m: 6.62 m/s up to 12 m, 7.35 at 15 m,
#: 9.15 at 20 m, 12.17 at 30 m on the cross4 right turn; v^2 grows by 6.26 m^2/s^2 per m).
TURN_APPROACH_M = 14.0
#: See :data:`TURN_APPROACH_M` (0.65 * 2 * 4.5 = 5.85 m/s^2, below the measured 6.26).
TURN_APPROACH_DECEL_SHARE = 0.65


@dataclass(frozen=True)
class Link:
    """What a vehicle must be able to do at the end of an approach lane for its exit."""

    speed: float
    """Speed limit of the junction lane, m/s (lower on tight turns)."""
    major: bool
    """A priority link: the vehicle never has to stop at the stop line."""


#: (approach edge, lane index, exit edge) -> the link through the junction.
Links = dict[tuple[str, int, str], Link]


def links_of(layout: NetLayout) -> Links:
    """Every approach lane's link to each exit it serves, from the generated network."""
    return {(c.from_edge, c.from_lane, c.to_edge): Link(c.speed, c.major)
            for c in layout.connections}  # fmt: skip


@dataclass(frozen=True)
class Placement:
    """Where a vehicle starts."""

    vehicle: str
    movement: Movement
    lane: int
    """Lane index on the approach edge, 0 the rightmost (SUMO's numbering)."""
    pos: float
    """Lane position of the front bumper, m from the start of the edge."""
    speed: float


class PlacementDrawer:
    """Draws placements on a network's approach lanes and caps their speeds."""

    def __init__(
        self,
        scenario: Scenario,
        lanes_to: dict[tuple[str, str], tuple[int, ...]],
        edge_length: dict[str, float],
        links: Links,
        edge_speed: dict[str, float] | None = None,
        cut_to_road: bool = False,
    ) -> None:
        self.scenario = scenario
        self.lanes_to = lanes_to
        self.edge_length = edge_length
        self.links = links
        self.edge_speed = edge_speed or {}
        """Speed limit of each approach edge where it may be below a start speed (an imported
        junction's 30 km/h road): no vehicle starts faster than its lane allows."""
        self.cut_to_road = cut_to_road
        """Draw start distances within the approach's road (an imported junction's short
        approaches); else a start beyond it begins at its far end, as the committed results
        on generated networks were made."""

    def draw(
        self,
        rng: np.random.Generator,
        vehicle: str,
        moves: list[Movement],
        distance: tuple[float, float],
        speed: tuple[float, float] | float,
        length: float,
        taken: list[Placement],
    ) -> Placement:
        """A placement ``traffic.min_spacing`` from those ``taken`` on its lane.

        ``distance`` is the range of the front bumper's distance before the stop line; a
        float ``speed`` is used as is, a pair is a range to draw from.
        """
        spacing = self.scenario.traffic.min_spacing
        for _ in range(MAX_PLACEMENT_DRAWS):
            move = moves[int(rng.integers(len(moves)))]
            lanes = self.lanes_to[move.edges]
            lane = lanes[int(rng.integers(len(lanes)))]
            edge_length = self.edge_length[move.edges[0]]
            if self.cut_to_road:  # the range cut to the road there is
                far = min(distance[1], edge_length - length)
                d = float(rng.uniform(min(distance[0], far), far))
            else:
                d = float(rng.uniform(*distance))
            pos = min(max(edge_length - d, length), edge_length)
            v = float(rng.uniform(*speed)) if isinstance(speed, tuple) else speed
            v = min(v, self.edge_speed.get(move.edges[0], math.inf))
            if all(
                p.movement.edges[0] != move.edges[0]
                or p.lane != lane
                or abs(p.pos - pos) >= spacing
                for p in taken
            ):
                return Placement(vehicle, move, lane, pos, v)
        # So many misses happen only where the approaches have little room (a real junction's
        # short, one-lane arms): a place is drawn among the stretches still free instead.
        free = self._free_stretches(moves, distance, length, taken)
        if free:
            weights = np.array([hi - lo for _, _, lo, hi in free])
            move, lane, lo, hi = free[int(rng.choice(len(free), p=weights / weights.sum()))]
            pos = float(rng.uniform(lo, hi))
            v = float(rng.uniform(*speed)) if isinstance(speed, tuple) else speed
            v = min(v, self.edge_speed.get(move.edges[0], math.inf))
            return Placement(vehicle, move, lane, pos, v)
        raise RuntimeError(
            f"could not place {vehicle} {spacing} m from the others after {MAX_PLACEMENT_DRAWS} "
            "draws; lower traffic.min_spacing or widen traffic.spawn_distance"
        )

    def _free_stretches(
        self,
        moves: list[Movement],
        distance: tuple[float, float],
        length: float,
        taken: list[Placement],
    ) -> list[tuple[Movement, int, float, float]]:
        """Per movement and lane, the front-bumper positions ``min_spacing`` clear of ``taken``.

        Each as (movement, lane, lowest, highest position); only stretches longer than 1 cm.
        """
        spacing = self.scenario.traffic.min_spacing
        out = []
        for move in moves:
            edge = move.edges[0]
            edge_length = self.edge_length[edge]
            far = min(distance[1], edge_length - length)
            near = min(distance[0], far)
            for lane in self.lanes_to[move.edges]:
                stretches = [(max(edge_length - far, length), edge_length - near)]
                for p in taken:
                    if p.movement.edges[0] != edge or p.lane != lane:
                        continue
                    cut = []
                    for lo, hi in stretches:
                        cut += [(lo, min(hi, p.pos - spacing)), (max(lo, p.pos + spacing), hi)]
                    stretches = [(lo, hi) for lo, hi in cut if hi - lo > 0.01]
                out += [(move, lane, lo, hi) for lo, hi in stretches]
        return out

    def draw_ego(self, rng: np.random.Generator, moves: list[Movement], task: str) -> Placement:
        """The EV's placement on the scenario's ego arm, on a movement of kind ``task``."""
        arm = self.scenario.network.ego_arm
        ego_moves = [m for m in moves if m.origin == arm and m.kind == task]
        if not ego_moves:
            raise ValueError(f"task {task!r}: no such movement from arm {arm} on this network")
        ego = self.scenario.ego
        speed = ego.target_speeds[ego.start_speed_index]
        return self.draw(rng, EGO_ID, ego_moves, ego.start_distance, speed, ego.length, [])

    def draw_sv(
        self, rng: np.random.Generator, vehicle: str, moves: list[Movement], taken: list[Placement]
    ) -> Placement:
        """An SV's placement on any movement not from the ego arm, clear of those ``taken``."""
        arm = self.scenario.network.ego_arm
        sv_moves = [m for m in moves if m.origin != arm]
        t = self.scenario.traffic
        return self.draw(rng, vehicle, sv_moves, t.spawn_distance, t.spawn_speed, t.length, taken)

    def draw_entry(
        self,
        rng: np.random.Generator,
        vehicle: str,
        moves: list[Movement],
        present: list[tuple[str, int, float, float]],
    ) -> Placement | None:
        """A new SV entering at the far end of an approach arm ("steady" traffic).

        ``present`` holds every vehicle on an approach lane as (edge, lane, front bumper
        position, speed). The SV's movement and lane are drawn as at reset, its front bumper
        is one car length into the edge, its speed is drawn from ``traffic.spawn_speed`` and
        capped so that it can follow the vehicle ahead. A drawn lane whose entry is not
        ``traffic.min_spacing`` clear is drawn again, :data:`ENTRY_DRAWS` times at most; then
        None (every entry taken: the caller tries again at the next step).
        """
        arm = self.scenario.network.ego_arm
        sv_moves = [m for m in moves if m.origin != arm]
        t, idm = self.scenario.traffic, self.scenario.traffic.idm
        pos = t.length
        for _ in range(ENTRY_DRAWS):
            move = sv_moves[int(rng.integers(len(sv_moves)))]
            lanes = self.lanes_to[move.edges]
            lane = lanes[int(rng.integers(len(lanes)))]
            speed = min(float(rng.uniform(*t.spawn_speed)),
                        self.edge_speed.get(move.edges[0], math.inf))  # fmt: skip
            ahead = [(p, v) for e, ln, p, v in present if e == move.edges[0] and ln == lane]
            if any(p - pos < t.min_spacing for p, _ in ahead):
                continue  # that entry is taken: another draw
            if ahead:
                front, v_front = min(ahead)
                gap = max(front - t.length - pos - idm.min_gap - FOLLOW_MARGIN, 0.0)
                speed = min(speed, _brake_from(v_front, gap, idm.decel, idm.tau))
            return Placement(vehicle, move, lane, pos, speed)
        return None

    def length(self, p: Placement) -> float:
        """Length of the placed vehicle, m."""
        return self.scenario.ego.length if p.vehicle == EGO_ID else self.scenario.traffic.length

    def cap_speeds(self, placed: list[Placement]) -> list[Placement]:
        """Lower drawn SV speeds to what a driver could still brake from.

        Front to back on each lane, a speed is capped so that the SV can stop at the stop line
        (within one IDM headway of reaction plus braking at the comfortable deceleration) if
        its link must yield, or else slow to its junction lane's limit (a turn's), and can
        follow its leader: the bounds SUMO checks at insertion, with a margin.
        """
        idm = self.scenario.traffic.idm
        b, tau = idm.decel, idm.tau
        capped: dict[str, Placement] = {}
        by_lane: dict[tuple[str, int], list[Placement]] = {}
        for p in placed:
            by_lane.setdefault((p.movement.edges[0], p.lane), []).append(p)
        for (edge, _), group in by_lane.items():
            leader: Placement | None = None
            for p in sorted(group, key=lambda q: -q.pos):
                v = p.speed
                if p.vehicle != EGO_ID:
                    link = self.links[(edge, p.lane, p.movement.edges[1])]
                    to_stop = self.edge_length[edge] - p.pos
                    if link.major:  # no stop needed: only the junction lane's limit
                        room = max(to_stop - TURN_APPROACH_M, 0.0)
                        a = TURN_APPROACH_DECEL_SHARE * b
                        v = min(v, max(link.speed, math.sqrt(link.speed**2 + 2 * a * room)))
                    else:
                        room = max(to_stop - STOP_MARGIN, 0.0)
                        v = min(v, _brake_from(0.0, room, b, tau))
                    if leader is not None:
                        gap = leader.pos - self.length(leader) - p.pos - idm.min_gap
                        # SUMO's IDM secure gap is a little larger than this bound.
                        gap = max(gap - FOLLOW_MARGIN, 0.0)
                        v = min(v, _brake_from(leader.speed, gap, b, tau))
                capped[p.vehicle] = dataclasses.replace(p, speed=v)
                leader = capped[p.vehicle]
        return [capped[p.vehicle] for p in placed]


def _brake_from(end_speed: float, room: float, decel: float, tau: float) -> float:
    """Highest speed that reaches ``end_speed`` within ``room`` m.

    Reacting for ``tau`` s, then braking at ``decel``: the root of
    v tau + (v^2 - v_end^2) / 2b = room.
    """
    return max(-decel * tau + math.sqrt((decel * tau) ** 2 + end_speed**2 + 2 * decel * room), 0.0)
