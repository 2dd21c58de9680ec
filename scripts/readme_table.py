"""The README's headline results table, made from the report's ``reports/tables.csv``.

    .venv/bin/python scripts/readme_table.py                      # print the table
    .venv/bin/python scripts/readme_table.py --write README.md    # put it into the README
    .venv/bin/python scripts/readme_table.py --check README.md    # exit 1 if the README's differs

The table is the report's first one, condensed: success rate (%) per method and N_sv, trained
and tested on SUMO, the mean over training seeds (``tables.csv``'s ``mean`` column, as the
report prints it), the reference drivers below, and the paper's success at N_sv = 6
(highway-env). It sits in the README between the two marker lines below, so ``--write``
replaces it and nothing else, and ``tests/test_docs.py`` fails when it is not what this script
makes from the committed ``tables.csv`` (run ``--write`` after ``sumo-acl compare``).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from sumo_acl.evaluation.paper import method_name

ROOT = Path(__file__).resolve().parents[1]
TABLES = ROOT / "reports" / "tables.csv"
BEGIN = "<!-- results-table: made by scripts/readme_table.py from reports/tables.csv -->"
END = "<!-- /results-table -->"
DRIVER_PREFIX = "driver:"


def _name(method: str) -> str:
    if method.startswith(DRIVER_PREFIX):
        return f"*{method.removeprefix(DRIVER_PREFIX)}* driver (no training)"
    return method_name(method)


def make_table(tables: Path = TABLES, train: str = "sumo", test: str = "sumo") -> str:
    """The markdown table of success % per method and N_sv from a ``tables.csv``."""
    with open(tables, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["outcome"] == "success"]
    rows = [r for r in rows if (r["train_backend"], r["test_backend"]) == (train, test)]
    if not rows:
        raise ValueError(f"{tables}: no success rows trained on {train}, tested on {test}")
    n_svs = sorted({int(r["n_sv"]) for r in rows})
    methods = list(dict.fromkeys(r["method"] for r in rows))  # the report's order
    # Learned methods first, the reference drivers under them, as in the report.
    methods.sort(key=lambda m: m.startswith(DRIVER_PREFIX))
    cells = {(r["method"], int(r["n_sv"])): r for r in rows}
    last = n_svs[-1]
    header = ["method", *(f"N_sv={n}" for n in n_svs), f"paper, N_sv={last}"]
    lines = ["| " + " | ".join(header) + " |", "|---|" + "---:|" * (len(header) - 1)]
    for method in methods:
        row = [_name(method)]
        for n in n_svs:
            cell = cells.get((method, n))
            row.append("–" if cell is None else f"{100 * float(cell['mean']):.1f}")
        paper = cells.get((method, last), {}).get("paper_highway_env", "")
        row.append(f"*{100 * float(paper):g}*" if paper else "")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def readme_block(text: str) -> str:
    """The table between the README's marker lines."""
    try:
        start = text.index(BEGIN) + len(BEGIN)
        end = text.index(END, start)
    except ValueError:
        raise ValueError(f"no {BEGIN!r} ... {END!r} block") from None
    return text[start:end].strip("\n")


def with_table(text: str, table: str) -> str:
    """``text`` with the table between its marker lines replaced by ``table``."""
    start = text.index(BEGIN) + len(BEGIN)
    end = text.index(END, start)
    return text[:start] + "\n" + table + "\n" + text[end:]


def main(argv: list[str] | None = None) -> int:
    """Print, write or check the table; 1 when ``--check`` finds the README's out of date."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tables", type=Path, default=TABLES, help="the report's tables.csv")
    what = parser.add_mutually_exclusive_group()
    what.add_argument("--write", type=Path, metavar="README", help="put the table into it")
    what.add_argument("--check", type=Path, metavar="README", help="exit 1 if it differs")
    args = parser.parse_args(argv)
    table = make_table(args.tables)
    if args.write:
        args.write.write_text(with_table(args.write.read_text(), table))
    elif args.check:
        if readme_block(args.check.read_text()) != table:
            print(
                f"{args.check}: its results table is not the one made from {args.tables}; "
                f"run: .venv/bin/python scripts/readme_table.py --write {args.check}",
                file=sys.stderr,
            )
            return 1
    else:
        print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
