"""stable-baselines3 with the sumo-acl curricula: a callback, the envs, policy files.

SB3's vectorized envs reset a finished env inside ``step``, before any callback runs, and that
reset takes no options (``VecEnv.set_options`` reaches ``VecEnv.reset`` only). So every env is
wrapped in :class:`CurriculumOptions`, which holds the options of its next reset, and
:class:`CurriculumCallback` stays one draw ahead per env: when an env's episode ends, its next
episode has already started on the N_sv drawn when the one before ended; the callback reports
the finished episode to the curriculum and draws the N_sv of the episode after the running one.
The bandit's sampling distribution changes only at its N_MAB syncs, so the early draw comes
from the same distribution as a late one, except for at most one episode per env at each sync.

libsumo runs one simulation per process: a SUMO eval env for SB3's ``EvalCallback`` or
``evaluate_policy`` next to an in-process training env must live in a subprocess,
``make_sb3_env(..., subprocess=True)``.
"""

from __future__ import annotations

import math
import sys
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.policies import ActorCriticPolicy, BasePolicy
from stable_baselines3.common.torch_layers import FlattenExtractor
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv
from torch import nn

from sumo_acl.curriculum import N_ARMS, Curriculum
from sumo_acl.envs import ENV_IDS, SUMO_ENV_ID
from sumo_acl.integrations.sb3_zip import load_sb3_policy as load_sb3_policy  # re-exported
from sumo_acl.ppo.policy import Actor, PolicyShape
from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.scenario.schema import PpoSettings
from sumo_acl.sim.events import SimulatorFault
from sumo_acl.train.records import MetricsCsv, metrics_row

#: The scenario's PPO settings that SB3's PPO cannot express, and what SB3 does instead.
UNMAPPED = {
    "critic_lr": "SB3 has one Adam optimiser for actor and critic: both learn at actor_lr",
    "max_grad_norm": "SB3 clips the gradient norm of actor and critic together, not each's",
    "torch_threads": "not an SB3 argument: set with torch.set_num_threads before training",
    "mask_actions": "SB3's PPO cannot mask actions (sb3-contrib's MaskablePPO can): no-op "
    "lane changes stay possible, the lanes row is one more input",
    "bootstrap_timeouts": "not an SB3 argument: make_sb3_env reports a time-out as terminated "
    "when it is false",
}
#: Finished episodes the success rate of :attr:`CurriculumCallback.success_rate` counts.
TAIL_EPISODES = 500


def env_id_of(backend: str) -> str:
    """The env id of a backend name ("sumo", "highway") or of an env id itself."""
    if backend in ENV_IDS:
        return ENV_IDS[backend]
    if backend in ENV_IDS.values():
        return backend
    raise ValueError(f"backend {backend!r}: allowed: {', '.join(ENV_IDS)} (or their env ids)")


class CurriculumOptions(gym.Wrapper[np.ndarray, np.int64, np.ndarray, np.int64]):
    """An env whose next reset without options takes the options set by :meth:`set_next_options`.

    It also ends an episode that a simulator fault cut short as truncated, with the message in
    ``info["fault"]`` (SB3 would otherwise stop training on the exception), and counts the
    episodes that ended, faults included, in ``episodes_finished``. With
    ``terminal_timeouts`` a time-out is reported as terminated, so that SB3 does not bootstrap
    its value (``[ppo] bootstrap_timeouts = false``: the observed clock makes it a real end).
    """

    def __init__(self, env: gym.Env[np.ndarray, np.int64], terminal_timeouts: bool = False) -> None:
        super().__init__(env)
        self.terminal_timeouts = terminal_timeouts
        self.pending: dict[str, Any] | None = None
        """The options of the next reset called without options (used once)."""
        self.episodes_finished = 0
        self._obs: np.ndarray | None = None
        self._info: dict[str, Any] = {}

    def set_next_options(self, options: dict[str, Any]) -> None:
        """The options of the next reset that is given none (SB3's auto-reset)."""
        self.pending = dict(options)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset with ``options``, or else with the pending ones (which are then used up)."""
        if options is None:
            options, self.pending = self.pending, None
        obs, info = self.env.reset(seed=seed, options=options)
        self._obs, self._info = obs, info
        return obs, info

    def step(
        self, action: np.int64
    ) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """One env step; a simulator fault ends the episode as truncated, reward 0."""
        try:
            obs, reward, terminated, truncated, info = self.env.step(action)
        except SimulatorFault as err:
            self.episodes_finished += 1
            assert self._obs is not None
            fault = {"fault": str(err), "n_sv": self._info.get("n_sv"), "time": math.nan,
                     "task": self._info.get("task")}  # fmt: skip
            return self._obs, 0.0, False, True, fault
        if terminated or truncated:
            self.episodes_finished += 1
        if truncated and self.terminal_timeouts:
            terminated, truncated = True, False  # SB3 bootstraps only what is truncated
        self._obs = obs
        return obs, reward, terminated, truncated, info


def _make_one(env_id: str, scenario: Scenario) -> Callable[[], gym.Env[Any, Any]]:
    def make() -> gym.Env[Any, Any]:
        from sumo_acl.train.collect import make_env

        return make_env(env_id, scenario)

    return make


def make_sb3_env(
    backend: str = "sumo",
    scenario: Scenario | None = None,
    n_envs: int = 1,
    seed: int = 0,
    subprocess: bool | None = None,
) -> VecEnv:
    """An SB3 VecEnv of ``n_envs`` sumo-acl envs, each in Monitor and :class:`CurriculumOptions`.

    ``backend``: "sumo", "highway" or an env id; ``scenario``: default ``scenarios/paper.toml``;
    env ``k`` is seeded ``seed + k`` at the first reset. ``subprocess`` (default: when
    ``n_envs > 1``) runs each env in its own process (SB3's SubprocVecEnv). A SUMO eval env
    beside a training env in this process needs ``subprocess=True``: libsumo runs one
    simulation per process.
    """
    env_id = env_id_of(backend)
    if n_envs < 1:
        raise ValueError(f"n_envs = {n_envs}: must be at least 1")
    subprocess = n_envs > 1 if subprocess is None else subprocess
    if env_id == SUMO_ENV_ID and n_envs > 1 and not subprocess:
        raise ValueError(
            f"n_envs = {n_envs} SUMO envs in one process: libsumo runs one simulation per "
            "process; pass subprocess=True"
        )
    scenario = scenario if scenario is not None else load_scenario()
    return make_vec_env(
        _make_one(env_id, scenario),
        n_envs=n_envs,
        seed=seed,
        vec_env_cls=SubprocVecEnv if subprocess else DummyVecEnv,
        wrapper_class=CurriculumOptions,
        wrapper_kwargs={"terminal_timeouts": not scenario.ppo.bootstrap_timeouts},
    )


def sb3_ppo_kwargs(settings: PpoSettings, n_envs: int) -> dict[str, Any]:
    """SB3 ``PPO`` arguments for the scenario's PPO settings (see :data:`UNMAPPED`).

    The policy is SB3's ``MlpPolicy`` with our layout: one hidden layer each for actor and
    critic, the same activation, orthogonal initialisation with the same gains, and Adam's
    default epsilon (SB3's own default for PPO is 1e-5). ``vf_coef`` 0.5 makes SB3's value
    loss our critic loss (half the mean squared error).
    """
    activation = {"tanh": nn.Tanh, "relu": nn.ReLU}[settings.activation]
    return {
        "n_steps": math.ceil(settings.rollout_steps / n_envs),
        "batch_size": settings.minibatch_size,
        "n_epochs": settings.epochs,
        "gamma": settings.gamma,
        "gae_lambda": settings.gae_lambda,
        "clip_range": settings.clip,
        "ent_coef": settings.entropy_coef,
        "vf_coef": 0.5,
        "max_grad_norm": settings.max_grad_norm,
        "learning_rate": settings.actor_lr,
        "normalize_advantage": settings.normalize_advantages,
        "policy_kwargs": {
            "net_arch": {"pi": [settings.actor_hidden], "vf": [settings.critic_hidden]},
            "activation_fn": activation,
            "optimizer_kwargs": {"eps": 1e-8},
        },
    }


class CurriculumCallback(BaseCallback):
    """Drives a sumo-acl curriculum from SB3 training (any VecEnv of :func:`make_sb3_env`).

    At the start it resets every env on a drawn N_sv; then on every finished episode of every
    env it updates the curriculum with the episode's N_sv and (unshaped, the env's own) return
    and sets that env's next reset options. With ``folder`` it writes ``metrics.csv`` with the
    columns of ``sumo-acl train``; it logs the curriculum's probabilities and episode outcomes
    through SB3's logger (TensorBoard with ``tensorboard_log``). With ``max_episodes`` training
    stops at that many finished episodes. Episodes cut by a simulator fault are counted in
    ``faults`` and reported to neither the curriculum nor the metrics.
    """

    def __init__(
        self,
        curriculum: Curriculum,
        folder: str | Path | None = None,
        max_episodes: int | None = None,
        on_episode: Callable[[dict[str, Any]], None] | None = None,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose)
        self.curriculum = curriculum
        self.folder = Path(folder) if folder is not None else None
        self.max_episodes = max_episodes
        self.on_episode = on_episode
        self.episodes = 0
        """Finished episodes reported to the curriculum."""
        self.faults = 0
        self._current: list[int] = []
        self._next: list[int] = []
        self._length: list[int] = []
        self._outcomes: deque[bool] = deque(maxlen=TAIL_EPISODES)
        self._metrics: MetricsCsv | None = None
        self._start = 0.0

    @property
    def success_rate(self) -> float:
        """Success rate over the last :data:`TAIL_EPISODES` finished episodes (0 if none)."""
        return sum(self._outcomes) / len(self._outcomes) if self._outcomes else 0.0

    def _push(self, env: int) -> None:
        try:
            self.training_env.env_method(
                "set_next_options", {"n_sv": self._next[env]}, indices=[env]
            )
        except AttributeError:
            raise RuntimeError(
                "CurriculumCallback: the training envs are not wrapped in CurriculumOptions; "
                "make them with sumo_acl.integrations.sb3.make_sb3_env"
            ) from None

    def _on_training_start(self) -> None:
        env = self.training_env
        n = env.num_envs
        # SB3 reset the envs before any callback could set their N_sv: start them again.
        self._current = [self.curriculum.sample() for _ in range(n)]
        env.set_options([{"n_sv": k} for k in self._current])
        self.model._last_obs = env.reset()  # type: ignore[assignment]
        self.model._last_episode_starts = np.ones(n, dtype=bool)
        self._next = [self.curriculum.sample() for _ in range(n)]
        for i in range(n):
            self._push(i)
        self._length = [0] * n
        if self.folder is not None:
            # A second learn() with this callback continues the file (its rows so far kept).
            self._metrics = MetricsCsv(self.folder, self.episodes or None)
        self._start = time.perf_counter()

    def _on_step(self) -> bool:
        dones, infos = self.locals["dones"], self.locals["infos"]
        for i, done in enumerate(dones):
            self._length[i] += 1
            if not done:
                continue
            info = infos[i]
            n_sv, length = self._current[i], self._length[i]
            if info.get("n_sv") != n_sv:
                raise RuntimeError(
                    f"env {i} ran an episode with N_sv {info.get('n_sv')}, the curriculum drew "
                    f"{n_sv}: wrap every env in CurriculumOptions (make_sb3_env does)"
                )
            self._current[i], self._length[i] = self._next[i], 0
            if "fault" in info:
                self.faults += 1
                print(f"sumo-acl: env {i}: simulator fault, episode discarded ({self.faults} so "
                      f"far): {info['fault']}", file=sys.stderr)  # fmt: skip
                self.logger.record("faults/discarded_episodes", self.faults)
            else:
                self._finished(i, info, n_sv, length)
            if self.max_episodes is not None and self.episodes >= self.max_episodes:
                return False
            self._next[i] = self.curriculum.sample()
            self._push(i)
        return True

    def _finished(self, env: int, info: dict[str, Any], n_sv: int, length: int) -> None:
        ret = float(info["episode_return"])
        self.curriculum.update(n_sv, ret)
        probs = self.curriculum.probabilities()
        row = metrics_row(
            self.episodes, env, n_sv, info["task"], info["outcome"], ret, length, info["time"],
            self.num_timesteps, self.elapsed, probs,
        )  # fmt: skip
        self.episodes += 1
        self._outcomes.append(info["outcome"] == "success")
        if self._metrics is not None:
            self._metrics.write(row)
        log = self.logger
        log.record_mean("episode/return", ret)
        log.record_mean("episode/n_sv", n_sv)
        log.record_mean("episode/success", float(info["outcome"] == "success"))
        for k in range(N_ARMS):
            log.record(f"curriculum/prob_{k}", row[f"prob_{k}"])
        if self.on_episode is not None:
            self.on_episode(row)

    @property
    def elapsed(self) -> float:
        """Seconds since training started."""
        return time.perf_counter() - self._start

    def _on_training_end(self) -> None:
        if self._metrics is not None:
            self._metrics.close()
            self._metrics = None


class PolicySnapshots(BaseCallback):
    """Keeps the policy in ``folder/snapshots`` as ``policy.pt`` files, as ``sumo-acl train`` does.

    The untrained policy, then the policy after the first PPO update at least ``every``
    episodes (counted by ``counter``) after the last snapshot, and the final one; indexed in
    ``snapshots.csv``, so ``sumo-acl evaluate --snapshots`` draws the learning curve. Put it
    after ``counter`` in the callback list.
    """

    def __init__(self, folder: str | Path, every: int, counter: CurriculumCallback) -> None:
        super().__init__(0)
        if every < 1:
            raise ValueError(f"every = {every}: must be at least 1")
        self.folder, self.every, self.counter = Path(folder), every, counter
        self._last = -1

    def _snap(self) -> None:
        from sumo_acl.train.trainer import write_snapshot

        episodes = self.counter.episodes
        write_snapshot(
            self.folder, actor_from_sb3(self.model.policy), episodes, self.num_timesteps,
            self.counter.elapsed,
        )  # fmt: skip
        self._last = episodes

    def _on_training_start(self) -> None:
        self._snap()

    def _on_rollout_start(self) -> None:
        # Called after each PPO update (and before the first rollout).
        if self.counter.episodes - self._last >= self.every:
            self._snap()

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        if self.counter.episodes != self._last:
            self._snap()


def actor_from_sb3(policy: BasePolicy) -> Actor:
    """Our :class:`.Actor` with the weights of an SB3 one-hidden-layer MLP policy.

    Its greedy actions are SB3's deterministic ones (the same layers, in the same order).
    Raises ``ValueError`` for other architectures; evaluate their ``.zip`` instead.
    """
    if not isinstance(policy, ActorCriticPolicy) or not isinstance(
        policy.pi_features_extractor, FlattenExtractor
    ):
        raise ValueError(
            f"{type(policy).__name__}: only an actor-critic MlpPolicy converts to a policy.pt"
        )
    layers = list(policy.mlp_extractor.policy_net)
    kinds = {nn.Tanh: "tanh", nn.ReLU: "relu"}
    if len(layers) != 2 or not isinstance(layers[0], nn.Linear) or type(layers[1]) not in kinds:
        raise ValueError(
            "only a policy with one hidden layer (tanh or relu) converts to a policy.pt"
        )
    space = policy.action_space
    assert isinstance(space, gym.spaces.Discrete)
    shape = PolicyShape(
        tuple(policy.observation_space.shape or ()), int(space.n), layers[0].out_features,
        kinds[type(layers[1])],
    )  # fmt: skip
    actor = Actor(shape, torch.Generator().manual_seed(0))
    actor.net[0].load_state_dict(layers[0].state_dict())
    actor.net[2].load_state_dict(policy.action_net.state_dict())
    actor.eval()
    return actor
