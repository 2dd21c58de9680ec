"""An independent check of the envs' collisions: vehicle rectangles overlapped every 0.1 s step.

The recorder wraps the simulator's step (``libsumo.simulationStep`` on SUMO, ``Road.step`` on
highway-env). After every simulation step it builds each vehicle's oriented rectangle from what
the simulator reports (SUMO: front position, angle, length and width; highway-env: centre,
heading, ``LENGTH`` and ``WIDTH``) and notes the first step at which the EV's rectangle
overlaps another's. Its geometry (numpy, separating axes) shares no code with the env's.

Used by the tests and by ``scripts/studies/fidelity_audit.py``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

EGO = "ego"
#: Overlap depth below which two rectangles count as touching only, m (float noise).
TOUCH_TOLERANCE = 1e-6
#: Half the size of the default junction's box around its centre, m (stop lines at ~7.2 m).
JUNCTION_HALF_M = 7.5
#: Headings closer than this count as aligned (rear or side contacts), degrees.
ALIGNED_DEG = 20.0


def corners(cx: float, cy: float, psi: float, length: float, width: float) -> np.ndarray:
    """(4, 2) corners of a rectangle centred at (cx, cy) heading ``psi`` (rad from east)."""
    d = np.array([math.cos(psi), math.sin(psi)])
    n = np.array([-d[1], d[0]])
    c = np.array([cx, cy])
    hl, hw = 0.5 * length, 0.5 * width
    return np.array([c + hl * d + hw * n, c - hl * d + hw * n, c - hl * d - hw * n,
                     c + hl * d - hw * n])  # fmt: skip


def overlap_depth(a: np.ndarray, b: np.ndarray) -> float:
    """Penetration depth of two convex quads (> 0: they overlap), by separating axes."""
    depth = math.inf
    for poly in (a, b):
        for i in range(4):
            edge = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-edge[1], edge[0]]) / np.hypot(*edge)
            pa, pb = a @ axis, b @ axis
            depth = min(depth, min(pa.max(), pb.max()) - max(pa.min(), pb.min()))
    return float(depth)


@dataclass
class Contact:
    """The EV's first overlap in an episode."""

    step: int
    """Simulation steps since the reset at which the overlap was first seen."""
    other: str
    depth: float
    """Greatest depth of the overlap with ``other`` over the episode, m."""
    ego_box: np.ndarray
    other_box: np.ndarray

    @property
    def kinds(self) -> set[str]:
        """How the rectangles met: ``rear``, ``side``, ``corner`` (at an angle), ``junction``."""
        e, o = self.ego_box.mean(axis=0), self.other_box.mean(axis=0)
        de = self.ego_box[0] - self.ego_box[1]  # along the EV, front minus back
        do = self.other_box[0] - self.other_box[1]
        angle = math.degrees(math.acos(np.clip(de @ do / np.hypot(*de) / np.hypot(*do), -1, 1)))
        out = set()
        if max(abs(e[0]), abs(e[1])) < JUNCTION_HALF_M:
            out.add("junction")
        if ALIGNED_DEG < angle < 180.0 - ALIGNED_DEG:
            out.add("corner")
        else:
            u = de / np.hypot(*de)
            lon, lat = abs((o - e) @ u), abs((o - e) @ np.array([-u[1], u[0]]))
            out.add("rear" if lon > lat else "side")
        return out


@dataclass
class Recorder:
    """Counts simulation steps since :meth:`start` and records the EV's first overlap."""

    step: int = 0
    active: bool = False
    contact: Contact | None = None
    boxes: list[tuple[str, np.ndarray]] = field(default_factory=list)

    def start(self) -> None:
        """Call right after ``env.reset``: step 0 is the reset's scene."""
        self.step, self.active, self.contact = 0, True, None

    def observe(self, boxes: list[tuple[str, np.ndarray]]) -> None:
        """Record one simulation step's rectangles (the EV's id is ``EGO``)."""
        if not self.active:
            return
        self.step += 1
        self.boxes = boxes
        ego = next((b for vid, b in boxes if vid == EGO), None)
        if ego is None:
            return
        for vid, box in boxes:
            if vid == EGO:
                continue
            depth = overlap_depth(ego, box)
            if depth > TOUCH_TOLERANCE:
                if self.contact is None:
                    self.contact = Contact(self.step, vid, depth, ego, box)
                elif self.contact.other == vid:
                    self.contact.depth = max(self.contact.depth, depth)


def sumo_boxes() -> list[tuple[str, np.ndarray]]:
    """Every SUMO vehicle's rectangle from its front position, angle, length and width."""
    import libsumo

    v = libsumo.vehicle
    out = []
    for vid in v.getIDList():
        x, y = v.getPosition(vid)
        psi = math.radians(90.0 - v.getAngle(vid))
        length, width = v.getLength(vid), v.getWidth(vid)
        cx, cy = x - 0.5 * length * math.cos(psi), y - 0.5 * length * math.sin(psi)
        out.append((vid, corners(cx, cy, psi, length, width)))
    return out


def highway_boxes(road: Any, ego: Any, svs: list[Any]) -> list[tuple[str, np.ndarray]]:
    """Every highway-env vehicle's rectangle (world frame: y up) from centre and heading."""
    names = {id(ego): EGO} | {id(sv): f"sv{i}" for i, sv in enumerate(svs)}
    out = []
    for veh in road.vehicles:
        x, y = veh.position
        out.append((names.get(id(veh), "?"), corners(x, -y, -veh.heading, veh.LENGTH, veh.WIDTH)))
    return out


@contextmanager
def recording_sumo() -> Iterator[Recorder]:
    """Record every ``libsumo.simulationStep`` while the block runs."""
    import libsumo

    rec = Recorder()
    original: Callable[..., Any] = libsumo.simulationStep

    def step(*args: Any) -> Any:
        result = original(*args)
        rec.observe(sumo_boxes())
        return result

    libsumo.simulationStep = step
    try:
        yield rec
    finally:
        libsumo.simulationStep = original


@contextmanager
def recording_highway(env: Any) -> Iterator[Recorder]:
    """Record every highway-env road step of ``env`` (a HighwayIntersection env)."""
    from highway_env.road.road import Road

    rec = Recorder()
    original = Road.step
    backend = env.unwrapped.backend

    def step(road: Any, dt: float) -> None:
        original(road, dt)
        rec.observe(highway_boxes(road, backend.ego, backend._svs))

    Road.step = step  # type: ignore[method-assign]
    try:
        yield rec
    finally:
        Road.step = original  # type: ignore[method-assign]


@dataclass
class EpisodeCheck:
    """One episode's env outcome against the recorder's first overlap."""

    outcome: str
    reported_step: int | None
    """Simulation step of the env's collision (None: none reported)."""
    contact: Contact | None

    @property
    def verdict(self) -> str:
        """``ok``, ``missed`` (overlap, no collision), ``late``, ``early`` or ``false``."""
        if self.contact is None:
            return "false" if self.reported_step is not None else "ok"
        if self.reported_step is None:
            return "missed"
        if self.reported_step > self.contact.step:
            return "late"
        if self.reported_step < self.contact.step:
            return "early"
        return "ok"


def run_checked(
    env: Any,
    rec: Recorder,
    seed: int,
    n_sv: int,
    policy: Callable[[np.ndarray], int],
    step_length: float,
    task: str | None = None,
) -> EpisodeCheck:
    """One episode of ``policy``; the recorder must wrap the env's simulator."""
    options: dict[str, Any] = {"n_sv": n_sv}
    if task is not None:
        options["task"] = task
    obs, _ = env.reset(seed=seed, options=options)
    rec.start()
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        if terminated or truncated:
            break
    rec.active = False
    reported = round(info["time"] / step_length) if info["outcome"] == "collision" else None
    return EpisodeCheck(info["outcome"], reported, rec.contact)


@contextmanager
def after_each_step(backend: str, fn: Callable[[], None]) -> Iterator[None]:
    """Call ``fn`` after every simulation step of the ``"sumo"`` or ``"highway"`` backend."""
    if backend == "sumo":
        import libsumo

        original: Callable[..., Any] = libsumo.simulationStep

        def step(*args: Any) -> Any:
            result = original(*args)
            fn()
            return result

        libsumo.simulationStep = step
        try:
            yield
        finally:
            libsumo.simulationStep = original
        return
    from highway_env.road.road import Road

    road_step = Road.step

    def hw_step(road: Any, dt: float) -> None:
        road_step(road, dt)
        fn()

    Road.step = hw_step  # type: ignore[method-assign]
    try:
        yield
    finally:
        Road.step = road_step  # type: ignore[method-assign]
