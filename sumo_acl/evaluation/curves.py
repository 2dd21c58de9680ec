"""Learning curves from real test episodes: each policy snapshot of a run, tested greedily.

``sumo-acl evaluate --snapshots RUN_DIR`` tests every policy in ``RUN_DIR/snapshots.csv`` on
the same test scenes (``episodes`` per N_sv, seeds outside the training range) and writes
``RUN_DIR/evals.csv``: one row per snapshot and N_sv with the outcome counts. Snapshots run in
parallel worker processes (libsumo: one simulation per process); the file is rewritten after
each finished snapshot, so a stopped evaluation resumes with the snapshots still missing.
"""

from __future__ import annotations

import csv
import io
import multiprocessing as mp
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from sumo_acl.atomic import atomic_write_text
from sumo_acl.sim.events import OUTCOMES
from sumo_acl.typedconfig import read_toml

EVALS_FILE = "evals.csv"
#: What made a run's ``evals.csv``: a re-run with other settings is refused, never mixed in.
EVALS_SETTINGS_FILE = "evals.toml"
EVAL_COLUMNS = ("episode", "step", "wall_s", "n_sv", "episodes", *OUTCOMES, "mean_success_time")


@dataclass(frozen=True)
class CurvePoint:
    """The outcome counts of one snapshot at one N_sv."""

    episode: int
    """Training episodes behind the snapshot."""
    step: int
    """Env steps behind the snapshot."""
    wall_s: float
    n_sv: int
    episodes: int
    counts: dict[str, int]
    mean_success_time: float | None


@dataclass(frozen=True)
class _Job:
    policy: str
    episode: int
    step: int
    wall_s: float
    env_id: str
    scenario: object
    n_sv: tuple[int, ...]
    episodes: int
    seed: int


def _run(job: _Job) -> list[CurvePoint]:
    import torch

    from sumo_acl.evaluation.episodes import evaluate, summarize
    from sumo_acl.ppo import load_policy

    torch.set_num_threads(1)
    actor = load_policy(job.policy)
    records = evaluate(actor, job.env_id, job.scenario, job.n_sv, job.episodes, job.seed)  # type: ignore[arg-type]
    return [
        CurvePoint(
            job.episode,
            job.step,
            job.wall_s,
            s.n_sv,
            s.episodes,
            {o: s.rates[o].k for o in OUTCOMES},
            s.mean_success_time,
        )
        for s in summarize(records)
    ]


def read_evals(path: Path) -> list[CurvePoint]:
    """The points of an ``evals.csv``."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != EVAL_COLUMNS:
            raise ValueError(f"{path}: not an evals file (columns {reader.fieldnames})")
        return [
            CurvePoint(
                int(r["episode"]), int(r["step"]), float(r["wall_s"]), int(r["n_sv"]),
                int(r["episodes"]), {o: int(r[o]) for o in OUTCOMES},
                float(r["mean_success_time"]) if r["mean_success_time"] else None,
            )
            for r in reader
        ]  # fmt: skip


def _write(path: Path, points: Sequence[CurvePoint]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(EVAL_COLUMNS)
    for p in sorted(points, key=lambda p: (p.episode, p.n_sv)):
        t = "" if p.mean_success_time is None else repr(round(p.mean_success_time, 4))
        w.writerow([p.episode, p.step, repr(round(p.wall_s, 3)), p.n_sv, p.episodes,
                    *(p.counts[o] for o in OUTCOMES), t])  # fmt: skip
    atomic_write_text(path, buf.getvalue())


def snapshot_settings(
    env_id: str, scenario: object, n_sv: Sequence[int], episodes: int, seed: int
) -> dict[str, object]:
    """Everything that defines a run's snapshot evaluations, as ``evals.toml`` keeps it.

    The scenario as a digest of its settings and its network's name (not the folder's path,
    which differs between machines).
    """
    import dataclasses
    import hashlib

    from sumo_acl.typedconfig import dumps

    network = scenario.network  # type: ignore[attr-defined]
    plain = dataclasses.replace(scenario, network=dataclasses.replace(network, dir=""))  # type: ignore[call-overload]
    return {
        "backend": env_id,
        "seed": seed,
        "n_sv": list(n_sv),
        "episodes": episodes,
        "network": Path(network.dir).name,
        "scenario": hashlib.sha256(dumps(plain).encode()).hexdigest()[:16],
    }


def snapshot_settings_text(values: dict[str, object]) -> str:
    """``evals.toml`` of :func:`snapshot_settings`."""
    import json

    # Strings, integers and integer lists: their JSON is their TOML.
    lines = "".join(f"{k} = {json.dumps(v)}\n" for k, v in values.items())
    return "# sumo-acl snapshot evaluations: what made evals.csv beside this file\n" + lines


def evaluate_snapshots(
    run: Path,
    env_id: str,
    scenario: object,
    n_sv: Sequence[int],
    episodes: int,
    seed: int,
    jobs: int = 1,
    on_snapshot: Callable[[int], None] | None = None,
) -> Path:
    """Test each snapshot of ``run`` not yet in its ``evals.csv``; returns the file."""
    from sumo_acl.train.trainer import SNAPSHOT_DIR, SNAPSHOT_INDEX, read_snapshot_index

    index = run / SNAPSHOT_INDEX
    if not index.is_file():
        raise FileNotFoundError(
            f"{index}: no snapshots in this run folder (train with --snapshot-every)"
        )
    out = run / EVALS_FILE
    points = read_evals(out) if out.is_file() else []
    wanted = snapshot_settings(env_id, scenario, n_sv, episodes, seed)
    sidecar = run / EVALS_SETTINGS_FILE
    if points:
        if not sidecar.is_file():
            raise ValueError(
                f"{out}: its settings are unknown (no {EVALS_SETTINGS_FILE} beside it); delete it "
                "to evaluate anew"
            )
        made = read_toml(sidecar)
        differ = [k for k in wanted if made.get(k) != wanted[k]]
        if differ:
            listed = "; ".join(f"{k} = {made.get(k)!r} there, {wanted[k]!r} here" for k in differ)
            raise ValueError(
                f"{out}: made with other settings ({listed}); delete it and {sidecar.name} to "
                "evaluate anew"
            )
    have = {p.episode for p in points}
    todo = [
        _Job(
            str(run / SNAPSHOT_DIR / name),
            e,
            step,
            wall,
            env_id,
            scenario,
            tuple(n_sv),
            episodes,
            seed,
        )
        for e, step, wall, name in read_snapshot_index(index)
        if e not in have
    ]
    if not todo:
        return out

    def keep(result: list[CurvePoint]) -> None:
        if not points:  # the first points: what made them goes beside them, not before
            atomic_write_text(sidecar, snapshot_settings_text(wanted))
        points.extend(result)
        _write(out, points)
        if on_snapshot is not None:
            on_snapshot(result[0].episode)

    if jobs == 1:
        for result in map(_run, todo):
            keep(result)
        return out
    # spawn: a forked child would inherit this process's torch threads and any SUMO.
    with mp.get_context("spawn").Pool(min(jobs, len(todo))) as pool:
        for result in pool.imap_unordered(_run, todo):
            keep(result)
    return out
