"""Files and folders that are never half-written: built beside the target, then renamed.

A crash or a SIGKILL at any moment leaves either the old file (folder) or the new one, plus at
worst a hidden ``.NAME.*`` temporary, which a resumed run removes.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import tempfile
from collections.abc import Callable, Collection
from pathlib import Path

from sumo_acl.typedconfig import ConfigError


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


def is_temporary_of(name: str, targets: Collection[str]) -> bool:
    """Whether ``name`` is the temporary an atomic write of one of ``targets`` leaves."""
    return any(name.startswith(_prefix(Path(t))) for t in targets)


def remove_leftovers(path: Path) -> None:
    """Delete the temporaries a write of ``path`` left when its process was killed mid-write."""
    for tmp in path.parent.glob(_prefix(path) + "*"):
        tmp.unlink(missing_ok=True)


def remove_leftovers_in(folder: Path) -> None:
    """Delete every temporary that atomic writes into ``folder`` left (all its hidden files)."""
    for tmp in folder.glob(".*.*"):
        if tmp.is_file():
            tmp.unlink(missing_ok=True)


def check_out(out: Path, holds: str, ours: Callable[[Path], bool]) -> None:
    """Refuse, in one line and before any work, an ``--out`` a command cannot make its folder.

    ``out`` may be missing (with a writable nearest existing folder above it), empty, or a
    folder ``ours`` accepts (one the command made before, which it replaces whole); ``holds``
    names what such a folder holds, for the message.
    """
    out = Path(out)
    if out.name in ("", ".", ".."):
        raise ConfigError(f"--out {str(out)!r}: give a folder of its own, not {out.resolve()}")
    if out.is_symlink():
        raise ConfigError(f"--out {out}: a symbolic link; give the folder itself")
    existing = next(p for p in (out, *out.parents) if p.exists() or p == p.parent)
    if existing == out:
        if not out.is_dir():
            raise ConfigError(f"--out {out}: exists and is not a folder")
        if any(out.iterdir()) and not ours(out):
            raise ConfigError(
                f"--out {out}: a folder that holds other files than {holds}; give a new or "
                "empty folder (this command replaces its folder whole)"
            )
        existing = out.parent
    elif not existing.is_dir():
        raise ConfigError(f"--out {out}: {existing} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise ConfigError(f"--out {out}: cannot write in {existing}")


class FolderSwap:
    """A folder built beside ``out`` and put in its place whole: :meth:`commit` or :meth:`discard`.

    The temporary folder is made at once, so that an ``out`` that cannot be written is found
    before the work, not after it. On commit a new ``out`` is renamed into place, and an
    existing one is exchanged with it in one step where the system can (Linux's
    ``renameat2(RENAME_EXCHANGE)``) and by two renames otherwise; either way a reader sees the
    old folder or the new one, never a mix.
    """

    def __init__(self, out: Path) -> None:
        self.out = Path(out)
        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.tmp = build_folder(self.out, "new")
        self.committed = False

    def commit(self) -> None:
        """Put the built folder in ``out``'s place; the old one (if any) is removed."""
        self.committed = True
        if not self.out.exists():
            os.rename(self.tmp, self.out)
            return
        if not _exchange(self.tmp, self.out):
            old = self.out.with_name(f".{self.out.name}.old-{os.getpid()}")
            os.rename(self.out, old)
            os.rename(self.tmp, self.out)
            self.tmp = old
        shutil.rmtree(self.tmp, ignore_errors=True)  # the old folder, now

    def discard(self) -> None:
        """Drop the built folder, ``out`` staying as it was; nothing once committed."""
        if not self.committed:
            shutil.rmtree(self.tmp, ignore_errors=True)


def build_folder(out: Path, kind: str) -> Path:
    """A new hidden folder ``.OUT.KIND-PID-*`` beside ``out`` to build it in.

    What builds of ``out`` by processes no longer alive left (a killed command's) is deleted
    first. The folder gets a new folder's permissions: mkdtemp's 0700 would hide it, once
    renamed into place, from other users.
    """
    for tmp in out.parent.glob(f".{out.name}.{kind}-*-*"):
        pid = tmp.name.removeprefix(f".{out.name}.{kind}-").split("-")[0]
        if pid.isdigit() and not _alive(int(pid)):
            shutil.rmtree(tmp, ignore_errors=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.{kind}-{os.getpid()}-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    tmp.chmod(0o777 & ~umask)
    return tmp


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process
    return True


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux renameat2); False where the system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                          ctypes.c_uint]  # fmt: skip
    at_fdcwd, rename_exchange = -100, 2
    return renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0
