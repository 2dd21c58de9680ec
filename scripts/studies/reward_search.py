"""Search the reward's [ours] values with Optuna, on training-range scenes only.

Each trial draws the reward constants, audits them with the reference drivers (a reward under
which a driver that collides more earns more, or a safe driver earns less on denser arms, is
pruned without training), trains RD-ACPPO (Exp) on SUMO, and scores the greedy policy on
validation scenes (from the training range, never the test scenes): the worst success rate
over N_sv = 0..6 minus the collision rate at N_sv = 6. Trials run in ``--jobs`` worker
processes (libsumo holds one simulation per process) sharing one SQLite study, so a stopped
search resumes where it was. The summary goes to ``--summary`` (markdown).

    .venv/bin/python scripts/studies/reward_search.py --trials 24 --episodes 12000 --jobs 2

``--study reward`` (with ``--space first``) is the first search, in ``reports/reward_search.md``;
the default ``reward2`` widens the collision prices, adds the entropy bonus, prunes on the
discounted audit as well, and starts from the best trial of ``--warm-start`` (a study.db).
``--study reward3 --space time`` searches only the time-out and living values.
``--study reward4 --space both --backends sumo,highway`` searches them again with the paper's
sign of the survival reward (r_l >= 0), trains and validates every trial on both backends and
scores it by the worse of the two: the chosen reward must not make either backend's policy
stand still or rush.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: The search spaces: (low, high, log scale) of each [ours] value searched. "first" is the
#: first search's; "wide" (the second) lets collisions cost up to ten times more (the first
#: search's best trials sat at its alpha3 bound) and searches PPO's entropy bonus too.
SPACES = {
    "first": {
        "alpha1": (0.5, 5.0, False),
        "alpha2": (5.0, 30.0, False),
        "alpha3": (-1.0, 0.0, False),
        "alpha4": (-150.0, -10.0, False),
        "timeout": (-30.0, -1.0, False),
        "living": (0.0, 0.5, False),
    },
    "wide": {
        "alpha1": (0.2, 5.0, True),
        "alpha2": (5.0, 40.0, False),
        "alpha3": (-4.0, 0.0, False),
        "alpha4": (-500.0, -20.0, False),
        "timeout": (-30.0, -1.0, False),
        "living": (0.0, 0.3, False),
        "entropy_coef": (0.001, 0.03, True),
        "frame": ("world", "ego"),
    },
    # The third: the price of time, around the second search's best (the default scenario's
    # other values). Half the failures of its policies were time-outs of an EV that stopped
    # 55-65 m back and waited for every SV to leave the scene, paid to wait by a positive
    # living reward; here living may be a cost and a time-out a large loss. alpha1 too: with
    # a living cost, a safe driver's longer waits on denser arms must still pay ("dense").
    "time": {
        "alpha1": (0.3, 5.0, True),
        "timeout": (-150.0, -5.0, False),
        "living": (-0.3, 0.1, False),
    },
    # The fourth: the price of time with the paper's sign of the survival reward ("a positive
    # reward when the agent ... maintains survival"), scored on both backends: under the
    # second search's reward highway-env policies stood still.
    "both": {
        "alpha1": (0.5, 6.0, True),
        "timeout": (-150.0, -5.0, False),
        "living": (0.0, 0.1, False),
    },
}
#: Values searched that belong to [ppo] and to [observation]; the rest are [reward]'s.
PPO_KEYS = ("entropy_coef",)
OBSERVATION_KEYS = ("frame",)
#: Values a space did not search but ran with (the default scenario supplies the rest): the
#: first search ran with the entropy bonus of its day.
BASE = {"first": {"entropy_coef": 0.01}, "wide": {}, "time": {}, "both": {}}
#: Audit flags that prune a trial, per space: the first search pruned on the undiscounted
#: ordering only; the second also on the discounted one (what PPO maximises with gamma 0.9).
PRUNE_ON = {
    "first": ("safety", "dense"),
    "wide": ("safety", "safety-discounted", "dense"),
    "time": ("safety", "safety-discounted", "dense"),
    "both": ("safety", "safety-discounted", "dense"),
}


def scenario_with(params: dict[str, float], space: str = "wide"):  # type: ignore[no-untyped-def]
    """The default scenario with the space's base values and the trial's (off-road priced as
    a collision)."""
    from sumo_acl.scenario import load_scenario

    base = load_scenario()
    params = {**BASE[space], **params}
    ppo_params = {k: v for k, v in params.items() if k in PPO_KEYS}
    obs_params = {k: v for k, v in params.items() if k in OBSERVATION_KEYS}
    reward_params = {
        k: v for k, v in params.items() if k not in PPO_KEYS and k not in OBSERVATION_KEYS
    }
    offroad = params.get("alpha4", base.reward.offroad)
    reward = dataclasses.replace(base.reward, **reward_params, offroad=offroad)
    ppo = dataclasses.replace(base.ppo, **ppo_params)
    observation = dataclasses.replace(base.observation, **obs_params)
    return dataclasses.replace(base, reward=reward, ppo=ppo, observation=observation)


def suggest(trial, space: dict) -> dict:  # type: ignore[no-untyped-def,type-arg]
    """The trial's values: a float range (low, high, log) or a tuple of string choices."""
    out = {}
    for key, spec in space.items():
        if all(isinstance(c, str) for c in spec):
            out[key] = trial.suggest_categorical(key, list(spec))
        else:
            lo, hi, log = spec
            out[key] = trial.suggest_float(key, lo, hi, log=log)
    return out


def objective(trial, args: argparse.Namespace) -> float:  # type: ignore[no-untyped-def]
    """Audit, train, validate one reward."""
    import optuna

    from sumo_acl.drivers import DRIVERS, make_driver
    from sumo_acl.envs import ENV_IDS
    from sumo_acl.evaluation import evaluate, summarize
    from sumo_acl.evaluation.audit import audit_flags, run_audit
    from sumo_acl.ppo import load_policy
    from sumo_acl.typedconfig import dumps

    params = suggest(trial, SPACES[args.space])
    scenario = scenario_with(params, args.space)
    drivers = {name: make_driver(name, scenario) for name in DRIVERS}
    backends = args.backends.split(",")
    rows = run_audit(scenario, drivers, backends, range(7), args.audit_episodes, 0, "validation")
    flags = [f for f in audit_flags(rows) if f.kind in PRUNE_ON[args.space]]
    trial.set_user_attr("audit_flags", len(flags))
    if flags:
        trial.set_user_attr("pruned_by", flags[0].message)
        raise optuna.TrialPruned(f"{len(flags)} audit flags: {flags[0].message}")
    folder = Path(args.out) / f"trial{trial.number:03d}"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "scenario.toml").write_text(dumps(scenario))
    scores = []
    for backend in backends:
        episodes = args.episodes if backend == "sumo" else args.highway_episodes
        run = folder / ("run" if backend == "sumo" else f"run_{backend}")
        start = time.perf_counter()
        cmd = [sys.executable, "-m", "sumo_acl.cli", "train", "--method", "rd-acppo-exp",
               "--backend", backend, "--scenario", str(folder / "scenario.toml"),
               "--seed", str(args.train_seed), "--episodes", str(episodes),
               "--eval-episodes", "0", "--snapshot-every", "0", "--no-progress", "--resume",
               "--out", str(run)]  # fmt: skip
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
        # SUMO's attributes keep the earlier studies' names; another backend's get a suffix.
        tag = "" if backend == "sumo" else f"_{backend}"
        trial.set_user_attr(f"train_s{tag}", round(time.perf_counter() - start, 1))
        actor = load_policy(run / "policy.pt")
        records = evaluate(actor, ENV_IDS[backend], scenario, range(7), args.val_episodes, 0,
                           split="validation")  # fmt: skip
        summaries = summarize(records)
        success = [s.rates["success"].value for s in summaries]
        collision6 = summaries[-1].rates["collision"].value
        trial.set_user_attr(f"success{tag}", success)
        trial.set_user_attr(f"collision6{tag}", collision6)
        trial.set_user_attr(f"time{tag}", [s.mean_success_time for s in summaries])
        scores.append(min(success) - collision6)
    return min(scores)


def worker(args: argparse.Namespace) -> None:
    """One process of the search: trials until the study has ``--trials`` finished ones."""
    import optuna
    import torch

    torch.set_num_threads(1)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    # Each worker its own seeded sampler; with parallel workers the order of trials (and so
    # the study) depends on timing: reproducible per worker, not as a whole.
    sampler = optuna.samplers.TPESampler(seed=args.sampler_seed + 1 + args.worker_index)
    study = optuna.load_study(study_name=args.study, storage=args.storage, sampler=sampler)
    while True:
        done = [t for t in study.trials if t.state.is_finished()]
        if len(done) >= args.trials:
            return
        study.optimize(
            lambda t: objective(t, args), n_trials=1, catch=(subprocess.CalledProcessError,)
        )


def summary(args: argparse.Namespace) -> str:
    """The study as markdown: every trial, best first."""
    import optuna

    study = optuna.load_study(study_name=args.study, storage=args.storage)
    space = SPACES[args.space]
    trials = [t for t in study.trials if t.state.is_finished()]
    complete = sorted((t for t in trials if t.value is not None), key=lambda t: -t.value)
    pruned = [t for t in trials if t.state == optuna.trial.TrialState.PRUNED]
    lines = [
        "# Reward search", "",
        f"`scripts/studies/reward_search.py --trials {args.trials} --episodes {args.episodes} "
        f"--jobs {args.jobs} --study {args.study} --space {args.space}"
        + (f" --backends {args.backends}" if getattr(args, "backends", "sumo") != "sumo" else "")
        + "`: Optuna TPE (seed "
        f"{args.sampler_seed}) over {', '.join(space)}; "
        f"RD-ACPPO (Exp), training seed {args.train_seed}, {args.episodes} episodes per trial; "
        f"validation: {args.val_episodes} episodes per N_sv on training-range scenes. Score: "
        "worst success over N_sv minus the collision rate at N_sv = 6"
        + (" (the worse backend's)." if getattr(args, "backends", "sumo") != "sumo" else "."),
        "",
        f"{len(trials)} trials: {len(complete)} trained, {len(pruned)} pruned by the reward "
        f"audit (flags {', '.join(PRUNE_ON[args.space])}: a riskier driver earning more, or a "
        "safe one earning less on denser arms).", "",
    ]  # fmt: skip
    both = any("success_highway" in t.user_attrs for t in complete)
    tags = ["", "_highway"] if both else [""]
    names = {"": "SUMO " if both else "", "_highway": "highway-env "}
    head = "| trial | score | " + " | ".join(
        f"{names[g]}success % N_sv 0..6 | {names[g]}coll. % at 6" for g in tags
    )
    lines += [
        head + " | " + " | ".join(space) + " | train s |",
        "|---:|---:|" + "---|---:|" * len(tags) + "---:|" * len(space) + "---:|",
    ]
    for t in complete:
        cells = []
        for g in tags:
            success = " / ".join(f"{100 * v:.0f}" for v in t.user_attrs.get(f"success{g}", []))
            cells.append(f"{success} | {100 * t.user_attrs.get(f'collision6{g}', 0.0):.1f}")
        train_s = " + ".join(str(t.user_attrs.get(f"train_s{g}", "")) for g in tags)
        lines.append(
            f"| {t.number} | {t.value:.3f} | " + " | ".join(cells) + " | "
            + " | ".join(_cell(t.params[k]) for k in space)
            + f" | {train_s} |"
        )  # fmt: skip
    if pruned:
        lines += ["", "Pruned:", "", "| trial | " + " | ".join(space) + " | first flag |",
                  "|---:|" + "---:|" * len(space) + "---|"]  # fmt: skip
        for t in sorted(pruned, key=lambda t: t.number):
            lines.append(
                f"| {t.number} | " + " | ".join(_cell(t.params[k]) for k in space)
                + f" | {t.user_attrs.get('pruned_by', '')} |"
            )  # fmt: skip
    if complete:
        lines += [
            "",
            "Best: "
            + json.dumps(
                {k: v if isinstance(v, str) else round(v, 4) for k, v in complete[0].params.items()}
            ),
        ]
    return "\n".join(lines) + "\n"


def main() -> int:
    """Create or resume the study, run the workers, write the summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=24)
    parser.add_argument("--episodes", type=int, default=12000, help="training episodes per trial")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    parser.add_argument("--train-seed", type=int, default=100, help="training seed of every trial")
    parser.add_argument("--val-episodes", type=int, default=60, help="validation episodes per N_sv")
    parser.add_argument("--audit-episodes", type=int, default=30, help="audit episodes per N_sv")
    parser.add_argument("--backends", default="sumo",
                        help="comma-separated: audit, train and validate on each; the score is "
                        "the worst backend's")  # fmt: skip
    parser.add_argument("--highway-episodes", type=int, default=8000,
                        help="training episodes per trial on highway-env")  # fmt: skip
    parser.add_argument("--sampler-seed", type=int, default=0)
    parser.add_argument("--study", default="reward2", help="study name in --out/study.db")
    parser.add_argument("--space", choices=sorted(SPACES), default="wide")
    parser.add_argument("--warm-start", type=Path, default=None,
                        help="a study.db: a new study first tries its best values")  # fmt: skip
    parser.add_argument("--out", default=str(ROOT / "runs" / "reward_search"))
    parser.add_argument("--summary", type=Path, default=None,
                        help="markdown summary (default reports/STUDY_search.md)")  # fmt: skip
    parser.add_argument("--summary-only", action="store_true",
                        help="write the summary of the study in --out and stop")  # fmt: skip
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--worker-index", type=int, default=0, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.summary is None:
        args.summary = ROOT / "reports" / f"{args.study}_search.md"
    Path(args.out).mkdir(parents=True, exist_ok=True)
    args.storage = f"sqlite:///{Path(args.out) / 'study.db'}"
    if args.worker:
        worker(args)
        return 0
    import optuna

    study = optuna.create_study(
        study_name=args.study, storage=args.storage, direction="maximize", load_if_exists=True,
        sampler=optuna.samplers.TPESampler(seed=args.sampler_seed),
    )  # fmt: skip
    if args.warm_start is not None and not study.trials and not args.summary_only:
        study.enqueue_trial(warm_start(args.warm_start, SPACES[args.space], args.study))
    if args.summary_only:
        return _write_summary(args)
    argv = sys.argv[1:]
    procs = [
        subprocess.Popen([sys.executable, __file__, *argv, "--worker", "--worker-index", str(i)])
        for i in range(args.jobs)
    ]
    codes = [p.wait() for p in procs]
    return max(_write_summary(args), *codes)


def _cell(value: float | str) -> str:
    return value if isinstance(value, str) else f"{value:.3g}"


def warm_start(db: Path, space: dict, this: str) -> dict:  # type: ignore[type-arg]
    """The best values of the other study in ``db``, clipped into ``space``; values it did not
    search take those it ran with (the first search's base, then the default scenario's)."""
    import optuna

    from sumo_acl.scenario import load_scenario

    if not db.is_file():
        raise SystemExit(f"--warm-start {db}: no such study file")
    storage = f"sqlite:///{db}"
    names = [n for n in optuna.get_all_study_names(storage) if n != this]
    if len(names) != 1:
        raise SystemExit(f"--warm-start {db}: holds studies {names}; give a file with one other")
    finished = [t for t in optuna.load_study(study_name=names[0], storage=storage).trials
                if t.value is not None]  # fmt: skip
    if not finished:
        raise SystemExit(f"--warm-start {db}: study {names[0]!r} has no finished trial")
    best = {**BASE["first"], **max(finished, key=lambda t: t.value).params}
    base = load_scenario()
    out = {}
    for key, spec in space.items():
        if key in OBSERVATION_KEYS:
            out[key] = best.get(key, getattr(base.observation, key))
            continue
        lo, hi, _ = spec
        default = getattr(base.ppo if key in PPO_KEYS else base.reward, key)
        out[key] = min(max(best.get(key, default), lo), hi)
    return out


def _write_summary(args: argparse.Namespace) -> int:
    text = summary(args)
    tmp = args.summary.with_name(f".{args.summary.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, args.summary)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
