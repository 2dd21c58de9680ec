"""The files of an evaluation folder: every episode, the per-N_sv summary, the settings.

``episodes.csv`` has one row per test episode (for reanalysis), ``summary.csv`` one row per
N_sv, ``eval.toml`` the command's settings and where the policy came from. All are written
atomically (a temporary file, then a rename).
"""

from __future__ import annotations

import csv
import io
import math
import re
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from sumo_acl.atomic import atomic_write_text, is_temporary_of
from sumo_acl.curriculum import METHODS
from sumo_acl.envs import ENV_IDS
from sumo_acl.evaluation.episodes import EpisodeRecord, SafetySummary, Summary, kept, summarize
from sumo_acl.evaluation.paper import LEARNER_MARK
from sumo_acl.scenario.schema import MAX_SV as MAX_N_SV
from sumo_acl.sim.events import OUTCOMES
from sumo_acl.typedconfig import ConfigError, dumps, load, read_toml

if TYPE_CHECKING:
    from sumo_acl.scenario import Scenario

if sys.version_info >= (3, 11):
    pass
else:  # pragma: no cover
    pass

EPISODES_FILE = "episodes.csv"
SUMMARY_FILE = "summary.csv"
SETTINGS_FILE = "eval.toml"
#: The files of an evaluation folder (``eval.toml`` written last marks it complete).
EVAL_FILES = (EPISODES_FILE, SUMMARY_FILE, SETTINGS_FILE)
EPISODE_COLUMNS = ("n_sv", "task", "seed", "outcome", "time", "return", "min_ttc", "min_pet",
                   "hard_braking")  # fmt: skip
#: The columns of an episodes file written before the hard-braking measure: it still loads.
OLD_EPISODE_COLUMNS = EPISODE_COLUMNS[:-1]
#: The training run's settings file (see ``sumo_acl.train``).
RUN_CONFIG_FILE = "run.toml"


@dataclass(frozen=True)
class EvalSettings:
    """What an evaluation ran, written to ``eval.toml``."""

    policy: str
    backend: str
    """The backend the policy was tested on."""
    episodes: int
    """Test episodes per N_sv."""
    n_sv: tuple[int, ...]
    seed: int
    """Evaluation seed; the env seeds derive from it and lie outside the training range."""
    ssm: bool
    scenario: str
    method: str | None = None
    """The training method, if the policy sits in a run or results folder."""
    train_seed: int | None = None
    train_backend: str | None = None
    wall_s: float | None = None
    """Wall-clock time of the evaluation, s."""
    driver: str | None = None
    """The reference driver tested instead of a policy (see ``sumo_acl.drivers``), if any."""
    split: str = "test"
    """"test" scenes, or "validation" scenes of the training range (tuning only)."""
    network: str | None = None
    """The network folder tested on, when ``--network`` replaced the scenario's."""
    traffic: str = "fixed"
    """The traffic mode tested in (``[traffic] mode``: "fixed" or "steady")."""
    train_network: str | None = None
    """The folder name of the network or junction family the policy trained on, if known."""


def _csv_text(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([[_cell(v) for v in row] for row in rows])
    return buf.getvalue()


def _cell(value: Any) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""  # empty: not measured
    if isinstance(value, float):
        return repr(kept(value))
    return str(value)


def _float(text: str) -> float:
    return float(text) if text else math.nan


def write_episodes(path: Path, records: Sequence[EpisodeRecord]) -> None:
    """One row per episode; empty cells where a measure was not taken."""
    rows = [
        (r.n_sv, r.task, r.seed, r.outcome, r.time, r.ret, r.min_ttc, r.min_pet, r.hard_braking)
        for r in records
    ]
    atomic_write_text(path, _csv_text(EPISODE_COLUMNS, rows))


def read_episodes(path: Path, settings: EvalSettings | None = None) -> list[EpisodeRecord]:
    """The records of an ``episodes.csv`` (one without ``hard_braking``: None there).

    Each row is checked, and with ``settings`` (its ``eval.toml``) the rows must be the
    episodes it says were run: each N_sv's, as many, each seed once. A hand-edited or torn
    file is one error naming it and the line.
    """
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            if tuple(reader.fieldnames or ()) not in (EPISODE_COLUMNS, OLD_EPISODE_COLUMNS):
                raise ValueError(f"{path}: not an episodes file (columns {reader.fieldnames})")
            records = [_checked_record(path, line, r) for line, r in enumerate(reader, start=2)]
    except (UnicodeDecodeError, csv.Error) as err:
        raise ValueError(f"{path}: not an episodes file ({err})") from None
    if settings is not None:
        _check_episodes_of(path, records, settings)
    return records


def _checked_record(path: Path, line: int, r: dict[str, Any]) -> EpisodeRecord:
    if None in r or None in r.values():
        raise ValueError(f"{path}: line {line} is cut short or has extra fields")
    try:
        record = _record(r)
    except ValueError as err:
        raise ValueError(f"{path}: line {line}: {err}") from None
    problem = ""
    if record.outcome not in OUTCOMES:
        problem = f"outcome = {record.outcome!r}: allowed: {', '.join(OUTCOMES)}"
    elif not 0 <= record.n_sv <= MAX_N_SV:
        problem = f"n_sv = {record.n_sv}: must be in 0..{MAX_N_SV}"
    elif record.task not in ("left", "straight", "right"):
        problem = f"task = {record.task!r}: allowed: 'left', 'straight', 'right'"
    elif not (math.isfinite(record.time) and record.time >= 0 and math.isfinite(record.ret)):
        problem = f"time = {r['time']}, return = {r['return']}: must be finite (time >= 0)"
    if problem:
        raise ValueError(f"{path}: line {line}: {problem}")
    return record


def _check_episodes_of(
    path: Path, records: Sequence[EpisodeRecord], settings: EvalSettings
) -> None:
    """The records must fit what ``settings`` ran: its N_sv, at most its episodes, seeds once.

    At most, not exactly: an N_sv cell with fewer episodes is still an evaluation (the report's
    pooled rates weigh it so), while more, or a seed twice, is rows copied in.
    """
    for n in sorted({r.n_sv for r in records}):
        seeds = [r.seed for r in records if r.n_sv == n]
        twice = len(seeds) - len(set(seeds))
        if n not in settings.n_sv or len(seeds) > settings.episodes or twice:
            said = f"{settings.episodes} at N_sv {list(settings.n_sv)}"
            raise ValueError(
                f"{path}: {len(seeds)} episodes at N_sv = {n}"
                + (f" ({twice} seeds twice)" if twice else "")
                + f"; its {SETTINGS_FILE} says {said}: not the evaluation it ran"
            )


def _record(r: dict[str, str]) -> EpisodeRecord:
    return EpisodeRecord(
        int(r["n_sv"]), r["task"], int(r["seed"]), r["outcome"], float(r["time"]),
        float(r["return"]), _float(r["min_ttc"]), _float(r["min_pet"]),
        hard_braking=int(r["hard_braking"]) if r.get("hard_braking") else None,
    )  # fmt: skip


def summary_columns() -> tuple[str, ...]:
    """Columns of ``summary.csv``: rates as fractions with Wilson 95% bounds.

    ``hard_brakes``: the mean number of SVs per episode the EV made brake hard.
    """
    cols = ["n_sv", "episodes"]
    for o in OUTCOMES:
        cols += [f"{o}_k", o, f"{o}_low", f"{o}_high"]
    cols.append("mean_success_time")
    for m in ("ttc", "pet"):
        cols += [f"{m}_measured", f"{m}_median", f"{m}_conflict", f"{m}_conflict_low",
                 f"{m}_conflict_high"]  # fmt: skip
    cols.append("hard_brakes")
    return tuple(cols)


def _safety_cells(m: SafetySummary | None) -> list[Any]:
    if m is None:
        return [None] * 5
    c = m.conflicts
    return [m.measured, m.median, c.value, c.low, c.high]


def write_summary(path: Path, summaries: Sequence[Summary]) -> None:
    """One row per N_sv (empty cells where a measure was not taken)."""
    rows = []
    for s in summaries:
        row: list[Any] = [s.n_sv, s.episodes]
        for o in OUTCOMES:
            r = s.rates[o]
            row += [r.k, r.value, r.low, r.high]
        row.append(s.mean_success_time)
        row += _safety_cells(s.ttc) + _safety_cells(s.pet)
        row.append(s.hard_braking)
        rows.append(row)
    atomic_write_text(path, _csv_text(summary_columns(), rows))


def write_settings(path: Path, settings: EvalSettings) -> None:
    """``eval.toml``."""
    atomic_write_text(path, "# sumo-acl evaluation\n" + dumps(settings))


def is_evaluation_folder(folder: Path) -> bool:
    """Whether ``folder`` holds nothing but an evaluation's files (and their temporaries).

    Anything else, hidden entries such as ``.git`` included, makes it someone else's folder,
    which ``evaluate`` must not replace.
    """
    return all(
        p.name in EVAL_FILES or is_temporary_of(p.name, EVAL_FILES) for p in Path(folder).iterdir()
    )


def write_evaluation(
    folder: Path, records: Sequence[EpisodeRecord], settings: EvalSettings
) -> list[Summary]:
    """The three files of an evaluation folder; ``eval.toml`` last, so it marks completion."""
    summaries = summarize(records, ssm=settings.ssm)
    write_episodes(folder / EPISODES_FILE, records)
    write_summary(folder / SUMMARY_FILE, summaries)
    write_settings(folder / SETTINGS_FILE, settings)
    return summaries


def read_settings(path: Path) -> EvalSettings:
    """An ``eval.toml`` back as :class:`EvalSettings`."""
    data = read_toml(path)
    try:
        settings = load(EvalSettings, data)
    except ConfigError as err:
        raise ValueError(f"{path}: not an evaluation settings file ({err})") from None
    wrong = [
        f"{name} = {value!r}: allowed: {', '.join(map(repr, allowed))}"
        for name, value, allowed in (
            ("backend", settings.backend, tuple(ENV_IDS)),
            ("traffic", settings.traffic, ("fixed", "steady")),
            ("split", settings.split, ("test", "validation")),
        )
        if value not in allowed
    ]
    if settings.episodes < 1 or not settings.n_sv or not all(0 <= n <= 6 for n in settings.n_sv):
        wrong.append(f"episodes = {settings.episodes}, n_sv = {list(settings.n_sv)}: out of range")
    if settings.method is not None and settings.method.split(LEARNER_MARK)[0] not in METHODS:
        wrong.append(f"method = {settings.method!r}: not a method")
    if wrong:
        raise ValueError(f"{path}: not an evaluation settings file ({wrong[0]})")
    return settings


@dataclass(frozen=True)
class RunInfo:
    """Where a policy came from, as far as its folder tells."""

    method: str | None
    seed: int | None
    backend: str | None
    network: str | None = None
    """The folder name of the network (or junction family) it trained on, if ``run.toml``
    says."""


def run_scenario(folder: Path) -> Scenario | None:
    """The scenario the run in ``folder`` trained on, from its ``run.toml``; None without one.

    Settings a run of an older sumo-acl did not record take the code's defaults, which are the
    values such runs used.
    """
    config = folder / RUN_CONFIG_FILE
    if not config.is_file():
        return None
    from sumo_acl.scenario import Scenario

    data = read_toml(config)
    data.pop("train", None)
    network = data.get("network")
    if isinstance(network, dict) and isinstance(network.get("dir"), str):
        network["dir"] = str((folder / network["dir"]).resolve())  # relative to the run folder
    try:
        return load(Scenario, data)
    except ConfigError as err:
        raise ConfigError(f"{config}: {err}") from None


def run_info(folder: Path) -> RunInfo:
    """Method, seed and backend of the run in ``folder``: from ``run.toml``, else the path.

    ``results/`` keeps only ``metrics.csv`` and ``policy.pt`` of a run, under
    ``BACKEND/METHOD/seedS/``, so the path is the fallback.
    """
    config = folder / RUN_CONFIG_FILE
    if config.is_file():
        data = read_toml(config)
        train, network = data.get("train", {}), data.get("network", {})
        if not isinstance(train, dict) or not isinstance(network, dict):
            raise ConfigError(f"{config}: [train] and [network] must be tables")
        net = network.get("dir")
        for key, kind in (("method", str), ("seed", int), ("backend", str), ("learner", str)):
            if key in train and not isinstance(train[key], kind):
                raise ConfigError(f"{config}: train.{key} = {train[key]!r}: not a {kind.__name__}")
        if train.get("method") is not None and train["method"] not in METHODS:
            raise ConfigError(f"{config}: train.method = {train['method']!r}: not a method")
        method = train.get("method")
        if method is not None and train.get("learner", "ours") != "ours":
            method = f"{method}{LEARNER_MARK}{train['learner']}"  # not pooled with ours
        return RunInfo(
            method, train.get("seed"), train.get("backend"), Path(net).name if net else None
        )
    match = re.fullmatch(r"seed(\d+)", folder.name)
    method = folder.parent.name if folder.parent.name in METHODS else None
    backend = folder.parent.parent.name if method else None
    return RunInfo(
        method,
        int(match.group(1)) if match else None,
        backend if backend in ENV_IDS else None,
    )
