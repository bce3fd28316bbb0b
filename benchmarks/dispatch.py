"""Dispatch benchmark (thesis chapter 10): groups of 2 to 6 robots round a fire in the room of
Fig. 10.1 and beside the pillar of Fig. 10.5, and localisation error against sensor noise.

    .venv/bin/python benchmarks/dispatch.py            # both tables, about a minute on 2 cores
    .venv/bin/python benchmarks/dispatch.py --groups   # only the group-size table
    .venv/bin/python benchmarks/dispatch.py --noise --seeds 10
    .venv/bin/python benchmarks/dispatch.py --arena    # only the pillared arena, about a minute
    .venv/bin/python benchmarks/dispatch.py --arena --seed 3   # on the network of coverage seed 3

Table 1 runs the bundled scenarios `event-25x20` and `event-pillar` with [dispatch] max_robots
= M, under both coverage rule sets, with routing (ours) and, for the pillar, without it (the
thesis: straight at the targets). Table 2 runs `event-25x20` (M = 6) over seeds 1..N for each
bearing / intensity noise level and reports how far the localised poses are from the truth.
Table 3 (--arena) imports the pillared arena of tests/floors/maps.py (a 5 x 5 m occupancy map,
nine round pillars 0.3 m across with gaps of 0.5 m; R = 0.105, r_v = 1) and runs one fire at
each of its ten positions between the pillars, a group of up to six.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from swarmphys import import_map, load_scenario, run_coverage
from swarmphys.scenario.spec import EventSpec, Scenario

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # the tests/ package, run as a script
from tests.floors.maps import ARENA_EVENTS, pillared_arena

THESIS_LINKS = {3: 7, 5: 5, 6: 1}  # Figs. 10.2-10.4: links left for a triangle, pentagon, hexagon


def _with(scn: Scenario, rules: str, **dispatch: object) -> Scenario:
    return replace(
        scn, coverage=replace(scn.coverage, rules=rules), dispatch=replace(scn.dispatch, **dispatch)
    )


def groups() -> str:
    lines = [
        "| scenario | rules | routing | M | group | cars reached | wall touches | robot touches "
        "| targets moved | cars routed | links left | thesis | connected | time s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in ("event-25x20", "event-pillar"):
        base = load_scenario(name)
        for rules in ("swarmphys", "thesis"):
            for route in (True, False) if name == "event-pillar" else (True,):
                for m in range(2, 7):
                    (e,) = run_coverage(_with(base, rules, max_robots=m, route=route)).dispatch["events"]
                    cars, how = len(e["reached"]), "yes" if route else "no (thesis)"
                    lines.append(
                        f"| {name} | {rules} | {how} | {m} | {len(e['robots'])} "
                        f"| {sum(e['reached'].values())}/{cars} | {sum(e['wall_touches'].values())} "
                        f"| {sum(e['robot_touches'].values())} | {len(e['targets_moved'])} "
                        f"| {sum(1 for r in e['routes'].values() if r)} | {e['links_left']} "
                        f"| {THESIS_LINKS.get(len(e['robots']), '')} | {'yes' if e['connected'] else 'no'} "
                        f"| {e['time_s']:.1f} |"
                    )
    return "\n".join(lines)


def noise(seeds: int) -> str:
    base = load_scenario("event-25x20")
    lines = [
        "| bearing noise (deg) | intensity noise | mean position error | max position error "
        "| mean heading error (deg) | max heading error (deg) |",
        "|---|---|---|---|---|---|",
    ]
    for b in (0.0, 1.0, 3.0):
        for f in (0.0, 0.01, 0.05):
            pos, head = [], []
            for seed in range(1, seeds + 1):
                # one control step is enough: the error is measured before the cars drive
                scn = _with(
                    base, "swarmphys", bearing_noise=math.radians(b), intensity_noise=f, time_limit=1 / 30
                )
                scn = replace(scn, coverage=replace(scn.coverage, seed=seed))
                (e,) = run_coverage(scn).dispatch["events"]
                for rid, (dp, dh) in e["localisation_errors"].items():
                    if rid != str(e["leader"]):  # the leader is the frame: no error by definition
                        pos.append(dp)
                        head.append(math.degrees(dh))
            lines.append(
                f"| {b:g} | {100 * f:g} % | {np.mean(pos):.3g} | {np.max(pos):.3g} | {np.mean(head):.3g} "
                f"| {np.max(head):.3g} |"
            )
    return "\n".join(lines)


ARENA_FIRE = {"lam": 2.0, "threshold": 0.1}  # support radius 1.05 m: about six robots sense it


def arena(seed: int = 1) -> str:
    """Table 3: every car of each of the arena's ten fires, reached or not, and why not, on the
    network coverage seed `seed` leaves."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        made = import_map(pillared_arena(Path(tmp)), radius=0.105, visibility=1.0)
    base = made.scenario
    base = replace(base, coverage=replace(base.coverage, seed=seed))
    lines = [
        f"(pillar vertices: {', '.join(str(len(o)) for o in base.obstacles)})",
        "",
        "| fire | group | cars reached | wall touches | targets moved | cars routed | straight (no route) "
        "| traded on the way | made room | left over (m) | why not reached |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    total = reached = 0
    for at in ARENA_EVENTS:
        scn = base.with_overrides(events=[EventSpec(at, **ARENA_FIRE)])  # validated: a fire on the floor
        (e,) = run_coverage(scn).dispatch["events"]
        cars = len(e["reached"])
        ok = sum(e["reached"].values())
        total, reached = total + cars, reached + ok
        short = [f"{d:.2f}" for r, d in e.get("final_distance", {}).items() if not e["reached"][r]]
        why = "; ".join(f"{r}: {w}" for r, w in e.get("unreached", {}).items())
        if e["status"] != "dispatched":
            why = f"{e['status']} {why}".strip()
        lines.append(
            f"| ({at[0]:g}, {at[1]:g}) | {len(e['robots'])} | {ok}/{cars} "
            f"| {sum(e.get('wall_touches', {}).values())} | {len(e.get('targets_moved', {}))} "
            f"| {sum(1 for r in e.get('routes', {}).values() if r)} | {len(e.get('direct', []))} "
            f"| {len(e.get('traded', []))} | {len(e.get('made_room', []))} | {', '.join(short)} | {why} |"
        )
    lines.append(f"| all | | **{reached}/{total}** | | | | | | | | |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--groups", action="store_true", help="only the group-size table")
    ap.add_argument("--noise", action="store_true", help="only the noise table")
    ap.add_argument("--arena", action="store_true", help="only the pillared arena's table")
    ap.add_argument("--seeds", type=int, default=10, help="seeds per noise level (default 10)")
    ap.add_argument("--seed", type=int, default=1, help="the arena's coverage seed (default 1)")
    a = ap.parse_args()
    if a.arena:
        print(arena(a.seed))
        return 0
    both = not (a.groups or a.noise)
    t0 = time.perf_counter()
    if a.groups or both:
        print(groups())
        print()
    if a.noise or both:
        print(noise(a.seeds))
    print(f"\n({time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
