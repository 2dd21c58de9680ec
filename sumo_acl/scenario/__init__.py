"""Scenario files: TOML -> validated, frozen :class:`Scenario` settings."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from sumo_acl.scenario.schema import MAX_SV, Scenario
from sumo_acl.typedconfig import ConfigError, load_file

__all__ = ["MAX_SV", "ConfigError", "Scenario", "default_scenario_path", "load_scenario"]

_REPO_ROOT = Path(__file__).resolve().parents[2]


def default_scenario_path() -> Path:
    """``scenarios/paper.toml`` of this checkout."""
    path = _REPO_ROOT / "scenarios" / "paper.toml"
    if not path.is_file():
        raise FileNotFoundError(
            f"default scenario {path} not found; pass a scenario file explicitly"
        )
    return path


def load_scenario(path: str | Path | None = None) -> Scenario:
    """Load and validate a scenario file (default ``scenarios/paper.toml``).

    The network folder is resolved against the scenario file's folder. The file must name
    every section and setting: the library's defaults are not the paper scenario's, so a left
    out value would silently be another experiment.
    """
    path = Path(path) if path is not None else default_scenario_path()
    scenario = load_file(Scenario, path, complete="scenarios/paper.toml")
    net_dir = (path.resolve().parent / scenario.network.dir).resolve()
    return dataclasses.replace(
        scenario, network=dataclasses.replace(scenario.network, dir=str(net_dir))
    )
