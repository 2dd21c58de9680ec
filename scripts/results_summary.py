"""Summarise committed training runs: one markdown row per run, from its metrics.csv.

    .venv/bin/python scripts/results_summary.py [results/sumo]

Columns: method, seed, episodes, env steps, training wall-clock (the run's own clock, so a
resumed run counts only the time it trained), success rate of the last 500 training episodes,
and the curriculum's final arm probabilities.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sumo_acl.curriculum import METHODS
from sumo_acl.train.records import metrics_path, read_metrics

TAIL = 500


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", type=Path, default=Path("results/sumo"))
    args = parser.parse_args()
    print("| method | seed | episodes | env steps | wall-clock | success, last 500 | "
          "final p(N_sv = 0..6) |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|---|")
    for method in METHODS:
        runs = sorted(
            (args.folder / method).glob("seed*"), key=lambda p: int(p.name.removeprefix("seed"))
        )
        for run in runs:
            metrics = metrics_path(run)
            if metrics is None:
                print(f"{run}: no metrics.csv(.gz) (not a sumo-acl train folder)", file=sys.stderr)
                sys.exit(2)
            rows = read_metrics(metrics)
            last = rows[-1]
            tail = rows[-TAIL:]
            success = sum(r["outcome"] == "success" for r in tail) / len(tail)
            probs = " ".join(f"{float(last[f'prob_{i}']):.2f}" for i in range(7))
            minutes, seconds = divmod(float(last["wall_s"]), 60)
            seed = run.name.removeprefix("seed")
            wall = f"{int(minutes)} min {seconds:.0f} s"
            cells = [method, seed, len(rows), last["step"], wall, f"{100 * success:.1f}%", probs]
            print("| " + " | ".join(str(c) for c in cells) + " |")


if __name__ == "__main__":
    main()
