"""Coverage of the real ROS maps of the shared real-maps folder: every map imported with the R
and r_v chosen for it (each needs roughly 50-1500 robots; corridors are wider than 3 robot
diameters), run under both rule sets. Prints a Markdown table; progress goes to stderr.

    nice -n 10 .venv/bin/python benchmarks/real_maps.py [--maps DIR] [--jobs 1] [--max-robots 1500]
                                                        [--max-cycles 6000] [--rules swarmphys,thesis]
                                                        [--grid] [names...]

A run is capped at max_robots robots and max_cycles deployment cycles, so a bad case ends (as
incomplete, with its reason) instead of running for hours.

With --grid the table is the map check instead: beside the figures measured on the polygons
(coverage of the floor and of what a robot can reach), the same run measured on the raw grid
alone (swarmphys.analysis.grid, read from the image and YAML, not from the importer's polygons):
the coverage of the reachable free cells, the robots closer than R - 1 cell to an occupied or
unknown cell and those standing on one, and the ratio against the corridor bound
(swarmphys.analysis.corridors) and against the larger of the two bounds.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from swarmphys import import_map, run_coverage
from swarmphys.analysis.corridors import corridor_bound
from swarmphys.analysis.grid import cell_clearance, grid_check, reachable, read_grid

MAPS_DIR = Path(__file__).resolve().parent.parent.parent / "shared" / "real-maps"

# folder -> import options. R = 0.1 m everywhere (the narrowest corridors, 1.3 m, are 6.5
# diameters); r_v sized to the floor so the area bound lies between about 80 and 360 robots.
# aws-hospital: its free_thresh 0.25 reads map_saver's unknown grey (205) as free, margin
# included; 0.196 reads it as unknown. intel-lab: at the published 0.1 m per pixel (the scale
# is doubtful, see the maps' README).
CHOICES: dict[str, dict[str, Any]] = {
    "aws-bookstore": {"radius": 0.1, "visibility": 1.5},
    "aws-hospital": {"radius": 0.1, "visibility": 2.5, "free_thresh": 0.196},
    "aws-small-warehouse": {"radius": 0.1, "visibility": 1.5},
    "gdc-3ne": {"radius": 0.1, "visibility": 2.5},
    "gdc-3ne-sim": {"radius": 0.1, "visibility": 2.5},
    "intel-lab": {"radius": 0.1, "visibility": 2.5},
    "ipa-apartment": {"radius": 0.1, "visibility": 2.0},
    "ipa-office": {"radius": 0.1, "visibility": 2.0},
}


def find_yaml(folder: Path) -> Path:
    found = sorted(folder.glob("*.yaml"))
    if len(found) != 1:
        raise SystemExit(f"{folder}: expected one .yaml, found {len(found)}")
    return found[0]


def one(job: tuple[Path, str, int, int, bool]) -> dict[str, Any]:
    yaml_path, rules, max_robots, max_cycles, on_grid = job
    name = yaml_path.parent.name
    t0 = time.perf_counter()
    made = import_map(yaml_path, name=name, **CHOICES.get(name, {}))
    t_import = time.perf_counter() - t0
    scn = made.scenario.with_overrides(rules=rules, max_robots=max_robots)
    result = run_coverage(scn, max_cycles=max_cycles)
    m = result.metrics
    print(f"{name} {rules}: {m['robots']} robots, coverage {m['coverage_fraction']:.4f}", file=sys.stderr)
    row = {"name": name, "rules": rules, "scn": scn, "m": m, "import_s": t_import, "report": made.report}
    if on_grid:
        grid = read_grid(yaml_path, CHOICES.get(name, {}).get("free_thresh"))
        r, r_v = scn.robot.radius, scn.robot.visibility
        clear = cell_clearance(grid)
        reach = reachable(grid, r, scn.base_stations, clear)
        row["grid"] = grid_check(grid, result.positions(), r, r_v, scn.base_stations, reach)
        row["corridor"] = corridor_bound(~grid.blocked, clear, reach, grid.resolution, r_v)
    return row


def grid_row(row: dict[str, Any]) -> str:
    """One line of the --grid table."""
    m, scn, g, cb = row["m"], row["scn"], row["grid"], row["corridor"]
    top = max(m["bound_area"], cb.robots)
    return (
        f"| {row['name']} | {scn.robot.radius:g} | {scn.robot.visibility:g} | {row['rules']} "
        f"| {m['robots']} | {m['bound_area']} "
        f"| {cb.robots} | {m['ratio']:.3f} | {m['robots'] / top:.3f} | {m['coverage_fraction']:.4f} "
        f"| {m['coverage_reachable']:.4f} | {g.coverage:.4f} | {g.too_close} | {g.on_blocked} "
        f"| {g.min_gap:.3f} | {row['report'].obstacles} | {row['report'].vertices} "
        f"| {'yes' if m['complete'] else 'NO'} |"
    )


GRID_HEADER = (
    "| map | R | r_v | rules | robots | area bound | corridor bound | ratio (area) | ratio (larger) "
    "| coverage (polygons) | of the reachable (polygons) | reachable cells covered (grid) "
    "| robots closer than R - 1 cell | robots on a cell | least gap m | obstacles | vertices | complete |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*", help="map folders to run (default: all)")
    ap.add_argument("--maps", type=Path, default=MAPS_DIR, help=f"folder of map folders (default {MAPS_DIR})")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--max-robots", type=int, default=1500)
    ap.add_argument("--max-cycles", type=int, default=6000)
    ap.add_argument("--rules", default="swarmphys,thesis")
    ap.add_argument("--grid", action="store_true", help="the map check on the raw grid (see above)")
    a = ap.parse_args()
    folders = [a.maps / n for n in a.names] if a.names else sorted(p for p in a.maps.iterdir() if p.is_dir())
    jobs = [
        (find_yaml(f), r, a.max_robots, a.max_cycles, a.grid) for f in folders for r in a.rules.split(",")
    ]
    if a.grid:
        print(GRID_HEADER)
        with ProcessPoolExecutor(a.jobs) as ex:
            for row in ex.map(one, jobs):
                print(grid_row(row), flush=True)
        return
    print(
        "| map | R | r_v | rules | robots | area bound | ratio | coverage | of the reachable | unreached m^2 "
        "| complete | cycles | wall s | vertices | why incomplete |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    with ProcessPoolExecutor(a.jobs) as ex:
        for row in ex.map(one, jobs):
            m, scn = row["m"], row["scn"]
            print(
                f"| {row['name']} | {scn.robot.radius:g} | {scn.robot.visibility:g} | {row['rules']} | "
                f"{m['robots']} | {m['bound_area']} | {m['ratio']:.3f} | {m['coverage_fraction']:.4f} | "
                f"{m['coverage_reachable']:.4f} | {m['unreached_area']:.1f} | "
                f"{'yes' if m['complete'] else 'NO'} | {m['steps']} | {m['wall_time_s']:.1f} | "
                f"{row['report'].vertices} | {m['incomplete_reason']} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
