"""Learning curves and sample efficiency from snapshot evaluations, against hand values."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sumo_acl.evaluation.curves import EVAL_COLUMNS, CurvePoint
from sumo_acl.evaluation.efficiency import (
    curve,
    efficiency_rows,
    first_reach,
    format_reach,
    on_grid,
    reach,
)

T95_1DF = 12.706


def point(episode: int, n_sv: int, successes: int, episodes: int = 10) -> CurvePoint:
    counts = {"success": successes, "collision": episodes - successes, "offroad": 0, "timeout": 0}
    return CurvePoint(episode, 20 * episode, 1.0, n_sv, episodes, counts, 12.0)


def run(*snapshots: tuple[int, int, int]) -> list[CurvePoint]:
    """Snapshots (episode, successes of 10 at N_sv = 0, successes of 10 at N_sv = 6)."""
    return [p for e, a, b in snapshots for p in (point(e, 0, a), point(e, 6, b))]


def test_curve_is_the_mean_over_n_sv_and_the_densest_arm() -> None:
    c = curve(list(reversed(run((0, 10, 0), (500, 10, 8), (1000, 10, 9)))))  # any order
    np.testing.assert_array_equal(c.episodes, [0, 500, 1000])
    np.testing.assert_array_equal(c.steps, [0, 10000, 20000])
    np.testing.assert_allclose(c.mean_success, [0.5, 0.9, 0.95])
    np.testing.assert_allclose(c.success_densest, [0.0, 0.8, 0.9])
    assert first_reach(c, 0.9) == (500, 10000)  # at the threshold counts
    assert first_reach(c, 0.95) == (1000, 20000)
    assert first_reach(c, 0.96) is None
    with pytest.raises(ValueError, match="different N_sv"):
        curve([point(0, 0, 1), point(0, 6, 1), point(500, 0, 1)])
    with pytest.raises(ValueError, match="no evaluation points"):
        curve([])


def test_reach_averages_the_seeds_that_got_there_and_counts_the_others() -> None:
    a = curve(run((0, 10, 0), (500, 10, 8), (1000, 10, 10)))
    b = curve(run((0, 10, 0), (700, 10, 9), (1400, 10, 10)))
    never = curve(run((0, 10, 0), (900, 10, 5)))
    r = reach([a, b], 0.9)
    assert (r.seeds, r.reached) == (2, 2)
    assert r.episodes is not None and r.episodes[0] == pytest.approx(600.0)
    assert r.episodes[2] == pytest.approx(600 + T95_1DF * 100, rel=1e-4)  # sd 141.4 / sqrt 2
    assert format_reach(r).startswith("600 [0, 1,871] ep. / 12,000 [0, 37,412] steps")
    partial = reach([a, never], 0.9)
    assert (partial.reached, partial.episodes) == (1, (500.0, None, None))
    assert format_reach(partial) == (
        "not reached by 1 of 2 seeds; the others: 500 ep. / 10,000 steps"
    )
    assert format_reach(reach([never], 0.9)) == "not reached (0 of 1 seeds)"
    rows = efficiency_rows({"m": [a, b]}, thresholds=(0.9, 1.0))
    assert rows[0][0] == "m" and rows[0][1][1].startswith("1,200 [")  # 1000 and 1400


def test_on_grid_interpolates_up_to_the_shortest_run() -> None:
    a = curve(run((0, 0, 0), (1000, 10, 10)))
    b = curve(run((0, 0, 0), (500, 10, 10), (2000, 10, 10)))
    grid, ys = on_grid([a, b], "mean_success")
    assert grid[0] == 0 and grid[-1] == 1000 and ys.shape == (2, 101)
    assert ys[0, 50] == pytest.approx(0.5) and ys[1, 50] == pytest.approx(1.0)


def test_the_report_draws_the_curves_and_the_efficiency_table(tmp_path: Path) -> None:
    from sumo_acl.evaluation.report import CompareOptions, build_report

    header = "episode,env,n_sv,task,outcome,return,length,time,step," + ",".join(
        f"prob_{i}" for i in range(7)
    ) + ",wall_s"  # fmt: skip
    for seed, late in enumerate((8, 10)):
        folder = tmp_path / "sumo" / "fixed-ppo" / f"seed{seed}"
        folder.mkdir(parents=True)
        rows = [f"{e},0,6,left,success,1.0,10,10.0,{10 * e},0,0,0,0,0,0,1,{e}" for e in range(3)]
        (folder / "metrics.csv").write_text("\n".join([header, *rows]) + "\n")
        lines = [",".join(EVAL_COLUMNS)]
        for e, a, b in ((0, 10, 0), (500, 10, late)):
            for n, k in ((0, a), (6, b)):
                lines.append(f"{e},{20 * e},1.0,{n},10,{k},{10 - k},0,0,12.0")
        (folder / "evals.csv").write_text("\n".join(lines) + "\n")
    build_report([tmp_path], tmp_path / "rep", CompareOptions(trace=False, track="fixed"))
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "![learning curves](fig_learning_sumo.png)" in text
    assert (tmp_path / "rep" / "fig_learning_sumo.png").stat().st_size > 10_000
    row = next(ln for ln in text.splitlines() if ln.startswith("| Fixed PPO (2 seeds)"))
    # Both seeds reach 90% mean success at 500 episodes (90% and 100%); 95% only seed 1.
    assert "| 500 [500, 500] ep. / 10,000 [10,000, 10,000] steps |" in row
    assert "not reached by 1 of 2 seeds; the others: 500 ep. / 10,000 steps |" in row
