"""A sweep plan's wall time on local Ray with 1 and with 2 (or more) workers, back to back.

    .venv/bin/python scripts/bench_sweep_workers.py [--config scripts/sweep_steady.toml]
        [--episodes 1500] [--eval-episodes 20] [--seeds 0 1] [--methods rd-acppo-exp random-cppo]
        [--workers 1 2]

The plan is the sweep file's, cut to a few runs of ``--episodes`` episodes (on its training
backends, SUMO only by default) and evaluations of ``--eval-episodes`` per N_sv, so that it runs
in minutes; each worker count runs it whole, into its own temporary folder, and the results
must be the same (the same metrics and evaluation files). Prints each count's wall time and the
speed-up against one worker. Compare ratios within one run: the machine's speed drifts.
"""

from __future__ import annotations

import argparse
import dataclasses
import filecmp
import os
import tempfile
import time
from pathlib import Path

from sumo_acl.sweep.config import load_sweep
from sumo_acl.sweep.driver import import_ray, run_sweep
from sumo_acl.sweep.plan import plan
from sumo_acl.train.records import COLUMNS, WALL_COLUMNS, read_metrics

ROOT = Path(__file__).resolve().parent.parent


def same_results(a: Path, b: Path) -> bool:
    """Whether two sweep folders hold the same runs (metrics but wall times) and evaluations."""
    for metrics in sorted(a.rglob("metrics.csv")):
        other = b / metrics.relative_to(a)
        keep = [c for c in COLUMNS if c not in WALL_COLUMNS]
        rows_a, rows_b = read_metrics(metrics), read_metrics(other)
        if [[r[c] for c in keep] for r in rows_a] != [[r[c] for c in keep] for r in rows_b]:
            return False
    for episodes in sorted(a.rglob("episodes.csv")):
        if not filecmp.cmp(episodes, b / episodes.relative_to(a), shallow=False):
            return False
    return True


def main() -> int:
    """Run the cut plan with each worker count and print the wall times."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=ROOT / "scripts" / "sweep_steady.toml")
    parser.add_argument("--episodes", type=int, default=1500, help="training episodes per run")
    parser.add_argument("--eval-episodes", type=int, default=20, help="test episodes per N_sv")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--methods", nargs="+", default=["rd-acppo-exp", "random-cppo"])
    parser.add_argument("--backends", nargs="+", default=["sumo"], help="training backends")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    ray = import_ray()
    base = load_sweep(args.config)
    train = dataclasses.replace(
        base.train, methods=tuple(args.methods), seeds=tuple(args.seeds),
        backends=tuple(args.backends), episodes=args.episodes,
        highway_methods=(), highway_episodes=0,
    )  # fmt: skip
    evaluate = dataclasses.replace(base.evaluate, episodes=args.eval_episodes)
    walls: dict[int, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.workers:
            config = dataclasses.replace(
                base, out=str(Path(tmp) / f"w{n}"), train=train, evaluate=evaluate
            )
            if n == args.workers[0]:
                runs, evals = plan(config)
                shards = len(evals) * len(evaluate.n_sv)
                print(f"plan: {len(runs)} training runs of {args.episodes} episodes, "
                      f"{len(evals)} evaluations ({shards} shards of {args.eval_episodes} "
                      f"episodes); machine: {os.cpu_count()} cores")  # fmt: skip
            start = time.perf_counter()
            report = run_sweep(config, progress=False, cpus=n)
            walls[n] = time.perf_counter() - start
            ray.shutdown()
            if report.failed:
                print(f"{n} worker(s): FAILED {report.failed}")
                return 1
            print(f"{n} Ray worker(s): {walls[n]:.0f} s ({report.episodes} episodes)")
        first = args.workers[0]
        for n in args.workers[1:]:
            same = same_results(Path(tmp) / f"w{first}", Path(tmp) / f"w{n}")
            print(f"{n} workers against {first}: {walls[first] / walls[n]:.2f}x faster; "
                  f"results {'identical' if same else 'DIFFERENT'}")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
