"""The rollout workers of a training run: in this process for one, one subprocess each else.

libsumo runs one simulation per process, so parallel SUMO envs are processes by necessity.
Each worker collects its whole share of a rollout alone (:mod:`sumo_acl.train.collect`): the
learner sends it the draw plan and the actor's weights once per rollout and gets whole arrays
back, instead of a pipe round trip per env step. This module does not import torch.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import pickle
import traceback
from collections.abc import Sequence
from multiprocessing.connection import Connection
from typing import Any

from sumo_acl.ppo.numpy_actor import NumpyActor
from sumo_acl.scenario import Scenario
from sumo_acl.train.collect import DrawPlan, RolloutPart, RolloutWorker, make_env

#: Seeds of one worker: its episode-draw stream and its action-draw stream.
WorkerSeeds = tuple[Sequence[int], Sequence[int]]


def _serve(
    conn: Connection,
    env_id: str,
    scenario: Scenario,
    seeds: WorkerSeeds,
    state: dict[str, Any] | None,
) -> None:
    worker = None
    try:
        worker = RolloutWorker(make_env(env_id, scenario), *seeds, state)
        conn.send(("ok", None))
        while True:
            cmd, data = conn.recv()
            if cmd == "collect":
                conn.send(("ok", worker.collect(*data)))
            elif cmd == "close":
                break
    except (KeyboardInterrupt, EOFError):
        pass
    except Exception as err:
        with contextlib.suppress(BrokenPipeError, OSError):
            conn.send(("error", (type(err).__name__, str(err), traceback.format_exc())))
    finally:
        if worker is not None:
            worker.close()
        conn.close()


class WorkerPool:
    """One rollout worker per entry of ``seeds``; in this process when there is one.

    ``states`` restores checkpointed workers (:meth:`RolloutWorker.state_dict`, one each);
    ``subprocess`` forces the choice (a single worker in a subprocess, for tests).
    """

    def __init__(
        self,
        env_id: str,
        scenario: Scenario,
        seeds: Sequence[WorkerSeeds],
        states: Sequence[dict[str, Any] | None] | None = None,
        subprocess: bool | None = None,
    ) -> None:
        n = len(seeds)
        if n < 1:
            raise ValueError(f"envs = {n}: must be at least 1")
        states = list(states) if states is not None else [None] * n
        if len(states) != n:
            raise ValueError(f"{len(states)} worker states for {n} workers")
        self.n = n
        self.subprocess = n > 1 if subprocess is None else subprocess
        self._local: RolloutWorker | None = None
        self._conns: list[Connection] = []
        self._procs: list[mp.process.BaseProcess] = []
        # What start() began: the in-process part, [] while subprocesses collect, None: nothing.
        self._pending: list[RolloutPart] | None = None
        if not self.subprocess:
            if n != 1:
                raise ValueError("in-process pools hold one env (libsumo: one SUMO per process)")
            self._local = RolloutWorker(make_env(env_id, scenario), *seeds[0], states[0])
            return
        # spawn, not fork: a forked child would inherit torch's threads and this process's SUMO.
        ctx = mp.get_context("spawn")
        try:
            for worker_seeds, state in zip(seeds, states, strict=True):
                parent, child = ctx.Pipe()
                proc = ctx.Process(
                    target=_serve, args=(child, env_id, scenario, worker_seeds, state), daemon=True
                )
                proc.start()
                child.close()
                self._conns.append(parent)
                self._procs.append(proc)
            for conn in self._conns:
                self._receive(conn)
        except BaseException:
            self.close()
            raise

    @staticmethod
    def _receive(conn: Connection) -> Any:
        try:
            status, payload = conn.recv()
        except EOFError:
            raise RuntimeError("a training env's subprocess died") from None
        if status == "error":
            kind, message, _ = payload
            if kind in ("ValueError", "ConfigError", "FileNotFoundError"):
                raise ValueError(message)  # bad input, said in the env's own words
            raise RuntimeError(
                f"a training env failed: {kind}: {message} (train with --envs 1 to see where)"
            )
        return payload

    def collect(self, steps: int, plan: DrawPlan, actor: NumpyActor) -> list[RolloutPart]:
        """Every worker's next ``steps`` env steps, collected in parallel; one part each."""
        self.start(steps, plan, actor)
        return self.finish()

    def start(self, steps: int, plan: DrawPlan, actor: NumpyActor) -> None:
        """Set every worker collecting its next ``steps`` steps; :meth:`finish` gets the parts.

        Subprocess workers collect while the caller goes on; an in-process worker collects
        here, at once.
        """
        if self._pending is not None:
            raise RuntimeError("the workers are collecting already; finish() first")
        if self._local is not None:
            self._pending = [self._local.collect(steps, plan, actor)]
            return
        # Pickled once for all workers (Connection.recv unpickles what send_bytes sent).
        message = pickle.dumps(("collect", (steps, plan, actor)), pickle.HIGHEST_PROTOCOL)
        for conn in self._conns:
            conn.send_bytes(message)
        self._pending = []

    def finish(self) -> list[RolloutPart]:
        """The parts of the collection :meth:`start` began, one per worker, in worker order."""
        if self._pending is None:
            raise RuntimeError("no collection started; start() first")
        parts = self._pending or [self._receive(conn) for conn in self._conns]
        self._pending = None
        return parts

    def close(self) -> None:
        """Close every env and end the subprocesses; safe to call twice."""
        if self._local is not None:
            self._local.close()
            self._local = None
        if self._pending == []:
            # Interrupted mid-collection: a part nobody reads would block its worker's send.
            for proc in self._procs:
                proc.kill()
        self._pending = None
        for conn in self._conns:
            with contextlib.suppress(BrokenPipeError, OSError):
                conn.send(("close", None))
        for proc in self._procs:
            proc.join(timeout=10)
            if proc.is_alive():
                proc.kill()
        for conn in self._conns:
            conn.close()
        self._conns, self._procs = [], []

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
