"""Score policies on the members of the junction family they trained on (never the held-out split).

    .venv/bin/python scripts/studies/family_validation.py --policy RUN/policy.pt [--policy ...]
        [--scenario scenarios/family.toml] [--minor-episodes 60] [--other-episodes 20]
        [--jobs 2]

Choosing between training variants by their held-out score would tune on the test set. This
scores them on the family's own members instead, on the evaluation's validation scenes (seeds
of the training range, not the test scenes), in two groups: the priority junctions on whose
minor arm the EV starts (it must yield to traffic that never slows for it: where the
family-trained policies fail) and the others. Per policy it prints each group's mean success
(the mean over N_sv = 0..6 of each member's rate, then over the group's members) with the
collision and time-out rates, and the mean over all members. A policy file or a reference
driver (``driver:keep``) may be named.
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
from collections import Counter
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
N_SV = tuple(range(7))


def ev_on_minor_arm(member: Path, ego_arm: str) -> bool:
    """A priority junction where none of the EV's movements is on a priority link."""
    from sumo_acl.netgen import load_spec, network_files
    from sumo_acl.netgen.layout import read_layout
    from sumo_acl.netgen.spec import in_edge

    files = network_files(member)
    if load_spec(files.spec).junction_type != "priority":
        return False
    major = read_layout(files.net).major_movements()
    return not any(start == in_edge(ego_arm) for start, _ in major)


def score(job: tuple[str, str, str, int]) -> tuple[str, str, dict[str, float]]:
    """(policy, member, outcome shares averaged over N_sv) of one member's evaluation."""
    import dataclasses

    import torch

    import sumo_acl
    from sumo_acl.drivers import make_driver
    from sumo_acl.evaluation import evaluate
    from sumo_acl.ppo import load_policy
    from sumo_acl.scenario import load_scenario

    torch.set_num_threads(1)  # one process per core
    who, scenario_file, member, episodes = job
    base = load_scenario(scenario_file)
    scenario = dataclasses.replace(base, network=dataclasses.replace(base.network, dir=member))
    policy = make_driver(who.split(":", 1)[1], scenario) if who.startswith("driver:") else (
        load_policy(who)
    )  # fmt: skip
    records = evaluate(policy, sumo_acl.SUMO_ENV_ID, scenario, N_SV, episodes, 0,
                       split="validation")  # fmt: skip
    shares: dict[str, float] = {}
    for outcome in ("success", "collision", "timeout"):
        per_n = [sum(r.outcome == outcome for r in records if r.n_sv == n) / episodes for n in N_SV]
        shares[outcome] = 100 * statistics.mean(per_n)
    return who, member, shares


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy", action="append", required=True,
                        help="a policy file, or driver:NAME (repeatable)")  # fmt: skip
    parser.add_argument("--scenario", default=str(REPO / "scenarios" / "family.toml"))
    parser.add_argument("--minor-episodes", type=int, default=60, help="per N_sv and member")
    parser.add_argument("--other-episodes", type=int, default=20, help="per N_sv and member")
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    from sumo_acl.netgen.family import members
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    folders = members(scenario.network.dir)
    minor = {str(m) for m in folders if ev_on_minor_arm(m, scenario.network.ego_arm)}
    jobs = [
        (
            who,
            args.scenario,
            str(m),
            args.minor_episodes if str(m) in minor else args.other_episodes,
        )
        for who in args.policy
        for m in folders
    ]
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        results = pool.map(score, jobs, chunksize=1)
    print(f"family {scenario.network.dir}: {len(folders)} members, {len(minor)} with the EV on a "
          f"minor arm ({args.minor_episodes} validation episodes per N_sv each), "
          f"{len(folders) - len(minor)} others ({args.other_episodes} each)")  # fmt: skip
    print(f"{'policy':48s}{'minor arm: S / C / T %':>24s}{'others: S / C / T %':>22s}"
          f"{'all: S %':>10s}")  # fmt: skip
    for who in args.policy:
        groups: dict[bool, list[dict[str, float]]] = {True: [], False: []}
        for w, member, shares in results:
            if w == who:
                groups[member in minor].append(shares)

        def cell(rows: list[dict[str, float]]) -> str:
            mean = Counter()
            for r in rows:
                mean.update(r)
            return " / ".join(f"{mean[k] / len(rows):.1f}" for k in ("success", "collision",
                                                                     "timeout"))  # fmt: skip

        overall = statistics.mean(r["success"] for rows in groups.values() for r in rows)
        print(f"{who:48s}{cell(groups[True]):>24s}{cell(groups[False]):>22s}{overall:10.1f}")


if __name__ == "__main__":
    main()
