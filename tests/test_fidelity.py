"""What SUMO and highway-env do is what a car and its drivers would do (issue 13).

SVs brake for an EV that blocks their path in the junction; the EV keeps to the lanes' speed
limits and changes lanes over a duration, the same on both backends; and the smaller items:
a fresh EV row at success, ``lane_changed`` only for a real change, no step past ``t_max``,
start speeds that SUMO inserts at once.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from contact_recorder import after_each_step
from episode_runner import run_episode
from tracks import load_fixed

import sumo_acl
from sumo_acl.envs.observation import N_ROWS
from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.sim.physics import LANE_CHANGE_DURATION_S
from sumo_acl.typedconfig import ConfigError

BACKENDS = {"sumo": sumo_acl.SUMO_ENV_ID, "highway": sumo_acl.HIGHWAY_ENV_ID}
LEFT, KEEP, RIGHT, SLOWER, FASTER = 0, 1, 2, 3, 4
#: highway-env's steered lane change may end this much sooner or later than SUMO's, s
#: (measured 1.3-1.4 s against SUMO's 1.5 s at 4.5, 9 and 12 m/s).
LANE_CHANGE_TOLERANCE_S = 0.3
#: ... and be this far off SUMO's linear sideways profile at any step, m (measured up to 0.81 m
#: at 4.5 m/s, 0.54 m at 9 m/s, 0.36 m at 12 m/s: it steers into the change faster).
LANE_CHANGE_PROFILE_TOLERANCE_M = 0.9
#: Done once within this of one lane width sideways, m.
SETTLED_M = 0.1
#: SUMO ends a trip once the front is within its POSITION_EPS (0.1 m) of the arrival position.
ARRIVAL_EPS_M = 0.1 + 1e-3
#: Lane width of the default network, m.
LANE_WIDTH_M = 3.5


def scene(ego_distance: float, sv_distance: float, sv_speed: float, **episode: Any) -> Scenario:
    """The default scenario with the start distances and SV speed pinned."""
    s = load_scenario()
    return dataclasses.replace(
        s,
        ego=dataclasses.replace(s.ego, start_distance=(ego_distance, ego_distance)),
        traffic=dataclasses.replace(
            s.traffic, spawn_distance=(sv_distance, sv_distance), spawn_speed=(sv_speed, sv_speed)
        ),
        episode=dataclasses.replace(s.episode, **episode),
    )


def ev_probe(backend: str, env: gym.Env) -> Callable[[], tuple[float, ...] | None]:
    """EV centre x, y, speed, its lane's speed limit after a simulation step (None: gone)."""
    if backend == "sumo":
        import libsumo

        def sumo() -> tuple[float, ...] | None:
            if "ego" not in libsumo.vehicle.getIDList():
                return None
            x, y = libsumo.vehicle.getPosition("ego")
            lane = libsumo.vehicle.getLaneID("ego")
            return x, y, libsumo.vehicle.getSpeed("ego"), libsumo.lane.getMaxSpeed(lane)

        return sumo
    backend_obj = env.unwrapped.backend

    def highway() -> tuple[float, ...]:
        ev = backend_obj.ego  # the lane it follows: inside the junction paths overlap
        return ev.position[0], -ev.position[1], ev.speed, ev.followed_lane().speed_limit

    return highway


# -- SVs that react ----------------------------------------------------------------------------


def crossing_seed(env: gym.Env) -> int:
    """A seed whose one SV turns left from the east while the EV goes straight on lane 1."""
    for seed in range(100):
        env.reset(seed=seed, options={"n_sv": 1, "task": "straight"})
        ego, sv = env.unwrapped.backend.placements
        if sv.movement.route_id == "E_S" and ego.lane == 1:
            return seed
    raise AssertionError("no such seed")


def test_sv_brakes_for_the_ev_blocking_its_path_in_the_junction() -> None:
    import libsumo

    # The left turner has right of way (major road) and 15 m to its stop line at 7.6 m/s; the
    # EV, 36.7 m before its own, enters first at full speed. Before issue 13 SUMO's SV drove
    # on at its undisturbed speed into the EV's side.
    env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=scene(36.7, 15.0, 7.6))
    try:
        seed = crossing_seed(env)
        runs = {}
        for action in (FASTER, SLOWER):
            speeds: list[float] = []

            def sv_speed(out: list[float] = speeds) -> None:
                present = "sv0" in libsumo.vehicle.getIDList()
                out.append(libsumo.vehicle.getSpeed("sv0") if present else math.nan)

            with after_each_step("sumo", sv_speed):
                options = {"n_sv": 1, "task": "straight"}
                steps = run_episode(env, lambda obs, a=action: a, seed=seed, options=options)
            runs[action] = (steps[-1][4]["outcome"], np.array(speeds))
    finally:
        env.close()
    assert runs[FASTER][0] == "success"  # the SV let it through
    n = min(len(runs[FASTER][1]), len(runs[SLOWER][1]))
    slowed = runs[SLOWER][1][:n] - runs[FASTER][1][:n]
    assert np.nanmax(slowed) > 3.0  # it braked hard compared with the run without the EV


# -- the EV's physics --------------------------------------------------------------------------


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_ev_keeps_to_the_lane_speed_limits(backend: str) -> None:
    env = gym.make(BACKENDS[backend])
    samples: list[tuple[float, ...]] = []
    probe = ev_probe(backend, env)
    try:
        with after_each_step(backend, lambda: samples.append(p) if (p := probe()) else None):
            for task in ("right", "left"):
                for seed in range(3):
                    run_episode(
                        env, lambda obs: FASTER, seed=seed, options={"n_sv": 0, "task": task}
                    )
    finally:
        env.close()
    speed, limit = np.array([s[2] for s in samples]), np.array([s[3] for s in samples])
    assert np.all(speed <= limit + 1e-6)
    # Capped, not crawling: it takes the right turn (6.62 m/s) at close to its limit.
    assert np.max(speed[limit < 7.0]) > 0.9 * 6.62


def lane_change_profile(backend: str, pre: list[int]) -> tuple[float, bool, np.ndarray]:
    """Speed at the request, whether accepted, and the EV's sideways offsets per step."""
    env = gym.make(BACKENDS[backend])
    offsets: list[float] = []
    probe = ev_probe(backend, env)
    try:
        env.reset(seed=3, options={"n_sv": 0, "task": "straight"})
        for action in pre:
            env.step(action)
        x0, _, speed, _ = probe()  # type: ignore[misc]
        lane = env.unwrapped.backend.placements[0].lane
        with after_each_step(backend, lambda: offsets.append(abs(probe()[0] - x0))):  # type: ignore[index]
            info = env.step(LEFT if lane == 0 else RIGHT)[4]
            env.step(KEEP)
    finally:
        env.close()
    return speed, info["lane_changed"], np.array(offsets)


@pytest.mark.parametrize("pre", [[SLOWER], [], [FASTER]], ids=["4.5", "9", "12"])
def test_lane_change_takes_its_duration_on_both_backends(pre: list[int]) -> None:
    width = LANE_WIDTH_M
    done = {}
    profiles = {}
    for backend in BACKENDS:
        speed, accepted, lat = lane_change_profile(backend, pre)
        assert accepted and speed > 4.0
        # No jump: the sideways move per 0.1 s step stays near one lane width / duration.
        assert np.max(np.diff(np.concatenate([[0.0], lat]))) < 0.5
        done[backend] = 0.1 * (1 + int(np.argmax(np.abs(lat - width) < SETTLED_M)))
        profiles[backend] = lat
    assert done["sumo"] == pytest.approx(LANE_CHANGE_DURATION_S, abs=0.05)
    assert abs(done["highway"] - done["sumo"]) <= LANE_CHANGE_TOLERANCE_S
    n = round(LANE_CHANGE_DURATION_S / 0.1)
    gap = np.abs(profiles["highway"][:n] - profiles["sumo"][:n])
    assert np.max(gap) <= LANE_CHANGE_PROFILE_TOLERANCE_M


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_no_lane_change_from_standstill(backend: str) -> None:
    env = gym.make(BACKENDS[backend])
    probe = ev_probe(backend, env)
    try:
        env.reset(seed=3, options={"n_sv": 0, "task": "straight"})
        for _ in range(3):
            env.step(SLOWER)  # 9 -> 0 m/s
        x0, _, speed, _ = probe()  # type: ignore[misc]
        lane = env.unwrapped.backend.placements[0].lane
        info = env.step(LEFT if lane == 0 else RIGHT)[4]
        x1 = probe()[0]  # type: ignore[index]
    finally:
        env.close()
    assert speed == pytest.approx(0.0, abs=1e-9)
    assert not info["lane_changed"] and info["reward_terms"]["lane_change"] == 0.0
    assert x1 == pytest.approx(x0, abs=1e-6)


# -- the smaller items -------------------------------------------------------------------------


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_success_step_observes_the_ev_at_its_goal(backend: str) -> None:
    env = gym.make(BACKENDS[backend], scenario=load_fixed())  # goal near the arm's end
    s = env.unwrapped.scenario
    try:
        for seed in range(4):
            steps = run_episode(env, lambda obs: FASTER, seed=seed,
                        options={"n_sv": 3, "task": "straight"})  # fmt: skip
            (obs, _, _, _, info), prev = steps[-1], steps[-2][0]
            if info["outcome"] != "success":
                continue
            assert not np.array_equal(obs[0], prev[0])  # not the previous step's row
            front = obs[0, 1] * s.observation.position_scale + 0.5 * s.ego.length
            speed = float(np.hypot(*obs[0, 2:4])) * s.observation.velocity_scale
            goal = env.unwrapped.junction.arm_length - s.ego.goal_margin
            # Within one simulation step's travel of the goal (SUMO ends the trip there).
            assert goal - ARRIVAL_EPS_M <= front <= goal + speed * s.episode.step_length + 0.2
            present = np.abs(obs[1:N_ROWS]).sum(axis=1) > 0
            d = np.hypot(*(obs[1:N_ROWS][present, :2] - obs[0, :2]).T)
            assert np.all(np.diff(d) >= 0)  # sorted against this EV row
    finally:
        env.close()


#: Seeds at which the code before issue 13 reported a lane change that SUMO never made
#: (requested at the stop line, or on the exit just before arrival).
SPURIOUS_LANE_CHANGE_SEEDS = [158, 201, 223, 235]


@pytest.mark.parametrize("backend", sorted(BACKENDS))
def test_exit_road_goal_lies_exit_distance_along_the_exit_arm(backend: str) -> None:
    """``ego.goal = "exit_road"``: the EV arrives ``exit_distance`` m past the junction."""
    base = load_scenario()
    fronts, times = [], []
    for distance in (20.0, 45.0):
        ego = dataclasses.replace(base.ego, goal="exit_road", exit_distance=distance)
        env = gym.make(BACKENDS[backend], scenario=dataclasses.replace(base, ego=ego))
        try:
            steps = run_episode(env, lambda obs: FASTER, seed=3,
                        options={"n_sv": 0, "task": "straight"})  # fmt: skip
        finally:
            env.close()
        obs, _, _, _, info = steps[-1]
        assert info["outcome"] == "success"
        fronts.append(obs[0, 1] * base.observation.position_scale + 0.5 * base.ego.length)
        times.append(info["time"])
    # 25 m further on; each arrival may overshoot by one simulation step's travel (1.4 m).
    assert abs(fronts[1] - fronts[0] - 25.0) <= 1.4 + 0.2
    assert fronts[0] < 40.0  # arrived near the junction, not at the end of the 100 m arm
    assert times[0] < times[1]


def test_goal_off_the_exit_arm_is_refused() -> None:
    ego = load_fixed().ego  # goal = "exit_end"
    assert ego.goal_position(100.0) == 95.0
    assert dataclasses.replace(ego, goal="exit_road").goal_position(100.0) == 25.0
    with pytest.raises(ConfigError, match="exit_distance: the goal falls at 120 m"):
        dataclasses.replace(ego, goal="exit_road", exit_distance=120.0).goal_position(100.0)
    with pytest.raises(ConfigError, match="goal_margin"):
        dataclasses.replace(ego, goal_margin=50.0).goal_position(40.0)


@pytest.mark.parametrize("backend", sorted(BACKENDS))
def test_lanes_row_says_which_lane_changes_start(backend: str) -> None:
    """A lane change the lanes row calls a no-op never starts; one it allows starts."""
    base = load_fixed()  # long episodes: many lane-change requests
    scenario = dataclasses.replace(
        base, observation=dataclasses.replace(base.observation, lanes=True)
    )
    env = gym.make(BACKENDS[backend], scenario=scenario)
    row = N_ROWS + 1  # after the clock row
    rng = np.random.default_rng(5)
    allowed: dict[bool, list[bool]] = {True: [], False: []}
    try:
        for seed in range(12):
            obs, _ = env.reset(seed=seed, options={"n_sv": 2})
            done = False
            while not done:
                action = int(rng.choice([0, 2, 1, 3, 4], p=[0.3, 0.3, 0.2, 0.1, 0.1]))
                flag = bool(obs[row, 0 if action == 0 else 1]) if action in (0, 2) else None
                obs, _, terminated, truncated, info = env.step(action)
                done = terminated or truncated
                if flag is not None:
                    allowed[flag].append(bool(info["lane_changed"]))
    finally:
        env.close()
    assert len(allowed[False]) > 20 and not any(allowed[False])
    # SUMO may still decline an allowed change (near the stop line): nearly all start.
    assert len(allowed[True]) > 20 and np.mean(allowed[True]) >= 0.9


def test_lane_changed_only_for_a_change_that_happened() -> None:
    import libsumo

    env = gym.make(BACKENDS["sumo"], scenario=load_fixed())  # every action, no mask
    moved: list[bool] = []

    def watch() -> None:
        if "ego" in libsumo.vehicle.getIDList():
            lat = abs(libsumo.vehicle.getLateralLanePosition("ego"))
            moved.append(lat > 1e-3 or libsumo.vehicle.getLaneID("ego") != start[0])

    start = [""]
    accepted = 0
    try:
        with after_each_step("sumo", watch):
            for seed in [*SPURIOUS_LANE_CHANGE_SEEDS, *range(30)]:
                rng = np.random.default_rng(seed)
                env.reset(seed=seed, options={"n_sv": seed % 7})
                while True:
                    start[0] = libsumo.vehicle.getLaneID("ego")
                    moved.clear()
                    _, _, te, tr, info = env.step(int(rng.integers(5)))
                    if info["lane_changed"]:
                        accepted += 1
                        assert any(moved), seed
                    if te or tr:
                        break
    finally:
        env.close()
    assert accepted > 50


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_t_max_between_action_periods_is_not_overrun(backend: str) -> None:
    s = scene(45.0, 30.0, 5.0, t_max=2.5)
    env = gym.make(BACKENDS[backend], scenario=s)
    try:
        steps = run_episode(env, lambda obs: SLOWER, seed=0, options={"n_sv": 0, "task": "left"})
    finally:
        env.close()
    assert len(steps) == 3
    assert [st[4]["time"] for st in steps] == pytest.approx([1.0, 2.0, 2.5])
    assert steps[-1][4]["outcome"] == "timeout"


def test_svs_are_inserted_at_their_drawn_start() -> None:
    env = gym.make(BACKENDS["sumo"])
    backend = env.unwrapped.backend
    try:
        for seed in range(150):
            env.reset(seed=seed, options={"n_sv": 6})
    finally:
        env.close()
    assert backend.insertion_retries == 0  # before issue 13: about 1 reset in 10 at N_sv = 6


def test_major_road_svs_are_not_capped_to_stop() -> None:
    # 10 m before the stop line at 10 m/s: an SV on the major road (E-W) going straight needs
    # no stop and keeps its speed; one on the minor road must be able to stop.
    env = gym.make(BACKENDS["highway"], scenario=scene(45.0, 10.0, 10.0))
    speeds: dict[str, list[float]] = {"major": [], "minor": []}
    try:
        for seed in range(30):
            env.reset(seed=seed, options={"n_sv": 3})
            for p in env.unwrapped.backend.placements[1:]:
                if p.movement.kind == "straight":
                    road = "major" if p.movement.origin in ("E", "W") else "minor"
                    speeds[road].append(p.speed)
    finally:
        env.close()
    assert speeds["major"] and speeds["minor"]
    assert all(v == pytest.approx(10.0) for v in speeds["major"])
    assert all(v < 7.0 for v in speeds["minor"])


#: Seeds (uniform random policy, N_sv = 6) in which two SVs' rectangles overlapped while SUMO
#: still made lane changes of its own for them (continuous, 1.5 s).
SV_OVERLAP_SEEDS = [89, 179, 211]


def test_svs_do_not_run_into_each_other() -> None:
    import itertools

    from contact_recorder import overlap_depth, sumo_boxes

    env = gym.make(BACKENDS["sumo"])
    depths: list[float] = []

    def check() -> None:
        boxes = [b for vid, b in sumo_boxes() if vid != "ego"]
        depths.extend(overlap_depth(a, b) for a, b in itertools.combinations(boxes, 2))

    try:
        with after_each_step("sumo", check):
            for seed in [*SV_OVERLAP_SEEDS, *range(20)]:
                rng = np.random.default_rng(seed)
                run_episode(
                    env, lambda obs, r=rng: int(r.integers(5)), seed=seed, options={"n_sv": 6}
                )
    finally:
        env.close()
    assert depths and max(depths) <= 1e-6
