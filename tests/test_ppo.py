"""The PPO learner on problems whose answer is known, and policy files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from sumo_acl.ppo import PPO, PolicyShape, Rollout, load_policy, save_policy
from sumo_acl.ppo.policy import Actor
from sumo_acl.scenario.schema import PpoSettings

OBS = (7, 6)


def contextual_bandit_obs(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Observations whose cell (0, 0) names the rewarded action (one of 5)."""
    target = rng.integers(5, size=n)
    obs = rng.normal(0.0, 0.1, size=(n, *OBS)).astype(np.float32)
    obs[:, 0, 0] = (target - 2) / 2.0
    return obs, target


def test_ppo_solves_a_contextual_bandit() -> None:
    settings = PpoSettings(rollout_steps=256, minibatch_size=64, epochs=10, entropy_coef=0.0)
    ppo = PPO(settings, OBS, 5, seed=3)
    rng = np.random.default_rng(0)
    n_envs, steps = 8, 32
    rollout = Rollout(steps, n_envs, OBS)
    for _ in range(25):
        obs, target = contextual_bandit_obs(rng, steps * n_envs)
        obs, target = obs.reshape(steps, n_envs, *OBS), target.reshape(steps, n_envs)
        for t in range(steps):
            actions, logp = ppo.act(obs[t])
            reward = (actions == target[t]).astype(float)
            ones = np.ones(n_envs)
            rollout.add(obs[t], actions, logp, reward, ones, 0 * ones, obs[t])
        ppo.update(rollout)
        rollout.clear()
    test_obs, test_target = contextual_bandit_obs(np.random.default_rng(99), 1000)
    accuracy = (ppo.actor.greedy(test_obs) == test_target).mean()
    assert accuracy > 0.95
    # A one-step episode's value is its expected reward: the probability of the right action.
    with torch.no_grad():
        probs = torch.softmax(ppo.actor(torch.as_tensor(test_obs)), dim=1).numpy()
    p_right = probs[np.arange(1000), test_target]
    assert ppo.values(test_obs).mean() == pytest.approx(p_right.mean(), abs=0.1)


def test_ppo_learns_to_wait_for_a_delayed_reward() -> None:
    """A chain: action 4 moves right, the end pays 1, anything else ends the episode with 0."""
    length, gamma = 4, 0.9
    settings = PpoSettings(gamma=gamma, rollout_steps=256, minibatch_size=64, epochs=10)
    ppo = PPO(settings, OBS, 5, seed=1)
    n_envs, steps = 4, 64

    def observe(pos: np.ndarray) -> np.ndarray:
        obs = np.zeros((len(pos), *OBS), dtype=np.float32)
        obs[np.arange(len(pos)), 0, 0] = 1.0
        obs[np.arange(len(pos)), 1 + pos, 1] = 1.0  # one-hot position
        return obs

    pos = np.zeros(n_envs, dtype=int)
    rollout = Rollout(steps, n_envs, OBS)
    for _ in range(30):
        for _t in range(steps):
            obs = observe(pos)
            actions, logp = ppo.act(obs)
            advance = actions == 4
            new_pos = np.where(advance, pos + 1, pos)
            reached = new_pos == length
            reward = reached.astype(float)
            terminated = (~advance | reached).astype(float)
            rollout.add(
                obs, actions, logp, reward, terminated, np.zeros(n_envs), observe(new_pos % length)
            )
            pos = np.where(terminated > 0, 0, new_pos)
        ppo.update(rollout)
        rollout.clear()
    start = observe(np.arange(length))
    assert (ppo.actor.greedy(start) == 4).all()
    # V(pos) = gamma^(length - 1 - pos) under the optimal policy.
    expected = gamma ** (length - 1 - np.arange(length))
    np.testing.assert_allclose(ppo.values(start), expected, atol=0.1)


def test_same_seed_same_learner_and_state_round_trip() -> None:
    settings = PpoSettings(rollout_steps=64, minibatch_size=16, epochs=2)
    rng = np.random.default_rng(0)
    obs, target = contextual_bandit_obs(rng, 64)

    def run(ppo: PPO) -> tuple[np.ndarray, float]:
        rollout = Rollout(64, 1, OBS)
        actions = np.zeros(64, dtype=int)
        for t in range(64):
            a, logp = ppo.act(obs[t : t + 1])
            actions[t] = a[0]
            rollout.add(
                obs[t : t + 1], a, logp, (a == target[t]) * 1.0, [1.0], [0.0], obs[t : t + 1]
            )
        return actions, ppo.update(rollout).actor_loss

    a, b = PPO(settings, OBS, 5, seed=7), PPO(settings, OBS, 5, seed=7)
    first_a, first_b = run(a), run(b)
    np.testing.assert_array_equal(first_a[0], first_b[0])
    assert first_a[1] == first_b[1]
    # A learner restored from a state dict continues exactly like the original.
    c = PPO(settings, OBS, 5, seed=12345)
    c.load_state_dict(a.state_dict())
    next_a, next_c = run(a), run(c)
    np.testing.assert_array_equal(next_a[0], next_c[0])
    assert next_a[1] == next_c[1]
    for pa, pc in zip(a.actor.parameters(), c.actor.parameters(), strict=True):
        assert torch.equal(pa, pc)
    assert not np.array_equal(run(PPO(settings, OBS, 5, seed=8))[0], run(a)[0])


def test_network_sizes_are_the_papers() -> None:
    ppo = PPO(PpoSettings(), OBS, 5, seed=0)
    assert [p.shape for p in ppo.actor.parameters()] == [(128, 42), (128,), (5, 128), (5,)]
    assert [p.shape for p in ppo.critic.parameters()] == [(64, 42), (64,), (1, 64), (1,)]
    assert ppo.actor_optim.lr == 5e-4
    assert ppo.critic_optim.lr == 1e-3
    assert torch.get_num_threads() == 1


def test_policy_file_round_trip_and_bad_files(tmp_path: Path) -> None:
    ppo = PPO(PpoSettings(), OBS, 5, seed=0)
    path = tmp_path / "policy.pt"
    save_policy(ppo.actor, path)
    actor = load_policy(path, PolicyShape(OBS, 5, 128, "tanh"))
    obs = np.random.default_rng(0).normal(size=(10, *OBS)).astype(np.float32)
    np.testing.assert_array_equal(actor.greedy(obs), ppo.actor.greedy(obs))
    assert [p.name for p in tmp_path.iterdir()] == ["policy.pt"]  # no temporary left

    with pytest.raises(ValueError, match="observation \\(7, 6\\) and 5 actions; the env has"):
        load_policy(path, PolicyShape((8, 6), 5, 128, "tanh"))
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"not a torch file")
    with pytest.raises(ValueError, match="not a readable torch file"):
        load_policy(junk)
    other = tmp_path / "other.pt"
    torch.save({"weights": torch.zeros(3)}, other)
    with pytest.raises(ValueError, match="not a sumo-acl policy"):
        load_policy(other)
    payload = torch.load(path, weights_only=True)
    payload["version"] = 99
    torch.save(payload, other)
    with pytest.raises(ValueError, match="version 99; this sumo-acl reads version 1"):
        load_policy(other)
    with pytest.raises(FileNotFoundError, match="not found"):
        load_policy(tmp_path / "missing.pt")
    # Weights that would evaluate silently wrong, or not fit: one line each.
    for change, message in (
        (lambda w: w["net.2.bias"].fill_(float("nan")), "non-finite weights .* in net.2.bias"),
        (lambda w: w["net.0.weight"].fill_(float("inf")), "non-finite weights .* in net.0.weight"),
        (
            lambda w: w.update({"net.2.bias": torch.zeros(9)}),
            r"do not fit the declared layout \(Error\(s\) in loading state_dict for Actor",
        ),
        (lambda w: w.update({"net.2.bias": "x"}), "not a set of float tensors"),
    ):
        payload = torch.load(path, weights_only=True)
        change(payload["state_dict"])
        torch.save(payload, other)
        with pytest.raises(ValueError, match=message) as err:
            load_policy(other)
        assert "\n" not in str(err.value)


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("activation", "gelu", "activation = 'gelu': allowed: 'tanh', 'relu'"),
        ("activation", None, "activation = None: allowed: 'tanh', 'relu'"),
        ("hidden", "big", "hidden = 'big': not a positive integer"),
        ("hidden", 0, "hidden = 0: not a positive integer"),
        ("hidden", True, "hidden = True: not a positive integer"),
        ("n_actions", -5, "n_actions = -5: not a positive integer"),
        ("n_actions", 2.0, "n_actions = 2.0: not a positive integer"),
        ("obs_shape", [], "obs_shape = []: not a list of positive integers"),
        ("obs_shape", [7, 0], "obs_shape = [7, 0]: not a list of positive integers"),
        ("obs_shape", "7x6", "obs_shape = '7x6': not a list of positive integers"),
        ("obs_shape", None, "obs_shape = None: not a list of positive integers"),
        ("lanes_at", 41, "lanes_at = 41: not an index of the 42-value observation"),
        ("lanes_at", -1, "lanes_at = -1: not an index of the 42-value observation"),
        ("lanes_at", True, "lanes_at = True: not an index of the 42-value observation"),
        ("lanes_at", "36", "lanes_at = '36': not an index of the 42-value observation"),
    ],
)
def test_a_policy_file_s_declared_layout_is_checked(
    tmp_path: Path, key: str, value: object, message: str
) -> None:
    """A hand-edited header is one line naming the value (it was a KeyError or a TypeError)."""
    path = tmp_path / "policy.pt"
    save_policy(PPO(PpoSettings(), OBS, 5, seed=0).actor, path)
    payload = torch.load(path, weights_only=True)
    payload[key] = value
    torch.save(payload, path)
    with pytest.raises(ValueError) as err:
        load_policy(path)
    assert str(err.value) == f"policy file {path}: {message}"
    if key == "lanes_at":  # the first and the last valid index load
        for index in (0, 40):
            payload["lanes_at"] = index
            torch.save(payload, path)
            assert load_policy(path).shape.lanes_at == index


def test_the_smallest_layout_loads_and_a_folder_is_named(tmp_path: Path) -> None:
    """One hidden unit and one action are a layout (the checks' lower ends); a folder given
    for a policy file is said to be one."""
    path = tmp_path / "policy.pt"
    save_policy(Actor(PolicyShape(OBS, 1, 1, "relu"), torch.Generator().manual_seed(0)), path)
    shape = load_policy(path).shape
    assert (shape.n_actions, shape.hidden, shape.activation) == (1, 1, "relu")
    with pytest.raises(ValueError) as err:
        load_policy(tmp_path)
    assert str(err.value) == f"policy file {tmp_path}: a folder; give its policy.pt"


def test_an_invalid_slot_does_not_reach_the_update() -> None:
    """A slot lost to a fault changes nothing, whatever it holds: it is not a transition."""
    settings = PpoSettings(rollout_steps=24, minibatch_size=8, epochs=3)
    rng = np.random.default_rng(2)
    obs = rng.normal(size=(12, 2, *OBS)).astype(np.float32)
    rewards = rng.normal(size=(12, 2))

    def update(garbage: float) -> list[torch.Tensor]:
        ppo = PPO(settings, OBS, 5, seed=4)
        rollout = Rollout(12, 2, OBS)
        for t in range(12):
            actions, logp = ppo.act(obs[t])
            valid = np.array([t != 6, True])
            o, r = obs[t].copy(), rewards[t].copy()
            if t == 6:  # env 0's slot 6: a lost step (no cut before it: the learner must cope)
                o[0], r[0], logp[0] = garbage, 1e3 * garbage, garbage
            ends = np.array([t == 11, t % 4 == 3], dtype=float)
            rollout.add(o, actions, logp, r, ends, 0 * ends, obs[(t + 1) % 12], valid)
        ppo.update(rollout)
        return [p.detach().clone() for p in (*ppo.actor.parameters(), *ppo.critic.parameters())]

    clean, dirty = update(0.0), update(7.0)
    assert all(torch.equal(a, b) for a, b in zip(clean, dirty, strict=True))
