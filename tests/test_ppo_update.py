"""The learner's wiring: action sampling, one update step by hand, advantages, the rollout."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch

from sumo_acl.ppo import PPO, NumpyActor, Rollout, gae, load_policy
from sumo_acl.ppo.loss import actor_loss, critic_loss
from sumo_acl.ppo.policy import POLICY_FORMAT, POLICY_VERSION, first_line
from sumo_acl.scenario.schema import PpoSettings

OBS = (7, 6)


def torch_log_probs(ppo: PPO, obs: np.ndarray) -> np.ndarray:
    with torch.no_grad():
        return torch.log_softmax(ppo.actor(torch.as_tensor(obs)), dim=1).double().numpy()


@pytest.mark.parametrize("activation", ["tanh", "relu"])
def test_numpy_act_is_the_torch_actor(activation: str) -> None:
    ppo = PPO(PpoSettings(activation=activation), OBS, 5, seed=1)
    obs = np.random.default_rng(0).normal(size=(64, *OBS)).astype(np.float32)
    actions, log_p = ppo.act(obs)
    assert actions.dtype == np.int64 and log_p.dtype == np.float32
    expected = torch_log_probs(ppo, obs)[np.arange(64), actions]
    np.testing.assert_allclose(log_p, expected, atol=1e-5)


def test_act_samples_each_action_at_its_probability() -> None:
    ppo = PPO(PpoSettings(), OBS, 5, seed=2)
    with torch.no_grad():  # a peaked policy: the actor's last layer scaled up
        ppo.actor.net[2].weight.mul_(300.0)
    ppo._sync_actor()
    obs = np.random.default_rng(1).normal(size=(2, *OBS)).astype(np.float32)
    p = np.exp(torch_log_probs(ppo, obs))
    draws = np.stack([ppo.act(obs)[0] for _ in range(4000)])
    for row in range(2):
        freq = np.bincount(draws[:, row], minlength=5) / 4000
        np.testing.assert_allclose(freq, p[row], atol=0.03)


def test_act_is_stable_for_large_logits() -> None:
    ppo = PPO(PpoSettings(), OBS, 5, seed=3)
    with torch.no_grad():
        ppo.actor.net[2].weight.mul_(1e5)  # logits in the thousands: exp would overflow
    ppo._sync_actor()
    obs = np.random.default_rng(2).normal(size=(8, *OBS)).astype(np.float32)
    obs[0] *= 100.0  # rows whose logits differ by far more than exp's range
    actions, log_p = ppo.act(obs)
    assert np.isfinite(log_p).all() and (log_p <= 0).all()
    np.testing.assert_allclose(log_p, torch_log_probs(ppo, obs)[np.arange(8), actions], atol=1e-3)


def test_sampling_and_shuffling_streams_are_separate_and_seeded() -> None:
    a, b = PPO(PpoSettings(), OBS, 5, seed=9), PPO(PpoSettings(), OBS, 5, seed=9)
    assert not np.array_equal(a.sample_rng.random(8), a.shuffle_rng.random(8))
    np.testing.assert_array_equal(
        b.sample_rng.random(8), PPO(PpoSettings(), OBS, 5, 9).sample_rng.random(8)
    )
    assert a.updates == 0


def rollout_of(rng: np.random.Generator, steps: int, n_envs: int, ppo: PPO) -> Rollout:
    rollout = Rollout(steps, n_envs, OBS)
    for t in range(steps):
        obs = rng.normal(size=(n_envs, *OBS)).astype(np.float32)
        actions, logp = ppo.act(obs)
        ends = (rng.random(n_envs) < 0.3).astype(float)
        trunc = ((rng.random(n_envs) < 0.2) & (ends == 0)).astype(float)
        rollout.add(obs, actions, logp, rng.normal(size=n_envs), ends, trunc, obs[::-1] * 0.5)
        del t
    return rollout


@pytest.mark.parametrize(("steps", "n_envs"), [(2, 1), (4, 3)])
def test_one_epoch_one_minibatch_update_is_one_adam_step_on_the_whole_batch(
    steps: int, n_envs: int
) -> None:
    """The update by hand: GAE, normalised advantages, one clipped step per network.

    The reference is torch: autograd of :mod:`sumo_acl.ppo.loss`, torch's clipping and Adam.
    """
    settings = PpoSettings(epochs=1, minibatch_size=64, actor_lr=0.01, critic_lr=0.02)
    ppo, twin = PPO(settings, OBS, 5, seed=4), PPO(settings, OBS, 5, seed=4)
    actor_optim = torch.optim.Adam(twin.actor.parameters(), lr=settings.actor_lr)
    critic_optim = torch.optim.Adam(twin.critic.parameters(), lr=settings.critic_lr)
    rollout = rollout_of(np.random.default_rng(5), steps, n_envs, ppo)
    adv, ret = twin.advantages(rollout)
    obs = torch.as_tensor(rollout.obs.reshape(-1, *OBS))
    a = torch.as_tensor(adv.ravel(), dtype=torch.float32)
    a = (a - a.mean()) / (a.std() + 1e-8)
    terms = actor_loss(
        torch.log_softmax(twin.actor(obs), dim=1), torch.as_tensor(rollout.actions.ravel()),
        torch.as_tensor(rollout.log_probs.ravel()), a, settings.clip, settings.entropy_coef,
    )  # fmt: skip
    terms.loss.backward()
    torch.nn.utils.clip_grad_norm_(twin.actor.parameters(), settings.max_grad_norm)
    actor_optim.step()
    v_loss = critic_loss(twin.critic(obs), torch.as_tensor(ret.ravel(), dtype=torch.float32))
    v_loss.backward()
    torch.nn.utils.clip_grad_norm_(twin.critic.parameters(), settings.max_grad_norm)
    critic_optim.step()

    stats = ppo.update(rollout)
    for net, ref in ((ppo.actor, twin.actor), (ppo.critic, twin.critic)):
        for p, q in zip(net.parameters(), ref.parameters(), strict=True):
            torch.testing.assert_close(p, q, rtol=1e-4, atol=1e-5)
    assert stats.actor_loss == pytest.approx(terms.loss.item(), rel=1e-5)
    assert stats.critic_loss == pytest.approx(v_loss.item(), rel=1e-5)
    assert stats.entropy == pytest.approx(terms.entropy.item(), rel=1e-5)
    # The first step's policy is the one that acted: ratios of 1 (up to float32 rounding).
    assert abs(stats.approx_kl) < 1e-6 and stats.clip_fraction == 0.0
    assert stats.samples == steps * n_envs and 0.0 < stats.seconds < 60.0
    assert ppo.updates == 1
    again = ppo.update(rollout)  # the policy has moved: ratios differ from 1
    assert ppo.updates == 2
    assert again.approx_kl > 0.0 and again.approx_kl != again.clip_fraction
    assert PPO(settings, OBS, 5, seed=4).critic_optim.lr == 0.02


def test_a_single_sample_minibatch_is_not_normalised_to_nan() -> None:
    ppo = PPO(PpoSettings(epochs=2, minibatch_size=1), OBS, 5, seed=6)
    stats = ppo.update(rollout_of(np.random.default_rng(7), 3, 1, ppo))
    assert math.isfinite(stats.actor_loss)
    assert all(torch.isfinite(p).all() for p in ppo.actor.parameters())


def test_update_refuses_a_rollout_without_transitions() -> None:
    ppo = PPO(PpoSettings(), OBS, 5, seed=0)
    with pytest.raises(ValueError, match=r"^update on a rollout without transitions$"):
        ppo.update(Rollout(4, 2, OBS))
    lost = Rollout(4, 2, OBS)
    lost.add(np.zeros((2, *OBS)), [0, 0], [0.0, 0.0], [1.0, 1.0], [1, 1], [0, 0],
             np.zeros((2, *OBS)), np.array([False, False]))  # fmt: skip
    with pytest.raises(ValueError, match="without transitions"):
        ppo.update(lost)
    one = Rollout(4, 1, OBS)
    one.add(np.zeros((1, *OBS)), [1], [-1.6], [1.0], [1.0], [0.0], np.zeros((1, *OBS)))
    assert ppo.update(one).samples == 1


@pytest.mark.parametrize("bootstrap", [True, False])
def test_advantages_use_the_critic_and_the_timeout_setting(bootstrap: bool) -> None:
    settings = PpoSettings(bootstrap_timeouts=bootstrap, gamma=0.9, gae_lambda=0.7)
    ppo = PPO(settings, OBS, 5, seed=8)
    rollout = rollout_of(np.random.default_rng(9), 5, 2, ppo)
    assert rollout.truncated.any()
    values = ppo.values(rollout.obs.reshape(-1, *OBS)).reshape(5, 2)
    next_values = ppo.values(rollout.next_obs.reshape(-1, *OBS)).reshape(5, 2)
    expected = gae(rollout.rewards, values, next_values, rollout.terminated, rollout.truncated,
                   0.9, 0.7, bootstrap, rollout.valid)  # fmt: skip
    adv, ret = ppo.advantages(rollout)
    np.testing.assert_allclose(adv, expected[0])
    np.testing.assert_allclose(ret, expected[1])
    other = gae(rollout.rewards, values, next_values, rollout.terminated, rollout.truncated,
                0.9, 0.7, not bootstrap, rollout.valid)  # fmt: skip
    assert not np.allclose(adv, other[0])


def test_gae_defaults_to_bootstrapping_and_computes_in_float64() -> None:
    r = np.array([[1.0], [2.0]], dtype=np.float32) / 3
    v, nv = np.full((2, 1), 0.1, np.float32), np.full((2, 1), 10.0, np.float32)
    trunc = np.array([[0.0], [1.0]])
    adv, _ = gae(r, v, nv, np.zeros((2, 1)), trunc, 0.9, 0.95)
    boot, _ = gae(r, v, nv, np.zeros((2, 1)), trunc, 0.9, 0.95, True)
    np.testing.assert_array_equal(adv, boot)
    assert adv.dtype == np.float64
    a1 = float(r[1, 0]) + 0.9 * float(nv[1, 0]) - float(v[1, 0])
    a0 = float(r[0, 0]) + 0.9 * float(nv[0, 0]) - float(v[0, 0]) + 0.9 * 0.95 * a1
    assert adv[:, 0].tolist() == pytest.approx([a0, a1], rel=1e-13)


def test_clip_fraction_counts_only_ratios_beyond_the_range() -> None:
    ratios = torch.tensor([1.25, 0.75, 1.3, 1.0], dtype=torch.float64)
    logits = torch.zeros(4, 2, dtype=torch.float64)
    log_p = torch.log_softmax(logits, dim=1)
    old = log_p[:, 0] - torch.log(ratios)
    terms = actor_loss(log_p, torch.zeros(4, dtype=torch.int64), old, torch.ones(4), 0.25, 0.0)
    assert terms.clip_fraction.item() == pytest.approx(0.25)  # 1.25 and 0.75 sit on the edge


def test_rollout_stores_cuts_and_clears() -> None:
    r = Rollout(3, 2, OBS)
    assert (r.capacity, r.n_envs, r.size, r.full) == (3, 2, 0, False)
    assert r.log_probs.dtype == np.float32 and r.rewards.dtype == np.float64
    assert r.terminated.dtype == r.truncated.dtype == np.float64 and r.actions.dtype == np.int64
    for t in range(3):
        r.add(np.full((2, *OBS), t), [t, t], [-0.5, -0.5], [1.0, 2.0], [0, 0], [0, 0],
              np.zeros((2, *OBS)))  # fmt: skip
    assert r.full and r.valid.all()
    with pytest.raises(RuntimeError, match=r"^rollout is full; update and clear it first$"):
        r.add(np.zeros((2, *OBS)), [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], np.zeros((2, *OBS)))
    r.clear()
    assert r.size == 0 and not r.full


def test_initial_weights_are_orthogonal_with_the_stated_gains() -> None:
    ppo = PPO(PpoSettings(), OBS, 5, seed=0)
    for layer, gain in ((ppo.actor.net[0], math.sqrt(2)), (ppo.actor.net[2], 0.01),
                        (ppo.critic.net[0], math.sqrt(2)), (ppo.critic.net[2], 1.0)):  # fmt: skip
        s = torch.linalg.svdvals(layer.weight.detach())
        torch.testing.assert_close(s, torch.full_like(s, gain), rtol=1e-4, atol=1e-6)
        assert not layer.bias.any()


def test_first_line_of_an_error() -> None:
    assert first_line(ValueError("bad file.\nsecond line\n")) == "bad file"
    assert first_line(ValueError("  trailing dots... ")) == "trailing dots"
    assert first_line(KeyError()) == "KeyError"
    assert first_line(ValueError("bad tensor X.")) == "bad tensor X"  # only dots and spaces go


class Payload:
    """A pickled object: a policy file must never unpickle code."""


def test_policy_files_are_loaded_without_unpickling_code(tmp_path: Path) -> None:
    path = tmp_path / "evil.pt"
    torch.save({"format": POLICY_FORMAT, "version": POLICY_VERSION, "x": Payload()}, path)
    with pytest.raises(ValueError, match=r"not a readable torch file \(Weights only load"):
        load_policy(path)
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"not a torch file")
    with pytest.raises(ValueError, match=r"not a readable torch file \((?!None\))"):
        load_policy(junk)


def test_a_worker_s_part_goes_into_its_column_and_keep_shortens_the_rollout() -> None:
    r = Rollout(3, 2, OBS)
    steps = np.arange(3.0)
    obs = np.ones((3, *OBS), dtype=np.float32) * steps[:, None, None]
    r.put(1, obs, [1, 2, 3], [-0.1, -0.2, -0.3], steps, [0, 0, 1], [0, 1, 0], obs + 1,
          [True, False, True])  # fmt: skip
    assert r.full and r.size == 3
    np.testing.assert_array_equal(r.obs[:, 1], obs)
    np.testing.assert_array_equal(r.next_obs[:, 1], obs + 1)
    assert not r.obs[:, 0].any()  # the other worker's column is untouched
    assert r.actions[:, 1].tolist() == [1, 2, 3] and r.rewards[:, 1].tolist() == [0, 1, 2]
    np.testing.assert_allclose(r.log_probs[:, 1], [-0.1, -0.2, -0.3])
    assert r.terminated[:, 1].tolist() == [0, 0, 1] and r.truncated[:, 1].tolist() == [0, 1, 0]
    assert r.valid[:, 1].tolist() == [True, False, True] and r.valid[:, 0].all()
    with pytest.raises(ValueError, match=r"^2 steps for a rollout of 3$"):
        r.put(0, obs[:2], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0], obs[:2], [True, True])
    r.keep(3)
    assert r.size == 3
    r.keep(1)
    assert r.size == 1 and not r.full
    r.keep(0)
    assert r.size == 0
    for bad in (-1, 1):
        with pytest.raises(ValueError, match=rf"^keep {bad} steps: the rollout holds 0$"):
            r.keep(bad)


def test_an_action_covers_its_cumulative_probability_up_to_and_including_it() -> None:
    """Action k is drawn for u in (cdf(k-1), cdf(k)]: u at cdf(0) exactly is action 0's."""
    zeros = np.zeros
    actor = NumpyActor(zeros((3, 4)), zeros(3), zeros((2, 3)), zeros(2), "tanh")
    obs = zeros((1, 4))
    cdf0 = float(np.exp(actor.log_probs(obs))[0, 0])
    assert actor.sample(obs, np.array([cdf0]))[0].tolist() == [0]
    assert actor.sample(obs, np.array([np.nextafter(cdf0, 1.0)]))[0].tolist() == [1]
    with pytest.raises(ValueError, match=r"^activation 'gelu': allowed: tanh, relu$"):
        NumpyActor(zeros((3, 4)), zeros(3), zeros((2, 3)), zeros(2), "gelu")


def test_the_package_loads_its_torch_side_on_first_use() -> None:
    import sumo_acl.ppo as package
    from sumo_acl.ppo import learner, policy

    assert package.PPO is learner.PPO and package.load_policy is policy.load_policy
    with pytest.raises(AttributeError, match=r"^module 'sumo_acl.ppo' has no attribute 'nope'$"):
        package.nope  # noqa: B018
