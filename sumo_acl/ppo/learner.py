"""The paper's PPO: clipped objective, separate actor and critic optimisers, GAE."""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from sumo_acl.ppo.gae import gae
from sumo_acl.ppo.loss import actor_loss, critic_loss
from sumo_acl.ppo.numpy_actor import NumpyActor
from sumo_acl.ppo.policy import Actor, Critic, PolicyShape
from sumo_acl.ppo.rollout import Rollout
from sumo_acl.scenario.schema import PpoSettings


@dataclass(frozen=True)
class UpdateStats:
    """What one PPO update reports (means over its gradient steps)."""

    actor_loss: float
    critic_loss: float
    entropy: float
    approx_kl: float
    clip_fraction: float
    samples: int
    seconds: float


class PPO:
    """PPO with the paper's settings; every random draw from generators seeded by ``seed``.

    Action selection is batched over envs and skips ``torch.distributions`` (its per-call
    argument validation costs more than the tiny networks) and torch itself (see :meth:`act`).
    """

    def __init__(
        self, settings: PpoSettings, obs_shape: tuple[int, ...], n_actions: int, seed: int
    ) -> None:
        torch.set_num_threads(settings.torch_threads)
        self.settings = settings
        init = torch.Generator().manual_seed(seed)
        self.actor = Actor(
            PolicyShape(tuple(obs_shape), n_actions, settings.actor_hidden, settings.activation),
            init,
        )
        self.critic = Critic(obs_shape, settings.critic_hidden, settings.activation, init)
        self.actor_optim = torch.optim.Adam(self.actor.parameters(), lr=settings.actor_lr)
        self.critic_optim = torch.optim.Adam(self.critic.parameters(), lr=settings.critic_lr)
        # Separate streams: sampling actions and shuffling minibatches do not disturb each other.
        self.sample_rng = np.random.default_rng([seed, 1])
        self.shuffle_rng = np.random.default_rng([seed, 2])
        self.updates = 0
        self._sync_actor()

    def act(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sample an action for each observation of a batch; returns (actions, log-probs).

        Runs :meth:`numpy_actor` (see :mod:`sumo_acl.ppo.numpy_actor`), drawing from this
        learner's own sampling stream.
        """
        return self._actor_np.sample(obs, self.sample_rng.random(len(obs)))

    def numpy_actor(self) -> NumpyActor:
        """The actor as of the last update, in numpy: what rollout workers run."""
        return self._actor_np

    def _sync_actor(self) -> None:
        first, last = self.actor.net[0], self.actor.net[2]
        assert isinstance(first, torch.nn.Linear) and isinstance(last, torch.nn.Linear)
        w1, b1, w2, b2 = (
            t.detach().double().numpy().copy()
            for t in (first.weight, first.bias, last.weight, last.bias)
        )
        self._actor_np = NumpyActor(w1, b1, w2, b2, self.settings.activation)

    @torch.no_grad()
    def values(self, obs: np.ndarray) -> np.ndarray:
        """Critic values of a batch of observations."""
        return self.critic(torch.as_tensor(obs, dtype=torch.float32)).numpy().astype(np.float64)

    def advantages(self, rollout: Rollout) -> tuple[np.ndarray, np.ndarray]:
        """GAE advantages and value targets of the filled part of ``rollout``, (T, n_envs)."""
        s = self.settings
        n = rollout.size
        obs_shape = rollout.obs.shape[2:]
        flat = n * rollout.n_envs
        values = self.values(rollout.obs[:n].reshape(flat, *obs_shape)).reshape(n, rollout.n_envs)
        next_obs = rollout.next_obs[:n].reshape(flat, *obs_shape)
        next_values = self.values(next_obs).reshape(n, rollout.n_envs)
        return gae(
            rollout.rewards[:n],
            values,
            next_values,
            rollout.terminated[:n],
            rollout.truncated[:n],
            s.gamma,
            s.gae_lambda,
            s.bootstrap_timeouts,
            rollout.valid[:n],
        )

    def update(self, rollout: Rollout) -> UpdateStats:
        """Learn from the filled part of ``rollout`` (epochs x shuffled minibatches)."""
        start = time.perf_counter()
        s = self.settings
        n = rollout.size
        if n == 0 or not rollout.valid[:n].any():
            raise ValueError("update on a rollout without transitions")
        adv, returns = self.advantages(rollout)
        obs_shape = rollout.obs.shape[2:]
        keep = rollout.valid[:n].ravel()
        b_obs = torch.as_tensor(rollout.obs[:n].reshape(n * rollout.n_envs, *obs_shape)[keep])
        b_actions = torch.as_tensor(rollout.actions[:n].ravel()[keep])
        b_logp = torch.as_tensor(rollout.log_probs[:n].ravel()[keep])
        b_adv = torch.as_tensor(adv.ravel()[keep], dtype=torch.float32)
        b_ret = torch.as_tensor(returns.ravel()[keep], dtype=torch.float32)
        total = b_obs.shape[0]
        mb = min(s.minibatch_size, total)
        sums = np.zeros(5)
        count = 0
        for _ in range(s.epochs):
            order = torch.as_tensor(self.shuffle_rng.permutation(total))
            for lo in range(0, total, mb):
                idx = order[lo : lo + mb]
                sums += self._step(b_obs[idx], b_actions[idx], b_logp[idx], b_adv[idx], b_ret[idx])
                count += 1
        self.updates += 1
        self._sync_actor()
        m = sums / max(count, 1)
        return UpdateStats(
            float(m[0]),
            float(m[1]),
            float(m[2]),
            float(m[3]),
            float(m[4]),
            total,
            time.perf_counter() - start,
        )

    def _step(
        self,
        obs: torch.Tensor,
        actions: torch.Tensor,
        old_logp: torch.Tensor,
        adv: torch.Tensor,
        returns: torch.Tensor,
    ) -> np.ndarray:
        s = self.settings
        if s.normalize_advantages and adv.numel() > 1:
            adv = (adv - adv.mean()) / (adv.std() + 1e-8)
        terms = actor_loss(
            torch.log_softmax(self.actor(obs), dim=1), actions, old_logp, adv, s.clip,
            s.entropy_coef,
        )  # fmt: skip
        self.actor_optim.zero_grad(set_to_none=True)
        terms.loss.backward()
        torch.nn.utils.clip_grad_norm_(self.actor.parameters(), s.max_grad_norm)
        self.actor_optim.step()

        value_loss = critic_loss(self.critic(obs), returns)
        self.critic_optim.zero_grad(set_to_none=True)
        value_loss.backward()
        torch.nn.utils.clip_grad_norm_(self.critic.parameters(), s.max_grad_norm)
        self.critic_optim.step()
        return np.array(
            [
                terms.loss.item(),
                value_loss.item(),
                terms.entropy.item(),
                terms.approx_kl.item(),
                terms.clip_fraction.item(),
            ]
        )

    def state_dict(self) -> dict[str, Any]:
        """A snapshot of networks, optimisers and random streams: enough to continue bit for bit."""
        # Deep-copied: the optimisers' state dicts share tensors that later steps change in place.
        return copy.deepcopy(
            {
                "actor": self.actor.state_dict(),
                "critic": self.critic.state_dict(),
                "actor_optim": self.actor_optim.state_dict(),
                "critic_optim": self.critic_optim.state_dict(),
                "sample_rng": self.sample_rng.bit_generator.state,
                "shuffle_rng": self.shuffle_rng.bit_generator.state,
                "updates": self.updates,
            }
        )

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`."""
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.actor_optim.load_state_dict(state["actor_optim"])
        self.critic_optim.load_state_dict(state["critic_optim"])
        self.sample_rng.bit_generator.state = state["sample_rng"]
        self.shuffle_rng.bit_generator.state = state["shuffle_rng"]
        self.updates = int(state["updates"])
        self._sync_actor()
