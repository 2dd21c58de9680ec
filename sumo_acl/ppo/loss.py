"""The PPO actor and critic losses of one minibatch, named after the paper's symbols."""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass(frozen=True)
class ActorLoss:
    """The actor's loss on a minibatch and what it is made of."""

    loss: torch.Tensor
    """-mean(L^CLIP) - c_H * H: the quantity gradient descent minimises (scalar)."""
    surrogate: torch.Tensor
    """Per-sample L^CLIP = min(r A, clip(r, 1 - eps, 1 + eps) A)."""
    entropy: torch.Tensor
    """Mean entropy H of the action distributions (scalar)."""
    approx_kl: torch.Tensor
    """The low-variance estimator of KL(old || new): mean of (r - 1) - log r (no gradient)."""
    clip_fraction: torch.Tensor
    """Share of samples whose ratio lies outside [1 - eps, 1 + eps] (no gradient)."""


def actor_loss(
    log_p_all: torch.Tensor,
    actions: torch.Tensor,
    old_log_p: torch.Tensor,
    advantages: torch.Tensor,
    clip: float,
    entropy_coef: float,
) -> ActorLoss:
    """PPO's clipped surrogate objective (Schulman et al. 2017, Eq. 7) with an entropy bonus.

    ``log_p_all`` are the current policy's log-probabilities of every action, shape (n, A);
    ``old_log_p`` the log-probability of the taken ``actions`` under the policy that collected
    them. With r = exp(log pi(a|s) - log pi_old(a|s)), a sample whose ratio has left the clip
    range in the direction its advantage pushes (r > 1 + eps with A > 0, r < 1 - eps with
    A < 0) contributes no gradient.
    """
    log_p = log_p_all.gather(1, actions[:, None]).squeeze(1)
    entropy = -(log_p_all.exp() * log_p_all).sum(dim=1).mean()
    log_ratio = log_p - old_log_p
    ratio = log_ratio.exp()
    surrogate = torch.min(ratio * advantages, ratio.clamp(1.0 - clip, 1.0 + clip) * advantages)
    with torch.no_grad():
        approx_kl = ((ratio - 1.0) - log_ratio).mean()
        clip_fraction = ((ratio - 1.0).abs() > clip).float().mean()
    return ActorLoss(
        -surrogate.mean() - entropy_coef * entropy, surrogate, entropy, approx_kl, clip_fraction
    )


def critic_loss(values: torch.Tensor, returns: torch.Tensor) -> torch.Tensor:
    """Half the mean squared error between V(s) and the GAE value targets."""
    return 0.5 * (values - returns).pow(2).mean()
