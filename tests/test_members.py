"""The member draw on a junction family: failure-prioritized, mixed with a uniform share."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from sumo_acl.curriculum.members import FAILURES, UNSEEN_SCORE, MemberSampler, make_member_sampler
from sumo_acl.scenario import load_scenario


def test_probabilities_follow_the_failure_averages_and_the_uniform_share() -> None:
    sampler = MemberSampler(["a", "b", "c", "d"], seed=0, mix=0.4, rate=0.5)
    np.testing.assert_allclose(sampler.probabilities(), 0.25)  # all unseen: uniform
    sampler.update("a", "success")  # 1 -> 0.5
    sampler.update("a", "success")  # 0.5 -> 0.25
    sampler.update("b", "success")  # 1 -> 0.5
    sampler.update("b", "collision")  # 0.5 -> 0.75
    np.testing.assert_allclose(sampler.scores, [0.25, 0.75, UNSEEN_SCORE, UNSEEN_SCORE])
    total = 0.25 + 0.75 + 1.0 + 1.0
    expected = 0.6 * np.array([0.25, 0.75, 1.0, 1.0]) / total + 0.4 / 4
    np.testing.assert_allclose(sampler.probabilities(), expected)
    assert sampler.probabilities().sum() == pytest.approx(1.0)


def test_a_failing_member_is_drawn_more_often_and_all_successes_give_a_uniform_draw() -> None:
    sampler = MemberSampler(["easy", "hard"], seed=3, mix=0.5, rate=1.0)
    sampler.update("easy", "success")  # score 0
    sampler.update("hard", "collision")  # score 1
    np.testing.assert_allclose(sampler.probabilities(), [0.25, 0.75])
    draws = [sampler.sample() for _ in range(4000)]
    assert draws.count("hard") / len(draws) == pytest.approx(0.75, abs=0.03)
    sampler.update("hard", "success")  # every score 0: nothing to prefer
    np.testing.assert_allclose(sampler.probabilities(), [0.5, 0.5])
    only = MemberSampler(["easy", "hard"], seed=3, mix=0.0, rate=1.0)
    only.update("easy", "success")
    assert {only.sample() for _ in range(200)} == {"hard"}  # mix 0: the easy one never


def test_what_counts_as_a_failure() -> None:
    """``failures`` counts time-outs, ``collisions`` only collisions and off-road ends."""
    for draw, timeout_score in (("failures", 1.0), ("collisions", 0.0)):
        sampler = MemberSampler(["a", "b", "c"], 0, rate=1.0, failures=FAILURES[draw])
        sampler.update("a", "timeout")
        sampler.update("b", "offroad")
        sampler.update("c", "success")
        np.testing.assert_allclose(sampler.scores, [timeout_score, 1.0, 0.0])


def test_draws_are_seeded_and_a_restored_state_continues_exactly() -> None:
    def run(sampler: MemberSampler, n: int) -> list[str]:
        out = []
        for k in range(n):
            name = sampler.sample()
            sampler.update(name, "success" if k % 3 == 0 else "timeout")
            out.append(name)
        return out

    names = [f"m{i}" for i in range(6)]
    whole = run(MemberSampler(names, seed=7), 300)
    assert whole == run(MemberSampler(names, seed=7), 300)
    assert whole != run(MemberSampler(names, seed=8), 300)
    first = MemberSampler(names, seed=7)
    head = run(first, 120)
    resumed = MemberSampler(names, seed=99)
    resumed.load_state_dict(first.state_dict())
    assert head + run(resumed, 180) == whole


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"names": []}, "^names: a member sampler needs at least one member$"),
        ({"names": ["a", "a"]}, "must be distinct"),
        ({"mix": 1.5}, r"mix = 1.5: must be in \[0, 1\]"),
        ({"rate": 0.0}, r"rate = 0.0: must be in \(0, 1\]"),
        ({"rate": 1.5}, r"rate = 1.5: must be in \(0, 1\]"),
    ],
)
def test_bad_sampler_settings_are_clear_errors(kwargs: dict, message: str) -> None:
    args = {"names": ["a", "b"], "seed": 0, **kwargs}
    with pytest.raises(ValueError, match=message):
        MemberSampler(**args)


def test_the_ends_of_the_mix_and_rate_ranges_are_allowed() -> None:
    uniform = MemberSampler(["a", "b"], seed=0, mix=1.0, rate=1.0)
    uniform.update("a", "success")
    np.testing.assert_allclose(uniform.probabilities(), [0.5, 0.5])  # mix 1: always uniform


def test_a_stored_state_of_integer_scores_is_read_as_floats() -> None:
    sampler = MemberSampler(["a", "b"], seed=0, rate=0.5)
    sampler.load_state_dict({"rng": sampler.rng.bit_generator.state, "scores": [1, 0]})
    sampler.update("b", "collision")  # an integer array would refuse the float step
    np.testing.assert_allclose(sampler.scores, [1.0, 0.5])


def test_unknown_member_and_mismatched_state_are_errors() -> None:
    sampler = MemberSampler(["a", "b"], seed=0)
    with pytest.raises(ValueError, match="member 'z': not one of a, b"):
        sampler.update("z", "success")
    other = MemberSampler(["a", "b", "c"], seed=0)
    with pytest.raises(ValueError, match="3 scores for 2 members"):
        sampler.load_state_dict(other.state_dict())


def test_the_scenario_setting_names_the_sampler() -> None:
    curriculum = load_scenario().curriculum
    assert curriculum.members == "uniform"
    assert make_member_sampler(curriculum, ["a"], 0) is None  # the env draws members itself
    failures = dataclasses.replace(curriculum, members="failures", member_mix=0.3, member_rate=0.1)
    sampler = make_member_sampler(failures, ["a", "b"], 0)
    assert isinstance(sampler, MemberSampler)
    same = MemberSampler(["a", "b"], 0)
    assert [sampler.sample() for _ in range(50)] == [same.sample() for _ in range(50)]  # seeded
    assert (sampler.mix, sampler.rate, sampler.names) == (0.3, 0.1, ("a", "b"))
    assert sampler.failures == {"collision", "offroad", "timeout"}
    collisions = dataclasses.replace(curriculum, members="collisions")
    sampler = make_member_sampler(collisions, ["a", "b"], 0)
    assert sampler is not None and sampler.failures == {"collision", "offroad"}
    with pytest.raises(ValueError, match="members = 'x': allowed: 'uniform', 'failures', 'coll"):
        make_member_sampler(dataclasses.replace(curriculum, members="x"), ["a"], 0)  # type: ignore[arg-type]
