"""Steady traffic: N_sv SVs present at every step, on both backends, from the seed."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest
from tracks import load_fixed

import sumo_acl


@pytest.fixture(scope="module", params=[sumo_acl.SUMO_ENV_ID, sumo_acl.HIGHWAY_ENV_ID])
def env(request: pytest.FixtureRequest) -> gym.Env:
    base = load_fixed()
    steady = dataclasses.replace(base, traffic=dataclasses.replace(base.traffic, mode="steady"))
    e = gym.make(request.param, scenario=steady)
    yield e
    e.close()


def episode(env: gym.Env, seed: int, n_sv: int) -> tuple[list[int], list[bytes], int]:
    """SVs present after each step, the observations, and the SVs that entered."""
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed, options={"n_sv": n_sv})
    counts, frames = [], [obs.tobytes()]
    while True:
        # Mostly waiting, so that SVs leave and others come while the EV is in the scene.
        action = int(rng.choice(5, p=[0.1, 0.2, 0.1, 0.3, 0.3]))
        obs, _, terminated, truncated, _ = env.step(action)
        counts.append(len(env.unwrapped.backend.sv_states()))
        frames.append(obs.tobytes())
        if terminated or truncated:
            return counts, frames, env.unwrapped.backend._entered


def test_exactly_n_sv_svs_are_present_at_every_step(env: gym.Env) -> None:
    entered = steps = 0
    for seed in range(24):
        n_sv = (1, 3, 6)[seed % 3]
        counts, _, k = episode(env, seed, n_sv)
        assert counts == [n_sv] * len(counts), (seed, counts)
        entered += k
        steps += len(counts)
    assert steps > 300 and entered > 40  # the scenes did turn over


def test_steady_traffic_is_seeded(env: gym.Env) -> None:
    a, b = episode(env, 5, 6), episode(env, 5, 6)
    assert a[1] == b[1] and a[2] == b[2] > 0
    assert episode(env, 6, 6)[1] != a[1]
