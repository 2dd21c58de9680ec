"""rliable aggregates of final success, against hand-computed values."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from sumo_acl.evaluation.aggregates import (
    Estimate,
    improvement,
    iqm,
    score_matrix,
    scores,
    verdict,
)
from sumo_acl.evaluation.cells import EvalResult, Group
from sumo_acl.evaluation.episodes import EpisodeRecord
from sumo_acl.evaluation.output import EvalSettings


def one_seed(successes: dict[int, tuple[int, int]]) -> EvalResult:
    """An evaluation: per N_sv, (successes, episodes)."""
    records = [
        EpisodeRecord(n, "left", i, "success" if i < k else "collision", 10.0, 0.0)
        for n, (k, total) in successes.items()
        for i in range(total)
    ]
    settings = EvalSettings(policy="p.pt", backend="sumo", episodes=4, n_sv=tuple(successes),
                            seed=0, ssm=False, scenario="s.toml", method="m")  # fmt: skip
    return EvalResult(Path("x"), settings, records)


def test_score_matrix_rows_are_seeds_and_columns_n_sv() -> None:
    g = Group(
        "sumo", "sumo", "m", [one_seed({0: (4, 4), 6: (1, 4)}), one_seed({0: (3, 4), 6: (2, 4)})]
    )
    np.testing.assert_allclose(score_matrix(g, [0, 6]), [[1.0, 0.25], [0.75, 0.5]])
    with pytest.raises(ValueError, match="no test episodes at N_sv = 3"):
        score_matrix(g, [0, 3])


def test_iqm_is_the_25_percent_trimmed_mean_of_every_cell() -> None:
    rng = np.random.default_rng(0)
    x = rng.uniform(size=(5, 7))
    got = iqm({"a": x, "b": np.full((5, 7), 0.8)}, reps=300)
    assert got["a"].value == pytest.approx(stats.trim_mean(x.ravel(), 0.25))
    assert got["a"].low <= got["a"].value <= got["a"].high and got["a"].high - got["a"].low > 0
    # No spread over seeds: every resample is the same, the interval is the point.
    assert (got["b"].value, got["b"].low, got["b"].high) == pytest.approx((0.8, 0.8, 0.8))
    # Seeded, whatever numpy's global generator did before, which it leaves as it was.
    np.random.seed(5)
    before = np.random.get_state()[1].copy()
    first = iqm({"a": x}, reps=300, seed=1)
    np.testing.assert_array_equal(np.random.get_state()[1], before)
    np.random.seed(6)
    assert iqm({"a": x}, reps=300, seed=1) == first != iqm({"a": x}, reps=300, seed=2)


def test_probability_of_improvement_by_hand() -> None:
    # N_sv A: x seeds 0.9, 0.7 against y 0.8, 0.8 -> pairs 1, 1, 0, 0 -> 0.5.
    # N_sv B: x 1, 1 against y 0.5, 1 -> 1, ties count half, 1, half -> 0.75. Mean 0.625.
    x = np.array([[0.9, 1.0], [0.7, 1.0]])
    y = np.array([[0.8, 0.5], [0.8, 1.0]])
    got = improvement({"rd-acppo-exp": x, "fixed-ppo": y}, reps=300)
    assert set(got) == {"fixed-ppo"}
    assert got["fixed-ppo"].value == pytest.approx(0.625)
    assert got["fixed-ppo"].low <= 0.625 <= got["fixed-ppo"].high
    always = improvement({"rd-acppo-exp": np.ones((3, 2)), "b": np.zeros((3, 2))}, reps=200)
    assert (always["b"].value, always["b"].low, always["b"].high) == (1.0, 1.0, 1.0)
    assert improvement({"fixed-ppo": y}, reps=10) == {}  # no RD-ACPPO (Exp): nothing to compare


def test_verdict_only_where_the_interval_says_so() -> None:
    assert verdict(Estimate(0.7, 0.55, 0.85)) == "better"
    assert verdict(Estimate(0.3, 0.1, 0.45)) == "worse"
    assert verdict(Estimate(0.6, 0.45, 0.75)).startswith("no ordering")
    assert verdict(Estimate(0.5, 0.5, 0.5)).startswith("no ordering")


def test_scores_use_the_n_sv_every_evaluation_tested_and_skip_drivers() -> None:
    a = Group("sumo", "sumo", "m", [one_seed({0: (4, 4), 6: (1, 4)}), one_seed({6: (2, 4)})])
    d = Group("sumo", "sumo", "driver:gap", [one_seed({0: (4, 4), 6: (4, 4)})])
    got = scores([a, d])
    assert list(got) == ["m"]
    np.testing.assert_allclose(got["m"], [[0.25], [0.5]])  # N_sv = 0 not tested by seed 2
    b = Group("sumo", "sumo", "b", [one_seed({0: (4, 4)})])
    assert scores([a, b]) == {}  # no N_sv common to every evaluation


def test_the_report_states_an_ordering_only_where_the_interval_says_so(tmp_path: Path) -> None:
    from test_cells import put_eval

    from sumo_acl.evaluation.report import CompareOptions, build_report

    success = {"rd-acppo-exp": (10, 10), "fixed-ppo": (2, 3), "random-cppo": (9, 10)}
    for method, per_seed in success.items():
        for seed, k in enumerate(per_seed):
            outcomes = [(n, "success" if i < k else "collision") for n in (0, 6) for i in range(10)]
            put_eval(tmp_path / method / f"seed{seed}", outcomes, episodes=10, method=method,
                     train_seed=seed, train_backend="sumo")  # fmt: skip
    build_report([tmp_path], tmp_path / "rep", CompareOptions(trace=False, track="fixed"))
    text = (tmp_path / "rep" / "report.md").read_text()
    section = text.split("## Aggregates over seeds and N_sv (rliable)")[1].split("\n## ")[0]
    rows = {ln.split("|")[1].strip(): ln for ln in section.splitlines() if ln.startswith("| ")}
    assert "1.00 [1.00, 1.00]: better" in rows["Fixed PPO (2 seeds)"]
    # 100% against 90-100%: seeds tie half the time; the interval reaches 0.5.
    assert "no ordering" in rows["Random CPPO (2 seeds)"]
    assert rows["RD-ACPPO (Exp) (2 seeds)"].endswith("| – |")


def test_every_backend_pair_gets_its_own_aggregates(tmp_path: Path) -> None:
    from test_cells import put_eval

    from sumo_acl.evaluation.report import CompareOptions, build_report

    # On SUMO RD-ACPPO (Exp) beats Fixed PPO in every cell; on highway-env it loses in every one.
    wins = {("sumo", "rd-acppo-exp"): 10, ("sumo", "fixed-ppo"): 2,
            ("highway", "rd-acppo-exp"): 1, ("highway", "fixed-ppo"): 9}  # fmt: skip
    for (backend, method), k in wins.items():
        for seed in (0, 1):
            outcomes = [(n, "success" if i < k else "collision") for n in (0, 6) for i in range(10)]
            put_eval(tmp_path / backend / method / f"seed{seed}", outcomes, episodes=10,
                     method=method, train_seed=seed, train_backend=backend,
                     backend=backend)  # fmt: skip
    build_report([tmp_path], tmp_path / "rep", CompareOptions(trace=False, track="fixed"))
    text = (tmp_path / "rep" / "report.md").read_text()

    def fixed_row(pair: str) -> str:
        section = text.split(f"## Aggregates over seeds and N_sv (rliable), {pair}")[1]
        section = section.split("\n## ")[0]
        return next(ln for ln in section.splitlines() if ln.startswith("| Fixed PPO"))

    assert "1.00 [1.00, 1.00]: better" in fixed_row("trained on SUMO, tested on SUMO")
    assert "0.00 [0.00, 0.00]: worse" in fixed_row("trained on highway-env, tested on highway-env")
    assert "| 90.0 [90.0, 90.0] |" in fixed_row("trained on highway-env, tested on highway-env")
