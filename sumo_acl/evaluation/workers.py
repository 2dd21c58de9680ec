"""The episodes of one evaluation in worker processes: ``evaluate(..., jobs=N)``.

libsumo runs one simulation per process, so the episodes run in N spawned processes (spawn,
not fork: a forked child would inherit this process's torch threads and any SUMO), each with
one env and its own copy of the policy for every episode it is handed. Episodes are handed out
one at a time in plan order, so that the slow crowded N_sv values do not pile up in one
process. Each episode's seed and task come from its place in the plan
(:func:`~sumo_acl.evaluation.episodes.episode_plan`), not from the process that runs it, and
the records are put back in plan order: the result is that of one process.
"""

from __future__ import annotations

import atexit
import math
import multiprocessing as mp
import pickle
import signal
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from sumo_acl.evaluation.episodes import (
    Episode,
    EpisodeRecord,
    Policy,
    as_callable,
    make_eval_env,
    run_episode,
)
from sumo_acl.scenario import Scenario

#: A worker's errors of these kinds (bad input, a simulator fault, a missing SUMO) reach the
#: caller as they are, as they would from one process; any other becomes a :class:`WorkerError`.
PASSED_ON = (ValueError, FileNotFoundError, RuntimeError)


class WorkerError(Exception):
    """An evaluation worker failed unexpectedly, or its process died; says at which episode."""


@dataclass
class _Worker:
    """What a worker process keeps between episodes."""

    env: Any
    act: Callable[[np.ndarray], int]
    gamma: float | None


# Per worker process: the pickled setup from the initializer, then the env made from it.
_setup: bytes = b""
_worker: _Worker | None = None


def _start(setup: bytes) -> None:
    """Pool initializer: keep the setup; the env starts in the first episode.

    There its errors reach the caller; an initializer's would only break the pool.
    """
    global _setup
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the caller's to handle
    _setup = setup


def _run(episode: Episode) -> EpisodeRecord:
    global _worker
    if _worker is None:
        policy, env_id, scenario, ssm, gamma = pickle.loads(_setup)
        if "torch" in sys.modules:  # a torch policy (a driver's workers do without torch)
            sys.modules["torch"].set_num_threads(1)  # one process per core already
        env = make_eval_env(env_id, scenario, ssm=ssm)
        atexit.register(env.close)
        _worker = _Worker(env, as_callable(policy), gamma)
    return run_episode(_worker.env, _worker.act, episode, _worker.gamma)


def _first_line(err: BaseException) -> str:
    lines = str(err).strip().splitlines()
    return lines[0] if lines else type(err).__name__


def _as_made_here(record: EpisodeRecord) -> EpisodeRecord:
    """``record`` with ``math.nan`` itself where it holds a NaN, as one process makes it.

    Unpickling makes each NaN a new float, and two records compare equal only if their NaN
    fields are the same object (tuples compare by identity first).
    """
    nans: dict[str, Any] = {
        f.name: math.nan
        for f in fields(record)
        if isinstance(value := getattr(record, f.name), float) and math.isnan(value)
    }
    return replace(record, **nans) if nans else record


def _record(future: Future[EpisodeRecord], episode: Episode) -> EpisodeRecord:
    try:
        return _as_made_here(future.result())
    except BrokenProcessPool as err:  # a RuntimeError, but not the caller's doing
        raise WorkerError(
            f"an evaluation worker process died near N_sv {episode.n_sv}, episode "
            f"{episode.index} (seed {episode.seed}); run with one job (--jobs 1) to see why"
        ) from err
    except PASSED_ON:
        raise
    except Exception as err:
        raise WorkerError(
            f"evaluation worker failed at N_sv {episode.n_sv}, episode {episode.index} "
            f"(seed {episode.seed}): {type(err).__name__}: {_first_line(err)}"
        ) from err


def run_in_workers(
    policy: Policy,
    env_id: str,
    scenario: Scenario,
    plan: Sequence[Episode],
    jobs: int,
    on_episode: Callable[[EpisodeRecord], None] | None = None,
    ssm: bool = False,
    gamma: float | None = None,
) -> list[EpisodeRecord]:
    """The records of ``plan``'s episodes, in plan order, from ``jobs`` worker processes.

    ``on_episode`` sees each record as it arrives. Nothing is returned unless every episode
    ran: the first failure stops the rest and is raised.
    """
    try:
        setup = pickle.dumps((policy, env_id, scenario, ssm, gamma))
    except Exception as err:  # pickle raises several kinds
        raise TypeError(
            f"jobs = {jobs}: the policy cannot be sent to worker processes ({_first_line(err)}); "
            "give a picklable policy (not a lambda), or jobs = 1"
        ) from err
    records: list[EpisodeRecord | None] = [None] * len(plan)
    pool = ProcessPoolExecutor(
        min(jobs, len(plan)), mp.get_context("spawn"), initializer=_start, initargs=(setup,)
    )
    try:
        futures = {pool.submit(_run, episode): i for i, episode in enumerate(plan)}
        for future in as_completed(futures):
            i = futures[future]
            record = _record(future, plan[i])
            records[i] = record
            if on_episode is not None:
                on_episode(record)
    finally:
        # After a failure or Ctrl-C: no new episodes; the running ones end, then the workers.
        pool.shutdown(wait=True, cancel_futures=True)
    return [r for r in records if r is not None]
