"""Benchmark the SUMO env against the bare libsumo loop it drives, in one run.

    .venv/bin/python scripts/bench_env.py [--episodes 200] [--n-sv 6]

Prints env steps/s and reset ms, and as the floor a bare libsumo loop that replays the same
episodes' vehicle placements and does the same simulation steps and state reads per action,
plus the cost of the alternative reset (``simulation.load``). Compare ratios: machines are noisy.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import gymnasium as gym
import numpy as np

import sumo_acl


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if "model name" in line)
    except (OSError, StopIteration):
        pass  # not Linux: keep platform's answer
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def run_env(episodes: int, n_sv: int) -> tuple[list, list[float], float, int]:
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    rng = np.random.default_rng(0)
    scenes, reset_s = [], []
    step_s, steps = 0.0, 0
    for ep in range(episodes):
        t = time.perf_counter()
        env.reset(seed=ep, options={"n_sv": n_sv})
        reset_s.append(time.perf_counter() - t)
        backend = env.unwrapped.backend
        placements = backend.placements
        n = 0
        t = time.perf_counter()
        while True:
            # Mostly keep and faster, so that episodes reach the junction like a policy's.
            action = int(rng.choice(5, p=[0.05, 0.45, 0.05, 0.1, 0.35]))
            _, _, terminated, truncated, _ = env.step(action)
            n += 1
            if terminated or truncated:
                break
        step_s += time.perf_counter() - t
        steps += n
        scenes.append((placements, n))
    env.close()
    return scenes, reset_s, step_s, steps


def run_floor(scenes: list) -> tuple[float, int, float]:
    """The same simulation steps and state reads, with no env around them."""
    import libsumo

    from sumo_acl.backends.sumo import EGO_ID, _quiet_stderr, _sumo_command
    from sumo_acl.netgen import network_files
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario()
    cmd = _sumo_command(scenario, network_files(scenario.network.dir).sumocfg, gui=False)
    libsumo.start(cmd)
    k = scenario.episode.steps_per_action
    total, steps = 0.0, 0
    vehicle, simulation = libsumo.vehicle, libsumo.simulation
    for placements, n in scenes:
        for v in vehicle.getIDList():
            vehicle.remove(v)
        for p in placements:
            vehicle.add(p.vehicle, p.movement.route_id, typeID="ego" if p.vehicle == EGO_ID
                        else "sv", depart="now", departLane=str(p.lane), departPos=str(p.pos),
                        departSpeed=str(p.speed))  # fmt: skip
        with _quiet_stderr():
            libsumo.simulationStep()
        t = time.perf_counter()
        for _ in range(n):
            for _ in range(k):
                libsumo.simulationStep()
                simulation.getCollidingVehiclesNumber()
            for v in vehicle.getIDList():
                vehicle.getPosition(v)
                vehicle.getSpeed(v)
                vehicle.getAngle(v)
        total += time.perf_counter() - t
        steps += n
    loads = []
    for _ in range(20):
        t = time.perf_counter()
        simulation.load(cmd[1:])
        loads.append(time.perf_counter() - t)
    libsumo.close()
    return total, steps, statistics.median(loads)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--n-sv", type=int, default=6)
    args = parser.parse_args()
    scenes, reset_s, env_s, env_steps = run_env(args.episodes, args.n_sv)
    floor_s, floor_steps, load_s = run_floor(scenes)
    env_rate, floor_rate = env_steps / env_s, floor_steps / floor_s
    print(f"machine: {machine()}")
    print(f"scene: default scenario, N_sv = {args.n_sv}, {args.episodes} episodes, "
          f"{env_steps} env steps of 1 s (10 SUMO steps)")  # fmt: skip
    print(f"{'':34s}{'steps/s':>10s}{'ms/step':>10s}")
    print(f"{'floor: bare libsumo loop':34s}{floor_rate:10.0f}{1e3 / floor_rate:10.3f}")
    print(f"{'env: SumoIntersection-v0':34s}{env_rate:10.0f}{1e3 / env_rate:10.3f}")
    print(f"env step / floor step: {floor_rate / env_rate:.2f}x")
    print(f"reset, remove + re-add (env): median {1e3 * statistics.median(reset_s):.2f} ms, "
          f"mean {1e3 * statistics.mean(reset_s):.2f} ms")  # fmt: skip
    print(f"reset by simulation.load (not used): median {1e3 * load_s:.2f} ms")


if __name__ == "__main__":
    main()
