"""The paper's reward (Eq. 8-9) term by term, and the values scenarios/paper.toml gives it.

r_S = I_S (alpha1 f(t_c) N_sv^2 + alpha2), r_C = I_C (alpha3 v_EV N_sv^2 + alpha4); the time-out,
off-road, lane-change and living terms are constants.
"""

from __future__ import annotations

import dataclasses

import pytest

from sumo_acl.envs.reward import TERMS, efficiency, reward_terms
from sumo_acl.scenario import load_scenario
from sumo_acl.scenario.schema import RewardSettings
from sumo_acl.sim.events import StepEvents

#: Values chosen so that every term is told apart from every other.
SETTINGS = RewardSettings(
    alpha1=1.5, alpha2=10.0, alpha3=-0.05, alpha4=-10.0, timeout=-5.0, offroad=-7.0,
    lane_change=-0.2, living=0.1,
)  # fmt: skip
T_MAX = 30.0


def events(outcome: str | None, speed: float = 0.0, elapsed: float = 12.0, lc: bool = False,  # type: ignore[no-untyped-def]
           braked: int = 0):  # fmt: skip
    return StepEvents(outcome, lc, speed, elapsed, braked)  # type: ignore[arg-type]


def test_efficiency_both_readings() -> None:
    assert efficiency(12.0, 30.0, "remaining") == pytest.approx(0.6)  # 1 - t_c / t_max
    assert efficiency(12.0, 30.0, "elapsed") == pytest.approx(
        0.4
    )  # the paper's literal t_c / t_max
    assert efficiency(0.0, 30.0, "remaining") == 1.0
    assert efficiency(45.0, 30.0, "remaining") == 0.0  # clamped to [0, 1]
    assert efficiency(45.0, 30.0, "elapsed") == 1.0
    assert efficiency(-1.0, 30.0, "elapsed") == 0.0


@pytest.mark.parametrize(("mode", "f"), [("remaining", 1 - 12 / 30), ("elapsed", 12 / 30)])
def test_success_at_six_svs_scales_with_n_sv_squared(mode: str, f: float) -> None:
    settings = dataclasses.replace(SETTINGS, efficiency=mode)
    terms = reward_terms(events("success", speed=9.0, elapsed=12.0), 6, T_MAX, settings)
    assert terms["success"] == pytest.approx(1.5 * f * 36 + 10.0)
    assert terms["living"] == pytest.approx(0.1)  # a success step is survived
    assert terms["collision"] == terms["timeout"] == terms["offroad"] == 0.0
    # N_sv^2, not N_sv: 4 SVs pay 16/36 of the efficiency part of 6.
    four = reward_terms(events("success", speed=9.0, elapsed=12.0), 4, T_MAX, settings)
    assert four["success"] - 10.0 == pytest.approx((terms["success"] - 10.0) * 16 / 36)


def test_remaining_rewards_finishing_sooner_and_elapsed_the_opposite() -> None:
    def success(elapsed: float, mode: str) -> float:
        s = dataclasses.replace(SETTINGS, efficiency=mode)
        return reward_terms(events("success", elapsed=elapsed), 6, T_MAX, s)["success"]

    assert success(10.0, "remaining") > success(20.0, "remaining")
    assert success(10.0, "elapsed") < success(20.0, "elapsed")


def test_collision_at_six_svs_scales_with_speed_and_n_sv_squared() -> None:
    terms = reward_terms(events("collision", speed=13.5), 6, T_MAX, SETTINGS)
    assert terms["collision"] == pytest.approx(-0.05 * 13.5 * 36 - 10.0)
    assert terms["living"] == 0.0  # a crash is not survived
    assert terms["success"] == 0.0
    slow = reward_terms(events("collision", speed=4.5), 6, T_MAX, SETTINGS)["collision"]
    assert slow == pytest.approx(-0.05 * 4.5 * 36 - 10.0)
    three = reward_terms(events("collision", speed=13.5), 3, T_MAX, SETTINGS)["collision"]
    assert three == pytest.approx(-0.05 * 13.5 * 9 - 10.0)


def test_constant_terms_and_their_sum() -> None:
    t = reward_terms(events("timeout", lc=True), 6, T_MAX, SETTINGS)
    assert (t["timeout"], t["lane_change"], t["living"]) == pytest.approx((-5.0, -0.2, 0.1))
    o = reward_terms(events("offroad"), 6, T_MAX, SETTINGS)
    assert (o["offroad"], o["living"], o["lane_change"]) == (-7.0, 0.0, 0.0)
    going = reward_terms(events(None), 6, T_MAX, SETTINGS)
    assert going == {**dict.fromkeys(TERMS, 0.0), "living": pytest.approx(0.1)}
    assert tuple(t) == TERMS


def test_hard_braking_costs_per_sv_braked_in_the_step_and_nothing_when_off() -> None:
    priced = dataclasses.replace(SETTINGS, hard_braking=-3.0)
    assert reward_terms(events(None, braked=2), 6, T_MAX, priced)["hard_braking"] == -6.0
    assert reward_terms(events("success", braked=1), 6, T_MAX, priced)["hard_braking"] == -3.0
    assert reward_terms(events(None), 6, T_MAX, priced)["hard_braking"] == 0.0
    # The paper's reward (the default 0) leaves it out, however many SVs braked.
    assert reward_terms(events(None, braked=3), 6, T_MAX, SETTINGS)["hard_braking"] == 0.0


def test_the_paper_scenario_prices_every_outcome_in_the_right_direction() -> None:
    """The signs of scenarios/paper.toml's reward, and the ordering they must give.

    Whatever values a reward search picks, a collision must cost (more at speed), success must
    pay, a time-out must be worse than any success and better than any collision.
    """
    scenario = load_scenario()
    r, t_max = scenario.reward, scenario.episode.t_max
    assert r.alpha1 >= 0.0 and r.alpha2 > 0.0  # success pays
    assert r.alpha3 <= 0.0 and r.alpha4 < 0.0  # a collision costs, more at higher speed
    assert r.timeout < 0.0 and r.offroad < 0.0 and r.lane_change <= 0.0 and r.living >= 0.0
    assert r.efficiency == "remaining"  # finishing sooner pays, as the paper says it should
    top_speed = max(scenario.ego.target_speeds)
    steps = int(t_max / scenario.episode.action_period)

    def term(n_sv: int, outcome: str, speed: float = 0.0, elapsed: float = t_max) -> float:
        return sum(reward_terms(events(outcome, speed, elapsed), n_sv, t_max, r).values())

    for n in range(7):
        worst_success = term(n, "success", elapsed=t_max)
        mildest_collision = term(n, "collision", speed=0.0)
        assert term(n, "collision", speed=top_speed) <= mildest_collision < term(n, "timeout")
        assert term(n, "timeout") < worst_success
        assert term(n, "success", elapsed=0.0) >= worst_success
        # Living a whole episode out is worth less than arriving.
        assert steps * r.living < r.alpha2


def test_describe_terms_gives_each_term_with_the_scenario_s_constants() -> None:
    from sumo_acl.envs.reward import describe_terms

    settings = RewardSettings(
        alpha1=0.5, alpha2=2.0, alpha3=-1.5, alpha4=-30.0, timeout=-4.0, offroad=-7.0,
        lane_change=-0.3, living=0.25, hard_braking=-2.5,
    )  # fmt: skip
    assert describe_terms(settings) == [
        ("success", "0.5 f N^2 + 2 on arriving (f = 1 - t/t_max, N = N_sv)"),
        ("collision", "-1.5 v N^2 - 30 on a collision (v: the EV's speed, m/s)"),
        ("timeout", "-4 at t_max without arriving"),
        ("offroad", "-7 on leaving the road"),
        ("lane_change", "-0.3 for each lane change made"),
        ("living", "0.25 each step that ends neither in a collision nor off the road"),
        ("hard_braking", "-2.5 for each SV the EV makes brake harder than comfortable"),
    ]
    assert [t for t, _ in describe_terms(settings)] == list(TERMS)
    other = dataclasses.replace(settings, efficiency="elapsed", alpha2=-2.0, alpha4=0.0)
    lines = dict(describe_terms(other))
    assert lines["success"] == "0.5 f N^2 - 2 on arriving (f = t/t_max, N = N_sv)"
    assert lines["collision"].startswith("-1.5 v N^2 + 0 on a collision")
