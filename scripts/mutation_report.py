"""Write reports/mutation.md from a finished `mutmut run` (see scripts/mutation.sh).

Reads mutmut's per-file results (mutants/**/*.py.meta), shows each surviving mutant's diff with
`mutmut show`, and matches it against scripts/mutation_equivalent.toml (module, the line before
and after, the reason it cannot be told apart by any test). Exit 1 if a module is below the
target share of killed mutants or a survivor is unexplained.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
from collections import Counter
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
EQUIVALENT_FILE = ROOT / "scripts" / "mutation_equivalent.toml"
#: The modules the target applies to, as the issue names them: a package or a file.
GROUPS = (
    "sumo_acl/curriculum/",
    "sumo_acl/ppo/",
    "sumo_acl/envs/reward.py",
    "sumo_acl/envs/observation.py",
    "sumo_acl/evaluation/stats.py",
    "sumo_acl/evaluation/cells.py",
)
TARGET = 0.90
KILLED = {1, 3}
TIMEOUT = {24, -24, 36, 152, 255}
SURVIVED = {0}
NO_TESTS = {5, 33}


def status(code: int | None) -> str:
    """mutmut's exit code of a mutant's test run, as a status."""
    if code in KILLED:
        return "killed"
    if code in TIMEOUT:
        return "timeout"
    if code in SURVIVED:
        return "survived"
    if code in NO_TESTS:
        return "no tests"
    return "not checked" if code is None else "suspicious"


def read_results() -> dict[str, dict[str, str]]:
    """File (relative to the repository) -> mutant name -> status."""
    out: dict[str, dict[str, str]] = {}
    for meta in sorted((ROOT / "mutants").rglob("*.py.meta")):
        source = meta.relative_to(ROOT / "mutants").as_posix().removesuffix(".meta")
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        out[source] = {name: status(code) for name, code in codes.items()}
    if not out:
        sys.exit("mutation_report: no mutmut results under mutants/; run scripts/mutation.sh")
    return out


def diff_of(name: str) -> tuple[str, str]:
    """The mutated line before and after (joined, stripped), from `mutmut show`."""
    text = subprocess.run(
        [str(ROOT / ".venv" / "bin" / "mutmut"), "show", name],
        cwd=ROOT, capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    lines = text.splitlines()
    before = " ".join(ln[1:].strip() for ln in lines if ln.startswith("-") and ln[:3] != "---")
    after = " ".join(ln[1:].strip() for ln in lines if ln.startswith("+") and ln[:3] != "+++")
    return before, after


def load_equivalents() -> list[dict[str, str]]:
    """The explained survivors: module, before, after, reason."""
    with open(EQUIVALENT_FILE, "rb") as f:
        return list(tomllib.load(f).get("equivalent", []))


def group_of(source: str) -> str:
    """The issue's module that a file belongs to."""
    return next((g for g in GROUPS if source == g or source.startswith(g)), source)


def _norm(text: str) -> str:
    return " ".join(text.split())


def main() -> int:
    """Build the report; returns the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "mutation.md")
    parser.add_argument("--seconds", type=float, default=None, help="wall time of the run")
    args = parser.parse_args()
    results = read_results()
    equivalents = load_equivalents()
    used: set[int] = set()
    survivors: list[tuple[str, str, str, str, str | None]] = []
    for source, mutants in results.items():
        for name, st in mutants.items():
            if st in ("killed", "timeout"):
                continue
            before, after = diff_of(name)
            reason = None
            for i, e in enumerate(equivalents):
                if (e["module"], _norm(e["before"]), _norm(e["after"])) == (
                    source, _norm(before), _norm(after),
                ):  # fmt: skip
                    reason, _ = e["reason"], used.add(i)
                    break
            survivors.append((source, name, before, after, reason))

    by_group: dict[str, Counter[str]] = {}
    for source, mutants in results.items():
        counts = by_group.setdefault(group_of(source), Counter())
        counts.update(mutants.values())
    explained = Counter(group_of(s) for s, *_, r in survivors if r is not None)
    failed = False
    md = ["# Mutation testing", ""]
    md += [
        "Made by `bash scripts/mutation.sh` (mutmut "
        f"{_mutmut_version()}, the modules and tests in `[tool.mutmut]` of `pyproject.toml`) on "
        f"an {platform.machine()} machine with {os.cpu_count()} cores (Python "
        f"{platform.python_version()})"
        + (f" in {args.seconds / 60:.1f} min." if args.seconds is not None else "."),
        "",
        "Killed: some test failed (or timed out) with the mutant in place. Equivalent: a "
        "survivor that no test can tell apart, with the reason below. Target: at least "
        f"{TARGET:.0%} of each module's mutants killed, no unexplained survivor.",
        "",
        "| module | mutants | killed | survived, equivalent | survived, unexplained "
        "| no tests | killed % |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for g in GROUPS:
        c = by_group.get(g, Counter())
        total = sum(c.values())
        killed = c["killed"] + c["timeout"]
        eq = explained[g]
        unexplained = c["survived"] + c["no tests"] + c["suspicious"] + c["not checked"] - eq
        share = killed / total if total else 0.0
        failed |= share < TARGET or unexplained > 0 or total == 0
        md.append(
            f"| `{g}` | {total} | {killed} | {eq} | {unexplained} | {c['no tests']} "
            f"| {100 * share:.1f} |"
        )
    md += ["", "## Survivors", ""]
    if not survivors:
        md.append("None.")
    for source, name, before, after, reason in survivors:
        md += [
            f"- `{name}` (`{source}`): `{before}` → `{after or '(line removed)'}`",
            f"  - {'equivalent: ' + reason if reason else '**unexplained**'}",
        ]
    stale = [e for i, e in enumerate(equivalents) if i not in used]
    if stale:
        md += ["", "Entries of `scripts/mutation_equivalent.toml` no mutant matched (stale):", ""]
        md += [f"- `{e['module']}`: `{e['before']}` → `{e['after']}`" for e in stale]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(f".{args.out.name}.tmp")
    tmp.write_text("\n".join(md) + "\n")
    os.replace(tmp, args.out)
    print("\n".join(md[8 : 10 + len(GROUPS)]))
    print(f"wrote {args.out}" + ("; below target or unexplained survivors" if failed else ""))
    return 1 if failed else 0


def _mutmut_version() -> str:
    from importlib.metadata import version

    return version("mutmut")


if __name__ == "__main__":
    sys.exit(main())
