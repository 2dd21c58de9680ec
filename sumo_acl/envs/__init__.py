"""Gymnasium envs of the intersection MDP, and their registration."""

from __future__ import annotations

import gymnasium as gym

#: Env id of the SUMO backend (:class:`~sumo_acl.envs.sumo_env.SumoIntersectionEnv`).
SUMO_ENV_ID = "sumo_acl/SumoIntersection-v0"
#: Env id of the highway-env backend
#: (:class:`~sumo_acl.envs.highway_intersection.HighwayIntersectionEnv`).
HIGHWAY_ENV_ID = "sumo_acl/HighwayIntersection-v0"

#: Env id of each backend, by the name the CLI takes (``--backend``).
ENV_IDS = {"sumo": SUMO_ENV_ID, "highway": HIGHWAY_ENV_ID}

_ENTRY_POINTS = {
    SUMO_ENV_ID: "sumo_acl.envs.sumo_env:SumoIntersectionEnv",
    HIGHWAY_ENV_ID: "sumo_acl.envs.highway_intersection:HighwayIntersectionEnv",
}


def register_envs() -> None:
    """Register the env ids with Gymnasium; calling it again does nothing."""
    for env_id, entry_point in _ENTRY_POINTS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point=entry_point,
                # The env truncates itself at the scenario's t_max; a fixed step limit here
                # would contradict a scenario with another t_max.
                max_episode_steps=None,
                # Gymnasium 1.4's passive checker breaks itself when the first reset or step
                # is refused (bad options, a bad action): every later step then raises a
                # TypeError from inside the checker. The envs pass gymnasium's full check_env
                # in the tests; gym.make(..., disable_env_checker=False) still adds it.
                disable_env_checker=True,
            )
