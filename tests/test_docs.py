"""The documentation: the site builds, its numbers come from generated files, its examples run.

* ``docs/`` builds with Sphinx, warnings as errors and every cross-reference checked;
* the README's results table is the one ``scripts/readme_table.py`` makes from the committed
  ``reports/tables.csv``, the report the Results page includes agrees with that file, and the
  committed generalization report is what ``sumo-acl compare`` makes of the committed
  evaluations in ``results/generalization``;
* every ``bash`` and ``python`` block of ``README.md`` and ``docs/**/*.md`` runs, file by file
  in a scratch copy of the repository, with the short budgets of the tables below. A block
  that cannot run there is marked ``<!-- docs-test: skip (why) -->`` on the line above it.
"""

from __future__ import annotations

import csv
import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import readme_table  # noqa: E402  (a script, not a package)

DOCS = ROOT / "docs"
THIS = Path(__file__).resolve()
README = ROOT / "README.md"
DOC_FILES = [README, *sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts)]
SKIP_MARK = re.compile(r"^<!-- docs-test: skip \((?P<why>[^)]+)\) -->$")
FENCE = re.compile(r"^```(?P<lang>bash|python)\s*$")

#: Bash blocks: (pattern, replacement, why), applied in order to each command line (continued
#: lines joined) before the budgets below. Explicit, so that what runs is what the page shows.
BASH_SUBSTITUTIONS = [
    (r"^bash scripts/setup\.sh && ", "", "CI runs scripts/setup.sh itself, on a fresh clone"),
    (r"\bbash (scripts/[\w/]+\.sh)", r"bash -n \1", "runs for hours: its syntax is checked"),
    (r"(sumo-acl sweep\b.*)", r"\1 --help", "trains for hours on Ray: the parser answers"),
    (r"tensorboard --logdir \S+", "tensorboard --version", "a server that runs until stopped"),
    (r"(\.venv/bin/python scripts/[\w/]+\.py).*", r"\1 --help", "benchmarks: minutes each"),
    (r"-m pytest -q tests/test_docs\.py", f"-m pytest -q --collect-only {THIS}", "this file"),
    (r"sphinx-build -W .*", "sphinx-build --version", "test_the_site_builds runs the build"),
    (r"--count 48\b", "--count 2", "a family of 2 instead of 48 junctions"),
    (r"--count 6\b", "--count 1", "a held-out family of 1 instead of 6"),
]
#: ``sumo-acl train --episodes N``: the N each page shows -> the N that runs here.
TRAIN_EPISODES = {"1000": "4", "8000": "2", "12000": "3", "20000": "2"}
#: Flags appended to each command (argparse takes the last of a repeated flag).
BUDGETS = {
    "sumo-acl train": "--no-progress",
    "sumo-acl evaluate": "--episodes 1 --n-sv 0 --no-progress",
    "sumo-acl reward-audit": "--episodes 1 --n-sv 0",
    "sumo-acl compare": "--no-trace",
}
#: Python blocks: (text, replacement): SB3's training budget and evaluation period.
PYTHON_SUBSTITUTIONS = [("250_000", "2_048"), ("eval_freq=10_000", "eval_freq=500")]
#: What a scratch copy of the repository holds (the package itself is found on PYTHONPATH).
COPIED = ("networks", "reports", "results", "scenarios", "scripts")


@dataclass(frozen=True)
class Block:
    path: Path
    line: int
    lang: str
    code: str
    skip: str | None

    def __str__(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def code_blocks(path: Path) -> list[Block]:
    """The bash and python blocks of a markdown file, with their skip marks."""
    lines = path.read_text().splitlines()
    out, i = [], 0
    while i < len(lines):
        fence = FENCE.match(lines[i])
        if not fence:
            i += 1
            continue
        end = next(j for j in range(i + 1, len(lines)) if lines[j].startswith("```"))
        before = lines[i - 1] if i else ""
        mark = SKIP_MARK.match(before)
        code = "\n".join(lines[i + 1 : end]) + "\n"
        out.append(Block(path, i + 1, fence["lang"], code, mark["why"] if mark else None))
        i = end + 1
    return out


def _joined(code: str) -> list[str]:
    return code.replace("\\\n", " ").splitlines()


def _split_comment(line: str) -> tuple[str, str]:
    match = re.search(r"\s#", line)
    return (line, "") if match is None else (line[: match.start()], line[match.start() :])


def budgeted(code: str) -> str:
    """A bash block as it runs here: the substitutions, then the budgets."""
    out = []
    for line in _joined(code):
        command, _ = _split_comment(line)
        if not command.strip():
            continue
        for pattern, replacement, _ in BASH_SUBSTITUTIONS:
            command = re.sub(pattern, replacement, command)
        if "sumo-acl train" in command:
            episodes = re.search(r"--episodes (\d+)", command)
            if episodes:
                assert episodes[1] in TRAIN_EPISODES, f"{line!r}: add it to TRAIN_EPISODES"
                command = command.replace(episodes[0], f"--episodes {TRAIN_EPISODES[episodes[1]]}")
            else:
                command += " --episodes 2"
            command = re.sub(r"--snapshot-every \d+", "--snapshot-every 2", command)
            if "--eval-episodes" not in command:
                command += " --eval-episodes 1"
        for what, flags in BUDGETS.items():
            if what in command and "--help" not in command:
                command += " " + flags
        out.append(" ".join(command.split()))
    return "\n".join(out) + "\n"


def outputs(code: str) -> list[str]:
    """The folders the block's commands say they write (``--out DIR``)."""
    return [m[1] for line in _joined(code) for m in re.finditer(r"--out (\S+)", line)]


def _sandbox(tmp: Path) -> tuple[Path, dict[str, str]]:
    for name in COPIED:
        shutil.copytree(ROOT / name, tmp / name, symlinks=True)
    # `.venv/bin/...` as the pages write it: the interpreter running these tests.
    (tmp / ".venv").symlink_to(Path(sys.prefix), target_is_directory=True)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["MPLBACKEND"] = "Agg"
    return tmp, env


RUNNABLE = [p for p in DOC_FILES if any(b.skip is None for b in code_blocks(p))]


@pytest.mark.slow
@pytest.mark.parametrize("page", RUNNABLE, ids=[str(p.relative_to(ROOT)) for p in RUNNABLE])
def test_every_example_of_the_page_runs(page: Path, tmp_path: Path) -> None:
    """Each block in order, in one scratch copy per page (a block may use an earlier's files)."""
    sandbox, env = _sandbox(tmp_path)
    for block in code_blocks(page):
        if block.skip is not None:
            continue
        if block.lang == "bash":
            command = ["bash", "-e", "-o", "pipefail", "-c", budgeted(block.code)]
        else:
            code = block.code
            for text, replacement in PYTHON_SUBSTITUTIONS:
                code = code.replace(text, replacement)
            script = sandbox / "example.py"
            script.write_text(code)
            command = [sys.executable, str(script)]
        done = subprocess.run(
            command, cwd=sandbox, env=env, capture_output=True, text=True, timeout=600
        )
        assert done.returncode == 0, f"{block} failed:\n{done.stdout[-2000:]}\n{done.stderr}"
        assert "Traceback" not in done.stderr, f"{block}:\n{done.stderr}"
        if block.lang == "bash":
            for folder in outputs(budgeted(block.code)):
                assert (sandbox / folder).exists(), f"{block}: wrote no {folder}"


def test_the_budgets_keep_every_command_and_shorten_the_long_ones() -> None:
    code = (
        ".venv/bin/sumo-acl train --method fixed-ppo --episodes 8000 \\\n"
        "    --out runs/x   # a comment\n"
        "bash scripts/setup.sh && .venv/bin/sumo-acl train\n"
        ".venv/bin/sumo-acl train --eval-episodes 0\n"
        ".venv/bin/sumo-acl evaluate --policy p.pt --episodes 200 --out runs/e\n"
        ".venv/bin/python scripts/bench_env.py --episodes 200   # --repeat 3\n"
    )
    assert budgeted(code).splitlines() == [
        ".venv/bin/sumo-acl train --method fixed-ppo --episodes 2 --out runs/x"
        " --eval-episodes 1 --no-progress",
        ".venv/bin/sumo-acl train --episodes 2 --eval-episodes 1 --no-progress",
        ".venv/bin/sumo-acl train --eval-episodes 0 --episodes 2 --no-progress",
        ".venv/bin/sumo-acl evaluate --policy p.pt --episodes 200 --out runs/e"
        " --episodes 1 --n-sv 0 --no-progress",
        ".venv/bin/python scripts/bench_env.py --help",
    ]
    assert outputs(code) == ["runs/x", "runs/e"]
    with pytest.raises(AssertionError, match="TRAIN_EPISODES"):
        budgeted(".venv/bin/sumo-acl train --episodes 777\n")


def test_skipped_blocks_are_few_and_say_why() -> None:
    blocks = [b for p in DOC_FILES for b in code_blocks(p)]
    skipped = [b for b in blocks if b.skip is not None]
    assert len(blocks) > 40 and len(skipped) <= 6, [str(b) for b in skipped]
    assert all(len(b.skip or "") > 10 for b in skipped)


def test_every_script_the_pages_name_exists() -> None:
    """A moved or removed script is caught here, in prose as in code."""
    named = {
        (p, m[0])
        for p in DOC_FILES
        for m in re.finditer(r"scripts/[\w/-]+\.(?:py|sh|toml)", p.read_text())
    }
    missing = sorted(f"{p.relative_to(ROOT)}: {s}" for p, s in named if not (ROOT / s).is_file())
    assert not missing


def test_every_dated_design_note_is_on_the_site() -> None:
    """A design note written into reports/ (YYYY-MM-DD-name.md) gets its page in docs/design/."""
    notes = sorted(p.name for p in (ROOT / "reports").glob("20[0-9][0-9]-*.md"))
    design = "".join(p.read_text() for p in (DOCS / "design").glob("*.md"))
    assert notes and [n for n in notes if f"reports/{n}" not in design] == []


def test_the_site_builds_without_a_warning(tmp_path: Path) -> None:
    out = tmp_path / "html"
    done = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "-n", "-E", "-q", "-b", "html", str(DOCS), str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "WARNING" not in done.stderr, done.stderr
    cli = (out / "cli.html").read_text()
    assert all(f in cli for f in ("--n-sv", "--snapshots", "reward-audit", "--ray-address"))
    # The MDP page's tables are the code's own descriptions of the scenario.
    assert "the share of the episode left" in (out / "mdp.html").read_text()
    assert "Observation Space" in (out / "api" / "envs.html").read_text()
    # The Results page is the report: a cell of its first table is there.
    exp6 = _report_success_table()["RD-ACPPO (Exp)"][6]
    assert exp6 in (out / "results.html").read_text()
    assert (out / "_images" / "episode.gif").is_file()


def test_readme_is_a_front_door() -> None:
    text = README.read_text()
    assert len(text.splitlines()) <= 150
    assert "bash scripts/setup.sh && .venv/bin/sumo-acl train\n" in text
    assert (
        ".venv/bin/ruff check . && .venv/bin/ruff format --check . && "
        ".venv/bin/python -m pytest -q\n"
    ) in text
    # Its links into the site and the repository lead somewhere.
    links = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", text)
    local = [link for link in links if "://" not in link]
    assert len(local) > 10 and all((ROOT / link).exists() for link in local), local


def test_readme_table_is_the_one_made_from_tables_csv() -> None:
    assert readme_table.readme_block(README.read_text()) == readme_table.make_table()
    assert readme_table.main(["--check", str(README)]) == 0


def test_a_changed_evaluation_makes_the_readme_check_fail(tmp_path: Path) -> None:
    with open(readme_table.TABLES, newline="") as f:
        rows = list(csv.DictReader(f))
    hit = next(
        r for r in rows
        if (r["train_backend"], r["test_backend"], r["method"], r["n_sv"], r["outcome"])
        == ("sumo", "sumo", "rd-acppo-exp", "6", "success")
    )  # fmt: skip
    hit["mean"] = str(float(hit["mean"]) - 0.1)
    changed = tmp_path / "tables.csv"
    with open(changed, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    table = readme_table.make_table(changed)
    exp = next(line for line in table.splitlines() if line.startswith("| RD-ACPPO (Exp) |"))
    assert exp.split(" | ")[7] == f"{100 * float(hit['mean']):.1f}"
    assert readme_table.main(["--check", str(README), "--tables", str(changed)]) == 1
    # --write puts the new table in and leaves the rest of the file as it was.
    readme = tmp_path / "README.md"
    readme.write_text(README.read_text())
    assert readme_table.main(["--write", str(readme), "--tables", str(changed)]) == 0
    assert readme_table.readme_block(readme.read_text()) == table
    assert readme.read_text().replace(table, "") == README.read_text().replace(
        readme_table.make_table(), ""
    )


def _section_table(text: str, heading: str) -> list[list[str]]:
    section = text.split(f"\n## {heading}", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("|")]
    return [[c.strip() for c in line.strip("|").split("|")] for line in rows if "---" not in line]


def _report_success_table() -> dict[str, dict[int, str]]:
    """The report's first table: method name -> N_sv -> its cell."""
    text = (ROOT / "reports" / "report.md").read_text()
    header, *rows = _section_table(text, "Success rate (%), trained on SUMO, tested on SUMO")
    n_svs = [int(h.removeprefix("N_sv=")) for h in header[1:]]
    table = {}
    for row in rows:
        if row[0].startswith("*") and row[0].endswith("*"):
            continue  # the paper's row
        name = re.sub(r" \((\d+ seeds?|no training)\)$", "", row[0])
        table[name.replace(" (reference)", " (no training)")] = dict(
            zip(n_svs, row[1:], strict=True)
        )
    return table


def test_the_included_report_agrees_with_its_tables_csv() -> None:
    """The Results page (the report) and the README's table (tables.csv) are one build."""
    report = _report_success_table()
    for line in readme_table.make_table().splitlines()[2:]:
        name, *cells, _paper = [c.strip() for c in line.strip("|").split("|")]
        assert [report[name][n].split(" [")[0] for n in range(7)] == cells, name


def _generalization(text: str) -> dict[tuple[str, str, str], str]:
    """The generalization table as (policy, network, traffic) -> cell, whatever the track."""
    track = re.search(r"Track: \*\*(\w+) traffic\*\*", text)
    default = track[1] if track else "fixed"  # reports older than the tracks were fixed
    header, *rows = _section_table(text, "Generalization: other networks")
    cells = {}
    for row in rows:
        for column, cell in zip(header[1:], row[1:], strict=True):
            other = re.fullmatch(r"(.*), (\w+) traffic", column)
            network, traffic = (other[1], other[2]) if other else (column, default)
            cells[(row[0], network, traffic)] = cell
    return cells


@pytest.mark.slow
def test_the_generalization_report_is_what_its_evaluations_make(tmp_path: Path) -> None:
    """Rebuilt from results/generalization/, the committed report's table is the same."""
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    done = subprocess.run(
        [sys.executable, "-c", code, "compare", "results/generalization", "--out",
         str(tmp_path), "--no-trace", "--track", "fixed"],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    committed = _generalization((ROOT / "reports" / "generalization" / "report.md").read_text())
    rebuilt = _generalization((tmp_path / "report.md").read_text())
    assert len(committed) > 50 and rebuilt == committed


@pytest.mark.slow
@pytest.mark.parametrize(
    "report", ["reports/report.md", "reports/fixed/report.md", "reports/steady-next/report.md"]
)
def test_each_track_s_report_is_what_its_committed_files_make(report: str, tmp_path: Path) -> None:
    """The report's own "Built by" command, run again on the committed files (into a scratch
    folder, without the trajectory figure), makes the same tables.csv: a committed evaluation
    changed without the report rebuilt fails here."""
    import shlex

    text = (ROOT / report).read_text()
    built_by = re.search(r"Built by:\n\n```bash\n(sumo-acl compare [^\n]+)\n```", text)
    assert built_by is not None, f"{report} names no command"
    argv = shlex.split(built_by[1])[1:]
    out = argv.index("--out")
    argv[out + 1] = str(tmp_path)
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    done = subprocess.run(
        [sys.executable, "-c", code, *argv, "--no-trace"], cwd=ROOT, capture_output=True,
        text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    committed = (ROOT / report).parent / "tables.csv"
    assert (tmp_path / "tables.csv").read_text() == committed.read_text()
