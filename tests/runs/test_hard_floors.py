"""Coverage that does not stop short: corridors narrower than r_v, a T-junction with a
room behind a door, acute spikes, furnished rooms with pillars near walls and corners."""

from __future__ import annotations

import itertools
import math
import os

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box

from swarmphys import run_coverage
from swarmphys.analysis.metrics import free_space
from tests.floors import builders as floors
from tests.runs.test_run import _assert_physical

R, RV = 0.1, 2.5  # the corridors of the hard-floors table


def _covered(scn, at_least: float = 0.99) -> dict:
    result = run_coverage(scn)
    m = result.metrics
    assert m["complete"], m["incomplete_reason"]
    assert m["connected"]
    assert m["coverage_fraction"] >= at_least, m["coverage_fraction"]
    _assert_physical(result)
    return m


@pytest.mark.parametrize("width", [0.6, 1.0, 1.5])
def test_corridor_narrower_than_rv_is_covered_by_about_a_single_file(width: float) -> None:
    """The hard-floors table: 40 long, base at one end; the old rules stopped after 1-2 robots."""
    scn = floors.corridor(width, 40.0, R, RV)
    assert free_space(scn).area == pytest.approx(40.0 * width)
    m = _covered(scn)
    single_file = math.ceil(40.0 / (0.97 * RV)) + 1  # a robot every 0.97 r_v, and the base: 18
    assert m["robots"] <= 1.3 * single_file


def test_t_junction_and_a_room_behind_a_three_diameter_door_are_covered() -> None:
    scn = floors.t_junction(width=1.0, door=6 * R, radius=R, visibility=RV)
    free = free_space(scn)
    # the floor is what it says: corridors 1.0 wide (< r_v), a side corridor off the middle,
    # and an 8 x 6 room reached only through a door 0.6 wide in a wall 0.2 thick
    assert free.area == pytest.approx(24.0 + 10.0 + 0.6 * 0.2 + 48.0)
    door = box(11.7, 11.0, 12.3, 11.2)
    assert free.intersection(door).area == pytest.approx(door.area)
    assert free.intersection(box(11.0, 11.0, 11.69, 11.2)).area == pytest.approx(0.0, abs=1e-9)
    _covered(scn)


def _tip_angles(poly: Polygon) -> list[float]:
    """Interior angles (deg) of a simple polygon at its convex vertices."""
    pts = list(poly.exterior.coords)[:-1]
    area2 = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1], strict=True))
    sign = 1.0 if area2 > 0 else -1.0
    out = []
    for k, (bx, by) in enumerate(pts):
        ax, ay = pts[k - 1]
        cx, cy = pts[(k + 1) % len(pts)]
        cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
        if cross * sign > 0:  # a convex vertex
            u, v = (ax - bx, ay - by), (cx - bx, cy - by)
            cos = (u[0] * v[0] + u[1] * v[1]) / (math.hypot(*u) * math.hypot(*v))
            out.append(math.degrees(math.acos(max(-1.0, min(1.0, cos)))))
    return out


def test_acute_spike_room_is_covered_into_its_tips() -> None:
    scn = floors.spike_room(8)  # 0.973 under rules that closed a side at the first wall
    tips = [a for a in _tip_angles(Polygon(scn.boundary)) if a < 89.0]
    assert len(tips) >= 1 and max(tips) < 30.0  # acute spikes only (the room corners are 90)
    _covered(scn, 0.995)


@settings(max_examples=int(os.environ.get("SWARMPHYS_EXAMPLES", "4")), deadline=None)
@given(
    w=st.floats(10, 20),
    h=st.floats(8, 16),
    pillars=st.lists(
        st.tuples(
            st.sampled_from(["corner", "wall"]),
            st.integers(0, 3),  # which corner / which wall
            st.floats(0.0, 1.0),  # where along the wall
            st.floats(0.5, 2.0),  # side
            st.one_of(st.just(0.0), st.floats(0.44, 1.76)),  # gap to the wall: closed or >= 1.1 diameters
            st.one_of(st.just(0.0), st.floats(0.44, 1.76)),  # (corners) gap to the other wall
        ),
        min_size=1,
        max_size=3,
    ),
    seed=st.integers(0, 1000),
)
def test_random_rooms_with_pillars_near_walls_and_corners_are_covered(w, h, pillars, seed) -> None:
    """Pockets between a pillar and a wall or a corner, entered through gaps a robot fits through
    (R = 0.2, r_v = 4). `benchmarks/hard_floors.py` runs 300 of them."""
    placed = []
    for where, k, t, s, g1, g2 in pillars:
        if where == "corner":
            cx = g1 + s / 2 if k in (0, 3) else w - g1 - s / 2
            cy = g2 + s / 2 if k in (0, 1) else h - g2 - s / 2
        elif k in (0, 2):  # south or north wall
            cx = s / 2 + t * (w - s)
            cy = g1 + s / 2 if k == 0 else h - g1 - s / 2
        else:  # east or west wall
            cx = g1 + s / 2 if k == 3 else w - g1 - s / 2
            cy = s / 2 + t * (h - s)
        placed.append((cx, cy, s))
    assume(floors.pillars_fit(w, h, placed, 0.44, (w / 2, h / 2)))
    scn = floors.furnished(w, h, placed, 0.2, 4.0, seed=seed)
    m = run_coverage(scn).metrics
    assert m["complete"], m["incomplete_reason"]
    assert m["connected"]
    # every gap is closed or lets a robot through, so everything is reachable: judged on it
    assert m["unreachable_area"] == pytest.approx(0.0, abs=0.05 * free_space(scn).area)
    assert m["coverage_reachable"] >= 0.99


def test_two_base_stations_take_second_chances_in_the_same_step_and_only_at_the_end() -> None:
    """A corridor 1.0 x 40 with a base at each end (the share protocol, the default): both files
    grow by second chances in the same steps, and a step never mixes them with first drives."""
    from dataclasses import replace

    from swarmphys.phases.coverage import CoveragePhase

    one = floors.corridor(1.0, 40.0, R, RV)
    scn = replace(one, base_stations=(one.base_stations[0], (39.5, 0.5)))
    sim = CoveragePhase(scn)
    kinds: list[set[bool]] = []
    paired = []  # steps in which both base stations drove a second chance
    round_ = sim.deployment.round

    def step(exps):
        kinds.append({bool(e.follow) for e in exps})
        if len(exps) == 2 and all(e.follow for e in exps):
            paired.append({e.path[0] for e in exps})
        return round_(exps)

    sim.deployment.round = step
    assert sim.run() == (True, "")
    assert all(len(k) == 1 for k in kinds)  # all first drives or all second chances
    assert paired and all(len(roots) == 2 for roots in paired)  # one per base station
    positions = [sim.episode.world.position(r) for r in sim.episode.robot_at.values()]
    xs = sorted(x for x, _ in positions)
    assert max(b - a for a, b in itertools.pairwise(xs)) < RV  # no gap in the file
    assert xs[0] < 1.0 and xs[-1] > 39.0
    assert len(positions) <= 1.3 * (math.ceil(40.0 / (0.97 * RV)) + 1)


def test_a_follower_cut_off_by_a_push_that_fell_short_drives_back_into_sight() -> None:
    """The first second chance in a corridor 0.6 wide ends where only the slot it left sees it.
    If the push that refills that slot falls short (here its movers do not move at all), the new
    robot would be cut off: it drives back along its way until it sees the network again. (One
    second chance a step, so that each is a `try_drive` of its own.)"""
    from swarmphys.phases.coverage import CoveragePhase

    sim = CoveragePhase(floors.corridor(0.6, 40.0, R, RV).with_overrides(second_chances_at_once=1))
    ctl = sim.controller
    try_, push = sim.deployment.try_drive, sim.deployment.push_paths
    placed = []

    def try_drive(exp):
        p = try_(exp)
        if p is not None and exp.follow and not placed:
            placed.append(p)
        return p

    def stuck_push(paths):
        if len(placed) != 1 or len(paths) != 1:
            return push(paths)
        placed.append(None)  # only this push falls short
        move_all, drive_round = ctl.move_all, ctl.drive_round
        ctl.move_all = lambda targets, **kw: dict.fromkeys(targets, False)
        ctl.drive_round = lambda rid, target: False
        try:
            return push(paths)
        finally:
            ctl.move_all, ctl.drive_round = move_all, drive_round

    sim.deployment.try_drive, sim.deployment.push_paths = try_drive, stuck_push
    while len(placed) < 2 and (exps := sim.planner.next_round()):
        sim.deployment.round(exps)
    assert len(placed) == 2, "no second chance was placed"
    p = placed[0]
    assert p.outcome.seen == (p.exp.path[-1],)  # only the slot it left saw it
    me = sim.episode.world.position(p.driver)
    others = [sim.episode.world.position(r) for s, r in sim.episode.robot_at.items() if r != p.driver]
    assert any(math.dist(me, q) < RV and sim.episode.world.line_of_sight(me, q) for q in others)
    assert p.slot in sim.planner.hop  # back in the network


def test_in_an_open_room_the_screen_skips_second_chances_and_changes_nothing_else() -> None:
    """rect-25x20 has no obstacle: no second chance places a robot there (each drives back), so
    skipping some must leave every robot where it was without the screen, and the run shorter
    by exactly the skipped drives: one deployment step each (one second chance a step)."""
    import numpy as np

    from swarmphys import load_scenario
    from swarmphys.phases.coverage import CoveragePhase

    runs = {}
    for screen in (True, False):
        # the screen alone: the walls followed before would close some of the same items
        scn = load_scenario(
            "rect-25x20", screen_second_chances=screen, second_chances_at_once=1, skip_followed_walls=False
        )
        sim = CoveragePhase(scn)
        followed = []
        try_ = sim.deployment.try_drive

        def drive(exp, try_=try_, followed=followed):
            if exp.follow:
                followed.append(exp.item)
            return try_(exp)

        sim.deployment.try_drive = drive
        assert sim.run() == (True, "")
        where = sorted(
            tuple(np.round(sim.episode.world.position(r), 6)) for r in sim.episode.robot_at.values()
        )
        runs[screen] = (followed, sim.planner.screened, sim.planner.cycle, where)
    (on, screened, cycles_on, where_on), (off, none, cycles_off, where_off) = runs[True], runs[False]
    assert none == 0 and screened >= 3
    assert where_on == where_off and len(where_on) == 25
    assert len(off) - len(on) == screened == cycles_off - cycles_on
    assert set(on) < set(off)  # the drives kept are drives of the run without the screen


@pytest.mark.parametrize("protocol", ["share", "closest"])
def test_a_base_station_without_second_chances_of_its_own_shares_the_others(protocol: str) -> None:
    """S_3 with bases at (1, 2) and (1, 10): under the share protocol a base left without a
    second chance of its own takes one nearer (in hops, by a breadth-first search of the
    network here) to the other base, whose driver and kept robots no other drive of the step
    involves (their pushes are settled afterwards, `detour`, `retract`); under the
    closest protocol (8.1.5) a base drives only its own."""
    from dataclasses import replace

    import networkx as nx

    from swarmphys import load_scenario
    from swarmphys.phases.coverage import CoveragePhase
    from swarmphys.scenario.spec import validate

    scn = load_scenario("s3", source_protocol=protocol)
    sim = CoveragePhase(validate(replace(scn, base_stations=((1.0, 2.0), (1.0, 10.0)))))
    shared = 0
    round_ = sim.deployment.round

    def step(exps):
        nonlocal shared
        if all(e.follow for e in exps):
            g, bases = sim.planner.graph(), sorted(sim.planner.bases)
            hops = {b: nx.single_source_shortest_path_length(g, b) for b in bases}
            for e in exps:
                d, root = e.path[-1], e.path[0]
                other = next(b for b in bases if b != root)
                shared += hops[other].get(d, math.inf) < hops[root][d]
            zones = [{e.path[-1], *e.keep} for e in exps]  # the robots each test drive involves
            assert all(a.isdisjoint(b) for a, b in itertools.combinations(zones, 2))
        return round_(exps)

    sim.deployment.round = step
    assert sim.run() == (True, "")
    assert (shared > 0) == (protocol == "share")
