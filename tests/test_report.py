"""``sumo-acl compare`` on a tiny fixture: 2 methods x 2 seeds trained briefly, then evaluated."""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from tracks import FIXED_TOML, load_fixed

from sumo_acl.cli import main
from sumo_acl.evaluation import trace
from sumo_acl.train import TrainConfig, Trainer

METHODS = ("rd-acppo-exp", "fixed-ppo")
SEEDS = (0, 1)
N_SV = "0,3"


@pytest.fixture(scope="module")
def fixture_dirs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """results/sumo/METHOD/seedS training runs and evals/BACKEND/METHOD/seedS evaluations."""
    root = tmp_path_factory.mktemp("fixture")
    base = load_fixed()
    scenario = dataclasses.replace(
        base, ppo=dataclasses.replace(base.ppo, rollout_steps=64, minibatch_size=32, epochs=1)
    )
    for method in METHODS:
        for seed in SEEDS:
            run = root / "results" / "sumo" / method / f"seed{seed}"
            Trainer(
                TrainConfig(method, episodes=12, seed=seed), scenario, run, progress=False
            ).run()
            for backend in ("sumo", "highway") if (method, seed) == (METHODS[0], 0) else ("sumo",):
                out = root / "evals" / backend / method / f"seed{seed}"
                argv = ["evaluate", "--policy", str(run / "policy.pt"), "--backend", backend]
                argv += ["--episodes", "2", "--n-sv", N_SV, "--out", str(out), "--no-progress"]
                argv += ["--scenario", str(FIXED_TOML)]
                assert main(argv) == 0
    return root / "results", root / "evals"


@pytest.fixture(scope="module")
def report(fixture_dirs: tuple[Path, Path], tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("report")
    timings = out.parent / "timings.txt"
    timings.write_text("training: 12 s\n")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(trace, "MAX_TRIES", 2)  # an untrained policy: do not hunt long for a success
        argv = ["compare", *map(str, fixture_dirs), "--out", str(out), "--timings", str(timings),
                "--scenario", str(FIXED_TOML)]  # fmt: skip
        assert main(argv) == 0
    return out


def table_after(text: str, heading: str) -> list[list[str]]:
    """The markdown table that follows a heading, as rows of cells (the rule line dropped)."""
    block = text.split(heading, 1)[1].split("\n## ", 1)[0]
    lines = [ln for ln in block.splitlines() if ln.startswith("|")]
    return [[c.strip() for c in ln.strip("|").split("|")] for ln in lines if "---" not in ln]


def test_paper_tables_have_methods_seeds_and_the_papers_numbers(report: Path) -> None:
    text = (report / "report.md").read_text()
    success = table_after(text, "## Success rate (%), trained on SUMO, tested on SUMO")
    assert success[0] == ["method", "N_sv=0", "N_sv=3"]
    assert [row[0] for row in success[1:]] == [
        "Fixed PPO (2 seeds)", "*Fixed PPO, paper*", "RD-ACPPO (Exp) (2 seeds)",
        "*RD-ACPPO (Exp), paper*",
    ]  # fmt: skip
    assert success[2][1:] == ["*77.5*", "*75.5*"]
    assert success[4][1:] == ["*100*", "*86.5*"]
    collision = table_after(
        text, "## Collision / time-out rate (%), trained on SUMO, tested on SUMO"
    )
    assert collision[2][1:] == ["*0 / 22.5*", "*24.5 / 0*"]
    assert all(" / " in c for row in collision[1:] for c in row[1:])
    matrix = table_after(text, "## Cross-backend matrix")
    assert matrix[0] == ["policy", "tested on SUMO", "tested on highway-env",
                         "highway-env minus SUMO, points, paired by training seed"]  # fmt: skip
    exp = next(row for row in matrix if row[0] == "RD-ACPPO (Exp), trained on SUMO")
    assert "(2 seeds, N_sv 0-3, 2 ep. each)" in exp[1] and "(1 seed," in exp[2]
    assert exp[3].endswith("(1 seed)")  # only seed 0 was tested on highway-env
    safety = table_after(text, "## Surrogate safety measures")
    assert len(safety) == 3 and safety[0] == ["method", "N_sv=0", "N_sv=3"]
    assert safety[1][1] == "0 / 0 (– / –)"  # no SV, no encounter
    assert "- training: 12 s" in text and "Machine: " in text


def test_tables_csv_has_every_cell_with_both_intervals(report: Path) -> None:
    with open(report / "tables.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    # (sumo, sumo) x 2 methods + (sumo, highway) x 1 method; 2 N_sv; 4 outcomes.
    assert len(rows) == (2 + 1) * 2 * 4
    main_rows = [r for r in rows if (r["train_backend"], r["test_backend"]) == ("sumo", "sumo")]
    assert all(r["seeds"] == "2" and r["pooled_n"] == "4" for r in main_rows)
    for r in main_rows:
        assert float(r["t_low"]) <= float(r["mean"]) <= float(r["t_high"])
        assert float(r["wilson_low"]) <= float(r["pooled"]) <= float(r["wilson_high"])
    fixed0 = next(r for r in main_rows if (r["method"], r["n_sv"], r["outcome"]) ==
                  ("fixed-ppo", "0", "timeout"))  # fmt: skip
    assert float(fixed0["paper_highway_env"]) == pytest.approx(0.225)


@pytest.mark.parametrize(
    ("name", "size"),
    [
        ("fig2_rewards_sumo.png", (800, 450)),
        ("fig3_probs_exp_sumo.png", (800, 450)),
        ("fig5_left_turn.png", (700, 700)),
    ],
)
def test_figures_are_images_of_the_expected_size(report: Path, name: str, size: tuple) -> None:
    with Image.open(report / name) as img:
        assert img.format == "PNG" and img.size == size
        pixels = np.asarray(img.convert("RGB"))
    assert pixels.std() > 5  # something is drawn
    assert f"]({name})" in (report / "report.md").read_text()


def test_no_equal_init_runs_no_fig4(report: Path) -> None:
    assert not list(report.glob("fig4_*"))


def test_animation_is_a_gif_of_the_episode(report: Path) -> None:
    with Image.open(report / "episode.gif") as gif:
        assert gif.format == "GIF" and gif.size == (480, 480)
        assert gif.n_frames >= 2


def test_compare_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", str(tmp_path / "nope"), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err == f"sumo-acl: error: {tmp_path / 'nope'}: no such folder\n"
    (tmp_path / "empty").mkdir()
    assert main(["compare", str(tmp_path / "empty"), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sumo-acl: error: no evaluation") and err.count("\n") == 1


def test_the_report_says_what_is_reproducible(report: Path) -> None:
    text = (report / "report.md").read_text()
    section = text.split("## Reproducibility")[1].split("\n## ")[0]
    assert "bit for bit on one machine and software stack" in section
    assert "scripts/reproducibility.py" in section and "spread over seeds" in section


def test_a_gzipped_metrics_file_is_read_as_the_plain_one(
    fixture_dirs: tuple[Path, Path], tmp_path: Path
) -> None:
    import gzip
    import shutil

    from sumo_acl.evaluation.report import discover
    from sumo_acl.train.records import metrics_path, read_metrics

    plain = fixture_dirs[0] / "sumo" / METHODS[0] / "seed0"
    kept = tmp_path / "sumo" / METHODS[0] / "seed0"  # as results/ keeps a finished run
    kept.mkdir(parents=True)
    shutil.copy(plain / "policy.pt", kept)
    with open(plain / "metrics.csv", "rb") as f, gzip.open(kept / "metrics.csv.gz", "wb") as g:
        g.write(f.read())
    assert metrics_path(kept) == kept / "metrics.csv.gz"
    assert metrics_path(plain) == plain / "metrics.csv"
    assert metrics_path(tmp_path) is None
    rows = read_metrics(kept / "metrics.csv.gz")
    assert rows == read_metrics(plain / "metrics.csv") and len(rows) == 12
    _, runs = discover([tmp_path])
    (run,) = runs
    _, (ref, *_) = discover([plain])
    assert (run.method, run.seed, run.backend) == (METHODS[0], 0, "sumo")
    np.testing.assert_array_equal(run.returns, ref.returns)
    np.testing.assert_array_equal(run.probs, ref.probs)
    shutil.copy(plain / "metrics.csv", kept)  # both: one run, read from the plain file
    assert len(discover([tmp_path])[1]) == 1


def _eval(backend: str, train_seed: int | None, outcomes: str) -> object:
    """An evaluation on ``backend`` of training seed ``train_seed``: one episode per outcome
    letter (s success, c collision)."""
    from sumo_acl.evaluation.cells import EvalResult
    from sumo_acl.evaluation.episodes import EpisodeRecord
    from sumo_acl.evaluation.output import EvalSettings

    settings = EvalSettings(
        "p.pt", backend, len(outcomes), (3,), 0, False, "s.toml", method="rd-acppo-exp",
        train_seed=train_seed, train_backend="sumo",
    )  # fmt: skip
    records = [
        EpisodeRecord(3, "left", i, "success" if o == "s" else "collision", 10.0, 0.0)
        for i, o in enumerate(outcomes)
    ]
    return EvalResult(Path("."), settings, records)


def test_the_backend_shift_pairs_each_training_seed_with_itself() -> None:
    from sumo_acl.evaluation.report import backend_shift, cross_backend_table

    # Seed 0: 100% -> 50%; seed 1: 50% -> 50%; seed 2 was tested on SUMO only and drops out.
    sumo = [_eval("sumo", 0, "ss"), _eval("sumo", 1, "sc"), _eval("sumo", 2, "cc")]
    highway = [_eval("highway", 1, "cs"), _eval("highway", 0, "sc")]
    # Paired: (-50 + 0) / 2 = -25, t-interval -25 -+ 12.706 * 35.355 / sqrt(2) = -+ 317.6;
    # unpaired means would give 50 - 200/3 = -16.7.
    assert backend_shift(sumo, highway) == "-25.0 [-342.6, +292.6] (2 seeds)"
    assert backend_shift(highway, sumo) == "+25.0 [-292.6, +342.6] (2 seeds)"
    assert backend_shift(sumo[2:], highway) == "–"
    assert backend_shift(sumo[:1], highway) == "-50.0 (1 seed)"
    matrix = cross_backend_table([*sumo, *highway])
    header, _, row = matrix.splitlines()
    assert header.endswith("| highway-env minus SUMO, points, paired by training seed |")
    assert row.endswith("| -25.0 [-342.6, +292.6] (2 seeds) |")


def test_the_steady_track_s_report(fixture_dirs: tuple[Path, Path], tmp_path: Path) -> None:
    """--track steady: the evaluations in steady traffic make the tables (with the steady
    track's targets), the fixed-traffic ones go to the generalization table."""
    results, evals = fixture_dirs
    policy = results / "sumo" / METHODS[0] / "seed0" / "policy.pt"
    steady = tmp_path / "steady"
    for who, out in ((["--policy", str(policy)], steady / "p"),
                     (["--driver", "gap-steady"], steady / "drivers" / "gap-steady")):  # fmt: skip
        argv = ["evaluate", *who, "--traffic", "steady", "--episodes", "2", "--n-sv", "0-6",
                "--scenario", str(FIXED_TOML), "--no-ssm", "--no-progress"]  # fmt: skip
        argv += ["--out", str(out)]
        assert main(argv) == 0
    out = tmp_path / "rep"
    argv = ["compare", str(steady), str(evals), "--no-trace", "--track", "steady", "--out",
            str(out)]  # fmt: skip
    assert main(argv) == 0
    text = (out / "report.md").read_text()
    assert "Track: **steady traffic** (N_sv SVs present all episode" in text
    assert "The steady track's targets for RD-ACPPO (Exp)" in text
    rows = table_after(text, "## Success rate (%), trained on SUMO, tested on SUMO")
    names = [r[0] for r in rows[1:]]
    assert names[0].startswith("RD-ACPPO (Exp) (1 seed")
    assert names[-1] == "*gap-steady* driver (reference) (no training)"
    general = table_after(text, "## Generalization: other networks")
    assert general[0][1:] == ["scenario's network", "scenario's network, fixed traffic"]


def test_arm_shares_of_the_first_episodes_beside_fig3() -> None:
    import numpy as np

    from sumo_acl.evaluation.report import RunResult, arm_shares_table

    def run(arms: list[int]) -> RunResult:
        n = len(arms)
        return RunResult(Path("r"), "rd-acppo-exp", 0, "sumo", np.zeros(n), np.zeros((n, 7)),
                         1.0, None, np.array(arms))  # fmt: skip

    a = run([0] * 6 + [6] * 4)  # first 5: all N_sv = 0
    b = run([1] * 3 + [3] * 2 + [5] * 5)  # first 5: 60% N_sv = 1, 40% N_sv = 3
    table = arm_shares_table([a, b, run([0, 0])], first=5).splitlines()  # type: ignore[union-attr]
    assert table[0] == (
        "| N_sv=0 | N_sv=1 | N_sv=2 | N_sv=3 | N_sv=4 | N_sv=5 | N_sv=6 | N_sv 0-2 | seeds |"
    )
    assert table[2] == "| 50.0 | 30.0 | 0.0 | 20.0 | 0.0 | 0.0 | 0.0 | 80.0 | 2 |"
    assert arm_shares_table([run([0, 0])], first=5) is None  # too short a run: no row
