"""Evaluation throughput: one process, a local process pool of 2, and local Ray with 2 workers.

The same 1400 SUMO test episodes each way (200 at each N_sv = 0..6, one shard per N_sv, the
work unit of ``sumo-acl sweep``), the same policy, the same seeds; all three must produce the
same records. Prints episodes/s for each and Ray's overhead against the process pool.

    .venv/bin/python scripts/bench_sweep.py [--policy results/sumo/rd-acppo-exp/seed0/policy.pt]
"""

from __future__ import annotations

import argparse
import math
import multiprocessing as mp
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import astuple
from pathlib import Path

from sumo_acl.sweep.plan import EvalJob, EvalShard, TrainJob
from sumo_acl.sweep.tasks import eval_task


def shards(policy: Path, episodes: int) -> list[EvalShard]:
    """One shard per N_sv of an evaluation of ``policy`` (as a sweep would cut it)."""
    # The committed policy is the fixed-traffic track's: its scenario, its observation.
    fixed = Path(__file__).resolve().parent.parent / "scenarios" / "fixed.toml"
    run = TrainJob(str(fixed), "sumo", "?", 0, 0, 0, str(policy.parent))
    job = EvalJob(run, "sumo", tuple(range(7)), episodes, 0, False, "")
    return [EvalShard(job, n) for n in job.n_sv]


def comparable(shard_records: list[list[object]]) -> list[tuple[object, ...]]:
    """Records as tuples with NaN (no safety measure) as None, so that equal means equal."""
    return [
        tuple(None if isinstance(v, float) and math.isnan(v) else v for v in astuple(r))  # type: ignore[call-overload]
        for records in shard_records
        for r in records
    ]


def main() -> None:
    """Run the three ways and print their figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--policy", type=Path, default=Path("results/sumo/rd-acppo-exp/seed0/policy.pt")
    )
    parser.add_argument("--episodes", type=int, default=200, help="per N_sv")
    args = parser.parse_args()
    work = shards(args.policy.resolve(), args.episodes)
    total = len(work) * args.episodes
    results = {}
    times = {}

    start = time.perf_counter()
    results["sequential (1 process)"] = [eval_task(s) for s in work]
    times["sequential (1 process)"] = time.perf_counter() - start

    start = time.perf_counter()
    with ProcessPoolExecutor(2, mp_context=mp.get_context("spawn")) as pool:
        results["process pool, 2 workers"] = list(pool.map(eval_task, work))
    times["process pool, 2 workers"] = time.perf_counter() - start

    import ray

    start = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR")
    remote = ray.remote(num_cpus=1)(eval_task)
    results["Ray, 2 workers"] = ray.get([remote.remote(s) for s in work])
    times["Ray, 2 workers"] = time.perf_counter() - start
    ray.shutdown()

    first = comparable(next(iter(results.values())))
    same = all(comparable(r) == first for r in results.values())
    print(f"{total} SUMO evaluation episodes ({len(work)} shards of {args.episodes}); "
          f"identical records every way: {same}")  # fmt: skip
    print(f"{'way':<26} {'wall s':>7} {'episodes/s':>11}")
    for name, wall in times.items():
        print(f"{name:<26} {wall:>7.1f} {total / wall:>11.1f}")
    pool, ray_s = times["process pool, 2 workers"], times["Ray, 2 workers"]
    print(f"Ray / process pool wall time: {ray_s / pool:.2f}x (Ray's start-up included: "
          f"{ray_s - pool:+.1f} s)")  # fmt: skip


if __name__ == "__main__":
    main()
