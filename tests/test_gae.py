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
