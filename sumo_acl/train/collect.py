"""A rollout worker: one env and a numpy copy of the actor, collecting its share of a rollout.

The worker steps its env, picks each action itself, resets when an episode ends and draws the
next episode's N_sv, task, family member and seed from the :class:`DrawPlan` the learner hands
it once per rollout (the curriculum's probabilities as they stood when the rollout began). What
it sends back, once per rollout, is whole arrays (a :class:`RolloutPart`): no per-step message
crosses a process boundary. This module does not import torch: worker processes stay small.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from sumo_acl.curriculum.base import inverse_cdf
from sumo_acl.ppo.numpy_actor import NumpyActor
from sumo_acl.scenario import Scenario
from sumo_acl.seeds import TRAIN_SEED_LIMIT
from sumo_acl.sim.events import SimulatorFault


def make_env(env_id: str, scenario: Scenario) -> gym.Env[Any, Any]:
    """The training env, without Gymnasium's wrappers (the loop respects the API itself)."""
    from sumo_acl.envs import register_envs

    register_envs()
    return gym.make(env_id, scenario=scenario, disable_env_checker=True).unwrapped


@dataclass(frozen=True)
class DrawPlan:
    """What a worker draws its new episodes from during one rollout."""

    n_sv: np.ndarray
    """The curriculum's probabilities over N_sv = 0..6."""
    tasks: tuple[str, ...]
    """Tasks drawn uniformly; empty on a junction family (the env draws them with the member)."""
    members: tuple[str, ...] = ()
    """Family members the trainer chooses; empty: the env draws the member (or one network)."""
    member_p: np.ndarray | None = None
    """Probabilities over :attr:`members`."""


@dataclass
class Episode:
    """A running episode, as much as is needed to rebuild it by replay."""

    seed: int
    n_sv: int
    task: str | None
    """None on a junction family: the env draws the task with the member (from the seed)."""
    network: str | None = None
    """The family member the trainer chose; None: the env draws it (or one network)."""
    actions: list[int] = field(default_factory=list)
    ret: float = 0.0

    def options(self) -> dict[str, Any]:
        """The reset options that start this episode."""
        options: dict[str, Any] = {"n_sv": self.n_sv}
        if self.task is not None:
            options["task"] = self.task
        if self.network is not None:
            options["network"] = self.network
        return options


@dataclass(frozen=True)
class Finished:
    """An episode that ended at step ``t`` of a rollout part."""

    t: int
    n_sv: int
    task: str
    outcome: str
    ret: float
    """Undiscounted return: what the curriculum learns from."""
    length: int
    time: float
    network: str | None


@dataclass(frozen=True)
class Lost:
    """An env step at ``t`` that failed inside the simulator: its episode is discarded."""

    t: int
    message: str


@dataclass
class RolloutPart:
    """One worker's share of a rollout: arrays of shape (steps, ...) and what ended in them."""

    obs: np.ndarray
    actions: np.ndarray
    log_probs: np.ndarray
    rewards: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    next_obs: np.ndarray
    """The observation each step led to, before any reset (to bootstrap a time-out)."""
    valid: np.ndarray
    """False at a step lost to a simulator fault."""
    finished: list[Finished]
    lost: list[Lost]
    state: dict[str, Any]
    """The worker's :meth:`RolloutWorker.state_dict` at the end of the part."""

    def ends(self) -> list[Finished | Lost]:
        """Every end in the part: the episodes finished and the steps lost."""
        return [*self.finished, *self.lost]

    @classmethod
    def empty(cls, steps: int, obs_shape: tuple[int, ...]) -> RolloutPart:
        """A part of ``steps`` zeroed steps (every one valid), to be filled."""
        return cls(
            obs=np.zeros((steps, *obs_shape), dtype=np.float32),
            actions=np.zeros(steps, dtype=np.int64),
            log_probs=np.zeros(steps, dtype=np.float32),
            rewards=np.zeros(steps),
            terminated=np.zeros(steps),
            truncated=np.zeros(steps),
            next_obs=np.zeros((steps, *obs_shape), dtype=np.float32),
            valid=np.ones(steps, dtype=bool),
            finished=[],
            lost=[],
            state={},
        )


class RolloutWorker:
    """Collects rollout parts on ``env``; every draw from generators seeded by the two seeds.

    ``draw_seed`` feeds the episode draws (N_sv, task, member, env seed), ``act_seed`` the
    action draws: separate streams, so that one does not shift the other. ``state`` (a
    :meth:`state_dict`) restores a checkpointed worker, replaying its running episode.
    """

    def __init__(
        self,
        env: gym.Env[Any, Any],
        draw_seed: Sequence[int],
        act_seed: Sequence[int],
        state: dict[str, Any] | None = None,
    ) -> None:
        self.env = env
        self.draw_rng = np.random.default_rng(list(draw_seed))
        self.act_rng = np.random.default_rng(list(act_seed))
        self.episode: Episode | None = None
        self.obs: np.ndarray | None = None
        if state is not None:
            self._restore(state)

    def state_dict(self) -> dict[str, Any]:
        """The running episode, its observation and both generators: enough to go on exactly."""
        return {
            "episode": dataclasses.asdict(self.episode) if self.episode else None,
            "obs": None if self.obs is None else self.obs.copy(),
            "draw_rng": self.draw_rng.bit_generator.state,
            "act_rng": self.act_rng.bit_generator.state,
        }

    def _restore(self, state: dict[str, Any]) -> None:
        self.draw_rng.bit_generator.state = state["draw_rng"]
        self.act_rng.bit_generator.state = state["act_rng"]
        if state["episode"] is None:
            return
        self.episode = Episode(**state["episode"])
        obs, _ = self.env.reset(seed=self.episode.seed, options=self.episode.options())
        for a in self.episode.actions:
            obs = self.env.step(a)[0]
        if not np.array_equal(obs, np.asarray(state["obs"])):
            raise RuntimeError(
                "resume: replaying the running episodes did not rebuild the checkpointed "
                "observations (a different simulator version?)"
            )
        self.obs = obs

    def _start(self, plan: DrawPlan) -> np.ndarray:
        rng = self.draw_rng
        n_sv = inverse_cdf(plan.n_sv, rng.random())
        task = plan.tasks[int(rng.integers(len(plan.tasks)))] if plan.tasks else None
        network = None
        if plan.members:
            assert plan.member_p is not None
            network = plan.members[inverse_cdf(plan.member_p, rng.random())]
        self.episode = Episode(int(rng.integers(TRAIN_SEED_LIMIT)), n_sv, task, network)
        obs, _ = self.env.reset(seed=self.episode.seed, options=self.episode.options())
        self.obs = obs
        return obs

    def collect(self, steps: int, plan: DrawPlan, actor: NumpyActor) -> RolloutPart:
        """Run ``steps`` env steps with ``actor``, starting new episodes from ``plan``.

        An episode draws its N_sv, task and member when its first step is due: every episode
        whose first step lies in this rollout draws from this rollout's plan.
        """
        if self.episode is None:
            self._start(plan)
        assert self.obs is not None
        obs = self.obs
        part = RolloutPart.empty(steps, obs.shape)
        uniforms = self.act_rng.random(steps)
        for t in range(steps):
            if self.episode is None:
                obs = self._start(plan)
            episode = self.episode
            assert episode is not None
            a, logp = actor.sample(obs[None], uniforms[t : t + 1])
            action = int(a[0])
            part.obs[t] = obs
            part.actions[t] = action
            part.log_probs[t] = logp[0]
            try:
                next_obs, reward, terminated, truncated, info = self.env.step(action)
            except SimulatorFault as err:
                # No transition: masked out; the episode's previous step ends it, truncated.
                part.valid[t] = False
                part.terminated[t] = 1.0
                part.next_obs[t] = obs
                if episode.actions and t > 0:
                    part.truncated[t - 1] = 1.0
                part.lost.append(Lost(t, str(err)))
                self.episode = self.obs = None
                continue
            part.rewards[t] = reward
            part.terminated[t] = terminated
            part.truncated[t] = truncated
            part.next_obs[t] = next_obs
            episode.actions.append(action)
            episode.ret += float(reward)
            if terminated or truncated:
                part.finished.append(
                    Finished(
                        t, episode.n_sv, info["task"], str(info.get("outcome")), episode.ret,
                        len(episode.actions), float(info["time"]), episode.network,
                    )
                )  # fmt: skip
                self.episode = self.obs = None
            else:
                obs = self.obs = next_obs
        part.state = self.state_dict()
        return part

    def close(self) -> None:
        """Close the env."""
        self.env.close()
