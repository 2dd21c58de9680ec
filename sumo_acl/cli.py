"""The ``sumo-acl`` command line."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from sumo_acl.atomic import FolderSwap, check_out
from sumo_acl.typedconfig import ConfigError, load

if TYPE_CHECKING:
    from sumo_acl.scenario import Scenario

EXIT_USAGE = 2
OSM_HELP = "an OpenStreetMap file instead (converted with netconvert)"
#: The demo's scripted EV slows down when an SV is closer than this, m.
DEMO_SAFETY_GAP_M = 12.0


class UsageError(Exception):
    """A user error to report in one line with exit code 2."""


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (argparse's default also prints the usage block)."""

    def error(self, message: str) -> NoReturn:
        """Print ``prog: error: message`` and exit with code 2."""
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see: {self.prog} --help)\n")


def _network_generate(args: argparse.Namespace) -> int:
    from sumo_acl.netgen import JunctionSpec, generate, load_spec

    check_out(args.out, "a network", ours=lambda _: True)  # generate decides what it replaces

    spec = load_spec(args.spec) if args.spec else JunctionSpec()
    overrides = {
        "name": args.name,
        "lanes": args.lanes,
        "lane_width": args.lane_width,
        "arm_length": args.arm_length,
        "speed_limit": args.speed_limit,
        "junction_type": args.junction_type,
    }
    overrides = {k: v for k, v in overrides.items() if v is not None}
    if args.arms is not None:
        overrides["arms"] = parse_arms(args.arms)
    if overrides:
        # Through the loader, so that CLI values get the same checks and messages as a file.
        try:
            spec = load(JunctionSpec, {**dataclasses.asdict(spec), **overrides})
        except ConfigError as err:
            if args.arms is not None and str(err).startswith("arms"):
                raise ConfigError(f"--arms {args.arms!r}: {err}") from None
            raise
    files = generate(spec, args.out)
    names = ", ".join(p.name for p in files.all())
    print(f"network {spec.name!r} written to {files.folder}: {names}")
    return 0


def parse_arms(text: str) -> list[dict[str, Any]]:
    """``--arms "E:0:2,W:180:2,S:270:1"`` as the spec file's ``[[arms]]`` tables.

    Each arm is name:angle[:priority] (priority 1 if left out); the spec's loader checks them.
    """
    arms = []
    for item in text.split(","):
        parts = item.strip().split(":")
        if len(parts) not in (2, 3) or not parts[0]:
            raise UsageError(
                f"--arms {text!r}: {item.strip()!r} is not name:angle or name:angle:priority "
                '(e.g. --arms "E:0:2,W:180:2,S:270:1")'
            )
        try:
            angle = float(parts[1])
            priority = int(parts[2]) if len(parts) == 3 else 1
        except ValueError:
            raise UsageError(
                f"--arms {text!r}: in {item.strip()!r} the angle must be a number (degrees "
                "counter-clockwise from east) and the priority a whole number"
            ) from None
        arms.append({"name": parts[0], "angle": angle, "priority": priority})
    return arms


def _real_net(args: argparse.Namespace, tmp: Path) -> Path:
    """The network file a scan or import reads: NET, or the ``--osm`` file converted."""
    from sumo_acl.netgen.real import convert_osm

    if (args.net is None) == (args.osm is None):
        raise UsageError("give a network file NET or --osm FILE.osm (one of them)")
    if args.osm is None:
        return Path(args.net)
    net = tmp / f"{Path(args.osm).stem}.net.xml"
    convert_osm(args.osm, net)
    return net


def _network_scan(args: argparse.Namespace) -> int:
    import json
    import tempfile

    from sumo_acl.netgen.real import compass_names, read_real_net, scan

    with tempfile.TemporaryDirectory() as tmp:
        net = read_real_net(_real_net(args, Path(tmp)))
    reports = scan(net)
    if not reports:
        raise UsageError(f"{args.net or args.osm}: no junction of three or more car roads")
    if args.json:
        print(json.dumps([r.as_dict() for r in reports], indent=1))
        return 0
    print(f"{'junction':<34} {'type':<18} {'arms':>4}  {'lanes in/out by arm':<28} "
          f"{'approach m':<22} usable")  # fmt: skip
    for r in reports:
        names = compass_names([a.angle for a in r.arms])
        lanes = " ".join(
            f"{n}:{a.lanes_in}/{a.lanes_out}" for n, a in zip(names, r.arms, strict=True)
        )
        approach = " ".join(f"{a.approach:.0f}" for a in r.arms if a.in_edges)
        verdict = "yes" if r.usable else f"no: {r.reason}"
        print(f"{r.id:<34} {r.type:<18} {len(r.arms):>4}  {lanes:<28} {approach:<22} {verdict}")
    usable = sum(r.usable for r in reports)
    print(f"{usable} of {len(reports)} junctions usable; import one with: sumo-acl network import "
          f"{args.net or '--osm ' + str(args.osm)} --junction ID --out DIR")  # fmt: skip
    return 0


def _network_import(args: argparse.Namespace) -> int:
    import tempfile

    from sumo_acl.netgen.importer import import_junction

    check_out(args.out, "a network", ours=lambda folder: (folder / "source.toml").is_file())
    from sumo_acl.netgen.real import RealNetError

    with tempfile.TemporaryDirectory() as tmp:
        net = _real_net(args, Path(tmp))
        try:
            files = import_junction(net, args.junction, args.out, args.ego_arm, args.name)
        except RealNetError as err:
            if args.osm is None:
                raise
            # Name the user's file, not the converted one in a folder that is gone.
            raise RealNetError(str(err).replace(str(net), f"--osm {args.osm}")) from None
    print(f"junction {args.junction} of {net.name} written to {files.folder} (the EV's arm is S)")
    return 0


def _network_family(args: argparse.Namespace) -> int:
    from sumo_acl.netgen.family import FamilySpec, generate_family, load_family

    family = load_family(args.spec) if args.spec else FamilySpec()
    files = generate_family(family, args.count, args.seed, args.out)
    print(
        f"family {family.name!r}: {len(files)} junction networks written to {args.out} "
        f"(seed {args.seed}): {', '.join(f.folder.name for f in files)}"
    )
    return 0


def _describe(args: argparse.Namespace) -> int:
    from sumo_acl.envs.intersection import ACTIONS
    from sumo_acl.envs.observation import COLUMNS, describe_rows, observation_shape
    from sumo_acl.envs.reward import describe_terms
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    rows, cols = observation_shape(scenario.observation)
    obs = scenario.observation
    print(f"scenario: {args.scenario or 'scenarios/paper.toml'}")
    scale = "the arm length" if obs.frame == "approach" else f"{obs.position_scale:g} m"
    print(f"observation: {rows} x {cols}, columns {', '.join(COLUMNS)}; positions / {scale}, "
          f"velocities / {obs.velocity_scale:g} m/s")  # fmt: skip
    for row, meaning in describe_rows(obs):
        print(f"  {'rows' if '-' in row else 'row'} {row}: {meaning}")
    print("actions: " + ", ".join(f"{k} {name}" for k, name in enumerate(ACTIONS)))
    print("reward, per step (r = the sum of the terms):")
    for term, meaning in describe_terms(scenario.reward):
        print(f"  {term}: {meaning}")
    return 0


def _demo(args: argparse.Namespace) -> int:
    import gymnasium as gym
    import numpy as np

    from sumo_acl.envs import SUMO_ENV_ID
    from sumo_acl.envs.intersection import ACTIONS
    from sumo_acl.envs.observation import N_ROWS
    from sumo_acl.netgen import JunctionSpec, generate
    from sumo_acl.scenario import load_scenario

    scenario = load_scenario(args.scenario)  # first: a bad scenario leaves nothing behind
    files = generate(JunctionSpec(), args.out / "network")
    print(f"generated the default junction network in {files.folder}")
    scenario = dataclasses.replace(
        scenario, network=dataclasses.replace(scenario.network, dir=str(files.folder.resolve()))
    )
    env = gym.make(SUMO_ENV_ID, scenario=scenario)
    try:
        options: dict[str, object] = {"n_sv": args.n_sv}
        if args.task:
            options["task"] = args.task
        obs, info = env.reset(seed=args.seed, options=options)
        pos, vel = scenario.observation.position_scale, scenario.observation.velocity_scale
        print(f"episode: seed {args.seed}, task {info['task']}, {info['n_sv']} SVs; "
              "policy: keep the lane and speed, slow down when an SV is within 12 m")  # fmt: skip
        print(f"{'t/s':>5} {'action':>10} {'x/m':>7} {'y/m':>7} {'v/(m/s)':>8} "
              f"{'nearest SV/m':>12} {'reward':>7}")  # fmt: skip
        total = 0.0
        while True:
            svs = obs[1:N_ROWS]  # not the clock row, if any
            relative = svs[:, :2] - (obs[0, :2] if scenario.observation.frame == "world" else 0)
            gaps = np.hypot(*relative.T) * pos
            present = np.abs(svs).sum(axis=1) > 0
            nearest = float(gaps[present].min()) if present.any() else float("inf")
            action = 3 if nearest < DEMO_SAFETY_GAP_M else 1
            obs, reward, terminated, truncated, info = env.step(action)
            total += float(reward)
            speed = float(np.hypot(obs[0, 2], obs[0, 3]) * vel)
            x, y = obs[0, 0] * pos, obs[0, 1] * pos
            print(f"{info['time']:5.1f} {ACTIONS[action]:>10} {x:7.1f} {y:7.1f} {speed:8.1f} "
                  f"{nearest:12.1f} {float(reward):7.2f}")  # fmt: skip
            if terminated or truncated:
                break
        print(f"outcome: {info['outcome']} after {info['time']:.1f} s, return {total:.2f}")
    finally:
        env.close()
    return 0


def _train(args: argparse.Namespace) -> int:
    from sumo_acl.envs import ENV_IDS
    from sumo_acl.evaluation import evaluate, format_table, summarize
    from sumo_acl.ppo import load_policy
    from sumo_acl.scenario import load_scenario
    from sumo_acl.train import TrainConfig, Trainer
    from sumo_acl.train.trainer import POLICY_FILE

    scenario = overridden(load_scenario(args.scenario), args.network, args.traffic, args.ego_arm)
    config = TrainConfig(
        method=args.method,
        backend=args.backend,
        episodes=args.episodes,
        seed=args.seed,
        envs=args.envs,
        checkpoint_every=args.checkpoint_every,
        snapshot_every=args.snapshot_every,
    )
    sb3 = args.learner == "sb3"
    if args.out is not None:  # what the folder holds is the trainer's to judge (--resume)
        check_out(args.out, "a training run", ours=lambda _: True)
    if sb3 and args.resume:
        raise UsageError("--resume: SB3 runs take no checkpoints; start again with another --out")
    default = Path("runs") / (f"{args.backend}-sb3" if sb3 else args.backend) / args.method
    out = args.out or default / f"seed{args.seed}"
    learner = "stable-baselines3's PPO" if sb3 else "our PPO"
    heading = (
        f"training {config.method} with {learner} on {config.backend}, seed {config.seed}, "
        f"{config.episodes} episodes, {config.envs} env(s) -> {out}"
    )
    if sb3:
        from sumo_acl.integrations import require_sb3
        from sumo_acl.train.sb3_run import train_sb3

        require_sb3()  # first: without SB3, say how to install it
        print(heading)
        summary = train_sb3(config, scenario, out, progress=not args.no_progress)
    else:
        trainer = Trainer(config, scenario, out, resume=args.resume, progress=not args.no_progress)
        if trainer.notice:
            print(trainer.notice)
        print(heading)
        summary = trainer.run()
    print(f"trained {summary.episodes} episodes, {summary.steps} env steps in "
          f"{summary.wall_s:.0f} s ({summary.steps / max(summary.wall_s, 1e-9):.0f} steps/s); "
          f"success over the last episodes {100 * summary.success_rate_last:.1f}%")  # fmt: skip
    print(f"policy: {out / POLICY_FILE}")
    if args.eval_episodes:
        actor = load_policy(out / POLICY_FILE)
        # As many processes as the training had workers (the records are those of one).
        records = evaluate(
            actor, ENV_IDS[config.backend], scenario, range(7), args.eval_episodes, args.seed,
            jobs=config.envs,
        )  # fmt: skip
        print(f"evaluation on {config.backend}: {args.eval_episodes} episodes per N_sv "
              "(greedy policy, tasks in equal shares, seeds disjoint from training); "
              "rates in % with Wilson 95% intervals")  # fmt: skip
        print(format_table(summarize(records)))
    return 0


def parse_n_sv(text: str) -> tuple[int, ...]:
    """``--n-sv``: a range ``"0-6"``, a list ``"0,3,6"`` or one value, each in 0..6."""
    from sumo_acl.scenario import MAX_SV

    values: list[int] = []
    try:
        for part in text.split(","):
            low, sep, high = part.strip().partition("-")
            first = int(low)
            last = int(high) if sep else first
            if first > last:
                raise ValueError
            values.extend(range(first, last + 1))
    except ValueError:
        raise UsageError(
            f"--n-sv {text!r}: give a range like 0-6, a list like 0,3,6, or one number"
        ) from None
    bad = [v for v in values if not 0 <= v <= MAX_SV]
    if bad:
        raise UsageError(f"--n-sv {text!r}: {bad[0]} is not in 0..{MAX_SV}")
    return tuple(sorted(set(values)))


def _evaluate_snapshots(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from sumo_acl.envs import ENV_IDS
    from sumo_acl.evaluation.curves import evaluate_snapshots
    from sumo_acl.scenario import load_scenario

    if args.out is not None:
        raise UsageError("--out: --snapshots writes RUN_DIR/evals.csv; give no --out")
    if args.split != "test":
        raise UsageError("--split: --snapshots tests on the test scenes only")
    # Flags that do nothing here are refused, not ignored: the snapshots are our policy files,
    # and their curves count outcomes only.
    if args.trust_pickle:
        raise UsageError("--trust-pickle: --snapshots tests the run's own policy files, not .zip")
    if args.no_ssm:
        raise UsageError("--no-ssm: --snapshots measures no surrogate safety measures anyway")
    from sumo_acl.evaluation.output import run_scenario

    n_sv = parse_n_sv(args.n_sv)
    # The run's own scenario (its run.toml), unless --scenario names another; then --network,
    # --traffic and --ego-arm as for a policy (evals.toml keys the results by all of them).
    own = None if args.scenario is not None else run_scenario(args.snapshots)
    scenario = own if own is not None else load_scenario(args.scenario)
    scenario = overridden(scenario, args.network, args.traffic, args.ego_arm)
    print(f"evaluating the snapshots of {args.snapshots} on {args.backend}: N_sv "
          f"{','.join(map(str, n_sv))}, {args.episodes} episodes each, seed {args.seed}, "
          f"{args.jobs} process(es)")  # fmt: skip
    with tqdm(unit="snapshot", disable=args.no_progress, file=sys.stderr) as bar:
        out = evaluate_snapshots(
            args.snapshots, ENV_IDS[args.backend], scenario, n_sv, args.episodes, args.seed,
            args.jobs, on_snapshot=lambda _: bar.update(1),
        )  # fmt: skip
    print(f"written to {out}")
    return 0


def overridden(
    scenario: Scenario, network: Path | None, traffic: str | None, ego_arm: str | None = None
) -> Scenario:
    """``scenario`` on ``network``, in ``traffic``, with the EV on ``ego_arm`` (None: its own).

    An EV arm the network lacks is an error when given here; when it is the scenario's, the EV
    starts on the network's minor arm, said in a one-line note.
    """
    from sumo_acl.envs.intersection import ego_arm as arm_of
    from sumo_acl.envs.intersection import member_scenarios, resolve_ego_arm
    from sumo_acl.netgen import load_spec, network_files

    scenario = on_network(scenario, network)
    if traffic is not None:
        scenario = dataclasses.replace(
            scenario,
            traffic=dataclasses.replace(scenario.traffic, mode=traffic),  # type: ignore[arg-type]
        )
    if ego_arm is not None:
        scenario = dataclasses.replace(
            scenario, network=dataclasses.replace(scenario.network, ego_arm=ego_arm)
        )
        for member in member_scenarios(scenario):
            files = network_files(member.network.dir)
            try:
                arm_of(load_spec(files.spec), member, files.folder)
            except ConfigError as err:
                raise ConfigError(str(err).replace("network.ego_arm = ", "--ego-arm ")) from None
        return scenario
    scenario, notice = resolve_ego_arm(scenario)
    if notice:
        print(f"note: {notice}")
    return scenario


def on_network(scenario: Scenario, network: Path | None) -> Scenario:
    """``scenario`` on the generated network folder ``network`` (None: unchanged)."""
    from sumo_acl.netgen import network_files

    if network is None:
        return scenario
    from sumo_acl.netgen.family import FAMILY_FILE

    # A junction family (each episode draws a member), or one network: a clear error if it
    # holds neither.
    folder = network if (network / FAMILY_FILE).is_file() else network_files(network).folder
    return dataclasses.replace(
        scenario, network=dataclasses.replace(scenario.network, dir=str(Path(folder).resolve()))
    )


def _evaluate(args: argparse.Namespace) -> int:

    if args.snapshots is not None:
        return _evaluate_snapshots(args)
    if args.out is None:
        raise UsageError("--out: give the output folder")
    from sumo_acl.evaluation.output import is_evaluation_folder

    check_out(args.out, "an evaluation", ours=is_evaluation_folder)

    from sumo_acl.drivers import make_driver
    from sumo_acl.envs.intersection import ACTIONS
    from sumo_acl.envs.observation import observation_shape
    from sumo_acl.evaluation import output
    from sumo_acl.evaluation.episodes import Policy
    from sumo_acl.ppo import load_policy
    from sumo_acl.ppo.policy import PolicyShape
    from sumo_acl.scenario import load_scenario

    n_sv = parse_n_sv(args.n_sv)
    trained = None if args.policy is None else output.run_scenario(args.policy.resolve().parent)
    if args.scenario is None and trained is not None:
        # The policy's own run.toml: its network, observation and traffic, unless overridden.
        base, scenario_name = trained, str(args.policy.resolve().parent / output.RUN_CONFIG_FILE)
    else:
        base = load_scenario(args.scenario)
        scenario_name = str(args.scenario.resolve()) if args.scenario else "scenarios/paper.toml"
    scenario = overridden(base, args.network, args.traffic, args.ego_arm)
    if args.driver is not None:
        policy: Policy = make_driver(args.driver, scenario)
        info = output.RunInfo(None, None, None)
        what, source = f"the {args.driver} driver", f"driver:{args.driver}"
    else:
        obs_shape = observation_shape(scenario.observation)
        if args.policy.suffix == ".zip":
            from sumo_acl.integrations import require_sb3

            policy = require_sb3().load_sb3_policy(args.policy, obs_shape, args.trust_pickle)
        else:
            policy = load_policy(args.policy, expect=PolicyShape(obs_shape, len(ACTIONS), 0, ""))
        info = output.run_info(args.policy.resolve().parent)
        what, source = str(args.policy), str(args.policy.resolve())
    ssm = args.backend == "sumo" and not args.no_ssm
    where = f" (network {args.network})" if args.network else ""
    where += f", {scenario.traffic.mode} traffic" if scenario.traffic.mode != "fixed" else ""
    print(f"evaluating {what} on {args.backend}{where}: N_sv {','.join(map(str, n_sv))}, "
          f"{args.episodes} episodes each, seed {args.seed}, {args.split} scenes"
          f"{', with SUMO safety measures' if ssm else ''}"
          f"{f', {args.jobs} processes' if args.jobs > 1 else ''} -> {args.out}")  # fmt: skip
    if trained is not None:
        print(f"scenario: {scenario_name}")
        for part, label in (("network", "network"), ("observation", "observation"),
                            ("traffic", "traffic")):  # fmt: skip
            if getattr(trained, part) != getattr(scenario, part):
                print(f"note: tested with another {label} than the policy trained with")
    # The folder is built beside --out and put in its place whole, so a kill leaves the old
    # evaluation or the new one; made now, an --out that cannot be written costs no episodes.
    swap = FolderSwap(args.out)
    try:
        return _evaluate_into(args, swap, policy, scenario, n_sv, ssm, scenario_name, info, source)
    finally:
        swap.discard()  # a no-op once committed


def _evaluate_into(
    args: argparse.Namespace, swap: FolderSwap, policy: Any, scenario: Scenario,
    n_sv: tuple[int, ...], ssm: bool, scenario_name: str, info: Any, source: str,
) -> int:  # fmt: skip
    import time

    from tqdm import tqdm

    from sumo_acl.envs import ENV_IDS
    from sumo_acl.evaluation import evaluate, format_table, output
    from sumo_acl.evaluation.workers import WorkerError

    start = time.perf_counter()
    with tqdm(total=len(n_sv) * args.episodes, unit="ep", disable=args.no_progress,
              dynamic_ncols=True, file=sys.stderr) as bar:  # fmt: skip
        try:
            records = evaluate(
                policy, ENV_IDS[args.backend], scenario, n_sv, args.episodes, args.seed,
                on_episode=lambda _: bar.update(1), ssm=ssm, split=args.split, jobs=args.jobs,
            )  # fmt: skip
        except WorkerError as err:  # not the user's doing: exit 1, but in one line too
            bar.close()
            print(f"sumo-acl: error: {' '.join(str(err).split())}", file=sys.stderr)
            return 1
    wall = time.perf_counter() - start
    settings = output.EvalSettings(
        policy=source, backend=args.backend, episodes=args.episodes, driver=args.driver,
        n_sv=n_sv, seed=args.seed, ssm=ssm,
        scenario=scenario_name,
        method=info.method, train_seed=info.seed, train_backend=info.backend, wall_s=wall,
        split=args.split, network=scenario.network.dir if args.network else None,
        traffic=scenario.traffic.mode, train_network=info.network,
    )  # fmt: skip
    out: Path = args.out
    summaries = output.write_evaluation(swap.tmp, records, settings)
    swap.commit()
    print(f"{len(records)} episodes in {wall:.0f} s; rates in % with Wilson 95% intervals")
    print(format_table(summaries))
    names = (output.EPISODES_FILE, output.SUMMARY_FILE, output.SETTINGS_FILE)
    print(f"written to {out}: {', '.join(names)}")
    return 0


def _reward_audit(args: argparse.Namespace) -> int:
    from sumo_acl.drivers import DRIVERS, make_driver
    from sumo_acl.evaluation.audit import audit_flags, format_audit, run_audit
    from sumo_acl.scenario import load_scenario

    n_sv = parse_n_sv(args.n_sv)
    backends = _backends(args.backend)
    scenario = load_scenario(args.scenario)
    drivers = {name: make_driver(name, scenario) for name in DRIVERS}
    print(f"reward audit of {args.scenario or 'scenarios/paper.toml'}: drivers "
          f"{', '.join(DRIVERS)} on {', '.join(backends)}, {args.episodes} episodes per N_sv, "
          f"gamma {scenario.ppo.gamma:g}")  # fmt: skip
    rows = run_audit(scenario, drivers, backends, n_sv, args.episodes, args.seed)
    print(format_audit(rows, audit_flags(rows)))
    return 0


def _backends(text: str) -> tuple[str, ...]:
    from sumo_acl.envs import ENV_IDS

    names = tuple(dict.fromkeys(b.strip() for b in text.split(",")))
    bad = [b for b in names if b not in ENV_IDS]
    if bad or not names:
        raise UsageError(f"--backend {text!r}: give one or more of {', '.join(sorted(ENV_IDS))}")
    return names


def _compare(args: argparse.Namespace) -> int:
    import shlex

    from sumo_acl.evaluation.report import CompareOptions, build_report

    command = "sumo-acl compare " + " ".join(shlex.quote(a) for a in args.argv)
    options = CompareOptions(
        trace_policy=args.trace_policy, trace=not args.no_trace, scenario=args.scenario,
        timings=args.timings, command=command, track=args.track,
    )  # fmt: skip
    # The report folder may hold other files (design notes beside the report): each file of
    # the report is written atomically, report.md last.
    check_out(args.out, "a report", ours=lambda _: True)
    report = build_report(args.dirs, args.out, options)
    print(f"report: {report}")
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from sumo_acl.sweep.config import load_sweep
    from sumo_acl.sweep.driver import check_reachable, import_ray, run_sweep, summary_lines

    import_ray()  # first: without Ray, say how to install it before reading anything
    config = load_sweep(args.config)
    if args.ray_cpus is not None and args.ray_address:
        raise ConfigError("--ray-cpus: for local Ray only; a cluster has the CPUs it has")
    if args.ray_address:
        check_reachable(args.ray_address)  # ray.init would wait minutes where nothing listens
    where = args.ray_address or "local Ray on this machine"
    if args.ray_cpus is not None:
        where += f", {args.ray_cpus} CPU(s)"
    print(f"sweep {args.config} on {where} -> {config.out}")
    report = run_sweep(config, args.ray_address, progress=not args.no_progress, cpus=args.ray_cpus)
    for line in summary_lines(report, config.out):
        print(line)
    return 1 if report.failed else 0


EGO_ARM_HELP = (
    "the arm the EV starts on, by its name in the network's spec.toml (default: the scenario's "
    "[network] ego_arm, or the network's minor arm where it has no such arm)"
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``sumo-acl``."""
    parser = _Parser(
        prog="sumo-acl",
        description="RD-ACPPO curriculum RL at unsignalized intersections (SUMO, highway-env).",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    network = sub.add_parser("network", help="junction networks")
    network_sub = network.add_subparsers(dest="network_command", required=True)
    gen = network_sub.add_parser("generate", help="generate a junction network with netconvert")
    gen.add_argument("--spec", type=Path, help="junction spec TOML (default: the 4-way cross4)")
    gen.add_argument("--name", help="network name")
    gen.add_argument("--lanes", type=int, help="lanes per direction (1-4)")
    gen.add_argument("--lane-width", type=float, help="lane width, m")
    gen.add_argument("--arm-length", type=float, help="arm length from the centre, m")
    gen.add_argument("--speed-limit", type=float, help="speed limit, m/s")
    gen.add_argument("--junction-type", help="SUMO node type, e.g. right_before_left, priority")
    gen.add_argument("--arms", metavar="NAME:ANGLE[:PRIORITY],...",
                     help='the arms, e.g. "E:0:2,W:180:2,S:270:1" (a T junction; angles in '
                     "degrees counter-clockwise from east; the EV starts on the scenario's "
                     "ego_arm, S)")  # fmt: skip
    gen.add_argument("--out", type=Path, required=True, help="output folder")
    gen.set_defaults(func=_network_generate)
    scan_p = network_sub.add_parser(
        "scan", help="list a real network's junctions the envs can use, and why not the others"
    )
    scan_p.add_argument("net", nargs="?", type=Path, metavar="NET",
                        help="a SUMO network (.net.xml)")  # fmt: skip
    scan_p.add_argument("--osm", type=Path, metavar="FILE.osm", help=OSM_HELP)
    scan_p.add_argument("--json", action="store_true", help="JSON instead of a table")
    scan_p.set_defaults(func=_network_scan)
    imp = network_sub.add_parser(
        "import", help="one junction of a real network as a network folder, with its geometry"
    )
    imp.add_argument("net", nargs="?", type=Path, metavar="NET", help="a SUMO network (.net.xml)")
    imp.add_argument("--osm", type=Path, metavar="FILE.osm", help=OSM_HELP)
    imp.add_argument("--junction", required=True, metavar="ID",
                     help="the junction's id (network scan lists them)")  # fmt: skip
    imp.add_argument("--ego-arm", metavar="ARM",
                     help="the EV's arm by its compass name on the map, as network scan shows "
                     "(default: the minor approach); it is named S in the folder")  # fmt: skip
    imp.add_argument("--name", help="network name (default: the map's and the junction's)")
    imp.add_argument("--out", type=Path, required=True, help="output folder")
    imp.set_defaults(func=_network_import)
    fam = network_sub.add_parser(
        "family", help="draw junction specs from a family's ranges and generate each"
    )
    fam.add_argument("--spec", type=Path, help="family spec TOML (default: the built-in ranges)")
    fam.add_argument("--count", type=_family_count, required=True,
                     help=f"junctions to draw (1..{MAX_FAMILY})")  # fmt: skip
    fam.add_argument("--seed", type=_seed, default=0, help="seed of the draws")
    fam.add_argument("--out", type=Path, required=True, help="output folder (one per junction)")
    fam.set_defaults(func=_network_family)

    demo = sub.add_parser(
        "demo", help="generate the default network and drive one SUMO episode headless"
    )
    demo.add_argument("--scenario", type=Path, help="scenario TOML (default scenarios/paper.toml)")
    demo.add_argument("--seed", type=_seed, default=0, help="episode seed")
    demo.add_argument("--n-sv", type=int, default=3, choices=range(7), metavar="{0..6}",
                      help="surrounding vehicles")  # fmt: skip
    demo.add_argument("--task", choices=["left", "straight", "right"], help="EV task (drawn)")
    demo.add_argument("--out", type=Path, default=Path("runs/demo"), help="output folder")
    demo.set_defaults(func=_demo)

    from sumo_acl.curriculum import METHODS
    from sumo_acl.drivers import DRIVERS
    from sumo_acl.envs import ENV_IDS

    train = sub.add_parser(
        "train",
        help="train a policy with one of the six methods (the paper's five and rd-acppo-lp)",
    )
    train.add_argument("--scenario", type=Path, help="scenario TOML (default scenarios/paper.toml)")
    train.add_argument("--network", type=Path, metavar="DIR",
                       help="train on this network folder instead of the scenario's")  # fmt: skip
    train.add_argument("--traffic", choices=("fixed", "steady"),
                       help="traffic mode instead of the scenario's")  # fmt: skip
    train.add_argument("--ego-arm", metavar="ARM", help=EGO_ARM_HELP)
    train.add_argument("--backend", choices=sorted(ENV_IDS), default="sumo", help="simulator")
    train.add_argument("--method", choices=METHODS, default="rd-acppo-exp", help="method")
    train.add_argument("--learner", choices=("ours", "sb3"), default="ours",
                       help="our PPO, or stable-baselines3's PPO (pip install "
                       "'sumo-acl[sb3]') with the method's curriculum")  # fmt: skip
    # TrainConfig.episodes, spelled out: importing the trainer here would load torch for --help
    train.add_argument("--episodes", type=_positive, default=20000, help="training episodes")
    train.add_argument("--seed", type=_seed, default=0, help="run seed")
    train.add_argument("--envs", "--workers", dest="envs", type=_processes, default=1,
                       help="rollout workers, one env each (more than 1: one subprocess each, "
                       "collecting in parallel; use one per core)")  # fmt: skip
    train.add_argument("--out", type=Path,
                       help="run folder (default runs/BACKEND/METHOD/seedSEED)")  # fmt: skip
    train.add_argument(
        "--resume",
        action="store_true",
        help="continue the run in --out (from the beginning if it has no checkpoint yet)",
    )
    train.add_argument("--checkpoint-every", type=_positive, default=500,
                       help="episodes between checkpoints")  # fmt: skip
    train.add_argument("--snapshot-every", type=_non_negative, default=500,
                       help="episodes between kept policy snapshots (0: none)")  # fmt: skip
    train.add_argument("--eval-episodes", type=_non_negative, default=200,
                       help="test episodes per N_sv after training (0: none)")  # fmt: skip
    train.add_argument("--no-progress", action="store_true", help="no progress bar")
    train.set_defaults(func=_train)

    ev = sub.add_parser("evaluate", help="test a policy: outcome rates per N_sv, every episode")
    who = ev.add_mutually_exclusive_group(required=True)
    who.add_argument("--policy", type=Path,
                     help="policy file: our policy.pt, or an SB3 model .zip")  # fmt: skip
    who.add_argument("--snapshots", type=Path, metavar="RUN_DIR",
                     help="every snapshot of a training run -> RUN_DIR/evals.csv")  # fmt: skip
    who.add_argument("--driver", choices=DRIVERS,
                     help="a reference driver instead of a policy (sumo_acl.drivers)")  # fmt: skip
    ev.add_argument("--backend", choices=sorted(ENV_IDS), default="sumo", help="simulator")
    ev.add_argument("--episodes", type=_positive, default=200, help="test episodes per N_sv")
    ev.add_argument("--n-sv", default="0-6", help="N_sv values: a range 0-6 or a list 0,3,6")
    ev.add_argument("--seed", type=_seed, default=0, help="evaluation seed")
    ev.add_argument("--scenario", type=Path, help="scenario TOML (default scenarios/paper.toml)")
    ev.add_argument("--network", type=Path, metavar="DIR",
                    help="test on this generated network instead of the scenario's (train here, "
                    "test there)")  # fmt: skip
    ev.add_argument(
        "--traffic",
        choices=("fixed", "steady"),
        help="traffic mode instead of the scenario's (steady: N_sv SVs all along)",
    )
    ev.add_argument("--ego-arm", metavar="ARM", help=EGO_ARM_HELP)
    ev.add_argument("--trust-pickle", action="store_true",
                    help="an SB3 .zip: unpickle it as SB3's load does (runs the file's "
                    "code: only for files you trust), where weights cannot rebuild it")  # fmt: skip
    ev.add_argument("--no-ssm", action="store_true",
                    help="SUMO: no surrogate safety measures (faster)")  # fmt: skip
    ev.add_argument("--out", type=Path, help="output folder (not with --snapshots)")
    ev.add_argument("--jobs", type=_processes, default=1,
                    help="episodes (with --snapshots: snapshots) tested in this many parallel "
                    "processes; the results are those of one")  # fmt: skip
    ev.add_argument("--split", choices=("test", "validation"), default="test",
                    help="test scenes, or validation scenes of the training range (for tuning; "
                    "not with --snapshots)")  # fmt: skip
    ev.add_argument("--no-progress", action="store_true", help="no progress bar")
    ev.set_defaults(func=_evaluate)

    cmp = sub.add_parser("compare", help="the paper's tables and figures from evaluations and runs")
    cmp.add_argument("dirs", nargs="+", type=Path, metavar="RUN_OR_EVAL_DIR",
                     help="evaluation folders (eval.toml) and training runs (metrics.csv), "
                     "searched recursively")  # fmt: skip
    cmp.add_argument("--out", type=Path, required=True, help="report folder")
    cmp.add_argument("--trace-policy", type=Path,
                     help="policy of the left-turn figure and GIF")  # fmt: skip
    cmp.add_argument("--no-trace", action="store_true", help="no left-turn figure and GIF")
    cmp.add_argument("--scenario", type=Path, help="scenario of the left-turn episode")
    cmp.add_argument("--timings", type=Path, help="wall-clock times to list (step: s lines)")
    cmp.add_argument("--track", choices=("steady", "fixed"),
                     help="the traffic of the main tables (default: the --scenario's)")  # fmt: skip
    cmp.set_defaults(func=_compare)

    audit = sub.add_parser("reward-audit", help="does the reward put safety first?")
    audit.add_argument("--scenario", type=Path, help="scenario TOML (default scenarios/paper.toml)")
    audit.add_argument("--episodes", type=_positive, default=50, help="test episodes per N_sv")
    audit.add_argument("--backend", default="sumo,highway", help="backends, comma-separated")
    audit.add_argument("--n-sv", default="0-6", help="N_sv values: a range 0-6 or a list 0,3,6")
    audit.add_argument("--seed", type=_seed, default=0, help="evaluation seed")
    audit.set_defaults(func=_reward_audit)

    describe = sub.add_parser(
        "describe", help="what a scenario's observation rows, actions and reward terms mean"
    )
    describe.add_argument("--scenario", type=Path,
                          help="scenario TOML (default scenarios/paper.toml)")  # fmt: skip
    describe.set_defaults(func=_describe)

    sweep = sub.add_parser("sweep", help="train and evaluate many runs as Ray tasks")
    sweep.add_argument("--config", type=Path, required=True, help="sweep file (TOML)")
    sweep.add_argument("--ray-address", help="Ray cluster address (default: start Ray here)")
    sweep.add_argument(
        "--ray-cpus",
        type=_processes,
        metavar="N",
        help="local Ray only: at most N tasks at a time (default: one per core)",
    )
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")
    sweep.set_defaults(func=_sweep)
    return parser


def _int_in(text: str, low: int, high: int | None, what: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < low or (high is not None and value > high):
        raise argparse.ArgumentTypeError(f"{value}: must be {what}")
    return value


def _positive(text: str) -> int:
    return _int_in(text, 1, None, "at least 1")


#: The most rollout workers (one process each) and evaluation processes a command starts.
MAX_PROCESSES = 256
#: The most junctions ``network family`` draws (each is a netconvert run and a folder).
MAX_FAMILY = 10000


def _processes(text: str) -> int:
    return _int_in(text, 1, MAX_PROCESSES, f"1..{MAX_PROCESSES} (one process each)")


def _family_count(text: str) -> int:
    return _int_in(text, 1, MAX_FAMILY, f"1..{MAX_FAMILY}")


def _non_negative(text: str) -> int:
    return _int_in(text, 0, None, "at least 0")


def _seed(text: str) -> int:
    return _int_in(text, 0, 2**32 - 1, "in 0..4294967295")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``sumo-acl``; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    args.argv = list(sys.argv[2:] if argv is None else argv[1:])
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except (ConfigError, FileNotFoundError, UsageError, ValueError, RuntimeError) as err:
        # RuntimeError covers SumoNotFoundError and NetworkBuildError: input or install problems
        # with a message that says what to do.
        # One line even when a library's message (torch.load's, say) spans several.
        print(f"sumo-acl: error: {' '.join(str(err).split())}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as err:  # a file or folder the system will not give: say which and why
        where = f"{err.filename}: " if err.filename else ""
        print(f"sumo-acl: error: {where}{err.strerror or err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("sumo-acl: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
