"""Run a sweep on Ray: each training run and evaluation shard is a task in its own worker.

The driver keeps the bookkeeping: what is already complete is skipped, a failed task (an
exception, a killed worker, a crashed simulator) is submitted again up to ``retries`` times
and reported, and the results of the others are kept. Evaluation shards of a run start once
its training is complete; a run's evaluation is written when all its shards are in.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sumo_acl.sweep.config import SweepConfig
from sumo_acl.sweep.plan import (
    EvalJob,
    EvalShard,
    TrainJob,
    eval_complete,
    plan,
    train_complete,
)
from sumo_acl.sweep.tasks import eval_task, train_task
from sumo_acl.typedconfig import ConfigError

RAY_MISSING = (
    "sweeps run on Ray, which is not installed; install it with: pip install 'sumo-acl[ray]'"
)


def import_ray() -> Any:
    """The ``ray`` module, or a clear error saying how to install it."""
    try:
        import ray
    except ImportError:
        raise RuntimeError(RAY_MISSING) from None
    return ray


@dataclass
class SweepReport:
    """What a sweep did."""

    trained: list[str] = field(default_factory=list)
    evaluated: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    """Complete before the sweep started."""
    retried: list[str] = field(default_factory=list)
    """One entry per failed attempt that was tried again: ``name: error``."""
    failed: list[str] = field(default_factory=list)
    """Tasks that failed every attempt (and evaluations that could not run because of them)."""
    episodes: int = 0
    wall_s: float = 0.0

    @property
    def work_done(self) -> int:
        """Training runs and evaluations completed by this sweep."""
        return len(self.trained) + len(self.evaluated)


def _error_line(err: BaseException) -> str:
    lines = [line for line in str(err).strip().splitlines() if line.strip()]
    return lines[-1] if lines else type(err).__name__


class _Progress:
    """One line: tasks done, running, failed; episodes per second."""

    def __init__(self, total: int, enabled: bool) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=total, unit="task", disable=not enabled, file=sys.stderr,
                        dynamic_ncols=True, mininterval=1.0)  # fmt: skip
        self.start = time.perf_counter()

    def show(self, running: int, failed: int, episodes: int) -> None:
        rate = episodes / max(time.perf_counter() - self.start, 1e-9)
        self.bar.set_postfix_str(
            f"running {running} | failed {failed} | {rate:.1f} episodes/s", refresh=True
        )

    def done(self, n: int = 1) -> None:
        self.bar.update(n)


#: How long a Ray cluster's address gets to answer before the sweep gives up, s (ray.init
#: itself waits minutes on an address where nothing listens).
RAY_CONNECT_TIMEOUT_S = 10.0


def check_reachable(address: str) -> None:
    """Refuse, in one line, a ``--ray-address`` HOST:PORT at which nothing answers."""
    import socket

    if address == "auto" or address.startswith("local"):
        return  # Ray finds (or refuses) these itself, at once
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        raise ConfigError(f"--ray-address {address!r}: give HOST:PORT (or ray://HOST:PORT, auto)")
    try:
        socket.create_connection((host, int(port)), timeout=RAY_CONNECT_TIMEOUT_S).close()
    except OSError as err:
        reason = "no answer" if isinstance(err, TimeoutError) else (err.strerror or str(err))
        raise ConfigError(
            f"--ray-address {address}: nothing answers there ({reason} within "
            f"{RAY_CONNECT_TIMEOUT_S:g} s); is the Ray cluster up?"
        ) from None


def run_sweep(
    config: SweepConfig,
    ray_address: str | None = None,
    progress: bool = True,
    train_fn: Callable[[TrainJob], dict[str, Any]] = train_task,
    eval_fn: Callable[[EvalShard], list[Any]] = eval_task,
    cpus: int | None = None,
) -> SweepReport:
    """Run every incomplete job of the sweep on Ray; local Ray when no address is given.

    ``cpus`` caps local Ray at that many tasks at a time (default: one per core).
    """
    ray = import_ray()

    if not ray.is_initialized():
        ray.init(address=ray_address, num_cpus=cpus, include_dashboard=False,
                 logging_level="ERROR")  # fmt: skip
    runs, evals = plan(config)
    report = SweepReport()
    start = time.perf_counter()
    train_remote = ray.remote(num_cpus=1, max_retries=0)(train_fn)
    eval_remote = ray.remote(num_cpus=1, max_retries=0)(eval_fn)
    pending: dict[Any, tuple[Any, int]] = {}
    shards_in: dict[EvalJob, dict[int, list[Any]]] = {}

    def submit_train(job: TrainJob, attempt: int = 0) -> None:
        pending[train_remote.remote(job)] = (job, attempt)

    def submit_evals(run: TrainJob) -> None:
        for job in evals:
            if job.run != run:
                continue
            if eval_complete(job):
                report.skipped.append(job.name)
                continue
            shards_in[job] = {}
            for n_sv in job.n_sv:
                shard = EvalShard(job, n_sv)
                pending[eval_remote.remote(shard)] = (shard, 0)

    complete = {run: train_complete(run) for run in runs}
    total = sum(not done for done in complete.values()) + sum(
        len(job.n_sv) for job in evals if not eval_complete(job)
    )
    bar = _Progress(total, progress)
    for run in runs:
        if complete[run]:
            report.skipped.append(run.name)
            submit_evals(run)
        else:
            submit_train(run)
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1, timeout=1.0)
        bar.show(len(pending) - len(ready), len(report.failed), report.episodes)
        for ref in ready:
            item, attempt = pending.pop(ref)
            try:
                result = ray.get(ref)
            except Exception as err:  # a task's exception, a dead worker, a lost object
                message = f"{item.name}: {_error_line(err)}"
                if attempt < config.retries:
                    report.retried.append(message)
                    print(f"sumo-acl sweep: failed, trying again: {message}", file=sys.stderr)
                    remote = train_remote if isinstance(item, TrainJob) else eval_remote
                    pending[remote.remote(item)] = (item, attempt + 1)
                else:
                    report.failed.append(message)
                    print(f"sumo-acl sweep: failed for good: {message}", file=sys.stderr)
                    if isinstance(item, EvalShard):
                        shards_in.pop(item.job, None)
                    bar.done()
                continue
            bar.done()
            if isinstance(item, TrainJob):
                report.trained.append(item.name)
                report.episodes += int(result["episodes"])
                submit_evals(item)
                continue
            job = item.job
            if job not in shards_in:
                continue  # another shard of this evaluation failed for good
            shards_in[job][item.n_sv] = result
            report.episodes += len(result)
            if len(shards_in[job]) == len(job.n_sv):
                by_n_sv = shards_in.pop(job)
                records = [r for n in job.n_sv for r in by_n_sv[n]]
                _write(job, records)
                report.evaluated.append(job.name)
    bar.bar.close()
    done = set(report.evaluated) | set(report.skipped)
    for job in evals:
        if job.name not in done and not any(f.startswith(job.name) for f in report.failed):
            report.failed.append(f"{job.name}: not run, its training failed")
    report.wall_s = time.perf_counter() - start
    return report


def _write(job: EvalJob, records: list[Any]) -> None:
    """The evaluation folder, exactly as ``sumo-acl evaluate`` writes it."""
    from sumo_acl.evaluation import output
    from sumo_acl.scenario import load_scenario

    # The shards ran in the run's own scenario: its traffic is the evaluation's.
    traffic = load_scenario(job.run.scenario).traffic.mode
    settings = output.EvalSettings(
        policy=str(Path(job.run.folder, "policy.pt").resolve()), backend=job.backend,
        episodes=job.episodes, n_sv=job.n_sv, seed=job.seed, ssm=job.ssm,
        scenario=job.run.scenario, method=job.run.method, train_seed=job.run.seed,
        train_backend=job.run.backend,
        train_network=output.run_info(Path(job.run.folder)).network, traffic=traffic,
    )  # fmt: skip
    output.write_evaluation(Path(job.folder), records, settings)


def summary_lines(report: SweepReport, out: str | Path) -> list[str]:
    """What the CLI prints at the end of a sweep."""
    lines = [
        f"sweep done in {report.wall_s:.0f} s: {len(report.trained)} runs trained, "
        f"{len(report.evaluated)} evaluations, {len(report.skipped)} already complete, "
        f"{len(report.retried)} retries, {len(report.failed)} failed; {report.episodes} "
        f"episodes ({report.episodes / max(report.wall_s, 1e-9):.1f}/s); results in {out}"
    ]
    lines += [f"  retried: {r}" for r in report.retried]
    lines += [f"  FAILED: {f}" for f in report.failed]
    return lines
