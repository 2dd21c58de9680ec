"""Test helper: a scenario whose PPO updates are small, so that short runs update often."""

from __future__ import annotations

import dataclasses

from sumo_acl.scenario import Scenario


def small_ppo(
    scenario: Scenario, rollout_steps: int = 128, minibatch_size: int = 64, epochs: int = 2
) -> Scenario:
    """``scenario`` with PPO updates of ``rollout_steps`` steps, as test runs need."""
    ppo = dataclasses.replace(
        scenario.ppo, rollout_steps=rollout_steps, minibatch_size=minibatch_size, epochs=epochs
    )
    return dataclasses.replace(scenario, ppo=ppo)
