"""highway-env's junction behaviour, without its gridlock.

highway-env's ``RegulatedRoad`` resolves every predicted conflict of two vehicles by stopping
the one of lower lane priority (on a tie, the one behind), re-deciding twice a second. Its
conflict prediction looks 3 s ahead at constant speed, so a minor-road SV often learns it must
yield only once it is inside the junction, across the path of the priority SV. That SV's IDM
then takes the yielding SV as its leader (highway-env's leader search counts any vehicle
within the lane's width / 2 + 1 m) and stops behind it, while the yielding SV keeps waiting
for it: both stand still until the episode ends (``reports/reward3_highway_probe.md``). With
the EV held back at N_sv = 6, some SV stood still for 8 s or more in 18 of 60 test scenes on
highway-env and in none on SUMO (``scripts/studies/fidelity_audit.py gridlock``).

:class:`JunctionRoad` keeps highway-env's rules and adds two against that gridlock:

* A vehicle does not yield to a vehicle whose leader it is. Stopping it cannot let the other
  pass, which waits behind it; it clears the other's path instead, as a driver already in the
  junction does, and as SUMO lets a vehicle that has entered the junction leave it.
* A vehicle predicts its path (for the conflict test) from where it is. highway-env's
  prediction measures the distance along the lane the vehicle is on but lays it along the
  vehicle's route, which has already dropped that lane within half a car length of its end:
  an SV waiting at its stop line predicted itself up to a lane length further on, on its exit
  arm, and stopped the SVs there (:class:`PathVehicle`).
* An SV's IDM gap to a leader on the next lane of its path is measured along its path.
  highway-env's leader search looks at the next lanes (our backend turns that on, as SUMO's
  followers see a leader that has entered the junction) but measures the gap by projecting
  the leader onto the follower's own lane: an SV at its stop line saw one on its exit arm,
  80 m on, a few metres ahead and would not start (:class:`PathVehicle`).
* Two SVs that are each other's leader (they met crossing, where the rules above failed to
  keep them apart) do not both wait: the one that has priority (``respect_priorities``)
  follows the next vehicle on its lane instead, and drives on. SVs do not collide with each
  other in either backend (SUMO's collision action is "none" in ours), so it passes.
"""

from __future__ import annotations

from typing import Any

from highway_env.road.regulation import RegulatedRoad
from highway_env.road.road import LaneIndex
from highway_env.vehicle.controller import ControlledVehicle, MDPVehicle


class PathVehicle:
    """A highway-env vehicle whose predicted path and IDM gaps start where it is."""

    road: Any
    position: Any
    lane: Any
    lane_index: LaneIndex
    route: list[LaneIndex] | None

    def _path(self) -> list[LaneIndex]:
        """The lanes ahead: the one it is on, then its route's (explicit lane ids)."""
        route = self.route or []
        if route and route[0][:2] == self.lane_index[:2]:
            return list(route)
        return [self.lane_index, *route]

    def predict_trajectory_constant_speed(self, times: Any) -> tuple[Any, Any]:
        """Positions and headings at ``times`` s at constant speed, along its path."""
        s = self.lane.local_coordinates(self.position)[0]
        path, network, speed = self._path(), self.road.network, self.speed  # type: ignore[attr-defined]
        pos_heads = [
            network.position_heading_along_route(path, s + speed * t, 0, self.lane_index)
            for t in times
        ]
        return tuple(zip(*pos_heads, strict=False))  # type: ignore[return-value]

    def lane_distance_to(self, other: Any, lane: Any = None) -> float:
        """Signed distance to ``other`` along ``lane``, or along its path if none is given.

        On its own lane, highway-env's value; on a later lane of its path, the rest of its
        lane plus the lanes between; elsewhere, highway-env's projection onto its lane.
        """
        if not other:
            return float("nan")
        lane = lane or self.lane
        s_self = lane.local_coordinates(self.position)[0]
        if lane is self.lane:
            network, ahead = self.road.network, 0.0
            for k, index in enumerate(self._path()[:PATH_LANES_SEARCHED]):
                on = lane if k == 0 else network.get_lane(index)
                s, lateral = on.local_coordinates(other.position)
                if on.on_lane(other.position, s, lateral, margin=1):
                    return ahead + s - s_self
                ahead += on.length
            # not on its path: highway-env's projection onto its lane
        return lane.local_coordinates(other.position)[0] - s_self


def _is_sv(v: Any) -> bool:
    """An SV: driven by the IDM and the yielding rules (the EV is an ``MDPVehicle``)."""
    return isinstance(v, ControlledVehicle) and not isinstance(v, MDPVehicle)


#: The lanes of its path on which a vehicle's IDM gap to a leader is measured: its own, the
#: junction path and the exit (the lanes highway-env's connected-lane leader search reaches).
PATH_LANES_SEARCHED = 3


class JunctionRoad(RegulatedRoad):
    """``RegulatedRoad`` without gridlock: no vehicle waits for one that waits for it."""

    def neighbour_vehicles(
        self, vehicle: Any, lane_index: LaneIndex | None = None
    ) -> tuple[Any, Any]:
        """The vehicles just ahead of and behind ``vehicle`` on ``lane_index``.

        highway-env's search, except that an SV with priority does not take as its leader an
        SV whose leader it is.
        """
        front, rear = self._neighbours(vehicle, lane_index)
        if (
            front is not None
            and _is_sv(vehicle)
            and _is_sv(front)
            and self.respect_priorities(vehicle, front) is front
            and self._neighbours(front, front.lane_index)[0] is vehicle
        ):
            front = self._leader_without(vehicle, lane_index, front)
        return front, rear

    def _leader_without(self, vehicle: Any, lane_index: LaneIndex | None, skipped: Any) -> Any:
        """The leader highway-env's search finds for ``vehicle`` if ``skipped`` were not there."""
        at = self.vehicles.index(skipped)
        del self.vehicles[at]
        try:
            return self._neighbours(vehicle, lane_index)[0]
        finally:
            self.vehicles.insert(at, skipped)

    def _neighbours(self, vehicle: Any, lane_index: LaneIndex | None) -> tuple[Any, Any]:
        """highway-env's leader and follower search."""
        return super().neighbour_vehicles(vehicle, lane_index)

    def enforce_road_rules(self) -> None:
        """Release the vehicles whose yielding is over, then resolve every conflict."""
        for v in self.vehicles:
            if getattr(v, "is_yielding", False):
                if v.yield_timer >= self.YIELD_DURATION * self.REGULATION_FREQUENCY:
                    v.target_speed = v.lane.speed_limit
                    delattr(v, "color")
                    v.is_yielding = False
                else:
                    v.yield_timer += 1
        n = len(self.vehicles)
        for i in range(n - 1):
            for j in range(i + 1, n):
                if self._conflicting(i, j):
                    self._give_way(self.vehicles[i], self.vehicles[j])

    def _conflicting(self, i: int, j: int) -> bool:
        """Whether vehicles ``i`` and ``j`` may conflict (highway-env's prediction)."""
        return bool(self.is_conflict_possible(self.vehicles[i], self.vehicles[j]))

    def _give_way(self, v1: Any, v2: Any) -> None:
        """Stop the one of ``v1``, ``v2`` that yields, unless the other follows it."""
        yielding = self.respect_priorities(v1, v2)
        if not isinstance(yielding, ControlledVehicle) or isinstance(yielding, MDPVehicle):
            return  # highway-env's rule: the EV (an MDPVehicle) is never made to yield
        other = v2 if yielding is v1 else v1
        if self.neighbour_vehicles(other)[0] is yielding:
            return  # the other waits behind it: it must clear the way, not wait for it
        yielding.color = self.YIELDING_COLOR
        yielding.target_speed = 0
        yielding.is_yielding = True
        yielding.yield_timer = 0
