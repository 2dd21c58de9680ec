"""One test episode recorded step by step: vehicle states for a trajectory plot, and frames."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sumo_acl.envs.intersection import IntersectionEnv
from sumo_acl.evaluation.episodes import eval_seeds, make_eval_env
from sumo_acl.ppo import Actor
from sumo_acl.scenario import Scenario

#: Test episodes tried, at most, to find ones that end as wanted.
MAX_TRIES = 200
#: Of the episodes that end as wanted, the first this many are candidates; the one with the
#: closest approach between the EV and an SV is shown (the most interaction).
CANDIDATES = 10
#: Separates the trace's evaluation seeds from those of ``evaluate`` with the same seed.
_TRACE_STREAM = 7


@dataclass
class Trace:
    """An episode: times, the EV's and the SVs' centre x, y, speed, psi at each of them."""

    seed: int
    n_sv: int
    task: str
    outcome: str = ""
    times: list[float] = field(default_factory=list)
    ego: list[np.ndarray] = field(default_factory=list)
    svs: list[np.ndarray] = field(default_factory=list)
    """Per time, an (n, 4) array of the SVs still in the simulation."""
    frames: list[np.ndarray] = field(default_factory=list)
    """RGB top-down frames (only when recorded with ``frames=True``)."""

    def closest_approach(self) -> float:
        """The smallest EV-SV centre distance over the recorded times, m (inf without SVs)."""
        gaps = [
            float(np.hypot(*(svs[:, :2] - ego[:2]).T).min())
            for ego, svs in zip(self.ego, self.svs, strict=True)
            if len(svs)
        ]
        return min(gaps, default=float("inf"))


def _run(
    env: IntersectionEnv, actor: Actor, seed: int, n_sv: int, task: str, frames: bool
) -> Trace:
    trace = Trace(seed, n_sv, task)

    def record(t: float) -> None:
        trace.times.append(t)
        trace.ego.append(env.backend.ego_state().copy())
        trace.svs.append(env.backend.sv_states().copy())
        if frames:
            frame = env.render()
            assert isinstance(frame, np.ndarray)
            trace.frames.append(frame)

    obs, _ = env.reset(seed=seed, options={"n_sv": n_sv, "task": task})
    record(0.0)
    while True:
        obs, _, terminated, truncated, info = env.step(int(actor.greedy(obs[None])[0]))
        record(info["time"])
        if terminated or truncated:
            trace.outcome = info["outcome"]
            return trace


def find_episode(
    actor: Actor,
    env_id: str,
    scenario: Scenario,
    n_sv: int,
    task: str,
    outcome: str = "success",
    seed: int = 0,
    frames: bool = True,
) -> Trace:
    """A test episode (evaluation seeds) at ``n_sv`` and ``task`` that ends in ``outcome``.

    Of the first :data:`CANDIDATES` such episodes, the one where the EV comes closest to an
    SV; the last one tried if none of :data:`MAX_TRIES` ends so.
    """
    env = make_eval_env(env_id, scenario, render_mode="rgb_array" if frames else None)
    assert isinstance(env, IntersectionEnv)
    try:
        seeds = eval_seeds(seed + _TRACE_STREAM, n_sv, MAX_TRIES)
        found: list[Trace] = []
        for s in seeds:
            tried = _run(env, actor, int(s), n_sv, task, frames=False)
            if tried.outcome == outcome:
                found.append(tried)
                if len(found) == CANDIDATES:
                    break
        chosen = min(found, key=Trace.closest_approach).seed if found else int(seeds[-1])
        # Again with frames: the env is deterministic, so it is the same episode.
        return _run(env, actor, chosen, n_sv, task, frames=frames)
    finally:
        env.close()
