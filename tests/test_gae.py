from __future__ import annotations

import numpy as np
import pytest

from sumo_acl.ppo import gae


def col(*x: float) -> np.ndarray:
    return np.array(x, dtype=np.float64)[:, None]


def test_gae_against_hand_computation() -> None:
    g, lam = 0.9, 0.5
    r, v, nv = col(1, 2, 3), col(0.5, 1.0, 1.5), col(1.0, 1.5, 2.0)
    term, trunc = col(0, 0, 1), col(0, 0, 0)
    adv, ret = gae(r, v, nv, term, trunc, g, lam)
    d2 = 3 - 1.5  # terminal: no bootstrap
    d1 = 2 + g * 1.5 - 1.0
    d0 = 1 + g * 1.0 - 0.5
    a2 = d2
    a1 = d1 + g * lam * a2
    a0 = d0 + g * lam * a1
    np.testing.assert_allclose(adv[:, 0], [a0, a1, a2])
    np.testing.assert_allclose(ret[:, 0], [a0 + 0.5, a1 + 1.0, a2 + 1.5])


def test_episode_boundary_stops_the_advantage() -> None:
    r, v, nv = col(1, 1), col(0, 0), col(5, 7)
    adv, _ = gae(r, v, nv, col(1, 0), col(0, 0), 0.9, 1.0)
    assert adv[0, 0] == pytest.approx(1.0)  # nothing from the next episode leaks in
    assert adv[1, 0] == pytest.approx(1 + 0.9 * 7)


def test_timeout_bootstrapping_changes_the_value_target() -> None:
    r, v, nv = col(1.0), col(2.0), col(10.0)
    term, trunc = col(0), col(1)
    _, boot = gae(r, v, nv, term, trunc, 0.9, 0.95, bootstrap_timeouts=True)
    _, cut = gae(r, v, nv, term, trunc, 0.9, 0.95, bootstrap_timeouts=False)
    assert boot[0, 0] == pytest.approx(1 + 0.9 * 10)  # the time-out keeps V(s')
    assert cut[0, 0] == pytest.approx(1.0)  # treated as terminal


def test_parallel_envs_are_independent() -> None:
    rng = np.random.default_rng(0)
    r, v, nv = (rng.normal(size=(6, 3)) for _ in range(3))
    term = (rng.random((6, 3)) < 0.2).astype(float)
    trunc = np.zeros((6, 3))
    adv, _ = gae(r, v, nv, term, trunc, 0.9, 0.95)
    for e in range(3):
        one, _ = gae(r[:, [e]], v[:, [e]], nv[:, [e]], term[:, [e]], trunc[:, [e]], 0.9, 0.95)
        np.testing.assert_allclose(adv[:, [e]], one)


def forward_gae(
    r: np.ndarray,
    v: np.ndarray,
    nv: np.ndarray,
    term: np.ndarray,
    trunc: np.ndarray,
    valid: np.ndarray,
    g: float,
    lam: float,
    bootstrap: bool,
) -> np.ndarray:
    """A_t = sum_k (g lam)^k delta_{t+k} up to the step that ends t's episode segment.

    delta_t = r_t + g V(s'_t) [not terminal] - V(s_t); a segment ends at a terminated or
    truncated step, before an invalid slot, or at the rollout's end. Invalid slots get 0.
    """
    steps, n_envs = r.shape
    adv = np.zeros_like(r)
    for e in range(n_envs):
        for t in range(steps):
            if not valid[t, e]:
                continue
            total, k = 0.0, 0
            while True:
                u = t + k
                ends_here = term[u, e] or (trunc[u, e] and not bootstrap)
                delta = r[u, e] + (0.0 if ends_here else g * nv[u, e]) - v[u, e]
                total += (g * lam) ** k * delta
                if term[u, e] or trunc[u, e] or u + 1 == steps or not valid[u + 1, e]:
                    break
                k += 1
            adv[t, e] = total
    return adv


@pytest.mark.parametrize("bootstrap", [True, False])
def test_truncation_and_an_invalid_slot_inside_a_multi_env_rollout(bootstrap: bool) -> None:
    g, lam = 0.9, 0.8
    steps = 6
    rng = np.random.default_rng(3)
    r, v, nv = (rng.normal(size=(steps, 3)) for _ in range(3))
    term, trunc = np.zeros((steps, 3)), np.zeros((steps, 3))
    valid = np.ones((steps, 3), dtype=bool)
    trunc[2, 0] = 1.0  # env 0: a time-out at t = 2, a new episode from t = 3 ending at t = 5
    term[5, 0] = 1.0
    valid[3, 1] = False  # env 1: t = 3 lost to a fault; nothing of it or after it flows back
    r[3, 1], v[3, 1], nv[3, 1] = 1e6, -1e6, 1e6  # whatever an invalid slot holds
    term[1, 2] = 1.0  # env 2: ends at t = 1, the next episode runs past the rollout's end
    adv, ret = gae(r, v, nv, term, trunc, g, lam, bootstrap, valid)
    np.testing.assert_allclose(adv, forward_gae(r, v, nv, term, trunc, valid, g, lam, bootstrap))
    np.testing.assert_allclose(ret[valid], (adv + v)[valid])
    assert adv[3, 1] == 0.0
    # Two entries by hand. The time-out's own advantage is its TD error alone:
    d = r[2, 0] + (g * nv[2, 0] if bootstrap else 0.0) - v[2, 0]
    assert adv[2, 0] == pytest.approx(d)
    # Env 1 at t = 2, just before the lost slot: bootstrapped from its own next state, no more.
    assert adv[2, 1] == pytest.approx(r[2, 1] + g * nv[2, 1] - v[2, 1])
    # and t = 1 sees t = 2 discounted by g lam.
    d1 = r[1, 1] + g * nv[1, 1] - v[1, 1]
    assert adv[1, 1] == pytest.approx(d1 + g * lam * adv[2, 1])
