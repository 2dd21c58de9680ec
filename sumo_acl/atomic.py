"""Files that are never half-written: write a temporary file beside the target, then rename.

A crash or a SIGKILL at any moment leaves either the old file or the new one, plus at worst a
hidden ``.NAME.*`` temporary, which a resumed run removes.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path


def _prefix(path: Path) -> str:
    return f".{path.name}."


def atomic_write(path: Path, write: Callable[[Path], object]) -> None:
    """Call ``write`` on a temporary file next to ``path``, then rename it to ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=_prefix(path), suffix=path.suffix, dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        write(tmp)
        # mkstemp makes the file private; give it the permissions of a normal new file.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (newlines as given)."""
    atomic_write(path, lambda tmp: tmp.write_text(text, newline=""))


def remove_leftovers(path: Path) -> None:
    """Delete the temporaries a write of ``path`` left when its process was killed mid-write."""
    for tmp in path.parent.glob(_prefix(path) + "*"):
        tmp.unlink(missing_ok=True)


def remove_leftovers_in(folder: Path) -> None:
    """Delete every temporary that atomic writes into ``folder`` left (all its hidden files)."""
    for tmp in folder.glob(".*.*"):
        if tmp.is_file():
            tmp.unlink(missing_ok=True)
