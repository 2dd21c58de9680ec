"""One writer per run folder: an OS file lock that every exit releases, SIGKILL included.

The lock is ``fcntl.flock`` on ``run.lock`` in the folder, which holds the writer's pid. The
kernel drops the lock when the process ends however it ends, so a killed run never leaves a
stale lock: the file may stay, the lock does not. Readers (``evaluate``, ``compare``) take no
lock. POSIX only, as SUMO's libsumo wheels are.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path
from typing import IO

LOCK_FILE = "run.lock"


def holds_run_files(folder: Path) -> bool:
    """Whether ``folder`` exists and holds anything but its lock file."""
    return folder.is_dir() and any(p.name != LOCK_FILE for p in folder.iterdir())


class FolderLockedError(RuntimeError):
    """Another process writes this run folder."""


class RunLock:
    """The write lock of one run folder; :meth:`acquire` is idempotent."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self._file: IO[str] | None = None

    @property
    def held(self) -> bool:
        """Whether this process holds the lock."""
        return self._file is not None

    def acquire(self) -> None:
        """Take the lock (the folder must exist), or raise naming the holder's pid."""
        if self._file is not None:
            return
        f = open(self.folder / LOCK_FILE, "a+")  # noqa: SIM115 - held for the run's life
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.seek(0)
            holder = f.read().strip() or "unknown"
            f.close()
            raise FolderLockedError(
                f"run folder {self.folder}: being written by pid {holder}; wait for that run "
                "to end, or pass another --out"
            ) from None
        except BaseException:
            f.close()
            raise
        f.seek(0)
        f.truncate()
        f.write(f"{os.getpid()}\n")
        f.flush()
        self._file = f

    def release(self) -> None:
        """Drop the lock (the file stays: removing it could let two writers lock two files)."""
        if self._file is not None:
            fcntl.flock(self._file.fileno(), fcntl.LOCK_UN)
            self._file.close()
            self._file = None
