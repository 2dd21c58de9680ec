"""The SUMO backend: the only module that imports libsumo.

One :class:`SumoBackend` owns the process's one libsumo simulation. It places the vehicles of
an episode, turns the five actions into SUMO lane and speed commands, advances the simulation
one action period at a time and reports what happened to the EV.

SUMO control modes of the EV (see SUMO's TraCI docs, "speed mode" and "lane change mode"):

* speed mode :data:`EGO_SPEED_MODE` = 6: the acceleration and deceleration limits are kept
  (so a new target speed is reached by a ramp, not a jump), while the safe-speed and
  right-of-way checks are off, so the EV does what the policy says and can really collide.
  SUMO then ignores the lanes' speed limits too: the backend commands the ladder speed capped
  by the limit of the EV's lane and by its approach to the next lane's
  (:func:`~sumo_acl.sim.physics.capped_speed`), before every simulation step.
* lane change mode :data:`EGO_LANE_CHANGE_MODE` = 0: SUMO makes no lane change of its own
  (strategic, cooperative, speed-gain, keep-right all off) and carries out the policy's
  requested changes without regard for other drivers, so a bad lane change can collide. The
  EV stays able to follow its route because a lane change on an approach is only accepted onto
  a lane that connects to the EV's exit (otherwise it is a no-op), and inside the junction
  lane changes are no-ops. ``--lanechange.duration`` makes every change a sideways manoeuvre
  of :data:`~sumo_acl.sim.physics.LANE_CHANGE_DURATION_S`.

Contacts are the backend's own: after every simulation step it reads the EV and the vehicles
near it (one context subscription) and tests their rectangles
(:func:`~sumo_acl.sim.contact.rectangles_overlap`); SUMO's collision check is off. SVs keep
SUMO's IDM and junction model, and the backend adds what that model leaves out: an SV whose
path the EV blocks inside the junction brakes (:meth:`SumoBackend._react`). Each SV's
acceleration is subscribed to when it is in the scene and read once a simulation step for
the hard-braking count (:mod:`~sumo_acl.sim.braking`); only an SV braking hard is looked up
further.

SUMO draws nothing at random here: the vehicle types have no driver imperfection (sigma 0) and
no speed deviation, and every vehicle is inserted at an explicit lane, position and speed drawn
from the env's seeded generator. SUMO's own seed therefore does not matter, and a reset can
remove and re-add vehicles instead of reloading the simulation (measured in
``scripts/bench_env.py``: well under a millisecond against about 11 ms for a reload).
"""

from __future__ import annotations

import contextlib
import gc
import itertools
import math
import os
import sys
import tempfile
import weakref
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import libsumo
import numpy as np

from sumo_acl.netgen import JunctionSpec, Movement, movements, network_files
from sumo_acl.netgen.layout import read_layout
from sumo_acl.netgen.spec import arm_edges, arm_lanes, in_edge
from sumo_acl.scenario.schema import Scenario
from sumo_acl.sim.braking import hard_braking_limit, hard_braking_radius
from sumo_acl.sim.contact import (
    Frame,
    Segment,
    contact_reach,
    overlap_by_axes,
    path_segments,
    segments_entry,
)
from sumo_acl.sim.events import SimulatorFault, StepEvents
from sumo_acl.sim.physics import LANE_CHANGE_DURATION_S, capped_speed, lane_change_min_speed
from sumo_acl.sim.placement import EGO_ID, Placement, PlacementDrawer, links_of
from sumo_acl.sumo_home import binary

SV_TYPE = "sv"
#: Steady traffic replaces an SV this far before the end of its exit arm, m, at the latest.
STEADY_EXIT_MARGIN_M = 0.01
EGO_TYPE = "ego"
EGO_SPEED_MODE = 6
EGO_LANE_CHANGE_MODE = 0
#: SVs keep the lane they were placed on (it serves their movement), as on highway-env: with
#: lane changes lasting ``--lanechange.duration``, SUMO's own changes of an SV slid it into a
#: neighbour in 2 of 300 random-policy episodes at N_sv = 6.
SV_LANE_CHANGE_MODE = 0
#: Insertion rounds before a reset gives up on a scene that SUMO will not accept.
MAX_INSERTION_ROUNDS = 50
#: SUMO's insertion checks minus "junction": that one refuses a vehicle that could not stop
#: at a junction it may have to yield at; our draws are capped to a stoppable speed instead.
INSERTION_CHECKS = "leaderGap followerGap stop arrivalSpeed speedLimit"
#: Emergency deceleration of the EV, m/s^2: high, so that SUMO never clips a commanded stop.
EGO_EMERGENCY_DECEL = 20.0
#: Surrogate safety measures the EV's SSM device computes (SUMO's names).
SSM_MEASURES = "TTC PET"
#: What the backend reads of the EV and of the vehicles near it after every simulation step
#: (one context subscription: SUMO picks the near vehicles in C++).
NEAR_VARS = (libsumo.VAR_POSITION, libsumo.VAR_ANGLE, libsumo.VAR_SPEED, libsumo.VAR_LANE_ID,
             libsumo.VAR_LANEPOSITION)  # fmt: skip
# The same ids as module globals: the step loop reads them every simulation step.
VAR_POSITION, VAR_ANGLE, VAR_SPEED, VAR_LANE_ID, VAR_LANEPOSITION = NEAR_VARS
#: What the backend reads of each SV after every simulation step, for the hard-braking count
#: (one variable subscription per SV; the near vehicles' context reaches only a few metres).
SV_VARS = (libsumo.VAR_ACCELERATION,)
(VAR_ACCELERATION,) = SV_VARS
#: Margin, m, added to the front-to-front distance within which two vehicles can touch.
NEAR_MARGIN_M = 1.0
#: Lateral offset, m, from the lane centre beyond which the EV is mid-way through a change.
LATERAL_EPS_M = 1e-6
#: Path ahead of an SV, m, searched for the EV inside the junction (more than the stopping
#: distance from the speed limit at the comfortable deceleration, 21 m).
REACTION_HORIZON_M = 30.0
#: Time ahead, s, over which the EV's outline is carried on along its heading at its speed:
#: the space it will cross within the next second blocks an SV's path too.
REACTION_PREDICT_S = 1.0
#: How often an SV looks again at the EV in the junction, s: its braking is set for this long.
#: Drivers take longer to react (0.7-1.5 s); the EV's next second is foreseen besides.
REACTION_PERIOD_S = 0.3
#: Room kept in front of the EV by an SV that stops for it, m.
REACTION_STOP_GAP_M = 1.0
#: Lateral clearance, m, below which an SV passing the EV counts as blocked by it.
REACTION_CLEARANCE_M = 0.25
#: The EV counts as a leader to keep behind (its speed along the path is kept), not a car to
#: stop short of, when it drives along the SV's path within this angle, rad.
REACTION_ALONG_RAD = math.radians(30.0)
#: SUMO's default speed mode, and the same without its deceleration bound (bit 2): an SV
#: stopping for the EV may brake up to its emergency deceleration.
SV_SPEED_MODE = 31
SV_BRAKING_SPEED_MODE = SV_SPEED_MODE & ~4

#: One vehicle's subscribed values, by libsumo variable id.
Subscribed = dict[int, Any]

#: The backend that owns the process's simulation, held weakly: an env dropped without
#: ``close()`` must not keep the one simulation libsumo allows from every later env.
_owner: weakref.ref[SumoBackend] | None = None
_running = False
"""Whether libsumo has a simulation started and not closed (maybe by a dropped backend)."""


def _claim_simulation() -> None:
    """Make way for a new simulation: refused while an open backend lives, else closed."""
    global _running
    if _owner is not None and _owner() is not None:
        gc.collect()  # a dropped env in a reference cycle is not freed until collected
    if _owner is not None and _owner() is not None:
        raise RuntimeError(
            "libsumo runs one simulation per process and this process already has one "
            "open; close that env first, or run parallel envs in subprocesses "
            "(e.g. gymnasium.vector.AsyncVectorEnv)"
        )
    if _running:  # left by a backend that was dropped without close()
        with contextlib.suppress(*_LIBSUMO_ERRORS):
            libsumo.close()
        _running = False


@contextlib.contextmanager
def _quiet_stderr() -> Iterator[None]:
    """Silence SUMO's C++ stderr for the insertion step.

    A refused insertion prints an "Error" line, yet is expected (the placement is drawn
    again); real failures still raise TraCIException.
    """
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


@contextlib.contextmanager
def _captured_stderr() -> Iterator[list[str]]:
    """Capture SUMO's C++ stderr; the yielded list holds the text once the block is left.

    A failed start prints SUMO's reason there; it goes into our one-line error instead.
    """
    sys.stderr.flush()
    saved = os.dup(2)
    captured: list[str] = []
    with tempfile.TemporaryFile() as sink:
        try:
            os.dup2(sink.fileno(), 2)
            yield captured
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            captured.append(sink.read().decode(errors="replace"))


def _sumo_reason(stderr: str) -> str:
    """SUMO's error message, from its first "Error:" line on, as one line."""
    text = stderr[stderr.find("Error:") :] if "Error:" in stderr else stderr
    return " ".join(text.split()) or "no message"


class SimulationError(SimulatorFault):
    """libsumo failed; the message says in which call and why."""


#: Everything libsumo raises: a rejected command (TraCIException) and a simulation that is
#: gone (FatalTraCIError, e.g. closed underneath).
_LIBSUMO_ERRORS = (libsumo.TraCIException, libsumo.FatalTraCIError)


class _Faults:
    """Turn any libsumo error into a :class:`SimulationError` naming what was being done.

    A class, not a ``contextlib.contextmanager``: it wraps every step and observation, and a
    generator's set-up costs a microsecond each time.
    """

    __slots__ = ("during",)

    def __init__(self, during: str) -> None:
        self.during = during

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: type[BaseException] | None, err: BaseException | None,
                 traceback: object) -> None:  # fmt: skip
        if isinstance(err, _LIBSUMO_ERRORS):
            raise SimulationError(f"SUMO failed during {self.during}: {err}") from None


def near_radius(scenario: Scenario) -> float:
    """Radius, m, of the EV's context subscription.

    Fronts of two touching vehicles are at most their contact reach plus half of each length
    apart.
    """
    ego, sv = scenario.ego, scenario.traffic
    reach = contact_reach(ego.length, ego.width, sv.length, sv.width)
    return reach + 0.5 * (ego.length + sv.length) + NEAR_MARGIN_M


class _Limits(NamedTuple):
    """What the EV's speed cap needs of a lane on its way to an exit edge."""

    slowest: float
    """Lowest speed limit of the lane and those after it, m/s."""
    limit: float
    """The lane's speed limit, m/s."""
    next_limit: float | None
    """The next lane's speed limit, m/s (None: the last lane)."""
    length: float
    """The lane's length, m."""


@dataclass(frozen=True)
class LaneShape:
    """A lane's centre line and width, for drawing."""

    points: np.ndarray
    width: float


def _ssm_args() -> list[str]:
    """Options that give the EV (only) SUMO's SSM device, which measures and never acts.

    Its conflict log goes to the null device: the values are read from the running device
    (``getParameter``), so no file is left behind.
    """
    return ["--device.ssm.explicit", EGO_ID, "--device.ssm.measures", SSM_MEASURES,
            "--device.ssm.file", os.devnull]  # fmt: skip


def _sumo_command(scenario: Scenario, sumocfg: Path, gui: bool, ssm: bool = False) -> list[str]:
    # sumo-gui would otherwise wait for the user to press "play" before the first step.
    gui_args = ["--start", "true", "--quit-on-end", "true"] if gui else []
    ssm_args = _ssm_args() if ssm else []
    return [str(binary("sumo-gui" if gui else "sumo")), *gui_args, *ssm_args,
        "-c", str(sumocfg),
        "--step-length", repr(scenario.episode.step_length),
        # The backend checks the EV's contacts itself, by the rectangle outline each step
        # (SUMO's passenger-car outline is smaller and missed contacts); SUMO's own check would
        # only cost time, and SV-only contacts carry on as before.
        "--collision.check-junctions", "false",
        "--collision.action", "none",
        # Lane changes are manoeuvres of this duration, not 3.5 m jumps within one step.
        "--lanechange.duration", repr(LANE_CHANGE_DURATION_S),
        # No teleports: a vehicle must never vanish from a scene.
        "--time-to-teleport", "-1",
        "--seed", "0",
        "--insertion-checks", INSERTION_CHECKS,
        "--no-step-log", "true",
        "--no-warnings", "true",
        "--duration-log.disable", "true",
    ]  # fmt: skip


@dataclass(frozen=True)
class SafetyMeasures:
    """The EV's surrogate safety measures over an episode, from SUMO's SSM device.

    Each is the smallest value SUMO reported for any encounter of the EV in any simulation
    step (NaN: no encounter that gives the measure). SUMO computes TTC only while a collision
    course exists, and PET only once both vehicles have crossed a shared conflict point.
    """

    min_ttc: float
    """Minimum time-to-collision, s."""
    min_pet: float
    """Minimum post-encroachment time, s."""


class SumoBackend:
    """One libsumo simulation of a junction network, driven one action period at a time.

    With ``ssm`` the EV carries SUMO's SSM device (it only observes: trajectories are the
    same with and without it) and :meth:`safety_measures` reports its minima per episode; it
    is off by default because polling it each simulation step costs time.
    """

    def __init__(
        self,
        scenario: Scenario,
        junction: JunctionSpec,
        gui: bool = False,
        ssm: bool = False,
        braking: bool = False,
    ) -> None:
        global _owner
        _claim_simulation()
        self.scenario = scenario
        files = network_files(scenario.network.dir)
        self.spec = junction
        arm_names = [a.name for a in self.spec.arms]
        if scenario.network.ego_arm not in arm_names:
            raise ValueError(
                f"network.ego_arm = {scenario.network.ego_arm!r}: not an arm of "
                f"{files.folder}; arms: {', '.join(arm_names)}"
            )
        if gui and not os.environ.get("DISPLAY"):
            raise RuntimeError(
                "render_mode='human' opens sumo-gui, which needs a display, and DISPLAY is not "
                "set; use render_mode='rgb_array' for headless frames"
            )
        self._command = _sumo_command(scenario, files.sumocfg, gui, ssm)
        self._sumocfg = files.sumocfg
        self._start()
        _owner = weakref.ref(self)
        self._closed = False
        self._moves = movements(self.spec)
        self._lane_count = {e: libsumo.edge.getLaneNumber(e) for e in self._edge_ids()}
        self._edge_length = {e: libsumo.lane.getLength(f"{e}_0") for e in self._edge_ids()}
        self._lanes_to = self._connected_lanes()
        self._drawer = PlacementDrawer(
            scenario,
            self._lanes_to,
            self._edge_length,
            links_of(read_layout(files.net)),
            {e: libsumo.lane.getMaxSpeed(f"{e}_0") for e in self._approaches()},
            cut_to_road=junction.source is not None,
        )
        self._next_lane = self._lane_successors()
        self._lane_limit = {lane: libsumo.lane.getMaxSpeed(lane)
                            for lane in libsumo.lane.getIDList()}  # fmt: skip
        self._lane_length = {lane: libsumo.lane.getLength(lane)
                             for lane in libsumo.lane.getIDList()}  # fmt: skip
        self._near_radius = near_radius(scenario)
        ego_cfg, sv_cfg = scenario.ego, scenario.traffic
        self._ego_half = (0.5 * ego_cfg.length, 0.5 * ego_cfg.width)
        self._sv_half = (0.5 * sv_cfg.length, 0.5 * sv_cfg.width)
        self._reach = contact_reach(ego_cfg.length, ego_cfg.width, sv_cfg.length, sv_cfg.width)
        self._min_lc_speed = lane_change_min_speed(junction.lane_width)
        self._max_sim_steps = scenario.episode.max_sim_steps
        self._steps_per_action = scenario.episode.steps_per_action
        self._shape = {lane: [tuple(p) for p in libsumo.lane.getShape(lane)]
                       for lane in libsumo.lane.getIDList()}  # fmt: skip
        self._shape_length = {
            lane: sum(math.dist(a, b) for a, b in itertools.pairwise(shape))
            for lane, shape in self._shape.items()
        }
        self._geometry = {
            lane: (shape, [math.dist(a, b) for a, b in itertools.pairwise(shape)],
                   self._shape_length[lane], max(self._lane_length[lane], 1e-9))
            for lane, shape in self._shape.items()
        }  # fmt: skip
        """Per lane, for the path search: its shape, its segments' lengths, the shape's length
        and the lane's (at least 1e-9 m: a divisor)."""
        self._chains: dict[tuple[str, str], tuple[tuple[str, float], ...]] = {}
        """Per (lane, exit edge): the lanes after it and their shapes' lengths."""
        self._tails: dict[tuple[str, str, int, int], list[Segment]] = {}
        """Per (lane, exit edge, first shape point, lanes after it): a path's fixed segments."""
        self._limits_of: dict[tuple[str, str], _Limits] = {}
        self._slowest: dict[tuple[str, str], float] = {}
        self._reaction_steps = max(round(REACTION_PERIOD_S / scenario.episode.step_length), 1)
        self._reaction_due = 0
        self._braking: set[str] = set()
        """SVs stopping for the EV in the junction (their speed is commanded)."""
        self._sv_move: dict[str, Movement] = {}
        """Every vehicle's movement this episode (its exit edge: ``.edges[1]``)."""
        self._sv_exit: dict[str, str] = {}
        """Every vehicle's exit edge this episode (``.edges[1]`` builds it anew each time)."""
        self._ego_now: Subscribed = {}
        """The EV's subscribed values after the last simulation step it was in."""
        self._commanded = 0.0
        self._svs: list[str] = []
        self._placements: list[Placement] = []
        self._sim_steps = 0
        """SUMO steps since the reset: elapsed time from an integer count, not a subtraction
        of absolute times, so that it does not depend on how long the simulation has run."""
        self._ego_move: Movement | None = None
        self._ego_exit = ""
        self._speed_index = 0
        self._goal_pos = 0.0
        self._lane_shapes: list[LaneShape] | None = None
        self._ego_gone = False
        self._arrival_state: np.ndarray | None = None
        self._steady = scenario.traffic.mode == "steady"
        self._rng: np.random.Generator | None = None
        self._entered = 0
        """SVs that entered during this episode (steady traffic)."""
        self._n_sv = 0
        self._steady_svs: list[str] = []
        """Every SV of the episode still in the scene, as far as steady traffic knows."""
        self._entering: list[str] = []
        """SVs added and not yet given their lane-change mode (inserted at the next step)."""
        #: SV placements SUMO refused and that were drawn again, over the backend's life.
        self.insertion_retries = 0
        self.ssm = ssm
        self._min_ttc = math.inf
        self._min_pet = math.inf
        self._hard_limit = hard_braking_limit(scenario)
        self._hard_radius = hard_braking_radius(scenario, junction.speed_limit)
        self._hard_braked: set[str] = set()
        """SVs that braked harder than comfortable near the EV this episode."""
        self.braking = braking
        """Count them (the subscriptions cost about 15% of a step: evaluation only)."""

    # -- set-up ---------------------------------------------------------------------------

    def _start(self) -> None:
        global _running
        try:
            with _captured_stderr() as stderr:
                libsumo.start(self._command)
                _running = True
            self._configure_types()
        except _LIBSUMO_ERRORS:
            raise SimulationError(
                f"SUMO could not start on {self._sumocfg}: {_sumo_reason(''.join(stderr))}"
            ) from None

    def restart(self) -> None:
        """Close whatever is left of the simulation and start it again (after a fault)."""
        with contextlib.suppress(*_LIBSUMO_ERRORS):
            libsumo.close()
        self._start()
        self._svs, self._ego_gone = [], False

    def _edge_ids(self) -> list[str]:
        return arm_edges(self.spec)

    def _approaches(self) -> list[str]:
        """The approach edges (a one-way exit arm has none)."""
        return [in_edge(a.name) for a in self.spec.arms if arm_lanes(self.spec, a)[0]]

    def _configure_types(self) -> None:
        traffic, ego = self.scenario.traffic, self.scenario.ego
        vt = libsumo.vehicletype
        vt.setAccel(SV_TYPE, traffic.idm.accel)
        vt.setDecel(SV_TYPE, traffic.idm.decel)
        vt.setEmergencyDecel(SV_TYPE, traffic.idm.emergency_decel)
        vt.setTau(SV_TYPE, traffic.idm.tau)
        vt.setMinGap(SV_TYPE, traffic.idm.min_gap)
        vt.setLength(SV_TYPE, traffic.length)
        vt.setWidth(SV_TYPE, traffic.width)
        vt.setMaxSpeed(SV_TYPE, max(self.spec.speed_limit, traffic.spawn_speed[1]))
        vt.setAccel(EGO_TYPE, ego.accel)
        vt.setDecel(EGO_TYPE, ego.decel)
        vt.setEmergencyDecel(EGO_TYPE, max(EGO_EMERGENCY_DECEL, ego.decel))
        vt.setLength(EGO_TYPE, ego.length)
        vt.setWidth(EGO_TYPE, ego.width)
        vt.setMaxSpeed(EGO_TYPE, max(ego.target_speeds))
        # The EV's speed factor must be 1, or SUMO would scale the commanded target speeds.
        vt.setSpeedFactor(EGO_TYPE, 1.0)

    def _connected_lanes(self) -> dict[tuple[str, str], tuple[int, ...]]:
        """Lanes of each approach edge that connect to each exit edge."""
        result: dict[tuple[str, str], list[int]] = {}
        for edge in self._approaches():
            for index in range(self._lane_count[edge]):
                for link in libsumo.lane.getLinks(f"{edge}_{index}"):
                    to_edge = link[0].rsplit("_", 1)[0]
                    result.setdefault((edge, to_edge), []).append(index)
        return {k: tuple(sorted(set(v))) for k, v in result.items()}

    def _lane_successors(self) -> dict[tuple[str, str], str]:
        """(lane, exit edge) -> the next lane on the way to that exit (junction lanes too)."""
        out: dict[tuple[str, str], str] = {}
        for edge in self._approaches():
            for index in range(self._lane_count[edge]):
                lane = f"{edge}_{index}"
                for link in libsumo.lane.getLinks(lane):
                    to_lane, via = link[0], link[4]
                    exit_edge = to_lane.rsplit("_", 1)[0]
                    current, following = lane, via or to_lane
                    # Through the junction's internal lanes, one after the other.
                    while True:
                        out[(current, exit_edge)] = following
                        if following == to_lane:
                            break
                        current = following
                        links = libsumo.lane.getLinks(current)
                        following = (links[0][4] or links[0][0]) if links else to_lane
        return out

    # -- reset ----------------------------------------------------------------------------

    def _add(self, p: Placement, type_id: str, arrival_pos: str = "max") -> None:
        libsumo.vehicle.add(
            p.vehicle,
            p.movement.route_id,
            typeID=type_id,
            depart="now",
            departLane=str(p.lane),
            departPos=f"{p.pos:.6f}",
            departSpeed=f"{p.speed:.6f}",
            arrivalPos=arrival_pos,
        )

    def reset(self, rng: np.random.Generator, n_sv: int, task: str) -> None:
        """Start an episode: the EV on its arm with ``task``, and exactly ``n_sv`` SVs."""
        with _Faults("reset"):
            self._reset(rng, n_sv, task)

    def _reset(self, rng: np.random.Generator, n_sv: int, task: str) -> None:
        for vehicle in libsumo.vehicle.getIDList():
            # libsumo fails the next step on a removed vehicle's variable subscription.
            libsumo.vehicle.unsubscribe(vehicle)
            libsumo.vehicle.remove(vehicle)
        for vehicle in libsumo.simulation.getPendingVehicles():
            libsumo.vehicle.remove(vehicle)
        ego_cfg = self.scenario.ego
        ego = self._drawer.draw_ego(rng, self._moves, task)
        placed = [ego]
        pending: list[str] = [f"sv{i}" for i in range(n_sv)]
        # SUMO itself ends the EV's trip at the goal: arrival is then one cheap check a step.
        self._goal_pos = ego_cfg.goal_position(self._edge_length[ego.movement.edges[1]])
        self._add(ego, EGO_TYPE, arrival_pos=f"{self._goal_pos:.6f}")
        for _ in range(MAX_INSERTION_ROUNDS):
            for vehicle in pending:
                placed.append(self._drawer.draw_sv(rng, vehicle, self._moves, placed))
            placed = self._drawer.cap_speeds(placed)
            for p in placed:
                if p.vehicle in pending:
                    self._add(p, SV_TYPE)
            with _quiet_stderr():
                libsumo.simulationStep()
            # A refused vehicle is either still pending or, when its depart speed cannot be
            # met, discarded by SUMO: both count as not inserted.
            failed = {p.vehicle for p in placed} - set(libsumo.vehicle.getIDList())
            self.insertion_retries += len(failed)
            if EGO_ID in failed:
                raise SimulationError("SUMO did not insert the EV at its drawn start")
            if not failed:
                break
            # Drawn again, never dropped.
            for vehicle in libsumo.simulation.getPendingVehicles():
                libsumo.vehicle.remove(vehicle)
            placed = [p for p in placed if p.vehicle not in failed]
            pending = sorted(failed)
        else:
            raise SimulationError(
                f"SUMO would not insert {len(pending)} SVs after {MAX_INSERTION_ROUNDS} rounds"
            )
        self._svs = [f"sv{i}" for i in range(n_sv)]
        self._placements = placed
        self._rng = rng
        self._n_sv = n_sv
        self._entered = 0
        self._entering = []
        self._steady_svs = list(self._svs)
        self._sv_move = {p.vehicle: p.movement for p in placed}
        self._sv_exit = {p.vehicle: p.movement.edges[1] for p in placed}
        self._braking = set()
        self._reaction_due = 0
        self._ego_move = ego.movement
        self._ego_exit = ego.movement.edges[1]
        libsumo.vehicle.setSpeedMode(EGO_ID, EGO_SPEED_MODE)
        libsumo.vehicle.setLaneChangeMode(EGO_ID, EGO_LANE_CHANGE_MODE)
        for sv in self._svs:
            libsumo.vehicle.setLaneChangeMode(sv, SV_LANE_CHANGE_MODE)
            if self.braking:
                libsumo.vehicle.subscribe(sv, SV_VARS)
        self._hard_braked = set()
        self._speed_index = ego_cfg.start_speed_index
        self._commanded = ego_cfg.target_speeds[self._speed_index]
        libsumo.vehicle.setSpeed(EGO_ID, self._commanded)
        libsumo.vehicle.subscribeContext(
            EGO_ID, libsumo.CMD_GET_VEHICLE_VARIABLE, self._near_radius, NEAR_VARS
        )
        self._ego_now = libsumo.vehicle.getContextSubscriptionResults(EGO_ID)[EGO_ID]
        self._sim_steps = 0
        self._ego_gone = False
        self._arrival_state = None
        self._min_ttc = self._min_pet = math.inf

    # -- step -----------------------------------------------------------------------------

    def step(self, action: int) -> StepEvents:
        """Apply ``action`` (0 left, 1 keep, 2 right, 3 slower, 4 faster) for one period."""
        with _Faults("a step"):
            return self._step(action)

    def _lane_targets(self, directions: tuple[int, ...]) -> list[int | None]:
        """The lane a change one lane over in each direction would go to, None for a no-op.

        The checks all directions share (and their libsumo read) are made once.
        """
        none: list[int | None] = [None] * len(directions)
        if self._ego_gone:
            return none
        ego = self._ego_now
        road, index = str(ego[VAR_LANE_ID]).rsplit("_", 1)
        if road.startswith(":"):
            return none  # inside the junction: no lane change
        if float(ego[VAR_SPEED]) < self._min_lc_speed:
            return none  # too slow to move sideways by a lane in the manoeuvre's time
        with _Faults("reading the EV's lateral position"):
            if abs(libsumo.vehicle.getLateralLanePosition(EGO_ID)) > LATERAL_EPS_M:
                return none  # a change is still under way
        assert self._ego_move is not None
        if road == self._ego_move.edges[0]:
            allowed = self._lanes_to[self._ego_move.edges]
        else:
            allowed = tuple(range(self._lane_count[road]))
        return [int(index) + d if int(index) + d in allowed else None for d in directions]

    def lane_options(self) -> tuple[bool, bool]:
        """Whether a lane change to the left and to the right would start now (not no-ops)."""
        left, right = self._lane_targets((+1, -1))  # SUMO lane indices grow to the left
        return left is not None, right is not None

    def _lane_change(self, direction: int) -> int | None:
        """Request a change one lane over; the target lane index, or None for a no-op."""
        (target,) = self._lane_targets((direction,))
        if target is not None:
            libsumo.vehicle.changeLane(EGO_ID, target, self.scenario.episode.action_period)
        return target

    def _lane_change_started(self, start_lane: str) -> bool:
        """Whether SUMO began the requested change (it may not, e.g. at the stop line)."""
        if self._ego_gone:
            return False
        lane = str(self._ego_now[VAR_LANE_ID])
        return lane != start_lane or (
            abs(libsumo.vehicle.getLateralLanePosition(EGO_ID)) > LATERAL_EPS_M
        )

    def _touches(self, near: dict[str, Subscribed]) -> bool:
        """Whether the EV's rectangle overlaps a near vehicle's after this step.

        The rule of :func:`~sumo_acl.sim.contact.rectangles_overlap`, written out on SUMO's
        values: it runs every simulation step a vehicle is near.
        """
        ego = near[EGO_ID]
        ego_half, ego_half_width = self._ego_half
        x, y = ego[VAR_POSITION]
        # SUMO: front bumper, degrees clockwise from north -> centre, radians from east.
        psi = math.radians(90.0 - ego[VAR_ANGLE])
        c, s = math.cos(psi), math.sin(psi)
        ex, ey = x - ego_half * c, y - ego_half * s
        half, half_width = self._sv_half
        reach = self._reach
        for vid, values in near.items():
            if vid == EGO_ID:
                continue
            x, y = values[VAR_POSITION]
            psi = math.radians(90.0 - values[VAR_ANGLE])
            vc, vs = math.cos(psi), math.sin(psi)
            vx, vy = x - half * vc, y - half * vs
            if math.hypot(vx - ex, vy - ey) <= reach and overlap_by_axes(
                (ex, ey, c, s, ego_half, ego_half_width), (vx, vy, vc, vs, half, half_width)
            ):
                return True
        return False

    def _slowest_ahead(self, lane: str, exit_edge: str) -> float:
        """Lowest speed limit of ``lane`` and the lanes after it to ``exit_edge``, m/s."""
        key = (lane, exit_edge)
        if key not in self._slowest:
            following = self._next_lane.get(key)
            ahead = math.inf if following is None else self._slowest_ahead(following, exit_edge)
            self._slowest[key] = min(self._lane_limit[lane], ahead)
        return self._slowest[key]

    def _limits(self, key: tuple[str, str]) -> _Limits:
        """What the speed cap needs of a (lane, exit edge), worked out once."""
        limits = self._limits_of.get(key)
        if limits is None:
            lane, exit_edge = key
            following = self._next_lane.get(key)
            limits = self._limits_of[key] = _Limits(
                self._slowest_ahead(lane, exit_edge),
                self._lane_limit[lane],
                None if following is None else self._lane_limit[following],
                self._lane_length[lane],
            )
        return limits

    def _cap_speed(self, target: float) -> None:
        """Command the ladder speed ``target``, capped by this lane's and the next's limits."""
        ego = self._ego_now
        key = (ego[VAR_LANE_ID], self._ego_exit)
        slowest, limit, next_limit, length = self._limits_of.get(key) or self._limits(key)
        if target <= slowest:
            speed = target  # no limit ahead binds: nothing to compute
        else:
            speed = capped_speed(
                target,
                limit,
                next_limit,
                length - float(ego[VAR_LANEPOSITION]),
                self.scenario.ego.decel,
                self.scenario.episode.step_length,
            )
        if speed != self._commanded:
            self._commanded = speed
            libsumo.vehicle.setSpeed(EGO_ID, speed)

    def _step(self, action: int) -> StepEvents:
        ego_cfg = self.scenario.ego
        target_lane: int | None = None
        start_lane = str(self._ego_now[VAR_LANE_ID])
        if action == 0:
            target_lane = self._lane_change(+1)  # SUMO lane indices grow to the left
        elif action == 2:
            target_lane = self._lane_change(-1)
        elif action in (3, 4):
            index = self._speed_index + (1 if action == 4 else -1)
            self._speed_index = min(max(index, 0), len(ego_cfg.target_speeds) - 1)
        # Looked up per call, not once: a recorder may wrap them (tests, scripts/bench_env.py).
        simulation, step = libsumo.simulation, libsumo.simulationStep
        near_of = libsumo.vehicle.getContextSubscriptionResults
        sv_values = libsumo.vehicle.getAllSubscriptionResults
        hard_limit, measure = self._hard_limit, self.braking
        counted = len(self._hard_braked)
        arrived_number, arrived_ids = simulation.getArrivedNumber, simulation.getArrivedIDList
        outcome = None
        # The last period is cut at t_max, so that an episode never runs past it.
        steps = min(self._steps_per_action, self._max_sim_steps - self._sim_steps)
        lane_changed = False
        # The cap can bind this period only if a lane ahead is slower than the target.
        target = ego_cfg.target_speeds[self._speed_index]
        capping = target > self._slowest_ahead(start_lane, self._ego_exit)
        if not capping and self._commanded != target:
            self._commanded = target
            libsumo.vehicle.setSpeed(EGO_ID, target)
        steady, ssm = self._steady, self.ssm
        for k in range(steps):
            if capping:
                self._cap_speed(target)
            if steady:
                self._keep_traffic_steady()
            step()
            self._sim_steps += 1
            braking = [sv for sv, values in sv_values().items()
                       if values[VAR_ACCELERATION] < hard_limit] if measure else ()  # fmt: skip
            if arrived_number() and EGO_ID in arrived_ids():
                outcome = "success"
                if braking:
                    self._note_hard_braking(braking)  # by the EV's last position
                self._arrive()
                break
            near = near_of(EGO_ID)
            ego_now = self._ego_now = near[EGO_ID]
            if braking:
                self._note_hard_braking(braking)
            if k == 0 and target_lane is not None:
                lane_changed = self._lane_change_started(start_lane)
            if len(near) > 1 and self._touches(near):
                outcome = "collision"
                if ssm:
                    self._poll_ssm()
                break
            if ssm:
                self._poll_ssm()
            if ego_now[VAR_LANE_ID].startswith(":"):
                # Drivers look again every reaction period, from the step the EV entered on.
                self._reaction_due -= 1
                if self._reaction_due <= 0:
                    self._reaction_due = self._reaction_steps
                    self._react()
            elif self._reaction_due or self._braking:
                self._reaction_due = 0
                self._release(self._braking)
        return StepEvents(
            outcome=outcome,  # type: ignore[arg-type]
            lane_changed=lane_changed,
            ego_speed=float(self._ego_now[VAR_SPEED]),
            elapsed=self._sim_steps * self.scenario.episode.step_length,
            hard_braking=len(self._hard_braked) - counted,
        )

    def _note_hard_braking(self, svs: list[str]) -> None:
        """Count the SVs braking hard in this step whose centre is near the EV's."""
        ex, ey = self._state_of(self._ego_now, self.scenario.ego.length)[:2]
        half = 0.5 * self.scenario.traffic.length
        for sv in svs:
            if sv in self._hard_braked:
                continue
            x, y = libsumo.vehicle.getPosition(sv)
            # SUMO: front bumper, degrees clockwise from north -> centre.
            psi = math.radians(90.0 - libsumo.vehicle.getAngle(sv))
            cx, cy = x - half * math.cos(psi), y - half * math.sin(psi)
            if math.hypot(cx - ex, cy - ey) <= self._hard_radius:
                self._hard_braked.add(sv)

    def _keep_traffic_steady(self) -> None:
        """Before a simulation step: replace the SVs that could leave the scene during it.

        Such an SV (its front within two steps' travel at full acceleration of the end of its
        exit arm: SUMO ends a route a little before the lane's end) is removed now and a new
        one added at the far end of a drawn approach arm; SUMO inserts that one in the coming
        step, so every step ends with N_sv SVs. Any SV gone otherwise is replaced too.
        """
        present = set(libsumo.vehicle.getIDList())
        for sv in [v for v in self._entering if v in present]:
            libsumo.vehicle.setLaneChangeMode(sv, SV_LANE_CHANGE_MODE)  # as at reset
            # Only once inserted: a pending vehicle's subscribed values are SUMO's invalid
            # value, -2^30.
            if self.braking:
                libsumo.vehicle.subscribe(sv, SV_VARS)
            self._entering.remove(sv)
        dt, accel = self.scenario.episode.step_length, self.scenario.traffic.idm.accel
        here = [v for v in self._steady_svs if v in present]
        for sv in list(here):
            road = libsumo.vehicle.getRoadID(sv)
            if road != self._sv_move[sv].edges[1]:
                continue
            travel = 2.0 * (libsumo.vehicle.getSpeed(sv) * dt + accel * dt * dt)
            if libsumo.vehicle.getLanePosition(sv) + travel >= self._edge_length[road]:
                libsumo.vehicle.unsubscribe(sv)  # as at reset
                libsumo.vehicle.remove(sv)
                here.remove(sv)
        owed = self._n_sv - len(here) - len(self._entering)
        if owed <= 0:
            return
        gone = set(self._steady_svs) - set(here) - set(self._entering)
        self._braking -= gone
        self._steady_svs = [v for v in self._steady_svs if v not in gone]
        positions = [
            (libsumo.vehicle.getRoadID(v), libsumo.vehicle.getLaneIndex(v),
             libsumo.vehicle.getLanePosition(v), libsumo.vehicle.getSpeed(v))
            for v in here
        ]  # fmt: skip
        assert self._rng is not None, "reset() first"
        for _ in range(owed):
            name = f"svE{self._entered}"
            p = self._drawer.draw_entry(self._rng, name, self._moves, positions)
            if p is None:
                continue  # its entry is taken: it comes at a later step
            self._entered += 1
            self._add(p, SV_TYPE)
            self._svs.append(name)
            self._steady_svs.append(name)
            self._entering.append(name)
            self._sv_move[name] = p.movement
            self._sv_exit[name] = p.movement.edges[1]
            self._placements.append(p)
            positions.append((p.movement.edges[0], p.lane, p.pos, p.speed))

    def _followers(self, lane: str, exit_edge: str) -> tuple[tuple[str, float], ...]:
        """The lanes after ``lane`` on the way to ``exit_edge``, with their shapes' lengths."""
        key = (lane, exit_edge)
        chain = self._chains.get(key)
        if chain is None:
            out = []
            following = self._next_lane.get(key)
            while following is not None:
                out.append((following, self._shape_length[following]))
                following = self._next_lane.get((following, exit_edge))
            chain = self._chains[key] = tuple(out)
        return chain

    def _path_ahead(self, lane: str, pos: float, exit_edge: str) -> list[Segment]:
        """Segments of a vehicle's path from its lane position on, through the junction.

        Only the first, partial segment depends on the position; the others are worked out
        once per lane, exit edge, first shape point and number of lanes after it.
        """
        shape, lengths, shape_length, lane_length = self._geometry[lane]
        # Lane positions run along the lane's length, which may differ from its drawn shape.
        start = pos * shape_length / lane_length
        s = start
        first: list[Segment] = []
        tail_from = len(shape) - 1  # past the drawn shape: the path starts at its end
        for index, seg in enumerate(lengths):
            if s <= seg:
                (ax, ay), (bx, by) = shape[index], shape[index + 1]
                t = s / seg if seg else 0.0
                # path_segments of (the point at s, b), written out.
                px, py = ax + t * (bx - ax), ay + t * (by - ay)
                part = math.hypot(bx - px, by - py)
                if part != 0.0:
                    first = [(px, py, bx, by, part, 0.5 * (px + bx), 0.5 * (py + by))]
                tail_from = index + 1
                break
            s -= seg
        length = shape_length - start
        followers = self._chains.get((lane, exit_edge)) or self._followers(lane, exit_edge)
        count = 0
        for _, following_length in followers:
            if length >= REACTION_HORIZON_M:
                break
            length += following_length
            count += 1
        key = (lane, exit_edge, tail_from, count)
        tail = self._tails.get(key)
        if tail is None:
            points = shape[tail_from:]
            for following, _ in followers[:count]:
                points = points + self._shape[following]
            tail = self._tails[key] = path_segments(points)
        return first + tail if first else tail

    def _react(self) -> None:
        """SVs whose path the EV blocks inside the junction brake to stop short of it.

        SUMO's junction model lets a vehicle with right of way drive on when a yielding one
        cuts in: it brakes only for foes that entered the junction before it. A driver brakes
        for a car across their path, or about to cross it, while they can; this feeds SUMO
        that: every reaction period, the nearest point at which the SV's path meets the EV's
        outline now or within the next second, and a deceleration for the period that stops
        the SV short of it (or keeps it behind the EV where the EV drives along its path).
        """
        vehicle = libsumo.vehicle
        ego_cfg, traffic = self.scenario.ego, self.scenario.traffic
        ego_now = self._ego_now
        # The EV's outline (Outline.from_front's arithmetic, on plain floats).
        x, y = ego_now[VAR_POSITION]
        # SUMO: front bumper, degrees clockwise from north -> radians from east.
        psi = math.radians(90.0 - float(ego_now[VAR_ANGLE]))
        c, s = math.cos(psi), math.sin(psi)
        half = 0.5 * ego_cfg.length
        box_x, box_y = x - half * c, y - half * s
        ego_speed = float(ego_now[VAR_SPEED])
        # Where the EV is and where it will be: a driver sees a car moving into their path.
        # The outline carried on along its heading sweeps one longer rectangle, grown by the
        # SVs' half width and the clearance.
        ahead = ego_speed * REACTION_PREDICT_S
        inflate = 0.5 * traffic.width + REACTION_CLEARANCE_M
        swept: Frame = (box_x + 0.5 * ahead * c, box_y + 0.5 * ahead * s, c, s,
                        0.5 * (ego_cfg.length + ahead) + inflate,
                        0.5 * ego_cfg.width + inflate)  # fmt: skip
        along_min = math.cos(REACTION_ALONG_RAD)
        period = self._reaction_steps * self.scenario.episode.step_length
        present = set(vehicle.getIDList())
        blocked: set[str] = set()
        for sv in self._svs:
            if sv not in present:
                continue
            lane = vehicle.getLaneID(sv)
            exit_edge = self._sv_exit[sv]
            if (lane, exit_edge) not in self._next_lane:
                continue  # on its exit lane: past the junction
            pos = vehicle.getLanePosition(sv)
            if self._lane_length[lane] - pos > REACTION_HORIZON_M:
                continue  # the junction is beyond its horizon
            speed = vehicle.getSpeed(sv)
            entry = segments_entry(self._path_ahead(lane, pos, exit_edge), swept,
                                   REACTION_HORIZON_M)  # fmt: skip
            if entry is None:
                continue
            distance, ux, uy = entry
            # Along the path (a merge), the EV is a leader to keep behind; across it, a car to
            # stop short of.
            along = ux * c + uy * s
            leader_speed = ego_speed * along if along > along_min else 0.0
            if speed <= leader_speed:
                continue
            room = distance - REACTION_STOP_GAP_M
            decel = traffic.idm.emergency_decel
            if room > 0.0:
                decel = min(decel, (speed * speed - leader_speed * leader_speed) / (2.0 * room))
            if sv not in self._braking:
                vehicle.setSpeedMode(sv, SV_BRAKING_SPEED_MODE)
            vehicle.slowDown(sv, max(speed - decel * period, 0.0), period)
            blocked.add(sv)
        self._release(self._braking - blocked, present)
        self._braking = blocked

    def _release(self, svs: set[str], present: set[str] | None = None) -> None:
        """Hand the SVs' speed back to SUMO's car-following model."""
        present = set(libsumo.vehicle.getIDList()) if present is None else present
        for sv in svs & present:
            libsumo.vehicle.setSpeed(sv, -1)
            libsumo.vehicle.setSpeedMode(sv, SV_SPEED_MODE)
        self._braking = self._braking - svs

    def _arrive(self) -> None:
        """The EV reached its goal within this step, and SUMO removed it.

        Its state then is the last one carried on by one step at its speed (the exit lane is
        straight).
        """
        self._ego_gone = True
        state = self._state_of(self._ego_now, self.scenario.ego.length)
        dt = self.scenario.episode.step_length
        state[0] += state[2] * dt * math.cos(state[3])
        state[1] += state[2] * dt * math.sin(state[3])
        self._arrival_state = state

    def _poll_ssm(self) -> None:
        # The device reports only its open encounters, which close (and are forgotten) as the
        # vehicles part: poll every simulation step and keep the minimum.
        ttc = libsumo.vehicle.getParameter(EGO_ID, "device.ssm.minTTC")
        pet = libsumo.vehicle.getParameter(EGO_ID, "device.ssm.minPET")
        if ttc:
            self._min_ttc = min(self._min_ttc, float(ttc))
        if pet:
            self._min_pet = min(self._min_pet, float(pet))

    def safety_measures(self) -> SafetyMeasures:
        """The EV's SSM minima since the reset (needs ``ssm=True``)."""
        if not self.ssm:
            raise RuntimeError("safety measures need the SSM device: create the env with ssm=True")

        def nan_if_none(value: float) -> float:
            return value if math.isfinite(value) else math.nan

        return SafetyMeasures(nan_if_none(self._min_ttc), nan_if_none(self._min_pet))

    # -- state ----------------------------------------------------------------------------

    def _centre_states(self, ids: list[str], length: float) -> np.ndarray:
        vehicle = libsumo.vehicle
        position, angle, speed = vehicle.getPosition, vehicle.getAngle, vehicle.getSpeed
        half = 0.5 * length
        rows = []
        for vid in ids:
            x, y = position(vid)
            # SUMO: front bumper, degrees clockwise from north -> centre, radians from east.
            psi = math.radians(90.0 - angle(vid))
            rows.append((x - half * math.cos(psi), y - half * math.sin(psi), speed(vid), psi))
        # One array from the rows: filling an array row by row costs a microsecond a row.
        return np.array(rows, dtype=np.float64).reshape(len(ids), 4)

    @staticmethod
    def _state_of(values: Subscribed, length: float) -> np.ndarray:
        """Centre x, y, speed, psi from subscribed front position, angle and speed."""
        x, y = values[VAR_POSITION]
        psi = math.radians(90.0 - values[VAR_ANGLE])
        half = 0.5 * length
        return np.array(
            [x - half * math.cos(psi), y - half * math.sin(psi), values[VAR_SPEED], psi]
        )

    def ego_state(self) -> np.ndarray:
        """The EV's centre x, y [m], speed [m/s], heading psi [rad] in the world frame."""
        if self._arrival_state is not None:  # SUMO has removed it within the arrival step
            return self._arrival_state.copy()
        return self._state_of(self._ego_now, self.scenario.ego.length)

    def sv_states(self) -> np.ndarray:
        """(n, 4) states of the SVs still in the simulation, in SV id order."""
        with _Faults("reading the SVs' states"):
            present = set(libsumo.vehicle.getIDList())
            self._svs = [v for v in self._svs if v in present]
            return self._centre_states(self._svs, self.scenario.traffic.length)

    def movements(self) -> tuple[Movement | None, list[Movement | None]]:
        """The EV's and the SVs' movements (last :meth:`sv_states` order), None if crossed.

        A vehicle on its exit arm has crossed the junction: it has right of way over no one.
        """
        assert self._ego_move is not None, "reset() first"
        with _Faults("reading the SVs' roads"):
            svs = [m if libsumo.vehicle.getRoadID(v) != m.edges[1] else None
                   for v in self._svs for m in (self._sv_move[v],)]  # fmt: skip
        ego_lane = str(self._ego_now.get(VAR_LANE_ID, ""))
        past = self._ego_gone or ego_lane.rsplit("_", 1)[0] == self._ego_exit
        return (None if past else self._ego_move), svs

    @property
    def placements(self) -> list[Placement]:
        """Where this episode's vehicles started."""
        return list(self._placements)

    def lane_shapes(self) -> list[LaneShape]:
        """Every lane's centre line (normal and junction-internal), for drawing."""
        if self._lane_shapes is None:
            self._lane_shapes = [
                LaneShape(np.asarray(libsumo.lane.getShape(lane)), libsumo.lane.getWidth(lane))
                for lane in libsumo.lane.getIDList()
            ]
        return self._lane_shapes

    def vehicle_boxes(self) -> list[tuple[np.ndarray, float, float, bool]]:
        """(centre x, y, speed, psi), length, width, is_ego of every vehicle, for drawing."""
        boxes = []
        if not self._ego_gone:
            boxes.append((self.ego_state(), self.scenario.ego.length, self.scenario.ego.width,
                          True))  # fmt: skip
        t = self.scenario.traffic
        boxes.extend((s, t.length, t.width, False) for s in self.sv_states())
        return boxes

    def close(self) -> None:
        """End the simulation; safe to call more than once."""
        global _owner, _running
        if self._closed:
            return
        self._closed = True
        if _owner is not None and _owner() is self:
            _owner = None
        with contextlib.suppress(*_LIBSUMO_ERRORS):  # already gone after a fault
            libsumo.close()
        _running = False
