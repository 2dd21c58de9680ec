"""Ablate the learner's options in steady traffic, on validation scenes (never the test scenes).

    .venv/bin/python scripts/studies/learner_ablation.py [--episodes 10000] [--seeds 0 1]
        [--workers 2] [--eval-episodes 100] [--variants baseline masked arrival+masked]
        [--traffic steady] [--out runs/ablation]

Each variant is ``scenarios/paper.toml`` in steady traffic (``traffic.mode = "steady"``; or
``--traffic fixed``) with some settings changed (:data:`VARIANTS`; ``a+b`` is the union of
both): e.g. ``terminal`` a time-out ends the episode for the critic (``bootstrap_timeouts =
false``: the observation carries the clock, so a time-out is a real end), ``scaled`` rewards
over the running spread of the discounted return (``reward_scaling = "returns"``), ``masked``
the lanes row and no-op lane changes masked, ``brake5`` each SV the EV makes brake hard costs
5 (``reward.hard_braking``), ``goal25`` the goal 25 m along the exit arm,
``literal`` the literal reading of the paper's "Exp". Each variant and seed trains with ``sumo-acl
train`` (RD-ACPPO (Exp), ``--episodes``, no evaluation), then its greedy policy is tested with
``sumo-acl evaluate --split validation`` in the same traffic (``--eval-episodes`` per N_sv =
0..6, evaluation seed 0). A finished run or evaluation is kept and reused. Prints per variant
and seed the success % at each N_sv and the mean, the mean and worst collision % and the SVs
made to brake hard per episode; then each variant's mean over seeds.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import statistics
import subprocess
import sys
from pathlib import Path

import torch

from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.typedconfig import dumps

#: The settings each variant changes, by scenario section.
VARIANTS: dict[str, dict[str, dict[str, object]]] = {
    "baseline": {},
    "terminal": {"ppo": {"bootstrap_timeouts": False}},
    "scaled": {"ppo": {"reward_scaling": "returns"}},
    "both": {"ppo": {"bootstrap_timeouts": False, "reward_scaling": "returns"}},
    "arrival": {"observation": {"arrival": True}},
    "ego-frame": {"observation": {"frame": "ego"}},
    "gamma95": {"ppo": {"gamma": 0.95}},
    "entropy01": {"ppo": {"entropy_coef": 0.01}},
    "literal": {"curriculum": {"exp_reading": "literal"}},
    "goal25": {"ego": {"goal": "exit_road"}},
    "masked": {"observation": {"lanes": True}, "ppo": {"mask_actions": True}},
    "coll2x": {"reward": {"alpha3": -3.6, "alpha4": -582.0, "offroad": -582.0}},
    "alpha02": {"curriculum": {"alpha": 0.02}},
    "alpha01": {"curriculum": {"alpha": 0.01}},
    "noclock": {"observation": {"clock": False}},
    "brake5": {"reward": {"hard_braking": -5.0}},
    "brake20": {"reward": {"hard_braking": -20.0}},
    "long": {},  # a name for runs of another --episodes count
}


def variant_scenario(name: str, traffic: str = "steady") -> Scenario:
    """``scenarios/paper.toml`` in ``traffic``, with the variant's settings."""
    scenario = load_scenario()
    changes: dict[str, dict[str, object]] = {"traffic": {"mode": traffic}}
    for part in name.split("+"):  # "a+b": the changes of both
        for section, settings in VARIANTS[part].items():
            changes[section] = {**changes.get(section, {}), **settings}
    for section, settings in changes.items():
        value = dataclasses.replace(getattr(scenario, section), **settings)
        scenario = dataclasses.replace(scenario, **{section: value})
    return scenario


def variant_name(name: str) -> str:
    """An argparse type: a variant, or variants joined by "+"."""
    unknown = [part for part in name.split("+") if part not in VARIANTS]
    if unknown:
        raise argparse.ArgumentTypeError(
            f"{', '.join(unknown)}: not a variant; allowed: {', '.join(VARIANTS)}"
        )
    return name


def cli(*args: str) -> None:
    """Run ``sumo-acl ARGS`` in a fresh process (its output to this one's)."""
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    subprocess.run([sys.executable, "-c", code, *args], check=True)


def finished(run: Path) -> bool:
    """Whether the run in ``run`` trained to its end (its checkpoint says so)."""
    try:
        return bool(torch.load(run / "checkpoint.pt", weights_only=True)["complete"])
    except FileNotFoundError:
        return False


def success_rates(folder: Path) -> tuple[list[float], list[float], list[float]]:
    """Success %, collision % and SVs made to brake hard per episode, per N_sv (summary.csv)."""
    with (folder / "summary.csv").open() as f:
        rows = list(csv.DictReader(f))
    return (
        [100 * float(r["success"]) for r in rows],
        [100 * float(r["collision"]) for r in rows],
        [float(r["hard_brakes"]) for r in rows],
    )


def main() -> None:
    """Train, evaluate and print."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=10000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument(
        "--variants",
        nargs="+",
        type=variant_name,
        default=list(VARIANTS),
        help=f"of {', '.join(VARIANTS)}, or several joined by + (their union)",
    )
    parser.add_argument("--traffic", choices=("steady", "fixed"), default="steady")
    parser.add_argument("--out", type=Path, default=Path("runs/ablation"))
    args = parser.parse_args()
    results: dict[str, list[tuple[list[float], list[float], list[float]]]] = {}
    for name in args.variants:
        scenario_file = args.out / name / "scenario.toml"
        scenario_file.parent.mkdir(parents=True, exist_ok=True)
        scenario_file.write_text(dumps(variant_scenario(name, args.traffic)))
        for seed in args.seeds:
            run = args.out / name / f"seed{seed}"
            if not finished(run):
                cli("train", "--scenario", str(scenario_file), "--seed", str(seed),
                    "--episodes", str(args.episodes), "--workers", str(args.workers),
                    "--eval-episodes", "0", "--no-progress", "--out", str(run),
                    *(["--resume"] if run.exists() else []))  # fmt: skip
            evaluation = args.out / name / f"eval-seed{seed}"
            if not (evaluation / "summary.csv").exists():
                cli("evaluate", "--policy", str(run / "policy.pt"), "--scenario",
                    str(scenario_file), "--split", "validation", "--traffic", args.traffic,
                    "--episodes", str(args.eval_episodes), "--jobs", str(args.workers),
                    "--no-ssm", "--no-progress", "--out", str(evaluation))  # fmt: skip
            results.setdefault(name, []).append(success_rates(evaluation))
    print(f"\n{args.traffic} traffic, validation scenes, {args.eval_episodes} episodes per N_sv; "
          f"{args.episodes} training episodes of RD-ACPPO (Exp)")  # fmt: skip
    print(f"{'variant':<10} {'seed':>4}  " + " ".join(f"{n:>5}" for n in range(7))
          + f"  {'mean':>5}  {'coll.':>5}  {'max c':>5}  {'brake':>5}")  # fmt: skip
    for name, runs in results.items():
        for seed, (success, collision, braked) in zip(args.seeds, runs, strict=True):
            cells = " ".join(f"{x:5.1f}" for x in success)
            mean, coll = statistics.mean(success), statistics.mean(collision)
            print(f"{name:<10} {seed:>4}  {cells}  {mean:5.1f}  {coll:5.1f}  "
                  f"{max(collision):5.1f}  {statistics.mean(braked):5.2f}")  # fmt: skip
    print()
    for name, runs in results.items():
        means = [statistics.mean(s) for s, _, _ in runs]
        collisions = [statistics.mean(c) for _, c, _ in runs]
        # The targets' reading: collisions per N_sv as the mean over seeds, then the worst N_sv.
        worst = max(statistics.mean(c[n] for _, c, _ in runs) for n in range(7))
        braked = statistics.mean(statistics.mean(b) for _, _, b in runs)
        print(f"{name:<10} mean success over seeds {statistics.mean(means):5.1f} "
              f"(seeds {', '.join(f'{m:.1f}' for m in means)}), collisions "
              f"{statistics.mean(collisions):.1f} (worst N_sv {worst:.1f}), hard brakes per "
              f"episode {braked:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
