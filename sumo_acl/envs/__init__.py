"""Gymnasium envs of the intersection MDP, and their registration."""

from __future__ import annotations

import gymnasium as gym

SUMO_ENV_ID = "sumo_acl/SumoIntersection-v0"

#: Env id of each backend, by the name the CLI takes (``--backend``).
ENV_IDS = {"sumo": SUMO_ENV_ID}


def register_envs() -> None:
    """Register the env ids with Gymnasium; calling it again does nothing."""
    if SUMO_ENV_ID not in gym.registry:
        gym.register(
            id=SUMO_ENV_ID,
            entry_point="sumo_acl.envs.sumo_env:SumoIntersectionEnv",
            # The env truncates itself at the scenario's t_max; a fixed step limit here would
            # contradict a scenario with another t_max.
            max_episode_steps=None,
            disable_env_checker=False,
        )
