"""Locate the SUMO binaries shipped by the installed ``eclipse-sumo`` wheel.

Users never set SUMO_HOME: it is taken from the wheel, and passed explicitly to the binaries
we start, because importing libsumo first points SUMO_HOME at a data-only folder.
"""

from __future__ import annotations

import os
from pathlib import Path

INSTALL_HINT = "install it with: pip install 'eclipse-sumo~=1.28.0'"


class SumoNotFoundError(RuntimeError):
    """The SUMO binaries are not installed where the eclipse-sumo wheel puts them."""


def sumo_home() -> Path:
    """The eclipse-sumo installation folder (the one holding ``bin/netconvert``)."""
    try:
        import sumo  # the eclipse-sumo wheel's package
    except ImportError:
        raise SumoNotFoundError(f"eclipse-sumo is not installed; {INSTALL_HINT}") from None
    home = Path(sumo.SUMO_HOME)
    if not (home / "bin").is_dir():
        raise SumoNotFoundError(f"eclipse-sumo at {home} has no bin/ folder; {INSTALL_HINT}")
    return home


def binary(name: str) -> Path:
    """Path of a SUMO binary such as ``netconvert``, ``sumo`` or ``sumo-gui``."""
    path = sumo_home() / "bin" / name
    if os.name == "nt":
        path = path.with_suffix(".exe")
    if not path.is_file():
        raise SumoNotFoundError(f"{name} not found in {path.parent}; {INSTALL_HINT}")
    return path


def subprocess_env() -> dict[str, str]:
    """The environment for a SUMO binary: ours, with SUMO_HOME set to the wheel's folder."""
    env = dict(os.environ)
    env["SUMO_HOME"] = str(sumo_home())
    return env
