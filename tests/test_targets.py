"""The report's target checks on hand-made evaluations."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from sumo_acl.evaluation.cells import EvalResult, group
from sumo_acl.evaluation.episodes import EpisodeRecord
from sumo_acl.evaluation.output import EvalSettings
from sumo_acl.evaluation.targets import check_targets, format_targets


def evaluation(
    method: str | None, per_n_sv: dict[int, list[tuple[str, float, float]]], driver: str = ""
) -> EvalResult:
    """An evaluation: per N_sv, (outcome, completion time, min TTC) of its episodes."""
    records = [
        EpisodeRecord(n, "left", 2**31 + i, outcome, t, 0.0, min_ttc=ttc)
        for n, episodes in per_n_sv.items()
        for i, (outcome, t, ttc) in enumerate(episodes)
    ]
    settings = EvalSettings(
        policy="p.pt", backend="sumo", episodes=len(next(iter(per_n_sv.values()))),
        n_sv=tuple(per_n_sv),
        seed=0, ssm=True, scenario="s.toml", method=method, train_backend=None if driver else
        "sumo", driver=driver or None,
    )  # fmt: skip
    return EvalResult(Path("x"), settings, records)


def outcomes(success: int, collision: int, time: float, ttc: float = math.inf) -> list:  # type: ignore[type-arg]
    return [("success", time, ttc)] * success + [("collision", 3.0, 0.5)] * collision


def checks(main6: list, gap_time: float = 20.0, faster6: int = 80) -> list:  # type: ignore[type-arg]
    """RD-ACPPO (Exp) of two seeds, the gap rule and the faster driver; N_sv = 0..5 all alike."""
    easy = {n: outcomes(100, 0, 10.0) for n in range(6)}
    exp = [evaluation("rd-acppo-exp", {**easy, 6: main6}) for _ in range(2)]
    gap = evaluation(None, {**easy, 6: outcomes(100, 0, gap_time)}, "gap")
    faster = evaluation(None, {0: outcomes(100, 0, 9.0), 6: outcomes(faster6, 100 - faster6, 9.0)},
                        "faster")  # fmt: skip
    ((combo, groups),) = group([*exp, gap, faster]).items()
    assert combo == ("sumo", "sumo")
    return check_targets(groups)


def test_every_target_met() -> None:
    got = checks(outcomes(98, 2, 15.0, ttc=5.0))
    assert [c.met for c in got] == [True, True, True, True]
    assert "lowest success 98.0% (N_sv = 6); collisions at 6: 2.0%" in got[0].figures
    assert "*faster* 80.0%; smallest margin 18.0 points (rd-acppo-exp)" in got[1].figures
    assert "| met |" in format_targets(got)


@pytest.mark.parametrize(
    ("main6", "kwargs", "met"),
    [
        # 96% < 97% and below the rule's Wilson interval (96.3% for 100 of 100)
        (outcomes(96, 4, 15.0), {}, [False, True, False, True]),
        (outcomes(98, 2, 15.0), {"faster6": 84}, [True, False, True, True]),  # 14 points
        # slower than the rule where it waits (rule 20 s at 6, 10 s at 0)
        (outcomes(98, 2, 21.0), {}, [True, True, False, True]),
        (outcomes(97, 3, 15.0), {}, [False, True, True, True]),  # collisions 3% > 2%
    ],
)
def test_each_target_fails_on_its_own(main6: list, kwargs: dict, met: list) -> None:  # type: ignore[type-arg]
    assert [c.met for c in checks(main6, **kwargs)] == met


def test_level_with_the_rule_means_within_its_wilson_interval() -> None:
    # The rule succeeds in 100 of 100: its Wilson interval starts at 96.3%; 96% is below it.
    got = checks(outcomes(96, 4, 15.0, ttc=5.0))
    assert got[2].met is False and "below the rule's interval at N_sv [6]" in got[2].figures
    # A rule that does not wait (its time at 6 within a second of its time at 0) needs no
    # quicker EV.
    assert checks(outcomes(98, 2, 10.9, ttc=5.0), gap_time=10.5)[2].met is True
    assert checks(outcomes(98, 2, 10.9, ttc=5.0), gap_time=11.5)[2].met is True
    assert checks(outcomes(98, 2, 11.6, ttc=5.0), gap_time=11.5)[2].met is False


def test_the_ttc_share_at_six() -> None:
    # 24 of 98 successes with TTC 2 s, plus the 2 collisions (TTC 0.5 s): 26% > 24.5%.
    main6 = [("success", 15.0, 2.0)] * 24 + [("success", 15.0, 5.0)] * 74
    main6 += [("collision", 3.0, 0.5)] * 2
    got = checks(main6)
    assert got[3].met is False and got[3].figures == "26.0% of 200 episodes"
    main6 = [("success", 15.0, 2.0)] * 22 + [("success", 15.0, math.nan)] * 76
    main6 += [("collision", 3.0, 0.5)] * 2  # 24% (no TTC measured is no conflict)
    assert checks(main6)[3].met is True


def test_an_n_sv_missing_is_not_checked() -> None:
    exp = evaluation("rd-acppo-exp", {0: outcomes(100, 0, 10.0), 6: outcomes(100, 0, 10.0)})
    gap = evaluation(None, {3: outcomes(100, 0, 10.0), 6: outcomes(100, 0, 10.0)}, "gap")
    ((_, groups),) = group([exp]).items()
    got = check_targets(groups)[0]
    assert got.met is None and got.figures == "no RD-ACPPO (Exp) evaluation at N_sv [1, 2, 3, 4, 5]"
    only = evaluation(None, {3: outcomes(100, 0, 10.0)}, "gap")
    ((_, groups),) = group([exp, only]).items()
    assert check_targets(groups)[2].met is None  # no N_sv that both tested
    ((_, groups),) = group([exp, gap]).items()
    assert check_targets(groups)[2].met is True  # N_sv 6 compared


def test_missing_data_is_not_checked() -> None:
    only = evaluation("fixed-ppo", {0: outcomes(10, 0, 10.0), 6: outcomes(10, 0, 10.0)})
    ((_, groups),) = group([only]).items()
    got = check_targets(groups)
    assert [c.met for c in got] == [None, None, None, None]
    assert "not checked" in format_targets(got)


def steady_eval(
    method: str | None, success: int, collision: int, hard: int, driver: str = ""
) -> EvalResult:
    """100 episodes at each N_sv 0..6: ``success`` successes, ``collision`` collisions, the rest
    time-outs; ``hard`` of them with one SV made to brake hard."""
    records = [
        EpisodeRecord(
            n, "left", 2**31 + 100 * n + i,
            "success" if i < success else "collision" if i < success + collision else "timeout",
            10.0, 0.0, hard_braking=int(i < hard),
        )
        for n in range(7)
        for i in range(100)
    ]  # fmt: skip
    settings = EvalSettings(
        policy="p.pt", backend="sumo", episodes=100, n_sv=tuple(range(7)), seed=0, ssm=False,
        scenario="s.toml", method=method, train_backend=None if driver else "sumo",
        driver=driver or None, traffic="steady",
    )  # fmt: skip
    return EvalResult(Path("x"), settings, records)


def steady_checks(exp: tuple[int, int, int], drivers: dict[str, tuple[int, int, int]]) -> list:  # type: ignore[type-arg]
    from sumo_acl.evaluation.targets import check_steady_targets

    evals = [steady_eval("rd-acppo-exp", *exp) for _ in range(2)]
    evals += [steady_eval(None, *v, driver=d) for d, v in drivers.items()]
    ((_, groups),) = group(evals).items()
    return check_steady_targets(groups)


def test_steady_targets_met_and_each_missed() -> None:
    drivers = {"gap": (60, 0, 20), "gap-steady": (96, 0, 15), "faster": (80, 20, 40)}
    got = steady_checks((97, 2, 10), drivers)
    assert [c.met for c in got] == [True, True, True]
    assert got[0].figures == "below a driver's interval: nowhere"
    assert got[1].figures == "mean success 97.0%; most collisions 2.0% (N_sv = 0)"
    assert got[2].figures == "0.10 against 0.15 (gap-steady, the best rule)"
    # Below gap-steady's Wilson interval (99 of 100: about [94.6, 99.8]) at every N_sv.
    below = steady_checks((93, 2, 10), {**drivers, "gap-steady": (99, 0, 15)})
    assert below[0].met is False
    assert below[0].figures.startswith("below a driver's interval: gap-steady at 0, ")
    # 4% collisions, 94% mean success: the second target, twice over.
    assert steady_checks((94, 4, 10), drivers)[1].met is False
    assert steady_checks((96, 4, 10), drivers)[1].met is False
    # More hard braking than the best rule (gap-steady: the highest success), not than gap.
    assert steady_checks((97, 2, 18), drivers)[2].met is False
    assert steady_checks((97, 2, 15), drivers)[2].met is True


def test_steady_targets_not_checked_without_their_data() -> None:
    got = steady_checks((97, 2, 10), {})
    assert [c.met for c in got] == [None, True, None]
    assert got[0].figures == "no reference driver row"
    from sumo_acl.evaluation.targets import check_steady_targets

    assert [c.met for c in check_steady_targets([])] == [None, None, None]
