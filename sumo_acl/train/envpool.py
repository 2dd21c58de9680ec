"""Parallel training envs: one in this process, or one subprocess each (one SUMO each).

Unlike Gymnasium's vector envs, every env is reset on its own with its own seed and options,
because the curriculum picks each episode's N_sv when the env's previous episode ends. This
module does not import torch: the subprocesses stay small.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import traceback
from dataclasses import dataclass
from multiprocessing.connection import Connection
from typing import Any

import gymnasium as gym
import numpy as np

from sumo_acl.scenario import Scenario
from sumo_acl.sim.events import SimulatorFault


@dataclass(frozen=True)
class StepResult:
    """One env step, reduced to what training needs."""

    obs: np.ndarray
    reward: float
    terminated: bool
    truncated: bool
    outcome: str | None
    time: float
    task: str
    """The episode's task (on a junction family the env draws it at reset)."""


@dataclass(frozen=True)
class Fault:
    """An env step that failed inside the simulator; the env restarts at its next reset."""

    message: str


def make_env(env_id: str, scenario: Scenario) -> gym.Env[Any, Any]:
    """The training env, without Gymnasium's wrappers (the loop respects the API itself)."""
    from sumo_acl.envs import register_envs

    register_envs()
    return gym.make(env_id, scenario=scenario, disable_env_checker=True).unwrapped


def _step(env: gym.Env[Any, Any], action: int) -> StepResult | Fault:
    try:
        obs, reward, terminated, truncated, info = env.step(action)
    except SimulatorFault as err:
        return Fault(str(err))
    return StepResult(
        obs, float(reward), bool(terminated), bool(truncated), info.get("outcome"), info["time"],
        info["task"],
    )  # fmt: skip


def _replay(
    env: gym.Env[Any, Any], seed: int, options: dict[str, Any], actions: list[int]
) -> np.ndarray:
    obs, _ = env.reset(seed=seed, options=options)
    for a in actions:
        obs = env.step(a)[0]
    return obs


def _worker(conn: Connection, env_id: str, scenario: Scenario) -> None:
    env = None
    try:
        env = make_env(env_id, scenario)
        conn.send(("ok", None))
        while True:
            cmd, data = conn.recv()
            if cmd == "step":
                conn.send(("ok", _step(env, data)))
            elif cmd == "reset":
                conn.send(("ok", _replay(env, *data)))
            elif cmd == "close":
                break
    except (KeyboardInterrupt, EOFError):
        pass
    except Exception as err:
        conn.send(("error", f"{type(err).__name__}: {err}\n{traceback.format_exc()}"))
    finally:
        if env is not None:
            env.close()
        conn.close()


class EnvPool:
    """``n`` envs of ``env_id``; in this process when ``n == 1`` unless told otherwise."""

    def __init__(
        self, env_id: str, scenario: Scenario, n: int, subprocess: bool | None = None
    ) -> None:
        if n < 1:
            raise ValueError(f"envs = {n}: must be at least 1")
        self.n = n
        self.subprocess = n > 1 if subprocess is None else subprocess
        self._local: gym.Env[Any, Any] | None = None
        self._conns: list[Connection] = []
        self._procs: list[mp.process.BaseProcess] = []
        if not self.subprocess:
            if n != 1:
                raise ValueError("in-process pools hold one env (libsumo: one SUMO per process)")
            self._local = make_env(env_id, scenario)
            return
        # spawn, not fork: a forked child would inherit torch's threads and this process's SUMO.
        ctx = mp.get_context("spawn")
        try:
            for _ in range(n):
                parent, child = ctx.Pipe()
                proc = ctx.Process(target=_worker, args=(child, env_id, scenario), daemon=True)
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
            raise RuntimeError(f"a training env failed: {payload}")
        return payload

    def reset(
        self, i: int, seed: int, options: dict[str, Any], replay: list[int] | None = None
    ) -> np.ndarray:
        """Reset env ``i``; then apply ``replay`` actions (to rebuild a checkpointed episode)."""
        data = (seed, options, list(replay or []))
        if self._local is not None:
            return _replay(self._local, *data)
        self._conns[i].send(("reset", data))
        return self._receive(self._conns[i])

    def step(self, actions: np.ndarray) -> list[StepResult | Fault]:
        """Step every env with its action; the envs run in parallel."""
        if self._local is not None:
            return [_step(self._local, int(actions[0]))]
        for conn, a in zip(self._conns, actions, strict=True):
            conn.send(("step", int(a)))
        return [self._receive(conn) for conn in self._conns]

    def close(self) -> None:
        """Close every env and end the subprocesses; safe to call twice."""
        if self._local is not None:
            self._local.close()
            self._local = None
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

    def __enter__(self) -> EnvPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
