"""Import the real-junction suite ``networks/real/`` from the maps the eclipse-sumo wheel ships.

    .venv/bin/python scripts/import_real_suite.py [--out networks/real]

Every junction ``sumo-acl network scan`` finds usable on ``tools/game/bs3d/bs.net.xml``
(Braunschweig) and ``tools/game/A10KW/osm.net.xml`` is imported with the map's geometry
(``sumo-acl network import``, the EV on its minor approach; one whose build netconvert
shortens is skipped, and said). They are split into a training
part (``train/``) and a held-out part (``heldout/``): within each map and junction type, in id
order, every fourth junction is held out, so both parts hold both maps and both types. Each
part is a junction family (its ``family.toml`` names the source) that ``--network`` takes.
The map data is (c) OpenStreetMap contributors, ODbL 1.0; the networks are built with Eclipse
SUMO (EPL-2.0); each member's ``source.toml`` says so.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sumo_acl.atomic import FolderSwap, check_out
from sumo_acl.netgen.family import FAMILY_FILE, FamilySpec
from sumo_acl.netgen.importer import ATTRIBUTION, import_junction
from sumo_acl.netgen.real import RealNetError, read_real_net, scan
from sumo_acl.sumo_home import sumo_home
from sumo_acl.typedconfig import dumps

#: The maps, by the short name their members get.
MAPS = {"bs": ("bs3d", "bs.net.xml"), "a10kw": ("A10KW", "osm.net.xml")}
#: Every this-many-th junction of a map and type (in id order) is held out.
HELD_OUT_EVERY = 4


def split(out: Path) -> dict[str, list[tuple[str, Path, str]]]:
    """The suite's parts: (member name, map file, junction id) each."""
    parts: dict[str, list[tuple[str, Path, str]]] = {"train": [], "heldout": []}
    for short, (folder, name) in MAPS.items():
        path = sumo_home() / "tools" / "game" / folder / name
        usable = [r for r in scan(read_real_net(path)) if r.usable]
        for kind in sorted({r.type for r in usable}):
            of_kind = sorted((r for r in usable if r.type == kind), key=lambda r: r.id)
            for k, r in enumerate(of_kind):
                part = "heldout" if k % HELD_OUT_EVERY == HELD_OUT_EVERY - 1 else "train"
                member = f"{short}-{r.id}".replace("_", "-")[:60]
                parts[part].append((member, path, r.id))
    return parts


def main() -> None:
    """Import every member and write both parts whole."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("networks/real"))
    args = parser.parse_args()
    for part, members in split(args.out).items():
        out = args.out / part
        check_out(out, "a junction suite", ours=lambda f: (f / FAMILY_FILE).is_file())
        swap = FolderSwap(out)
        try:
            kept = []
            for member, path, junction in members:
                try:
                    import_junction(path, junction, swap.tmp / member, name=member)
                    kept.append(member)
                except RealNetError as err:  # the scan cannot foresee every netconvert build
                    print(f"skipped {member}: {err}")
            members = [m for m in members if m[0] in kept]
            family = FamilySpec(
                name=f"real-{part}",
                source=f"{len(members)} junctions of the SUMO game maps bs3d and A10KW",
                members=tuple(sorted(m for m, _, _ in members)),
            )
            header = (
                f"# Real junctions (sumo-acl), the {part} part of the suite: imported with\n"
                "#   .venv/bin/python scripts/import_real_suite.py\n"
                f"# {ATTRIBUTION}\n"
            )
            text = header + "\n".join(
                line for line in dumps(family).splitlines()
                if line.startswith(("name", "source", "members"))
            ) + "\n"  # fmt: skip
            (swap.tmp / FAMILY_FILE).write_text(text, encoding="utf-8")
            swap.commit()
        except BaseException:
            swap.discard()
            raise
        print(f"{out}: {len(members)} junctions: {', '.join(m for m, _, _ in members)}")


if __name__ == "__main__":
    main()
