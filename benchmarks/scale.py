"""How coverage scales with the swarm, and what parking robots as STATIC bodies buys.

Table 1 runs coverage on growing rectangular floors (R = 0.25, r_v = 5, one base station
in the middle; each robot covers about 20.4 area units) with the incremental planner and,
where it finishes in reasonable time, with the baseline planner (`incremental=False`,
everything recomputed every cycle).

Table 2 takes the final robot positions of some of those runs and times the physics step of
(a) our World (every robot a STATIC body, k of them DYNAMIC and moving, as during a push),
(b) a bare default `pymunk.Space()` where every robot is a DYNAMIC circle (no sleeping),
(c) the same bare space with sleeping enabled (sleep_time_threshold = 0.5), for reference.

    .venv/bin/python benchmarks/scale.py                 # all four floors (~4 min on 2 cores)
    .venv/bin/python benchmarks/scale.py --quick         # the two small floors only
    .venv/bin/python benchmarks/scale.py --sizes 50,3000 --baseline-max 300
"""

from __future__ import annotations

import argparse
import datetime as _dt
import functools
import gc
import math
import os
import platform
import statistics
import sys
import time
from dataclasses import dataclass

import pymunk

from swarmphys.bodies.disc import DiscRobot
from swarmphys.phases.run import run_coverage
from swarmphys.scenario.spec import CoverageParams, RobotSpec, Scenario, validate
from swarmphys.world.physics import World

RADIUS = 0.25
VISIBILITY = 5.0
AREA_PER_ROBOT = 20.4  # what one robot covers at R = 0.25, r_v = 5 (about)

# nominal robots -> (width, height)
FLOORS: dict[int, tuple[float, float]] = {
    50: (35.0, 30.0),
    300: (100.0, 60.0),
    3000: (300.0, 200.0),
    10000: (550.0, 370.0),
}
QUICK = (50, 300)


@dataclass(frozen=True)
class Floor:
    nominal: int
    width: float
    height: float

    @property
    def label(self) -> str:
        return f"{self.width:g}x{self.height:g}"

    def scenario(self) -> Scenario:
        w, h = self.width, self.height
        return validate(
            Scenario(
                name=f"scale-{self.label}",
                boundary=((0.0, 0.0), (w, 0.0), (w, h), (0.0, h)),
                base_stations=((w / 2, h / 2),),
                robot=RobotSpec(RADIUS, VISIBILITY),
                coverage=CoverageParams(max_robots=20000),
            )
        )


def parse_sizes(text: str) -> list[Floor]:
    """'50,300' (nominal robot counts of FLOORS) or 'WxH' tokens, comma separated."""
    out = []
    for tok in (t.strip() for t in text.split(",") if t.strip()):
        if "x" in tok.lower():
            w, h = (float(v) for v in tok.lower().split("x"))
            out.append(Floor(round(w * h / AREA_PER_ROBOT), w, h))
        else:
            n = int(tok)
            if n not in FLOORS:
                raise SystemExit(f"--sizes: unknown size {n}; choose from {sorted(FLOORS)} or give WxH")
            out.append(Floor(n, *FLOORS[n]))
    return out


def log(msg: str, end: str = "\n") -> None:
    print(msg, end=end, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------- table 1


def run_floor(floor: Floor, incremental: bool):
    mode = "incremental" if incremental else "baseline"
    log(f"[scale] {floor.label} (~{floor.nominal} robots) {mode} ... ", end="")
    t0 = time.perf_counter()
    res = run_coverage(floor.scenario(), incremental=incremental)
    m = res.metrics
    log(f"{m['robots']} robots, {m['steps']} cycles, {time.perf_counter() - t0:.1f} s")
    return res


def per_robot_ms(m: dict, key: str) -> float:
    return 1000.0 * m[key] / max(1, m["robots"])


SCALE_HEAD = (
    "| floor | planner | robots | cycles | physics steps | wall s | planner ms/robot | "
    "physics ms/robot | sensing ms/robot | coverage | ratio | complete | baseline/incr planner |"
)


def scale_row(floor: Floor, mode: str, m: dict, speedup: str = "") -> str:
    return (
        f"| {floor.label} | {mode} | {m['robots']} | {m['steps']} | {m['physics_steps']} | "
        f"{m['wall_time_s']:.2f} | {per_robot_ms(m, 'planner_time_s'):.3f} | "
        f"{per_robot_ms(m, 'physics_time_s'):.3f} | {per_robot_ms(m, 'sensing_time_s'):.3f} | "
        f"{m['coverage_fraction']:.4f} | {m['ratio']:.3f} | {'yes' if m['complete'] else 'NO'} | "
        f"{speedup} |"
    )


# --------------------------------------------------------------------------- table 2


@dataclass(frozen=True)
class PhysicsSetup:
    positions: list[tuple[float, float]]
    walls: list[tuple[tuple[float, float], tuple[float, float]]]
    movers: list[int]  # indices into positions
    velocity: tuple[float, float]


def movers_near(positions: list[tuple[float, float]], centre: tuple[float, float], k: int) -> list[int]:
    """The k robots nearest the base station: where pushes start and robots are driven most."""
    order = sorted(range(len(positions)), key=lambda i: math.dist(positions[i], centre))
    return sorted(order[:k])


def build_ours(s: PhysicsSetup) -> tuple[World, callable]:
    world = World(s.walls, RADIUS)
    disc = DiscRobot(RADIUS)
    for i, p in enumerate(s.positions):
        world.add_robot(i, *disc.build(p, 0.0))
    for i in s.movers:
        world.set_driven(i, True)
        world.set_velocity(i, *s.velocity)
    return world, world.step


def build_bare(s: PhysicsSetup, sleeping: bool) -> tuple[pymunk.Space, callable]:
    space = pymunk.Space()  # default settings: iterations 10, slop 0.1, no gravity, no damping
    if sleeping:
        space.sleep_time_threshold = 0.5
    segs = [pymunk.Segment(space.static_body, a, b, 0.0) for a, b in s.walls]
    space.add(*segs)
    bodies = []
    for p in s.positions:
        body = pymunk.Body()
        body.position = p
        shape = pymunk.Circle(body, RADIUS)
        shape.mass = 1.0
        space.add(body, shape)
        bodies.append(body)
    for i in s.movers:
        bodies[i].velocity = s.velocity
    dt = 1.0 / 30.0
    return space, (lambda: space.step(dt))


def time_steps(build, steps: int, warmup: int, repeats: int) -> tuple[float, object]:
    """Median ms per step over `repeats` fresh builds; warm-up steps (untimed) first."""
    samples, last = [], None
    for _ in range(repeats):
        obj, step = build()
        for _ in range(warmup):
            step()
        gc.collect()
        t0 = time.perf_counter()
        for _ in range(steps):
            step()
        samples.append(1000.0 * (time.perf_counter() - t0) / steps)
        last = obj
    return statistics.median(samples), last


PHYS_HEAD = (
    "| floor | robots | moving k | ours ms/step | bare ms/step | bare/ours | "
    "bare+sleep ms/step | bare+sleep/ours | awake at end (sleep) | touches (ours) |"
)


def physics_rows(floor: Floor, result, ks: list[int], steps: int, warmup: int, repeats: int) -> list[str]:
    scn = result.scenario
    positions = [tuple(p) for p in result.positions().tolist()]
    centre = scn.base_stations[0]
    speed = DiscRobot(RADIUS).max_speed(1.0 / 30.0)  # the controller's driving speed
    a = 0.3  # a heading not aligned with the floor's axes
    rows = []
    for k in ks:
        setup = PhysicsSetup(
            positions,
            scn.walls(),
            movers_near(positions, centre, min(k, len(positions))),
            (speed * math.cos(a), speed * math.sin(a)),
        )
        log(f"[scale] physics {floor.label}: {len(positions)} robots, k={k} ... ", end="")
        ours, world = time_steps(functools.partial(build_ours, setup), steps, warmup, repeats)
        touches = len(world.drain_touches())  # contacts begun during warm-up and timed steps
        bare, _ = time_steps(functools.partial(build_bare, setup, False), steps, warmup, repeats)
        sleep, space = time_steps(functools.partial(build_bare, setup, True), steps, warmup, repeats)
        awake = sum(1 for b in space.bodies if not b.is_sleeping)
        log(f"ours {ours:.3f} ms, bare {bare:.3f} ms, bare+sleep {sleep:.3f} ms")
        rows.append(
            f"| {floor.label} | {len(positions)} | {k} | {ours:.4f} | {bare:.4f} | {bare / ours:.1f}x | "
            f"{sleep:.4f} | {sleep / ours:.1f}x | {awake} | {touches} |"
        )
    return rows


# --------------------------------------------------------------------------- main


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--sizes",
        default=None,
        help=f"comma-separated floors: nominal robot counts {sorted(FLOORS)} or WxH (default: all)",
    )
    ap.add_argument("--quick", action="store_true", help=f"only the floors {list(QUICK)}")
    ap.add_argument(
        "--baseline-max",
        type=int,
        default=3000,
        metavar="N",
        help="run the baseline planner only on floors of at most N nominal robots (default 3000)",
    )
    ap.add_argument(
        "--physics",
        default="3000,10000",
        help="nominal sizes whose final positions feed the physics table (default 3000,10000; "
        "the largest floor run when none of them is)",
    )
    ap.add_argument("--k", default="20,60", help="moving robots in the physics table (default 20,60)")
    ap.add_argument("--steps", type=int, default=100, help="timed physics steps (default 100)")
    ap.add_argument("--warmup", type=int, default=20, help="untimed steps before timing (default 20)")
    ap.add_argument("--repeats", type=int, default=3, help="repeats, median reported (default 3)")
    a = ap.parse_args()

    t_all = time.perf_counter()
    if a.sizes:
        floors = parse_sizes(a.sizes)
    else:
        floors = [Floor(n, *FLOORS[n]) for n in (QUICK if a.quick else FLOORS)]
    ks = [int(x) for x in a.k.split(",") if x.strip()]

    print(
        f"Machine: {os.cpu_count()} cores ({platform.machine()}, {platform.system()}), "
        f"Python {platform.python_version()}, pymunk {pymunk.version} "
        f"(Chipmunk {pymunk.chipmunk_version[:5]}); "
        f"{_dt.date.today().isoformat()}"
    )
    print()
    print(
        f"Coverage on rectangular floors, R = {RADIUS:g}, r_v = {VISIBILITY:g}, "
        "one base station in the centre; "
        f"baseline (`incremental=False`) only up to {a.baseline_max} nominal robots."
    )
    print()
    print(SCALE_HEAD)
    print("|" + "---|" * SCALE_HEAD.count(" | ") + "---|")
    results = {}
    for floor in floors:
        inc = run_floor(floor, True)
        results[floor] = inc
        print(scale_row(floor, "incremental", inc.metrics), flush=True)
        if floor.nominal <= a.baseline_max:
            base = run_floor(floor, False)
            mi, mb = inc.metrics, base.metrics
            pi, pb = per_robot_ms(mi, "planner_time_s"), per_robot_ms(mb, "planner_time_s")
            print(scale_row(floor, "baseline", mb, f"{pb / pi:.1f}x" if pi > 0 else "n/a"), flush=True)

    wanted = {int(x) for x in a.physics.split(",") if x.strip()}
    phys_floors = [f for f in floors if f.nominal in wanted] or [max(floors, key=lambda f: f.nominal)]
    print()
    print(
        f"Physics step with the final positions of the incremental runs: {a.steps} timed steps "
        f"after {a.warmup} untimed, median of {a.repeats} fresh builds; k robots nearest the base "
        f"moving at the driving speed (0.8 R per step)."
    )
    print()
    print(PHYS_HEAD)
    print("|" + "---|" * PHYS_HEAD.count(" | ") + "---|")
    for floor in phys_floors:
        for row in physics_rows(floor, results[floor], ks, a.steps, a.warmup, a.repeats):
            print(row, flush=True)
    print()
    print(f"Total time: {time.perf_counter() - t_all:.0f} s")


if __name__ == "__main__":
    main()
