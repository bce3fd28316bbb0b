"""What second chances cost: each floor run three ways in one go, swarmphys rules, default seed:

- `off`: `second_chances = false` (every item a wall stopped is closed: what a plain probe leaves);
- `one a step`: `second_chances_at_once = 1`, one second chance per base station a deployment
  step, each driven on its own (how second chances ran before several could run at once);
- `at once, no memory`: up to `second_chances_at_once` (32) per base station a step whose
  drives run apart, driven in the same physics steps, each driven whatever its robot followed
  before (`skip_followed_walls = false`);
- `at once`: the default, the same, and a second chance whose robot already followed all its
  wall from the same slot closes unrun, a robot's second chance following on for the goals of
  its other waiting ones (`algorithms.followed`).

Floors: the open hall, a 300 x 200 campus of eight blocks (R = 0.25, r_v = 5, as the scale
floors), the default room, two peer maps, and the real maps of the bundled collection. The
factor columns divide the physics steps by those of `off` on the same floor: on floors with
nothing behind their walls that is the whole cost of second chances; on real maps second
chances are what reaches the rooms behind doors (coverage of `off` shows it).

    .venv/bin/python benchmarks/second_chances.py               # every floor (~3 min on 2 cores)
    .venv/bin/python benchmarks/second_chances.py --quick       # no campus, no real map
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

from _common import pool_map, table

from swarmphys import load_scenario, run_coverage
from swarmphys.scenario.spec import CoverageParams, RobotSpec, Scenario, validate

MODES: dict[str, dict[str, Any]] = {
    "off": {"second_chances": False},
    "one a step": {"second_chances_at_once": 1},
    "at once, no memory": {"skip_followed_walls": False},
    "at once": {},
}
OPEN = ("hall-100x60", "campus-300x200", "rect-25x20")  # nothing behind their walls
PEERS = ("sim_006", "sim_002")
REAL = ("ipa-apartment", "aws-bookstore", "aws-hospital", "gdc-3ne")


def campus() -> Scenario:
    """300 x 200 m with eight 40 x 50 m blocks in two rows of four, the base station in the
    middle street: open ground round buildings (their walls hide nothing)."""
    blocks = tuple(
        ((x, y), (x + 40.0, y), (x + 40.0, y + 50.0), (x, y + 50.0))
        for x in (20.0, 95.0, 165.0, 240.0)
        for y in (30.0, 120.0)
    )
    return validate(
        Scenario(
            name="campus-300x200",
            boundary=((0.0, 0.0), (300.0, 0.0), (300.0, 200.0), (0.0, 200.0)),
            obstacles=blocks,
            base_stations=((150.0, 100.0),),
            robot=RobotSpec(0.25, 5.0),
            coverage=CoverageParams(),
        )
    )


def floor(name: str) -> Scenario:
    return campus() if name == "campus-300x200" else load_scenario(name)


def one(job: tuple[str, str]) -> tuple[tuple[str, str], dict[str, Any]]:
    name, mode = job
    scn = floor(name).with_overrides(**MODES[mode])
    t0 = time.perf_counter()
    m = dict(run_coverage(scn, dispatch=False).metrics)
    m["wall_s"] = time.perf_counter() - t0
    return job, m


def rows(names: list[str], done: dict[tuple[str, str], dict[str, Any]]) -> list[list[Any]]:
    out = []
    for name in names:
        base = done[(name, "off")]["physics_steps"]
        for mode in MODES:
            m = done[(name, mode)]
            out.append(
                [
                    name,
                    mode,
                    m["robots"],
                    f"{m['coverage_fraction']:.4f}",
                    "yes" if m["complete"] else "NO",
                    m["steps"],
                    m["physics_steps"],
                    m["second_chances_followed"],
                    f"{m['physics_steps'] / base:.2f}",
                    f"{m['wall_s']:.1f}",
                    f"{m['wall_s'] / done[(name, 'off')]['wall_s']:.2f}",
                ]
            )
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="no campus, no real map")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    a = ap.parse_args()
    names = [n for n in (*OPEN, *PEERS, *REAL) if not a.quick or (n not in REAL and n != "campus-300x200")]
    jobs = [(n, mode) for n in names for mode in MODES]
    done = dict(pool_map(one, jobs, a.jobs))
    header = ["floor", "second chances", "robots", "coverage", "complete", "cycles", "physics steps"]
    header += ["skipped"]
    header += ["physics / off", "wall s", "wall / off"]
    print(table(header, rows(names, done)))
    for mode in ("one a step", "at once, no memory", "at once"):
        f = [done[(n, mode)]["physics_steps"] / done[(n, "off")]["physics_steps"] for n in names]
        med = statistics.median(f)
        print(f"\n{mode}: physics steps {min(f):.2f}-{max(f):.2f} x those with none (median {med:.2f})")


if __name__ == "__main__":
    main()
