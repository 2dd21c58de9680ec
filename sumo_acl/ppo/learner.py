"""The paper's PPO: clipped objective, separate actor and critic optimisers, GAE.

The update runs in numpy (:mod:`sumo_acl.ppo.backprop`, :mod:`sumo_acl.ppo.adam`); the torch
actor and critic hold the same weights (their parameters are views of the numpy buffers), so
that policy files, checkpoints and evaluation see every step at once.
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from threadpoolctl import threadpool_limits
from torch import nn

from sumo_acl.ppo.adam import Adam, clip_grad_norm
from sumo_acl.ppo.backprop import Mlp, actor_loss_grad, critic_loss_grad
from sumo_acl.ppo.gae import gae
from sumo_acl.ppo.masking import lane_mask
from sumo_acl.ppo.numpy_actor import NumpyActor
from sumo_acl.ppo.policy import Actor, Critic, PolicyShape
from sumo_acl.ppo.rollout import Rollout
from sumo_acl.ppo.scaling import ReturnScaler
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
        # numpy's BLAS too: its threads cost more than they give on these small matrices.
        threadpool_limits(settings.torch_threads, user_api="blas")
        self.settings = settings
        init = torch.Generator().manual_seed(seed)
        # The lanes row is the observation's last (sumo_acl.envs.observation.lanes_row).
        self.lanes_at = (
            (obs_shape[0] - 1) * int(np.prod(obs_shape[1:])) if settings.mask_actions else None
        )
        self.actor = Actor(
            PolicyShape(
                tuple(obs_shape), n_actions, settings.actor_hidden, settings.activation,
                self.lanes_at,
            ),
            init,
        )  # fmt: skip
        self.critic = Critic(obs_shape, settings.critic_hidden, settings.activation, init)
        n_in = int(np.prod(obs_shape))
        self._actor_mlp = _bind(self.actor.net, n_in, settings.actor_hidden, n_actions, settings)
        self._critic_mlp = _bind(self.critic.net, n_in, settings.critic_hidden, 1, settings)
        self.actor_optim = Adam(self._actor_mlp.params, settings.actor_lr)
        self.critic_optim = Adam(self._critic_mlp.params, settings.critic_lr)
        # Separate streams: sampling actions and shuffling minibatches do not disturb each other.
        self.sample_rng = np.random.default_rng([seed, 1])
        self.shuffle_rng = np.random.default_rng([seed, 2])
        self.updates = 0
        # settings.reward_scaling = "returns": made at the first update (it needs n_envs).
        self.scaler: ReturnScaler | None = None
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
        m = self._actor_mlp
        w1, b1, w2, b2 = (x.astype(np.float64) for x in (m.w1, m.b1, m.w2, m.b2))
        self._actor_np = NumpyActor(w1, b1, w2, b2, self.settings.activation, self.lanes_at)

    def values(self, obs: np.ndarray) -> np.ndarray:
        """Critic values of a batch of observations."""
        return self._critic_mlp.forward(obs.reshape(len(obs), -1))[1][:, 0].astype(np.float64)

    def advantages(
        self, rollout: Rollout, rewards: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """GAE advantages and value targets of the filled part of ``rollout``, (T, n_envs).

        ``rewards`` replaces the rollout's own (the scaled rewards of an update).
        """
        s = self.settings
        n = rollout.size
        obs_shape = rollout.obs.shape[2:]
        flat = n * rollout.n_envs
        values = self.values(rollout.obs[:n].reshape(flat, *obs_shape)).reshape(n, rollout.n_envs)
        next_obs = rollout.next_obs[:n].reshape(flat, *obs_shape)
        next_values = self.values(next_obs).reshape(n, rollout.n_envs)
        return gae(
            rollout.rewards[:n] if rewards is None else rewards,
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
        rewards = None
        if s.reward_scaling == "returns":
            if self.scaler is None:
                self.scaler = ReturnScaler(s.gamma, rollout.n_envs)
            rewards = self.scaler.scale(
                rollout.rewards[:n], rollout.terminated[:n], rollout.truncated[:n],
                rollout.valid[:n],
            )  # fmt: skip
        adv, returns = self.advantages(rollout, rewards)
        keep = rollout.valid[:n].ravel()
        b_obs = rollout.obs[:n].reshape(n * rollout.n_envs, -1)[keep]
        b_actions = rollout.actions[:n].ravel()[keep]
        b_logp = rollout.log_probs[:n].ravel()[keep]
        b_adv = adv.ravel()[keep].astype(np.float32)
        b_ret = returns.ravel()[keep].astype(np.float32)
        total = len(b_obs)
        mb = min(s.minibatch_size, total)
        sums = np.zeros(5)
        count = 0
        for _ in range(s.epochs):
            order = self.shuffle_rng.permutation(total)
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
        obs: np.ndarray,
        actions: np.ndarray,
        old_logp: np.ndarray,
        adv: np.ndarray,
        returns: np.ndarray,
    ) -> np.ndarray:
        """One gradient step of each network on a minibatch; [actor, critic loss, H, kl, clip]."""
        s = self.settings
        if s.normalize_advantages and len(adv) > 1:
            adv = (adv - adv.mean()) / (adv.std(ddof=1) + 1e-8)
        actor, critic = self._actor_mlp, self._critic_mlp
        hidden, logits = actor.forward(obs)
        if self.lanes_at is not None:
            logits = logits + lane_mask(obs, self.lanes_at, logits.shape[1])
        d_logits, terms = actor_loss_grad(logits, actions, old_logp, adv, s.clip, s.entropy_coef)
        actor.backward(obs, hidden, d_logits)
        clip_grad_norm(actor.grad, s.max_grad_norm)
        self.actor_optim.step(actor.grad)

        hidden, values = critic.forward(obs)
        d_values, value_loss = critic_loss_grad(values[:, 0], returns)
        critic.backward(obs, hidden, d_values[:, None])
        clip_grad_norm(critic.grad, s.max_grad_norm)
        self.critic_optim.step(critic.grad)
        return np.array([terms[0], value_loss, terms[1], terms[2], terms[3]])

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
                **({"scaler": self.scaler.state_dict()} if self.scaler is not None else {}),
            }
        )

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`."""
        # In place: the torch parameters stay views of the numpy buffers.
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.actor_optim.load_state_dict(state["actor_optim"])
        self.critic_optim.load_state_dict(state["critic_optim"])
        self.sample_rng.bit_generator.state = state["sample_rng"]
        self.shuffle_rng.bit_generator.state = state["shuffle_rng"]
        self.updates = int(state["updates"])
        if "scaler" in state:
            self.scaler = ReturnScaler(self.settings.gamma, len(state["scaler"]["returns"]))
            self.scaler.load_state_dict(state["scaler"])
        self._sync_actor()


def _bind(net: nn.Sequential, n_in: int, hidden: int, n_out: int, settings: PpoSettings) -> Mlp:
    """A numpy :class:`Mlp` holding ``net``'s initial weights; ``net``'s become views of it."""
    mlp = Mlp(n_in, hidden, n_out, settings.activation)
    first, last = net[0], net[2]
    assert isinstance(first, nn.Linear) and isinstance(last, nn.Linear)
    params = [first.weight, first.bias, last.weight, last.bias]
    for param, view in zip(params, mlp.views(mlp.params), strict=True):
        view[...] = param.detach().numpy()
        param.data = torch.from_numpy(view)
    return mlp
