"""The one training loop of all six methods; they differ only in the curriculum.

Rollout workers (:mod:`sumo_acl.train.workers`), one env each, collect each rollout of
``rollout_steps`` env steps in parallel with the actor as of the last PPO update. An episode
draws its N_sv (and task, family member) when its first step is due, from the curriculum as it
stood when that rollout began; the curriculum learns each finished episode's return after the
rollout, in the order (step, worker), and PPO then updates on the whole rollout. Checkpoints
are taken right after an update: each worker's running episode is saved as its reset seed,
options and actions so far, with its random streams, and a resumed run rebuilds it by
replaying those actions (the envs are deterministic), so it ends exactly where an
uninterrupted run ends. A run is reproducible from its seed for a given number of workers.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import shutil
import sys
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sumo_acl.atomic import (
    atomic_write_text,
    is_temporary_of,
    remove_leftovers,
    remove_leftovers_in,
)
from sumo_acl.curriculum import METHODS, make_curriculum
from sumo_acl.curriculum.members import make_member_sampler
from sumo_acl.envs import ENV_IDS
from sumo_acl.envs.intersection import ACTIONS, network_members, network_tasks
from sumo_acl.envs.observation import observation_shape
from sumo_acl.ppo import PPO, Actor, Rollout, save_policy
from sumo_acl.ppo.policy import atomic_torch_save, first_line
from sumo_acl.scenario import Scenario
from sumo_acl.train.collect import DrawPlan, Lost
from sumo_acl.train.lock import LOCK_FILE, RunLock, holds_run_files
from sumo_acl.train.records import (
    METRICS_FILE,
    TENSORBOARD_DIR,
    MetricsCsv,
    Progress,
    TensorBoard,
    metrics_row,
    read_metrics,
)
from sumo_acl.train.workers import WorkerPool
from sumo_acl.typedconfig import dumps

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

CHECKPOINT_FILE = "checkpoint.pt"
POLICY_FILE = "policy.pt"
#: Policy snapshots during training, ``snapshots/policy_EPISODE.pt``, indexed in snapshots.csv.
SNAPSHOT_DIR = "snapshots"
SNAPSHOT_INDEX = "snapshots.csv"
SNAPSHOT_HEADER = "episode,step,wall_s,file"
CONFIG_FILE = "run.toml"
#: Everything a run writes into its folder (besides hidden temporaries and its lock).
RUN_FILES = frozenset(
    {CHECKPOINT_FILE, POLICY_FILE, SNAPSHOT_DIR, SNAPSHOT_INDEX, CONFIG_FILE, METRICS_FILE,
     TENSORBOARD_DIR}
)  # fmt: skip
#: What every checkpoint holds.
CHECKPOINT_KEYS = (
    "ppo", "curriculum", "episodes", "steps", "wall_s", "workers", "complete", "faults",
    "last_snapshot",
)  # fmt: skip
#: 2: the running episodes are kept per rollout worker (version 1 runs: start them again).
CHECKPOINT_VERSION = 2
#: The summary's success rate is over this many last episodes.
TAIL_EPISODES = 500


@dataclass(frozen=True)
class TrainConfig:
    """What a training run is, apart from its scenario."""

    method: str
    backend: str = "sumo"
    episodes: int = 20000
    """[ours] 20000: on the corrected simulation learning still gains past the paper's 8000."""
    seed: int = 0
    envs: int = 1
    """Rollout workers, one env each; more than one: one subprocess each, in parallel."""
    checkpoint_every: int = 500
    """Take a checkpoint at the first PPO update at least this many episodes after the last."""
    snapshot_every: int = 500
    """Keep the policy of the first PPO update at least this many episodes after the last
    snapshot in ``snapshots/`` (0: none); the untrained and the final policy are kept too."""

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"method {self.method!r}: allowed: {', '.join(METHODS)}")
        if self.backend not in ENV_IDS:
            raise ValueError(f"backend {self.backend!r}: allowed: {', '.join(ENV_IDS)}")
        for name in ("episodes", "envs", "checkpoint_every"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} = {getattr(self, name)}: must be at least 1")
        if self.snapshot_every < 0:
            raise ValueError(f"snapshot_every = {self.snapshot_every}: must be 0 (none) or more")
        if not 0 <= self.seed < 2**32:
            raise ValueError(f"seed = {self.seed}: must be in 0..2**32-1")


@dataclass(frozen=True)
class TrainSummary:
    """How a run went."""

    episodes: int
    steps: int
    wall_s: float
    success_rate_last: float
    """Success rate over the last :data:`TAIL_EPISODES` episodes (or all, if fewer)."""
    faults: int
    """Episodes lost to simulator faults (discarded: not in the metrics, not in the curriculum)."""
    folder: Path


def run_config_text(config: TrainConfig, scenario: Scenario, folder: Path | None = None) -> str:
    """The run's ``run.toml``: the train settings, then the scenario exactly as used.

    With the run's ``folder``, the network folder is written relative to it (as a scenario
    file's is to the file), so that a run committed or moved with its networks finds them.
    """
    if folder is not None:
        where = os.path.relpath(Path(scenario.network.dir).resolve(), Path(folder).resolve())
        scenario = dataclasses.replace(
            scenario, network=dataclasses.replace(scenario.network, dir=where)
        )
    return f"# sumo-acl training run\n[train]\n{dumps(config)}\n{dumps(scenario)}"


class Trainer:
    """Trains one run into ``folder``; :meth:`run` trains until ``config.episodes``."""

    def __init__(
        self,
        config: TrainConfig,
        scenario: Scenario,
        folder: str | Path,
        resume: bool = False,
        progress: bool = True,
        subprocess: bool | None = None,
    ) -> None:
        self.config = config
        self.scenario = scenario
        self.folder = Path(folder)
        self.progress_enabled = progress
        self.subprocess = subprocess
        checkpoint = self.folder / CHECKPOINT_FILE
        config_text = run_config_text(config, scenario, self.folder)
        #: One line for the user when ``--resume`` found nothing to resume (None otherwise).
        self.notice: str | None = None
        self._restart: list[Path] = []  # a killed run's files, removed before the new start
        self._extend = False
        self._lock = RunLock(self.folder)
        if self.folder.is_dir():
            foreign = sorted(
                p.name
                for p in self.folder.iterdir()
                if p.name not in RUN_FILES | {LOCK_FILE} and not is_temporary_of(p.name, RUN_FILES)
            )
            if foreign and not (self.folder / LOCK_FILE).exists():
                # No run ever wrote here: refused without taking the lock, which would leave
                # a run.lock in someone else's folder.
                raise ValueError(self._foreign(foreign) if resume else self._not_empty())
            self._lock.acquire()  # before reading the folder: its writer may be at work
        try:
            if resume and not checkpoint.exists():
                self._restart = self._files_of_unstarted_run(config_text)
                kept = self.folder / METRICS_FILE
                rows = len(read_metrics(kept, rows=0)) if kept.exists() else 0
                self.notice = (
                    f"--resume: no checkpoint in {self.folder}; starting the run from the "
                    f"beginning" + (f" (dropping {rows} episode rows)" if rows else "")
                )
                resume = False
            elif resume:
                if not (self.folder / CONFIG_FILE).is_file():
                    raise ValueError(
                        f"--resume: {self.folder} has a checkpoint but no {CONFIG_FILE}, so its "
                        "settings are unknown; train anew with another --out"
                    )
                stored = (self.folder / CONFIG_FILE).read_text()
                if stored != config_text:
                    differing = settings_differ(stored, config_text, self.folder)
                    keys = [key for key, *_ in differing]
                    if keys and keys != ["train.episodes"]:
                        raise ValueError(self._differs(differing))
                    # To another episode count: run.toml is rewritten. (No key at all: the
                    # same settings written otherwise, such as an absolute network folder.)
                    self._extend = bool(keys)
            elif holds_run_files(self.folder):
                raise ValueError(self._not_empty())
            # Nothing is written until the envs are up: bad input leaves no folder behind.
            self._config_text = config_text
            self._identity = run_identity(config_text)
            self._resume_state = self._load_checkpoint(checkpoint) if resume else None
            if self._resume_state is not None:
                made_by = self._resume_state.get("run")
                if made_by is not None and made_by != self._identity:
                    raise ValueError(
                        f"checkpoint {checkpoint}: another run's (its settings are not those of "
                        f"{self.folder / CONFIG_FILE}); train anew with another --out"
                    )
                self._resume_state = self._resume_to(self._resume_state, config.episodes)
            if resume:
                self._remove_temporaries()
        except BaseException:
            self._lock.release()
            raise

    def _differs(self, differing: list[tuple[str, Any, Any]] | None = None) -> str:
        where = self.folder / CONFIG_FILE
        if not differing:
            return (
                f"--resume: {where} is another run's (its method, seed, envs or scenario differ "
                "from this command's); resume with the same ones"
            )
        listed = "; ".join(f"{key} = {old!r} there, {new!r} here" for key, old, new in differing)
        return (
            f"--resume: this command's settings differ from {where}: {listed}; resume with the "
            "run's own (only --episodes may change, to extend the run)"
        )

    def _resume_to(self, state: dict[str, Any], episodes: int) -> dict[str, Any]:
        """The checkpoint ``state`` to continue from towards ``episodes`` episodes in all.

        A finished run extended to more episodes continues from the start of its last rollout
        (kept in its final checkpoint), which it had cut short at its end: an extended run
        ends exactly where an uninterrupted run of ``episodes`` ends.
        """
        done = int(state["episodes"])
        if episodes < done:
            raise ValueError(
                f"--episodes {episodes}: the run in {self.folder} has trained {done} episodes "
                f"already; give at least {done}"
            )
        if not state["complete"] or episodes == done:
            return state
        if "last_rollout" not in state:
            raise ValueError(
                f"--episodes {episodes}: the checkpoint in {self.folder} is from a sumo-acl that "
                "kept no last rollout, so the run cannot be extended; train anew with another --out"
            )
        return {**state, **state["last_rollout"], "complete": False}

    def _not_empty(self) -> str:
        return (
            f"run folder {self.folder}: not empty; pass --resume to continue it, or another --out"
        )

    def _files_of_unstarted_run(self, config_text: str) -> list[Path]:
        """What a run killed before its first checkpoint left (to remove), checked to be that.

        Raises if the folder holds another run's settings or files no run writes.
        """
        if not self.folder.is_dir():
            return []
        found = [p for p in self.folder.iterdir() if p.name != LOCK_FILE]
        config = self.folder / CONFIG_FILE
        if config.exists() and config.read_text() != config_text:
            differing = settings_differ(config.read_text(), config_text, self.folder)
            if [key for key, *_ in differing] not in ([], ["train.episodes"]):  # starts anew
                raise ValueError(self._differs(differing))
        foreign = sorted(p.name for p in found if p.name not in RUN_FILES and p.name[0] != ".")
        if foreign:
            raise ValueError(self._foreign(foreign))
        return found

    def _foreign(self, names: list[str]) -> str:
        return (
            f"--resume: {self.folder} holds no checkpoint, and files no run writes "
            f"({', '.join(names[:3])}); pass another --out"
        )

    def _remove_temporaries(self) -> None:
        """Delete what atomic writes left when the run was killed mid-write."""
        for name in (CHECKPOINT_FILE, POLICY_FILE, METRICS_FILE, CONFIG_FILE, SNAPSHOT_INDEX):
            remove_leftovers(self.folder / name)
        remove_leftovers_in(self.folder / SNAPSHOT_DIR)

    @staticmethod
    def _load_checkpoint(path: Path) -> dict[str, Any]:
        try:
            state = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as err:
            raise ValueError(
                f"checkpoint {path}: unreadable, torn or not a checkpoint ({first_line(err)})"
            ) from None
        if not isinstance(state, dict):
            raise ValueError(
                f"checkpoint {path}: not a run's checkpoint (a {type(state).__name__})"
            )
        version = state.get("version")
        if isinstance(version, int) and version < CHECKPOINT_VERSION:
            raise ValueError(
                f"checkpoint {path}: version {version}, from an older sumo-acl whose runs this "
                f"one cannot continue (it reads version {CHECKPOINT_VERSION}); start the run "
                "again with another --out"
            )
        if version != CHECKPOINT_VERSION:
            raise ValueError(f"checkpoint {path}: version {version!r} unknown")
        missing = [k for k in CHECKPOINT_KEYS if k not in state]
        if missing:
            raise ValueError(f"checkpoint {path}: not a run's checkpoint (no {', '.join(missing)})")
        counts = ("episodes", "steps", "faults")
        wrong = [k for k in counts if type(state[k]) is not int or state[k] < 0]
        wrong += [] if type(state["last_snapshot"]) is int else ["last_snapshot"]
        wrong += [] if isinstance(state["complete"], bool) else ["complete"]
        wrong += [] if isinstance(state["wall_s"], (int, float)) else ["wall_s"]
        if wrong:
            raise ValueError(
                f"checkpoint {path}: not a run's checkpoint ({wrong[0]} = {state[wrong[0]]!r})"
            )
        return state

    def run(self) -> TrainSummary:
        """Train to the configured number of episodes (or finish a resumed run).

        A new run that fails or is interrupted before its first checkpoint removes what it
        wrote (and its folder, if it made it): there is nothing to resume, and a rerun of the
        same command must not find the folder taken.
        """
        fresh, made = self._resume_state is None, not self.folder.exists()
        try:
            return self._run()
        except BaseException:
            if fresh and not (self.folder / CHECKPOINT_FILE).exists():
                self._remove_unstarted(made)
            raise
        finally:
            self._lock.release()

    def _remove_unstarted(self, made: bool) -> None:
        """Delete the files of a run that never reached its first checkpoint."""
        if not self.folder.is_dir():
            return
        for path in self.folder.iterdir():
            if path.name in RUN_FILES or is_temporary_of(path.name, RUN_FILES):
                if path.is_dir():
                    shutil.rmtree(path, ignore_errors=True)
                else:
                    path.unlink(missing_ok=True)
        self._lock.release()
        (self.folder / LOCK_FILE).unlink(missing_ok=True)
        if made and not any(self.folder.iterdir()):
            self.folder.rmdir()

    def _extend_folder(self, done: int) -> None:
        """Take the run on to its new episode count: its ``run.toml``, no snapshot past ``done``.

        The snapshot dropped is the cut-short end's, which an uninterrupted longer run lacks.
        """
        atomic_write_text(self.folder / CONFIG_FILE, self._config_text)
        index = self.folder / SNAPSHOT_INDEX
        if not index.exists():
            return
        rows = read_snapshot_index(index)
        for *_, name in (r for r in rows if r[0] > done):
            (self.folder / SNAPSHOT_DIR / name).unlink(missing_ok=True)
        write_snapshot_index(index, [r for r in rows if r[0] <= done])

    def _start_folder(self) -> None:
        """Create and lock the folder, clear a killed run's files, write ``run.toml``."""
        self.folder.mkdir(parents=True, exist_ok=True)
        fresh = not self._lock.held
        self._lock.acquire()
        if fresh and holds_run_files(self.folder):  # written by another process since the checks
            raise ValueError(self._not_empty())
        for path in self._restart:
            if path.is_dir():
                shutil.rmtree(path)
            else:
                path.unlink(missing_ok=True)
        atomic_write_text(self.folder / CONFIG_FILE, self._config_text)

    def _run(self) -> TrainSummary:
        cfg, scenario = self.config, self.scenario
        s = scenario.ppo
        ss = np.random.SeedSequence(cfg.seed)
        # A third word for the member draw; the first two are unchanged by asking for it.
        ppo_seed, loop_seed, member_seed = (int(x) for x in ss.generate_state(3))
        curriculum = make_curriculum(cfg.method, scenario.curriculum, cfg.seed)
        names = network_members(scenario)
        if scenario.curriculum.members != "uniform" and not names:
            raise ValueError(
                f"curriculum.members = {scenario.curriculum.members!r}: needs a junction family; "
                f"network.dir = {scenario.network.dir} is one network (use 'uniform')"
            )
        sampler = make_member_sampler(scenario.curriculum, names, member_seed)
        state = self._resume_state
        obs_shape = observation_shape(scenario.observation)
        ppo = PPO(s, obs_shape, len(ACTIONS), ppo_seed)
        done = steps = faults = 0
        wall_before = 0.0
        last_snapshot = -1  # episodes at the latest snapshot; -1: none yet
        workers: list[dict[str, Any] | None] = [None] * cfg.envs
        if state is not None:
            try:
                ppo.load_state_dict(state["ppo"])
                curriculum.load_state_dict(state["curriculum"])
                if sampler is not None:
                    sampler.load_state_dict(state["members"])
                done, steps = int(state["episodes"]), int(state["steps"])
                wall_before, faults = float(state["wall_s"]), int(state["faults"])
                workers = [
                    w if w is None or w["obs"] is None else {**w, "obs": w["obs"].numpy()}
                    for w in state["workers"]
                ]
                last_snapshot = int(state["last_snapshot"])
                if len(workers) != cfg.envs:
                    raise ValueError(f"{len(workers)} workers' states for {cfg.envs} workers")
            except (KeyError, ValueError, TypeError, RuntimeError, AttributeError) as err:
                detail = f"no {err.args[0]!r}" if isinstance(err, KeyError) else first_line(err)
                raise ValueError(
                    f"checkpoint {self.folder / CHECKPOINT_FILE}: does not fit this run "
                    f"({detail}); is it another run's?"
                ) from None
        outcomes: deque[bool] = deque(maxlen=TAIL_EPISODES)
        if state is not None:
            rows = read_metrics(self.folder / METRICS_FILE, rows=done)[:done]
            outcomes.extend(r["outcome"] == "success" for r in rows)
            if state["complete"]:
                return TrainSummary(done, steps, wall_before, _rate(outcomes), faults, self.folder)

        # Worker w draws its episodes from [loop_seed, w] and its actions from [ppo_seed, 1, w].
        seeds = [((loop_seed, w), (ppo_seed, 1, w)) for w in range(cfg.envs)]
        pool = WorkerPool(
            ENV_IDS[cfg.backend], scenario, seeds, workers, subprocess=self.subprocess
        )
        try:
            if state is None:
                self._start_folder()
            elif self._extend:
                self._extend_folder(done)

            metrics = MetricsCsv(self.folder, done if state is not None else None)
            board = TensorBoard(self.folder, done)
            bar = Progress(cfg.episodes, done, self.progress_enabled)
        except BaseException:
            pool.close()
            raise
        start = time.perf_counter()
        tasks = tuple(network_tasks(scenario))

        try:
            rollout = Rollout(math.ceil(s.rollout_steps / cfg.envs), cfg.envs, obs_shape)
            last_checkpoint = done
            finished = done >= cfg.episodes
            if cfg.snapshot_every and last_snapshot < 0:
                self._snapshot(ppo, 0, 0, 0.0)  # the untrained policy: where the curves start
                last_snapshot = 0

            def plan() -> DrawPlan:
                # New episodes of the next rollout draw from the curriculum as it stands now; it
                # learns from that rollout's episodes below, in the order (step, env).
                return DrawPlan(
                    curriculum.probabilities(), tasks,
                    sampler.names if sampler is not None else (),
                    sampler.probabilities() if sampler is not None else None,
                )  # fmt: skip

            if not finished:
                pool.start(rollout.capacity, plan(), ppo.numpy_actor())
            while not finished:
                # Where this rollout starts: a finished run keeps it, to be extended from.
                start_of_rollout = {
                    "curriculum": curriculum.state_dict(),
                    **({"members": sampler.state_dict()} if sampler is not None else {}),
                    "episodes": done, "steps": steps, "faults": faults,
                    "workers": workers, "last_snapshot": last_snapshot,
                    "wall_s": wall_before + time.perf_counter() - start,
                }  # fmt: skip
                parts = pool.finish()
                for w, part in enumerate(parts):
                    rollout.put(
                        w, part.obs, part.actions, part.log_probs, part.rewards,
                        part.terminated, part.truncated, part.next_obs, part.valid,
                    )  # fmt: skip
                # Env steps run by the end of each step index, counted over all envs.
                step_at = steps + np.cumsum(rollout.valid.sum(axis=1))
                ends = [((e.t, w), e) for w, part in enumerate(parts) for e in part.ends()]
                events = sorted(ends, key=lambda x: x[0])
                kept = rollout.capacity
                # What the learner reports of these episodes, written in order once the
                # workers collect the next rollout: ("fault", worker, faults so far, message,
                # episodes done) or ("episode", row, success, probabilities, steps/s).
                reports: list[tuple[Any, ...]] = []
                for (t, w), event in events:
                    if isinstance(event, Lost):
                        faults += 1
                        reports.append(("fault", w, faults, event.message, done))
                        continue
                    curriculum.update(event.n_sv, event.ret)
                    if sampler is not None and event.network is not None:
                        sampler.update(event.network, event.outcome)
                    probs = curriculum.probabilities()
                    wall = wall_before + time.perf_counter() - start
                    row = metrics_row(
                        done, w, event.n_sv, event.task, event.outcome, event.ret, event.length,
                        event.time, int(step_at[t]), wall, probs,
                    )  # fmt: skip
                    outcomes.append(event.outcome == "success")
                    rate = step_at[t] / max(wall, 1e-9)
                    reports.append(("episode", row, outcomes[-1], probs, rate))
                    done += 1
                    if done >= cfg.episodes:
                        finished = True
                        kept = t + 1  # the run ends here: later steps are not learned from
                        break
                rollout.keep(kept)
                steps = int(step_at[kept - 1])
                workers = [p.state for p in parts]
                if finished:
                    start_of_rollout["ppo"] = ppo.state_dict()
                stats = ppo.update(rollout)
                rollout.clear()
                if not finished:  # the workers go on while the learner writes
                    pool.start(rollout.capacity, plan(), ppo.numpy_actor())
                for kind, *report in reports:
                    if kind == "fault":
                        w, count, message, at = report
                        print(
                            f"sumo-acl: env {w}: simulator fault, episode discarded "
                            f"({count} so far): {message}",
                            file=sys.stderr,
                        )
                        board.fault(at, count)
                        continue
                    row, success, probs, rate = report
                    metrics.write(row)
                    board.episode(row)
                    bar.episode(success, probs, rate)
                wall = wall_before + time.perf_counter() - start
                board.update(
                    done,
                    {
                        "loss/actor": stats.actor_loss, "loss/critic": stats.critic_loss,
                        "loss/entropy": stats.entropy, "loss/approx_kl": stats.approx_kl,
                        "loss/clip_fraction": stats.clip_fraction,
                        "perf/update_s": stats.seconds, "perf/steps_per_s": steps / wall,
                    },
                )  # fmt: skip
                due = cfg.snapshot_every and done - last_snapshot >= cfg.snapshot_every
                if due or (finished and cfg.snapshot_every):
                    self._snapshot(ppo, done, steps, wall)
                    last_snapshot = done
                if finished or done - last_checkpoint >= cfg.checkpoint_every:
                    metrics.sync()
                    save_policy(ppo.actor, self.folder / POLICY_FILE)
                    self._save_checkpoint(
                        ppo, curriculum.state_dict(), done, steps, wall, workers, finished,
                        faults, last_snapshot,
                        sampler.state_dict() if sampler is not None else None,
                        start_of_rollout if finished else None,
                    )  # fmt: skip
                    last_checkpoint = done
        finally:
            pool.close()
            bar.close()
            board.close()
            metrics.close()
        wall = wall_before + time.perf_counter() - start
        return TrainSummary(done, steps, wall, _rate(outcomes), faults, self.folder)

    def _snapshot(self, ppo: PPO, episodes: int, steps: int, wall: float) -> None:
        write_snapshot(self.folder, ppo.actor, episodes, steps, wall)

    def _save_checkpoint(
        self,
        ppo: PPO,
        curriculum: dict[str, Any],
        done: int,
        steps: int,
        wall: float,
        workers: list[dict[str, Any] | None],
        complete: bool,
        faults: int,
        last_snapshot: int,
        members: dict[str, Any] | None,
        last_rollout: dict[str, Any] | None,
    ) -> None:
        atomic_torch_save(
            {
                **({"members": members} if members is not None else {}),
                **(
                    {
                        "last_rollout": {
                            **last_rollout,
                            "workers": _saved_workers(last_rollout["workers"]),
                        }
                    }
                    if last_rollout is not None
                    else {}
                ),
                "version": CHECKPOINT_VERSION,
                # Which run this is (its settings but its episode count): a checkpoint copied
                # into another run's folder is refused on resume.
                "run": self._identity,
                "ppo": ppo.state_dict(),
                "curriculum": curriculum,
                "episodes": done,
                "steps": steps,
                "wall_s": wall,
                "workers": _saved_workers(workers),
                "complete": complete,
                "faults": faults,
                "last_snapshot": last_snapshot,
            },
            self.folder / CHECKPOINT_FILE,
        )


def _saved_workers(workers: list[dict[str, Any] | None]) -> list[dict[str, Any] | None]:
    """Workers' states as a checkpoint keeps them."""
    # Observations as tensors: a weights-only load takes no numpy arrays.
    return [
        w if w is None or w["obs"] is None else {**w, "obs": torch.as_tensor(w["obs"])}
        for w in workers
    ]


def run_identity(text: str) -> str:
    """A digest of a ``run.toml``'s settings but its episode count and network folder's path.

    The same for a run extended to more episodes, or moved with its network.
    """
    data = tomllib.loads(text)
    data.get("train", {}).pop("episodes", None)
    network = data.get("network", {})
    if isinstance(network.get("dir"), str):
        network["dir"] = Path(network["dir"]).name
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def settings_differ(stored: str, wanted: str, folder: Path) -> list[tuple[str, Any, Any]]:
    """The settings two ``run.toml`` texts of the run in ``folder`` give differently.

    Each as (dotted key, stored, wanted); a network folder compares as the folder it names
    from ``folder``, however written.
    """

    def flat(table: dict[str, Any], prefix: str = "") -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in table.items():
            if isinstance(value, dict):
                out.update(flat(value, f"{prefix}{key}."))
            else:
                out[f"{prefix}{key}"] = value
        return out

    a, b = flat(tomllib.loads(stored)), flat(tomllib.loads(wanted))
    for settings in (a, b):
        if isinstance(settings.get("network.dir"), str):
            settings["network.dir"] = str((folder / settings["network.dir"]).resolve())
    return [(k, a.get(k), b.get(k)) for k in sorted(a.keys() | b.keys()) if a.get(k) != b.get(k)]


def write_snapshot(folder: Path, actor: Actor, episodes: int, steps: int, wall: float) -> None:
    """Keep ``actor`` as ``folder/snapshots/policy_EPISODES.pt`` and index it.

    The index is rewritten whole (atomically) from the files present, so a snapshot taken
    after the last checkpoint of a killed run is simply taken again, identically, on resume.
    """
    (folder / SNAPSHOT_DIR).mkdir(exist_ok=True)
    name = f"policy_{episodes:07d}.pt"
    save_policy(actor, folder / SNAPSHOT_DIR / name)
    index = folder / SNAPSHOT_INDEX
    rows = read_snapshot_index(index) if index.exists() else []
    write_snapshot_index(
        index, [r for r in rows if r[0] < episodes] + [(episodes, steps, wall, name)]
    )


def write_snapshot_index(path: Path, rows: list[tuple[int, int, float, str]]) -> None:
    """Write a ``snapshots.csv`` whole (atomically) from :func:`read_snapshot_index`'s rows."""
    atomic_write_text(
        path,
        SNAPSHOT_HEADER
        + "\n"
        + "".join(f"{e},{st},{w:.3f},{SNAPSHOT_DIR}/{n}\n" for e, st, w, n in rows),
    )


def read_snapshot_index(path: Path) -> list[tuple[int, int, float, str]]:
    """Rows of a ``snapshots.csv``: (episodes trained, env steps, wall s, policy file name)."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a snapshots index (not UTF-8 text)") from None
    if not lines or lines[0] != SNAPSHOT_HEADER:
        raise ValueError(f"{path}: not a snapshots index (its first line is not {SNAPSHOT_HEADER})")
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        try:
            episode, step, wall, file = line.split(",")
            row = (int(episode), int(step), float(wall), Path(file).name)
        except ValueError:
            raise ValueError(
                f"{path}: line {number} {line[:40]!r} is not 'episode,step,wall_s,file'"
            ) from None
        if min(row[0], row[1]) < 0 or not math.isfinite(row[2]) or not row[3].endswith(".pt"):
            raise ValueError(f"{path}: line {number} {line[:40]!r}: out of range")
        rows.append(row)
    return rows


def _rate(outcomes: deque[bool]) -> float:
    return sum(outcomes) / len(outcomes) if outcomes else 0.0
