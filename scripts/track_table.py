"""Success % per N_sv of a method's seeds and the reference drivers, from evaluation folders.

    .venv/bin/python scripts/track_table.py runs/test2

Reads ROOT/TRAFFIC/rd-acppo-exp/seed*/summary.csv and ROOT/TRAFFIC/DRIVER/summary.csv (as
written by ``sumo-acl evaluate --traffic TRAFFIC --out ...``) for TRAFFIC = steady, fixed, and
prints per row the success % at N_sv = 0..6, its mean, the highest collision % at any N_sv and
the mean SVs made to brake hard per episode; for the seeds also their mean, N_sv by N_sv.
"""

from __future__ import annotations

import argparse
import csv
import statistics
from pathlib import Path

DRIVERS = ("keep", "faster", "gap", "gap-steady")


def load(folder: Path) -> tuple[list[float], list[float], list[float]]:
    """Success %, collision % and hard-braking SVs per episode at each N_sv."""
    with (folder / "summary.csv").open() as f:
        rows = list(csv.DictReader(f))
    hard = [float(r["hard_brakes"]) if r.get("hard_brakes") else float("nan") for r in rows]
    return ([100 * float(r["success"]) for r in rows],
            [100 * float(r["collision"]) for r in rows], hard)  # fmt: skip


def line(name: str, success: list[float], collision: list[float], hard: list[float]) -> str:
    """One printed row."""
    cells = " ".join(f"{x:5.1f}" for x in success)
    return (f"{name:<22}{cells} {statistics.mean(success):5.1f} {max(collision):9.1f} "
            f"{statistics.mean(hard):8.2f}")  # fmt: skip


def main() -> None:
    """Print one table per traffic mode found under ROOT."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", type=Path)
    parser.add_argument("--method", default="rd-acppo-exp")
    args = parser.parse_args()
    for traffic in ("steady", "fixed"):
        if not (args.root / traffic).is_dir():
            continue
        print(f"\n{traffic} traffic ({args.root / traffic})")
        print(f"{'policy':<22}" + " ".join(f"{n:>5}" for n in range(7))
              + "  mean  max coll.  hard br.")  # fmt: skip
        seeds = sorted((args.root / traffic / args.method).glob("seed*"))
        runs = [load(s) for s in seeds if (s / "summary.csv").is_file()]
        for folder, run in zip(seeds, runs, strict=True):
            print(line(f"{args.method} {folder.name}", *run))
        if runs:
            mean = [[statistics.mean(v) for v in zip(*[r[k] for r in runs], strict=True)]
                    for k in range(3)]  # fmt: skip
            print(line(f"{args.method} mean", *mean))
        for driver in DRIVERS:
            folder = args.root / traffic / driver
            if (folder / "summary.csv").is_file():
                print(line(driver, *load(folder)))


if __name__ == "__main__":
    main()
