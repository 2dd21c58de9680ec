"""Keep a sweep's results in the repository: each run's policy, metrics and settings, and every
evaluation folder, from a ``sumo-acl sweep`` output folder into a results folder.

    .venv/bin/python scripts/keep_sweep.py runs/steady/paper results/steady   # from the root

Per run (``SWEEP/BACKEND/METHOD/seedS``, a folder with ``run.toml`` and ``policy.pt``): its
``policy.pt``, ``snapshots.csv``, ``run.toml`` with the network folder written relative to the
kept folder (so the kept run finds ``networks/`` from any clone) and ``metrics.csv`` gzipped
(``sumo_acl.train.records.read_metrics`` reads either). The snapshots themselves, checkpoints,
locks and TensorBoard logs stay behind; a run not trained to its end (a stopped sweep's) is
left out. Every evaluation folder (``SWEEP/eval/...``, with its ``eval.toml``) is copied as it
is. The results folder is replaced whole.
"""

from __future__ import annotations

import argparse
import gzip
import re
import shutil
import sys
from pathlib import Path

from sumo_acl.atomic import FolderSwap
from sumo_acl.evaluation.output import EVAL_FILES, read_settings, run_info, run_scenario

ROOT = Path(__file__).resolve().parent.parent
RUN_FILES = ("policy.pt", "snapshots.csv")


def keep(sweep: Path, out: Path) -> tuple[int, int]:
    """Copy ``sweep``'s runs and evaluations into ``out``; returns (runs, evaluations) kept."""
    swap = FolderSwap(out)
    runs = evals = corrected = 0
    try:
        for config in sorted(sweep.rglob("run.toml")):
            src = config.parent
            if not (src / "policy.pt").is_file():
                continue
            if not _finished(src):  # a stopped sweep's run in progress: its policy is not final
                print(f"keep_sweep: {src.relative_to(sweep)}: not trained to its end; left out")
                continue
            dest = swap.tmp / src.relative_to(sweep)
            dest.mkdir(parents=True)
            for name in RUN_FILES:
                shutil.copy2(src / name, dest / name)
            with (
                open(src / "metrics.csv", "rb") as f,
                gzip.open(dest / "metrics.csv.gz", "wb") as g,
            ):
                shutil.copyfileobj(f, g)
            scenario = run_scenario(src)
            assert scenario is not None
            # The network as this checkout's networks/... (the sweep may have run elsewhere,
            # from another checkout), written relative to the kept run folder.
            parts = Path(scenario.network.dir).parts
            inside = Path(*parts[parts.index("networks") :])
            if not (ROOT / inside).is_dir():
                raise SystemExit(f"keep_sweep: {inside}: not in this checkout")
            final = (out / src.relative_to(sweep)).resolve()
            relative = Path(*([".."] * len(final.relative_to(ROOT).parts))) / inside
            text = re.sub(
                r'(?m)^dir = ".*"$', f'dir = "{relative.as_posix()}"', config.read_text(), count=1
            )
            (dest / "run.toml").write_text(text)
            runs += 1
        for settings in sorted(sweep.rglob("eval.toml")):
            src = settings.parent
            dest = swap.tmp / src.relative_to(sweep)
            dest.mkdir(parents=True)
            for name in EVAL_FILES:
                shutil.copy2(src / name, dest / name)
            evals += 1
            corrected += _traffic_of_its_run(sweep, dest / "eval.toml")
        swap.commit()
    finally:
        swap.discard()
    if corrected:
        print(f"{corrected} eval.toml of the sweep's evaluations lacked the run's traffic or "
              "training network (sweeps before 2026-12-24): set to the run's own")  # fmt: skip
    return runs, evals


def _finished(run: Path) -> bool:
    """Whether the run trained to its end (its checkpoint says so; a kept run has none)."""
    import torch

    checkpoint = run / "checkpoint.pt"
    if not checkpoint.is_file():
        return True  # a run kept before, without its checkpoint
    return bool(torch.load(checkpoint, weights_only=True).get("complete", False))


def _traffic_of_its_run(sweep: Path, settings: Path) -> int:
    """Set a sweep evaluation's recorded traffic and training network to its run's; 1 if it
    had to, else 0.

    A sweep's evaluation runs in its run's scenario, but sweeps before 2026-12-24 wrote the
    default "fixed" into eval.toml whatever that scenario's traffic was, and no training
    network (which ``evaluate`` records, and the report groups by).
    """
    made = read_settings(settings)
    if made.driver is not None or made.train_backend is None or made.method is None:
        return 0
    run = sweep / made.train_backend / made.method / f"seed{made.train_seed}"
    scenario = run_scenario(run)
    if scenario is None or made.network is not None:
        return 0
    text = settings.read_text()
    fixed = text.replace(f'traffic = "{made.traffic}"', f'traffic = "{scenario.traffic.mode}"')
    if made.train_network is None:
        fixed += f'train_network = "{run_info(run).network}"\n'
    settings.write_text(fixed)
    return int(fixed != text)


def main() -> int:
    """Entry point."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", type=Path, help="the sweep's output folder (OUT/SCENARIO)")
    parser.add_argument("out", type=Path, help="the results folder to write (replaced whole)")
    args = parser.parse_args()
    if not args.sweep.is_dir():
        print(f"keep_sweep: {args.sweep}: no such folder", file=sys.stderr)
        return 2
    runs, evals = keep(args.sweep, args.out)
    print(f"kept {runs} runs and {evals} evaluations in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
