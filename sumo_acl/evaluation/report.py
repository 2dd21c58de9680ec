"""``sumo-acl compare``: the paper's tables and figures from evaluations and training runs.

Inputs are folders searched recursively: evaluation folders (``eval.toml``, ``episodes.csv``
from ``sumo-acl evaluate``) give the test tables, training runs (``metrics.csv``) the curves.
Each evaluation counts as one training seed of its method; a table cell is the mean of the
per-seed rates with a 95% t-interval across seeds, and the pooled episodes' Wilson interval is
in ``tables.csv`` and the pooled table.
"""

from __future__ import annotations

import csv
import io
import math
import os
import platform
import re
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from sumo_acl.curriculum import N_ARMS
from sumo_acl.evaluation import figures
from sumo_acl.evaluation.cells import (
    DRIVER_PREFIX,
    EvalResult,
    Group,
    backend_order,
    cell,
    driver_rank,
    group,
    mean_hard_braking,
    mean_success_time,
    method_order,
    rate_of,
)
from sumo_acl.evaluation.curves import EVALS_FILE, read_evals
from sumo_acl.evaluation.efficiency import THRESHOLDS, Curve, curve, efficiency_rows
from sumo_acl.evaluation.episodes import PET_CONFLICT_S, TTC_CONFLICT_S
from sumo_acl.evaluation.output import (
    EPISODES_FILE,
    RUN_CONFIG_FILE,
    SETTINGS_FILE,
    atomic_write_text,
    read_episodes,
    read_settings,
    run_info,
)
from sumo_acl.evaluation.paper import PAPER_NAMES, method_name, paper_rates
from sumo_acl.evaluation.stats import SeedInterval, t_interval
from sumo_acl.evaluation.targets import check_steady_targets, check_targets, format_targets
from sumo_acl.sim.events import OUTCOMES
from sumo_acl.train.records import METRICS_FILE, metrics_path, read_metrics

REPORT_FILE = "report.md"
TABLES_FILE = "tables.csv"
POLICY_FILE = "policy.pt"
#: The trajectory figure's episode: a left turn among this many SVs, as in the paper's Fig. 5.
TRACE_N_SV = 4
TRACE_TASK = "left"
BACKEND_NAMES = {"sumo": "SUMO", "highway": "highway-env"}


@dataclass(frozen=True)
class RunResult:
    """One training run's curves."""

    folder: Path
    method: str
    seed: int | None
    backend: str
    returns: np.ndarray
    probs: np.ndarray
    """(episodes, 7) arm probabilities after each episode."""
    wall_s: float
    curve: Curve | None = None
    """Test success of the run's policy snapshots (its ``evals.csv``), if evaluated."""
    arms: np.ndarray | None = None
    """Each training episode's N_sv, in order."""

    @property
    def policy(self) -> Path | None:
        """The run's policy file, if there."""
        path = self.folder / POLICY_FILE
        return path if path.is_file() else None


def _read_run(metrics: Path) -> RunResult:
    folder = metrics.parent
    rows = read_metrics(metrics)
    if not rows:
        raise ValueError(f"{metrics}: no episodes")
    info = run_info(folder)
    try:
        returns = np.array([float(r["return"]) for r in rows])
        probs = np.array([[float(r[f"prob_{i}"]) for i in range(N_ARMS)] for r in rows])
        arms = np.array([int(r["n_sv"]) for r in rows])
        wall = float(rows[-1]["wall_s"])
    except (KeyError, ValueError) as err:
        raise ValueError(f"{metrics}: not a training metrics file ({err})") from None
    evals = folder / EVALS_FILE
    try:
        learning = curve(read_evals(evals)) if evals.is_file() else None
    except ValueError as err:
        raise ValueError(f"{evals}: {err}") from None
    return RunResult(
        folder, info.method or folder.name, info.seed, info.backend or "?", returns, probs, wall,
        learning, arms,
    )  # fmt: skip


def discover(paths: Iterable[Path]) -> tuple[list[EvalResult], list[RunResult]]:
    """Evaluation folders and training runs under ``paths`` (searched recursively)."""
    evals: dict[Path, EvalResult] = {}
    runs: dict[Path, RunResult] = {}
    for path in paths:
        if not path.is_dir():
            raise FileNotFoundError(f"{path}: no such folder")
        for settings in sorted(path.rglob(SETTINGS_FILE)):
            folder = settings.parent.resolve()
            if folder not in evals:
                read = read_settings(settings)
                if read.split != "test":
                    raise ValueError(
                        f"{folder}: an evaluation on {read.split} scenes (for tuning); the "
                        "report takes test evaluations only"
                    )
                episodes = folder / EPISODES_FILE
                if not episodes.is_file():
                    raise FileNotFoundError(f"{episodes}: missing beside its {SETTINGS_FILE}")
                evals[folder] = EvalResult(folder, read, read_episodes(episodes, read))
        for found in sorted({m.parent.resolve() for m in path.rglob(METRICS_FILE + "*")}):
            metrics = metrics_path(found)  # a plain metrics.csv first, else the gzipped one
            if metrics is not None and found not in runs:
                runs[found] = _read_run(metrics)
    if not evals and not runs:
        raise ValueError(
            "no evaluation (eval.toml from sumo-acl evaluate) or training run (metrics.csv) in "
            + ", ".join(str(p) for p in paths)
        )
    return list(evals.values()), list(runs.values())


# -- tables -------------------------------------------------------------------------------------


def _pct(x: float | None, digits: int = 1) -> str:
    return "–" if x is None else f"{100 * x:.{digits}f}"


def _interval(s: SeedInterval) -> str:
    if s.low is None or s.high is None:
        return _pct(s.mean)
    return f"{_pct(s.mean)} [{_pct(max(0.0, s.low))}, {_pct(min(1.0, s.high))}]"


def _name(method: str) -> str:
    if method.startswith(DRIVER_PREFIX):
        return f"*{method.removeprefix(DRIVER_PREFIX)}* driver (reference)"
    return method_name(method)


def _markdown(header: Sequence[str], rows: Sequence[Sequence[str]], right_from: int = 1) -> str:
    align = ["---" if i < right_from else "---:" for i in range(len(header))]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def _seeds(n: int) -> str:
    return f"{n} seed{'s' if n != 1 else ''}"


def _seeds_label(g: Group) -> str:
    if g.method.startswith(DRIVER_PREFIX):
        return "no training"
    return _seeds(len(g.evals))


def success_table(groups: Sequence[Group], with_paper: bool) -> str:
    """Success % per method and N_sv: mean over seeds [95% t-interval]; the paper's below."""
    n_svs = sorted({n for g in groups for n in g.n_sv})
    rows = []
    for g in groups:
        cells = [cell(g.evals, n, "success") for n in n_svs]
        rows.append([f"{_name(g.method)} ({_seeds_label(g)})"]
                    + [_interval(c.seeds) if c else "–" for c in cells])  # fmt: skip
        if with_paper and g.method in PAPER_NAMES:
            paper = [paper_rates(g.method, "success", n) for n in n_svs]
            rows.append([f"*{_name(g.method)}, paper*"]
                        + [f"*{p:g}*" if p is not None else "–" for p in paper])  # fmt: skip
    return _markdown(["method"] + [f"N_sv={n}" for n in n_svs], rows)


def collision_timeout_table(groups: Sequence[Group], with_paper: bool) -> str:
    """Collision / time-out % per method and N_sv (means over seeds); the paper's below."""
    n_svs = sorted({n for g in groups for n in g.n_sv})
    rows = []
    for g in groups:
        row = [f"{_name(g.method)} ({_seeds_label(g)})"]
        for n in n_svs:
            c, t = cell(g.evals, n, "collision"), cell(g.evals, n, "timeout")
            off = cell(g.evals, n, "offroad")
            text = f"{_pct(c.seeds.mean)} / {_pct(t.seeds.mean)}" if c and t else "–"
            # Off-road (highway-env only; SUMO keeps vehicles on lanes) when it happened.
            if off and off.pooled.k:
                text += f" (off-road {_pct(off.seeds.mean)})"
            row.append(text)
        rows.append(row)
        if with_paper and g.method in PAPER_NAMES:
            paper = [
                (paper_rates(g.method, "collision", n), paper_rates(g.method, "timeout", n))
                for n in n_svs
            ]
            rows.append([f"*{_name(g.method)}, paper*"]
                        + [f"*{c:g} / {t:g}*" if c is not None and t is not None else "–"
                           for c, t in paper])  # fmt: skip
    return _markdown(["method"] + [f"N_sv={n}" for n in n_svs], rows)


def pooled_table(groups: Sequence[Group]) -> str:
    """Success % of all seeds' episodes together, with the Wilson 95% interval."""
    n_svs = sorted({n for g in groups for n in g.n_sv})
    rows = []
    for g in groups:
        row = [f"{_name(g.method)} ({_seeds_label(g)})"]
        for n in n_svs:
            c = cell(g.evals, n, "success")
            row.append(
                "–"
                if c is None
                else f"{_pct(c.pooled.value)} [{_pct(c.pooled.low)}, "
                f"{_pct(c.pooled.high)}] of {c.pooled.n}"
            )
        rows.append(row)
    return _markdown(["method"] + [f"N_sv={n}" for n in n_svs], rows)


def time_table(groups: Sequence[Group]) -> str:
    """Mean completion time of the successful episodes, s (mean over seeds)."""
    n_svs = sorted({n for g in groups for n in g.n_sv})
    rows = []
    for g in groups:
        row = [f"{_name(g.method)} ({_seeds_label(g)})"]
        for n in n_svs:
            t = mean_success_time(g.evals, n)
            row.append(f"{t:.1f}" if t is not None else "–")
        rows.append(row)
    return _markdown(["method"] + [f"N_sv={n}" for n in n_svs], rows)


def hard_braking_table(groups: Sequence[Group]) -> str | None:
    """SVs per episode the EV made brake hard, per N_sv (mean over seeds); None if unmeasured."""
    n_svs = sorted({n for g in groups for n in g.n_sv})
    rows, measured = [], False
    for g in groups:
        row = [f"{_name(g.method)} ({_seeds_label(g)})"]
        for n in n_svs:
            m = mean_hard_braking(g.evals, n)
            measured |= m is not None
            row.append(f"{m:.2f}" if m is not None else "–")
        rows.append(row)
    return _markdown(["method"] + [f"N_sv={n}" for n in n_svs], rows) if measured else None


def _hard_braking(groups: Sequence[Group], name: str) -> list[str]:
    """The hard-braking section, if the evaluations measured it."""
    table = hard_braking_table(groups)
    if table is None:
        return []
    return [
        f"## SVs forced to brake hard per episode, {name}",
        "",
        "SVs that braked harder than their comfortable deceleration (`[traffic.idm] decel`) "
        "with the EV near (`sumo_acl/sim/braking.py`), per episode: mean over seeds.",
        "",
        table,
        "",
    ]


def safety_table(groups: Sequence[Group]) -> str:
    """SSM: share of episodes with a TTC / PET conflict, and the median minimum TTC / PET."""
    n_svs = sorted({n for g in groups for n in g.n_sv})
    rows = []
    for g in groups:
        row = [f"{_name(g.method)} ({_seeds_label(g)})"]
        for n in n_svs:
            recs = [r for e in g.evals for r in e.records if r.n_sv == n]
            ttc = [r.min_ttc for r in recs if math.isfinite(r.min_ttc)]
            pet = [r.min_pet for r in recs if math.isfinite(r.min_pet)]
            share_ttc = sum(v < TTC_CONFLICT_S for v in ttc) / len(recs)
            share_pet = sum(v < PET_CONFLICT_S for v in pet) / len(recs)
            med_ttc = f"{np.median(ttc):.1f}" if ttc else "–"
            med_pet = f"{np.median(pet):.1f}" if pet else "–"
            row.append(f"{_pct(share_ttc, 0)} / {_pct(share_pet, 0)} ({med_ttc} / {med_pet})")
        rows.append(row)
    return _markdown(["method"] + [f"N_sv={n}" for n in n_svs], rows)


def backend_shift(first: Sequence[EvalResult], second: Sequence[EvalResult]) -> str:
    """How far success moves from the first test backend to the second, in points.

    The mean over training seeds of each seed's own difference (paired, so the seeds' spread
    cancels), with its 95% t-interval; "–" if no seed was tested on both.
    """
    a = {e.settings.train_seed: rate_of(e.records, "success").value for e in first}
    b = {e.settings.train_seed: rate_of(e.records, "success").value for e in second}
    paired = sorted(set(a) & set(b), key=lambda s: -1 if s is None else s)
    if not paired:
        return "–"
    s = t_interval([100.0 * (b[k] - a[k]) for k in paired])
    n = "same scenes" if paired == [None] else _seeds(len(paired))
    if s.low is None or s.high is None:
        return f"{s.mean:+.1f} ({n})"
    return f"{s.mean:+.1f} [{s.low:+.1f}, {s.high:+.1f}] ({n})"


def cross_backend_table(evals: Sequence[EvalResult]) -> str:
    """Success % over all tested N_sv, by method and training backend (rows), test (columns).

    With two test backends a last column gives the paired shift from the first to the second.
    """
    tests = backend_order(e.settings.backend for e in evals)
    trains = backend_order(e.train_backend for e in evals)
    rows = []
    methods = method_order(e.method for e in evals if not e.is_reference)
    methods += sorted({e.method for e in evals if e.is_reference}, key=driver_rank)
    for method in methods:
        reference = method.startswith(DRIVER_PREFIX)
        for train in ["?"] if reference else trains:
            trained = "" if reference else f", trained on {BACKEND_NAMES.get(train, train)}"
            row = [f"{_name(method)}{trained}"]
            found = False
            by_test: dict[str, list[EvalResult]] = {}
            for test in tests:
                chosen = by_test[test] = [
                    e for e in evals
                    if (e.method, e.train_backend, e.settings.backend) == (method, train, test)
                ]  # fmt: skip
                if not chosen:
                    row.append("–")
                    continue
                found = True
                s = t_interval([rate_of(e.records, "success").value for e in chosen])
                n_sv = sorted({r.n_sv for e in chosen for r in e.records})
                span = f"N_sv {n_sv[0]}-{n_sv[-1]}" if len(n_sv) > 1 else f"N_sv {n_sv[0]}"
                episodes = min(len(e.records) // len(n_sv) for e in chosen)
                row.append(f"{_interval(s)} ({_seeds(len(chosen))}, {span}, {episodes} ep. each)")
            if len(tests) == 2:
                row.append(backend_shift(by_test[tests[0]], by_test[tests[1]]))
            if found:
                rows.append(row)
    header = ["policy"] + [f"tested on {BACKEND_NAMES.get(t, t)}" for t in tests]
    if len(tests) == 2:
        names = [BACKEND_NAMES.get(t, t) for t in tests]
        header.append(f"{names[1]} minus {names[0]}, points, paired by training seed")
    return _markdown(header, rows)


def _mean_success_over_n_sv(e: EvalResult) -> float:
    """An evaluation's success rate with each N_sv weighing the same."""
    n_svs = sorted({r.n_sv for r in e.records})
    by_n = [[r for r in e.records if r.n_sv == n] for n in n_svs]
    return float(np.mean([rate_of(g, "success").value for g in by_n]))


def _where(e: EvalResult) -> tuple[str, str]:
    """The network (folder name; "" the scenario's own) and traffic mode an evaluation ran."""
    return Path(e.settings.network).name if e.settings.network else "", e.settings.traffic


def generalization_table(
    on_networks: Sequence[EvalResult], home: Sequence[EvalResult], track: str = "fixed"
) -> str:
    """Success % by policy (rows) and the network and traffic it was tested in (columns).

    Cells: each evaluation's success rate averaged over N_sv, then the mean over training seeds
    [95% t-interval] (seeds). Columns: the scenario's own network, then every other network by
    folder name, each in fixed traffic and, where tested, in steady traffic; then, for each
    traffic mode with two or more other networks, each seed's mean over all of them.
    """
    # Each network's column in the track's own traffic first, then in the other.
    wheres = sorted(
        {_where(e) for e in [*on_networks, *home]}, key=lambda w: (w[0], w[1] != track, w[1])
    )

    def key_of(e: EvalResult) -> tuple[str, str, str, str]:
        return e.method, e.train_backend, e.settings.backend, e.settings.train_network or ""

    keys = {key_of(e) for e in on_networks}
    trains, tests = backend_order(k[1] for k in keys), backend_order(k[2] for k in keys)
    methods = method_order(k[0] for k in keys if not k[0].startswith(DRIVER_PREFIX))
    methods += sorted({k[0] for k in keys if k[0].startswith(DRIVER_PREFIX)}, key=driver_rank)

    def rank(k: tuple[str, str, str, str]) -> tuple[int, int, int, str]:
        return methods.index(k[0]), trains.index(k[1]), tests.index(k[2]), k[3]

    # Each evaluation's success averaged over N_sv, once: a cell and a mean column both use it.
    success = {id(e): _mean_success_over_n_sv(e) for e in [*on_networks, *home]}

    def cell_of(chosen: list[EvalResult]) -> str:
        if not chosen:
            return "–"
        s = t_interval([success[id(e)] for e in chosen])
        return f"{_interval(s)} ({len(chosen)})"

    # The mean over the other networks, per traffic mode: each seed's mean over all of them
    # (a seed not tested on every one is left out), then the mean over seeds.
    others = {t: [w for w in wheres if w[0] and w[1] == t] for _, t in wheres}
    others = {t: ws for t, ws in others.items() if len(ws) > 1}

    def mean_of(mine: list[EvalResult], ws: list[tuple[str, str]]) -> str:
        by_seed: dict[int | None, dict[tuple[str, str], float]] = {}
        for e in mine:
            w = _where(e)
            if w in ws:
                by_seed.setdefault(e.settings.train_seed, {})[w] = success[id(e)]
        means = [float(np.mean(list(v.values()))) for v in by_seed.values() if len(v) == len(ws)]
        return f"{_interval(t_interval(means))} ({len(means)})" if means else "–"

    rows = []
    for key in sorted(keys, key=rank):
        method, train, test, net = key
        mine = [e for e in [*on_networks, *home] if key_of(e) == key]
        where = f" ({net})" if net else ""
        trained = "" if method.startswith(DRIVER_PREFIX) else f", trained on {train}{where}"
        row = [f"{_name(method)}{trained}, tested on {BACKEND_NAMES.get(test, test)}"]
        row += [cell_of([e for e in mine if _where(e) == w]) for w in wheres]
        row += [mean_of(mine, ws) for ws in others.values()]
        rows.append(row)

    def steady(traffic: str) -> str:
        return f", {traffic} traffic" if traffic != track else ""

    header = [(net or "scenario's network") + steady(traffic) for net, traffic in wheres]
    header += [f"mean of the {len(ws)} other networks" + steady(t) for t, ws in others.items()]
    return _markdown(["policy", *header], rows)


def tables_csv(groups: dict[tuple[str, str], list[Group]]) -> str:
    """Every cell of every table in long form, with both kinds of interval and the paper's."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["train_backend", "test_backend", "method", "n_sv", "outcome", "seeds",
                "mean", "t_low", "t_high", "pooled_k", "pooled_n", "pooled", "wilson_low",
                "wilson_high", "paper_highway_env"])  # fmt: skip
    for (train, test), gs in groups.items():
        for g in gs:
            for n in g.n_sv:
                for o in OUTCOMES:
                    c = cell(g.evals, n, o)
                    if c is None:
                        continue
                    s, p = c.seeds, c.pooled
                    paper = paper_rates(g.method, o, n)
                    w.writerow([train, test, g.method, n, o, s.n, _f(s.mean), _f(s.low),
                                _f(s.high), p.k, p.n, _f(p.value), _f(p.low), _f(p.high),
                                "" if paper is None else paper / 100])  # fmt: skip
    return buf.getvalue()


def _f(x: float | None) -> str:
    return "" if x is None else repr(round(x, 6))


# -- the report ---------------------------------------------------------------------------------


def machine() -> str:
    """The machine and the versions that matter, one line."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            models = [ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name")]
        cpu = models[0] if models else cpu
    except OSError:
        pass  # not Linux: platform.processor() is the best there is
    versions = []
    for dist in ("eclipse-sumo", "highway-env", "torch"):
        try:
            versions.append(f"{dist} {metadata.version(dist)}")
        except metadata.PackageNotFoundError:
            continue
    return (f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}, {', '.join(versions)}")  # fmt: skip


@dataclass(frozen=True)
class CompareOptions:
    """What ``sumo-acl compare`` makes besides the tables."""

    trace_policy: Path | None = None
    """Policy for the trajectory figure and the GIF (default: an RD-ACPPO (Exp) SUMO run's)."""
    trace: bool = True
    scenario: Path | None = None
    timings: Path | None = None
    """A text file of wall-clock times (``step: seconds`` lines) to list in the report."""
    command: str = ""
    track: str | None = None
    """The traffic of the main tables ("steady" or "fixed"); None: the scenario's."""


def _trace_policy(evals: Sequence[EvalResult], runs: Sequence[RunResult]) -> Path | None:
    candidates = sorted(
        (r for r in runs if r.policy is not None and r.backend == "sumo"),
        key=lambda r: (r.method != "rd-acppo-exp", r.seed if r.seed is not None else 1 << 40),
    )
    if candidates:
        return candidates[0].policy
    from_evals = [Path(e.settings.policy) for e in evals if e.method == "rd-acppo-exp"]
    return next((p for p in from_evals if p.is_file()), None)


def _combo_name(train: str, test: str) -> str:
    return (
        f"trained on {BACKEND_NAMES.get(train, train)}, tested on {BACKEND_NAMES.get(test, test)}"
    )


#: What each track's traffic is, for the report's header.
TRACKS = {
    "steady": "N_sv SVs present all episode, each one that leaves replaced: scenarios/paper.toml",
    "fixed": "N_sv SVs placed at reset, none following: scenarios/fixed.toml",
}


def _scenario_traffic(path: Path | None) -> str:
    from sumo_acl.scenario import load_scenario

    return load_scenario(path).traffic.mode


def build_report(paths: Sequence[Path], out: Path, options: CompareOptions) -> Path:
    """Write ``report.md``, ``tables.csv`` and the figures into ``out``; returns the report."""
    start = time.perf_counter()
    # Everything the report reads is checked before it writes anything.
    timings = read_timings(options.timings) if options.timings is not None else []
    evals, runs = discover(paths)
    track = options.track or _scenario_traffic(options.scenario)
    if options.trace:
        trace_policy = options.trace_policy or _trace_policy(evals, runs)
        if trace_policy is not None:
            _trace_actor(trace_policy, options)
    _check_cells(evals)
    # Tests on other networks (evaluate --network) or in the other traffic go to the
    # generalization table only: the main tables are the track's own setting.
    on_networks = [e for e in evals if e.settings.network or e.settings.traffic != track]
    evals = [e for e in evals if not (e.settings.network or e.settings.traffic != track)]
    groups = group(evals)
    out.mkdir(parents=True, exist_ok=True)
    md: list[str] = ["# sumo-acl results report", ""]
    md += [f"Machine: {machine()}.", ""]
    md += [f"Track: **{track} traffic** ({TRACKS.get(track, track)}). The tables hold the "
           f"evaluations in {track} traffic on the scenario's network; evaluations elsewhere "
           "are in the generalization table.", ""]  # fmt: skip
    if options.command:
        md += ["Built by:", "", "```bash", options.command, "```", ""]

    main_combo = next(iter(groups), None)
    if main_combo is not None:
        train, test = main_combo
        name = _combo_name(train, test)
        md += [
            f"## Success rate (%), {name}",
            "",
            "Mean over training seeds of each seed's success rate, with the 95% t-interval "
            "across seeds in brackets; in italics the paper's Tables I-II (highway-env, one "
            "policy per method, 200 episodes per N_sv).",
            "",
            success_table(groups[main_combo], with_paper=True),
            "",
            f"## Collision / time-out rate (%), {name}",
            "",
            "Means over seeds. The paper prints no time-out rate for N_sv ≥ 1; its value here "
            "is 100 − success − collision. Off-road rates, where any, in brackets.",
            "",
            collision_timeout_table(groups[main_combo], with_paper=True),
            "",
            *_hard_braking(groups[main_combo], name),
            f"## Success rate (%), all seeds' episodes pooled, {name}",
            "",
            "With the Wilson 95% interval and the number of episodes.",
            "",
            pooled_table(groups[main_combo]),
            "",
            f"## Mean completion time of the successful episodes (s), {name}",
            "",
            time_table(groups[main_combo]),
            "",
        ]
        if main_combo == ("sumo", "sumo") and track == "steady":
            md += [
                f"## Targets, {name}",
                "",
                "The steady track's targets for RD-ACPPO (Exp), checked on the tables above "
                "(`sumo_acl/evaluation/targets.py`): success at every N_sv at least every "
                "reference driver's (within its Wilson interval), mean success over N_sv at "
                "least 95%, at most 3% collisions at every N_sv, and no more SVs made to brake "
                "hard than the best gap rule.",
                "",
                format_targets(check_steady_targets(groups[main_combo])),
                "",
            ]
        elif main_combo == ("sumo", "sumo"):
            md += [
                f"## Targets, {name}",
                "",
                "The project's targets for RD-ACPPO (Exp), checked on the tables above "
                "(`sumo_acl/evaluation/targets.py`): success at least 97% at every N_sv, at "
                "most 2% collisions at N_sv = 6, every learned method 15 points above `faster` "
                "at N_sv = 6, level with the `gap` rule and quicker where it waits, at most "
                "24.5% of episodes with a TTC conflict at N_sv = 6.",
                "",
                format_targets(check_targets(groups[main_combo])),
                "",
            ]
        md += _aggregates(groups[main_combo], name)
        ssm_groups = [g for g in groups[main_combo] if all(e.settings.ssm for e in g.evals)]
        if ssm_groups:
            md += [
                f"## Surrogate safety measures (SUMO's SSM device), {name}",
                "",
                f"Per cell: % of episodes whose minimum time-to-collision is below "
                f"{TTC_CONFLICT_S:g} s / % whose minimum post-encroachment time is below "
                f"{PET_CONFLICT_S:g} s (SUMO's default conflict thresholds), and in brackets "
                "the median minimum TTC / PET over the episodes where SUMO measured one, s. "
                "All seeds pooled.",
                "",
                safety_table(ssm_groups),
                "",
            ]
        for combo in list(groups)[1:]:
            tb, sb = combo
            other = _combo_name(tb, sb)
            md += [
                f"## Success rate (%), {other}",
                "",
                success_table(groups[combo], with_paper=sb == "highway"),
                "",
                f"## Collision / time-out rate (%), {other}",
                "",
                collision_timeout_table(groups[combo], with_paper=sb == "highway"),
                "",
                *_hard_braking(groups[combo], other),
            ]
            # Each (trained on, tested on) pair gets its own aggregates: the paper's claim is
            # asked of every backend, and highway-env is the paper's own.
            md += _aggregates(groups[combo], other)
        md += [
            "## Cross-backend matrix",
            "",
            "Success rate (%) over the tested N_sv, mean over seeds [95% t-interval].",
            "",
            cross_backend_table(evals),
            "",
        ]
        atomic_write_text(out / TABLES_FILE, tables_csv(groups))
    if on_networks:
        md += [
            "## Generalization: other networks",
            "",
            "Success rate (%), the mean over N_sv of each policy's rate, then the mean over "
            "training seeds [95% t-interval] (the number of seeds in brackets), on the "
            "scenario's own network and on each network tested with `sumo-acl evaluate "
            "--network` (by folder name), in the track's traffic and, where tested "
            "(`--traffic`), in the other. The tables above hold the scenario's network in "
            f"{track} traffic only.",
            "",
            generalization_table(on_networks, evals, track),
            "",
        ]

    md += _figures(evals, runs, out, options)
    md += REPRODUCIBILITY
    md += _timings(evals, runs, timings, time.perf_counter() - start)
    report = out / REPORT_FILE
    atomic_write_text(report, "\n".join(md).rstrip("\n") + "\n")
    return report


def aggregates_table(groups: Sequence[Group]) -> str | None:
    """IQM of success over seeds x N_sv and P(RD-ACPPO (Exp) > method), rliable's intervals.

    None when fewer than two methods have two or more seeds (nothing to aggregate over).
    """
    from sumo_acl.evaluation.aggregates import improvement, iqm, scores, verdict

    matrices = {m: x for m, x in scores(groups).items() if x.shape[0] >= 2}
    if len(matrices) < 2:
        return None
    centre, better = iqm(matrices), improvement(matrices)
    rows = []
    for m in method_order(matrices):
        est, p = centre[m], better.get(m)
        vs = "–" if p is None else f"{p.value:.2f} [{p.low:.2f}, {p.high:.2f}]: {verdict(p)}"
        rows.append([f"{_name(m)} ({matrices[m].shape[0]} seeds)",
                     f"{_pct(est.value)} [{_pct(est.low)}, {_pct(est.high)}]", vs])  # fmt: skip
    return _markdown(["method", "IQM success % [95% CI]", "P(RD-ACPPO (Exp) > method) [95% CI]"],
                     rows)  # fmt: skip


def _aggregates(groups: Sequence[Group], name: str) -> list[str]:
    table = aggregates_table(groups)
    if table is None:
        return []
    return [
        f"## Aggregates over seeds and N_sv (rliable), {name}",
        "",
        "The interquartile mean of the per-seed success rates over all (seed, N_sv) cells, and "
        "the probability that a random seed of RD-ACPPO (Exp) beats a random seed of the "
        "method on a random N_sv, each with a stratified-bootstrap 95% interval (seeds "
        "resampled within each N_sv, 2000 resamples, seed 0). An ordering is stated only where "
        "the interval of P lies entirely on one side of 0.5.",
        "",
        table,
        "",
    ]


def _figures(
    evals: Sequence[EvalResult], runs: Sequence[RunResult], out: Path, options: CompareOptions
) -> list[str]:
    md: list[str] = []
    for backend in backend_order(r.backend for r in runs):
        chosen = [r for r in runs if r.backend == backend]
        returns: dict[str, list[np.ndarray]] = {}
        for r in chosen:
            returns.setdefault(r.method, []).append(r.returns)
        path = out / f"fig2_rewards_{backend}.png"
        label = BACKEND_NAMES.get(backend, backend)
        figures.reward_curves(returns, path, f"Episode return during training on {label}")
        md += [f"## Reward curves, training on {label} (paper Fig. 2)", "",
               f"Savitzky-Golay smoothed (window {figures.SMOOTH_WINDOW} episodes, order "
               f"{figures.SMOOTH_ORDER}), mean over seeds; the band spans the seeds.", "",
               f"![reward curves]({path.name})", ""]  # fmt: skip
        md += _learning(evals, chosen, backend, label, out)
        for number, method in (("3", "rd-acppo-exp"), ("4", "rd-acppo-equal"), ("", "rd-acppo-lp")):
            probs = [r.probs for r in chosen if r.method == method]
            if not probs:
                continue
            stem = f"fig{number or 'X'}_probs_{method.removeprefix('rd-acppo-')}_{backend}"
            title = f"{_name(method)}: arm probabilities, training on {label}"
            figures.arm_probabilities(probs, out / f"{stem}.png", title)
            source = f"paper Fig. {number}" if number else "ours, no paper figure"
            md += [f"## {title} ({source})", "", f"![arm probabilities]({stem}.png)",
                   ""]  # fmt: skip
            shares = arm_shares_table([r for r in chosen if r.method == method])
            if shares is not None:
                md += [f"Where the curriculum sent the first {FIG3_EPISODES} training episodes "
                       "(% per N_sv, mean over seeds; the paper's Fig. 3: N_sv = 0, 1, 2 "
                       "primarily chosen in its first 3000 episodes):", "", shares,
                       ""]  # fmt: skip
    if options.trace:
        policy = options.trace_policy or _trace_policy(evals, runs)
        if policy is None:
            md += ["(No policy found for the trajectory figure: pass --trace-policy.)", ""]
        else:
            md += _trace(policy, out, options)
    return md


#: The paper's Fig. 3 describes its first 3000 episodes.
FIG3_EPISODES = 3000


def arm_shares_table(runs: Sequence[RunResult], first: int = FIG3_EPISODES) -> str | None:
    """Share (%) of each run's first ``first`` episodes per N_sv, mean over the runs."""
    arms = [r.arms[:first] for r in runs if r.arms is not None and len(r.arms) >= first]
    if not arms:
        return None
    shares = np.mean([np.bincount(a, minlength=N_ARMS) / len(a) for a in arms], axis=0)
    header = [f"N_sv={n}" for n in range(N_ARMS)] + ["N_sv 0-2", "seeds"]
    row = [f"{100 * v:.1f}" for v in shares] + [f"{100 * shares[:3].sum():.1f}", str(len(arms))]
    return _markdown(header, [row])


def _learning(
    evals: Sequence[EvalResult], runs: Sequence[RunResult], backend: str, label: str, out: Path
) -> list[str]:
    """The learning-curve figure and the sample-efficiency table of one training backend."""
    with_curves = [r for r in runs if r.curve is not None]
    if not with_curves:
        return []
    curves = {m: [r.curve for r in with_curves if r.method == m and r.curve is not None]
              for m in method_order(r.method for r in with_curves)}  # fmt: skip
    # The reference drivers on the backend the snapshots were tested on (the same scenes).
    drivers: dict[str, tuple[float, float]] = {}
    for e in evals:
        if e.is_reference and e.settings.backend == backend:
            rates = {n: rate_of([r for r in e.records if r.n_sv == n], "success").value
                     for n in sorted({r.n_sv for r in e.records})}  # fmt: skip
            drivers[e.settings.driver or "?"] = (float(np.mean(list(rates.values()))),
                                                 rates.get(6, math.nan))  # fmt: skip
    path = out / f"fig_learning_{backend}.png"
    title = f"Test success of the policy snapshots, training and testing on {label}"
    figures.learning_curves(curves, drivers, path, title)
    rows = [[f"{_name(m)} ({len(curves[m])} seeds)", *cells] for m, cells in
            efficiency_rows(curves)]  # fmt: skip
    header = ["method"] + [f"to {100 * t:.0f}% mean test success" for t in THRESHOLDS]
    return [
        f"## Learning curves, training on {label}", "",
        "Each policy snapshot of each run tested greedily on test scenes (`sumo-acl evaluate "
        "--snapshots`); lines are the mean over seeds, bands span the seeds, dashed lines the "
        "reference drivers.", "", f"![learning curves]({path.name})", "",
        f"## Sample efficiency, training on {label}", "",
        "Training episodes / env steps to the first snapshot at or above the threshold of mean "
        "test success over N_sv: mean over the seeds that reached it, with the 95% t-interval "
        "across them.", "", _markdown(header, rows), "",
    ]  # fmt: skip


def _trace_actor(policy: Path, options: CompareOptions) -> tuple[Any, Any]:
    """The trace's scenario and policy (a policy file that does not fit it is one error)."""
    from sumo_acl.envs.intersection import ACTIONS
    from sumo_acl.envs.observation import observation_shape
    from sumo_acl.ppo import load_policy
    from sumo_acl.ppo.policy import PolicyShape
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario(options.scenario)
    shape = PolicyShape(observation_shape(scenario.observation), len(ACTIONS), 0, "")
    try:
        return scenario, load_policy(policy, expect=shape)
    except (ValueError, FileNotFoundError) as err:
        flag = "--trace-policy" if options.trace_policy is not None else "the trace's policy"
        raise ValueError(f"{flag}: {err}") from None


def _trace(policy: Path, out: Path, options: CompareOptions) -> list[str]:
    from sumo_acl.envs import SUMO_ENV_ID
    from sumo_acl.evaluation.trace import find_episode
    from sumo_acl.netgen import load_spec, network_files

    scenario, actor = _trace_actor(policy, options)
    extent = load_spec(network_files(scenario.network.dir).spec).arm_length
    trace = find_episode(actor, SUMO_ENV_ID, scenario, TRACE_N_SV, TRACE_TASK)
    what = (f"{TRACE_TASK} turn among {TRACE_N_SV} SVs on SUMO, env seed {trace.seed}: "
            f"{trace.outcome} after {trace.times[-1]:.1f} s")  # fmt: skip
    figures.trajectory(trace, extent, out / "fig5_left_turn.png", f"Greedy policy, {what}")
    figures.animation(trace.frames, out / "episode.gif")
    return [
        "## A left-turn episode (paper Fig. 5)",
        "",
        f"Policy `{_short(policy)}`, {what}. The EV's centre each second (circles, red "
        "line) and the SVs' (squares), coloured by time; underneath, the starting scene "
        "(EV red, SVs blue). Of the first ten such test episodes (evaluation seeds) that the "
        f"policy completes, the one where the EV comes closest to an SV "
        f"({trace.closest_approach():.1f} m between centres).",
        "",
        "![left turn](fig5_left_turn.png)",
        "",
        "The same episode, animated (one frame per 1 s action, played at 2x):",
        "",
        "![episode](episode.gif)",
        "",
    ]


def _short(path: Path) -> str:
    """A path relative to the working folder when inside it (reports stay machine-neutral)."""
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


#: What the numbers above reproduce, and where that is shown.
REPRODUCIBILITY = [
    "## Reproducibility",
    "",
    "The same command and seeds give the same files bit for bit on one machine and software "
    "stack (the same CPU kind, torch build and thread count, SUMO and highway-env). On another "
    "stack torch's floats differ in their last bits, a run drifts apart from the committed one "
    "within its first thousands of episodes, and only its distribution is the same: judge a "
    "method by its spread over seeds. `scripts/reproducibility.py` retrains committed seeds on "
    "this stack (bit-equal) and on a second one (torch's portable CPU kernels) and compares "
    "the two spreads; docs/development.md (Reproducibility) has its figures.",
    "",
]


#: A line of a ``--timings`` file: what was timed, then its seconds.
_TIMING = re.compile(r"\S.*: \d+(\.\d+)? s")


def read_timings(path: Path) -> list[str]:
    """The ``step: N s`` lines of a ``--timings`` file; a file of anything else is refused."""
    if not path.is_file():
        what = "a folder, not a file" if path.is_dir() else "not found"
        raise FileNotFoundError(f"--timings {path}: {what}")
    if path.stat().st_size > MAX_TIMINGS_BYTES:
        raise ValueError(f"--timings {path}: over {MAX_TIMINGS_BYTES} bytes; not a timings file")
    try:
        lines = [line.strip() for line in path.read_text(encoding="utf-8").splitlines()]
    except UnicodeDecodeError:
        raise ValueError(f"--timings {path}: not UTF-8 text") from None
    for number, line in enumerate(lines, start=1):
        if line and not _TIMING.fullmatch(line):
            raise ValueError(
                f"--timings {path}: line {number} {line[:40]!r} is not 'what was timed: N s'"
            )
    return [line for line in lines if line]


#: The largest ``--timings`` file read (a line per step of a study).
MAX_TIMINGS_BYTES = 1 << 16


def _check_cells(evals: Sequence[EvalResult]) -> None:
    """Evaluations that share a cell must differ only in their training seed.

    Another evaluation seed tests other scenes, and another scenario file another scene: pooled,
    the cell would mix experiments. A run's own run.toml is the scenario it trained on, so it
    is not compared by name.
    """
    cells: dict[tuple[Any, ...], EvalResult] = {}
    for e in evals:
        s = e.settings
        key = (e.train_backend, s.backend, e.method, s.network, s.traffic, s.train_network)
        first = cells.setdefault(key, e)
        names = {Path(x.settings.scenario).name for x in (first, e)}
        for what, differs in (
            ("evaluation seed", first.settings.seed != s.seed),
            ("scenario", len(names) > 1 and RUN_CONFIG_FILE not in names),
        ):
            if differs:
                raise ValueError(
                    f"{first.folder} and {e.folder}: evaluations of {e.method} with another "
                    f"{what} would share one cell of the report; compare them apart"
                )


def _timings(
    evals: Sequence[EvalResult], runs: Sequence[RunResult], timings: Sequence[str], wall: float
) -> list[str]:
    md = ["## Wall-clock times", ""]
    md += [f"- {line}" for line in timings]
    for backend in backend_order(r.backend for r in runs):
        chosen = [r for r in runs if r.backend == backend]
        walls = [r.wall_s for r in chosen]
        methods = ", ".join(_name(m) for m in method_order(r.method for r in chosen))
        lengths = "/".join(str(n) for n in sorted({len(r.returns) for r in chosen}))
        md.append(f"- training on {BACKEND_NAMES.get(backend, backend)}: {len(walls)} "
                  f"run{'s' if len(walls) != 1 else ''} of {lengths} episodes ({methods}), "
                  f"{sum(walls) / 60:.1f} min in all, median {np.median(walls):.0f} s per run "
                  "(metrics.csv wall_s)")  # fmt: skip
    for backend in backend_order(e.settings.backend for e in evals):
        tested = [e for e in evals if e.settings.backend == backend]
        walls = [e.settings.wall_s or 0.0 for e in tested]
        episodes = sum(len(e.records) for e in tested)
        md.append(f"- evaluation on {BACKEND_NAMES.get(backend, backend)}: {len(tested)} "
                  f"policies, {episodes} episodes, {sum(walls) / 60:.1f} min in all "
                  "(eval.toml wall_s)")  # fmt: skip
    md.append(f"- this report (sumo-acl compare, including the trajectory episode): {wall:.0f} s")
    md.append(f"- built {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    return [*md, ""]
