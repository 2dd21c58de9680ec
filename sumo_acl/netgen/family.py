"""Junction families: ranges of junction specs, drawn from a seeded generator and generated.

A family spec gives ranges (arm count and angles, lanes, lane width, arm length, speed limit,
junction type, whether the crossing road is major); :func:`draw_specs` draws ``count``
junction specs from it with ``numpy.random.default_rng(seed)``, and :func:`generate_family`
generates each into its own network folder (``sumo-acl network family``). The EV's arm is
always ``S`` at 270 degrees, so that a scenario's ``network.ego_arm = "S"`` holds on every
member; a three-arm member is a T whose stem is the EV's arm.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sumo_acl.atomic import FolderSwap, check_out
from sumo_acl.netgen.build import SPEC_FILE, NetworkFiles, generate, network_files
from sumo_acl.netgen.spec import (
    MAX_NAME,
    MIN_ARM_SEPARATION_DEG,
    ArmSpec,
    JunctionSpec,
    JunctionType,
    check_network_name,
    load_spec,
)
from sumo_acl.typedconfig import ConfigError, check, dumps, load_file, setting

#: The arms other than the EV's, by arm count: name and nominal angle, degrees.
ARM_LAYOUTS: dict[int, tuple[tuple[str, float], ...]] = {
    3: (("E", 0.0), ("W", 180.0)),
    4: (("E", 0.0), ("N", 90.0), ("W", 180.0)),
}
#: The EV's arm: name and angle (fixed, so that every member has it).
EGO_ARM = ("S", 270.0)
#: The family spec's file name in a generated family folder.
FAMILY_FILE = "family.toml"
#: The first line of a generated family.toml: how many members were drawn with which seed.
_HEADER = re.compile(r"# Junction family \(sumo-acl\): (\d+) members drawn with seed (\d+)\.")
#: Room a member's name takes after the family's: ``-`` and its number (``--count`` <= 10000).
_MEMBER_SUFFIX = len("-0000")


@dataclass(frozen=True)
class FamilySpec:
    """Ranges a junction family's members are drawn from (each range inclusive)."""

    name: str = "family"
    """Family name: members are named ``NAME-000``, ``NAME-001``, ..."""
    arms: tuple[int, int] = setting((3, 4), ge=3, le=4)
    """Range of the number of arms (3: a T on the EV's arm, 4: a cross)."""
    angle_jitter: float = setting(15.0, ge=0.0, le=25.0)
    """Each arm but the EV's departs from its nominal angle by up to this, degrees (uniform)."""
    lanes: tuple[int, int] = setting((1, 3), ge=1, le=4)
    """Range of lanes per direction."""
    lane_width: tuple[float, float] = setting((3.0, 3.75), ge=2.5, le=5.0)
    """Range of the lane width, m (uniform)."""
    arm_length: tuple[float, float] = setting((60.0, 150.0), ge=30.0, le=1000.0)
    """Range of the arm length, m (uniform)."""
    speed_limit: tuple[float, float] = setting((10.0, 13.89), ge=1.0, le=40.0)
    """Range of the speed limit, m/s (uniform; from 1 m/s, as the draw is rounded to 0.01 m/s);
    the default scenario's start speeds (EV 9 m/s, SVs up to 10 m/s) need at least 10."""
    junction_types: tuple[JunctionType, ...] = ("priority", "right_before_left", "allway_stop")
    """Junction types drawn from, with equal probability."""
    major_share: float = setting(0.5, ge=0.0, le=1.0)
    """At ``priority`` junctions, the probability that the east-west road is major (priority
    2 against the EV's 1); otherwise all arms have equal priority."""
    source: str | None = None
    """A suite of imported real junctions: where they come from. Its members are not drawn
    from the ranges above (which its file leaves out), so it cannot be generated again."""
    members: tuple[str, ...] | None = None
    """A suite of imported junctions: its members' names (a generated family's follow from
    its count and seed)."""

    def __post_init__(self) -> None:
        if len(self.name) > MAX_NAME - _MEMBER_SUFFIX:
            raise ConfigError(
                f"name = {self.name[:20]!r}...: {len(self.name)} characters; at most "
                f"{MAX_NAME - _MEMBER_SUFFIX} (members are named NAME-000)"
            )
        check_network_name(self.name)  # members are named after it
        for key in ("arms", "lanes", "lane_width", "arm_length", "speed_limit"):
            lo, hi = getattr(self, key)
            if lo > hi:
                raise ConfigError(f"{key} = [{lo}, {hi}]: the low end is above the high end")
        if not self.junction_types:
            raise ConfigError("junction_types: empty; give at least one junction type")
        # Neighbouring nominal arms are 90 degrees apart: two jittered arms must stay clear.
        if 90.0 - 2 * self.angle_jitter < MIN_ARM_SEPARATION_DEG:
            raise ConfigError(
                f"angle_jitter = {self.angle_jitter}: arms could come closer than "
                f"{MIN_ARM_SEPARATION_DEG} degrees"
            )


def load_family(path: str | Path) -> FamilySpec:
    """Read and validate a family spec TOML file."""
    return load_file(FamilySpec, path)


def draw_specs(family: FamilySpec, count: int, seed: int) -> list[JunctionSpec]:
    """``count`` junction specs drawn from ``family`` with ``default_rng(seed)``.

    Each member's draws come in a fixed order from the one generator, so the same family,
    count and seed give the same specs, and the first k of a larger count are the same k.
    """
    if count < 1:
        raise ValueError(f"count = {count}: must be at least 1")
    rng = np.random.default_rng(seed)
    specs = []
    for i in range(count):
        n_arms = int(rng.integers(family.arms[0], family.arms[1] + 1))
        others = ARM_LAYOUTS[n_arms]
        jitter = rng.uniform(-family.angle_jitter, family.angle_jitter, size=len(others))
        lanes = int(rng.integers(family.lanes[0], family.lanes[1] + 1))
        lane_width = float(rng.uniform(*family.lane_width))
        arm_length = float(rng.uniform(*family.arm_length))
        speed_limit = float(rng.uniform(*family.speed_limit))
        junction_type = family.junction_types[int(rng.integers(len(family.junction_types)))]
        major = bool(rng.random() < family.major_share) and junction_type == "priority"
        arms = [
            # Rounded before the wrap, so that 359.996 becomes 0.0, not 360.0 (out of range).
            ArmSpec(
                name,
                round(angle + float(j), 2) % 360.0,
                priority=2 if major and name in "EW" else 1,
            )
            for (name, angle), j in zip(others, jitter, strict=True)
        ]
        arms.append(ArmSpec(*EGO_ARM))
        spec = JunctionSpec(
            name=f"{family.name}-{i:03d}",
            lanes=lanes,
            lane_width=round(lane_width, 2),
            arm_length=round(arm_length, 1),
            speed_limit=round(speed_limit, 2),
            junction_type=junction_type,
            arms=tuple(arms),
        )
        specs.append(check(spec, f"family member {spec.name}"))  # a rounded draw stays in range
    return specs


def generate_family(
    family: FamilySpec, count: int, seed: int, out: str | Path
) -> list[NetworkFiles]:
    """Draw ``count`` members and generate each into ``out/<member name>/``.

    The family is built in a temporary folder beside ``out`` and renamed into place, so that
    ``out`` holds the old family or the new one whole (never old members beside new ones); an
    ``out`` that holds something else than a family is refused. ``out/family.toml`` records the
    family spec, count and seed.
    """
    out = Path(out)
    if family.source is not None:
        raise ConfigError(
            f"family {family.name!r} is a suite of imported junctions ({family.source}), not "
            "ranges to draw from; import its junctions again instead"
        )
    check_out(out, "a junction family", ours=lambda folder: (folder / FAMILY_FILE).is_file())
    specs = draw_specs(family, count, seed)
    swap = FolderSwap(out)
    try:
        for spec in specs:
            generate(spec, swap.tmp / spec.name)
        record = (
            f"# Junction family (sumo-acl): {count} members drawn with seed {seed}. "
            "Regenerate with:\n"
            f"#   sumo-acl network family --spec <this file> --count {count} --seed {seed} "
            "--out <this folder>\n" + dumps(family)
        )
        (swap.tmp / FAMILY_FILE).write_text(record, encoding="utf-8")
        swap.commit()
    except BaseException:
        swap.discard()
        raise
    return [network_files(out / spec.name) for spec in specs]


def members(folder: str | Path) -> list[Path]:
    """The member network folders of a generated family folder, in name order.

    The members must be those its ``family.toml`` draws (count and seed in its first line):
    a member deleted, added, copied or edited by hand is refused in one line, since training
    or testing on it would silently be on another family.
    """
    folder = Path(folder)
    record = folder / FAMILY_FILE
    if not record.is_file():
        raise FileNotFoundError(f"{folder}: no {FAMILY_FILE}; not a generated junction family")
    family = load_family(record)
    if family.source is not None:
        return _imported_members(folder, family)
    drawn = _HEADER.match(_first_line(record))
    if drawn is None:
        raise ConfigError(
            f"{record}: no first line saying its members' count and seed; regenerate the "
            "family with: sumo-acl network family --spec FAMILY_TOML --count N --seed S"
        )
    count, seed = int(drawn[1]), int(drawn[2])
    regenerate = (
        f"regenerate it with: sumo-acl network family --spec {record} --count {count} "
        f"--seed {seed} --out {folder}"
    )
    expected = draw_specs(family, count, seed)
    found = sorted(p for p in folder.iterdir() if p.is_dir() and (p / SPEC_FILE).is_file())
    names = {spec.name for spec in expected}
    missing = sorted(names - {p.name for p in found})
    foreign = [p.name for p in found if p.name not in names]
    wrong = [f"members {', '.join(missing)} missing"] if missing else []
    wrong += [f"{', '.join(foreign)} not its members"] if foreign else []
    if wrong:
        raise ConfigError(
            f"{folder}: {'; '.join(wrong)} ({FAMILY_FILE} draws {count}); {regenerate}"
        )
    for spec in expected:
        if load_spec(folder / spec.name / SPEC_FILE) != spec:
            raise ConfigError(
                f"{folder / spec.name / SPEC_FILE}: not the member {FAMILY_FILE} draws (edited "
                f"or copied); {regenerate}"
            )
    return found


def _imported_members(folder: Path, family: FamilySpec) -> list[Path]:
    """A suite's members: exactly those its ``family.toml`` names, each an imported junction."""
    found = sorted(p for p in folder.iterdir() if p.is_dir() and (p / SPEC_FILE).is_file())
    names = set(family.members or ())
    missing = sorted(names - {p.name for p in found})
    foreign = [p.name for p in found if p.name not in names]
    wrong = [f"members {', '.join(missing)} missing"] if missing else []
    wrong += [f"{', '.join(foreign)} not its members"] if foreign else []
    wrong += [f"{p.name} not imported" for p in found
              if p.name in names and load_spec(p / SPEC_FILE).source is None]  # fmt: skip
    if wrong or not names:
        why = "; ".join(wrong) or "no members named"
        raise ConfigError(
            f"{folder}: {why} ({FAMILY_FILE} names {len(names)}); import the suite again"
        )
    return found


def _first_line(path: Path) -> str:
    """The first line of a text file (a generated file's header)."""
    with path.open(encoding="utf-8", errors="replace") as f:
        return f.readline()
