"""Rates and intervals, safety aggregates, smoothing and seed ranges, against hand values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_acl.evaluation import EpisodeRecord, Rate, eval_seeds, summarize, wilson
from sumo_acl.evaluation.episodes import check_eval_seeds
from sumo_acl.evaluation.stats import savgol, t95, t_interval
from sumo_acl.seeds import EVAL_SEED_LIMIT, TRAIN_SEED_LIMIT, is_training_seed


def rec(n_sv: int, outcome: str, time: float = 10.0, **kw: float) -> EpisodeRecord:
    return EpisodeRecord(n_sv, "left", TRAIN_SEED_LIMIT, outcome, time, 1.0, **kw)


def test_rates_and_wilson_against_hand_counts() -> None:
    records = [rec(2, "success", 10.0)] * 7 + [rec(2, "collision")] * 2 + [rec(2, "timeout")]
    records += [rec(0, "success", 12.0)] * 4
    by_n = {s.n_sv: s for s in summarize(records)}
    s2 = by_n[2]
    assert s2.episodes == 10
    assert [s2.rates[o].k for o in ("success", "collision", "offroad", "timeout")] == [7, 2, 0, 1]
    assert s2.rates["success"].value == pytest.approx(0.7)
    # Wilson 95% by hand: (p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n), z = 1.96.
    assert (s2.rates["success"].low, s2.rates["success"].high) == pytest.approx(
        (0.39677, 0.89220), abs=1e-4
    )
    assert (s2.rates["offroad"].low, s2.rates["offroad"].high) == pytest.approx(
        (0.0, 0.27753), abs=1e-4
    )
    assert s2.mean_success_time == pytest.approx(10.0)
    assert by_n[0].rates["success"].low == pytest.approx(0.51010, abs=1e-4)  # 4 of 4
    assert wilson(0, 0).value == 0.0
    with pytest.raises(ValueError, match="0 <= k <= n"):
        wilson(3, 2)


def test_safety_aggregates_count_conflicts_below_the_thresholds() -> None:
    nan = math.nan
    records = [
        rec(1, "success", min_ttc=1.0, min_pet=0.5),
        rec(1, "success", min_ttc=4.0, min_pet=3.0),
        rec(1, "collision", min_ttc=0.0, min_pet=nan),
        rec(1, "success"),
    ]
    (s,) = summarize(records, ssm=True)
    assert s.ttc is not None and s.pet is not None
    assert (s.ttc.measured, s.ttc.median, s.ttc.conflicts.k, s.ttc.conflicts.n) == (3, 1.0, 2, 4)
    assert (s.pet.measured, s.pet.median, s.pet.conflicts.k) == (2, 1.75, 1)
    assert summarize(records)[0].ttc is None


def test_t_interval_and_savgol_by_hand() -> None:
    s = t_interval([0.8, 0.9, 1.0])
    assert s.mean == pytest.approx(0.9)
    assert (s.low, s.high) == pytest.approx(
        (0.9 - 4.303 * 0.1 / math.sqrt(3), 0.9 + 0.24844), abs=1e-4
    )
    assert t_interval([0.5]).low is None
    x = np.arange(60.0)
    cubic = 0.01 * x**3 - x**2 + 3
    assert np.allclose(savgol(cubic, 11, 3), cubic)  # a cubic fits itself, ends included
    noisy = np.random.default_rng(0).normal(size=500)
    assert savgol(noisy, 51, 3).std() < 0.3 * noisy.std()


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_sv=st.integers(0, 6))
def test_evaluation_seeds_never_training_seeds(seed: int, n_sv: int) -> None:
    seeds = eval_seeds(seed, n_sv, 20)
    assert not any(is_training_seed(int(s)) for s in seeds)
    assert len(set(seeds.tolist())) == 20


def test_a_training_seed_cannot_be_an_evaluation_seed() -> None:
    with pytest.raises(ValueError, match="training range"):
        check_eval_seeds([TRAIN_SEED_LIMIT + 3, 17])
    check_eval_seeds([TRAIN_SEED_LIMIT, 2**32 - 1])


def test_each_n_sv_and_each_seed_gets_its_own_scenes() -> None:
    """Evaluation seeds differ across N_sv and across evaluation seeds, reproducibly."""
    per_n = [set(eval_seeds(0, n, 200).tolist()) for n in range(7)]
    for i in range(7):
        for j in range(i + 1, 7):
            assert not per_n[i] & per_n[j]  # 200 of 2^31: a shared seed has odds ~1e-5
    assert not set(eval_seeds(1, 3, 200).tolist()) & per_n[3]
    np.testing.assert_array_equal(eval_seeds(0, 3, 200), eval_seeds(0, 3, 200))
    # A longer evaluation extends a shorter one: its first episodes are the same scenes.
    np.testing.assert_array_equal(eval_seeds(0, 3, 50), eval_seeds(0, 3, 200)[:50])
    assert all(TRAIN_SEED_LIMIT <= s < EVAL_SEED_LIMIT for s in eval_seeds(5, 6, 1000))


def test_t95_table_and_its_tail() -> None:
    assert t95(1) == 12.706 and t95(4) == 2.776 and t95(30) == 2.042
    assert t95(60) == pytest.approx(2.0003, abs=1e-3)  # tables: 2.000
    assert t95(120) == pytest.approx(1.9799, abs=1e-3)  # tables: 1.980
    with pytest.raises(ValueError, match="at least 1 degree"):
        t95(0)
    with pytest.raises(ValueError, match=r"^t_interval: no values$"):
        t_interval([])


def test_wilson_stays_inside_the_unit_interval_and_knows_no_episodes() -> None:
    assert wilson(0, 0) == Rate(0, 0, 0.0, 1.0)
    # Unclamped, all-or-nothing counts round to just outside [0, 1] for some n.
    assert all(wilson(n, n).high <= 1.0 and wilson(0, n).low >= 0.0 for n in range(1, 2000))
    assert wilson(5, 5).high == 1.0 and wilson(0, 5).low == 0.0


def test_t95_matches_scipy_to_2e_6_beyond_the_table() -> None:
    from scipy import stats

    for df in (31, 35, 40, 60, 120, 1000):
        assert t95(df) == pytest.approx(stats.t.ppf(0.975, df), abs=2e-6)
    for df in (1, 2, 5, 30):  # the table, to its three decimals
        assert t95(df) == pytest.approx(stats.t.ppf(0.975, df), abs=6e-4)


@pytest.mark.parametrize(
    ("n", "window", "order"), [(60, 11, 3), (10, 51, 3), (9, 51, 2), (40, 7, 1)]
)
def test_savgol_matches_scipy_interp_mode(n: int, window: int, order: int) -> None:
    from scipy.signal import savgol_filter

    y = np.random.default_rng(n).normal(size=n).cumsum()
    used = min(window, n if n % 2 else n - 1)  # a short series: the largest odd window it holds
    np.testing.assert_allclose(savgol(y, window, order), savgol_filter(y, used, order), atol=1e-9)


def test_savgol_edge_cases() -> None:
    short = savgol([1, 2, 3], 5, 3)  # a window no longer than the order: unchanged, as floats
    assert short.dtype == np.float64 and short.tolist() == [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match=r"^savgol: window 10 must be odd$"):
        savgol(np.zeros(40), 10, 3)


def test_validation_scenes_lie_in_the_training_range_apart_from_the_test_scenes() -> None:
    from sumo_acl.evaluation.episodes import split_seeds, validation_seeds

    v = validation_seeds(0, 3, 500)
    assert all(0 <= s < TRAIN_SEED_LIMIT for s in v) and len(set(v.tolist())) == 500
    assert not set(v.tolist()) & set(validation_seeds(0, 4, 500).tolist())
    np.testing.assert_array_equal(split_seeds("validation", 0, 3, 500), v)
    np.testing.assert_array_equal(split_seeds("test", 0, 3, 5), eval_seeds(0, 3, 5))
    with pytest.raises(ValueError, match="split 'train': allowed: test, validation"):
        split_seeds("train", 0, 3, 5)
