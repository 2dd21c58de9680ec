"""A training env that records what the rollout worker asked of it (the real env underneath)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest

from sumo_acl.scenario import Scenario
from sumo_acl.train import collect


class RecordingEnv:
    """The real training env, recording every reset and every finished episode's rewards."""

    def __init__(self, env_id: str, scenario: Scenario) -> None:
        self.env = collect.make_env(env_id, scenario)
        self.resets: list[tuple[int, dict[str, Any]]] = []
        """(seed, options) of every reset, in order."""
        self.episodes: list[list[float]] = []
        """Step rewards of every episode that ended, in order."""
        self.outcomes: list[str] = []
        self._running: list[float] = []

    def reset(self, *, seed: int, options: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
        self.resets.append((seed, dict(options)))
        self._running = []
        return self.env.reset(seed=seed, options=options)

    def step(self, action: int) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._running.append(float(reward))
        if terminated or truncated:
            self.episodes.append(self._running)
            self.outcomes.append(str(info.get("outcome")))
        return obs, reward, terminated, truncated, info

    def close(self) -> None:
        self.env.close()


def record_envs(monkeypatch: pytest.MonkeyPatch) -> list[RecordingEnv]:
    """Make in-process rollout workers build :class:`RecordingEnv`; the list fills as they do."""
    made: list[RecordingEnv] = []

    def make(env_id: str, scenario: Scenario) -> RecordingEnv:
        made.append(RecordingEnv(env_id, scenario))
        return made[-1]

    monkeypatch.setattr("sumo_acl.train.workers.make_env", make)
    return made


def run_interrupted(patch: pytest.MonkeyPatch, run: Callable[[], object], rollouts: int) -> None:
    """Run ``run`` (a training run) and interrupt it as Ctrl-C would, after ``rollouts`` rollouts.

    The interrupt comes where the learner waits for the workers' next parts.
    """
    from sumo_acl.train.workers import WorkerPool

    finish = WorkerPool.finish
    calls = 0

    def interrupted(self: WorkerPool) -> object:
        nonlocal calls
        calls += 1
        if calls > rollouts:
            raise KeyboardInterrupt
        return finish(self)

    with patch.context() as p:
        p.setattr(WorkerPool, "finish", interrupted)
        with pytest.raises(KeyboardInterrupt):
            run()
