"""The numpy update against torch: autograd of the paper's losses, torch's clipping and Adam."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from sumo_acl.ppo import PPO
from sumo_acl.ppo.adam import Adam, clip_grad_norm
from sumo_acl.ppo.backprop import Mlp, actor_loss_grad, critic_loss_grad, log_softmax
from sumo_acl.ppo.loss import actor_loss, critic_loss
from sumo_acl.scenario.schema import PpoSettings

OBS = (7, 6)
N = 96


def batch(seed: int) -> dict[str, np.ndarray]:
    """Observations, actions, old log-probs far from the current ones, advantages of both signs."""
    rng = np.random.default_rng(seed)
    return {
        "obs": rng.normal(size=(N, int(np.prod(OBS)))).astype(np.float32),
        "actions": rng.integers(0, 5, N),
        # Ratios from about e^-1 to e^1: many samples beyond the clip range on both sides.
        "old_log_p": (np.log(0.2) + rng.uniform(-1.0, 1.0, N)).astype(np.float32),
        "adv": rng.normal(size=N).astype(np.float32),
        "returns": rng.normal(2.0, 3.0, N).astype(np.float32),
    }


def torch_grads(net: torch.nn.Module) -> np.ndarray:
    return np.concatenate([p.grad.numpy().ravel() for p in net.parameters()])  # type: ignore[union-attr]


@pytest.mark.parametrize("activation", ["tanh", "relu"])
def test_actor_and_critic_gradients_are_autograd_s(activation: str) -> None:
    settings = PpoSettings(activation=activation, entropy_coef=0.05)
    ppo = PPO(settings, OBS, 5, seed=3)
    with torch.no_grad():  # larger logits: a policy far from uniform
        ppo.actor.net[2].weight.mul_(30.0)
    b = batch(1)
    x = torch.as_tensor(b["obs"])
    terms = actor_loss(
        torch.log_softmax(ppo.actor(x), dim=1), torch.as_tensor(b["actions"]),
        torch.as_tensor(b["old_log_p"]), torch.as_tensor(b["adv"]), settings.clip,
        settings.entropy_coef,
    )  # fmt: skip
    terms.loss.backward()
    assert 0.2 < terms.clip_fraction.item() < 0.9  # both kinds of sample are in the batch

    actor = ppo._actor_mlp
    hidden, logits = actor.forward(b["obs"])
    d_logits, mine = actor_loss_grad(
        logits, b["actions"], b["old_log_p"], b["adv"], settings.clip, settings.entropy_coef
    )
    assert d_logits.dtype == np.float32
    actor.backward(b["obs"], hidden, d_logits)
    np.testing.assert_allclose(actor.grad, torch_grads(ppo.actor), rtol=1e-4, atol=1e-6)
    expected = [terms.loss, terms.entropy, terms.approx_kl, terms.clip_fraction]
    np.testing.assert_allclose(mine, [t.item() for t in expected], rtol=1e-5)

    value_loss = critic_loss(ppo.critic(x), torch.as_tensor(b["returns"]))
    value_loss.backward()
    critic = ppo._critic_mlp
    hidden, values = critic.forward(b["obs"])
    d_values, loss = critic_loss_grad(values[:, 0], b["returns"])
    critic.backward(b["obs"], hidden, d_values[:, None])
    np.testing.assert_allclose(critic.grad, torch_grads(ppo.critic), rtol=1e-4, atol=1e-6)
    assert loss == pytest.approx(value_loss.item(), rel=1e-6)


def test_a_tie_between_the_surrogate_s_branches_passes_the_whole_gradient() -> None:
    """Ratio 1 inside the clip range: min(rA, clip(r)A) is both; torch passes all of it."""
    logits = np.zeros((2, 5), dtype=np.float32)
    d_logits, _ = actor_loss_grad(
        logits, np.array([0, 3]), np.full(2, np.log(0.2), np.float32),
        np.array([1.0, -2.0], np.float32), 0.2, 0.0,
    )  # fmt: skip
    # d(-mean r A)/d logit_k = -A / n (1[k = a] - p_k), with p_k = 0.2 and r = 1.
    expected = np.zeros((2, 5))
    for row, (a, adv) in enumerate(((0, 1.0), (3, -2.0))):
        expected[row] = -adv / 2 * (np.eye(5)[a] - 0.2)
    np.testing.assert_allclose(d_logits, expected, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("max_norm", [0.05, 100.0])
def test_clipped_adam_steps_follow_torch_s(max_norm: float) -> None:
    """Ten steps on one buffer: clipping (active, or not) and Adam's moments and bias terms."""
    rng = np.random.default_rng(4)
    params = rng.normal(size=40).astype(np.float32)
    reference = torch.nn.Parameter(torch.as_tensor(params.copy()))
    optim = torch.optim.Adam([reference], lr=0.01)
    mine = Adam(params, lr=0.01)
    for _ in range(10):
        grad = rng.normal(size=40).astype(np.float32)
        reference.grad = torch.as_tensor(grad.copy())
        norm = torch.nn.utils.clip_grad_norm_([reference], max_norm).item()
        optim.step()
        assert clip_grad_norm(grad, max_norm) == pytest.approx(norm, rel=1e-5)
        mine.step(grad)
        np.testing.assert_allclose(params, reference.detach().numpy(), rtol=1e-5, atol=1e-7)
    assert mine.steps == 10


def test_adam_state_round_trip_continues_identically() -> None:
    a = Adam(np.ones(6, dtype=np.float32), lr=0.1)
    for g in (np.arange(6.0), -np.arange(6.0)):
        a.step(g.astype(np.float32))
    b = Adam(a.params.copy(), lr=0.5)
    b.load_state_dict(a.state_dict())
    grad = np.linspace(-1, 1, 6).astype(np.float32)
    a.step(grad)
    b.step(grad)
    np.testing.assert_array_equal(a.params, b.params)
    assert (b.lr, b.steps) == (0.1, 3)


def test_the_torch_modules_are_views_of_the_numpy_buffers() -> None:
    ppo = PPO(PpoSettings(), OBS, 5, seed=0)
    ppo._actor_mlp.params[0] += 1.0
    assert ppo.actor.net[0].weight[0, 0].item() == ppo._actor_mlp.w1[0, 0]
    with torch.no_grad():
        ppo.critic.net[2].bias.fill_(7.0)
    assert ppo._critic_mlp.b2[0] == 7.0
    with pytest.raises(ValueError, match=r"^activation 'gelu': allowed: tanh, relu$"):
        Mlp(3, 4, 2, "gelu")


def test_log_softmax_is_stable_for_logits_far_apart() -> None:
    logits = np.array([[1000.0, 999.0, 0.0], [-1000.0, -1001.0, -2000.0]], dtype=np.float32)
    log_p, p = log_softmax(logits)
    expected = torch.log_softmax(torch.as_tensor(logits, dtype=torch.float64), dim=1).numpy()
    np.testing.assert_allclose(log_p, expected, rtol=1e-6)
    np.testing.assert_allclose(p.sum(axis=1), 1.0, rtol=1e-6)
    assert log_p.dtype == p.dtype == np.float32


def test_a_ratio_on_the_clip_edge_is_not_counted_as_clipped() -> None:
    logits = np.zeros((2, 2), dtype=np.float32)
    log_p = log_softmax(logits)[0][:, 0]
    old = log_p - np.array([0.2, 0.0], dtype=np.float32)
    edge = float(np.exp(log_p[0] - old[0]) - 1.0)  # ratio - 1 of sample 0, as the code has it
    _, terms = actor_loss_grad(logits, np.zeros(2, int), old, np.ones(2, np.float32), edge, 0.0)
    assert terms[3] == 0.0
    _, terms = actor_loss_grad(logits, np.zeros(2, int), old, np.ones(2, np.float32), 0.1, 0.0)
    assert terms[3] == 0.5


def test_clipping_scales_only_a_gradient_above_the_limit() -> None:
    small = np.array([0.3, 0.4], dtype=np.float32)
    assert clip_grad_norm(small, 100.0) == pytest.approx(0.5)
    np.testing.assert_array_equal(small, np.array([0.3, 0.4], dtype=np.float32))
    # torch's factor max / (norm + 1e-6): at a norm of 5e-6 the 1e-6 counts.
    tiny = np.array([3e-6, 4e-6], dtype=np.float32)
    clip_grad_norm(tiny, 1e-6)
    np.testing.assert_allclose(tiny, np.array([3e-6, 4e-6]) / 6, rtol=1e-5)


def test_the_update_runs_in_float32_and_its_state_is_a_copy() -> None:
    from sumo_acl.ppo import Rollout

    ppo = PPO(PpoSettings(epochs=1, minibatch_size=8), OBS, 5, seed=2)
    rng = np.random.default_rng(3)
    obs = rng.normal(size=(8, *OBS)).astype(np.float32)
    actions, log_p = ppo.act(obs)
    rollout = Rollout(8, 1, OBS)
    rollout.put(0, obs, actions, log_p, rng.normal(size=8), np.zeros(8), np.zeros(8), obs,
                np.ones(8, bool))  # fmt: skip
    state = ppo.state_dict()
    before = {k: v.clone() for k, v in state["actor"].items()}
    ppo.update(rollout)
    for mlp, optim in ((ppo._actor_mlp, ppo.actor_optim), (ppo._critic_mlp, ppo.critic_optim)):
        assert mlp.params.dtype == mlp.grad.dtype == optim.exp_avg_sq.dtype == np.float32
    # The snapshot kept the weights of its moment, not views of the moving ones.
    for name, tensor in state["actor"].items():
        torch.testing.assert_close(tensor, before[name], rtol=0, atol=0)
    assert not torch.equal(state["actor"]["net.0.weight"], ppo.actor.net[0].weight.detach())


def test_the_learner_caps_numpy_s_blas_threads() -> None:
    from threadpoolctl import threadpool_info, threadpool_limits

    threadpool_limits(2, user_api="blas")
    PPO(PpoSettings(torch_threads=1), OBS, 5, seed=0)
    assert {p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"} == {1}
