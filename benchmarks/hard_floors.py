"""Coverage where a probe that hits a wall is not the end of the floor: corridors
narrower than r_v, a T-junction with a room behind a door, a small office, and three random
families (furnished rooms with pillars near walls and corners, rooms with acute spikes, and the
pillared rooms of tests/runs/test_run.py's property test). Prints Markdown tables.

    .venv/bin/python benchmarks/hard_floors.py                  # everything, 300 cases a family
    .venv/bin/python benchmarks/hard_floors.py --cases 50 --only furnished,spikes
    .venv/bin/python benchmarks/hard_floors.py --rules swarmphys --only corridors,named
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from swarmphys import run_coverage
from swarmphys.scenario.spec import CoverageParams, RobotSpec, Scenario, validate

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # the tests/ package, run as a script
from tests.floors import builders as floors

WIDTHS = (0.6, 1.0, 1.5, 1.8, 2.0)
MAX_ROBOTS, MAX_CYCLES = 1500, 6000  # a run that would go on for hours ends incomplete instead
FAMILIES = ("furnished", "spikes", "pillars")
SECTIONS = ("corridors", "named", *FAMILIES)


def pillared_room(seed: int, **coverage: object) -> Scenario:
    """The distribution of tests/runs/test_run.py::test_random_rooms_with_pillars_are_covered, drawn
    with numpy: a 12-30 x 10-24 room, up to four square pillars 0.5-2.5 wide (kept off the base)."""
    rng = np.random.default_rng([seed, 803])
    w, h = rng.uniform(12, 30), rng.uniform(10, 24)
    base = (w / 2, h / 2)
    obstacles = []
    for _ in range(int(rng.integers(0, 5))):
        fx, fy, size = rng.uniform(0.15, 0.85), rng.uniform(0.15, 0.85), rng.uniform(0.5, 2.5)
        x, y = fx * w, fy * h
        if abs(x - base[0]) < size + 1.0 and abs(y - base[1]) < size + 1.0:
            continue
        s = size / 2
        obstacles.append(((x - s, y - s), (x + s, y - s), (x + s, y + s), (x - s, y + s)))
    cov = CoverageParams(seed=int(rng.integers(0, 1000)), **coverage)  # type: ignore[arg-type]
    return validate(
        Scenario(
            name=f"pillared-{seed}",
            boundary=((0, 0), (w, 0), (w, h), (0, h)),
            base_stations=(base,),
            robot=RobotSpec(0.1, 2.5),
            obstacles=tuple(obstacles),
            coverage=cov,
        )
    )


BUILDERS: dict[str, Callable[..., Scenario]] = {
    "furnished": floors.furnished_room,
    "spikes": floors.spike_room,
    "pillars": pillared_room,
}


def named(rules: str) -> list[Scenario]:
    return [floors.t_junction(rules=rules), floors.office(rules=rules)]


def one(job: tuple[str, object, str]) -> dict:
    kind, arg, rules = job
    if kind == "corridor":
        scn = floors.corridor(float(arg), rules=rules)  # type: ignore[arg-type]
    elif kind == "named":
        scn = named(rules)[int(arg)]  # type: ignore[call-overload]
    else:
        scn = BUILDERS[kind](int(arg), rules=rules)  # type: ignore[call-overload]
    m = run_coverage(scn.with_overrides(max_robots=MAX_ROBOTS), max_cycles=MAX_CYCLES).metrics
    return {"kind": kind, "arg": arg, "rules": rules, "name": scn.name, **m}


def ok(r: dict) -> bool:
    """Complete, and at least 99 % of what robots of this size could see at all is seen."""
    return bool(r["complete"]) and r["coverage_reachable"] >= 0.99


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", type=int, default=300, help="cases per random family (default 300)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rules", choices=("both", "swarmphys", "thesis"), default="both")
    ap.add_argument("--only", default=",".join(SECTIONS), help=f"comma list of {', '.join(SECTIONS)}")
    ap.add_argument("--failures", action="store_true", help="list every failing case of the families")
    a = ap.parse_args()
    only = [s.strip() for s in a.only.split(",") if s.strip()]
    bad = set(only) - set(SECTIONS)
    if bad:
        raise SystemExit(f"--only: unknown section(s) {sorted(bad)}; choose from {', '.join(SECTIONS)}")
    rules = ("swarmphys", "thesis") if a.rules == "both" else (a.rules,)
    jobs: list[tuple[str, object, str]] = []
    if "corridors" in only:
        jobs += [("corridor", w, r) for r in rules for w in WIDTHS]
    if "named" in only:
        jobs += [("named", k, r) for r in rules for k in range(2)]
    fam = [f for f in FAMILIES if f in only]
    jobs += [(f, s, r) for f in fam for r in rules for s in range(a.cases)]
    results: list[dict] = []
    with ProcessPoolExecutor(a.jobs) as ex:
        for k, r in enumerate(ex.map(one, jobs, chunksize=4)):
            results.append(r)
            if k % 25 == 0:
                log(f"[hard_floors] {k + 1}/{len(jobs)}")
    single = [r for r in results if r["kind"] in ("corridor", "named")]
    if single:
        print("| floor | rules | robots | single file | area bound | ratio | coverage | complete | wall s |")
        print("|---|---|---|---|---|---|---|---|---|")
        for r in single:
            need = floors.single_file_robots(40.0, 2.5) if r["kind"] == "corridor" else ""
            print(
                f"| {r['name']} | {r['rules']} | {r['robots']} | {need} | {r['bound_area']} | "
                f"{r['ratio']:.3f} | {r['coverage_fraction']:.4f} | {'yes' if r['complete'] else 'NO'} | "
                f"{r['wall_time_s']:.2f} |"
            )
        print()
    if fam:
        print(
            "| family | rules | cases | failing (coverage_reachable < 0.99 or incomplete) | "
            "worst coverage_reachable | median ratio | worst case |"
        )
        print("|---|---|---|---|---|---|---|")
        for f in fam:
            for ru in rules:
                rs = [r for r in results if r["kind"] == f and r["rules"] == ru]
                fails = [r for r in rs if not ok(r)]
                worst = min(rs, key=lambda r: r["coverage_reachable"])
                print(
                    f"| {f} | {ru} | {len(rs)} | {len(fails)} | "
                    f"{worst['coverage_reachable']:.4f} | "
                    f"{float(np.median([r['ratio'] for r in rs])):.3f} | {worst['name']} |"
                )
        if a.failures:
            print()
            for r in results:
                if r["kind"] in FAMILIES and not ok(r):
                    print(
                        f"- {r['name']} ({r['rules']}): coverage {r['coverage_fraction']:.4f}, "
                        f"of the reachable {r['coverage_reachable']:.4f}, complete {r['complete']}, "
                        f"robots {r['robots']}"
                    )


if __name__ == "__main__":
    main()
