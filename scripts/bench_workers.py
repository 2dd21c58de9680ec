"""Training throughput with 1, 2, ... rollout workers, the env step against its floor, and a
projection to more cores from the measured costs.

    .venv/bin/python scripts/bench_workers.py [--episodes 3000] [--seed 5] [--workers 1 2 ...]
        [--method rd-acppo-exp] [--floor-episodes 100] [--repeat 3]

In one run: ``sumo-acl train`` (no evaluation) for each worker count on the same seed and
episode count, as env steps/s including the PPO updates over the training loop (start-up is
listed apart: the command's whole wall time), in ``--repeat`` rounds of all counts back to back,
each round's ratios compared (the machine's speed drifts over minutes); then the costs the
projection is built from, measured in this process: an env step in a rollout worker (the actor's
action included), the SUMO env step and the bare libsumo loop that replays the same episodes
(``scripts/bench_env.py``'s floor), one PPO update on a full rollout, and one rollout part's
round trip through a worker pipe (the plan and weights out, the arrays back). The projection for
N cores is

    steps/s(N) = R / (R / N * step + N * transfer(R / N) + update)

with R the rollout's steps: collection in parallel, transfers received one after another, the
update serial (the learner writes its rows while the workers collect: left out). It assumes a
core per worker and no slowdown from sharing memory: a projection, not a measurement. Compare
ratios within one run: machines are noisy.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import statistics
import subprocess
import sys
import tempfile
import time
from multiprocessing.connection import Connection
from pathlib import Path

import numpy as np
import torch
from bench_env import FLOOR_SCENARIO, machine, run_env, run_floor

from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.envs.intersection import network_tasks
from sumo_acl.envs.observation import observation_shape
from sumo_acl.ppo import PPO, Rollout
from sumo_acl.scenario import load_scenario
from sumo_acl.train.collect import DrawPlan, RolloutPart, RolloutWorker, make_env

#: Cores the projection is stated for.
PROJECTED_CORES = (8, 16, 64)


def train(workers: int, episodes: int, seed: int, method: str) -> tuple[int, float, float]:
    """``sumo-acl train`` with ``workers`` rollout workers, as a user runs it.

    Returns the env steps, the training loop's wall seconds (what ``train`` reports: from the
    first rollout to the last update) and the whole command's wall seconds (start-up included).
    """
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        command = [
            sys.executable, "-m", "sumo_acl.cli", "train", "--method", method,
            "--episodes", str(episodes), "--seed", str(seed), "--workers", str(workers),
            "--eval-episodes", "0", "--checkpoint-every", str(10**9), "--snapshot-every", "0",
            "--no-progress", "--out", str(out),
        ]  # fmt: skip
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        whole = time.perf_counter() - start
        state = torch.load(out / "checkpoint.pt", weights_only=True)
        return int(state["steps"]), float(state["wall_s"]), whole


def worker_step_seconds(steps: int, seed: int) -> float:
    """Seconds per env step of a rollout worker collecting ``steps`` steps in this process."""
    scenario = load_scenario()
    ppo = PPO(scenario.ppo, observation_shape(scenario.observation), 5, seed)
    plan = DrawPlan(np.full(7, 1 / 7), tuple(network_tasks(scenario)))
    worker = RolloutWorker(make_env(SUMO_ENV_ID, scenario), (seed, 0), (seed, 1))
    try:
        worker.collect(256, plan, ppo.numpy_actor())  # warm up
        start = time.perf_counter()
        worker.collect(steps, plan, ppo.numpy_actor())
        return (time.perf_counter() - start) / steps
    finally:
        worker.close()


def update_seconds(seed: int) -> float:
    """Median of three PPO updates on a full rollout of the default scenario's size."""
    scenario = load_scenario()
    s, shape = scenario.ppo, observation_shape(scenario.observation)
    ppo = PPO(s, shape, 5, seed)
    rng = np.random.default_rng(seed)
    n = s.rollout_steps
    obs = rng.normal(size=(n, *shape)).astype(np.float32)
    actions, log_p = ppo.act(obs)
    rollout = Rollout(n, 1, shape)
    ends = (rng.random(n) < 0.07).astype(float)
    rollout.put(0, obs, actions, log_p, rng.normal(size=n), ends, np.zeros(n), obs,
                np.ones(n, dtype=bool))  # fmt: skip
    times = []
    for _ in range(3):
        start = time.perf_counter()
        ppo.update(rollout)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _echo(conn: Connection, shape: tuple[int, ...]) -> None:
    """A stand-in worker: answers each (steps, plan, actor) with a part of that many steps."""
    while True:
        message = conn.recv()
        if message is None:
            return
        steps = message[0]
        part = RolloutPart.empty(steps, shape)
        conn.send(part)


def transfer_seconds(steps: list[int], seed: int, repeat: int = 20) -> dict[int, float]:
    """Median round trip of one rollout part of each size: plan and weights out, part back."""
    scenario = load_scenario()
    shape = observation_shape(scenario.observation)
    actor = PPO(scenario.ppo, shape, 5, seed).numpy_actor()
    plan = DrawPlan(np.full(7, 1 / 7), tuple(network_tasks(scenario)))
    ctx = mp.get_context("spawn")
    parent, child = ctx.Pipe()
    proc = ctx.Process(target=_echo, args=(child, shape), daemon=True)
    proc.start()
    out = {}
    try:
        for n in steps:
            times = []
            for _ in range(repeat):
                start = time.perf_counter()
                parent.send((n, plan, actor))
                parent.recv()
                times.append(time.perf_counter() - start)
            out[n] = statistics.median(times)
    finally:
        parent.send(None)
        proc.join()
    return out


def main() -> None:
    """Measure, then print the table, the costs and the projection."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=3000, help="episodes of each run")
    parser.add_argument("--seed", type=int, default=5)
    parser.add_argument("--method", default="rd-acppo-exp")
    cores = os.cpu_count() or 1
    counts = sorted({1, *(w for w in (2, 4, 8, 16, 32, 64) if w <= cores), cores})
    parser.add_argument(
        "--workers", type=int, nargs="+", default=counts,
        help="worker counts (default: 1, 2, 4, ... up to the machine's cores)",
    )  # fmt: skip
    parser.add_argument("--floor-episodes", type=int, default=100, help="episodes of the floor")
    parser.add_argument("--repeat", type=int, default=3, help="rounds of all worker counts")
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {machine()}")
    # Rounds of every worker count back to back: this machine's speed drifts over minutes, so
    # each round's ratios (to its first count) are compared, and their median reported.
    rounds = [
        {w: train(w, args.episodes, args.seed, args.method) for w in args.workers}
        for _ in range(args.repeat)
    ]
    print(f"\n`sumo-acl train` for {args.episodes} episodes of {args.method}, seed {args.seed}, "
          "no evaluation; env steps/s over the training loop, as train reports it (start-up "
          "apart: the command's whole wall time in brackets)")  # fmt: skip
    first = args.workers[0]
    print(f"{'round':>5} " + " ".join(f"{f'{w} worker(s)':>22}" for w in args.workers))
    for i, runs in enumerate(rounds, 1):
        cells = []
        for steps, wall, whole in runs.values():
            ratio = (steps / wall) / (runs[first][0] / runs[first][1])
            cells.append(f"{steps / wall:>6.0f} {ratio:>5.2f}x [{whole:>5.1f} s]")
        print(f"{i:>5} " + " ".join(f"{c:>22}" for c in cells))
    for w in args.workers[1:]:
        ratios = [(r[w][0] / r[w][1]) / (r[first][0] / r[first][1]) for r in rounds]
        print(f"median ratio, {w} to {first} worker(s): {statistics.median(ratios):.2f}x "
              f"(rounds: {', '.join(f'{x:.2f}' for x in ratios)})")  # fmt: skip

    rollout = load_scenario().ppo.rollout_steps
    step = worker_step_seconds(4 * rollout, args.seed)
    scenes, _, env_s, env_steps = run_env(
        args.floor_episodes, 6, scenario=load_scenario(FLOOR_SCENARIO)
    )
    floor_s, floor_steps, _ = run_floor(scenes)
    update = update_seconds(args.seed)
    sizes = sorted({rollout // n for n in (1, 2, *PROJECTED_CORES)})
    transfer = transfer_seconds(sizes, args.seed)
    print("\ncosts measured in this run")
    print(f"  env step in a rollout worker (actor included): {1e3 * step:.3f} ms")
    env_ms, floor_ms = 1e3 * env_s / env_steps, 1e3 * floor_s / floor_steps
    print(f"  SUMO env step at N_sv = 6: {env_ms:.3f} ms; its floor, the bare libsumo loop: "
          f"{floor_ms:.3f} ms ({env_ms / floor_ms:.2f}x)")  # fmt: skip
    print(f"  PPO update on a rollout of {rollout} steps: {1e3 * update:.0f} ms")
    for n, t in transfer.items():
        print(f"  round trip of a {n}-step rollout part: {1e3 * t:.2f} ms")

    def projected(cores: int) -> float:
        part = rollout // cores
        return rollout / (part * step + cores * transfer[part] + update)

    one = projected(1)
    print("\nprojection from these costs (not measured): env steps/s incl. updates")
    for cores in (1, 2, *PROJECTED_CORES):
        print(f"  {cores:>3} cores: {projected(cores):>7.0f} ({projected(cores) / one:.2f}x)")
    print(f"  the serial update caps it at {rollout / update:.0f} steps/s "
          f"({rollout / update / one:.1f}x)")  # fmt: skip


if __name__ == "__main__":
    main()
