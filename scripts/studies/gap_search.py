"""Tune the gap-acceptance rule's thresholds for a traffic mode, on validation scenes.

    .venv/bin/python scripts/studies/gap_search.py [--traffic steady] [--trials 30] [--episodes 40]
        [--jobs 2] [--seed 0] [--check-episodes 100]

Searches (Optuna's seeded TPE sampler) the rule's time margin around each SV's occupancy of the
junction box, the acceleration and the slowest crossing speed it assumes for the SVs, its commit
distance and its horizon (SVs due later are not waited for), on the validation split (scenes
from the training range, never the test scenes), ``--episodes`` per N_sv = 0..6. A trial scores
its mean success over N_sv minus twice its mean collision rate (a collision costs more than a
time-out). Prints every trial, then the best settings and the default rule side by side on
``--check-episodes`` fresh validation episodes per N_sv (another evaluation seed), with Wilson
95% intervals.
"""

from __future__ import annotations

import argparse
import dataclasses

import optuna

from sumo_acl.drivers import GapAcceptanceDriver, gap_settings
from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.evaluation import evaluate, format_table, summarize
from sumo_acl.scenario import Scenario, load_scenario

#: What the search may change, with its range.
SPACE = {
    "margin": (0.0, 1.5),
    "sv_accel": (0.5, 3.0),
    "sv_cross_speed": (2.0, 10.0),
    "commit_distance": (1.0, 8.0),
    "horizon": (1.0, 10.0),
}


def score(driver: GapAcceptanceDriver, scenario: Scenario, episodes: int, seed: int,
          jobs: int) -> tuple[float, float, float]:  # fmt: skip
    """(score, mean success, mean collision rate) on validation scenes."""
    records = evaluate(
        driver, SUMO_ENV_ID, scenario, range(7), episodes, seed, split="validation", jobs=jobs
    )
    summaries = summarize(records)
    success = sum(s.rates["success"].value for s in summaries) / len(summaries)
    collision = sum(s.rates["collision"].value for s in summaries) / len(summaries)
    return success - 2 * collision, success, collision


def main() -> None:
    """Run the search and print the check."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--traffic", choices=("fixed", "steady"), default="steady")
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--episodes", type=int, default=40, help="per N_sv, per trial")
    parser.add_argument("--check-episodes", type=int, default=100, help="per N_sv, the check")
    parser.add_argument("--jobs", type=int, default=2, help="processes per evaluation")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    base = load_scenario()
    scenario = dataclasses.replace(
        base, traffic=dataclasses.replace(base.traffic, mode=args.traffic)
    )
    default = gap_settings(scenario)

    def objective(trial: optuna.Trial) -> float:
        values = {k: trial.suggest_float(k, lo, hi) for k, (lo, hi) in SPACE.items()}
        driver = GapAcceptanceDriver(dataclasses.replace(default, **values))
        value, success, collision = score(driver, scenario, args.episodes, args.seed, args.jobs)
        print(f"trial {trial.number:>3}: success {100 * success:5.1f}% collisions "
              f"{100 * collision:4.1f}%  " + " ".join(f"{k} {v:.2f}" for k, v in values.items()),
              flush=True)  # fmt: skip
        return value

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(
        direction="maximize", sampler=optuna.samplers.TPESampler(seed=args.seed)
    )
    # The default rule first (its horizon, infinite, as the range's top).
    study.enqueue_trial({k: min(getattr(default, k), SPACE[k][1]) for k in SPACE})
    study.optimize(objective, n_trials=args.trials)
    best = dataclasses.replace(default, **study.best_params)
    print(f"\nbest (trial {study.best_trial.number}): "
          + ", ".join(f"{k} = {v:.2f}" for k, v in study.best_params.items()))  # fmt: skip
    check_seed = args.seed + 1
    for name, settings in (("default rule", default), ("best rule", best)):
        records = evaluate(
            GapAcceptanceDriver(settings), SUMO_ENV_ID, scenario, range(7), args.check_episodes,
            check_seed, split="validation", jobs=args.jobs,
        )  # fmt: skip
        print(f"\n{name}, {args.traffic} traffic, {args.check_episodes} validation episodes "
              f"per N_sv (seed {check_seed}):")  # fmt: skip
        print(format_table(summarize(records)))


if __name__ == "__main__":
    main()
