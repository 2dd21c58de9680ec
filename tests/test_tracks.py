"""The two tracks: scenarios/paper.toml (steady traffic) and scenarios/fixed.toml."""

from __future__ import annotations

import gymnasium as gym
from tracks import load_fixed

import sumo_acl


def test_fixed_traffic_lets_the_scene_empty() -> None:
    """The fixed track: no SV follows, so a waiting EV sees the scene empty out."""
    env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=load_fixed())
    try:
        assert env.unwrapped.scenario.traffic.mode == "fixed"
        env.reset(seed=1, options={"n_sv": 6})
        for _ in range(29):
            env.step(3)
        assert len(env.unwrapped.backend.sv_states()) < 6
    finally:
        env.close()


def test_the_default_traffic_is_steady() -> None:
    """scenarios/paper.toml: the N_sv SVs stay present while the EV waits."""
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    try:
        assert env.unwrapped.scenario.traffic.mode == "steady"
        env.reset(seed=1, options={"n_sv": 6})
        for _ in range(29):
            env.step(3)
        assert len(env.unwrapped.backend.sv_states()) == 6
    finally:
        env.close()
