"""Benchmark the SUMO env against the bare libsumo loop it drives, and the highway-env envs.

    .venv/bin/python scripts/bench_env.py [--episodes 200] [--n-sv 6] [--highway-episodes 30]
        [--family-resets 100] [--row-episodes 100] [--repeat 3]

Prints env steps/s and reset ms, and as the floor a bare libsumo loop that replays the same
episodes' vehicle placements, gives the env's libsumo commands at the same steps (so the same
trajectories are simulated) and does the same simulation steps and state reads, plus the cost
of the alternative reset (``simulation.load``). Then, in the same run, the highway-env
backend on the first ``--highway-episodes`` of the same seeds and action draws, with its fast
road (the default) and with highway-env's own road and IDM methods (``fast=False``),
alternating, best of ``--repeat`` each; and highway-env's stock ``intersection-v0`` (its own
scene and 3 actions, 15 Hz) as a reference. Last, SUMO resets on cross4 against resets on the
committed default junction family, where each episode draws its member and a change of
network restarts the simulation on it (``--family-resets``); and SUMO steps with the
right-of-way and arrival rows (``scenarios/family.toml``'s) against steps without them
(``--row-episodes``). A count of 0 skips that comparison.
Only ``step`` is timed, not the drawing of the actions (the floor draws none).
Compare ratios: machines are noisy.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import sumo_acl
from sumo_acl.scenario import load_scenario


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if "model name" in line)
    except (OSError, StopIteration):
        pass  # not Linux: keep platform's answer
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


#: The libsumo commands the SUMO env gives; the floor gives the same, at the same steps, so
#: that it simulates the same trajectories.
COMMANDS = ("setSpeed", "slowDown", "changeLane", "setSpeedMode", "setLaneChangeMode")


def run_env(
    episodes: int, n_sv: int, env_id: str = sumo_acl.SUMO_ENV_ID, **kwargs: object
) -> tuple[list, list[float], float, int]:
    env = gym.make(env_id, **kwargs)
    rng = np.random.default_rng(0)
    scenes, reset_s = [], []
    step_s, steps = 0.0, 0
    commands: list[tuple[int, str, tuple]] = []
    stepping = [False]
    undo = []
    if env_id == sumo_acl.SUMO_ENV_ID:
        import libsumo

        backend = env.unwrapped.backend
        for name in COMMANDS:
            original = getattr(libsumo.vehicle, name)

            def recorded(*args, _name=name, _original=original):  # type: ignore[no-untyped-def]
                # Before the first step of an episode, index -1; then the steps done so far.
                commands.append((backend._sim_steps if stepping[0] else -1, _name, args))
                return _original(*args)

            setattr(libsumo.vehicle, name, recorded)
            undo.append((name, original))
    for ep in range(episodes):
        commands.clear()
        stepping[0] = False
        t = time.perf_counter()
        env.reset(seed=ep, options={"n_sv": n_sv})
        reset_s.append(time.perf_counter() - t)
        stepping[0] = True
        unwrapped = env.unwrapped.backend
        placements = unwrapped.placements
        periods = []
        done = 0
        while True:
            # Mostly keep and faster, so that episodes reach the junction like a policy's.
            action = int(rng.choice(5, p=[0.05, 0.45, 0.05, 0.1, 0.35]))
            # Only the step is timed: the floor draws no actions (the draw costs about 7 us).
            t = time.perf_counter()
            _, _, terminated, truncated, info = env.step(action)
            step_s += time.perf_counter() - t
            sim_steps = round(info["time"] / env.unwrapped.scenario.episode.step_length)
            periods.append(sim_steps - done)
            done = sim_steps
            if terminated or truncated:
                break
        steps += len(periods)
        scenes.append((placements, periods, list(commands)))
    if undo:
        import libsumo

        for name, original in undo:
            setattr(libsumo.vehicle, name, original)
    env.close()
    return scenes, reset_s, step_s, steps


#: The scenario the env is timed against its floor in: the fixed track's, whose SVs are all
#: placed at reset, the placements the floor replays (steady traffic's later arrivals are not).
FLOOR_SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "fixed.toml"


def run_floor(scenes: list) -> tuple[float, int, float]:
    """The same simulation steps, commands and state reads, with no env around them.

    The env's libsumo commands are given again at the same steps, so the vehicles drive the
    same trajectories. Per SUMO step the env reads the EV and the vehicles near it (one context
    subscription) and whether the EV arrived; while the EV is inside the junction, every
    reaction period, each SV's lane and, unless it is past the junction, its lane position
    and, within the reaction horizon, its speed (the SVs' reaction to it); per action the SVs'
    states.
    """
    import libsumo

    from sumo_acl.backends.sumo import (
        EGO_ID,
        NEAR_VARS,
        REACTION_HORIZON_M,
        REACTION_PERIOD_S,
        SumoBackend,
        _quiet_stderr,
        _sumo_command,
        near_radius,
    )
    from sumo_acl.netgen import load_spec, network_files
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario(FLOOR_SCENARIO)
    files = network_files(scenario.network.dir)
    cmd = _sumo_command(scenario, files.sumocfg, gui=False)
    # The env's simulation, vehicle types included; the loop below uses libsumo alone.
    owner = SumoBackend(scenario, load_spec(files.spec))
    total, steps = 0.0, 0
    vehicle, simulation = libsumo.vehicle, libsumo.simulation
    radius = near_radius(scenario)
    every = max(round(REACTION_PERIOD_S / scenario.episode.step_length), 1)
    lengths = {lane: libsumo.lane.getLength(lane) for lane in libsumo.lane.getIDList()}
    for placements, periods, commands in scenes:
        for v in vehicle.getIDList():
            vehicle.remove(v)
        for p in placements:
            ego = p.vehicle == EGO_ID
            goal = lengths[f"{p.movement.edges[1]}_0"] - scenario.ego.goal_margin
            vehicle.add(p.vehicle, p.movement.route_id, typeID="ego" if ego else "sv",
                        depart="now", departLane=str(p.lane), departPos=f"{p.pos:.6f}",
                        departSpeed=f"{p.speed:.6f}",
                        arrivalPos=f"{goal:.6f}" if ego else "max")  # fmt: skip
        with _quiet_stderr():
            libsumo.simulationStep()
        at: dict[int, list[tuple[str, tuple]]] = {}
        for index, name, args in commands:
            at.setdefault(index, []).append((name, args))
        for name, args in at.pop(-1, []):
            getattr(vehicle, name)(*args)
        vehicle.subscribeContext(EGO_ID, libsumo.CMD_GET_VEHICLE_VARIABLE, radius, NEAR_VARS)
        svs = [(p.vehicle, p.movement.edges[1]) for p in placements if p.vehicle != EGO_ID]
        t = time.perf_counter()
        due = sim = 0
        for period in periods:
            for _ in range(period):
                for name, args in at.get(sim, ()):
                    getattr(vehicle, name)(*args)
                libsumo.simulationStep()
                sim += 1
                if simulation.getArrivedNumber() and EGO_ID in simulation.getArrivedIDList():
                    break
                near = vehicle.getContextSubscriptionResults(EGO_ID)
                if not str(near[EGO_ID][libsumo.VAR_LANE_ID]).startswith(":"):
                    due = 0
                    continue
                due -= 1
                if due > 0:
                    continue
                due = every
                present = set(vehicle.getIDList())
                for v, exit_edge in svs:
                    if v not in present:
                        continue
                    lane = vehicle.getLaneID(v)
                    if lane.rsplit("_", 1)[0] == exit_edge:
                        continue
                    if lengths[lane] - vehicle.getLanePosition(v) <= REACTION_HORIZON_M:
                        vehicle.getSpeed(v)
            present = set(vehicle.getIDList())
            for v, _ in svs:
                if v in present:
                    vehicle.getPosition(v)
                    vehicle.getSpeed(v)
                    vehicle.getAngle(v)
        total += time.perf_counter() - t
        steps += len(periods)
    loads = []
    for _ in range(20):
        t = time.perf_counter()
        simulation.load(cmd[1:])
        loads.append(time.perf_counter() - t)
    owner.close()
    return total, steps, statistics.median(loads)


def run_stock(episodes: int) -> tuple[list[float], float, int]:
    """highway-env's own intersection env, default config, random actions."""
    import warnings

    import highway_env  # noqa: F401  (registers intersection-v0)

    with warnings.catch_warnings():
        # v0 is the stock env as the paper used it; gymnasium flags that a v2 exists.
        warnings.simplefilter("ignore", DeprecationWarning)
        env = gym.make("intersection-v0")
    rng = np.random.default_rng(0)
    reset_s, step_s, steps = [], 0.0, 0
    for ep in range(episodes):
        t = time.perf_counter()
        env.reset(seed=ep)
        reset_s.append(time.perf_counter() - t)
        while True:
            action = int(rng.integers(env.action_space.n))
            t = time.perf_counter()
            _, _, terminated, truncated, _ = env.step(action)
            step_s += time.perf_counter() - t
            steps += 1
            if terminated or truncated:
                break
    env.close()
    return reset_s, step_s, steps


def run_resets(resets: int, n_sv: int, family: bool) -> tuple[list[float], int]:
    """Reset times (s) of the SUMO env on cross4 or on the committed default junction family,
    and how many resets changed the network (a ``simulation`` restart on the drawn member)."""
    import dataclasses
    from pathlib import Path

    from sumo_acl.scenario import load_scenario

    scenario = load_scenario()
    if family:
        folder = Path(__file__).resolve().parents[1] / "networks" / "families" / "default"
        scenario = dataclasses.replace(
            scenario, network=dataclasses.replace(scenario.network, dir=str(folder))
        )
    env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=scenario)
    times, changes, last = [], 0, None
    try:
        for seed in range(resets):
            start = time.perf_counter()
            _, info = env.reset(seed=seed, options={"n_sv": n_sv})
            times.append(time.perf_counter() - start)
            changes += info.get("network") != last
            last = info.get("network")
    finally:
        env.close()
    return times, changes


def run_row(episodes: int, n_sv: int, rows: bool) -> tuple[float, int]:
    """Seconds in ``step`` and steps of the SUMO env on cross4, with or without the
    right-of-way and arrival rows: the same seeds and action draws, so the same episodes (the
    rows change what the EV sees, not what it does)."""
    import dataclasses

    from sumo_acl.envs.intersection import ACTIONS
    from sumo_acl.scenario import load_scenario

    base = load_scenario()
    scenario = dataclasses.replace(
        base, observation=dataclasses.replace(base.observation, right_of_way=rows, arrival=rows)
    )
    env = gym.make(sumo_acl.SUMO_ENV_ID, scenario=scenario)
    rng = np.random.default_rng(0)
    step_s, steps = 0.0, 0
    try:
        for ep in range(episodes):
            env.reset(seed=ep, options={"n_sv": n_sv})
            while True:
                action = int(rng.integers(len(ACTIONS)))
                start = time.perf_counter()
                _, _, terminated, truncated, _ = env.step(action)
                step_s += time.perf_counter() - start
                steps += 1
                if terminated or truncated:
                    break
    finally:
        env.close()
    return step_s, steps


def bench_highway(episodes: int, n_sv: int, repeat: int, env_rate: float) -> None:
    """The highway-env backend, fast and plain road, and stock highway-env, on ``episodes``."""
    # Our highway backend with its fast road (the default) and with highway-env's own road and
    # IDM methods (fast=False), alternating, best of each: the same episodes and actions.
    hw_s = hw_plain_s = math.inf
    for _ in range(repeat):
        _, hw_reset_s, run_s, hw_steps = run_env(episodes, n_sv, sumo_acl.HIGHWAY_ENV_ID)
        hw_s = min(hw_s, run_s)
        _, plain_reset_s, run_s, plain_steps = run_env(
            episodes, n_sv, sumo_acl.HIGHWAY_ENV_ID, fast=False
        )
        hw_plain_s = min(hw_plain_s, run_s)
    stock_reset_s, stock_s, stock_steps = run_stock(episodes)
    hw_rate, stock_rate = hw_steps / hw_s, stock_steps / stock_s
    plain_rate = plain_steps / hw_plain_s
    assert plain_steps == hw_steps, "the two highway roads drove different episodes"
    print(
        f"highway-env: {episodes} episodes each, {hw_steps} steps "
        f"(ours, N_sv = {n_sv}; best of {repeat}), {stock_steps} steps (stock)"
    )
    print(f"{'':44s}{'steps/s':>10s}{'ms/step':>10s}{'reset ms':>10s}")
    for name, rate, resets in (
        ("env: HighwayIntersection-v0", hw_rate, hw_reset_s),
        ("env: HighwayIntersection-v0, fast=False", plain_rate, plain_reset_s),
        ("stock highway-env intersection-v0", stock_rate, stock_reset_s),
    ):
        print(f"{name:44s}{rate:10.1f}{1e3 / rate:10.2f}{1e3 * statistics.median(resets):10.2f}")
    print(f"fast road / highway-env's road (fast=False): {hw_rate / plain_rate:.2f}x")
    print(f"SUMO env step / HighwayIntersection-v0 step: {env_rate / hw_rate:.0f}x faster")


def bench_family(resets: int, n_sv: int) -> None:
    """SUMO resets on cross4 against resets on the default junction family."""
    one, _ = run_resets(resets, n_sv, family=False)
    fam, changes = run_resets(resets, n_sv, family=True)
    ratio = statistics.mean(fam) / statistics.mean(one)
    print(f"SUMO reset, {resets} resets at N_sv = {n_sv}: cross4 median "
          f"{1e3 * statistics.median(one):.2f} ms; the default family (a member drawn per "
          f"episode, {changes} network changes) median {1e3 * statistics.median(fam):.2f} ms, "
          f"mean {1e3 * statistics.mean(fam):.2f} ms: {ratio:.1f}x")  # fmt: skip


def bench_rows(episodes: int, n_sv: int, repeat: int) -> None:
    """SUMO steps with the right-of-way and arrival rows against steps without them."""
    # The two rows read each SV's road every step; without them the env reads none.
    row_s = plain_s = math.inf
    for _ in range(repeat):
        run_s, row_steps = run_row(episodes, n_sv, rows=True)
        row_s = min(row_s, run_s)
        run_s, plain_row_steps = run_row(episodes, n_sv, rows=False)
        plain_s = min(plain_s, run_s)
    assert row_steps == plain_row_steps, "the rows changed the episodes"
    print(f"SUMO step with the right-of-way and arrival rows: {row_steps} steps at N_sv = "
          f"{n_sv} "
          f"(best of {repeat}), {row_steps / row_s:.0f} steps/s with them, "
          f"{row_steps / plain_s:.0f} without: {row_s / plain_s:.2f}x the time")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--n-sv", type=int, default=6)
    parser.add_argument("--highway-episodes", type=int, default=30)
    parser.add_argument(
        "--family-resets", type=int, default=100, help="SUMO resets on cross4 and on a family"
    )
    parser.add_argument(
        "--repeat", type=int, default=3, help="env and floor runs, alternating; best of each"
    )
    parser.add_argument(
        "--row-episodes", type=int, default=100,
        help="SUMO episodes with and without the right-of-way and arrival rows",
    )  # fmt: skip
    args = parser.parse_args()
    # A shared machine slows either run at times: the best of several alternating runs of
    # each is the figure least disturbed (as timeit takes the minimum).
    env_s = floor_s = math.inf
    for _ in range(args.repeat):
        scenes, reset_s, run_s, env_steps = run_env(
            args.episodes, args.n_sv, scenario=load_scenario(FLOOR_SCENARIO)
        )
        env_s = min(env_s, run_s)
        run_s, floor_steps, load_s = run_floor(scenes)
        floor_s = min(floor_s, run_s)
    env_rate, floor_rate = env_steps / env_s, floor_steps / floor_s
    print(f"machine: {machine()}")
    print(f"scene: the fixed track's scenario, N_sv = {args.n_sv}, {args.episodes} episodes, "
          f"{env_steps} env steps of 1 s (10 SUMO steps)")  # fmt: skip
    print(f"best of {args.repeat} alternating runs of each")
    print(f"{'':34s}{'steps/s':>10s}{'ms/step':>10s}")
    print(f"{'floor: bare libsumo loop':34s}{floor_rate:10.0f}{1e3 / floor_rate:10.3f}")
    print(f"{'env: SumoIntersection-v0':34s}{env_rate:10.0f}{1e3 / env_rate:10.3f}")
    print(f"env step / floor step: {floor_rate / env_rate:.2f}x")
    print(f"reset, remove + re-add (env): median {1e3 * statistics.median(reset_s):.2f} ms, "
          f"mean {1e3 * statistics.mean(reset_s):.2f} ms")  # fmt: skip
    print(f"reset by simulation.load (not used): median {1e3 * load_s:.2f} ms")
    # A count of 0 skips its comparison.
    if args.highway_episodes:
        bench_highway(args.highway_episodes, args.n_sv, args.repeat, env_rate)
    if args.family_resets:
        bench_family(args.family_resets, args.n_sv)
    if args.row_episodes:
        bench_rows(args.row_episodes, args.n_sv, args.repeat)


if __name__ == "__main__":
    main()
