"""Tests of placement rules, the controller's goals, the push along a path, and the planner's
termination and frame independence."""

from __future__ import annotations

import math

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.algorithms.coverage import CoveragePlanner, EdgeItem, GapItem, Outcome
from swarmphys.algorithms.placement import (
    CORNER_ANGLE,
    ApexDrive,
    BisectorDrive,
    RayDrive,
    RaysMeet,
    edge_drive_swarmphys,
    edge_drive_thesis,
)
from swarmphys.algorithms.rips import fence_sides, uncovered_sides
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.phases.coverage import CoveragePhase
from swarmphys.scenario.spec import CoverageParams, RobotSpec, Scenario
from swarmphys.world.physics import World

R = 0.1
R_V = 5.0
MARGIN = 0.97


def bearings(pos, r, heading=None):
    """{i: {j: bearing of j in i's frame}} for every pair closer than r."""
    heading = heading or {}
    out = {i: {} for i in pos}
    for i, (xi, yi) in pos.items():
        for j, (xj, yj) in pos.items():
            if i != j and math.hypot(xj - xi, yj - yi) < r:
                out[i][j] = math.atan2(yj - yi, xj - xi) - heading.get(i, 0.0)
    return out


def controller(visibility: float = R_V) -> Controller:
    return Controller(World([], R), DiscRobot(R), visibility, margin=MARGIN)


def cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def ang_diff(a: float, b: float) -> float:
    """a - b wrapped to [-pi, pi)."""
    return (a - b + math.pi) % (2 * math.pi) - math.pi


HEADS = {1: 0.8, 2: -2.2, 3: 2.9}


# -- thesis rule: 60 degrees off an isolated edge ------------------------------------------------


@pytest.mark.parametrize("side", [1, -1])
@pytest.mark.parametrize("d", [1.0, 3.0, 4.5])
@pytest.mark.parametrize("heads", [{}, HEADS], ids=["aligned", "rotated"])
def test_thesis_isolated_edge_gives_equilateral_apex(side, d, heads):
    pos = {1: (1.0, 2.0), 2: (1.0 + d * math.cos(0.4), 2.0 + d * math.sin(0.4))}
    b = bearings(pos, R_V, heads)
    drive = edge_drive_thesis(b, 1, 2, side)
    assert isinstance(drive, RaysMeet)
    assert (drive.i, drive.j) == (1, 2)
    assert ang_diff(drive.bearing_i, b[1][2]) == pytest.approx(side * math.pi / 3)
    assert ang_diff(drive.bearing_j, b[2][1]) == pytest.approx(-side * math.pi / 3)
    g = controller().goal(drive, pos, {k: heads.get(k, 0.0) for k in pos})
    assert math.dist(g, pos[1]) == pytest.approx(d)
    assert math.dist(g, pos[2]) == pytest.approx(d)
    assert math.copysign(1, cross(pos[1], pos[2], g)) == side


# -- a neighbouring fence edge at 90 degrees: bisect ---------------------------------------------

D = 4.0  # D < R_V < D * sqrt 2: the two legs are edges, the far ends do not see each other
CORNERS = [
    # (positions, side, vertex of the wedge, edge end, other end)
    pytest.param({1: (0.0, 0.0), 2: (D, 0.0), 3: (0.0, D)}, 1, 1, 2, 3, id="wedge-at-i"),
    pytest.param({1: (0.0, 0.0), 2: (D, 0.0), 3: (D, D)}, 1, 2, 1, 3, id="wedge-at-j"),
    pytest.param({1: (0.0, 0.0), 2: (D, 0.0), 3: (0.0, -D)}, -1, 1, 2, 3, id="wedge-at-i-right"),
]


@pytest.mark.parametrize("pos, side, v, e, k", CORNERS)
@pytest.mark.parametrize("heads", [{}, HEADS], ids=["aligned", "rotated"])
def test_thesis_rule_halves_a_right_angle(pos, side, v, e, k, heads):
    b = bearings(pos, R_V, heads)
    assert k not in b[e]
    drive = edge_drive_thesis(b, 1, 2, side)
    assert isinstance(drive, RaysMeet)
    off_i = ang_diff(drive.bearing_i, b[1][2])
    off_j = ang_diff(drive.bearing_j, b[2][1])
    # theta_jk / 2 = 45 deg at the wedge's vertex, the default 60 deg at the other end.
    expect_i = math.pi / 4 if v == 1 else math.pi / 3
    expect_j = math.pi / 4 if v == 2 else math.pi / 3
    assert off_i == pytest.approx(side * expect_i)
    assert off_j == pytest.approx(-side * expect_j)


@pytest.mark.parametrize("pos, side, v, e, k", CORNERS)
@pytest.mark.parametrize("heads", [{}, HEADS], ids=["aligned", "rotated"])
def test_swarmphys_rule_bisects_a_right_angle(pos, side, v, e, k, heads):
    b = bearings(pos, R_V, heads)
    drive = edge_drive_swarmphys(b, 1, 2, side)
    assert isinstance(drive, BisectorDrive)
    assert (drive.i, drive.j, drive.k) == (v, e, k)
    ctl = controller()
    g = ctl.goal(drive, pos, {n: heads.get(n, 0.0) for n in pos})
    # On the bisector of e-v-k ...
    pv, pe, pk = pos[v], pos[e], pos[k]
    a_g = math.atan2(g[1] - pv[1], g[0] - pv[0])
    a_e = math.atan2(pe[1] - pv[1], pe[0] - pv[0])
    a_k = math.atan2(pk[1] - pv[1], pk[0] - pv[0])
    assert abs(ang_diff(a_g, a_e)) == pytest.approx(math.pi / 4)
    assert abs(ang_diff(a_g, a_k)) == pytest.approx(math.pi / 4)
    # ... inside the wedge (not on the reflex side) ...
    assert cross(pv, pe, g) * cross(pv, pe, pk) > 0
    # ... within reach of all three, and as far out as the links allow.
    dists = [math.dist(g, pos[n]) for n in (v, e, k)]
    assert max(dists) <= ctl.reach + 1e-9
    assert max(dists) == pytest.approx(MARGIN * R_V)


@pytest.mark.parametrize("wedge_deg, bisect", [(110.0, True), (119.0, True), (121.0, False), (150.0, False)])
def test_swarmphys_bisects_only_wedges_below_120_degrees(wedge_deg, bisect):
    w = math.radians(wedge_deg)
    pos = {1: (0.0, 0.0), 2: (3.0, 0.0), 3: (3.0 * math.cos(w), 3.0 * math.sin(w))}
    b = bearings(pos, 4.0)
    assert 3 not in b[2]
    drive = edge_drive_swarmphys(b, 1, 2, 1)
    assert isinstance(drive, BisectorDrive if bisect else ApexDrive)
    assert pytest.approx(math.radians(120.0)) == CORNER_ANGLE


# -- swarmphys apex: at the edge of visibility ---------------------------------------------------


@pytest.mark.parametrize("side", [1, -1])
@pytest.mark.parametrize("d", [0.5, 2.0, 4.5])
@pytest.mark.parametrize("heads", [{}, HEADS], ids=["aligned", "rotated"])
def test_swarmphys_isolated_edge_apex_is_at_margin_times_range(side, d, heads):
    pos = {1: (-1.0, 0.5), 2: (-1.0 + d * math.cos(2.0), 0.5 + d * math.sin(2.0))}
    b = bearings(pos, R_V, heads)
    drive = edge_drive_swarmphys(b, 1, 2, side)
    assert drive == ApexDrive(1, 2, side)
    ctl = controller()
    g = ctl.goal(drive, pos, {k: heads.get(k, 0.0) for k in pos})
    assert math.dist(g, pos[1]) == pytest.approx(MARGIN * R_V)
    assert math.dist(g, pos[2]) == pytest.approx(MARGIN * R_V)
    assert math.copysign(1, cross(pos[1], pos[2], g)) == side


def test_ray_drive_goal_follows_the_robot_frame():
    ctl = controller()
    pos = {1: (2.0, 3.0)}
    for heading in (0.0, 1.0, -2.5):
        g = ctl.goal(RayDrive(1, math.pi / 2 - heading), pos, {1: heading})
        assert g == pytest.approx((2.0, 3.0 + MARGIN * R_V))


def test_goals_do_not_depend_on_headings():
    pos = {1: (0.0, 0.0), 2: (D, 0.0), 3: (0.0, D)}
    ctl = controller()
    heads = [{}, HEADS, {1: -3.0, 2: 0.1, 3: 5.0}]
    for rule in (edge_drive_thesis, edge_drive_swarmphys):
        for i, j, side in [(1, 2, 1), (1, 2, -1), (1, 3, 1), (1, 3, -1)]:
            goals = []
            for h in heads:
                drive = rule(bearings(pos, R_V, h), i, j, side)
                goals.append(ctl.goal(drive, pos, {n: h.get(n, 0.0) for n in pos}))
            for g in goals[1:]:
                assert g == pytest.approx(goals[0], abs=1e-9)


# -- simulation ------------------------------------------------------------------------------


def room(a: float, b: float, rules: str = "swarmphys", radius: float = 0.15, r_v: float = 2.0) -> Scenario:
    return Scenario(
        name="t",
        boundary=((0.0, 0.0), (a, 0.0), (a, b), (0.0, b)),
        base_stations=((a / 2, b / 2),),
        robot=RobotSpec(radius, r_v),
        coverage=CoverageParams(rules=rules),
    )


@pytest.mark.parametrize("rules", ["swarmphys", "thesis"])
def test_push_moves_every_robot_on_the_path_one_slot(rules):
    scn = room(10.0, 6.0, rules)
    radius = scn.robot.radius
    sim = CoveragePhase(scn)
    checked = 0
    for _ in range(200):
        exp = sim.planner.next_expansion()
        if exp is None:
            break
        path = exp.path
        before = dict(sim.episode.robot_at)
        pos_before = dict(sim.episode.slot_pos)
        accepted = sim.deployment.cycle(exp)
        if not accepted:
            assert sim.episode.robot_at == before  # a rejected drive changes no slot
            continue
        new = set(sim.episode.robot_at) - set(before)
        assert len(new) == 1
        (new_slot,) = new
        if path[-1] in sim.episode.bases:  # a fresh robot drove out of the base station
            assert sim.episode.robot_at[path[-1]] == before[path[-1]]
            assert sim.episode.robot_at[new_slot] not in before.values()
        else:
            assert sim.episode.robot_at[new_slot] == before[path[-1]]  # the driver took the new slot
        if len(path) < 3:
            continue
        checked += 1
        base = path[0]
        assert base in sim.episode.bases
        assert sim.episode.robot_at[base] == before[base]  # the base robot stays
        assert sim.episode.robot_at[path[1]] not in before.values()  # a new robot left the base
        assert sim.episode.robot_at[path[1]] not in sim.episode.base_robots
        for k in range(2, len(path)):
            assert sim.episode.robot_at[path[k]] == before[path[k - 1]]
        for k in range(1, len(path)):
            rid = sim.episode.robot_at[path[k]]
            assert sim.episode.slot_of[rid] == path[k]
            assert math.dist(sim.episode.world.position(rid), pos_before[path[k]]) <= 0.05 * radius
        # Slot <-> robot maps stay a bijection.
        assert len(set(sim.episode.robot_at.values())) == len(sim.episode.robot_at)
        assert all(sim.episode.slot_of[r] == s for s, r in sim.episode.robot_at.items())
    assert checked >= 1, "no accepted push along a path of >= 3 slots occurred"


@pytest.mark.parametrize(
    "rules, size", [("swarmphys", (6.0, 4.0)), ("thesis", (6.0, 4.0)), ("swarmphys", (10.0, 6.0))]
)
def test_coverage_terminates_and_never_repeats_an_item(rules, size):
    sim = CoveragePhase(room(*size, rules))
    planner = sim.planner
    tried = []
    for _ in range(500):
        exp = planner.next_expansion()
        if exp is None:
            break
        assert isinstance(exp.item, (EdgeItem, GapItem))
        assert exp.item not in planner.closed
        # The path is a shortest path from a base station to the driver.
        path = exp.path
        assert path[0] in planner.bases
        assert len(path) - 1 == planner.hop[path[-1]]
        assert all(path[k + 1] in planner.b[path[k]] for k in range(len(path) - 1))
        tried.append((exp.item, path[-1], exp.follow))
        sim.deployment.cycle(exp)
    else:
        pytest.fail("coverage did not terminate within 500 cycles")
    assert len(tried) > 0
    # An item is tried at most three times (CoveragePlanner.reject): a fence side whose first
    # driver had no room is retried once from its other end, and (swarmphys) an item a wall
    # stopped gets one second chance following the wall; never twice by the same driver in the
    # same way.
    assert len(tried) == len(set(tried))
    items = [item for item, _, _ in tried]
    assert all(items.count(i) <= 3 for i in set(items))
    first_drives = [item for item, _, follow in tried if follow == 0]
    assert all(first_drives.count(i) <= 2 for i in set(first_drives))
    assert all(isinstance(i, EdgeItem) for i in set(first_drives) if first_drives.count(i) == 2)
    hands = [(item, follow) for item, _, follow in tried if follow]
    assert len(hands) == len(set(hands)) and all(f == 1 for _, f in hands)
    if rules == "thesis":
        assert not hands  # the thesis rules close an item at once
    tried = items
    assert set(tried) <= planner.closed
    assert planner.open_items() == 0
    assert planner.next_expansion() is None  # the verdict is stable


def test_accepts_rules():
    sw, th = CoveragePlanner("swarmphys"), CoveragePlanner("thesis")
    for status in ("arrived", "sight"):
        assert sw.accepts(Outcome(status, True)) and th.accepts(Outcome(status, True))
    for status in ("wall", "robot", "stuck"):
        assert not sw.accepts(Outcome(status, True))
        assert th.accepts(Outcome(status, True))
    for status in ("arrived", "wall"):
        assert not sw.accepts(Outcome(status, False)) and not th.accepts(Outcome(status, False))
    with pytest.raises(ValueError):
        CoveragePlanner("nope")


# -- frame independence of the planner -------------------------------------------------------

LAYOUT = {  # a triangle strip with a tail and a lone spur: edges, triangles and gaps
    1: (0.0, 0.0),
    2: (1.0, 0.0),
    3: (0.5, 0.85),
    4: (1.5, 0.85),
    5: (2.5, 0.85),
    6: (-1.0, 0.0),
}


def _planner_from(b, rules):
    p = CoveragePlanner(rules, seed=3)
    slots = [p.new_slot(base=(k == 1)) for k in sorted(b)]
    assert slots == sorted(b)
    p.observe(b)
    return p


def _expansions(p, limit: int = 2000):
    """The planner's expansions until it has none left; a planner that never runs dry (a
    mutant may) fails here instead of hanging the suite."""
    for _ in range(limit):
        exp = p.next_expansion()
        if exp is None:
            return
        yield exp
    pytest.fail(f"the planner still offers expansions after {limit} cycles")


def _all_items(p):
    out = []
    for exp in _expansions(p):
        out.append(exp.item)
        p.close(exp.item)
    return out


@pytest.mark.parametrize("rules", ["swarmphys", "thesis"])
def test_planner_fence_and_choices_do_not_depend_on_headings(rules):
    frames = [{}, {1: 0.7, 2: -1.9, 3: 3.0, 4: 2.2, 5: -0.4, 6: 5.5}, {k: -k * 1.3 for k in LAYOUT}]
    fences, kinds, sequences = [], [], []
    for h in frames:
        b = bearings(LAYOUT, 1.2, h)
        p = _planner_from(b, rules)
        fences.append(fence_sides(p.b))
        kinds.append(p.edge_kinds())
        sequences.append(_all_items(p))
    assert len(fences[0]) > 0 and len(sequences[0]) > 0
    assert all(f == fences[0] for f in fences)
    assert all(k == kinds[0] for k in kinds)
    assert all(s == sequences[0] for s in sequences)


def test_simulation_fence_unchanged_when_every_robot_turns():
    sim = CoveragePhase(room(10.0, 6.0))
    for _ in range(25):
        exp = sim.planner.next_expansion()
        if exp is None:
            break
        sim.deployment.cycle(exp)
    slots = list(sim.episode.robot_at)
    assert len(slots) >= 5
    fence = fence_sides(sim.planner.b)
    old = {s: dict(v) for s, v in sim.planner.b.items()}
    turn = {}
    for k, s in enumerate(slots):
        rid = sim.episode.robot_at[s]
        turn[s] = 0.9 * k - 2.0
        sim.episode.world.set_angle(rid, sim.episode.world.angle(rid) + turn[s])
    sim.perception.observe(slots)
    assert fence_sides(sim.planner.b) == fence
    assert {s: set(v) for s, v in sim.planner.b.items()} == {s: set(v) for s, v in old.items()}
    for s, view in sim.planner.b.items():
        for n, x in view.items():
            assert ang_diff(x, old[s][n] - turn[s]) == pytest.approx(0.0, abs=1e-9)


# -- consequences of the wall-penetration bug (see tests/unit/test_world.py) -----------------------


@pytest.mark.parametrize("radius", [0.025, 0.25, 2.5])
def test_drive_stopped_by_a_wall_is_parked_clear_of_it(radius):
    w = World([((10 * radius, -5 * radius), (10 * radius, 5 * radius))], radius)
    disc = DiscRobot(radius)
    w.add_robot(1, *disc.build((0.0, 0.0), 0.0))
    res = Controller(w, disc, 40 * radius).test_drive(1, (20 * radius, 0.0), [])
    assert res.status == "wall" and res.wall_sensors == (0,)
    assert not w.is_driven(1)
    assert 10 * radius - w.position(1)[0] >= 0.9 * radius


@pytest.mark.parametrize("radius", [0.025, 0.25, 2.5])
@pytest.mark.parametrize("heading, sensor", [(0.0, 0), (math.pi / 2, 6), (-3 * math.pi / 4, 3)])
def test_drive_into_a_wall_it_already_touches_stops_at_once(radius, heading, sensor):
    """A robot resting against a wall and driven into it feels the press (no new contact
    begins): status "wall" with the sensor facing east (heading 0 -> 0, 90 deg -> 6, -135 deg
    -> 3, counted by hand), before a single physics step."""
    w = World([((10 * radius, -5 * radius), (10 * radius, 5 * radius))], radius)
    disc = DiscRobot(radius)
    w.add_robot(1, *disc.build((0.0, 0.0), heading))
    ctl = Controller(w, disc, 40 * radius)
    first = ctl.test_drive(1, (20 * radius, 0.0), [])
    assert first.status == "wall" and first.wall_sensors == (sensor,)
    steps = w.steps
    res = ctl.test_drive(1, (20 * radius, 0.0), [])  # straight into the wall again
    assert (res.status, res.wall_sensors) == ("wall", (sensor,))
    assert w.steps == steps  # no physics step was needed
    assert res.travelled < 0.05 * radius


def test_drive_into_a_robot_it_already_touches_stops_at_once():
    radius = 0.25
    w = World([], radius)
    disc = DiscRobot(radius)
    w.add_robot(1, *disc.build((0.0, 0.0), 0.0))
    w.add_robot(2, *disc.build((1.96 * radius, 0.0), 0.0))  # in contact, east of it
    res = Controller(w, disc, 40 * radius).test_drive(1, (20 * radius, 0.0), [])
    assert (res.status, res.wall_sensors, w.steps) == ("robot", (), 0)


def test_thesis_coverage_keeps_robots_out_of_walls():
    from swarmphys.phases.run import run_coverage

    scn = room(6.0, 4.0, "thesis", radius=0.1)
    res = run_coverage(scn)
    assert res.complete
    assert res.metrics["min_wall_clearance"] >= 0.9 * scn.robot.radius


def test_items_cut_off_from_the_base_wait_and_come_back():
    """A fence side whose robots no base can reach is neither tried nor forgotten: it waits
    (stranded: the run would end incomplete) and is offered again once the link returns.

    Hand count for a file 1-2-3-4 (spacing 1, range 1.5, no triangles), link 1-2 cut:
    both sides of 2-3 and 3-4 (4 edge items); gap probes every 45 deg, kept more than 80 deg
    from a neighbour: the ends 2 and 4 (one neighbour, a 360 deg gap) get m = 2..6 (5 each),
    the middle 3 (two 180 deg gaps) m = 2 in each (2). 16 stranded; the lone base probes its
    8 directions. Relinked, everything is offered: 1-2's sides too, the base's gap from 2
    (m = 2..6) and 2's two 180 deg gaps."""
    chain = {1: (0.0, 0.0), 2: (1.0, 0.0), 3: (2.0, 0.0), 4: (3.0, 0.0)}  # base 1, a file of robots
    full = bearings(chain, 1.5)
    p = CoveragePlanner("swarmphys")
    for s in chain:
        p.new_slot(base=(s == 1))
    p.observe(full)
    cut = {s: {n: x for n, x in v.items() if {s, n} != {1, 2}} for s, v in full.items()}
    p.observe({1: cut[1], 2: cut[2]})  # the link 1-2 breaks: 2, 3, 4 lose their path
    seen = _all_items(p)
    assert seen == [GapItem(1, -1, m) for m in range(8)]  # only the base, alone now
    sides = {EdgeItem(a, a + 1, side) for a in (2, 3) for side in (1, -1)}
    waiting = (
        sides
        | {GapItem(2, 3, m) for m in range(2, 7)}
        | {GapItem(3, 2, 2), GapItem(3, 4, 2)}
        | {GapItem(4, 3, m) for m in range(2, 7)}
    )
    assert p.stranded() == len(waiting) == 16
    p.observe({1: full[1], 2: full[2]})  # the link returns, seen only at its two ends
    offered = _all_items(p)
    assert len(offered) == len(set(offered))
    assert set(offered) == (
        (waiting - {GapItem(2, 3, m) for m in range(3, 7)})  # 2 has two neighbours again
        | {EdgeItem(1, 2, 1), EdgeItem(1, 2, -1)}
        | {GapItem(1, 2, m) for m in range(2, 7)}
        | {GapItem(2, 1, 2)}
    )
    assert p.stranded() == 0


# -- the baseline planner (incremental=False) against the incremental one --------------------

_MIRRORED = ("new_slot", "observe", "close", "reject", "record_walls")


class _Mirror:
    """The incremental planner, with every call that changes a planner's state repeated on a
    baseline planner (which rebuilds hops, fence and queue from scratch in next_expansion)."""

    def __init__(self, primary: CoveragePlanner, shadow: CoveragePlanner) -> None:
        self.primary, self.shadow = primary, shadow

    def __getattr__(self, name: str):
        attr = getattr(self.primary, name)
        if name not in _MIRRORED:
            return attr

        def both(*args, **kwargs):
            out = attr(*args, **kwargs)
            assert getattr(self.shadow, name)(*args, **kwargs) == out
            return out

        return both


def _open_fence(p: CoveragePlanner, chosen) -> set[EdgeItem]:
    """Fence sides the planner still holds for later (queued, waiting for a base or for their
    second chance), plus the one it chose."""
    held = [*p.held_items(), chosen.item]
    return {
        i
        for i in held
        if isinstance(i, EdgeItem)
        and i not in p.closed
        and i.b in p.b[i.a]
        and i.side in uncovered_sides(p.b, i.a, i.b)
        and not p.is_obstacle(i.a, i.b, i.side)
    }


@pytest.mark.slow
@pytest.mark.parametrize(
    "floor, rules",
    [
        ("rect-25x20", "swarmphys"),
        ("rect-25x20", "thesis"),
        ("tests/floors/thin-walls.toml", "swarmphys"),
        ("tests/floors/l-shape.toml", "thesis"),
        ("sb", "swarmphys"),  # narrow passages: retries from the other end, gap probes
    ],
)
def test_baseline_and_incremental_planner_agree_cycle_by_cycle(floor, rules, monkeypatch):
    """Fed the same perceptions and outcomes, the baseline and the incremental planner hold the
    same open fence sides and hop labels every cycle, and both equal the from-scratch oracle:
    every uncovered side of Algorithm 3 (rips.fence_sides) not closed, and breadth-first hops.
    (Which item each picks may differ: ties are broken in queue order, and once the incremental
    planner has queued gap probes it takes them in hop order among fence sides, while the
    baseline re-queues probes only when no fence side is open.)"""
    from swarmphys import load_scenario
    from swarmphys.phases import coverage as simulation

    def mirrored(*args, **kwargs) -> _Mirror:  # whatever CoveragePhase passes
        shadow = CoveragePlanner(*args, **kwargs)
        shadow.incremental = False  # the baseline: everything recomputed each cycle
        return _Mirror(CoveragePlanner(*args, **kwargs), shadow)

    monkeypatch.setattr(simulation, "CoveragePlanner", mirrored)
    sim = simulation.CoveragePhase(load_scenario(floor, rules=rules))
    inc, base = sim.planner.primary, sim.planner.shadow
    cycles = fence_cycles = 0
    for exp in _expansions(inc):
        other = base.next_expansion()
        assert other is not None
        fence = _open_fence(inc, exp)
        assert fence == _open_fence(base, other)
        oracle = {EdgeItem(*t) for t in fence_sides(inc.b) if not inc.is_obstacle(*t)}
        assert fence == oracle - inc.closed
        assert inc.hop == base.hop == nx.single_source_shortest_path_length(inc.graph(), min(inc.bases))
        if isinstance(exp.item, EdgeItem) and isinstance(other.item, EdgeItem):
            assert len(exp.path) == len(other.path)  # both take a nearest open side
        fence_cycles += bool(fence)
        sim.deployment.cycle(exp)
        cycles += 1
    assert base.next_expansion() is None  # the baseline finds nothing open either
    assert cycles > 50 and fence_cycles > 25
    assert sim.planner.stranded() == base.stranded() == 0


@pytest.mark.slow
@pytest.mark.parametrize("floor", ["rect-25x20", "tests/floors/l-shape.toml"])
def test_baseline_run_completes_like_the_incremental_one(floor):
    from swarmphys import load_scenario, run_coverage

    scn = load_scenario(floor)
    inc, base = run_coverage(scn).metrics, run_coverage(scn, incremental=False).metrics
    assert base["complete"] and base["connected"] and base["coverage_fraction"] >= 0.99
    assert base["robots"] == inc["robots"]  # ties go differently, the count does not (here)


def test_deployment_steps_count_rounds_of_all_bases_at_once() -> None:
    """Catches a step counter that does not count (or counts down) when several base stations
    deploy in parallel (8.1.5, 9.4): a step places at most one robot per base station, so two
    bases need at least half as many steps as robots they placed, and fewer steps than one base
    in the same room."""
    from swarmphys import run_coverage

    def room(bases):
        return Scenario(
            name="two", boundary=((0, 0), (12, 0), (12, 6), (0, 6)), base_stations=bases,
            robot=RobotSpec(0.2, 2.5),
        )  # fmt: skip

    one = run_coverage(room(((1.0, 3.0),)), dispatch=False)
    two = run_coverage(room(((1.0, 3.0), (11.0, 3.0))), dispatch=False)
    assert one.complete and two.complete
    placed_two = two.metrics["deployed"] - 2
    assert 2 * two.metrics["steps"] >= placed_two > 0
    assert one.metrics["steps"] >= one.metrics["deployed"] - 1
    assert two.metrics["steps"] < one.metrics["steps"]
    assert len(two.cycles) <= two.metrics["steps"]


def test_edge_kinds_fence_obstacle_frozen_and_normal_of_a_hand_built_network() -> None:
    """Catches a fence classification that swaps its cases (8.1.2, Fig. 9.1's colours): two
    triangles 1-2-3 and 1-2-4 share the edge 1-2, which has a 2-simplex on both sides; every
    outer edge has one open side. Open and untried: fence; tried and closed: obstacle; covered
    on both sides: normal, or frozen when both ends are near a base (8.1.4, f_distance 4: at
    most 2 hops)."""
    from swarmphys.algorithms.fence import edge_kinds
    from swarmphys.snapshot import EdgeKind

    pos = {1: (0.0, 0.0), 2: (1.0, 0.0), 3: (0.5, 0.8), 4: (0.5, -0.8)}
    b = bearings(pos, 1.2)
    assert 4 not in b[3]  # 1.6 apart: the two triangles share only the edge 1-2
    outer = [(1, 3), (2, 3), (1, 4), (2, 4)]
    sides = {e: uncovered_sides(b, *e, 1e-9) for e in outer}
    assert all(len(s) == 1 for s in sides.values()) and uncovered_sides(b, 1, 2, 1e-9) == []
    far = {1: 5, 2: 5, 3: 6, 4: 6}
    kinds = edge_kinds(b, {}, set(), far, 4, 1e-9)
    assert kinds[(1, 2)] == EdgeKind.NORMAL
    assert all(kinds[e] == EdgeKind.FENCE for e in outer)
    closed = {EdgeItem(1, 3, sides[(1, 3)][0])}
    kinds = edge_kinds(b, {}, closed, far, 4, 1e-9)
    assert kinds[(1, 3)] == EdgeKind.OBSTACLE and kinds[(2, 3)] == EdgeKind.FENCE
    near = {1: 1, 2: 2, 3: 3, 4: 3}
    assert edge_kinds(b, {}, set(), near, 4, 1e-9)[(1, 2)] == EdgeKind.FROZEN
    assert edge_kinds(b, {}, set(), {**near, 2: 3}, 4, 1e-9)[(1, 2)] == EdgeKind.NORMAL


@pytest.mark.parametrize(
    ("second_deg", "thesis", "expected"),
    [
        # gaps of 195 and 165 degrees, 30-degree directions: only 90 degrees into the first gap
        # is more than 80 degrees from both of its neighbours
        (195.0, False, [(1, 3)]),
        (195.0, True, []),  # the thesis probes only a gap of at least 240 degrees
        (250.0, False, [(1, 3), (1, 4), (1, 5)]),  # 90, 120 and 150 of the 250-degree gap
        (250.0, True, [(1, 3), (1, 4), (1, 5)]),
    ],
)
def test_lone_direction_probes_keep_eighty_degrees_from_every_neighbour(second_deg, thesis, expected):
    """Catches a probe sent too near a neighbour (the 80-degree exclusion of 8.1.4 lost, turned
    or measured from one side only) or a thesis gap threshold that moved; worked out by hand for
    a robot with two unlinked neighbours at 0 and `second_deg` degrees."""
    from swarmphys.algorithms.gaps import gap_items

    b = {0: {1: 0.0, 2: math.radians(second_deg)}, 1: {0: math.pi}, 2: {0: 0.3}}
    got = [(g.ref, g.m) for g in gap_items(b, 0, 12, thesis, 1e-9)]
    assert got == expected
    lone = gap_items({0: {}}, 0, 12, thesis, 1e-9)
    assert [(g.ref, g.m) for g in lone] == [(-1, m) for m in range(12)]  # no neighbour: all round


def test_items_cut_off_from_every_base_come_back_in_their_queues_when_it_reconnects() -> None:
    """Catches stranded items that come back in the wrong queue or order: a second chance that
    was waiting when its driver was cut off goes back to the second chances (not the first
    drives), a closed item does not come back, and at equal hops a fence side comes before a gap
    probe whatever the order they were stranded in."""
    from swarmphys.algorithms.items import GapItem
    from swarmphys.algorithms.open_items import OpenItems

    q = OpenItems()
    gap, side, later, done = GapItem(7, 3, 2), EdgeItem(5, 7, 1), EdgeItem(7, 9, -1), EdgeItem(4, 7, 1)
    cut: dict[int, int] = {}  # driver 7 reached from no base: everything strands
    q.push(gap, cut, kind=1)
    q.push(side, cut)
    q.push(done, cut)
    q.give_second_chance(later, cut)
    q.strand(7, later)
    assert q.has_stranded() and q.pop_open(cut, lambda i: True) is None
    hop = {4: 9, 5: 9, 6: 2, 7: 2, 9: 9}
    probe = GapItem(6, 4, 1)  # a gap probe queued while 7 was cut off, at the same hops
    q.push(probe, hop, kind=1)
    q.requeue_stranded(hop, closed={done})
    assert not q.has_stranded()
    popped = []
    while (got := q.pop_open(hop, lambda i: True)) is not None:
        popped.append(got[0][3])
    assert popped[0] == side  # the fence side first, though the probe was queued before it
    assert set(popped) == {side, gap, probe} and len(popped) == 3  # `done` is closed
    assert q.pop_later() == later  # the second chance waits apart
    assert q.pop_later() == later


@settings(max_examples=120, deadline=None)
@given(
    n=st.integers(3, 14),
    rounds=st.lists(
        st.tuples(st.floats(0.0, 0.6), st.integers(0, 10_000), st.booleans()), min_size=1, max_size=6
    ),
)
def test_hop_labels_after_links_come_and_go_equal_a_fresh_bfs(n, rounds) -> None:
    """Catches a local hop repair that misses a lost link which cut part of the network off (or
    relabels only when every lost link did), or that spreads labels from the wrong slots: after
    every round of views, in which links appear and vanish and whole slots may be cut off, the
    labels equal a multi-source BFS from the two bases (networkx) and nothing unreachable keeps
    a label."""
    import networkx as nx

    p = CoveragePlanner("swarmphys", seed=1)
    slots = [p.new_slot(base=k < 2) for k in range(n)]
    for density, seed, only_some in rounds:
        g = nx.gnp_random_graph(n, density, seed=seed)
        links = {s: {slots[v]: 0.1 * slots[v] for v in g[u]} for u, s in enumerate(slots)}
        views = {s: v for s, v in links.items() if not only_some or s % 2 == 0 or s < 3}
        p.observe(views)
        truth = nx.multi_source_dijkstra_path_length(p.graph(), set(slots[:2]))
        assert p.hop == {s: int(d) for s, d in truth.items()}
