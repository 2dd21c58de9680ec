"""The backend-neutral Gymnasium env: spaces, options, observation, reward, episode end.

A backend owns the simulator; this class holds the MDP that is the same on every backend.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Protocol, SupportsFloat, cast

import gymnasium as gym
import numpy as np

from sumo_acl.envs.observation import (
    N_COLS,
    N_ROWS,
    ApproachFrame,
    approach_frame,
    arrival_value,
    build_observation,
)
from sumo_acl.envs.reward import reward_terms
from sumo_acl.netgen import JunctionSpec, check_network_files, load_spec, network_files
from sumo_acl.netgen.family import FAMILY_FILE, members
from sumo_acl.netgen.layout import read_layout
from sumo_acl.netgen.spec import KINDS, ArmSpec, Movement, arm_lanes, arm_tasks, in_edge
from sumo_acl.scenario import MAX_SV, Scenario, load_scenario
from sumo_acl.sim.events import SimulatorFault, StepEvents
from sumo_acl.typedconfig import ConfigError, check

TASKS: tuple[str, ...] = KINDS
ACTIONS = ("lane_left", "keep", "lane_right", "slower", "faster")
OPTION_KEYS = ("n_sv", "task", "network")
#: Right-of-way row values: the EV must yield to an SV on a priority link, which never slows
#: down for the junction (netconvert's state "M"), or to one whose own link yields too and
#: which slows to look (right before left, all-way stop, a major road's left turn).
YIELD_MAJOR = 1.0
YIELD_SLOWING = 0.5


class BackendMissingError(RuntimeError):
    """A backend's simulator package is not installed; the message says what to install."""


def _check_start_speeds(scenario: Scenario, junction: JunctionSpec) -> None:
    """Refuse start speeds above the network's limit (SUMO would refuse the insertion).

    On an imported junction, whose roads have their map's limits, a start speed is lowered to
    its lane's limit instead (:class:`sumo_acl.sim.placement.PlacementDrawer`).
    """
    if junction.source is not None:
        return
    ego = scenario.ego
    starts = {
        f"ego.target_speeds[{ego.start_speed_index}] (the EV's start speed)": (
            ego.target_speeds[ego.start_speed_index]
        ),
        "traffic.spawn_speed's upper end (the SVs' start speeds)": scenario.traffic.spawn_speed[1],
    }
    for what, speed in starts.items():
        if speed > junction.speed_limit:
            raise ValueError(
                f"{what} = {speed} m/s: above the network's speed limit "
                f"{junction.speed_limit} m/s ({junction.name}); lower it or use a faster network"
            )


def _check_start_distances(
    scenario: Scenario, junction: JunctionSpec, approach: dict[str, float]
) -> None:
    """Refuse a start range that lies wholly beyond an approach (``approach``: edge -> m).

    A start farther than the approach is long starts the vehicle at its far end; a range
    of which no part lies on the arm would start every vehicle there, unlike what it says.
    """
    ego_arm = scenario.network.ego_arm
    ranges = {
        "ego.start_distance": (scenario.ego.start_distance, [ego_arm]),
        "traffic.spawn_distance": (
            scenario.traffic.spawn_distance,
            [a.name for a in junction.arms if a.name != ego_arm],
        ),
    }
    for what, (distance, arms) in ranges.items():
        for arm in arms:
            length = approach.get(in_edge(arm), math.inf)
            if distance[0] > length:
                raise ValueError(
                    f"{what} = {list(distance)}: every start lies beyond arm {arm}'s approach, "
                    f"{length:.1f} m before the stop line on {junction.name}; lower its first "
                    "value (starts past an approach begin at its far end)"
                )


def network_tasks(scenario: Scenario) -> tuple[str, ...]:
    """The EV's tasks on the scenario's network (see ``IntersectionEnv.tasks``).

    () for a junction family, whose env draws each episode's task on the member it drew.
    """
    if is_family(scenario):
        return ()
    scenario, _ = resolve_ego_arm(scenario)
    return arm_tasks(load_spec(network_files(scenario.network.dir).spec), scenario.network.ego_arm)


def ego_arm(junction: JunctionSpec, scenario: Scenario, folder: Path) -> ArmSpec:
    """The arm the scenario's EV starts on; a one-line error if the network has none such."""
    name = scenario.network.ego_arm
    for arm in junction.arms:
        if arm.name == name:
            if not arm_lanes(junction, arm)[0]:
                raise ConfigError(
                    f"network.ego_arm = {name!r}: a one-way exit of the network {folder}; "
                    "the EV needs an approach"
                )
            return arm
    raise ConfigError(
        f"network.ego_arm = {name!r}: the network {folder} has no such arm; its arms: "
        f"{', '.join(a.name for a in junction.arms)}"
    )


def minor_arm(junction: JunctionSpec) -> ArmSpec:
    """The junction's first arm of the lowest priority: a minor road's (any, where all are equal).

    There the EV meets the junction's right of way, the paper's setting.
    """
    entering = [arm for arm in junction.arms if arm_lanes(junction, arm)[0]]
    low = min(arm.priority for arm in entering)
    return next(arm for arm in entering if arm.priority == low)


def resolve_ego_arm(scenario: Scenario) -> tuple[Scenario, str | None]:
    """The scenario with an EV arm its network has, and a one-line notice if it had to choose.

    The scenario's own ``network.ego_arm`` when the network has it; otherwise the network's
    minor arm (:func:`minor_arm`). A junction family is returned as it is: each member's arm is
    resolved by the env.
    """
    if is_family(scenario):
        return scenario, None
    files = network_files(scenario.network.dir)
    junction = load_spec(files.spec)
    name = scenario.network.ego_arm
    if any(arm.name == name for arm in junction.arms):
        return scenario, None
    arm = minor_arm(junction)
    notice = (
        f"network.ego_arm = {name!r}: the network {files.folder} has no such arm (its arms: "
        f"{', '.join(a.name for a in junction.arms)}); the EV starts on its minor arm "
        f"{arm.name!r} (choose with [network] ego_arm or --ego-arm)"
    )
    network = dataclasses.replace(scenario.network, ego_arm=arm.name)
    return dataclasses.replace(scenario, network=network), notice


def network_members(scenario: Scenario) -> tuple[str, ...]:
    """A junction family's member names, in the env's order (its ``network`` reset option).

    () for one network.
    """
    if not is_family(scenario):
        return ()
    return tuple(
        load_spec(network_files(sc.network.dir).spec).name for sc in member_scenarios(scenario)
    )


@dataclasses.dataclass(frozen=True)
class _Network:
    """One network an env can run on, checked, with what the env derives from it."""

    scenario: Scenario
    junction: JunctionSpec
    tasks: tuple[str, ...]
    approach: ApproachFrame
    space: gym.spaces.Box
    yields_to: dict[tuple[str, str], frozenset[tuple[str, str]]]
    """Per movement's (approach, exit) edges: the movements it must yield to."""
    major: frozenset[tuple[str, str]]
    """The movements on priority links (they never slow down for the junction)."""
    stop_radius: dict[str, float]
    """Per approach edge: the distance from the junction centre to its stop line, m (the arm
    length less the edge's length: netconvert cuts each edge at the junction's border)."""


def is_family(scenario: Scenario) -> bool:
    """Whether the scenario's ``network.dir`` is a junction family, not one network."""
    return (Path(scenario.network.dir) / FAMILY_FILE).is_file()


def member_scenarios(scenario: Scenario) -> list[Scenario]:
    """The scenario on each network it names: its network, or each member of its family."""
    if not is_family(scenario):
        return [scenario]
    folders = members(scenario.network.dir)
    if not folders:
        raise ValueError(f"network.dir = {scenario.network.dir}: a junction family with no member")
    return [
        dataclasses.replace(scenario, network=dataclasses.replace(scenario.network, dir=str(f)))
        for f in folders
    ]


def _network(scenario: Scenario) -> _Network:
    scenario, notice = resolve_ego_arm(scenario)
    if notice:
        gym.logger.warn(notice)
    files = network_files(scenario.network.dir)
    junction = load_spec(files.spec)
    check_network_files(files, junction)
    _check_start_speeds(scenario, junction)
    arm = ego_arm(junction, scenario, files.folder)
    layout = read_layout(files.net)
    _check_start_distances(scenario, junction, layout.edge_length)
    tasks = arm_tasks(junction, arm.name)
    yields_to, major, stop_radius = {}, frozenset(), {}
    if scenario.observation.right_of_way or scenario.observation.arrival:
        yields_to, major = layout.yields_to(), layout.major_movements()
        if junction.source is None:  # straight arms: the arm's length less the edge's
            stop_radius = {e: junction.arm_length - n for e, n in layout.edge_length.items()}
        else:  # an imported junction's roads bend: where its lanes end
            stop_radius = dict(layout.stop_radius)
    return _Network(
        scenario, junction, tasks, approach_frame(arm.angle, junction.arm_length),
        observation_space(scenario, junction), yields_to, major, stop_radius,
    )  # fmt: skip


def import_backend(module: str, package: str, requirement: str) -> Any:
    """Import a backend module, or say which package to install if its simulator is missing."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as err:
        raise BackendMissingError(
            f"this backend needs {package}, which is not installed ({err}); "
            f"install it with: pip install '{requirement}'"
        ) from None


class Backend(Protocol):
    """What the env needs of a simulator; failures raise :class:`.SimulatorFault`."""

    def reset(self, rng: np.random.Generator, n_sv: int, task: str) -> None:
        """Place the EV with ``task`` and exactly ``n_sv`` SVs."""

    def step(self, action: int) -> StepEvents:
        """Apply an action for one action period."""

    def ego_state(self) -> np.ndarray:
        """EV centre x, y, speed, psi."""

    def sv_states(self) -> np.ndarray:
        """(n, 4) SV centre x, y, speed, psi."""

    def movements(self) -> tuple[Movement | None, list[Movement | None]]:
        """The EV's and the SVs' movements (last ``sv_states()`` order), None if crossed.

        A vehicle on its exit arm has crossed the junction.
        """

    def lane_options(self) -> tuple[bool, bool]:
        """Whether a lane change left, right would start now (False: the action is a no-op)."""

    def restart(self) -> None:
        """Start the simulator afresh after a fault."""

    def close(self) -> None:
        """Release the simulator."""


def observation_space(scenario: Scenario, junction: JunctionSpec) -> gym.spaces.Box:
    """Bounds of the observation: the network's extent and the fastest vehicle, scaled."""
    extent = junction.arm_length + junction.lanes * junction.lane_width
    fastest = max(
        junction.speed_limit, scenario.traffic.spawn_speed[1], max(scenario.ego.target_speeds)
    )
    obs = scenario.observation
    scale = junction.arm_length if obs.frame == "approach" else obs.position_scale
    row = np.array(
        [extent / scale] * 2 + [fastest / obs.velocity_scale] * 2 + [1.0, 1.0],
        dtype=np.float32,
    )
    high = np.tile(row, (N_ROWS, 1))
    if obs.frame == "ego":  # a difference of two vehicles' positions or velocities
        high[1:, :4] *= 2.0
    low = -high
    if obs.clock:  # the share of the episode left, then zeros: all within [0, 1]
        low = np.vstack([low, np.zeros((1, N_COLS), dtype=np.float32)])
        high = np.vstack([high, np.ones((1, N_COLS), dtype=np.float32)])
    # Yield values 0, 0.5 or 1; arrivals in [0, 1]; lane flags 0 or 1.
    for extra in (obs.right_of_way, obs.arrival, obs.lanes):
        if extra:
            low = np.vstack([low, np.zeros((1, N_COLS), dtype=np.float32)])
            high = np.vstack([high, np.ones((1, N_COLS), dtype=np.float32)])
    return gym.spaces.Box(low=low, high=high, dtype=np.float32)


def resolve_scenario(scenario: Scenario | str | Path | None) -> Scenario:
    """A Scenario from an object, a TOML path, or None for ``scenarios/paper.toml``.

    An object built in code gets the checks of a loaded file (its bounds are not checked when
    it is made).
    """
    if isinstance(scenario, Scenario):
        if isinstance(scenario.network.dir, Path):  # a Path where a file has a string: welcome
            network = dataclasses.replace(scenario.network, dir=str(scenario.network.dir))
            scenario = dataclasses.replace(scenario, network=network)
        return check(scenario, "scenario")
    return load_scenario(scenario)


class IntersectionEnv(gym.Env[np.ndarray, np.int64]):
    """Shared part of the intersection envs; subclasses create the backend."""

    # Gymnasium declares metadata an instance variable, hence no ClassVar.
    metadata: dict[str, Any] = {"render_modes": ["rgb_array", "human"], "render_fps": 1}  # noqa: RUF012

    def __init__(
        self,
        scenario: Scenario | str | Path | None = None,
        render_mode: str | None = None,
        hard_braking: bool = False,
    ) -> None:
        self.hard_braking = hard_braking
        """Count the SVs the EV makes brake hard (``info["hard_braking"]``; costs time)."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode {render_mode!r}: allowed: None, "
                + ", ".join(repr(m) for m in self.metadata["render_modes"])
            )
        self.scenario = resolve_scenario(scenario)
        # The backend counts hard braking for the info or for a reward that prices it.
        self._measure_braking = hard_braking or self.scenario.reward.hard_braking != 0.0
        self.render_mode = render_mode
        self.action_space = gym.spaces.Discrete(len(ACTIONS))
        # One network, or a family of them: then each reset draws a member (seeded), and
        # ``scenario``, ``junction`` and ``tasks`` are the current member's.
        self.family: str | None = self.scenario.network.dir if is_family(self.scenario) else None
        """The junction family folder the networks are drawn from; None on one network."""
        self._networks = [_network(sc) for sc in member_scenarios(self.scenario)]
        self._member_index = {n.junction.name: k for k, n in enumerate(self._networks)}
        spaces = [n.space for n in self._networks]
        self.observation_space = gym.spaces.Box(
            low=np.minimum.reduce([b.low for b in spaces]),
            high=np.maximum.reduce([b.high for b in spaces]),
            dtype=np.float32,
        )
        self.junction: JunctionSpec
        self.tasks: tuple[str, ...]
        """The EV's tasks on this network: the movements its arm has, in TASKS order."""
        self._approach: ApproachFrame
        self._yields_to: dict[tuple[str, str], frozenset[tuple[str, str]]]
        self._major: frozenset[tuple[str, str]]
        self._stop_radius: dict[str, float]
        self._current = 0
        self._use(self._networks[0])
        self._backends: dict[int, Backend] = {}
        self._backend: Backend | None = None
        if self.shares_process:
            # Every member's backend at once: each is checked (a highway road the member's
            # turns cannot make is refused now, not mid-training), and none is rebuilt later.
            for k, network in enumerate(self._networks):
                self._use(network)
                try:
                    self._backends[k] = self._make_backend()
                except ValueError as err:
                    if self.family is None:
                        raise
                    raise ValueError(
                        f"family member {network.scenario.network.dir}: {err}"
                    ) from None
            self._use(self._networks[0])
        self._backend = self._backends.get(0) or self._make_backend()
        self._n_sv = 0
        self._task: str = self.tasks[0]
        self._done = True
        self._return = 0.0
        self._hard_braked = 0
        self._needs_restart = False
        self.faults = 0
        """Simulator faults met over the env's life (each lost one episode)."""

    #: Whether backends of several networks may live in one process (libsumo's may not).
    shares_process = False

    def _make_backend(self) -> Backend:
        raise NotImplementedError

    def _use(self, network: _Network) -> None:
        """Make ``network`` the env's current one (scenario, spec, tasks, frame)."""
        self.scenario = network.scenario
        self.junction = network.junction
        self.tasks = network.tasks
        self._approach = network.approach
        self._yields_to = network.yields_to
        self._major = network.major
        self._stop_radius = network.stop_radius

    @property
    def members(self) -> tuple[str, ...]:
        """The family's member names (the ``network`` reset option); one name on one network."""
        return tuple(self._member_index)

    def _draw_network(self, name: str | None) -> None:
        """A family's member for the next episode: ``name``, or from the env's seeded generator."""
        if name is None:
            k = int(self.np_random.integers(len(self._networks)))
        else:
            k = self._member_index[name]
        if k == self._current:
            return
        self._use(self._networks[k])
        if self.shares_process:
            self._backend = self._backends[k]
        else:  # one simulation per process: this network's replaces the last one's
            if self._backend is not None:
                self._backend.close()
                self._backend = None
            self._backend = self._make_backend()
        self._current = k
        self._network_changed()

    def _network_changed(self) -> None:
        """Hook: drop whatever was built for the previous network (a renderer)."""

    @property
    def backend(self) -> Backend:
        """The simulator backend (raises once the env is closed)."""
        self._check_open()
        return cast(Backend, self._backend)

    def _check_open(self) -> None:
        """Raise RuntimeError once the env is closed."""
        if self._backend is None:
            raise RuntimeError("the env is closed; make a new one")

    def _parse_options(self, options: dict[str, Any] | None) -> tuple[int, str]:
        options = dict(options or {})
        unknown = sorted(set(options) - set(OPTION_KEYS))
        if unknown:
            raise ValueError(f"reset options {unknown}: unknown; allowed: {', '.join(OPTION_KEYS)}")
        traffic = self.scenario.traffic
        n_sv = options.get("n_sv")
        if n_sv is None:
            n_sv = int(self.np_random.integers(traffic.n_sv_min, traffic.n_sv_max + 1))
        elif isinstance(n_sv, (bool, np.bool_)) or not isinstance(n_sv, (int, np.integer)):
            raise ValueError(f"reset option n_sv = {n_sv!r}: must be an integer in 0..{MAX_SV}")
        elif not 0 <= n_sv <= MAX_SV:
            raise ValueError(f"reset option n_sv = {n_sv}: must be in 0..{MAX_SV}")
        task = options.get("task")
        if task is None:
            task = self.tasks[int(self.np_random.integers(len(self.tasks)))]
        elif task not in self.tasks:
            raise ValueError(
                f"reset option task = {task!r}: allowed on this network (arm "
                f"{self.scenario.network.ego_arm}): {', '.join(self.tasks)}"
            )
        return int(n_sv), str(task)

    def _observe(self, elapsed: float = 0.0) -> np.ndarray:
        """The observation now, ``elapsed`` seconds into the episode (for the clock row)."""
        backend = self.backend
        left = 1.0 - elapsed / self.scenario.episode.t_max
        svs = backend.sv_states()
        settings = self.scenario.observation
        yields = arrivals = None
        if settings.right_of_way or settings.arrival:
            ego, others = backend.movements()
        if settings.right_of_way:
            # Only a vehicle still to cross the junction has right of way over another.
            first = self._yields_to.get(ego.edges, frozenset()) if ego else frozenset()
            yields = [self._yield_value(m, first) for m in others]
        if settings.arrival:
            arrivals = [
                arrival_value(self._to_stop_line(sv, m), float(sv[2]))
                for sv, m in zip(svs, others, strict=True)
            ]
        lanes = backend.lane_options() if settings.lanes else None
        return build_observation(
            backend.ego_state(), svs, settings, self._approach, left, yields, arrivals, lanes
        )

    def _to_stop_line(self, sv: np.ndarray, move: Movement | None) -> float | None:
        """Metres from an SV's front to its stop line (negative inside; None: it has crossed)."""
        if move is None:
            return None
        half = self.scenario.traffic.length / 2
        return float(np.hypot(sv[0], sv[1])) - self._stop_radius[move.edges[0]] - half

    def _yield_value(self, move: Movement | None, first: frozenset[tuple[str, str]]) -> float:
        """The right-of-way row's value for an SV on ``move`` (None: it has crossed)."""
        if move is None or move.edges not in first:
            return 0.0
        return YIELD_MAJOR if move.edges in self._major else YIELD_SLOWING

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; ``options`` may set ``n_sv`` (0..6), ``task`` and ``network``.

        ``network`` is a junction family's member name: the env then draws no member itself.
        """
        self._check_open()  # first: a closed env builds no member's backend
        if options is not None and not isinstance(options, dict):
            raise ValueError(
                f"reset options {options!r}: must be a dict (keys: {', '.join(OPTION_KEYS)})"
            )
        super().reset(seed=seed)
        name = (options or {}).get("network")
        if name is not None and name not in self._member_index:
            raise ValueError(f"reset option network = {name!r}: allowed: {', '.join(self.members)}")
        if self.family is not None:
            self._draw_network(name)
        self._n_sv, self._task = self._parse_options(options)
        draws = self.np_random.bit_generator.state
        if self._needs_restart:
            self.backend.restart()
            self._needs_restart = False
        try:
            self.backend.reset(self.np_random, self._n_sv, self._task)
        except SimulatorFault:
            # Once more on a fresh simulator, with the same draws; a second fault is raised.
            self.faults += 1
            self.backend.restart()
            self.np_random.bit_generator.state = draws
            self.backend.reset(self.np_random, self._n_sv, self._task)
        self._done = False
        self._return = 0.0
        self._hard_braked = 0
        obs = self._observe()
        if self.render_mode == "human":
            self.render()
        info = {"n_sv": self._n_sv, "task": self._task}
        if self.family is not None:
            info["network"] = self.junction.name
        return obs, info

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Apply one action for the action period."""
        self._check_open()  # a closed env says so, not "call reset()"
        if self._done:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        # A plain int in range is the common case, and cheap to tell; the rest is checked fully.
        if type(action) is not int or not 0 <= action < len(ACTIONS):
            self._check_action(action)
        episode = self.scenario.episode
        try:
            events = self.backend.step(int(action))
            obs = self._observe(events.elapsed)
        except SimulatorFault:
            self._done = True
            self._needs_restart = True
            self.faults += 1
            raise
        if events.outcome is None and events.elapsed >= episode.t_max - 1e-9:
            events = dataclasses.replace(events, outcome="timeout")
        terms = reward_terms(events, self._n_sv, episode.t_max, self.scenario.reward)
        reward = float(sum(terms.values()))
        self._return += reward
        self._hard_braked += events.hard_braking
        terminated = events.outcome in ("success", "collision", "offroad")
        truncated = events.outcome == "timeout"
        info: dict[str, Any] = {
            "reward_terms": terms,
            "time": events.elapsed,
            "n_sv": self._n_sv,
            "task": self._task,
            "lane_changed": events.lane_changed,
        }
        if self.hard_braking:
            # SVs braked harder than comfortable so far (sumo_acl.sim.braking): the final
            # step's is the episode's.
            info["hard_braking"] = self._hard_braked
        if terminated or truncated:
            self._done = True
            info["outcome"] = events.outcome
            info["episode_return"] = self._return
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def _check_action(self, action: Any) -> None:
        """Raise ValueError unless ``action`` is in the action space (bools are not)."""
        if isinstance(action, (bool, np.bool_)) or not self.action_space.contains(
            np.int64(action) if isinstance(action, (int, np.integer)) else action
        ):
            raise ValueError(
                f"action {action!r}: not in Discrete({len(ACTIONS)}); allowed: "
                + ", ".join(f"{i} {name}" for i, name in enumerate(ACTIONS))
            )

    def close(self) -> None:
        """Release the simulator; safe to call more than once."""
        # With shares_process the current backend is one of _backends; else _backends is empty.
        for backend in self._backends.values() or [self._backend]:
            if backend is not None:
                backend.close()
        self._backends = {}
        self._backend = None
