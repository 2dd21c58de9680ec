"""Vehicle contact by the rectangle outline: the one collision rule of both backends.

A vehicle is the rectangle of its length and width around its centre, turned to its heading
(the outline highway-env draws, and the one the project's observation describes). Two vehicles
are in contact when their rectangles overlap by more than :data:`CONTACT_TOLERANCE_M` on every
separating axis. Each backend calls :func:`rectangles_overlap` after every simulation step, so
a contact ends the episode in the step it happens, on SUMO as on highway-env.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

#: Overlap depth, m, below which two rectangles only touch (float noise, not contact).
CONTACT_TOLERANCE_M = 1e-6


@dataclass(frozen=True)
class Outline:
    """A vehicle's rectangle: centre x, y [m], heading [rad, from east], length, width [m]."""

    x: float
    y: float
    psi: float
    length: float
    width: float

    @classmethod
    def from_front(
        cls, front_x: float, front_y: float, psi: float, length: float, width: float
    ) -> Outline:
        """The outline of a vehicle whose front bumper's middle is at (front_x, front_y)."""
        half = 0.5 * length
        return cls(front_x - half * math.cos(psi), front_y - half * math.sin(psi), psi,
                   length, width)  # fmt: skip


def contact_reach(a_length: float, a_width: float, b_length: float, b_width: float) -> float:
    """Largest centre distance, m, at which two such rectangles can still overlap."""
    return 0.5 * (math.hypot(a_length, a_width) + math.hypot(b_length, b_width))


def rectangles_overlap(a: Outline, b: Outline) -> bool:
    """True if the rectangles overlap by more than :data:`CONTACT_TOLERANCE_M`."""
    if math.hypot(b.x - a.x, b.y - a.y) > contact_reach(a.length, a.width, b.length, b.width):
        return False
    return overlap_by_axes(
        (a.x, a.y, math.cos(a.psi), math.sin(a.psi), 0.5 * a.length, 0.5 * a.width),
        (b.x, b.y, math.cos(b.psi), math.sin(b.psi), 0.5 * b.length, 0.5 * b.width),
    )


#: A rectangle as the separating-axes test takes it: centre x, y, cos and sin of the heading,
#: half length and half width.
Frame = tuple[float, float, float, float, float, float]


def overlap_by_axes(a: Frame, b: Frame) -> bool:
    """The separating-axes test of two rectangles (the two sides' directions of each)."""
    ax, ay, ca, sa, ha_l, ha_w = a
    bx, by, cb, sb, hb_l, hb_w = b
    dx, dy = bx - ax, by - ay
    for ux, uy in ((ca, sa), (-sa, ca), (cb, sb), (-sb, cb)):
        reach_a = ha_l * abs(ca * ux + sa * uy) + ha_w * abs(-sa * ux + ca * uy)
        reach_b = hb_l * abs(cb * ux + sb * uy) + hb_w * abs(-sb * ux + cb * uy)
        if reach_a + reach_b - abs(dx * ux + dy * uy) <= CONTACT_TOLERANCE_M:
            return False
    return True


#: A path's segment as :func:`segments_entry` walks it: start x, y, end x, y, length, m, and
#: middle x, y. A path's segments are worked out once and searched every reaction period.
Segment = tuple[float, float, float, float, float, float, float]


def path_segments(points: Sequence[tuple[float, float]]) -> list[Segment]:
    """A polyline's segments, in order; those of zero length are left out."""
    out: list[Segment] = []
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        seg = math.hypot(x1 - x0, y1 - y0)
        if seg != 0.0:
            out.append((x0, y0, x1, y1, seg, 0.5 * (x0 + x1), 0.5 * (y0 + y1)))
    return out


def path_entry(
    points: list[tuple[float, float]], box: Outline, inflate: float, horizon: float
) -> tuple[float, float, float] | None:
    """Where a polyline first enters ``box`` grown by ``inflate`` m.

    ``points`` start where the path's traveller is. Returns the distance along the path, m,
    and the path's direction there (unit x, y); None if the path does not enter the box
    within ``horizon`` m. A path that starts inside the box enters it at 0.
    """
    grown = (box.x, box.y, math.cos(box.psi), math.sin(box.psi), 0.5 * box.length + inflate,
             0.5 * box.width + inflate)  # fmt: skip
    return segments_entry(path_segments(points), grown, horizon)


def segments_entry(
    segments: Iterable[Segment], grown: Frame, horizon: float
) -> tuple[float, float, float] | None:
    """:func:`path_entry` on a path's :func:`path_segments` and the grown box's frame."""
    bx, by, c, s, hx, hy = grown
    radius = math.hypot(hx, hy)
    travelled = 0.0
    for x0, y0, x1, y1, seg, mx, my in segments:
        # A segment whose middle is farther from the box than both half-extents cannot meet it.
        if math.hypot(mx - bx, my - by) > 0.5 * seg + radius:
            travelled += seg
            if travelled > horizon:
                return None
            continue
        # The segment in the box's frame, clipped against the box (Liang-Barsky): the range
        # t_in..t_out of the segment's parameter inside the sides u = -hx, u = hx, then
        # v = -hy, v = hy. Written out side by side: most segments near the EV get here.
        rx0, ry0, rx1, ry1 = x0 - bx, y0 - by, x1 - bx, y1 - by
        ax, ay = rx0 * c + ry0 * s, -rx0 * s + ry0 * c
        du, dv = (rx1 * c + ry1 * s) - ax, (-rx1 * s + ry1 * c) - ay
        t_in, t_out = 0.0, 1.0
        if du == 0.0:
            if ax + hx < 0.0 or hx - ax < 0.0:
                t_in, t_out = 1.0, 0.0  # parallel to the sides, and outside
        elif du > 0.0:
            t = (ax + hx) / -du
            t_in = t if t > t_in else t_in
            t = (hx - ax) / du
            t_out = t if t < t_out else t_out
        else:
            t = (ax + hx) / -du
            t_out = t if t < t_out else t_out
            t = (hx - ax) / du
            t_in = t if t > t_in else t_in
        if t_in <= t_out:
            if dv == 0.0:
                if ay + hy < 0.0 or hy - ay < 0.0:
                    t_in, t_out = 1.0, 0.0
            elif dv > 0.0:
                t = (ay + hy) / -dv
                t_in = t if t > t_in else t_in
                t = (hy - ay) / dv
                t_out = t if t < t_out else t_out
            else:
                t = (ay + hy) / -dv
                t_out = t if t < t_out else t_out
                t = (hy - ay) / dv
                t_in = t if t > t_in else t_in
        if t_in <= t_out:
            at = travelled + t_in * seg
            return (at, (x1 - x0) / seg, (y1 - y0) / seg) if at <= horizon else None
        travelled += seg
        if travelled > horizon:
            return None
    return None
