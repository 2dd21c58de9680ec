"""The fixed-traffic track's scenario, for tests of mechanics that the steady default hides."""

from __future__ import annotations

from pathlib import Path

from sumo_acl.scenario import Scenario, load_scenario

#: scenarios/fixed.toml: fixed traffic, the goal near the end of the exit arm, the 8 x 6
#: observation (vehicles and the clock), no action mask.
FIXED_TOML = Path(__file__).resolve().parent.parent / "scenarios" / "fixed.toml"


def load_fixed() -> Scenario:
    """scenarios/fixed.toml, loaded."""
    return load_scenario(FIXED_TOML)
