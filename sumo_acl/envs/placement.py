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
#: Placement draws per vehicle before the spacing is declared impossible.
MAX_PLACEMENT_DRAWS = 1000
#: Distance, m, an SV placed near a junction keeps for stopping before the stop line.
STOP_MARGIN = 1.0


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
    ) -> None:
        self.scenario = scenario
        self.lanes_to = lanes_to
        self.edge_length = edge_length
        self.links = links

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
            d = float(rng.uniform(*distance))
            pos = min(max(edge_length - d, length), edge_length)
            v = float(rng.uniform(*speed)) if isinstance(speed, tuple) else speed
            if all(
                p.movement.edges[0] != move.edges[0]
                or p.lane != lane
                or abs(p.pos - pos) >= spacing
                for p in taken
            ):
                return Placement(vehicle, move, lane, pos, v)
        raise RuntimeError(
            f"could not place {vehicle} {spacing} m from the others after {MAX_PLACEMENT_DRAWS} "
            "draws; lower traffic.min_spacing or widen traffic.spawn_distance"
        )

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

    def length(self, p: Placement) -> float:
        """Length of the placed vehicle, m."""
        return self.scenario.ego.length if p.vehicle == EGO_ID else self.scenario.traffic.length

    def cap_speeds(self, placed: list[Placement]) -> list[Placement]:
        """Lower drawn SV speeds to what a driver could still brake from.

        Front to back on each lane, a speed is capped so that the SV, within one IDM headway of
        reaction plus braking at the comfortable deceleration, reaches the stop line at no more
        than its junction lane's speed limit (a stop, if its link is not a priority one) and
        can follow its leader: the bounds SUMO checks at insertion, with a margin.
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
                    end_speed = link.speed if link.major else 0.0
                    room = max(self.edge_length[edge] - p.pos - STOP_MARGIN, 0.0)
                    v = min(v, _brake_from(end_speed, room, b, tau))
                    if leader is not None:
                        gap = max(leader.pos - self.length(leader) - p.pos - idm.min_gap, 0.0)
                        v = min(v, _brake_from(leader.speed, gap, b, tau))
                capped[p.vehicle] = dataclasses.replace(p, speed=v)
                leader = capped[p.vehicle]
        return [capped[p.vehicle] for p in placed]


def _brake_from(end_speed: float, room: float, decel: float, tau: float) -> float:
    """Highest speed from which reacting for ``tau`` s and braking at ``decel`` reaches
    ``end_speed`` within ``room`` m: the root of v tau + (v^2 - v_end^2) / 2b = room."""
    return max(-decel * tau + math.sqrt((decel * tau) ** 2 + end_speed**2 + 2 * decel * room), 0.0)
