"""The steady track's tests beside the sweep's: the reference drivers, and the SUMO-trained
policies in fixed traffic.

    .venv/bin/python scripts/steady_evals.py [--results results/steady] [--jobs 2]

Into ``RESULTS/eval/drivers/BACKEND/DRIVER/``: the four reference drivers on both backends in
steady traffic; into ``RESULTS/eval-fixed-traffic/sumo/sumo/METHOD/seedS/``: every SUMO-trained
run of ``RESULTS/sumo/`` in fixed traffic (the report's generalization table). 200 test
episodes per N_sv = 0..6, evaluation seed 0, as the sweep's; ``--jobs`` evaluations at a time.
Appends the two wall times to ``RESULTS/timings.txt``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from sumo_acl.drivers import DRIVERS

BACKENDS = ("sumo", "highway")


def _evaluate(args: list[str]) -> None:
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    subprocess.run(
        [sys.executable, "-c", code, "evaluate", "--episodes", "200", "--seed", "0",
         "--no-progress", *args],
        check=True, stdout=subprocess.DEVNULL,
    )  # fmt: skip


def _run_all(commands: list[list[str]], jobs: int) -> float:
    start = time.perf_counter()
    with ThreadPoolExecutor(jobs) as pool:
        list(pool.map(_evaluate, commands))
    return time.perf_counter() - start


def main() -> None:
    """Run both sets and record their times."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=Path("results/steady"))
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    drivers = [
        ["--driver", d, "--backend", b, "--out", str(args.results / "eval/drivers" / b / d)]
        for b in BACKENDS
        for d in DRIVERS
    ]
    runs = sorted(p.parent for p in (args.results / "sumo").glob("*/seed*/policy.pt"))
    fixed = [
        ["--policy", str(run / "policy.pt"), "--traffic", "fixed", "--out",
         str(args.results / "eval-fixed-traffic/sumo/sumo" / run.parent.name / run.name)]
        for run in runs
    ]  # fmt: skip
    t_drivers = _run_all(drivers, args.jobs)
    t_fixed = _run_all(fixed, args.jobs)
    lines = [
        f"steady reference drivers ({len(DRIVERS)} drivers x {len(BACKENDS)} backends, 1400 "
        f"episodes each, {args.jobs} at a time): {t_drivers:.0f} s",
        f"steady-trained SUMO policies tested in fixed traffic ({len(fixed)} evaluations, "
        f"{args.jobs} at a time): {t_fixed:.0f} s",
    ]
    with (args.results / "timings.txt").open("a") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
