from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sumo_acl.curriculum import (
    METHODS,
    N_ARMS,
    BanditCurriculum,
    FixedCurriculum,
    ManualCurriculum,
    ProgressCurriculum,
    RandomCurriculum,
    initial_weights,
    make_curriculum,
    mixed_softmax,
)
from sumo_acl.scenario.schema import CurriculumSettings


def softmax(w: list[float]) -> list[float]:
    e = [math.exp(x) for x in w]
    return [x / sum(e) for x in e]


def test_exp_initialisation_is_softmax_of_exp_minus_2i_mixed_with_eta() -> None:
    b = BanditCurriculum(0, init="exp", eta=0.2)
    expected = [0.8 * p + 0.2 / 7 for p in softmax([math.exp(-2 * i) for i in range(7)])]
    np.testing.assert_allclose(b.probabilities(), expected, rtol=1e-12)
    np.testing.assert_allclose(BanditCurriculum(0, init="equal").probabilities(), 1 / 7)


def test_bandit_against_hand_computed_steps() -> None:
    b = BanditCurriculum(0, init="equal", eta=0.2, n_mab=3, alpha=0.1, k0=1.0, k1=1.0)
    p = 1 / 7  # equal weights: every arm 1/7
    # Episode 1: arm 2, return 5. History {5}: R_max = R_min, no spread yet -> r_norm 0.
    b.update(2, 5.0)
    assert b.last_rescaled == 0.0
    np.testing.assert_allclose(b.target_log_weights, np.ones(7))
    # Episode 2: arm 4, return -5. R_min -5, R_max 5: r_norm = 2(-5+5)/(5+5) - 1 = -1.
    b.update(4, -5.0)
    assert b.last_rescaled == pytest.approx(-1 / p)
    assert b.target_log_weights[4] == pytest.approx(1 - 0.1 * 7)
    np.testing.assert_allclose(b.log_weights, np.ones(7))  # not synced between
    np.testing.assert_allclose(b.probabilities(), 1 / 7)
    # Episode 3: arm 4, return 0: r_norm = 2(0+5)/10 - 1 = 0; then the sync (3 = n_mab).
    b.update(4, 0.0)
    assert b.last_rescaled == pytest.approx(0.0)
    np.testing.assert_allclose(b.log_weights, b.target_log_weights)
    w = [1.0] * 7
    w[4] = 1 - 0.7
    np.testing.assert_allclose(b.probabilities(), [0.8 * q + 0.2 / 7 for q in softmax(w)])
    # Episode 4: arm 0, return 5 (= R_max): r_norm = 1, p_0 from the synced weights.
    p0 = b.probabilities()[0]
    b.update(0, 5.0)
    assert b.last_rescaled == pytest.approx(1 / p0)
    assert b.target_log_weights[0] == pytest.approx(1 + 0.1 / p0)
    assert b.log_weights[0] == 1.0  # not synced until episode 6


def test_k0_k1_rescaling() -> None:
    b = BanditCurriculum(0, k0=0.5, k1=2.0)
    b.r_min, b.r_max = -4.0, 6.0
    # 2 (r - k0 Rmin) / (k1 Rmax - k0 Rmin) - 1 = 2 (1 + 2) / (12 + 2) - 1
    assert b.rescale(1.0) == pytest.approx(6 / 14 - 1)


def test_target_syncs_exactly_every_n_mab() -> None:
    b = BanditCurriculum(1, init="equal", n_mab=5, alpha=0.05)
    rng = np.random.default_rng(0)
    synced_at = []
    for episode in range(1, 21):
        before = b.log_weights.copy()
        b.update(int(rng.integers(7)), float(rng.normal()))
        if not np.array_equal(before, b.log_weights):
            synced_at.append(episode)
    assert synced_at == [5, 10, 15, 20]


def test_probability_moves_to_an_arm_whose_reward_rises() -> None:
    b = BanditCurriculum(3, init="exp", eta=0.2, n_mab=200, alpha=0.002)
    rng = np.random.default_rng(4)
    for episode in range(6000):
        arm = b.sample()
        # Arm 5 starts as the worst and becomes the best at episode 1500. Weights sum all
        # rescaled rewards since the start, so the rise must outweigh the bad early history.
        mean = (2.0 if episode >= 1500 else -2.0) if arm == 5 else -0.5 * arm / 6
        b.update(arm, mean + 0.3 * float(rng.normal()))
        if episode == 1499:
            early = b.probabilities()
    late = b.probabilities()
    assert early[5] < 1 / 7
    assert late.argmax() == 5 and late[5] > 0.5
    assert late.min() >= 0.2 / 7 - 1e-12  # eta keeps every arm alive


def test_baselines() -> None:
    f = FixedCurriculum(0, 6)
    assert {f.sample() for _ in range(50)} == {6}
    m = ManualCurriculum(0, ((0, 0), (3, 2), (5, 6)))
    seen = []
    for _ in range(7):
        seen.append(m.sample())
        m.update(seen[-1], 0.0)
    assert seen == [0, 0, 0, 2, 2, 6, 6]
    r = RandomCurriculum(0)
    counts = np.bincount([r.sample() for _ in range(7000)], minlength=7)
    assert counts.min() > 850 and counts.max() < 1150
    with pytest.raises(ValueError, match="start at 0"):
        ManualCurriculum(0, ((1, 0),))
    with pytest.raises(ValueError, match="explicit integer seed"):
        RandomCurriculum(None)
    with pytest.raises(ValueError, match="arm 7"):
        r.update(7, 0.0)


@pytest.mark.parametrize("method", METHODS)
def test_state_round_trip_continues_identically(method: str) -> None:
    settings = CurriculumSettings(n_mab=7)
    a = make_curriculum(method, settings, seed=11)
    for i in range(20):
        a.update(a.sample(), float(i % 5))
    b = make_curriculum(method, settings, seed=99)
    b.load_state_dict(a.state_dict())
    run_a, run_b = [], []
    for c, out in ((a, run_a), (b, run_b)):
        for i in range(30):
            arm = c.sample()
            c.update(arm, float((i * 7) % 3))
            out.append((arm, c.probabilities().tolist()))
    assert run_a == run_b
    assert len(a.probabilities()) == N_ARMS


def test_make_curriculum_unknown_method() -> None:
    allowed = "rd-acppo-exp, rd-acppo-equal, random-cppo, manual-cppo, fixed-ppo, rd-acppo-lp"
    with pytest.raises(ValueError, match=f"^method 'ppo\\+\\+': allowed: {allowed}$"):
        make_curriculum("ppo++", CurriculumSettings(), 0)


def test_a_state_with_integer_weights_still_learns_in_floats() -> None:
    """A state written by hand or through JSON may hold integers; weights must stay floats."""
    b = BanditCurriculum(0, init="equal", n_mab=1, alpha=0.1)
    state = {**b.state_dict(), "log_weights": [1] * 7, "target_log_weights": [1] * 7}
    b.load_state_dict(state)
    # Both as floats at once (a later state_dict, a checkpoint, holds floats, not ints).
    assert all(isinstance(w, float) for w in b.state_dict()["log_weights"])
    assert all(isinstance(w, float) for w in b.state_dict()["target_log_weights"])
    b.r_min, b.r_max = 0.0, 10.0
    b.update(3, 10.0)  # r_norm = 1, p = 1/7: the target weight grows by 0.7, synced at once
    assert b.target_log_weights[3] == pytest.approx(1.7) and b.log_weights[3] == pytest.approx(1.7)


def test_make_curriculum_passes_every_setting_on() -> None:
    settings = CurriculumSettings(
        eta=0.3, n_mab=7, alpha=0.01, k0=0.5, k1=2.0, fixed_n_sv=3,
        manual_schedule=((0, 1), (4, 5)),
    )  # fmt: skip
    for method, init in (("rd-acppo-exp", "exp"), ("rd-acppo-equal", "equal")):
        b = make_curriculum(method, settings, 0)
        assert isinstance(b, BanditCurriculum)
        assert (b.eta, b.n_mab, b.alpha, b.k0, b.k1) == (0.3, 7, 0.01, 0.5, 2.0)
        np.testing.assert_array_equal(b.log_weights, initial_weights(init))  # type: ignore[arg-type]
    fixed = make_curriculum("fixed-ppo", settings, 0)
    assert isinstance(fixed, FixedCurriculum) and fixed.sample() == 3
    manual = make_curriculum("manual-cppo", settings, 0)
    assert isinstance(manual, ManualCurriculum) and manual.schedule == ((0, 1), (4, 5))
    assert isinstance(make_curriculum("random-cppo", settings, 0), RandomCurriculum)
    lp = make_curriculum("rd-acppo-lp", dataclasses.replace(settings, lp_window=9), 0)
    assert isinstance(lp, ProgressCurriculum) and lp.window == 9
    assert (lp.eta, lp.n_mab, lp.alpha, lp.k0, lp.k1) == (0.3, 7, 0.01, 0.5, 2.0)
    np.testing.assert_array_equal(lp.log_weights, initial_weights("exp"))
    log = dataclasses.replace(settings, exp_reading="log")
    for method in ("rd-acppo-exp", "rd-acppo-lp"):
        b = make_curriculum(method, log, 0)
        assert isinstance(b, BanditCurriculum)
        np.testing.assert_array_equal(b.log_weights, initial_weights("exp-log"))
    equal = make_curriculum("rd-acppo-equal", log, 0)
    assert isinstance(equal, BanditCurriculum)
    np.testing.assert_array_equal(equal.log_weights, initial_weights("equal"))


def test_the_two_readings_of_exp() -> None:
    """Literal: e^{-2i} inside the softmax; log: softmax proportional to e^{-2i} (Fig. 3)."""
    np.testing.assert_array_equal(initial_weights("exp-log"), [0, -2, -4, -6, -8, -10, -12])
    np.testing.assert_allclose(initial_weights("exp"), np.exp([0, -2, -4, -6, -8, -10, -12]))
    log = mixed_softmax(initial_weights("exp-log"), 0.2)
    literal = mixed_softmax(initial_weights("exp"), 0.2)
    assert log[0] == pytest.approx(0.8 * (1 - np.exp(-2)) / (1 - np.exp(-14)) + 0.2 / 7)
    assert log[0] == pytest.approx(0.720, abs=5e-4) and literal[0] == pytest.approx(0.273, abs=5e-4)
    np.testing.assert_allclose(log[1:] / log[:-1], _ratio(log), rtol=1e-12)


def _ratio(p: np.ndarray) -> np.ndarray:
    """Successive ratios (p_{i+1} - c) / (p_i - c) = e^{-2} of the softmax part, back to p."""
    c = 0.2 / 7
    return (c + (p[:-1] - c) * np.exp(-2.0)) / p[:-1]


def test_bandit_defaults_are_the_scenario_defaults() -> None:
    b, s = BanditCurriculum(0), CurriculumSettings()
    assert (b.eta, b.n_mab, b.alpha, b.k0, b.k1) == (s.eta, s.n_mab, s.alpha, s.k0, s.k1)
    np.testing.assert_array_equal(b.log_weights, initial_weights("exp"))
    assert b.last_rescaled == 0.0  # nothing rescaled before the first episode


def test_mixed_softmax_survives_large_weights() -> None:
    w = np.zeros(7)
    w[2] = 1000.0  # exp(1000) overflows: the shift by the maximum keeps it finite
    p = mixed_softmax(w, 0.2)
    expected = np.full(7, 0.2 / 7)
    expected[2] += 0.8
    np.testing.assert_allclose(p, expected, atol=1e-12)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: BanditCurriculum(0, eta=1.01), "eta = 1.01: must be in \\[0, 1\\]"),
        (lambda: BanditCurriculum(0, eta=-0.1), "eta = -0.1: must be in \\[0, 1\\]"),
        (lambda: BanditCurriculum(0, n_mab=0), "n_mab = 0: must be >= 1"),
        (lambda: initial_weights("flat"), "'flat': allowed: 'exp', 'exp-log', 'equal'"),
        (lambda: FixedCurriculum(0, 7), "n_sv = 7: must be in 0..6"),
        (lambda: FixedCurriculum(0, -1), "n_sv = -1: must be in 0..6"),
        (lambda: ManualCurriculum(0, ((0, 7),)), "N_sv must be in 0..6"),
        (lambda: ManualCurriculum(0, ((0, 1), (0, 2))), "must start at 0 and increase"),
        (lambda: RandomCurriculum(None), "^seed: a curriculum needs an explicit integer seed$"),
        (lambda: RandomCurriculum(0).update(-1, 0.0), "^arm -1: must be in 0..6$"),
    ],
)
def test_bad_settings_are_one_clear_error(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=message):
        make()


def test_edges_of_the_allowed_settings_are_accepted() -> None:
    assert BanditCurriculum(0, eta=0.0).probabilities()[0] > BanditCurriculum(0).probabilities()[0]
    np.testing.assert_allclose(BanditCurriculum(0, eta=1.0).probabilities(), 1 / 7)
    assert BanditCurriculum(0, n_mab=1).n_mab == 1
    assert FixedCurriculum(0, 0).sample() == 0 and FixedCurriculum(0, 6).sample() == 6
    assert ManualCurriculum(0, ((0, 6),)).sample() == 6


@pytest.mark.parametrize("method", METHODS)
def test_probabilities_are_a_distribution_and_sampling_is_seeded(method: str) -> None:
    settings = CurriculumSettings(n_mab=5)
    a, b = make_curriculum(method, settings, 3), make_curriculum(method, settings, 3)
    for i in range(30):
        p = a.probabilities()
        assert p.shape == (7,) and p.min() >= 0.0 and p.sum() == pytest.approx(1.0)
        arm = a.sample()
        assert arm == b.sample()
        a.update(arm, float(i % 4))
        b.update(arm, float(i % 4))
    if method == "random-cppo":
        draws = [make_curriculum(method, settings, s).sample() for s in range(20)]
        assert len(set(draws)) > 1  # the seed reaches the generator


class _Draw:
    """Stands in for the generator: its one uniform draw is ``u``."""

    def __init__(self, u: float) -> None:
        self.u = u

    def random(self) -> float:
        return self.u


class _Fixed(RandomCurriculum):
    """A curriculum with a set distribution and a scripted uniform draw."""

    def __init__(self, p: list[float], u: float) -> None:
        super().__init__(0)
        self.p = np.array(p)
        self.rng = _Draw(u)  # type: ignore[assignment]

    def probabilities(self) -> np.ndarray:
        return self.p


def test_inverse_cdf_sampling_at_the_ends_of_the_unit_interval() -> None:
    one_hot = [0.0] * 6 + [1.0]
    assert _Fixed(one_hot, 0.0).sample() == 6  # u = 0 never picks an arm of probability 0
    # A cumulative sum a rounding error short of 1 still yields the last arm, not arm 7.
    short = [0.1] * 6 + [0.4 - 1e-12]
    assert _Fixed(short, 1.0 - 1e-13).sample() == 6
    assert _Fixed([1 / 7] * 7, 0.5).sample() == 3


def test_progress_bandit_against_hand_computed_steps() -> None:
    """rd-acppo-lp: the paper's update, fed |mean(last W) - mean(W before)| of the arm."""
    b = ProgressCurriculum(0, window=2, init="equal", eta=0.2, n_mab=100, alpha=0.1)
    p = 1 / 7
    # Arm 3 needs 2W = 4 returns before it has a progress: no signal, no weight change,
    # nothing in Eq. 4's range (another arm's returns do not fill arm 3's windows).
    for r in (1.0, 3.0, 5.0):
        b.update(3, r)
        b.update(5, 100.0)
        assert b.progress(3) is None
    np.testing.assert_array_equal(b.target_log_weights, np.ones(7))
    assert (b.r_min, b.r_max) == (math.inf, -math.inf)
    # Fourth return: windows (1, 3) and (5, 7): LP = |6 - 2| = 4. One value in the range: 0.
    b.update(3, 7.0)
    assert b.progress(3) == pytest.approx(4.0)
    assert b.last_rescaled == 0.0 and b.target_log_weights[3] == 1.0
    # Fifth: windows (3, 5), (7, 1): LP = |4 - 4| = 0 = R_min, R_max = 4 -> r_norm = -1.
    b.update(3, 1.0)
    assert b.progress(3) == 0.0
    assert b.last_rescaled == pytest.approx(-1 / p)
    assert b.target_log_weights[3] == pytest.approx(1 - 0.1 * 7)
    # Sixth: windows (5, 7), (1, 11): LP = |6 - 6| = 0 again; seventh: (7, 1), (11, 11):
    # LP = |11 - 4| = 7, the new R_max: r_norm = 1.
    b.update(3, 11.0)
    b.update(3, 11.0)
    assert b.progress(3) == pytest.approx(7.0) and b.last_rescaled == pytest.approx(1 / p)
    assert b.target_log_weights[3] == pytest.approx(1 - 0.7 - 0.7 + 0.7)
    # The other arm has a constant return: its progress is 0 once it has two windows.
    assert b.progress(5) is None
    b.update(5, 100.0)
    assert b.progress(5) == 0.0
    assert b.target_log_weights[5] == pytest.approx(1 - 0.7)  # (0 - 0) / (7 - 0) -> -1


def test_progress_bandit_moves_to_the_arm_that_is_still_improving() -> None:
    """Arm 0 is mastered from the start (high constant return); arm 6's return climbs.

    The paper's bandit, fed the same returns, prefers arm 0 (the highest return): the stall
    that rd-acppo-lp exists for."""
    lp = ProgressCurriculum(5, window=20, init="exp", n_mab=200, alpha=0.002)
    paper = BanditCurriculum(5, init="exp", n_mab=200, alpha=0.002)
    rng = np.random.default_rng(6)
    for b in (lp, paper):
        seen = np.zeros(7)
        for _ in range(8000):
            arm = b.sample()
            seen[arm] += 1
            climb = min(seen[arm] / 400.0, 1.0) if arm == 6 else 1.0  # arm 6 learns slowly
            mean = 20.0 if arm == 0 else 5.0 * climb
            b.update(arm, mean + 0.1 * float(rng.normal()))
    assert lp.probabilities().argmax() != 0 and lp.probabilities()[0] < 0.2
    assert paper.probabilities().argmax() == 0


def test_progress_bandit_window_bounds_and_defaults() -> None:
    with pytest.raises(ValueError, match=r"^window = 0: must be >= 1$"):
        ProgressCurriculum(0, window=0)
    b = ProgressCurriculum(0, window=1)  # one return per window: the last two compared
    b.update(2, 1.0)
    b.update(2, 4.0)
    assert b.progress(2) == pytest.approx(3.0)
    d, s = ProgressCurriculum(0), CurriculumSettings()
    assert (d.window, d.eta, d.n_mab, d.alpha, d.k0, d.k1) == (
        s.lp_window, s.eta, s.n_mab, s.alpha, s.k0, s.k1,
    )  # fmt: skip
    np.testing.assert_array_equal(d.log_weights, initial_weights("exp"))


def test_progress_bandit_restored_keeps_only_its_last_two_windows() -> None:
    a = ProgressCurriculum(0, window=2, init="equal", n_mab=3)
    for r in (1.0, 2.0, 3.0, 4.0, 5.0):
        a.update(1, r)
    b = ProgressCurriculum(9, window=2, init="equal", n_mab=3)
    b.load_state_dict(a.state_dict())
    assert list(b.history[1]) == [2.0, 3.0, 4.0, 5.0]
    for c in (a, b):
        c.update(1, 20.0)  # windows (3, 4), (5, 20): LP = |12.5 - 3.5| = 9
        assert c.progress(1) == pytest.approx(9.0)
    np.testing.assert_array_equal(a.target_log_weights, b.target_log_weights)


def test_a_checkpoint_s_state_from_before_the_log_names_loads() -> None:
    """Checkpoints until 2026-12-24 hold "weights" and "target_weights"."""
    b = BanditCurriculum(0, init="equal", n_mab=5, alpha=0.1)
    b.r_min, b.r_max = 0.0, 10.0
    for arm in (1, 2, 2):
        b.update(arm, 3.0 * arm)
    state = b.state_dict()
    old = {k: v for k, v in state.items() if k not in ("log_weights", "target_log_weights")}
    old |= {"weights": state["log_weights"], "target_weights": state["target_log_weights"]}
    c = BanditCurriculum(1, init="exp", n_mab=5, alpha=0.1)
    c.load_state_dict(old)
    assert c.state_dict() == state


def test_probabilities_are_the_sampling_bandit_s_and_move_only_at_a_sync() -> None:
    b = BanditCurriculum(0, init="exp", n_mab=4, alpha=0.1)
    b.r_min, b.r_max = 0.0, 10.0
    start = b.probabilities()
    for k in range(3):
        b.update(k, 10.0)
        np.testing.assert_array_equal(b.probabilities(), start)
        assert not np.allclose(b.target_probabilities(), start)
        np.testing.assert_allclose(
            b.target_probabilities(), mixed_softmax(b.target_log_weights, b.eta)
        )
    b.update(3, 10.0)  # the fourth: the sampling bandit copies the target's
    np.testing.assert_array_equal(b.probabilities(), b.target_probabilities())
