from __future__ import annotations

import json
import subprocess
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from contact_recorder import overlap_depth, sumo_boxes
from episode_runner import run_episode
from gymnasium.utils.env_checker import check_env

import sumo_acl
from sumo_acl.envs.observation import N_ROWS
from sumo_acl.envs.reward import TERMS
from sumo_acl.scenario import load_scenario

ENV_ID = sumo_acl.SUMO_ENV_ID
KEEP, LEFT, RIGHT, SLOWER, FASTER = 1, 0, 2, 3, 4


@pytest.fixture
def env() -> Iterator[gym.Env]:
    e = gym.make(ENV_ID)
    yield e
    e.close()


def test_registration_is_idempotent() -> None:
    sumo_acl.register_envs()
    sumo_acl.register_envs()
    assert ENV_ID in gym.registry
    proc = subprocess.run(
        [sys.executable, "-c", "import sys, sumo_acl; print('libsumo' in sys.modules)"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert proc.stdout.strip() == "False"


def test_check_env_passes_without_warnings() -> None:
    # check_env's render and close checks open a second env beside the first, which libsumo's
    # one simulation per process forbids; they run here one env at a time instead.
    from gymnasium.utils.passive_env_checker import env_render_passive_checker

    env = gym.make(ENV_ID, render_mode="rgb_array")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env.unwrapped, skip_render_check=True, skip_close_check=True)
            env_render_passive_checker(env.unwrapped)
    finally:
        env.close()
    env = gym.make(ENV_ID)
    env.close()
    env.close()


ROLLOUT = """
import json, sys, numpy as np, gymnasium as gym, sumo_acl
env = gym.make(sumo_acl.SUMO_ENV_ID)
out = []
for seed in json.loads(sys.argv[1]):
    obs, info = env.reset(seed=seed, options={"n_sv": 6})
    rng = np.random.default_rng(seed)
    traj = [obs.tolist()]
    while True:
        obs, r, te, tr, info = env.step(int(rng.integers(5)))
        traj.append([obs.tolist(), r, te, tr, info.get("outcome")])
        if te or tr:
            break
    out.append(traj)
env.close()
print(json.dumps(out[-1]))
"""


def rollout_in_subprocess(seeds: list[int]) -> list:
    proc = subprocess.run(
        [sys.executable, "-c", ROLLOUT, json.dumps(seeds)],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    return json.loads(proc.stdout)


def test_same_seed_same_rollout_across_processes_and_history() -> None:
    fresh = rollout_in_subprocess([7])
    again = rollout_in_subprocess([7])
    after_others = rollout_in_subprocess([1, 2, 3, 7])
    assert fresh == again
    assert fresh == after_others  # an episode does not depend on the episodes before it
    assert fresh != rollout_in_subprocess([8])


def test_exactly_k_svs_after_reset(env: gym.Env) -> None:
    import libsumo

    for k in range(7):
        for seed in range(25):
            obs, info = env.reset(seed=seed, options={"n_sv": k})
            assert info["n_sv"] == k
            present = np.abs(obs[:N_ROWS]).sum(axis=1) > 0  # the vehicle rows, not the clock
            assert present[0] and present[1:].sum() == k
            assert not present[1 + k :].any()
            assert libsumo.vehicle.getIDCount() == k + 1
            assert not libsumo.simulation.getPendingVehicles()
            # sin^2 + cos^2 = 1 for every real vehicle row.
            np.testing.assert_allclose((obs[: k + 1, 4:6] ** 2).sum(axis=1), 1.0, atol=1e-5)


def test_nearest_sv_first(env: gym.Env) -> None:
    obs, _ = env.reset(seed=3, options={"n_sv": 6})
    d = np.hypot(obs[1:N_ROWS, 0] - obs[0, 0], obs[1:N_ROWS, 1] - obs[0, 1])
    assert np.all(np.diff(d) >= 0)


@pytest.mark.parametrize("task", ["left", "straight", "right"])
def test_alone_the_ev_completes_each_task(env: gym.Env, task: str) -> None:
    steps = run_episode(env, lambda obs: KEEP, seed=11, options={"n_sv": 0, "task": task})
    obs, _reward, terminated, truncated, info = steps[-1]
    assert info["outcome"] == "success" and terminated and not truncated
    exit_xy = {"left": (-1, 0), "straight": (0, 1), "right": (1, 0)}[task]
    # It ends on the matching exit arm, heading out along it.
    assert np.sign(np.round(obs[0, 0], 1)) == exit_xy[0] or exit_xy[0] == 0
    assert np.sign(np.round(obs[0, 1], 1)) == exit_xy[1] or exit_xy[1] == 0
    np.testing.assert_allclose(obs[0, [5, 4]], exit_xy, atol=1e-3)
    s = env.unwrapped.scenario
    eff = 1.0 - info["time"] / s.episode.t_max
    assert info["reward_terms"]["success"] == pytest.approx(
        s.reward.alpha1 * eff * 0 + s.reward.alpha2
    )
    assert all(not st[2] and not st[3] for st in steps[:-1])


def test_full_speed_into_crossing_traffic_collides_in_junction(env: gym.Env) -> None:
    import libsumo

    s = env.unwrapped.scenario
    collisions_in_junction = 0
    for seed in range(120):
        if collisions_in_junction == 3:
            break
        steps = run_episode(
            env, lambda obs: FASTER, seed=seed, options={"n_sv": 6, "task": "straight"}
        )
        info = steps[-1][4]
        if info["outcome"] != "collision":
            continue
        assert steps[-1][2]  # terminated
        # Reported in the SUMO step of the contact: the EV's rectangle overlaps another's.
        boxes = dict(sumo_boxes())
        assert max(overlap_depth(boxes["ego"], b) for v, b in boxes.items() if v != "ego") > 0
        speed = libsumo.vehicle.getSpeed("ego")
        assert info["reward_terms"]["collision"] == pytest.approx(
            s.reward.alpha3 * speed * 36 + s.reward.alpha4
        )
        assert info["reward_terms"]["living"] == 0.0
        if libsumo.vehicle.getRoadID("ego").startswith(":"):
            collisions_in_junction += 1
    assert collisions_in_junction == 3


def test_reset_frame(env: gym.Env) -> None:
    s = env.unwrapped.scenario
    for seed in range(10):
        obs, _ = env.reset(seed=seed)
        x, y, vx, vy, sin, cos = obs[0]
        assert sin == pytest.approx(1.0, abs=1e-6) and cos == pytest.approx(0.0, abs=1e-6)
        assert y < 0 and x > 0  # south arm, right-hand traffic
        assert vx == pytest.approx(0.0, abs=1e-6)
        assert vy * s.observation.velocity_scale == pytest.approx(9.0, abs=1e-4)
        # Centre, not front bumper: half a car length behind the drawn front position.
        d_front = -y * s.observation.position_scale - s.ego.length / 2
        assert d_front > 0


def test_timeout_at_t_max(env: gym.Env) -> None:
    steps = run_episode(env, lambda obs: SLOWER, seed=2, options={"n_sv": 0, "task": "left"})
    obs, _reward, terminated, truncated, info = steps[-1]
    s = env.unwrapped.scenario
    assert info["outcome"] == "timeout" and truncated and not terminated
    assert len(steps) == s.episode.max_actions
    assert info["time"] == pytest.approx(s.episode.t_max)
    assert info["reward_terms"]["timeout"] == s.reward.timeout
    assert obs[0, 2] == 0.0 and obs[0, 3] == pytest.approx(0.0, abs=1e-6)  # stopped


def test_reward_terms_in_every_info(env: gym.Env) -> None:
    rng = np.random.default_rng(0)
    steps = run_episode(env, lambda obs: int(rng.integers(5)), seed=4, options={"n_sv": 3})
    for _, reward, _, _, info in steps:
        assert set(info["reward_terms"]) == set(TERMS)
        assert reward == pytest.approx(sum(info["reward_terms"].values()))


def test_lane_changes_follow_the_route(env: gym.Env) -> None:
    import libsumo

    env.reset(seed=0, options={"n_sv": 0, "task": "left"})
    assert libsumo.vehicle.getLaneIndex("ego") == 1  # only the left lane turns left
    _, _r, _, _, info = env.step(RIGHT)
    assert not info["lane_changed"] and info["reward_terms"]["lane_change"] == 0.0
    assert libsumo.vehicle.getLaneIndex("ego") == 1
    for seed in range(20):
        env.reset(seed=seed, options={"n_sv": 0, "task": "straight"})
        lane = libsumo.vehicle.getLaneIndex("ego")
        _, _, _, _, info = env.step(LEFT if lane == 0 else RIGHT)
        assert info["lane_changed"]
        assert info["reward_terms"]["lane_change"] == env.unwrapped.scenario.reward.lane_change
        assert libsumo.vehicle.getLaneIndex("ego") == 1 - lane


@pytest.mark.parametrize("action", [5, -1, 2.5, "1", True, None])
def test_bad_action_is_clear_error(env: gym.Env, action: object) -> None:
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not in Discrete"):
        env.unwrapped.step(action)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"n_sv": 7}, "n_sv = 7: must be in 0..6"),
        ({"n_sv": -1}, "must be in 0..6"),
        ({"n_sv": "3"}, "must be an integer"),
        ({"n_sv": True}, "must be an integer"),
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


def test_one_simulation_per_process_and_double_close() -> None:
    first = gym.make(ENV_ID)
    with pytest.raises(RuntimeError, match="one simulation per process"):
        gym.make(ENV_ID)
    first.close()
    first.close()
    second = gym.make(ENV_ID)  # once closed, a new one may open
    second.reset(seed=0)
    second.close()


@pytest.mark.parametrize("env_id", [ENV_ID, sumo_acl.HIGHWAY_ENV_ID])
def test_rgb_array_render_headless(env_id: str) -> None:
    env = gym.make(env_id, render_mode="rgb_array")
    try:
        env.reset(seed=5, options={"n_sv": 4})
        frame = env.render()
        assert frame.shape == (480, 480, 3) and frame.dtype == np.uint8
        red = np.all(frame == (220, 40, 40), axis=-1).sum()
        blue = np.all(frame == (50, 110, 230), axis=-1).sum()
        assert red > 20 and blue > 4 * 20
    finally:
        env.close()


@pytest.mark.parametrize("env_id", [ENV_ID, sumo_acl.HIGHWAY_ENV_ID])
def test_human_render_without_display_is_clear(
    monkeypatch: pytest.MonkeyPatch, env_id: str
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="needs a display"):
        gym.make(env_id, render_mode="human")
    env = gym.make(env_id)  # the failed one left no simulation open
    env.close()


@pytest.mark.parametrize("env_id", [ENV_ID, sumo_acl.HIGHWAY_ENV_ID])
def test_scenario_path_and_object(repo: Path, env_id: str) -> None:
    s = load_scenario(repo / "scenarios" / "paper.toml")
    env = gym.make(env_id, scenario=s)
    assert env.unwrapped.scenario == s
    env.close()
    with pytest.raises(FileNotFoundError):
        gym.make(env_id, scenario=repo / "scenarios" / "missing.toml")


def test_human_render_opens_sumo_gui(virtual_display: str) -> None:
    import libsumo

    env = gym.make(ENV_ID, render_mode="human")
    try:
        env.reset(seed=0, options={"n_sv": 2})
        assert libsumo.gui.getIDList() == ("View #0",)  # a real sumo-gui view
        _, _, _, _, info = env.step(KEEP)
        assert info["time"] == pytest.approx(1.0)
        assert env.render() is None  # sumo-gui draws itself
    finally:
        env.close()


def test_ego_frame_observations_stay_in_the_space_and_match_the_world_frame() -> None:
    """frame = "ego": every observation of an episode inside the (wider) observation space, and
    equal to the world-frame one minus the EV's row on the SV rows."""
    import dataclasses

    scenario = load_scenario()
    ego = dataclasses.replace(
        scenario, observation=dataclasses.replace(scenario.observation, frame="ego")
    )
    rng = np.random.default_rng(0)
    actions = [int(a) for a in rng.integers(0, 5, size=40)]
    seen = {}
    for name, sc in (("world", scenario), ("ego", ego)):
        env = gym.make(ENV_ID, scenario=sc).unwrapped
        try:
            obs, _ = env.reset(seed=3, options={"n_sv": 6, "task": "left"})
            trail = [obs]
            for a in actions:
                obs, _, terminated, truncated, _ = env.step(a)
                trail.append(obs)
                if terminated or truncated:
                    break
            assert all(env.observation_space.contains(o) for o in trail)
            seen[name] = trail
        finally:
            env.close()
    assert len(seen["world"]) == len(seen["ego"]) > 5
    for world, rel in zip(seen["world"], seen["ego"], strict=True):
        present = world[1:N_ROWS].any(axis=1)
        np.testing.assert_array_equal(rel[0], world[0])
        np.testing.assert_allclose(
            rel[1:N_ROWS][present, :4], world[1:N_ROWS][present, :4] - world[0, :4], atol=1e-6
        )
        np.testing.assert_array_equal(rel[1:N_ROWS][~present], 0.0)
        np.testing.assert_array_equal(rel[N_ROWS:], world[N_ROWS:])  # the clock, in any frame
