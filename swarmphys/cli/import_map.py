"""`swarmphys import-map MAP.yaml`: a ROS map_server map written as a scenario file.

The map options (`--radius`, `--visibility`, `--base`, thresholds; cli/options.py) are shared with
`swarmphys run MAP.yaml`, which imports the map the same way and runs it directly.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from swarmphys.cli.options import add_map_options, map_options, writable
from swarmphys.cli.subcommand import BadInput, Subcommand
from swarmphys.extras import require
from swarmphys.scenario.maps import DEFAULT_RADIUS, DEFAULT_VISIBILITY, MapImport, import_map
from swarmphys.scenario.write import scenario_toml
from swarmphys.state import write_atomic

__all__ = ["IMPORT_MAP"]


def _arguments(p: argparse.ArgumentParser) -> None:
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
    if a.despeckle is not None:
        opts.append(f"--despeckle {a.despeckle}")
    return "\n".join(
        [
            f"Imported from the ROS map {src} by `swarmphys import-map {src} {' '.join(opts)}`.",
            "Map frame coordinates (m). Unknown and occupied cells are walls.",
            *r.lines(),
        ]
    )


def _handler(a: argparse.Namespace) -> int:
    require("maps", "swarmphys import-map")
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


IMPORT_MAP = Subcommand(
    "import-map", "write a ROS map (YAML + image) as a scenario file", _arguments, _handler
)
