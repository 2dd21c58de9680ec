"""A junction path for highway-env that is a straight piece and a circular arc, tangent-joined.

Two lanes that meet at an angle are joined by one circular arc only if the arc's two tangent
lengths (from each lane end to where the lane lines cross) are equal: a symmetric turn. On a
junction whose arms are off right angles they differ, and the path is a straight piece along
the longer side, of the difference in length, then the arc (or the arc, then the straight
piece). Position and heading are continuous everywhere; the curvature steps at the join, as
on any arc-and-line road. highway-env's ``PolyLane`` would approximate such a path by points
and its 1 m resampling kinks the heading; this lane is exact.
"""

from __future__ import annotations

import numpy as np
from highway_env.road.lane import AbstractLane, CircularLane, LineType, StraightLane


class TurnLane(AbstractLane):
    """Two highway-env lanes in sequence, ``first`` then ``second``, as one lane.

    ``first`` ends where ``second`` starts, in the same heading (checked). Longitudinal
    coordinates run over both; positions before the start and past the end continue the
    first and the second piece.
    """

    def __init__(
        self,
        first: StraightLane | CircularLane,
        second: StraightLane | CircularLane,
        width: float,
        line_types: tuple[LineType, LineType],
        speed_limit: float,
        priority: int,
    ) -> None:
        super().__init__()
        gap = float(np.linalg.norm(first.position(first.length, 0) - second.position(0, 0)))
        kink = abs(np.remainder(first.heading_at(first.length) - second.heading_at(0) + np.pi,
                                2 * np.pi) - np.pi)  # fmt: skip
        if gap > 1e-6 or kink > 1e-6:
            raise ValueError(f"TurnLane: the pieces do not join (gap {gap:g} m, kink {kink:g})")
        self.first, self.second = first, second
        self.join = float(first.length)
        """Longitudinal coordinate where the second piece starts, m."""
        self.length = self.join + float(second.length)
        self.width = width
        self.line_types = list(line_types)
        self.speed_limit = speed_limit
        self.priority = priority
        self.forbidden = False

    def position(self, longitudinal: float, lateral: float) -> np.ndarray:
        """World position at ``longitudinal`` along the path, ``lateral`` to its left."""
        if longitudinal < self.join:
            return self.first.position(longitudinal, lateral)
        return self.second.position(longitudinal - self.join, lateral)

    def heading_at(self, longitudinal: float) -> float:
        """Heading of the centre line at ``longitudinal``, rad."""
        if longitudinal < self.join:
            return float(self.first.heading_at(longitudinal))
        return float(self.second.heading_at(longitudinal - self.join))

    def width_at(self, longitudinal: float) -> float:
        """The lane width (constant), m."""
        return self.width

    def local_coordinates(self, position: np.ndarray) -> tuple[float, float]:
        """(longitudinal, lateral) of a world position.

        On the second piece's side of its start line (the normal at the join, which both
        pieces share) the position is on the second piece, else on the first.
        """
        s2, r2 = self.second.local_coordinates(position)
        if s2 >= 0.0:
            return self.join + float(s2), float(r2)
        s1, r1 = self.first.local_coordinates(position)
        return float(s1), float(r1)
