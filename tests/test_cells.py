"""Report cells against hand counts, on synthetic evaluation folders of two training seeds."""

from __future__ import annotations

import csv
import json
import math
from collections import Counter
from pathlib import Path

import pytest

from sumo_acl.evaluation.cells import EvalResult, cell, group, mean_hard_braking, rate_of
from sumo_acl.evaluation.episodes import EpisodeRecord
from sumo_acl.evaluation.output import EvalSettings
from sumo_acl.evaluation.report import CompareOptions, build_report, discover

#: (seed, n_sv): outcomes of its test episodes. Seed 1 ran fewer at N_sv = 3, so the pooled
#: rate differs from the mean of the per-seed rates; seed 1 never tested N_sv = 0.
EPISODES = {
    (0, 3): ["success"] * 7 + ["collision"] * 2 + ["timeout"],
    (1, 3): ["success"] * 2 + ["collision"] * 2 + ["offroad"],
    (0, 0): ["success"] * 3,
}
T95_1DF = 12.706  # Student's t, 97.5% quantile, 1 degree of freedom
Z = 1.959963984540054


def put_eval(folder: Path, outcomes: list[tuple[int, str]], **settings: object) -> None:
    """An evaluation folder as ``evaluate`` writes it: (N_sv, outcome) episodes, eval.toml."""
    folder.mkdir(parents=True)
    rows = [f"{n},left,{2**31 + i},{o},12.0,1.0,," for i, (n, o) in enumerate(outcomes)]
    header = "n_sv,task,seed,outcome,time,return,min_ttc,min_pet"
    (folder / "episodes.csv").write_text("\n".join([header, *rows]) + "\n")
    # As evaluate writes it: episodes per N_sv at least what any N_sv holds.
    most = max(Counter(n for n, _ in outcomes).values(), default=1)
    values = {"policy": "p.pt", "backend": "sumo", "episodes": most,
              "n_sv": sorted({n for n, _ in outcomes}), "seed": 0, "ssm": False,
              "scenario": "s.toml", **settings}  # fmt: skip
    (folder / "eval.toml").write_text(
        "".join(f"{k} = {json.dumps(v)}\n" for k, v in values.items())  # JSON scalars are TOML
    )


def write_eval(root: Path, seed: int) -> None:
    mine = [(n, o) for (s, n), outcomes in EPISODES.items() if s == seed for o in outcomes]
    put_eval(root / "sumo" / "fixed-ppo" / f"seed{seed}", mine, episodes=10,
             method="fixed-ppo", train_seed=seed, train_backend="sumo")  # fmt: skip


@pytest.fixture
def evals(tmp_path: Path) -> Path:
    for seed in (0, 1):
        write_eval(tmp_path / "evals", seed)
    return tmp_path / "evals"


def wilson_by_hand(k: int, n: int) -> tuple[float, float]:
    p = k / n
    centre = (p + Z**2 / (2 * n)) / (1 + Z**2 / n)
    half = Z * math.sqrt(p * (1 - p) / n + Z**2 / (4 * n * n)) / (1 + Z**2 / n)
    return centre - half, centre + half


@pytest.mark.parametrize(
    ("outcome", "per_seed", "pooled_k"),
    [
        ("success", (7 / 10, 2 / 5), 9),
        ("collision", (2 / 10, 2 / 5), 4),
        ("timeout", (1 / 10, 0 / 5), 1),
        ("offroad", (0 / 10, 1 / 5), 1),
    ],
)
def test_cell_is_the_mean_of_per_seed_rates_with_a_t_interval(
    evals: Path, outcome: str, per_seed: tuple[float, float], pooled_k: int
) -> None:
    results, _ = discover([evals])
    ((combo, (g,)),) = group(results).items()
    assert combo == ("sumo", "sumo") and g.method == "fixed-ppo" and len(g.evals) == 2
    c = cell(g.evals, 3, outcome)
    assert c is not None
    a, b = per_seed
    mean = (a + b) / 2
    half = T95_1DF * abs(a - b) / 2  # t * sd / sqrt(2), sd = |a - b| / sqrt(2)
    assert c.seeds.n == 2
    assert c.seeds.mean == pytest.approx(mean)
    assert (c.seeds.low, c.seeds.high) == pytest.approx((mean - half, mean + half), abs=1e-3)
    assert (c.pooled.k, c.pooled.n) == (pooled_k, 15)
    assert c.pooled.value == pytest.approx(pooled_k / 15)
    assert (c.pooled.low, c.pooled.high) == pytest.approx(wilson_by_hand(pooled_k, 15))


def test_a_cell_tested_by_one_seed_has_no_interval_and_an_untested_one_is_none(
    evals: Path,
) -> None:
    results, _ = discover([evals])
    (g,) = next(iter(group(results).values()))
    zero = cell(g.evals, 0, "success")
    assert zero is not None
    assert (zero.seeds.n, zero.seeds.mean, zero.seeds.low, zero.seeds.high) == (1, 1.0, None, None)
    assert cell(g.evals, 5, "success") is None
    assert rate_of([], "success").n == 0


def test_tables_csv_and_the_success_table_carry_the_hand_values(
    evals: Path, tmp_path: Path
) -> None:
    out = tmp_path / "report"
    build_report([evals], out, CompareOptions(trace=False, track="fixed"))
    with open(out / "tables.csv", newline="") as f:
        rows = {(r["n_sv"], r["outcome"]): r for r in csv.DictReader(f)}
    r = rows[("3", "collision")]
    assert (r["seeds"], r["pooled_k"], r["pooled_n"]) == ("2", "4", "15")
    assert float(r["mean"]) == pytest.approx(0.3)
    assert float(r["t_high"]) == pytest.approx(0.3 + T95_1DF * 0.1, abs=1e-3)
    assert float(r["pooled"]) == pytest.approx(4 / 15, abs=1e-6)
    assert float(r["paper_highway_env"]) == pytest.approx(0.245)  # Fixed PPO, N_sv = 3
    text = (out / "report.md").read_text()
    row = next(ln for ln in text.splitlines() if ln.startswith("| Fixed PPO (2 seeds)"))
    # Success at N_sv = 0 (one seed: no interval), then at 3 (clamped to [0, 100]).
    assert row.split("|")[2:4] == [" 100.0 ", " 55.0 [0.0, 100.0] "]


def test_reference_drivers_follow_the_methods_in_every_table_of_their_test_backend(
    evals: Path, tmp_path: Path
) -> None:
    put_eval(evals / "drivers" / "gap", [(3, "success")] * 4, policy="driver:gap", episodes=4,
             driver="gap")  # fmt: skip
    results, _ = discover([evals])
    groups = group(results)
    assert list(groups) == [("sumo", "sumo")]
    assert [g.method for g in groups[("sumo", "sumo")]] == ["fixed-ppo", "driver:gap"]
    out = tmp_path / "report"
    build_report([evals], out, CompareOptions(trace=False, track="fixed"))
    text = (out / "report.md").read_text()
    lines = [ln for ln in text.splitlines() if ln.startswith("| *gap* driver (reference)")]
    # Success, collision / time-out, pooled, time tables, and the cross-backend matrix.
    assert len(lines) == 5
    assert lines[0].split("|")[2:4] == [" – ", " 100.0 "]
    # The targets section: no RD-ACPPO (Exp) and no *faster* driver here: none checked.
    section = text.split("## Targets, trained on SUMO, tested on SUMO")[1].split("## ")[0]
    assert section.count("| not checked |") == 4


def test_groups_same_backend_pairs_first_then_the_crossed_ones(tmp_path: Path) -> None:
    def put(train: str, test: str, method: str, seed: int) -> None:
        put_eval(tmp_path / f"{train}-{test}-{method}-{seed}", [(2, "success")], backend=test,
                 method=method, train_seed=seed, train_backend=train)  # fmt: skip

    for train, test in (("highway", "sumo"), ("sumo", "highway"), ("highway", "highway"),
                        ("sumo", "sumo")):  # fmt: skip
        for method in ("rd-acppo-exp", "fixed-ppo"):
            put(train, test, method, 0)
    put("sumo", "sumo", "fixed-ppo", 1)
    results, _ = discover([tmp_path])
    groups = group(results)
    assert list(groups) == [
        ("sumo", "sumo"), ("highway", "highway"), ("sumo", "highway"), ("highway", "sumo"),
    ]  # fmt: skip
    for (train, test), gs in groups.items():
        assert [g.method for g in gs] == ["fixed-ppo", "rd-acppo-exp"]  # the paper's order
        assert all((g.train_backend, g.test_backend) == (train, test) for g in gs)
        assert all(e.train_backend == train and e.settings.backend == test
                   for g in gs for e in g.evals)  # fmt: skip
    assert [len(g.evals) for g in groups[("sumo", "sumo")]] == [2, 1]


def test_a_backend_trained_on_but_never_tested_on_orders_its_pairs(tmp_path: Path) -> None:
    for train in ("highway", "sumo"):
        put_eval(tmp_path / train, [(2, "success")], method="fixed-ppo", train_seed=0,
                 train_backend=train)  # fmt: skip
    results, _ = discover([tmp_path])
    assert list(group(results)) == [("sumo", "sumo"), ("highway", "sumo")]


def test_reference_drivers_in_their_order_and_a_backend_only_they_were_tested_on(
    tmp_path: Path,
) -> None:
    def put(name: str, backend: str) -> None:
        put_eval(tmp_path / f"{name}-{backend}", [(1, "success")], policy=f"driver:{name}",
                 backend=backend, driver=name)  # fmt: skip

    for name in ("gap", "zigzag", "keep", "faster"):
        put(name, "sumo")
    put("gap", "highway")
    write_eval(tmp_path / "trained", 0)  # Fixed PPO, trained and tested on SUMO
    results, _ = discover([tmp_path])
    groups = group(results)
    assert list(groups) == [("sumo", "sumo"), ("highway", "highway")]
    names = [g.method for g in groups[("sumo", "sumo")]]
    assert names == ["fixed-ppo", "driver:keep", "driver:faster", "driver:gap", "driver:zigzag"]
    (only,) = groups[("highway", "highway")]
    assert (only.method, only.train_backend, only.test_backend) == ("driver:gap", "-", "highway")


def test_mean_success_time_is_none_without_a_success(
    tmp_path: Path,
) -> None:
    from sumo_acl.evaluation.cells import mean_success_time

    put_eval(tmp_path / "a", [(3, "success")] * 3 + [(3, "collision")])
    put_eval(tmp_path / "b", [(3, "collision")] * 2)
    results, _ = discover([tmp_path])
    assert mean_success_time(results, 3) == pytest.approx(12.0)  # put_eval's time
    only_b = [e for e in results if e.folder.name == "b"]
    assert mean_success_time(only_b, 3) is None
    assert mean_success_time(results, 6) is None


def test_generalization_table_by_hand_and_other_networks_stay_out_of_the_main_tables(
    evals: Path, tmp_path: Path
) -> None:
    """Evaluations with ``--network`` fill the generalization table only; a cell is the mean
    over N_sv of each seed's success rate, then the mean over seeds."""
    # On "tee": seed 0 succeeds 4/4 at N_sv 0 and 1/4 at 6 (mean 62.5%); seed 1 2/4 and 2/4
    # (50%): the cell is 56.25 with a t-interval of half-width 12.706 * 6.25. On "vee": seed 0
    # 4/4 and 4/4 (100%), seed 1 4/4 and 0/4 (50%). The mean of the two other networks: seed 0
    # (62.5 + 100) / 2 = 81.25, seed 1 50: 65.625, half-width 12.706 * 15.625.
    successes = {"tee": ((4, 1), (2, 2)), "vee": ((4, 4), (4, 0))}
    for net, by_seed in successes.items():
        for seed, (k0, k6) in enumerate(by_seed):
            outcomes = [(0, "success")] * k0 + [(0, "timeout")] * (4 - k0)
            outcomes += [(6, "success")] * k6 + [(6, "collision")] * (4 - k6)
            put_eval(tmp_path / "evals" / net / f"seed{seed}", outcomes, episodes=4,
                     method="fixed-ppo", train_seed=seed, train_backend="sumo",
                     network=f"/nets/{net}")  # fmt: skip
    # And seed 0 in steady traffic on the scenario's network: 3 of 4 at N_sv = 6 (75%).
    steady = [(6, "success")] * 3 + [(6, "collision")]
    put_eval(tmp_path / "evals" / "steady" / "seed0", steady, episodes=4, method="fixed-ppo",
             train_seed=0, train_backend="sumo", traffic="steady")  # fmt: skip
    # A policy trained on a junction family "fam" (its run.toml says): a row of its own.
    put_eval(tmp_path / "evals" / "fam" / "seed0", [(0, "success"), (0, "timeout")], episodes=2,
             method="fixed-ppo", train_seed=0, train_backend="sumo", network="/nets/tee",
             train_network="fam")  # fmt: skip
    out = tmp_path / "report"
    build_report([evals], out, CompareOptions(trace=False, track="fixed"))
    text = (out / "report.md").read_text()
    table = text.split("## Generalization: other networks")[1]
    fam = next(ln for ln in table.splitlines() if "trained on sumo (fam)" in ln)
    # Tested on "tee" only: no mean over the two other networks.
    assert [c.strip() for c in fam.split("|")[2:-1]] == ["–", "–", "50.0 (1)", "–", "–"]
    header = next(ln for ln in table.splitlines() if ln.startswith("| policy"))
    assert [c.strip() for c in header.split("|")[2:-1]] == [
        "scenario's network",
        "scenario's network, steady traffic",
        "tee",
        "vee",
        "mean of the 2 other networks",
    ]
    row = next(ln for ln in table.splitlines() if ln.startswith("| Fixed PPO, trained on sumo"))
    cells = [c.strip() for c in row.split("|")[2:-1]]
    # Home (cross4): seed 0 (100% at 0, 70% at 3) 85%; seed 1 (40% at 3 only) 40%: 62.5.
    half_home, half_tee = T95_1DF * 22.5, T95_1DF * 6.25
    assert cells[0] == f"62.5 [{max(0.0, 62.5 - half_home):.1f}, 100.0] (2)"
    assert cells[1] == "75.0 (1)"  # one seed: no interval
    assert (
        cells[2]
        == f"56.2 [{max(0.0, 56.25 - half_tee):.1f}, {min(100.0, 56.25 + half_tee):.1f}] (2)"
    )
    half_mean = T95_1DF * 15.625
    assert cells[3] == f"75.0 [{max(0.0, 75.0 - T95_1DF * 25.0):.1f}, 100.0] (2)"
    assert cells[4] == f"65.6 [{max(0.0, 65.625 - half_mean):.1f}, 100.0] (2)"
    # The main tables still count only the scenario's network: 15 episodes at N_sv = 3.
    with open(out / "tables.csv", newline="") as f:
        rows = {(r["n_sv"], r["outcome"]): r for r in csv.DictReader(f)}
    assert rows[("3", "collision")]["pooled_n"] == "15"
    assert ("6", "collision") not in rows


def test_mean_hard_braking_weighs_each_seed_the_same_at_its_n_sv() -> None:
    def rec(n_sv: int, hard: int | None) -> EpisodeRecord:
        return EpisodeRecord(n_sv, "left", 1, "success", 10.0, 1.0, hard_braking=hard)

    settings = EvalSettings("p.pt", "sumo", 2, (2, 4), 0, False, "s.toml", method="m")
    a = EvalResult(Path("a"), settings, [rec(2, 0), rec(2, 2), rec(4, 9), rec(2, None)])
    b = EvalResult(Path("b"), settings, [rec(2, 4), rec(4, None)])
    assert mean_hard_braking([a, b], 2) == 2.5  # (1 + 4) / 2: seeds, not episodes, weigh
    assert mean_hard_braking([a, b], 4) == 9.0  # b measured nothing at N_sv = 4
    assert mean_hard_braking([a], 2) == 1.0
    assert mean_hard_braking([b], 4) is None and mean_hard_braking([], 2) is None
    assert mean_hard_braking([a, b], 3) is None  # nobody ran N_sv = 3
