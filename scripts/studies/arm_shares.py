"""Where a curriculum sent the training episodes: the share of episodes per N_sv in windows.

    .venv/bin/python scripts/studies/arm_shares.py results/sumo/rd-acppo-exp/seed*/ --window 5000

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

from sumo_acl.train.records import metrics_path, read_metrics

ARMS = range(7)


def shares(n_sv: np.ndarray, window: int) -> dict[int, np.ndarray]:
    """Share (%) of the episodes per N_sv in each window of ``window`` episodes, by window."""
    out = {}
    for start in range(0, len(n_sv), window):
        counts = np.bincount(n_sv[start : start + window], minlength=len(ARMS))
        out[start] = 100.0 * counts / counts.sum()
    return out


def main() -> int:
    """Print the windows' shares (mean over runs) and each run's last probabilities."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders with a metrics.csv")
    parser.add_argument("--window", type=int, default=5000, help="episodes per window")
    args = parser.parse_args()
    if args.window < 1:
        print(f"--window {args.window}: must be >= 1", file=sys.stderr)
        return 2
    tables, last, lengths = [], [], []
    for run in args.runs:
        path = metrics_path(run)
        if path is None:
            print(f"{run}: no metrics.csv (not a sumo-acl train folder)", file=sys.stderr)
            return 2
        rows = read_metrics(path)
        if not rows:
            print(f"{path}: no episodes", file=sys.stderr)
            return 2
        tables.append(shares(np.array([int(r["n_sv"]) for r in rows]), args.window))
        lengths.append(len(rows))
        last.append([float(rows[-1][f"prob_{i}"]) for i in ARMS])
    starts = sorted(set.intersection(*(set(t) for t in tables)))
    shortest = min(lengths)
    print(f"share of episodes (%) per N_sv, mean of {len(tables)} run(s)")
    print(f"{'episodes':>13} " + " ".join(f"{n:>5}" for n in ARMS))
    for start in starts:
        mean = np.mean([t[start] for t in tables], axis=0)
        label = f"{start}-{min(start + args.window, shortest) - 1}"
        print(f"{label:>13} " + " ".join(f"{v:5.1f}" for v in mean))
    print("last sampling probabilities, N_sv = 0..6")
    for run, p in zip(args.runs, last, strict=True):
        print(f"{run}: " + " ".join(f"{v:.3f}" for v in p))
    return 0


if __name__ == "__main__":
    sys.exit(main())
