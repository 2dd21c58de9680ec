"""Where a curriculum sent the training episodes: the share of episodes per N_sv in windows.

    .venv/bin/python scripts/arm_shares.py results/sumo/rd-acppo-exp/seed*/ --window 5000

Reads each run folder's metrics.csv and prints, per window of episodes, the share (%) of its
episodes at N_sv = 0..6 (mean over the runs given), then the last logged sampling
probabilities of each run. A bandit that stalls on easy arms shows as the N_sv = 0 share
growing window after window.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ARMS = range(7)


def shares(metrics: pd.DataFrame, window: int) -> pd.DataFrame:
    """Share (%) of the episodes per N_sv in each window of ``window`` episodes."""
    bins = metrics["episode"] // window
    counts = pd.crosstab(bins, metrics["n_sv"]).reindex(columns=list(ARMS), fill_value=0)
    table = 100.0 * counts.div(counts.sum(axis=1), axis=0)
    table.index = [f"{b * window}-{(b + 1) * window - 1}" for b in table.index]
    return table


def main() -> int:
    """Print the windows' shares (mean over runs) and each run's last probabilities."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders with a metrics.csv")
    parser.add_argument("--window", type=int, default=5000, help="episodes per window")
    args = parser.parse_args()
    if args.window < 1:
        print(f"--window {args.window}: must be >= 1", file=sys.stderr)
        return 2
    tables, last = [], []
    for run in args.runs:
        path = run / "metrics.csv"
        if not path.is_file():
            print(
                f"{run}: no metrics.csv (a run folder written by sumo-acl train)", file=sys.stderr
            )
            return 2
        metrics = pd.read_csv(path)
        tables.append(shares(metrics, args.window))
        last.append(metrics[[f"prob_{i}" for i in ARMS]].iloc[-1].to_numpy())
    mean = sum(tables[1:], tables[0]) / len(tables)
    print(f"share of episodes (%) per N_sv, mean of {len(tables)} run(s)")
    print(mean.round(1).to_string())
    print("last sampling probabilities, N_sv = 0..6")
    for run, p in zip(args.runs, last, strict=True):
        print(f"{run}: " + " ".join(f"{v:.3f}" for v in np.asarray(p, dtype=float)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
