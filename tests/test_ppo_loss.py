"""PPO's clipped objective on hand-built minibatches, written from the equations.

L^CLIP = mean_i min(r_i A_i, clip(r_i, 1 - eps, 1 + eps) A_i), r_i = pi(a_i|s_i) / pi_old(a_i|s_i);
the actor minimises -L^CLIP - c_H H. The critic minimises 0.5 mean (V - R)^2.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from sumo_acl.ppo import PPO, Rollout
from sumo_acl.ppo.loss import actor_loss, critic_loss
from sumo_acl.scenario.schema import PpoSettings

EPS = 0.2
#: (ratio, advantage) per sample: every side of the clip range with both signs of A.
CASES = [
    (1.5, 2.0),  # above 1 + eps, A > 0: clipped to 1.2 A, no gradient
    (1.5, -1.0),  # above, A < 0: min picks r A (the pessimistic side), gradient flows
    (0.5, -2.0),  # below 1 - eps, A < 0: clipped to 0.8 A, no gradient
    (0.5, 1.0),  # below, A > 0: min picks r A, gradient flows
    (1.1, 3.0),  # inside: r A
    (0.9, -1.0),  # inside: r A
]
CLIPPED = [True, False, True, False, False, False]
#: The current policy's probabilities of three actions per sample; action 0 is the one taken.
PROBS = np.array(
    [
        [0.6, 0.3, 0.1],
        [0.45, 0.45, 0.1],
        [0.3, 0.5, 0.2],
        [0.2, 0.2, 0.6],
        [0.55, 0.25, 0.2],
        [0.45, 0.1, 0.45],
    ]
)


def minibatch() -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """Leaf logits, the actions taken, old log-probs giving the CASES' ratios, advantages."""
    logits = torch.tensor(np.log(PROBS), dtype=torch.float64, requires_grad=True)
    ratios = np.array([r for r, _ in CASES])
    old_log_p = torch.tensor(np.log(PROBS[:, 0] / ratios), dtype=torch.float64)
    adv = torch.tensor([a for _, a in CASES], dtype=torch.float64)
    return logits, torch.zeros(len(CASES), dtype=torch.int64), old_log_p, adv


def by_hand_surrogate() -> list[float]:
    out = []
    for r, a in CASES:
        clipped_r = min(max(r, 1 - EPS), 1 + EPS)
        out.append(min(r * a, clipped_r * a))
    return out


def test_surrogate_clip_fraction_and_kl_against_hand_values() -> None:
    logits, actions, old_log_p, adv = minibatch()
    terms = actor_loss(torch.log_softmax(logits, dim=1), actions, old_log_p, adv, EPS, 0.0)
    expected = by_hand_surrogate()
    assert expected == pytest.approx([2.4, -1.5, -1.6, 0.5, 3.3, -0.9])
    np.testing.assert_allclose(terms.surrogate.detach().numpy(), expected, rtol=1e-12)
    assert terms.loss.item() == pytest.approx(-sum(expected) / len(expected), rel=1e-12)
    assert terms.clip_fraction.item() == pytest.approx(4 / 6)  # ratios outside [0.8, 1.2]
    kl = np.mean([(r - 1) - math.log(r) for r, _ in CASES])
    assert terms.approx_kl.item() == pytest.approx(kl, rel=1e-12)


def test_no_gradient_where_the_ratio_is_clipped_and_some_elsewhere() -> None:
    logits, actions, old_log_p, adv = minibatch()
    terms = actor_loss(torch.log_softmax(logits, dim=1), actions, old_log_p, adv, EPS, 0.0)
    terms.loss.backward()
    assert logits.grad is not None
    per_sample = logits.grad.abs().sum(dim=1).numpy()
    for clipped, g in zip(CLIPPED, per_sample, strict=True):
        assert (g == 0.0) if clipped else (g > 1e-3)
    # Where unclipped, dL/dlogit_0 = -(1/n) A r (1 - p_0): raising the taken action's logit
    # raises r; the loss falls for A > 0.
    for i, ((r, a), clipped) in enumerate(zip(CASES, CLIPPED, strict=True)):
        if not clipped:
            expected = -a * r * (1 - PROBS[i, 0]) / len(CASES)
            assert logits.grad[i, 0].item() == pytest.approx(expected, rel=1e-9)


def test_entropy_bonus_lowers_the_loss_by_c_times_h() -> None:
    logits, actions, old_log_p, adv = minibatch()
    log_p = torch.log_softmax(logits, dim=1)
    c = 0.5
    terms = actor_loss(log_p, actions, old_log_p, adv, EPS, c)
    entropy = float(np.mean(-(PROBS * np.log(PROBS)).sum(axis=1)))
    assert terms.entropy.item() == pytest.approx(entropy, rel=1e-12)
    expected = -np.mean(by_hand_surrogate()) - c * entropy
    assert terms.loss.item() == pytest.approx(expected, rel=1e-12)
    # More entropy at the same surrogate is a lower loss: the bonus rewards exploring.
    assert terms.loss.item() < actor_loss(log_p, actions, old_log_p, adv, EPS, 0.0).loss.item()


def test_critic_loss_is_half_the_mean_squared_error() -> None:
    v, ret = torch.tensor([1.0, 2.0, -1.0]), torch.tensor([0.0, 4.0, -1.5])
    assert critic_loss(v, ret).item() == pytest.approx(0.5 * (1 + 4 + 0.25) / 3)


OBS = (7, 6)


def stale_rollout(ratio_sign: float, steps: int = 32) -> Rollout:
    """One-step episodes, all advantages positive, stored log-probs far from the actor's."""
    rng = np.random.default_rng(5)
    rollout = Rollout(steps, 1, OBS)
    for _ in range(steps):
        obs = rng.normal(size=(1, *OBS)).astype(np.float32)
        # log pi_old = log pi -/+ 3: every ratio is e^{+/-3}, far outside [0.8, 1.2].
        log_p = np.array([math.log(0.2) - ratio_sign * 3.0], dtype=np.float32)
        rollout.add(obs, np.array([1]), log_p, np.array([5.0]), [1.0], [0.0], obs)
    return rollout


@pytest.mark.parametrize(("ratio_sign", "actor_moves"), [(1.0, False), (-1.0, True)])
def test_update_leaves_the_actor_alone_when_every_sample_is_clipped(
    ratio_sign: float, actor_moves: bool
) -> None:
    """With A > 0 and r > 1 + eps everywhere the objective is flat; with r < 1 - eps it is not."""
    settings = PpoSettings(
        rollout_steps=32, minibatch_size=8, epochs=2, entropy_coef=0.0, normalize_advantages=False
    )
    ppo = PPO(settings, OBS, 5, seed=0)
    before = [p.detach().clone() for p in ppo.actor.parameters()]
    critic_before = [p.detach().clone() for p in ppo.critic.parameters()]
    stats = ppo.update(stale_rollout(ratio_sign))
    after = list(ppo.actor.parameters())
    same = all(torch.equal(a, b) for a, b in zip(before, after, strict=True))
    assert same is not actor_moves
    assert stats.clip_fraction == pytest.approx(1.0)
    assert not all(
        torch.equal(a, b) for a, b in zip(critic_before, ppo.critic.parameters(), strict=True)
    )
