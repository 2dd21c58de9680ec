"""Measure what the simulation does against what a car and a driver would do (issue 13).

    PYTHONPATH=. .venv/bin/python scripts/studies/fidelity_audit.py contacts --episodes 1000
    PYTHONPATH=. .venv/bin/python scripts/studies/fidelity_audit.py reaction --episodes 300
    PYTHONPATH=. .venv/bin/python scripts/studies/fidelity_audit.py physics --episodes 250
    PYTHONPATH=. .venv/bin/python scripts/studies/fidelity_audit.py small --episodes 500

* ``contacts``: random-policy episodes at N_sv = episode % 7 on each backend; the rectangle
  recorder (``tests/contact_recorder.py``) finds the EV's first overlap in every 0.1 s step and
  it is compared with the env's collision step (missed, late, early, false).
* ``reaction``: the paired-run method at N_sv = 6 on SUMO. Each seed runs twice: the EV always
  accelerating, and the EV stopping before the junction. For each collision of the first run,
  the SV that was hit "did not brake" if it drove within ``NO_BRAKE_TOL`` of its speed in the
  second run up to the contact, and "could have stopped" if at the step the EV entered the
  junction v^2 / (2 b) was below the distance it then drove to the contact (b the SVs'
  comfortable deceleration).
* ``physics``: random-policy episodes: EV simulation steps above the speed limit of the lane it
  is on; per accepted lane change the largest sideways move in one step and the time until the
  EV is within ``SETTLED_M`` of the new lane's centre.
* ``small``: stale EV row at success, ``lane_changed`` without a change, resets that needed
  more than one insertion round.
* ``sv-contacts``: random-policy episodes at N_sv = 6 on SUMO with any two SVs' rectangles
  overlapping (the env ends only on the EV's contacts).
* ``gridlock``: test scenes at N_sv = 6 with the EV held back (it brakes to 0 on its approach
  and stays there): scenes in which an SV stood still for 8 s or more without waiting in a
  queue behind the EV, scenes with two SVs' rectangles overlapping at the end of a period,
  and the SVs still in the scene at t_max. Prints the stuck scenes' seeds.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
from collections import Counter
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests"))

from contact_recorder import recording_highway, recording_sumo, run_checked

import sumo_acl

#: A hit SV "did not brake" if its speed stayed within this of the run without the EV, m/s.
NO_BRAKE_TOL = 0.1
#: A lane change has ended once the EV's centre is this close to its final sideways offset, m.
SETTLED_M = 0.1


def random_policy(seed: int) -> Any:
    rng = np.random.default_rng(seed)
    return lambda obs: int(rng.integers(5))


def contacts(episodes: int, backends: list[str]) -> None:
    for backend in backends:
        env_id = sumo_acl.SUMO_ENV_ID if backend == "sumo" else sumo_acl.HIGHWAY_ENV_ID
        env = gym.make(env_id)
        dt = env.unwrapped.scenario.episode.step_length
        recorder = recording_sumo() if backend == "sumo" else recording_highway(env)
        verdicts: Counter[str] = Counter()
        late_by: Counter[int] = Counter()
        per_nsv: dict[int, Counter[str]] = {k: Counter() for k in range(7)}
        missed_depth, missed_success = 0.0, 0
        with recorder as rec:
            for ep in range(episodes):
                n_sv = ep % 7
                check = run_checked(env, rec, ep, n_sv, random_policy(ep), dt)
                v = check.verdict
                verdicts[v] += 1
                per_nsv[n_sv][v] += 1
                if check.contact is not None:
                    per_nsv[n_sv]["contact"] += 1
                if v == "late":
                    late_by[check.reported_step - check.contact.step] += 1  # type: ignore[operator,union-attr]
                if v == "missed":
                    assert check.contact is not None
                    missed_depth = max(missed_depth, check.contact.depth)
                    missed_success += check.outcome == "success"
        env.close()
        with_contact = sum(per_nsv[k]["contact"] for k in range(7))
        print(f"[{backend}] {episodes} random-policy episodes, N_sv = episode % 7")
        print(f"  episodes with EV contact (rectangles): {with_contact}")
        print(f"  verdicts: {dict(verdicts)}")
        print(f"  late by (steps: episodes): {dict(sorted(late_by.items()))}")
        print(f"  missed: deepest {missed_depth:.3f} m, {missed_success} ended as success")
        for k in range(7):
            c = per_nsv[k]
            print(f"  N_sv={k}: contact {c['contact']}, missed {c['missed']}, late {c['late']}, "
                  f"early {c['early']}, false {c['false']}")  # fmt: skip


def _trace(env: gym.Env, seed: int, action: int, task: str | None) -> dict[str, Any]:
    """One episode of a constant action on SUMO: per simulation step the SVs' speeds and
    odometers, the step at which the EV entered the junction, and the contact."""
    import libsumo

    trace: dict[str, Any] = {"speed": [], "odo": [], "entered": None}
    with recording_sumo() as rec:
        original = libsumo.simulationStep

        def step(*args: Any) -> Any:
            result = original(*args)
            if rec.active:
                ids = libsumo.vehicle.getIDList()
                trace["speed"].append({v: libsumo.vehicle.getSpeed(v) for v in ids})
                trace["odo"].append({v: libsumo.vehicle.getDistance(v) for v in ids})
                if (
                    trace["entered"] is None
                    and "ego" in ids
                    and libsumo.vehicle.getRoadID("ego").startswith(":")
                ):
                    trace["entered"] = rec.step
            return result

        libsumo.simulationStep = step
        try:
            options: dict[str, Any] = {"n_sv": 6}
            if task:
                options["task"] = task
            env.reset(seed=seed, options=options)
            rec.start()
            while True:
                _, _, te, tr, info = env.step(action)
                if te or tr:
                    break
            rec.active = False
        finally:
            libsumo.simulationStep = original
    trace["contact"] = rec.contact
    trace["outcome"] = info["outcome"]
    trace["time"] = info["time"]
    return trace


def reaction(episodes: int) -> None:
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    b = env.unwrapped.scenario.traffic.idm.decel
    faster, slower = 4, 3
    n_coll = no_brake = could_stop = no_brake_could_stop = 0
    for seed in range(episodes):
        a = _trace(env, seed, faster, None)
        c = a["contact"]
        if c is None or not c.other.startswith("sv"):
            continue
        bb = _trace(env, seed, slower, None)
        n_coll += 1
        sv, k_c = c.other, c.step
        k_e = a["entered"] if a["entered"] is not None else k_c
        k_e = min(k_e, k_c)
        # Steps are 1-based in the recorder; the trace lists index step - 1.
        sa = [a["speed"][k - 1].get(sv) for k in range(k_e, k_c + 1)]
        sb = [bb["speed"][k - 1].get(sv) if k - 1 < len(bb["speed"]) else None
              for k in range(k_e, k_c + 1)]  # fmt: skip
        braked = any(
            x is not None and y is not None and y - x > NO_BRAKE_TOL
            for x, y in zip(sa, sb, strict=True)
        )
        v_e = a["speed"][k_e - 1][sv]
        dist = a["odo"][k_c - 1][sv] - a["odo"][k_e - 1][sv]
        stoppable = v_e * v_e / (2 * b) < dist
        no_brake += not braked
        could_stop += stoppable
        no_brake_could_stop += (not braked) and stoppable
    env.close()
    print(f"[sumo] paired runs, N_sv = 6, seeds 0..{episodes - 1}: {n_coll} EV-SV collisions "
          "with the EV always accelerating")  # fmt: skip
    print(f"  hit SV did not brake (within {NO_BRAKE_TOL} m/s of the run without the EV): "
          f"{no_brake}")  # fmt: skip
    print(f"  hit SV could have stopped when the EV entered the junction: {could_stop}")
    share = no_brake_could_stop / n_coll if n_coll else math.nan
    print(f"  did not brake though it could have stopped: {no_brake_could_stop} "
          f"({100 * share:.0f}% of collisions)")  # fmt: skip


def _ego_probe_sumo() -> tuple[float, float, float, float, float, str] | None:
    """EV front x, y, speed, its lane's limit, the lane's direction (rad), road id."""
    import libsumo

    v = libsumo.vehicle
    if "ego" not in v.getIDList():
        return None
    x, y = v.getPosition("ego")
    lane = v.getLaneID("ego")
    (x0, y0), (x1, y1) = libsumo.lane.getShape(lane)[:2]
    road = lane.rsplit("_", 1)[0]
    return (
        x,
        y,
        v.getSpeed("ego"),
        libsumo.lane.getMaxSpeed(lane),
        math.atan2(y1 - y0, x1 - x0),
        road,
    )


def _ego_probe_highway(backend: Any) -> tuple[float, float, float, float, float, str]:
    ev = backend.ego
    lane = ev.followed_lane()
    road = f"{ev.target_lane_index[0]}>{ev.target_lane_index[1]}"
    s, _ = lane.local_coordinates(ev.position)
    heading = -float(lane.heading_at(s))  # highway-env's plane has y down
    return ev.position[0], -ev.position[1], ev.speed, lane.speed_limit, heading, road


def _hook(backend: str, env: gym.Env, sink: list[Any]) -> Any:
    """Append the EV's probe to ``sink`` after every simulation step; returns the undo."""
    if backend == "sumo":
        import libsumo

        original = libsumo.simulationStep

        def step(*args: Any) -> Any:
            result = original(*args)
            p = _ego_probe_sumo()
            if p is not None:
                sink.append(p)
            return result

        libsumo.simulationStep = step

        def undo() -> None:
            libsumo.simulationStep = original

        return undo
    from highway_env.road.road import Road

    hw_original = Road.step
    backend_obj = env.unwrapped.backend

    def hw_step(road: Any, dt_: float) -> None:
        hw_original(road, dt_)
        sink.append(_ego_probe_highway(backend_obj))

    Road.step = hw_step  # type: ignore[method-assign]

    def hw_undo() -> None:
        Road.step = hw_original  # type: ignore[method-assign]

    return hw_undo


def _lane_change_profile(samples: list[Any], start: int) -> list[float] | None:
    """Sideways offsets (m) of the EV from the step before a change, across its lane's
    direction, while on the same (straight) road."""
    if start == 0 or start >= len(samples):
        return None
    x0, y0, _, _, psi0, road0 = samples[start - 1]
    n = np.array([-math.sin(psi0), math.cos(psi0)])
    lat = []
    for x, y, _, _, _, road in samples[start - 1 :]:
        if road != road0:
            break
        lat.append(float(np.array([x - x0, y - y0]) @ n))
    return lat


def physics(episodes: int, backends: list[str]) -> None:
    for backend in backends:
        env_id = sumo_acl.SUMO_ENV_ID if backend == "sumo" else sumo_acl.HIGHWAY_ENV_ID
        env = gym.make(env_id)
        dt = env.unwrapped.scenario.episode.step_length
        width = env.unwrapped.junction.lane_width
        samples: list[Any] = []
        undo = _hook(backend, env, samples)
        over = steps = 0
        worst = 0.0
        jumps: list[float] = []
        durations: dict[str, list[float]] = {"standing": [], "moving": []}
        cut = 0
        try:
            for ep in range(episodes):
                policy = random_policy(ep)
                obs, _ = env.reset(seed=ep, options={"n_sv": ep % 7})
                samples.clear()
                changes: list[tuple[int, float]] = []
                while True:
                    start = len(samples)
                    speed = (
                        float(np.hypot(*obs[0, 2:4]))
                        * env.unwrapped.scenario.observation.velocity_scale
                    )
                    obs, _, te, tr, info = env.step(policy(obs))
                    if info["lane_changed"]:
                        changes.append((start, speed))
                    if te or tr:
                        break
                for _, _, v, limit, _, _ in samples:
                    steps += 1
                    if v > limit + 1e-3:
                        over += 1
                        worst = max(worst, v - limit)
                for start, speed in changes:
                    lat = _lane_change_profile(samples, start)
                    if not lat or len(lat) < 2:
                        continue
                    jumps.extend(abs(b - a) for a, b in itertools.pairwise(lat))
                    # Done once within SETTLED_M of one lane width over.
                    done = next((i for i, q in enumerate(lat) if abs(abs(q) - width) < SETTLED_M),
                                None)  # fmt: skip
                    if done is None:
                        cut += 1  # left the road (junction) or stopped mid-way
                    else:
                        durations["standing" if speed < 0.5 else "moving"].append(done * dt)
        finally:
            undo()
        env.close()
        print(f"[{backend}] {episodes} random-policy episodes, N_sv = episode % 7")
        print(f"  EV simulation steps above the lane's speed limit: {over} of {steps} "
              f"(worst {worst:.2f} m/s over)")  # fmt: skip
        if jumps:
            print(f"  accepted lane changes measured: {sum(map(len, durations.values())) + cut}; "
                  f"largest sideways move in one 0.1 s step {max(jumps):.2f} m")  # fmt: skip
            for kind, d in durations.items():
                if d:
                    print(
                        f"  {kind} (speed at request {'<' if kind == 'standing' else '>='} "
                        f"0.5 m/s): {len(d)} changes, time to within {SETTLED_M} m of the new "
                        f"lane: median {np.median(d):.2f} s, range {min(d):.1f}-{max(d):.1f} s"
                    )
            print(f"  not completed on the same road (entered the junction, or stalled): {cut}")


def small(episodes: int) -> None:
    import libsumo

    env = gym.make(sumo_acl.SUMO_ENV_ID)
    backend = env.unwrapped.backend
    seen: list[tuple[str, float]] = []
    original = libsumo.simulationStep

    def step(*args: Any) -> Any:
        result = original(*args)
        if "ego" in libsumo.vehicle.getIDList():
            lat = libsumo.vehicle.getLateralLanePosition("ego")
            seen.append((libsumo.vehicle.getLaneID("ego"), lat))
        return result

    stale = successes = spurious = accepted = multi_round = 0
    libsumo.simulationStep = step
    try:
        for ep in range(episodes):
            policy = random_policy(ep)
            before = backend.insertion_retries
            obs, _ = env.reset(seed=ep, options={"n_sv": ep % 7})
            if ep % 7 == 6:
                multi_round += backend.insertion_retries > before
            prev = obs
            while True:
                lane0 = libsumo.vehicle.getLaneID("ego")
                seen.clear()
                obs, _, te, tr, info = env.step(policy(obs))
                if info["lane_changed"]:
                    accepted += 1
                    edge0 = lane0.rsplit("_", 1)[0]
                    # A change happened if the EV reached the other lane or moved sideways.
                    if not any(
                        (ln != lane0 and ln.rsplit("_", 1)[0] == edge0) or abs(lat) > 1e-3
                        for ln, lat in seen
                    ):
                        spurious += 1
                if te or tr:
                    if info["outcome"] == "success":
                        successes += 1
                        stale += bool(np.array_equal(obs[0], prev[0]))
                    break
                prev = obs
    finally:
        libsumo.simulationStep = original
    env.close()
    print(f"[sumo] {episodes} random-policy episodes, N_sv = episode % 7")
    print(f"  success steps whose EV row repeats the previous step's: {stale} of {successes}")
    print(
        f"  lane_changed True though the EV neither reached the other lane of its road nor "
        f"moved sideways: {spurious} of {accepted}"
    )
    print(
        f"  resets at N_sv = 6 that needed more than one insertion round: {multi_round} of "
        f"{len(range(6, episodes, 7))}"
    )


def sv_contacts(episodes: int) -> None:
    import itertools

    from contact_recorder import after_each_step, overlap_depth, sumo_boxes

    env = gym.make(sumo_acl.SUMO_ENV_ID)
    hit: set[int] = set()
    current = [0]

    def check() -> None:
        boxes = [b for vid, b in sumo_boxes() if vid != "ego"]
        if any(overlap_depth(a, b) > 1e-6 for a, b in itertools.combinations(boxes, 2)):
            hit.add(current[0])

    with after_each_step("sumo", check):
        for ep in range(episodes):
            current[0] = ep
            policy = random_policy(ep)
            obs, _ = env.reset(seed=ep, options={"n_sv": 6})
            while True:
                obs, _, te, tr, _ = env.step(policy(obs))
                if te or tr:
                    break
    env.close()
    print(f"[sumo] {episodes} random-policy episodes at N_sv = 6: episodes with an SV-SV "
          f"overlap of rectangles: {len(hit)} {sorted(hit)[:10]}")  # fmt: skip


def _present_svs(backend: Any) -> list[Any]:
    """The SVs in the scene: highway-env vehicles, or SUMO vehicle ids (in ``sv_states`` order)."""
    if hasattr(backend, "road"):
        return [v for v in backend._svs if v in backend.road.vehicles]
    return list(backend._svs)


def _queued_behind_ev(backend: Any, sv: Any) -> bool:
    """Whether ``sv``'s chain of leaders reaches the EV (highway: IDM leaders; SUMO:
    ``getLeader``)."""
    if hasattr(backend, "road"):
        road, v = backend.road, sv
        for _ in range(8):
            v = road.neighbour_vehicles(v)[0]
            if v is None:
                return False
            if v is backend.ego:
                return True
        return False
    import libsumo

    vid = sv
    for _ in range(8):
        found = libsumo.vehicle.getLeader(vid, 100.0)
        if not found or not found[0]:
            return False
        vid = found[0]
        if vid == "ego":
            return True
    return False


def gridlock(episodes: int, backends: list[str]) -> None:
    from sumo_acl.evaluation.episodes import eval_seeds
    from sumo_acl.sim.contact import Outline, rectangles_overlap

    for backend_name in backends:
        env = gym.make(sumo_acl.SUMO_ENV_ID if backend_name == "sumo" else sumo_acl.HIGHWAY_ENV_ID)
        backend = env.unwrapped.backend
        stuck, overlaps, left = [], 0, []
        for seed in eval_seeds(0, 6, episodes):
            env.reset(seed=int(seed), options={"n_sv": 6})
            still: Counter[Any] = Counter()
            longest, overlapped = 0, False
            while True:
                _, _, terminated, truncated, _ = env.step(3)  # slower: the EV brakes to 0
                states = backend.sv_states()  # x, y, speed, heading of the SVs in the scene
                for sv, row in zip(_present_svs(backend), states, strict=True):
                    waits = row[2] < 0.05 and not _queued_behind_ev(backend, sv)
                    still[sv] = still[sv] + 1 if waits else 0
                    longest = max(longest, still[sv])
                boxes = [Outline(r[0], r[1], r[3], 5.0, 2.0) for r in states]
                overlapped |= any(
                    rectangles_overlap(a, b) for a, b in itertools.combinations(boxes, 2)
                )
                if terminated or truncated:
                    break
            if longest >= 8:
                stuck.append(int(seed))
            overlaps += overlapped
            left.append(len(states))
        env.close()
        print(f"[{backend_name}] {episodes} test scenes at N_sv = 6, the EV held back: an SV "
              f"stood still >= 8 s in {len(stuck)}; two SVs overlapped in {overlaps}; SVs left "
              f"at t_max: mean {np.mean(left):.2f}; stuck scenes: {stuck}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "item", choices=["contacts", "reaction", "physics", "small", "sv-contacts", "gridlock"]
    )
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--backend", choices=["sumo", "highway", "both"], default="both")
    args = parser.parse_args()
    backends = ["sumo", "highway"] if args.backend == "both" else [args.backend]
    if args.item == "contacts":
        contacts(args.episodes, backends)
    elif args.item == "reaction":
        reaction(args.episodes)
    elif args.item == "physics":
        physics(args.episodes, backends)
    elif args.item == "small":
        small(args.episodes)
    elif args.item == "gridlock":
        gridlock(args.episodes, backends)
    else:
        sv_contacts(args.episodes)


if __name__ == "__main__":
    main()
