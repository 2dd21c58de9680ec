from __future__ import annotations

import dataclasses
import subprocess
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from episode_runner import run_episode
from gymnasium.utils.env_checker import check_env
from tracks import load_fixed

import sumo_acl
from sumo_acl.envs.observation import N_ROWS
from sumo_acl.envs.reward import TERMS
from sumo_acl.scenario import Scenario, load_scenario

ENV_ID = sumo_acl.HIGHWAY_ENV_ID
KEEP, LEFT, RIGHT, SLOWER, FASTER = 1, 0, 2, 3, 4
#: Reset parity: the shared draws give the same start on both backends, so positions agree to
#: float32 rounding of the scaled observation (SUMO keeps positions in double precision too).
RESET_TOLERANCE = 1e-5
#: Alone at constant speed, the EV's completion times on the two backends differ by less than
#: this, s: highway-env's turn arcs are up to 3% shorter than SUMO's Bezier curves.
COMPLETION_TOLERANCE_S = 0.3


@pytest.fixture
def env() -> Iterator[gym.Env]:
    e = gym.make(ENV_ID)
    yield e
    e.close()


def rollout(env: gym.Env, seed: int, n_sv: int = 6) -> list:
    obs, _ = env.reset(seed=seed, options={"n_sv": n_sv})
    rng = np.random.default_rng(seed)
    traj = [obs.tolist()]
    while True:
        obs, r, te, tr, info = env.step(int(rng.choice(5, p=[0.1, 0.4, 0.1, 0.1, 0.3])))
        traj.append([obs.tolist(), r, te, tr, info.get("outcome")])
        if te or tr:
            return traj


def scene(ego_distance: float, sv_distance: float, sv_speed: float) -> Scenario:
    """The default scenario with the start distances and SV speed pinned."""
    s = load_scenario()
    return dataclasses.replace(
        s,
        ego=dataclasses.replace(s.ego, start_distance=(ego_distance, ego_distance)),
        traffic=dataclasses.replace(
            s.traffic, spawn_distance=(sv_distance, sv_distance), spawn_speed=(sv_speed, sv_speed)
        ),
    )


def test_registration_and_imports() -> None:
    sumo_acl.register_envs()
    assert sumo_acl.envs.ENV_IDS["highway"] == ENV_ID and ENV_ID in gym.registry
    code = "import sys, sumo_acl; print('highway_env' in sys.modules, 'libsumo' in sys.modules)"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.split() == ["False", "False"]
    code = (
        "import sys, gymnasium as gym, sumo_acl; gym.make(sumo_acl.HIGHWAY_ENV_ID).close(); "
        "print('libsumo' in sys.modules)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "False"


def test_check_env_passes_without_warnings() -> None:
    # check_env's render check also opens render_mode "human", which needs a display; the
    # rgb_array frame is checked here instead.
    from gymnasium.utils.passive_env_checker import env_render_passive_checker

    env = gym.make(ENV_ID, render_mode="rgb_array")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env.unwrapped, skip_render_check=True)
            env_render_passive_checker(env.unwrapped)
    finally:
        env.close()
    env.close()  # a second close is harmless


def test_same_seed_same_rollout_independent_of_history() -> None:
    a, b = gym.make(ENV_ID), gym.make(ENV_ID)
    try:
        fresh = rollout(a, 7)
        for seed in (1, 2):
            rollout(b, seed)
        assert rollout(b, 7) == fresh  # another instance, after other episodes
        assert rollout(a, 7) == fresh  # the same instance again
        assert rollout(a, 8) != fresh
    finally:
        a.close()
        b.close()


def test_exactly_k_svs_after_reset(env: gym.Env) -> None:
    for k in range(7):
        for seed in range(4):
            obs, info = env.reset(seed=seed, options={"n_sv": k})
            assert info["n_sv"] == k
            present = np.abs(obs[:N_ROWS]).sum(axis=1) > 0  # the vehicle rows, not the clock
            assert present[0] and present[1:].sum() == k and not present[1 + k :].any()
            backend = env.unwrapped.backend
            assert len(backend.road.vehicles) == k + 1
            np.testing.assert_allclose((obs[: k + 1, 4:6] ** 2).sum(axis=1), 1.0, atol=1e-5)


def test_no_spawning_and_svs_leave_only_at_the_end_of_their_exit() -> None:
    env = gym.make(ENV_ID, scenario=load_fixed())  # fixed traffic: nobody follows
    s = env.unwrapped.scenario
    for seed in range(3):
        env.reset(seed=seed, options={"n_sv": 6, "task": "left"})
        backend = env.unwrapped.backend
        seen = len(backend.sv_states())
        last = {id(v): v for v in backend.road.vehicles if v is not backend.ego}
        for _ in range(s.episode.max_actions):
            _, _, te, tr, _ = env.step(SLOWER)  # the EV waits; the SVs drive through
            now = {id(v): v for v in backend.road.vehicles if v is not backend.ego}
            assert set(now) <= set(last)  # nobody added
            for gone in set(last) - set(now):
                v = last[gone]
                assert v.lane_index[0].endswith(":exit")  # only off the end of an exit arm
                s_long, _ = v.lane.local_coordinates(v.position)
                assert s_long + v.LENGTH / 2 > v.lane.length - 15.0
            last = now
            if te or tr:
                break
        assert len(backend.sv_states()) <= seen
    env.close()


def test_nearest_sv_first(env: gym.Env) -> None:
    obs, _ = env.reset(seed=3, options={"n_sv": 6})
    d = np.hypot(obs[1:N_ROWS, 0] - obs[0, 0], obs[1:N_ROWS, 1] - obs[0, 1])
    assert np.all(np.diff(d) >= 0)


@pytest.mark.parametrize("task", ["left", "straight", "right"])
def test_alone_the_ev_completes_each_task_on_both_backends(task: str) -> None:
    """At the end of its exit arm (the fixed track's goal): heading out of the junction."""
    results = {}
    env = gym.make(ENV_ID, scenario=load_fixed())
    sumo = gym.make(sumo_acl.SUMO_ENV_ID, scenario=load_fixed())  # libsumo: one at a time
    try:
        for name, e in (("highway", env), ("sumo", sumo)):
            steps = run_episode(e, lambda obs: KEEP, seed=11, options={"n_sv": 0, "task": task})
            results[name] = steps[-1]
            assert all(not st[2] and not st[3] for st in steps[:-1])
    finally:
        sumo.close()
        env.close()
    exit_xy = {"left": (-1, 0), "straight": (0, 1), "right": (1, 0)}[task]
    for obs, _reward, terminated, truncated, info in results.values():
        assert info["outcome"] == "success" and terminated and not truncated
        np.testing.assert_allclose(obs[0, [5, 4]], exit_xy, atol=1e-3)  # heading out
    s = env.unwrapped.scenario
    info = results["highway"][4]
    assert info["reward_terms"]["success"] == pytest.approx(s.reward.alpha2)  # N_sv = 0
    t_hw, t_sumo = results["highway"][4]["time"], results["sumo"][4]["time"]
    assert abs(t_hw - t_sumo) <= COMPLETION_TOLERANCE_S


def test_full_speed_into_a_crossing_sv_collides_on_both_backends() -> None:
    # A left turner from the east 15 m before its stop line at 7.6 m/s, the EV straight on the
    # left lane: at full speed they meet inside the junction. On highway-env the EV starts
    # 36.7 m out and arrives first; on SUMO the SV then brakes for it (it can stop), so there
    # the EV starts 50 m out and drives into the SV, which is already crossing.
    ego_distance = {ENV_ID: 36.7, sumo_acl.SUMO_ENV_ID: 50.0}
    outcomes = {}
    for env_id in (ENV_ID, sumo_acl.SUMO_ENV_ID):
        s = scene(ego_distance[env_id], 15.0, 7.6)
        env = gym.make(env_id, scenario=s)
        try:
            for seed in range(100):  # the seed only picks the SV's movement and the lanes
                env.reset(seed=seed, options={"n_sv": 1, "task": "straight"})
                ego, sv = env.unwrapped.backend.placements
                if sv.movement.route_id == "E_S" and ego.lane == 1:
                    break
            steps = run_episode(
                env, lambda obs: FASTER, seed=seed, options={"n_sv": 1, "task": "straight"}
            )
            obs, _, terminated, _, info = steps[-1]
            outcomes[env_id] = info["outcome"]
            assert terminated and info["reward_terms"]["living"] == 0.0
            speed = float(np.hypot(*obs[0, 2:4])) * s.observation.velocity_scale
            assert info["reward_terms"]["collision"] == pytest.approx(
                s.reward.alpha3 * speed + s.reward.alpha4, rel=1e-4
            )
            assert abs(obs[0, 0]) * s.observation.position_scale < 11.0  # in the junction
            assert abs(obs[0, 1]) * s.observation.position_scale < 11.0
        finally:
            env.close()
    assert outcomes == {ENV_ID: "collision", sumo_acl.SUMO_ENV_ID: "collision"}


def test_reset_observation_agrees_with_sumo() -> None:
    options = [{"n_sv": k, "task": t} for k in (0, 3, 6) for t in ("left", "straight", "right")]
    highway, sumo = [], []
    env = gym.make(ENV_ID)
    try:
        highway = [env.reset(seed=seed, options=o)[0] for seed, o in enumerate(options)]
    finally:
        env.close()
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    try:
        for seed, o in enumerate(options):
            retries = env.unwrapped.backend.insertion_retries
            obs, _ = env.reset(seed=seed, options=o)
            # A placement SUMO refused is drawn again after one more SUMO step: that scene
            # differs (and the EV has moved on by a step).
            sumo.append(obs if env.unwrapped.backend.insertion_retries == retries else None)
    finally:
        env.close()
    compared = 0
    for hw, su in zip(highway, sumo, strict=True):
        if su is not None:
            np.testing.assert_allclose(hw, su, atol=RESET_TOLERANCE)  # every row
            compared += 1
    assert compared >= len(options) - 3


def test_outcomes_mostly_agree_with_sumo() -> None:
    # One SV, full speed: the backends resolve right-of-way differently (SUMO: its junction
    # model with the major road's links first; highway-env: lane priorities 3/2/1/0 and, on a
    # tie, the vehicle behind yields), so some scenes end differently.
    seeds = range(40)
    outcomes = {}
    for env_id in (ENV_ID, sumo_acl.SUMO_ENV_ID):
        env = gym.make(env_id)
        try:
            outcomes[env_id] = [
                run_episode(
                    env, lambda obs: FASTER, seed=seed, options={"n_sv": 1, "task": "straight"}
                )[-1][4]["outcome"]
                for seed in seeds
            ]
        finally:
            env.close()
    agree = sum(a == b for a, b in zip(*outcomes.values(), strict=True))
    assert agree >= 0.75 * len(seeds)  # measured: 34 of 40 (127 of the first 150 seeds)


def test_lane_changes_follow_the_route(env: gym.Env) -> None:
    backend = env.unwrapped.backend
    env.reset(seed=0, options={"n_sv": 0, "task": "left"})
    assert backend.ego.lane_index[2] == 1  # only the left lane turns left
    _, _, _, _, info = env.step(RIGHT)
    assert not info["lane_changed"] and info["reward_terms"]["lane_change"] == 0.0
    assert backend.ego.target_lane_index[2] == 1
    for seed in range(4):
        env.reset(seed=seed, options={"n_sv": 0, "task": "straight"})
        lane = backend.ego.lane_index[2]
        action = LEFT if lane == 0 else RIGHT
        _, _, _, _, info = env.step(action)
        assert info["lane_changed"]
        assert info["reward_terms"]["lane_change"] == env.unwrapped.scenario.reward.lane_change
        _, _, _, _, info = env.step(action)  # no lane beyond: a no-op
        assert not info["lane_changed"]
        env.step(KEEP)
        assert backend.ego.lane_index[2] == 1 - lane  # a real manoeuvre: it got there


def test_no_lane_change_inside_the_junction(env: gym.Env) -> None:
    env.reset(seed=1, options={"n_sv": 0, "task": "straight"})
    backend = env.unwrapped.backend
    while not backend.ego.lane_index[0].endswith(":stop"):
        env.step(KEEP)
    lane = backend.ego.lane_index
    _, _, _, _, info = env.step(LEFT if lane[2] == 0 else RIGHT)
    assert not info["lane_changed"] and info["reward_terms"]["lane_change"] == 0.0
    assert backend.ego.target_lane_index[2] == lane[2]  # straight on, in its lane


def test_offroad_is_detected(env: gym.Env) -> None:
    env.reset(seed=0, options={"n_sv": 0, "task": "straight"})
    ego = env.unwrapped.backend.ego
    ego.position = ego.position + np.array([30.0, 0.0])  # pushed off the road, east
    _, reward, terminated, truncated, info = env.step(KEEP)
    assert info["outcome"] == "offroad" and terminated and not truncated
    s = env.unwrapped.scenario
    assert info["reward_terms"]["offroad"] == s.reward.offroad
    assert info["reward_terms"]["living"] == 0.0
    assert reward == pytest.approx(s.reward.offroad)


def test_timeout_at_t_max(env: gym.Env) -> None:
    steps = run_episode(env, lambda obs: SLOWER, seed=2, options={"n_sv": 0, "task": "left"})
    obs, _reward, terminated, truncated, info = steps[-1]
    s = env.unwrapped.scenario
    assert info["outcome"] == "timeout" and truncated and not terminated
    assert len(steps) == s.episode.max_actions
    assert info["time"] == pytest.approx(s.episode.t_max)
    assert info["reward_terms"]["timeout"] == s.reward.timeout
    assert obs[0, 2] == 0.0 and obs[0, 3] == pytest.approx(0.0, abs=1e-6)  # stopped


def test_speed_ladder_ramps_at_the_limits(env: gym.Env) -> None:
    s = env.unwrapped.scenario
    obs, _ = env.reset(seed=0, options={"n_sv": 0, "task": "straight"})
    v0 = s.ego.target_speeds[s.ego.start_speed_index]
    obs, *_ = env.step(FASTER)  # 9 -> 13.5 m/s at 3 m/s^2: 12 m/s after 1 s
    assert obs[0, 3] * s.observation.velocity_scale == pytest.approx(v0 + s.ego.accel, abs=1e-4)
    obs, *_ = env.step(SLOWER)  # back to 9 m/s at 8 m/s^2: reached within the period
    assert obs[0, 3] * s.observation.velocity_scale == pytest.approx(v0, abs=1e-4)


def test_reward_terms_in_every_info(env: gym.Env) -> None:
    rng = np.random.default_rng(0)
    steps = run_episode(env, lambda obs: int(rng.integers(5)), seed=4, options={"n_sv": 3})
    for _, reward, _, _, info in steps:
        assert set(info["reward_terms"]) == set(TERMS)
        assert reward == pytest.approx(sum(info["reward_terms"].values()))


def test_settings_are_per_instance() -> None:
    from highway_env.vehicle.behavior import IDMVehicle

    defaults = (IDMVehicle.COMFORT_ACC_MAX, IDMVehicle.TIME_WANTED, IDMVehicle.DISTANCE_WANTED)
    base = load_scenario()
    soft = dataclasses.replace(
        base,
        traffic=dataclasses.replace(
            base.traffic, idm=dataclasses.replace(base.traffic.idm, accel=1.1, tau=2.2)
        ),
    )
    a, b = gym.make(ENV_ID), gym.make(ENV_ID, scenario=soft)
    try:
        reference = rollout(a, 5)
        b.reset(seed=5, options={"n_sv": 6})
        for v in b.unwrapped.backend.road.vehicles[1:]:
            got = (v.COMFORT_ACC_MAX, v.TIME_WANTED)
            assert got == (1.1, 2.2)
        rollout(b, 5)
        a.reset(seed=5, options={"n_sv": 6})
        for v in a.unwrapped.backend.road.vehicles[1:]:
            idm = base.traffic.idm
            got = (v.COMFORT_ACC_MAX, v.TIME_WANTED, v.DISTANCE_WANTED)
            assert got == (idm.accel, idm.tau, idm.min_gap + base.traffic.length)
        assert rollout(a, 5) == reference  # the other instance changed nothing here
        now = (IDMVehicle.COMFORT_ACC_MAX, IDMVehicle.TIME_WANTED, IDMVehicle.DISTANCE_WANTED)
        assert now == defaults  # the class is untouched
    finally:
        a.close()
        b.close()


def test_nearby_lane_search_matches_highway_env(env: gym.Env) -> None:
    backend = env.unwrapped.backend
    for seed in range(2):
        env.reset(seed=seed, options={"n_sv": 6})
        rng = np.random.default_rng(seed)
        while True:
            _, _, te, tr, _ = env.step(int(rng.integers(5)))
            for v in backend.road.vehicles:
                assert v.lane_index == backend.network.get_closest_lane_index(v.position, v.heading)
            if te or tr:
                break


def test_road_matches_the_sumo_network(repo) -> None:  # type: ignore[no-untyped-def]
    import sumolib

    from sumo_acl.backends.highway import build_network
    from sumo_acl.netgen import load_spec, network_files
    from sumo_acl.netgen.layout import read_layout

    files = network_files(repo / "networks" / "cross4")
    net = build_network(load_spec(files.spec), read_layout(files.net))
    sumo = sumolib.net.readNet(str(files.net), withInternal=True)

    def world(lane, s):  # type: ignore[no-untyped-def]
        x, y = lane.position(s, 0.0)
        return np.array([x, -y])

    for edge in sumo.getEdges():
        if edge.getFunction() == "internal":
            continue
        arm, kind = edge.getID().split("_")
        road = (f"{arm}:src", f"{arm}:stop") if kind == "in" else (f"{arm}:exit", f"{arm}:sink")
        for sl in edge.getLanes():
            hl = net.get_lane((*road, sl.getIndex()))
            shape = np.array(sl.getShape())
            np.testing.assert_allclose(world(hl, 0), shape[0], atol=1e-6)
            np.testing.assert_allclose(world(hl, hl.length), shape[-1], atol=1e-6)
            assert hl.width == pytest.approx(sl.getWidth())
    for edge in sumo.getEdges():
        if edge.getFunction() == "internal" or not edge.getID().endswith("_in"):
            continue
        for sl in edge.getLanes():
            for conn in sl.getOutgoing():
                # A major-road left turn is split at its waiting point into two internal lanes.
                parts = [sumo.getLane(conn.getViaLaneID())]
                while nxt := [
                    c.getViaLaneID() for c in parts[-1].getOutgoing() if c.getViaLaneID()
                ]:
                    parts.append(sumo.getLane(nxt[0]))
                shape = np.concatenate([np.array(p.getShape()) for p in parts])
                via_length = sum(p.getLength() for p in parts)
                origin = edge.getID().split("_")[0]
                dest = conn.getTo().getID().split("_")[0]
                lanes = net.graph[f"{origin}:stop"][f"{dest}:exit"]
                hl = min(lanes, key=lambda lane: np.linalg.norm(world(lane, 0) - shape[0]))
                np.testing.assert_allclose(world(hl, 0), shape[0], atol=1e-6)
                np.testing.assert_allclose(world(hl, hl.length), shape[-1], atol=1e-6)
                # The arc stays within 0.8 m of SUMO's curve, and is at most 3% shorter.
                ours = np.array([world(hl, s) for s in np.linspace(0, hl.length, 50)])
                gap = max(np.min(np.linalg.norm(ours - p, axis=1)) for p in shape)
                assert gap < 0.8
                assert 0.97 * via_length <= hl.length <= via_length + 1e-6
                assert hl.speed_limit == pytest.approx(parts[0].getSpeed())


@pytest.mark.parametrize("action", [5, -1, 2.5, "1", True, None])
def test_bad_action_is_clear_error(env: gym.Env, action: object) -> None:
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not in Discrete"):
        env.unwrapped.step(action)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"n_sv": 7}, "n_sv = 7: must be in 0..6"),
        ({"n_sv": "3"}, "must be an integer"),
        (
            {"task": "uturn"},
            "task = 'uturn': allowed on this network \\(arm S\\): left, straight, right",
        ),
        ({"nsv": 3}, "unknown; allowed: n_sv, task"),
    ],
)
def test_bad_option_is_clear_error(env: gym.Env, options: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        env.reset(seed=0, options=options)


def test_step_before_reset_and_after_the_end(env: gym.Env) -> None:
    with pytest.raises(RuntimeError, match="call reset"):
        env.unwrapped.step(KEEP)
    run_episode(env, lambda obs: KEEP, seed=0, options={"n_sv": 0})
    with pytest.raises(RuntimeError, match="call reset"):
        env.unwrapped.step(KEEP)


def test_human_render_opens_highway_env_viewer(virtual_display: str) -> None:
    import pygame

    env = gym.make(ENV_ID, render_mode="human")
    try:
        env.reset(seed=0, options={"n_sv": 2})  # draws the first frame
        assert pygame.display.get_surface().get_size() == (600, 600)
        _, _, _, _, info = env.step(KEEP)
        assert info["time"] == pytest.approx(1.0)
        assert env.render() is None  # the window is the output
        frame = pygame.surfarray.array3d(pygame.display.get_surface())
        assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 3  # road, lanes and cars drawn
    finally:
        env.close()


def test_lane_priorities_follow_the_junction_spec(repo: Path) -> None:
    from sumo_acl.backends.highway import arm_priority, build_network
    from sumo_acl.netgen import JunctionSpec, load_spec, network_files
    from sumo_acl.netgen.layout import read_layout

    files = network_files(repo / "networks" / "cross4")
    spec = load_spec(files.spec)
    assert spec.junction_type == "priority"
    assert {a.name: arm_priority(spec, a.name) for a in spec.arms} == {
        "E": 3, "W": 3, "N": 1, "S": 1
    }  # fmt: skip
    net = build_network(spec, read_layout(files.net))
    assert {lane.priority for lane in net.graph["E:src"]["E:stop"]} == {3}
    assert {lane.priority for lane in net.graph["E:stop"]["S:exit"]} == {2}  # major left turn
    assert {lane.priority for lane in net.graph["S:stop"]["N:exit"]} == {1}
    assert {lane.priority for lane in net.graph["S:stop"]["W:exit"]} == {0}  # minor left turn
    equal = dataclasses.replace(spec, junction_type="right_before_left")
    assert {arm_priority(equal, a.name) for a in equal.arms} == {1}
    assert {
        arm_priority(
            JunctionSpec(arms=tuple(dataclasses.replace(a, priority=1) for a in spec.arms)), a.name
        )
        for a in spec.arms
    } == {1}
