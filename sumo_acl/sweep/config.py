"""The sweep file: which runs to train and which evaluations to make of them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from sumo_acl.curriculum import METHODS
from sumo_acl.scenario.schema import MAX_EPISODES
from sumo_acl.typedconfig import ConfigError, load_file, read_toml, setting

Method = Literal[
    "rd-acppo-exp", "rd-acppo-equal", "random-cppo", "manual-cppo", "fixed-ppo", "rd-acppo-lp"
]
BackendName = Literal["sumo", "highway"]
assert set(METHODS) == set(Method.__args__)  # type: ignore[attr-defined]


@dataclass(frozen=True)
class TrainSweep:
    """Training runs: every method x seed x backend x scenario."""

    methods: tuple[Method, ...] = METHODS  # type: ignore[assignment]
    seeds: tuple[int, ...] = setting((0, 1, 2), ge=0, le=2**32 - 1)
    backends: tuple[BackendName, ...] = ("sumo",)
    episodes: int = setting(20000, ge=1, le=MAX_EPISODES)
    checkpoint_every: int = setting(500, ge=1, le=MAX_EPISODES)
    highway_methods: tuple[Method, ...] = ()
    """The methods trained on highway-env (when ``backends`` has it), a subset of ``methods``;
    empty: all of them. highway-env steps about 10x slower than SUMO."""
    highway_episodes: int = setting(0, ge=0, le=MAX_EPISODES)
    """Episodes per highway-env run (the paper trains 8000 there); 0: ``episodes``."""

    def episodes_on(self, backend: str) -> int:
        """The episodes of each run trained on ``backend``."""
        if backend == "highway" and self.highway_episodes:
            return self.highway_episodes
        return self.episodes

    def methods_on(self, backend: str) -> tuple[str, ...]:
        """The methods trained on ``backend``."""
        if backend == "highway" and self.highway_methods:
            return tuple(m for m in self.methods if m in self.highway_methods)
        return tuple(self.methods)


@dataclass(frozen=True)
class EvalSweep:
    """Evaluations of every trained run on each backend, one shard per N_sv."""

    backends: tuple[BackendName, ...] = ("sumo",)
    """Backends to test on; empty: no evaluation."""
    episodes: int = setting(200, ge=1, le=MAX_EPISODES)
    """Test episodes per N_sv."""
    n_sv: tuple[int, ...] = setting((0, 1, 2, 3, 4, 5, 6), ge=0, le=6)
    seed: int = setting(0, ge=0, le=2**32 - 1)
    """Evaluation seed, as ``sumo-acl evaluate --seed``."""
    ssm: bool = True
    """SUMO's safety measures in SUMO evaluations, as ``sumo-acl evaluate`` without --no-ssm."""


@dataclass(frozen=True)
class SweepConfig:
    """A whole sweep; the output folders are those of the sequential commands."""

    out: str = "runs/sweep"
    """Root folder: runs in OUT/SCENARIO/BACKEND/METHOD/seedS, evaluations in .../eval/BACKEND."""
    scenarios: tuple[str, ...] = ("scenarios/paper.toml",)
    """Scenario files, relative to the sweep file."""
    retries: int = setting(2, ge=0, le=100)
    """Attempts after the first for a failed task (a crashed worker or simulator)."""
    train: TrainSweep = TrainSweep()
    evaluate: EvalSweep = EvalSweep()

    def __post_init__(self) -> None:
        for name, values in (
            ("train.methods", self.train.methods),
            ("train.seeds", self.train.seeds),
            ("scenarios", self.scenarios),
        ):
            if not values:
                raise ConfigError(f"{name}: empty; name at least one")
        for name, values in (
            ("train.methods", self.train.methods),
            ("train.seeds", self.train.seeds),
            ("train.backends", self.train.backends),
            ("train.highway_methods", self.train.highway_methods),
            ("evaluate.backends", self.evaluate.backends),
            ("evaluate.n_sv", self.evaluate.n_sv),
        ):
            twice = [v for v in dict.fromkeys(values) if values.count(v) > 1]
            if twice:  # the same run twice would be trained twice into one folder
                raise ConfigError(f"{name} = {list(values)}: {twice[0]!r} given twice")
        extra = [m for m in self.train.highway_methods if m not in self.train.methods]
        if extra:
            raise ConfigError(
                f"train.highway_methods: {', '.join(extra)} not in train.methods; allowed: "
                + ", ".join(self.train.methods)
            )
        stems = [Path(s).stem for s in self.scenarios]
        if len(set(stems)) != len(stems):
            raise ConfigError(f"scenarios {list(self.scenarios)}: file names must differ")


def load_sweep(path: str | Path) -> SweepConfig:
    """Read a sweep file; scenario paths and ``out`` are taken relative to it."""
    path = Path(path)
    config = load_file(SweepConfig, path)
    # A sweep must say what it runs: an empty or partial file would otherwise start the
    # default full sweep (6 methods x 3 seeds x 20,000 episodes).
    train = read_toml(path).get("train", {})
    unnamed = [k for k in ("methods", "seeds", "episodes") if k not in train]
    if unnamed:
        raise ConfigError(
            f"{path}: [train] must name {', '.join(unnamed)} (what the sweep runs); see "
            "scripts/sweep_paper.toml"
        )
    base = path.resolve().parent

    def resolve(p: str) -> str:
        return str((base / p).resolve())

    from dataclasses import replace

    from sumo_acl.scenario import load_scenario

    config = replace(
        config, out=resolve(config.out), scenarios=tuple(resolve(s) for s in config.scenarios)
    )
    out = Path(config.out)
    blocker = next((p for p in (out, *out.parents) if p.exists()), None)
    if blocker is not None and not blocker.is_dir():
        raise ConfigError(f"{path}: out = {config.out}: {blocker} is a file, not a folder")
    for scenario in config.scenarios:  # every one loads before any task is dispatched
        try:
            load_scenario(scenario)
        except FileNotFoundError as err:
            raise ConfigError(f"{path}: scenarios: {err}") from None
        except ConfigError as err:
            raise ConfigError(f"{path}: scenarios: {err}") from None
    return config
