"""Reward scaling by the running spread of the discounted return (``reward_scaling``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from sumo_acl.ppo import PPO, Rollout
from sumo_acl.ppo.scaling import CLIP, EPSILON, PRIOR_COUNT, ReturnScaler
from sumo_acl.scenario.schema import PpoSettings

OBS = (7, 6)


def flags(steps: int, n_envs: int, ends: tuple[tuple[int, int], ...] = ()) -> np.ndarray:
    out = np.zeros((steps, n_envs))
    for t, e in ends:
        out[t, e] = 1.0
    return out


def test_the_statistics_are_those_of_every_discounted_return_and_the_prior() -> None:
    rng = np.random.default_rng(0)
    rewards = rng.normal(3.0, 2.0, size=(500, 2))
    ends = tuple((t, t % 2) for t in range(0, 500, 37))
    scaler = ReturnScaler(0.9, 2)
    scaled = scaler.scale(rewards, flags(500, 2, ends), flags(500, 2), np.ones((500, 2), bool))
    # The discounted returns by hand, each env's reset after its episode ends.
    rets, running = [], [0.0, 0.0]
    for t in range(500):
        for e in range(2):
            running[e] = 0.9 * running[e] + rewards[t, e]
            rets.append(running[e])
            if (t, e) in ends:
                running[e] = 0.0
    rets_a = np.array(rets)
    # The prior (mean 0, variance 1, weight PRIOR_COUNT) pooled with the data.
    n = len(rets_a) + PRIOR_COUNT
    mean = rets_a.sum() / n
    var = (PRIOR_COUNT * (1.0 + mean**2) + ((rets_a - mean) ** 2).sum()) / n
    assert scaler.count == pytest.approx(n) and scaler.mean == pytest.approx(mean, rel=1e-9)
    assert scaler.var == pytest.approx(var, rel=1e-6)
    assert scaler.returns == pytest.approx(running)
    # The last reward seen (env 1's last) over the spread after its own update: the final one.
    assert scaled[-1, 1] == pytest.approx(rewards[-1, 1] / np.sqrt(var + EPSILON), rel=1e-6)


def test_a_lost_step_resets_its_env_and_counts_nothing() -> None:
    scaler = ReturnScaler(0.5, 1)
    valid = np.array([[True], [False], [True]])
    scaler.scale(np.array([[2.0], [100.0], [4.0]]), flags(3, 1), flags(3, 1), valid)
    assert scaler.count == pytest.approx(2 + PRIOR_COUNT)
    assert scaler.returns == [4.0]  # not 0.5 * 2 + 4: the lost step ended the episode


def test_scaled_rewards_are_clipped_and_signs_kept() -> None:
    scaler = ReturnScaler(0.9, 1)
    out = scaler.scale(np.array([[1e6], [-1e6]]), flags(2, 1), flags(2, 1), np.ones((2, 1), bool))
    assert out[0, 0] == CLIP and out[1, 0] < 0
    with pytest.raises(ValueError, match=r"^a rollout of 2 envs for a scaler of 1$"):
        scaler.scale(np.zeros((1, 2)), flags(1, 2), flags(1, 2), np.ones((1, 2), bool))


def rollout(rewards: np.ndarray, seed: int, ppo: PPO) -> Rollout:
    rng = np.random.default_rng(seed)
    steps = len(rewards)
    obs = rng.normal(size=(steps, *OBS)).astype(np.float32)
    actions, log_p = ppo.act(obs)
    out = Rollout(steps, 1, OBS)
    ends = (rng.random(steps) < 0.1).astype(float)
    out.put(0, obs, actions, log_p, rewards, ends, np.zeros(steps), obs, np.ones(steps, bool))
    return out


@pytest.mark.parametrize("scaling", ["none", "returns"])
def test_with_scaling_an_update_does_not_depend_on_the_reward_s_unit(scaling: str) -> None:
    settings = PpoSettings(reward_scaling=scaling, epochs=2, minibatch_size=64,  # type: ignore[arg-type]
                           normalize_advantages=False)  # fmt: skip
    rewards = np.random.default_rng(1).normal(size=256)
    weights = []
    for unit in (1.0, 1000.0):
        ppo = PPO(settings, OBS, 5, seed=2)
        ppo.update(rollout(rewards * unit, 3, ppo))
        weights.append(ppo.actor.net[0].weight.detach().clone())
    same = torch.allclose(weights[0], weights[1], rtol=1e-3, atol=1e-6)
    assert same == (scaling == "returns")


def test_the_scaler_s_state_goes_into_the_learner_s_and_back() -> None:
    settings = dataclasses.replace(PpoSettings(), reward_scaling="returns", minibatch_size=64,
                                   epochs=1)  # fmt: skip
    rewards = np.random.default_rng(4).normal(size=128)
    a = PPO(settings, OBS, 5, seed=5)
    a.update(rollout(rewards, 6, a))
    b = PPO(settings, OBS, 5, seed=5)
    b.load_state_dict(a.state_dict())
    assert b.scaler is not None and a.scaler is not None
    assert b.scaler.state_dict() == a.scaler.state_dict()
    nxt = rollout(rewards[::-1].copy(), 7, a)
    a.update(nxt)
    b.update(nxt)
    torch.testing.assert_close(a.actor.state_dict(), b.actor.state_dict(), rtol=0, atol=0)
    assert PPO(PpoSettings(), OBS, 5, seed=5).state_dict().get("scaler") is None


def test_the_first_step_is_scaled_against_the_prior() -> None:
    scaler = ReturnScaler(0.9, 1)
    out = scaler.scale(np.array([[1e-3]]), flags(1, 1), flags(1, 1), np.ones((1, 1), bool))
    # Pooled with a prior of mean 0, variance 1 and weight PRIOR_COUNT: one sample of 1e-3.
    n = 1 + PRIOR_COUNT
    mean = 1e-3 / n
    var = (PRIOR_COUNT * (1.0 + mean**2) + (1e-3 - mean) ** 2) / n
    assert out[0, 0] == pytest.approx(1e-3 / np.sqrt(var + EPSILON), rel=1e-9)


def test_a_truncation_also_ends_the_discounted_return() -> None:
    scaler = ReturnScaler(0.5, 2)
    truncated = flags(2, 2, ((0, 0),))
    scaler.scale(np.ones((2, 2)), flags(2, 2), truncated, np.ones((2, 2), bool))
    assert scaler.returns == [1.0, 1.5]


def test_a_lost_step_of_one_env_leaves_the_others_of_that_step_alone() -> None:
    scaler = ReturnScaler(0.5, 2)
    valid = np.array([[False, True]])
    out = scaler.scale(np.array([[1.0, 2.0]]), flags(1, 2), flags(1, 2), valid)
    assert out[0, 0] == 0.0 and out[0, 1] > 0.0 and scaler.returns == [0.0, 2.0]


def test_a_constant_return_divides_by_about_1e4_not_by_zero() -> None:
    scaler = ReturnScaler(0.9, 1)
    n = 20000
    rewards = np.zeros((n + 1, 1))
    rewards[-1] = 1e-6
    out = scaler.scale(rewards, flags(n + 1, 1), flags(n + 1, 1), np.ones((n + 1, 1), bool))
    assert scaler.var < EPSILON
    assert out[-1, 0] == pytest.approx(1e-6 / np.sqrt(scaler.var + EPSILON), rel=1e-9)
