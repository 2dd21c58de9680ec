"""Collisions are contacts of the vehicles' rectangles, reported in the step they happen."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from contact_recorder import (
    Recorder,
    corners,
    overlap_depth,
    recording_highway,
    recording_sumo,
    run_checked,
)
from tracks import load_fixed

import sumo_acl
from sumo_acl.sim.contact import Outline, path_entry, rectangles_overlap

CORNER_DROP = 3.5 * math.sqrt(0.5)
BACKENDS = {"sumo": sumo_acl.SUMO_ENV_ID, "highway": sumo_acl.HIGHWAY_ENV_ID}
#: A policy that mostly drives on and changes lanes often: it meets SVs every way.
AGGRESSIVE = [0.15, 0.2, 0.15, 0.05, 0.45]
#: Seeds (N_sv = 6, AGGRESSIVE policy) whose first contacts are, between them, at an angle in
#: the junction, side by side and rear-end on each backend (found by classifying 200 seeds on
#: SUMO, 700 on highway-env: side-by-side contacts are rare there since its gridlock fix).
KIND_SEEDS = {"sumo": [11, 14, 65, 103], "highway": [11, 38, 410]}
#: Seeds of the uniform random policy at N_sv = seed % 7 that the code before issue 13 got
#: wrong: SUMO missed (123, 180, 290) or reported late (64, 94, 95, 155, 272, 314) a contact;
#: highway-env reported a collision without any overlap (9, 27, 31, 41).
REGRESSION_SEEDS = {"sumo": [64, 94, 95, 123, 155, 180, 272, 290, 314], "highway": [9, 27, 31, 41]}


def recorder_for(backend: str, env: gym.Env) -> AbstractContextManager[Recorder]:
    return recording_sumo() if backend == "sumo" else recording_highway(env)


@pytest.fixture(params=list(BACKENDS))
def backend_env(request: pytest.FixtureRequest) -> Iterator[tuple[str, gym.Env]]:
    env = gym.make(BACKENDS[request.param], scenario=load_fixed())
    yield request.param, env
    env.close()


def policy(seed: int, p: list[float] | None = None) -> Callable[[Any], int]:
    rng = np.random.default_rng(seed)
    return lambda obs: int(rng.choice(5, p=p))


def test_rule_matches_the_recorders_geometry() -> None:
    rng = np.random.default_rng(0)
    agree = 0
    for _ in range(3000):
        a = Outline(*rng.uniform(-3, 3, 2), rng.uniform(-math.pi, math.pi), 5.0, 2.0)
        b = Outline(*rng.uniform(-3, 3, 2), rng.uniform(-math.pi, math.pi), 4.5, 1.8)
        depth = overlap_depth(
            corners(a.x, a.y, a.psi, 5.0, 2.0), corners(b.x, b.y, b.psi, 4.5, 1.8)
        )
        if abs(depth) > 1e-6:
            assert rectangles_overlap(a, b) == (depth > 0)
            agree += 1
    assert agree > 2900


@pytest.mark.parametrize(
    ("other", "touching"),
    [
        (Outline(5.01, 0.0, 0.0, 5.0, 2.0), False),  # 1 cm behind the EV's front: clear
        (Outline(4.99, 0.0, 0.0, 5.0, 2.0), True),  # rear-end by 1 cm
        (Outline(0.0, 2.01, 0.0, 5.0, 2.0), False),  # side by side, 1 cm apart
        (Outline(0.0, 1.99, 0.0, 5.0, 2.0), True),
        # A car at 45 degrees whose lowest corner is 1 cm clear of, or 1 cm into, the EV's
        # side: that corner is (2.5 + 1) sin 45 below its centre.
        (Outline(0.0, 1.0 + CORNER_DROP + 0.01, math.pi / 4, 5.0, 2.0), False),
        (Outline(0.0, 1.0 + CORNER_DROP - 0.01, math.pi / 4, 5.0, 2.0), True),
    ],
)
def test_rule_at_the_edge_of_contact(other: Outline, touching: bool) -> None:
    ego = Outline(0.0, 0.0, 0.0, 5.0, 2.0)
    assert rectangles_overlap(ego, other) is touching
    assert rectangles_overlap(other, ego) is touching


def test_path_entry_distance() -> None:
    box = Outline(10.0, 0.0, math.pi / 2, 5.0, 2.0)  # across the x axis at x = 10
    entry = path_entry([(0.0, 0.0), (30.0, 0.0)], box, 1.0, 40.0)
    assert entry is not None
    assert entry[0] == pytest.approx(10.0 - 1.0 - 1.0) and entry[1:] == (1.0, 0.0)
    assert path_entry([(0.0, 5.0), (30.0, 5.0)], box, 1.0, 40.0) is None  # passes 0.5 m clear
    assert path_entry([(0.0, 0.0), (30.0, 0.0)], box, 1.0, 5.0) is None  # beyond the horizon


def loop_path_entry(
    points: list[tuple[float, float]], box: Outline, inflate: float, horizon: float
) -> tuple[float, float, float] | None:
    """path_entry as first written: Liang-Barsky as a loop over the four sides."""
    c, s = math.cos(box.psi), math.sin(box.psi)
    hx, hy = 0.5 * box.length + inflate, 0.5 * box.width + inflate
    radius = math.hypot(hx, hy)
    travelled = 0.0
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        seg = math.hypot(x1 - x0, y1 - y0)
        if seg == 0.0:
            continue
        if math.hypot(0.5 * (x0 + x1) - box.x, 0.5 * (y0 + y1) - box.y) > 0.5 * seg + radius:
            travelled += seg
            if travelled > horizon:
                return None
            continue
        ax, ay = (x0 - box.x) * c + (y0 - box.y) * s, -(x0 - box.x) * s + (y0 - box.y) * c
        bx, by = (x1 - box.x) * c + (y1 - box.y) * s, -(x1 - box.x) * s + (y1 - box.y) * c
        t_in, t_out = 0.0, 1.0
        for p, q in ((-(bx - ax), ax + hx), (bx - ax, hx - ax), (-(by - ay), ay + hy),
                     (by - ay, hy - ay)):  # fmt: skip
            if p == 0.0:
                if q < 0.0:
                    t_in, t_out = 1.0, 0.0
                    break
            elif p < 0.0:
                t_in = max(t_in, q / p)
            else:
                t_out = min(t_out, q / p)
        if t_in <= t_out:
            at = travelled + t_in * seg
            return (at, (x1 - x0) / seg, (y1 - y0) / seg) if at <= horizon else None
        travelled += seg
        if travelled > horizon:
            return None
    return None


def test_path_entry_is_the_loop_form_to_the_bit() -> None:
    # The clip is written out side by side for speed: it must decide and round as the loop.
    rng = np.random.default_rng(0)
    hits = 0
    for k in range(20000):
        n = int(rng.integers(2, 7))
        if k % 3 == 0:  # on a grid, the box square to it: parallel sides and exact touches
            points = [(float(x), float(y)) for x, y in rng.integers(-6, 7, size=(n, 2))]
            box = Outline(float(rng.integers(-3, 4)), float(rng.integers(-3, 4)),
                          float(rng.choice([0.0, math.pi / 2, math.pi])),
                          float(rng.integers(1, 8)), float(rng.integers(1, 4)))  # fmt: skip
        else:
            points = [(float(x), float(y)) for x, y in rng.uniform(-15.0, 15.0, size=(n, 2))]
            box = Outline(*rng.uniform(-5.0, 5.0, 2), rng.uniform(-math.pi, math.pi),
                          rng.uniform(1.0, 20.0), rng.uniform(1.0, 4.0))  # fmt: skip
        inflate, horizon = float(rng.choice([0.0, 1.25])), float(rng.choice([5.0, 30.0]))
        expected = loop_path_entry(points, box, inflate, horizon)
        assert path_entry(points, box, inflate, horizon) == expected
        hits += expected is not None
    assert 2000 < hits < 18000


def test_contacts_of_every_kind_are_reported_in_their_step(
    backend_env: tuple[str, gym.Env],
) -> None:
    backend, env = backend_env
    kinds: set[str] = set()
    with recorder_for(backend, env) as rec:
        for seed in KIND_SEEDS[backend]:
            check = run_checked(env, rec, seed, 6, policy(seed, AGGRESSIVE), 0.1)
            assert check.contact is not None, seed
            assert check.outcome == "collision"
            assert check.reported_step == check.contact.step, seed
            kinds |= check.contact.kinds
    assert kinds == {"junction", "corner", "side", "rear"}


def test_no_contact_missed_late_or_invented(backend_env: tuple[str, gym.Env]) -> None:
    backend, env = backend_env
    verdicts = []
    seeds = REGRESSION_SEEDS[backend] + list(range(40))
    with recorder_for(backend, env) as rec:
        for seed in seeds:
            verdicts.append(run_checked(env, rec, seed, seed % 7, policy(seed), 0.1).verdict)
    assert verdicts == ["ok"] * len(seeds)
