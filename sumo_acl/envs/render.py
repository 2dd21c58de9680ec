"""Headless top-down drawing of lanes and vehicles as an RGB array (no GUI toolkit needed)."""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

#: Image side, pixels.
SIZE_PX = 480
#: Colours (RGB).
GRASS = (96, 140, 84)
ROAD = (90, 90, 96)
EGO = (220, 40, 40)
SV = (50, 110, 230)


def _paint_box(
    img: np.ndarray,
    grid: tuple[np.ndarray, np.ndarray],
    centre: tuple[float, float],
    heading: float,
    half_length: float,
    half_width: float,
    colour: tuple[int, int, int],
) -> None:
    xs, ys = grid
    dx, dy = xs - centre[0], ys - centre[1]
    c, s = np.cos(heading), np.sin(heading)
    inside = (np.abs(dx * c + dy * s) <= half_length) & (np.abs(-dx * s + dy * c) <= half_width)
    img[inside] = colour


class TopDownRenderer:
    """Draws a square window of the world frame centred on the junction."""

    def __init__(self, extent_m: float) -> None:
        self.extent = extent_m
        scale = 2.0 * extent_m / SIZE_PX
        coords = (np.arange(SIZE_PX) + 0.5) * scale - extent_m
        # Image rows go down, world y goes up.
        self.grid = np.meshgrid(coords, coords[::-1])
        self._background: np.ndarray | None = None

    def set_lanes(self, lanes: Sequence[tuple[np.ndarray, float]]) -> None:
        """Paint the road from lane centre lines (points (k, 2), width m), once."""
        img = np.empty((SIZE_PX, SIZE_PX, 3), dtype=np.uint8)
        img[:] = GRASS
        for points, width in lanes:
            for a, b in itertools.pairwise(points):
                seg = b - a
                length = float(np.hypot(*seg))
                if length < 1e-9:
                    continue
                mid = (a + b) / 2.0
                _paint_box(img, self.grid, (mid[0], mid[1]), float(np.arctan2(seg[1], seg[0])),
                           length / 2.0 + width / 2.0, width / 2.0, ROAD)  # fmt: skip
        self._background = img

    def draw(self, vehicles: Sequence[tuple[np.ndarray, float, float, bool]]) -> np.ndarray:
        """A frame with vehicles given as ((x, y, speed, psi), length, width, is_ego)."""
        if self._background is None:
            raise RuntimeError("set_lanes() must be called before draw()")
        img = self._background.copy()
        for state, length, width, is_ego in vehicles:
            _paint_box(img, self.grid, (state[0], state[1]), state[3], length / 2.0,
                       width / 2.0, EGO if is_ego else SV)  # fmt: skip
        return img
