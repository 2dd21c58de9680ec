"""No-op lane changes masked out of the actor (``[ppo] mask_actions``), from the lanes row."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from sumo_acl.ppo import PPO, Rollout, load_policy, save_policy
from sumo_acl.ppo.masking import MASKED_LOGIT, lane_mask
from sumo_acl.ppo.numpy_actor import NumpyActor
from sumo_acl.scenario.schema import PpoSettings

#: An observation of 8 rows: the 7 of vehicles and the lanes row last.
OBS = (8, 6)
LANES_AT = 7 * 6


def with_lanes(rng: np.random.Generator, n: int, left: list[int], right: list[int]) -> np.ndarray:
    """``n`` random observations whose lanes row cycles through the given flags."""
    obs = rng.normal(0.0, 0.5, size=(n, *OBS)).astype(np.float32)
    obs[:, 7] = 0.0
    obs[:, 7, 0] = [left[i % len(left)] for i in range(n)]
    obs[:, 7, 1] = [right[i % len(right)] for i in range(n)]
    return obs


def test_lane_mask_offsets_only_the_impossible_lane_changes() -> None:
    flat = np.zeros((4, 48), dtype=np.float32)
    flat[:, LANES_AT : LANES_AT + 2] = [[1, 1], [1, 0], [0, 1], [0, 0]]
    flat[:, LANES_AT + 2 :] = 0.0
    m = MASKED_LOGIT
    expected = [[0, 0, 0, 0, 0], [0, 0, m, 0, 0], [m, 0, 0, 0, 0], [m, 0, m, 0, 0]]
    np.testing.assert_array_equal(lane_mask(flat, LANES_AT, 5), expected)
    assert lane_mask(flat, LANES_AT, 5).dtype == np.float32
    # A flag is 1 or 0; anything at or below one half reads as "no-op".
    flat[0, LANES_AT : LANES_AT + 2] = [0.5, 0.51]
    np.testing.assert_array_equal(lane_mask(flat[:1], LANES_AT, 5), [[m, 0, 0, 0, 0]])


def numpy_actor(lanes_at: int | None) -> NumpyActor:
    """An actor whose raw logits favour the lane changes strongly."""
    rng = np.random.default_rng(0)
    w1, b1 = rng.normal(size=(16, 48)), rng.normal(size=16)
    w2, b2 = rng.normal(size=(5, 16)) * 0.1, np.array([5.0, 0.0, 5.0, 0.0, 0.0])
    return NumpyActor(w1, b1, w2, b2, "tanh", lanes_at)


def test_numpy_actor_never_draws_a_masked_lane_change() -> None:
    rng = np.random.default_rng(1)
    obs = with_lanes(rng, 400, [0, 1, 0], [0, 0, 1, 1])
    masked, free = numpy_actor(LANES_AT), numpy_actor(None)
    p = np.exp(masked.log_probs(obs))
    np.testing.assert_allclose(p.sum(axis=1), 1.0, rtol=1e-12)
    assert np.all(p[obs[:, 7, 0] == 0, 0] == 0.0) and np.all(p[obs[:, 7, 1] == 0, 2] == 0.0)
    actions, log_p = masked.sample(obs, rng.random(400))
    assert not np.any((actions == 0) & (obs[:, 7, 0] == 0))
    assert not np.any((actions == 2) & (obs[:, 7, 1] == 0))
    assert np.all(np.isfinite(log_p))
    # Where both changes are possible the mask changes nothing.
    both = with_lanes(rng, 10, [1], [1])
    np.testing.assert_array_equal(masked.log_probs(both), free.log_probs(both))
    # Unmasked, the favoured lane changes are drawn most of the time.
    assert np.isin(free.sample(obs, rng.random(400))[0], (0, 2)).mean() > 0.9


def test_torch_actor_masks_as_the_numpy_actor_and_greedy_skips_no_ops() -> None:
    settings = PpoSettings(mask_actions=True)
    ppo = PPO(settings, OBS, 5, seed=0)
    assert ppo.lanes_at == LANES_AT and ppo.actor.shape.lanes_at == LANES_AT
    with torch.no_grad():  # make the raw logits favour the lane changes
        ppo.actor.net[2].bias[:] = torch.tensor([5.0, 0.0, 5.0, 0.0, 0.0])
    ppo._sync_actor()
    obs = with_lanes(np.random.default_rng(2), 60, [0, 1, 0], [0, 0, 1])
    with torch.no_grad():
        torch_log_p = torch.log_softmax(ppo.actor(torch.as_tensor(obs)), dim=1).numpy()
    numpy_log_p = ppo.numpy_actor().log_probs(obs)
    possible = np.exp(numpy_log_p) > 0
    np.testing.assert_allclose(torch_log_p[possible], numpy_log_p[possible], atol=1e-5)
    greedy = ppo.actor.greedy(obs)
    assert np.all(np.where(obs[:, 7, 0] == 1, True, greedy != 0))
    assert np.all(np.where(obs[:, 7, 1] == 1, True, greedy != 2))
    assert set(greedy[(obs[:, 7, 0] == 1) & (obs[:, 7, 1] == 0)]) == {0}


def test_no_gradient_reaches_a_lane_change_masked_in_every_state() -> None:
    """The update masks too: an action never possible keeps its output weights."""
    for mask_actions in (True, False):
        ppo = PPO(PpoSettings(mask_actions=mask_actions, minibatch_size=32, epochs=2), OBS, 5, 4)
        rng = np.random.default_rng(3)
        rollout = Rollout(16, 4, OBS)
        for _ in range(16):
            obs = with_lanes(rng, 4, [0], [1])  # left never possible, right always
            actions, logp = ppo.act(obs)
            reward = rng.normal(size=4)
            rollout.add(obs, actions, logp, reward, np.zeros(4), np.zeros(4), obs)
        before = [p.detach().clone() for p in ppo.actor.net[2].parameters()]
        ppo.update(rollout)
        w2, b2 = ppo.actor.net[2].weight.detach(), ppo.actor.net[2].bias.detach()
        unchanged = torch.equal(w2[0], before[0][0]) and b2[0] == before[1][0]
        assert unchanged == mask_actions
        assert not torch.equal(w2[2], before[0][2])  # the possible one learns either way


def test_policy_file_keeps_the_mask(tmp_path: Path) -> None:
    ppo = PPO(PpoSettings(mask_actions=True), OBS, 5, seed=0)
    path = tmp_path / "policy.pt"
    save_policy(ppo.actor, path)
    actor = load_policy(path)
    assert actor.shape.lanes_at == LANES_AT
    obs = with_lanes(np.random.default_rng(4), 30, [0, 1], [1, 0, 0])
    np.testing.assert_array_equal(actor.greedy(obs), ppo.actor.greedy(obs))
    # A file written before masking existed has no such key: nothing is masked.
    payload = torch.load(path, weights_only=True)
    del payload["lanes_at"]
    torch.save(payload, path)
    assert load_policy(path).shape.lanes_at is None


def test_unmasked_learner_has_no_lanes_index() -> None:
    assert PPO(PpoSettings(), OBS, 5, seed=0).lanes_at is None
    assert PPO(PpoSettings(), OBS, 5, seed=0).numpy_actor().lanes_at is None
    with pytest.raises(ValueError, match="activation 'gelu'"):
        NumpyActor(np.zeros((2, 48)), np.zeros(2), np.zeros((5, 2)), np.zeros(5), "gelu", 42)
