"""The 7 x 6 observation from vehicle states, against hand-computed rows."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sumo_acl.envs.observation import (
    ARRIVAL_HORIZON,
    COLUMNS,
    N_COLS,
    N_ROWS,
    arrival_row,
    arrival_value,
    build_observation,
    lanes_row,
    observation_shape,
    right_of_way_row,
)
from sumo_acl.scenario.schema import MAX_SV, ObservationSettings

SCALES = ObservationSettings(position_scale=100.0, velocity_scale=20.0)


def test_layout_constants() -> None:
    assert (N_ROWS, N_COLS) == (7, 6)
    assert COLUMNS == ("x", "y", "vx", "vy", "sin_psi", "cos_psi")


def test_rows_by_hand() -> None:
    ego = np.array([3.0, -4.0, 10.0, math.pi / 2])
    sv = np.array([[1.0, 2.0, 5.0, math.pi / 6]])
    obs = build_observation(ego, sv, ObservationSettings(1.0, 1.0))
    np.testing.assert_allclose(obs[0], [3.0, -4.0, 0.0, 10.0, 1.0, 0.0], atol=1e-6)
    c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
    np.testing.assert_allclose(obs[1], [1.0, 2.0, 5 * c, 5 * s, s, c], atol=1e-6)


def test_ev_first_then_svs_nearest_first_scaled_and_zero_rows_after() -> None:
    ego = np.array([0.0, -30.0, 9.0, math.pi / 2])  # on the south arm heading north
    svs = np.array(
        [
            [40.0, 1.75, 10.0, math.pi],  # about 51 m away: last
            [0.0, -20.0, 4.0, -math.pi / 2],  # 10 m ahead, oncoming
            [-6.0, -22.0, 0.0, 0.0],  # 10 m too: ties keep the given order
        ]
    )
    obs = build_observation(ego, svs, SCALES)
    assert obs.shape == (7, 6) and obs.dtype == np.float32
    np.testing.assert_allclose(obs[0], [0.0, -0.3, 0.0, 9 / 20, 1.0, 0.0], atol=1e-7)
    np.testing.assert_allclose(obs[1], [0.0, -0.2, 0.0, -4 / 20, -1.0, 0.0], atol=1e-7)
    np.testing.assert_allclose(obs[2], [-0.06, -0.22, 0.0, 0.0, 0.0, 1.0], atol=1e-7)
    np.testing.assert_allclose(obs[3], [0.4, 0.0175, -0.5, 0.0, 0.0, -1.0], atol=1e-7)
    assert not obs[4:].any()
    # A real vehicle's row is never a zero row: sin^2 + cos^2 = 1.
    assert np.allclose(obs[:4, 4] ** 2 + obs[:4, 5] ** 2, 1.0)


def test_other_scales_divide_positions_and_velocities() -> None:
    ego = np.array([10.0, 20.0, 5.0, 0.0])
    obs = build_observation(ego, np.zeros((0, 4)), ObservationSettings(50.0, 10.0))
    np.testing.assert_allclose(obs[0], [0.2, 0.4, 0.5, 0.0, 0.0, 1.0], atol=1e-7)
    assert not obs[1:].any()


def test_six_svs_fill_the_matrix_and_seven_are_refused() -> None:
    ego = np.zeros(4)
    svs = np.array([[float(d), 0.0, 1.0, 0.0] for d in (6, 1, 5, 2, 4, 3)])
    obs = build_observation(ego, svs, SCALES)
    np.testing.assert_allclose(obs[1:, 0] * 100, [1, 2, 3, 4, 5, 6], atol=1e-5)
    with pytest.raises(ValueError, match="7 SVs given; the observation holds at most 6"):
        build_observation(ego, np.ones((7, 4)), SCALES)


def test_nearest_first_is_measured_from_the_ev_in_both_axes() -> None:
    """An EV off both axes: distances use its x and its y (not its speed, not a sum)."""
    ego = np.array([20.0, -30.0, 9.0, math.pi / 2])
    svs = np.array(
        [
            [-15.0, -30.0, 1.0, 0.0],  # 35 m to the EV's west (x - (-x) would say 5 m)
            [20.0, 0.0, 1.0, 0.0],  # 30 m north (y - speed would say 9 m)
            [0.0, -30.0, 1.0, 0.0],  # 20 m west
        ]
    )
    obs = build_observation(ego, svs, SCALES)
    np.testing.assert_allclose(obs[1:4, 0] * 100, [0.0, 20.0, -15.0], atol=1e-5)


def test_ego_frame_rows_by_hand() -> None:
    """frame = "ego": SV x, y, vx, vy minus the EV's; the EV row and headings as in world."""
    ego = np.array([3.0, -4.0, 10.0, math.pi / 3])  # EV velocity (5, 8.66): both offsets matter
    sv = np.array([[1.0, 2.0, 5.0, math.pi / 6]])
    world = build_observation(ego, sv, ObservationSettings(1.0, 1.0))
    obs = build_observation(ego, sv, ObservationSettings(1.0, 1.0, frame="ego"))
    np.testing.assert_array_equal(obs[0], world[0])
    c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
    evx, evy = 10 * math.cos(math.pi / 3), 10 * math.sin(math.pi / 3)
    np.testing.assert_allclose(obs[1], [-2.0, 6.0, 5 * c - evx, 5 * s - evy, s, c], atol=1e-6)
    np.testing.assert_array_equal(obs[2:], 0.0)  # absent rows stay zero
    scaled = build_observation(ego, sv, ObservationSettings(2.0, 4.0, frame="ego"))
    np.testing.assert_allclose(scaled[1, :4], obs[1, :4] / [2, 2, 4, 4], atol=1e-6)


def test_approach_frame_rows_by_hand() -> None:
    """frame = "approach": every row turned so the EV's arm points south, positions divided
    by the arm length. An EV on the east arm (angle 0) driving west, an SV on the north arm
    driving south: turned by 270 degrees, the EV drives north on the south arm, the SV west on
    the east arm."""
    from sumo_acl.envs.observation import approach_frame

    ego = np.array([40.0, -2.0, 8.0, math.pi])  # east arm, heading west
    sv = np.array([[2.0, 30.0, 5.0, -math.pi / 2]])  # north arm, heading south
    frame = approach_frame(0.0, 80.0)
    assert frame.turn == pytest.approx(3 * math.pi / 2) and frame.scale == 80.0
    assert approach_frame(270.0, 1.0).turn == 0.0  # the default arm: no turn at all
    assert approach_frame(315.0, 1.0).turn == pytest.approx(math.radians(315.0))  # wrapped
    obs = build_observation(ego, sv, ObservationSettings(1.0, 10.0, frame="approach"), frame)
    np.testing.assert_allclose(obs[0], [-2.0 / 80, -40.0 / 80, 0.0, 0.8, 1.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(obs[1], [30.0 / 80, -2.0 / 80, -0.5, 0.0, 0.0, -1.0], atol=1e-6)
    np.testing.assert_array_equal(obs[2:], 0.0)
    with pytest.raises(
        ValueError, match=r"^frame = \"approach\" needs the network's ApproachFrame$"
    ):
        build_observation(ego, sv, ObservationSettings(frame="approach"))


def test_approach_frame_turns_by_any_angle() -> None:
    """An EV arm at 225 degrees: every row turns by 45 degrees (cos and sin both 0.707)."""
    from sumo_acl.envs.observation import approach_frame

    c = s = math.sqrt(0.5)
    ego = np.array([-30.0, -30.0, 10.0, math.pi / 4])  # on the arm, heading for the centre
    sv = np.array([[10.0, 4.0, 6.0, math.pi]])
    frame = approach_frame(225.0, 50.0)
    obs = build_observation(ego, sv, ObservationSettings(1.0, 1.0, frame="approach"), frame)
    # (x, y) -> (c x - s y, s x + c y); headings + 45 degrees.
    np.testing.assert_allclose(obs[0], [0.0, -60.0 * s / 50, 0.0, 10.0, 1.0, 0.0], atol=1e-5)
    x, y = c * 10.0 - s * 4.0, s * 10.0 + c * 4.0
    psi = math.pi + math.pi / 4
    np.testing.assert_allclose(
        obs[1],
        [x / 50, y / 50, 6 * math.cos(psi), 6 * math.sin(psi), math.sin(psi), math.cos(psi)],
        atol=1e-5,
    )


def test_clock_row_is_the_share_of_the_episode_left_clipped() -> None:
    clock = ObservationSettings(position_scale=100.0, velocity_scale=20.0, clock=True)
    assert observation_shape(SCALES) == (7, 6) and observation_shape(clock) == (8, 6)
    ego = np.array([0.0, -30.0, 9.0, math.pi / 2])
    svs = np.array([[0.0, -20.0, 4.0, -math.pi / 2], [40.0, 1.75, 10.0, math.pi]])
    plain = build_observation(ego, svs, SCALES)
    for left, want in ((0.25, 0.25), (1.0, 1.0), (1.3, 1.0), (0.0, 0.0), (-0.2, 0.0)):
        obs = build_observation(ego, svs, clock, time_left=left)
        assert obs.shape == (8, 6) and obs.dtype == np.float32
        np.testing.assert_array_equal(obs[:7], plain)  # the other rows as without the clock
        np.testing.assert_array_equal(obs[7], [want, 0, 0, 0, 0, 0])
    with pytest.raises(
        ValueError, match=r"^clock = true needs the share of the episode left \(time_left\)$"
    ):
        build_observation(ego, svs, clock)
    # Without the clock a time_left is ignored.
    np.testing.assert_array_equal(build_observation(ego, svs, SCALES, time_left=0.5), plain)


def test_the_flags_follow_their_svs_which_come_first_and_absent_ones_are_zero() -> None:
    both = ObservationSettings(100.0, 20.0, clock=True, right_of_way=True)
    row_only = ObservationSettings(100.0, 20.0, right_of_way=True)
    assert observation_shape(both) == (9, 6) and right_of_way_row(both) == 8
    assert observation_shape(row_only) == (8, 6) and right_of_way_row(row_only) == 7
    assert right_of_way_row(ObservationSettings(clock=True)) is None
    ego = np.array([0.0, -30.0, 9.0, math.pi / 2])
    svs = np.array(
        [
            [40.0, 1.75, 10.0, math.pi],  # 51 m away: the third row
            [0.0, -20.0, 4.0, -math.pi / 2],  # 10 m: the first
            [-20.0, -30.0, 0.0, 0.0],  # 20 m: the second
        ]
    )
    plain = build_observation(ego, svs, ObservationSettings(100.0, 20.0))  # rows by distance
    obs = build_observation(ego, svs, both, time_left=0.5, yields=[1.0, 0.0, 1.0])
    # The two the EV must yield to first (20 m, then 51 m), then the 10 m one.
    np.testing.assert_array_equal(obs[8], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(obs[:7], plain[[0, 2, 3, 1, 4, 5, 6]])
    np.testing.assert_array_equal(obs[7], [0.5, 0, 0, 0, 0, 0])  # the clock stays row 7
    alone = build_observation(ego, svs, row_only, yields=[0.0, 1.0, 0.0])
    np.testing.assert_array_equal(alone[7], [1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(alone[:7], plain)  # the nearest is the one: rows by distance
    graded = build_observation(ego, svs, row_only, yields=[0.5, 0.0, 1.0])
    np.testing.assert_array_equal(graded[7], [1.0, 0.5, 0.0, 0.0, 0.0, 0.0])  # 1 before 0.5
    np.testing.assert_array_equal(graded[:7], plain[[0, 2, 3, 1, 4, 5, 6]])
    none = build_observation(ego, svs, row_only, yields=[0.0, 0.0, 0.0])
    np.testing.assert_array_equal(none[:7], plain)
    assert not none[7].any()
    for bad in (None, [1.0, 0.0]):
        with pytest.raises(ValueError, match=r"needs one yield flag per SV \(yields\)$"):
            build_observation(ego, svs, row_only, yields=bad)


def test_arrival_value_is_the_time_to_the_stop_line_over_the_horizon() -> None:
    assert arrival_value(None, 5.0) == 1.0  # crossed: arrives nowhere
    assert arrival_value(-3.0, 5.0) == 0.0  # inside the junction
    assert arrival_value(20.0, 5.0) == pytest.approx(4.0 / ARRIVAL_HORIZON)
    assert arrival_value(3.0, 0.0) == pytest.approx(3.0 / ARRIVAL_HORIZON)  # at least 1 m/s
    assert arrival_value(200.0, 5.0) == 1.0  # clipped


def test_the_arrival_row_follows_the_sv_rows_and_reads_1_for_absent_svs() -> None:
    base = ObservationSettings(clock=True, right_of_way=True)
    settings = dataclasses.replace(base, arrival=True)
    assert observation_shape(settings) == (10, 6) and arrival_row(settings) == 9
    ego = np.array([0.0, -30.0, 5.0, np.pi / 2])
    svs = np.array([[40.0, 2.0, 5.0, np.pi], [0.0, -45.0, 3.0, np.pi / 2], [-20.0, -2.0, 4.0, 0.0]])
    arrivals = [0.7, 0.2, 0.4]
    obs = build_observation(ego, svs, settings, None, 0.5, [0.0, 0.0, 1.0], arrivals)
    # Rows: the flagged SV first (index 2), then by distance to the EV: index 1, then 0.
    np.testing.assert_allclose(obs[1:4, 0] * settings.position_scale, [-20.0, 0.0, 40.0])
    np.testing.assert_allclose(obs[9], [0.4, 0.2, 0.7, 1.0, 1.0, 1.0], rtol=1e-6)
    np.testing.assert_allclose(obs[8, :3], [1.0, 0.0, 0.0])
    with pytest.raises(
        ValueError, match=r"^arrival = true needs one arrival value per SV \(arrivals\)$"
    ):
        build_observation(ego, svs, settings, None, 0.5, [0.0, 0.0, 1.0], [0.1])
    alone = dataclasses.replace(settings, right_of_way=False)
    assert arrival_row(alone) == 8 and arrival_row(base) is None


def test_the_lanes_row_is_last_and_holds_the_two_flags() -> None:
    settings = ObservationSettings(clock=True, arrival=True, lanes=True)
    assert observation_shape(settings) == (10, 6) and lanes_row(settings) == 9
    ego = np.array([0.0, -30.0, 5.0, np.pi / 2])
    svs = np.array([[40.0, 2.0, 5.0, np.pi]])
    for lanes in ((True, False), (False, True), (False, False), (True, True)):
        obs = build_observation(ego, svs, settings, None, 0.5, None, [0.3], lanes)
        np.testing.assert_array_equal(obs[9], [*map(float, lanes), 0, 0, 0, 0])
        np.testing.assert_allclose(obs[8, :2], [0.3, 1.0], rtol=1e-6)  # the arrival row before it
    with pytest.raises(ValueError, match=r"^lanes = true needs the EV's lane-change options"):
        build_observation(ego, svs, settings, None, 0.5, None, [0.3])
    assert lanes_row(ObservationSettings(lanes=True)) == 7
    assert observation_shape(ObservationSettings(lanes=True)) == (8, 6)
    assert lanes_row(ObservationSettings(clock=True, right_of_way=True)) is None


def test_describe_rows_names_every_row_in_order() -> None:
    from sumo_acl.envs.observation import describe_rows

    base = ObservationSettings()  # the paper's 7 x 6 in the world frame
    assert describe_rows(base) == [
        ("0", "the EV: x, y, vx, vy, sin psi, cos psi (world frame)"),
        ("1-6", "the SVs, nearest the EV first, zeros where absent (world frame)"),
    ]
    every = dataclasses.replace(
        base, clock=True, right_of_way=True, arrival=True, lanes=True, frame="ego"
    )
    rows = describe_rows(every)
    assert rows == [
        ("0", "the EV: x, y, vx, vy, sin psi, cos psi (world frame)"),
        ("1-6", "the SVs, nearest the EV first, zeros where absent (relative to the EV (x, y, "
                "vx, vy))"),
        ("7", "clock: column 0 holds the share of the episode left"),
        ("8", "right of way: column j is 1 (0.5) when the EV must yield to SV row j's priority "
              "(yielding) link, else 0; the SV rows come in groups by it"),
        ("9", "arrival: column j is SV row j's time to its stop line / 10 s (1: absent or "
              "crossed)"),
        ("10", "lanes: column 0 (1) is 1 when a lane change left (right) would start now"),
    ]  # fmt: skip
    assert len(rows) - 1 + MAX_SV == observation_shape(every)[0]
    assert [r for r, _ in rows[2:]] == [
        str(row) for row in (N_ROWS, right_of_way_row(every), arrival_row(every), lanes_row(every))
    ]
    turned = describe_rows(dataclasses.replace(base, frame="approach", arrival=True))
    assert turned[0][1].endswith("(turned so that the EV's arm points south)")
    assert turned[1][1].endswith("(turned so that the EV's arm points south)")
    assert [r for r, _ in turned] == ["0", "1-6", "7"] and turned[2][1].startswith("arrival:")
