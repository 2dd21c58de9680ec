"""What a run reproduces: bit for bit on one software stack, in distribution across stacks.

    .venv/bin/python scripts/reproducibility.py            # --method rd-acppo-exp --seeds 0 1 2

Retrains seeds of one method of ``results/sumo/`` twice with the committed run's settings
(its ``run.toml`` is the scenario and train settings of ``scenarios/paper.toml``):

* on this stack (torch and numpy as installed), to check that the run is the committed one
  bit for bit (a run trained by an earlier sumo-acl differs from the start: the committed
  runs predate the rollout workers and the numpy update of 2026-12-20);
* on a second stack: torch's CPU kernels without vector instructions
  (``ATEN_CPU_CAPABILITY=default``, what torch runs on a CPU without AVX2; torch makes the
  initial weights) and OpenBLAS's pre-AVX kernels (``OPENBLAS_CORETYPE=Prescott``; numpy's
  BLAS runs the PPO update). Its floats differ in the last bits, as on another machine, so
  the run drifts apart from the committed one.

Then tests every policy, the committed ones too, on the same SUMO test scenes
(``sumo-acl evaluate``, ``--episodes`` per N_sv = 0..6) and prints, per seed, the first
episode whose metrics row differs from the committed run and each policy's test success, then
the spread between the stacks against the spread between seeds. Runs go to ``runs/repro/``.
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import torch

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sumo_acl.ppo import load_policy  # noqa: E402
from sumo_acl.train.records import COLUMNS, WALL_COLUMNS, metrics_path, read_metrics  # noqa: E402

BIN = ROOT / ".venv" / "bin" / "sumo-acl"
#: The committed results/sumo runs are the fixed-traffic track's.
SCENARIO = ROOT / "scenarios" / "fixed.toml"
#: The second stack: torch's portable CPU kernels, and OpenBLAS's pre-AVX ones.
SECOND_STACK = {"ATEN_CPU_CAPABILITY": "default", "OPENBLAS_CORETYPE": "Prescott"}


def run(cmd: list[str], env: dict[str, str], log: Path) -> None:
    log.parent.mkdir(parents=True, exist_ok=True)
    with log.open("w") as f:
        subprocess.run(cmd, env={**os.environ, **env}, stdout=f, stderr=subprocess.STDOUT,
                       check=True)  # fmt: skip


def train(method: str, seed: int, episodes: int, out: Path, env: dict[str, str]) -> None:
    """Train (``--resume``: finish or skip an earlier attempt) one run into ``out``."""
    cmd = [str(BIN), "train", "--scenario", str(SCENARIO), "--backend", "sumo", "--method", method,
           "--seed", str(seed),
           "--episodes", str(episodes), "--eval-episodes", "0", "--snapshot-every", "0",
           "--no-progress", "--out", str(out), "--resume"]  # fmt: skip
    run(cmd, env, out.parent / f"{out.name}.log")


def evaluate(policy: Path, episodes: int, out: Path) -> list[float]:
    """Test success % at N_sv = 0..6 (the summary rows of ``evaluate``)."""
    if not (out / "summary.csv").exists():
        run([str(BIN), "evaluate", "--policy", str(policy), "--scenario", str(SCENARIO),
             "--backend", "sumo",
             "--episodes", str(episodes), "--no-progress", "--out", str(out)], {},
            out.parent / f"{out.name}.log")  # fmt: skip
    with (out / "summary.csv").open() as f:
        rows = list(csv.DictReader(f))
    return [100.0 * float(r["success"]) for r in rows]


def first_difference(a: Path, b: Path) -> int | None:
    """The first episode whose metrics row (wall clock aside) differs; None if none does."""
    keep = [c for c in COLUMNS if c not in WALL_COLUMNS]
    ra, rb = read_metrics(a), read_metrics(b)
    for i, (x, y) in enumerate(zip(ra, rb, strict=False)):
        if [x[c] for c in keep] != [y[c] for c in keep]:
            return i
    return None if len(ra) == len(rb) else min(len(ra), len(rb))


def same_weights(a: Path, b: Path) -> bool:
    sa, sb = load_policy(a).state_dict(), load_policy(b).state_dict()
    return all(torch.equal(sa[k], sb[k]) for k in sa)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--method", default="rd-acppo-exp")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--same-stack-seeds", type=int, nargs="*", default=[0])
    parser.add_argument("--episodes", type=int, default=20000, help="training episodes")
    parser.add_argument("--test-episodes", type=int, default=200, help="per N_sv")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "repro")
    args = parser.parse_args()
    committed = {s: ROOT / "results" / "sumo" / args.method / f"seed{s}" for s in args.seeds}
    jobs = [("same", s, {}) for s in args.same_stack_seeds]
    jobs += [("second", s, SECOND_STACK) for s in args.seeds]
    folder = {(stack, s): args.out / stack / args.method / f"seed{s}" for stack, s, _ in jobs}
    with ThreadPoolExecutor(args.jobs) as pool:
        list(pool.map(lambda j: train(args.method, j[1], args.episodes, folder[j[:2]], j[2]), jobs))
        evals = {("committed", s): committed[s] / "policy.pt" for s in args.seeds}
        evals |= {key: f / "policy.pt" for key, f in folder.items()}

        def test(key: tuple[str, int]) -> list[float]:
            return evaluate(
                evals[key], args.test_episodes, args.out / "eval" / f"{key[0]}_{key[1]}"
            )

        success = dict(zip(evals, pool.map(test, evals), strict=True))
    print(
        f"{args.method} on SUMO, {args.episodes} training episodes; test success % at "
        f"N_sv = 0..6, {args.test_episodes} test episodes per N_sv (evaluation seed 0)"
    )
    for (stack, s), f in folder.items():
        kept = metrics_path(committed[s])
        if kept is None:
            raise SystemExit(f"{committed[s]}: no metrics.csv(.gz) of the committed run")
        diff = first_difference(kept, f / "metrics.csv")
        weights = same_weights(committed[s] / "policy.pt", f / "policy.pt")
        rows = "identical rows" if diff is None else f"first differing row: episode {diff}"
        print(f"  {stack} stack, seed {s}: {rows}; final policy bit-equal: {weights}")
    print("| seed | committed | second stack | difference of the means |")
    print("|---:|---|---|---:|")
    diffs, means = [], []
    for s in args.seeds:
        a, b = success[("committed", s)], success[("second", s)]
        ma, mb = statistics.mean(a), statistics.mean(b)
        diffs.append(mb - ma)
        means.append(ma)
        cells = [" / ".join(f"{x:.1f}" for x in v) for v in (a, b)]
        print(f"| {s} | {cells[0]} (mean {ma:.1f}) | {cells[1]} (mean {mb:.1f}) | {mb - ma:+.1f} |")
    spread = statistics.stdev(means) if len(means) > 1 else float("nan")
    print(f"seed spread (std of the committed seeds' mean success): {spread:.2f} points; "
          f"cross-stack |difference|: mean {statistics.mean(abs(d) for d in diffs):.2f}, "
          f"largest {max(abs(d) for d in diffs):.2f} points")  # fmt: skip


if __name__ == "__main__":
    main()
