"""`swarmphys import-map MAP.yaml`: a ROS map_server map written as a scenario file.

The map options (`--radius`, `--visibility`, `--base`, thresholds) are shared with
`swarmphys run MAP.yaml`, which imports the map the same way and runs it directly.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from swarmphys.scenario.maps import DEFAULT_RADIUS, DEFAULT_VISIBILITY, MapImport, import_map
from swarmphys.scenario.spec import Point

__all__ = ["COMMAND", "add_arguments", "add_map_options", "handler", "map_options", "parse_point"]


def parse_point(option: str, text: str | None) -> Point | None:
    """`X,Y` as a point (None when the option was not given)."""
    from swarmphys.cli.main import BadInput

    if text is None:
        return None
    parts = text.split(",")
    try:
        x, y = (float(p) for p in parts)
    except ValueError:
        raise BadInput(
            f"{option}: expected X,Y (two numbers, e.g. {option}=-12.5,3.0), got {text!r}"
        ) from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise BadInput(f"{option}: expected finite numbers, got {text!r}")
    return (x, y)


def add_map_options(p: argparse.ArgumentParser) -> None:
    """Options that only apply to map files (.yaml); `--radius` and `--visibility` come with the command."""
    g = p.add_argument_group("map files (.yaml)")
    g.add_argument(
        "--base",
        help="base station X,Y in the map frame (write --base=-1.5,2 for a negative X); "
        "default: the free point farthest from any wall",
    )
    g.add_argument("--free-thresh", type=float, help="override the map's free_thresh")
    g.add_argument("--occupied-thresh", type=float, help="override the map's occupied_thresh")
    g.add_argument("--resolution", type=float, help="override the map's resolution (m per pixel)")


def map_options(a: argparse.Namespace) -> dict[str, Any]:
    """The import_map keywords the command line gave (radius and visibility with their defaults)."""
    return {
        "radius": DEFAULT_RADIUS if a.radius is None else a.radius,
        "visibility": DEFAULT_VISIBILITY if a.visibility is None else a.visibility,
        "base": parse_point("--base", a.base),
        "free_thresh": a.free_thresh,
        "occupied_thresh": a.occupied_thresh,
        "resolution": a.resolution,
    }


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("map", help="a map_server YAML file (its image beside it, PGM or PNG)")
    p.add_argument("--radius", type=float, help=f"robot radius R in m (default {DEFAULT_RADIUS})")
    p.add_argument("--visibility", type=float, help=f"visibility r_v in m (default {DEFAULT_VISIBILITY})")
    p.add_argument("--out", help="scenario file to write (default: <name>.toml)")
    p.add_argument(
        "--name", help="scenario name (default: the YAML file's name, or its folder's for map.yaml)"
    )
    p.add_argument("--description", help="scenario description (default: the map file, its free area and R)")
    add_map_options(p)


def _comment(src: str, a: argparse.Namespace, made: MapImport) -> str:
    r = made.report
    opts = [f"--radius {made.scenario.robot.radius:g}", f"--visibility {made.scenario.robot.visibility:g}"]
    if not r.base_chosen:
        opts.append(f"--base={r.base[0]:g},{r.base[1]:g}")
    for flag, value in (
        ("--free-thresh", a.free_thresh),
        ("--occupied-thresh", a.occupied_thresh),
        ("--resolution", a.resolution),
    ):
        if value is not None:
            opts.append(f"{flag} {value:g}")
    return "\n".join(
        [
            f"Imported from the ROS map {src} by `swarmphys import-map {src} {' '.join(opts)}`.",
            "Map frame coordinates (m). Unknown and occupied cells are walls.",
            *r.lines(),
        ]
    )


def handler(a: argparse.Namespace) -> int:
    from swarmphys.cli.main import BadInput, writable
    from swarmphys.scenario.write import scenario_toml
    from swarmphys.state import write_atomic

    src = Path(a.map)
    if not src.is_file():
        raise BadInput(f"{src}: no such map file")
    made = import_map(src, name=a.name, description=a.description, **map_options(a))
    out = Path(a.out) if a.out else Path(f"{made.scenario.name}.toml")
    if out.suffix.lower() != ".toml":
        raise BadInput(f"--out: {out}: a scenario file ends in .toml")
    writable("--out", out)
    for w in made.report.warnings:
        print(f"swarmphys: warning: {w}", file=sys.stderr)
    write_atomic(out, scenario_toml(made.scenario, _comment(a.map, a, made)))
    print(f"{out}: scenario {made.scenario.name!r} from {src}")
    for line in made.report.lines()[len(made.report.warnings) :]:
        print(f"  {line}")
    return 0


COMMAND = (add_arguments, handler)  # cli.SUBCOMMANDS: Subcommand("import-map", help, *COMMAND)
