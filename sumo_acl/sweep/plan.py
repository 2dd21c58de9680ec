"""A sweep as jobs: training runs and evaluation shards, with where each one's output goes."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import torch

from sumo_acl.evaluation.output import EVAL_FILES
from sumo_acl.sweep.config import SweepConfig


@dataclass(frozen=True)
class TrainJob:
    """One training run, as ``sumo-acl train`` would do it."""

    scenario: str
    backend: str
    method: str
    seed: int
    episodes: int
    checkpoint_every: int
    folder: str

    @property
    def name(self) -> str:
        """Short label for progress lines."""
        return f"train {Path(self.scenario).stem}/{self.backend}/{self.method}/seed{self.seed}"


@dataclass(frozen=True)
class EvalJob:
    """One evaluation of a run's policy on a backend, as ``sumo-acl evaluate`` would do it."""

    run: TrainJob
    backend: str
    n_sv: tuple[int, ...]
    episodes: int
    seed: int
    ssm: bool
    folder: str

    @property
    def name(self) -> str:
        """Short label for progress lines."""
        return f"evaluate {self.run.name.removeprefix('train ')} on {self.backend}"


@dataclass(frozen=True)
class EvalShard:
    """The part of an evaluation at one N_sv: the unit of work a worker gets."""

    job: EvalJob
    n_sv: int

    @property
    def name(self) -> str:
        """Short label for progress lines."""
        return f"{self.job.name}, N_sv = {self.n_sv}"


def plan(config: SweepConfig) -> tuple[list[TrainJob], list[EvalJob]]:
    """Every training run and evaluation the sweep names, in a fixed order."""
    runs, evals = [], []
    root = Path(config.out)
    t, e = config.train, config.evaluate
    for scenario in config.scenarios:
        stem = Path(scenario).stem
        for backend in t.backends:
            for method in t.methods_on(backend):
                for seed in t.seeds:
                    folder = root / stem / backend / method / f"seed{seed}"
                    run = TrainJob(
                        scenario, backend, method, seed, t.episodes_on(backend),
                        t.checkpoint_every, str(folder),
                    )  # fmt: skip
                    runs.append(run)
                    for eval_backend in e.backends:
                        out = root / stem / "eval" / eval_backend / backend / method / f"seed{seed}"
                        evals.append(
                            EvalJob(
                                run,
                                eval_backend,
                                e.n_sv,
                                e.episodes,
                                e.seed,
                                e.ssm and eval_backend == "sumo",
                                str(out),
                            )
                        )
    return runs, evals


def train_complete(job: TrainJob) -> bool:
    """Whether the run has its final checkpoint."""
    path = Path(job.folder) / "checkpoint.pt"
    if not path.is_file():
        return False
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception:
        return False  # torn or foreign: redo from what is there
    return bool(state.get("complete")) and state.get("episodes") == job.episodes


def eval_complete(job: EvalJob) -> bool:
    """Whether the evaluation folder has all its files."""
    return all((Path(job.folder) / name).is_file() for name in EVAL_FILES)
