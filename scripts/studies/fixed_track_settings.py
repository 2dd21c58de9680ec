"""One-off (2026-12-24): give the committed fixed-track runs the run.toml and evals.toml missing.

Write ``run.toml`` and ``evals.toml`` into each committed fixed-track run folder of
``results/sumo`` and ``results/highway``, so that ``sumo-acl evaluate --policy
results/.../policy.pt`` tests the policy on the scenario it trained on (``scenarios/fixed.toml``)
without being told, and ``evaluate --snapshots`` knows what made the ``evals.csv`` there.

Those runs were committed before run folders kept these files. ``run.toml`` is what ``sumo-acl
train`` writes, with the settings of their commands (results/README.md): 20,000 episodes on
SUMO, 8000 on highway-env, one env, checkpoints and snapshots every 500 episodes, and the fixed
track's scenario; its first lines say it was reconstructed. ``evals.toml`` is what ``evaluate
--snapshots`` writes for the commands that made their curves: the run's own backend, seed 0,
N_sv 0..6, 50 episodes per N_sv on SUMO and 10 on highway-env.

    .venv/bin/python scripts/studies/fixed_track_settings.py
"""

from __future__ import annotations

import re
from pathlib import Path

from sumo_acl.atomic import atomic_write_text
from sumo_acl.curriculum import METHODS
from sumo_acl.envs import ENV_IDS
from sumo_acl.evaluation.curves import (
    EVALS_SETTINGS_FILE,
    snapshot_settings,
    snapshot_settings_text,
)
from sumo_acl.scenario import load_scenario
from sumo_acl.train import TrainConfig
from sumo_acl.train.trainer import run_config_text

ROOT = Path(__file__).resolve().parents[2]
EPISODES = {"sumo": 20000, "highway": 8000}
#: Test episodes per N_sv of each backend's committed snapshot evaluations.
CURVE_EPISODES = {"sumo": 50, "highway": 10}
HEADER = (
    "# Reconstructed 2026-12-24 by scripts/studies/fixed_track_settings.py: this run was\n"
    "# committed before run folders kept their run.toml; the scenario is scenarios/fixed.toml.\n"
)


def main() -> None:
    """Write every committed fixed-track run's ``run.toml`` and ``evals.toml``; say how many."""
    scenario = load_scenario(ROOT / "scenarios" / "fixed.toml")
    written = 0
    for backend, episodes in EPISODES.items():
        for method in METHODS:
            for folder in sorted((ROOT / "results" / backend / method).glob("seed*")):
                seed = int(re.fullmatch(r"seed(\d+)", folder.name)[1])  # type: ignore[index]
                config = TrainConfig(method, backend, episodes, seed)
                atomic_write_text(
                    folder / "run.toml", HEADER + run_config_text(config, scenario, folder)
                )
                made = snapshot_settings(
                    ENV_IDS[backend], scenario, range(7), CURVE_EPISODES[backend], 0
                )
                atomic_write_text(folder / EVALS_SETTINGS_FILE, snapshot_settings_text(made))
                written += 1
    print(f"run.toml and {EVALS_SETTINGS_FILE} written into {written} run folders")


if __name__ == "__main__":
    main()
