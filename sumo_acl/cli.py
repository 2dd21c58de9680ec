"""The ``sumo-acl`` command line."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from sumo_acl.typedconfig import ConfigError, load

EXIT_USAGE = 2


class UsageError(Exception):
    """A user error to report in one line with exit code 2."""


def _network_generate(args: argparse.Namespace) -> int:
    from sumo_acl.netgen import JunctionSpec, generate, load_spec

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
    if overrides:
        # Through the loader, so that CLI values get the same checks and messages as a file.
        spec = load(JunctionSpec, {**dataclasses.asdict(spec), **overrides})
    files = generate(spec, args.out)
    names = ", ".join(p.name for p in files.all())
    print(f"network {spec.name!r} written to {files.folder}: {names}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``sumo-acl``."""
    parser = argparse.ArgumentParser(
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
    gen.add_argument("--out", type=Path, required=True, help="output folder")
    gen.set_defaults(func=_network_generate)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``sumo-acl``; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except (ConfigError, FileNotFoundError, UsageError, RuntimeError) as err:
        # RuntimeError covers SumoNotFoundError and NetworkBuildError: input or install problems
        # with a message that says what to do.
        print(f"sumo-acl: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("sumo-acl: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
