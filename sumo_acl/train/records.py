"""What a training run writes as it goes: the per-episode CSV, TensorBoard, the progress bar."""

from __future__ import annotations

import csv
import gzip
import math
import os
import sys
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acl.atomic import atomic_write_text
from sumo_acl.curriculum import N_ARMS

#: TensorBoard event files, in this subfolder of the run folder.
TENSORBOARD_DIR = "tb"
METRICS_FILE = "metrics.csv"
#: The same file gzipped, as ``results/`` keeps finished runs (a quarter of the size).
METRICS_FILE_GZ = METRICS_FILE + ".gz"
COLUMNS = (
    "episode", "env", "n_sv", "task", "outcome", "return", "length", "time", "step",
    *(f"prob_{i}" for i in range(N_ARMS)), "wall_s",
)  # fmt: skip
#: Columns that depend on the machine's speed, not on the seed.
WALL_COLUMNS = ("wall_s",)


def metrics_row(
    episode: int, env: int, n_sv: int, task: str, outcome: str, ret: float, length: int,
    time: float, step: int, wall_s: float, probs: np.ndarray,
) -> dict[str, Any]:  # fmt: skip
    """One finished episode's row of :data:`COLUMNS`; ``probs`` the curriculum's after it."""
    return {
        "episode": episode, "env": env, "n_sv": n_sv, "task": task, "outcome": outcome,
        "return": ret, "length": length, "time": time, "step": step, "wall_s": wall_s,
        **{f"prob_{k}": float(p) for k, p in enumerate(probs)},
    }  # fmt: skip


#: Columns of whole numbers at least 0, and of finite numbers.
_COUNT_COLUMNS = ("episode", "env", "length", "step")
_NUMBER_COLUMNS = ("return", "time", "wall_s", *(f"prob_{i}" for i in range(N_ARMS)))


def read_metrics(path: str | Path, rows: int | None = None) -> list[dict[str, str]]:
    """The rows of a run's ``metrics.csv`` (or gzipped ``metrics.csv.gz``) as dicts of strings.

    Each row is checked (every column there, numbers finite, N_sv and outcome known), the
    first ``rows`` only where given (a resume drops the rest, which a kill may have cut): a
    broken file is one error naming it and the line.
    """
    path = Path(path)
    opener: Any = gzip.open if path.name.endswith(".gz") else open
    try:
        with opener(path, "rt", newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            header = tuple(reader.fieldnames or ())
            read = list(reader)
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError, EOFError, csv.Error) as err:
        kind = "not gzip" if isinstance(err, gzip.BadGzipFile) else type(err).__name__
        raise ValueError(f"{path}: cannot read it as a metrics file ({kind}: {err})") from None
    if header != COLUMNS:
        raise ValueError(f"{path}: not a metrics file (columns {list(header)[:4]}...; expected "
                         f"{', '.join(COLUMNS[:4])}, ...)")  # fmt: skip
    for line, row in enumerate(read[:rows] if rows is not None else read, start=2):
        _check_row(path, line, row)
    return read


def _check_row(path: Path, line: int, row: dict[str, Any]) -> None:
    """One row of a metrics file, or a ValueError naming the file, the line and the value."""
    from sumo_acl.sim.events import OUTCOMES

    if None in row or None in row.values():
        raise ValueError(f"{path}: line {line} is cut short or has extra fields (a torn write?)")
    problem = ""
    if row["outcome"] not in OUTCOMES:
        problem = f"outcome = {row['outcome']!r}: allowed: {', '.join(OUTCOMES)}"
    elif not _whole(row["n_sv"]) or int(row["n_sv"]) >= N_ARMS:
        problem = f"n_sv = {row['n_sv']!r}: must be in 0..{N_ARMS - 1}"
    for column in _COUNT_COLUMNS:
        if not problem and not _whole(row[column]):
            problem = f"{column} = {row[column]!r}: must be a whole number"
    for column in _NUMBER_COLUMNS:
        try:
            value = float(row[column])
        except ValueError:
            value = math.nan
        if not problem and not math.isfinite(value):
            problem = f"{column} = {row[column]!r}: must be a finite number"
    if problem:
        raise ValueError(f"{path}: line {line}: {problem}")


def metrics_path(folder: Path) -> Path | None:
    """The run folder's ``metrics.csv``, else its ``metrics.csv.gz``, else None."""
    for name in (METRICS_FILE, METRICS_FILE_GZ):
        if (folder / name).is_file():
            return folder / name
    return None


class MetricsCsv:
    """Appends one row per finished episode; on resume, cut back to the checkpoint's rows.

    Rows are flushed to disk at each checkpoint, before the checkpoint is written, so the file
    always holds at least the rows the last checkpoint counts; rows past it are dropped on resume.
    """

    def __init__(self, folder: Path, keep_rows: int | None) -> None:
        self.path = folder / METRICS_FILE
        if keep_rows is None or not self.path.exists():
            if keep_rows:
                raise RuntimeError(f"{self.path}: missing, but the checkpoint counts {keep_rows}")
            atomic_write_text(self.path, ",".join(COLUMNS) + "\n")
        else:
            with open(self.path, newline="") as f:
                lines = f.read().splitlines(keepends=True)
            if len(lines) < keep_rows + 1 or lines[0].rstrip("\r\n") != ",".join(COLUMNS):
                raise RuntimeError(
                    f"{self.path}: has {len(lines) - 1} rows, the checkpoint counts {keep_rows}"
                )
            atomic_write_text(self.path, "".join(lines[: keep_rows + 1]))
        self._file = open(self.path, "a", newline="")  # noqa: SIM115 -- open for the run
        self._writer = csv.writer(self._file)

    def write(self, row: dict[str, Any]) -> None:
        """Append one episode's row (keys: :data:`COLUMNS`)."""
        self._writer.writerow([_format(row[c]) for c in COLUMNS])

    def sync(self) -> None:
        """Flush the rows to disk."""
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        """Flush and close the file."""
        if not self._file.closed:
            self.sync()
            self._file.close()


def _format(value: Any) -> str:
    if isinstance(value, float):
        return repr(round(value, 6))
    return str(value)


class TensorBoard:
    """Scalars for TensorBoard under ``folder/tb``; resumed runs purge what came after."""

    def __init__(self, folder: Path, episodes_done: int) -> None:
        from torch.utils.tensorboard import SummaryWriter

        # Episode-indexed scalars restart cleanly: purge_step hides events past the checkpoint.
        self._writer = SummaryWriter(
            str(folder / TENSORBOARD_DIR), purge_step=episodes_done or None
        )

    def episode(self, row: dict[str, Any]) -> None:
        """One finished episode: its scalars as one event (one write, not one per scalar)."""
        from tensorboard.compat.proto.summary_pb2 import Summary

        scalars = [
            ("episode/return", row["return"]),
            ("episode/n_sv", row["n_sv"]),
            ("episode/success", float(row["outcome"] == "success")),
            *((f"curriculum/prob_{i}", row[f"prob_{i}"]) for i in range(N_ARMS)),
        ]
        summary = Summary(value=[Summary.Value(tag=t, simple_value=float(v)) for t, v in scalars])
        writer = self._writer.file_writer
        assert writer is not None  # SummaryWriter makes it at once
        writer.add_summary(summary, row["episode"])

    def fault(self, episode: int, faults: int) -> None:
        """A simulator fault cost an episode; ``faults`` so far."""
        self._writer.add_scalar("faults/discarded_episodes", faults, episode)

    def update(self, episode: int, stats: dict[str, float]) -> None:
        """One PPO update, indexed by the episodes finished when it ran."""
        for key, value in stats.items():
            self._writer.add_scalar(key, value, episode)

    def close(self) -> None:
        """Flush and close the event file."""
        self._writer.close()


class Progress:
    """A progress bar: episodes, recent success rate, arm probabilities, env steps/s."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        from tqdm import tqdm

        self._bar = tqdm(
            total=total, initial=done, unit="ep", disable=not enabled, dynamic_ncols=True,
            mininterval=0.5 if sys.stderr.isatty() else 30.0, file=sys.stderr,
        )  # fmt: skip
        self._recent: deque[bool] = deque(maxlen=100)

    def episode(self, success: bool, probs: np.ndarray, steps_per_s: float) -> None:
        """Advance by one finished episode."""
        self._recent.append(success)
        rate = sum(self._recent) / len(self._recent)
        p = " ".join(f"{x:.2f}" for x in probs)
        self._bar.set_postfix_str(
            f"success(100) {rate:.0%} | p {p} | {steps_per_s:.0f} steps/s", refresh=False
        )
        self._bar.update(1)

    def close(self) -> None:
        """End the bar."""
        self._bar.close()


def _whole(text: str) -> bool:
    """Whether ``text`` is a whole number at least 0 in ASCII digits."""
    return text.isascii() and text.isdigit()
