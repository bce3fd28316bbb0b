"""Base stations that work at the same time (8.1.5, 9.4)."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys import load_scenario, run_coverage
from swarmphys.algorithms.coverage import CoveragePlanner, Expansion, GapItem
from swarmphys.algorithms.placement import RayDrive
from swarmphys.analysis.footprints import Footprints
from swarmphys.phases.coverage import CoveragePhase, assess
from swarmphys.scenario.spec import CoverageParams, RobotSpec, Scenario, validate


def test_each_base_station_gets_its_own_item_in_a_round() -> None:
    p = CoveragePlanner()
    a, b = p.new_slot(base=True), p.new_slot(base=True)
    p.observe({a: {}, b: {}})  # two lone robots that do not see each other
    both = p.next_round(parallel=True)
    assert sorted(e.path[0] for e in both) == [a, b]
    assert all(isinstance(e.item, GapItem) for e in both)
    assert p.cycle == 1  # one step for both
    one = CoveragePlanner()
    a1, _ = one.new_slot(base=True), one.new_slot(base=True)
    one.observe({a1: {}, a1 + 1: {}})
    assert len(one.next_round(parallel=False)) == 1


def _floor(*bases: tuple[float, float]):
    base = load_scenario("hall-100x60", max_robots=400)
    return validate(replace(base, boundary=((0, 0), (50, 0), (50, 30), (0, 30)), base_stations=bases))


def test_two_sources_push_in_the_same_physics_steps_and_merge() -> None:
    sim = CoveragePhase(_floor((12.5, 15.0), (37.5, 15.0)))
    source: dict[int, int] = {}
    spawn = sim.episode.spawn

    def tagged(p, base=False):
        rid = spawn(p, base)
        source[rid] = sim.scn.base_stations.index(p)
        return rid

    sim.episode.spawn = tagged
    both_moving = []

    def hook() -> None:
        moving = {source[r] for r in sim.episode.moving if r in source and sim.episode.world.is_driven(r)}
        if moving == {0, 1}:
            both_moving.append(sim.episode.world.steps)

    sim.controller.hook = hook
    assert sim.run() == (True, "")
    assert len(both_moving) > 100  # robots from both bases moved in the same physics steps
    g = nx.Graph()
    g.add_nodes_from(sim.episode.robot_at)
    g.add_edges_from((s, n) for s, ns in sim.planner.b.items() for n in ns)
    assert nx.is_connected(g)  # the two networks merged into one
    assert {sim.planner.root(s) for s in sim.episode.robot_at} == set(sim.episode.bases)


def test_two_sources_on_a_symmetric_floor_need_about_half_the_steps() -> None:
    one = run_coverage(_floor((25.0, 15.0))).metrics
    two = _floor((12.5, 15.0), (37.5, 15.0))
    par = run_coverage(two).metrics
    seq = run_coverage(two.with_overrides(parallel_bases=False)).metrics
    assert one["complete"] and par["complete"] and seq["complete"]
    assert par["steps"] <= 0.6 * one["steps"]
    assert seq["steps"] >= 0.9 * one["steps"]  # one at a time, two sources save nothing


# -- the "share" protocol: a base with no item of its own takes one too -----------------------


def _hall(protocol: str, rules: str = "swarmphys") -> Scenario:
    """20 x 10, r_v = 4. Base 1 at (3, 5) stands between base 2 at (1, 5), a metre from the west
    wall, and the whole room: every robot but base 2 itself is at least as near base 1 in hops,
    and ties go to base 1 (the lower slot), so under the closest protocol base 2 owns only
    the items it drives itself, from its own spot."""
    return validate(
        Scenario(
            name="hall",
            boundary=((0, 0), (20, 0), (20, 10), (0, 10)),
            base_stations=((3.0, 5.0), (1.0, 5.0)),
            robot=RobotSpec(0.25, 4.0),
            coverage=CoverageParams(rules=rules, source_protocol=protocol),
        )
    )


def _tagged(sim: CoveragePhase) -> tuple[list[list[Expansion]], list[int]]:
    """Record the expansions of every step and the physics steps of steps of first drives in
    which robots from both base stations were driven at once (robots tagged by the base station
    that emitted them; the second chances of a step run at once whichever base they are from)."""
    steps: list[list[Expansion]] = []
    both: list[int] = []
    source: dict[int, int] = {}
    spawn, round_ = sim.episode.spawn, sim.deployment.round

    def tagged(p, base=False):
        rid = spawn(p, base)
        source[rid] = sim.scn.base_stations.index(p)
        return rid

    def step(exps):
        steps.append(list(exps))
        return round_(exps)

    def hook() -> None:
        if steps and all(e.follow for e in steps[-1]):
            return
        if {source.get(r) for r in sim.episode.moving if sim.episode.world.is_driven(r)} >= {0, 1}:
            both.append(sim.episode.world.steps)

    sim.episode.spawn, sim.deployment.round, sim.controller.hook = tagged, step, hook
    return steps, both


@pytest.mark.parametrize("rules", ["swarmphys", "thesis"])
def test_the_idle_base_deploys_in_the_same_physics_steps_and_the_run_is_shorter(rules: str) -> None:
    runs = {}
    for protocol in ("closest", "share"):
        sim = CoveragePhase(_hall(protocol, rules))
        steps, both = _tagged(sim)
        assert sim.run() == (True, "")
        m = assess(sim, True, "", 0.0).metrics
        assert m["coverage_fraction"] >= 0.99
        base2 = max(sim.episode.bases)  # (1, 5): the second base station, slot 2
        from_2 = [e.path for exps in steps for e in exps if e.path[0] == base2]
        # steps of first drives: second chances (swarmphys, once nothing else is open) come after
        first = [exps for exps in steps if any(not e.follow for e in exps)]
        runs[protocol] = (sim.planner.cycle, from_2, both, len(first))
    closest, share = runs["closest"], runs["share"]
    assert closest[1] and all(path == (2,) for path in closest[1])  # only from its own spot
    assert sum(len(path) > 1 for path in share[1]) > share[3] / 2  # pushes into the room
    assert len(share[2]) >= 20  # robots of both base stations driven in the same physics steps
    assert not closest[2]
    assert share[0] <= 0.8 * closest[0]  # swarmphys rules: 25 steps against 41


def _pushed(sim: CoveragePhase) -> tuple[list[list[Expansion]], list[list[tuple[int, ...]]]]:
    """Record, per step, the expansions chosen and the paths pushed, with the links each push
    had when it began."""
    chosen: list[list[Expansion]] = []
    pushed: list[list[tuple[int, ...]]] = []
    round_, push = sim.deployment.round, sim.deployment.push_paths

    def step(exps):
        chosen.append(list(exps))
        pushed.append([])
        return round_(exps)

    def paths(ps):
        b = sim.planner.b
        for p in ps:  # every hop of a pushed path is a link of the network (before the push)
            assert all(y in b[x] for x, y in itertools.pairwise(p))
            assert p[0] in sim.episode.bases and not set(p[1:]) & sim.episode.bases.keys()
        for p, q in itertools.combinations(ps, 2):  # apart: no slot on both, none next to the other
            assert not {n for s in p[1:] for n in (s, *b[s])} & set(q[1:])
        pushed[-1].extend(ps)
        return push(ps)

    sim.deployment.round, sim.deployment.push_paths = step, paths
    return chosen, pushed


@pytest.mark.parametrize(
    ("floor", "rules"), [("s3", "swarmphys"), ("s3", "thesis"), ("wide", "thesis")], ids=str
)
def test_no_slot_is_on_two_paths_of_a_step_over_a_whole_run(floor: str, rules: str) -> None:
    """Every step of a whole run: distinct drivers, no robot of one drive driven or kept by
    another, and the paths pushed share no slot and run apart (s3's single file through its
    passages makes the pushes of the thesis rules meet: they are settled by a detour or a
    retraction; the wide floor has room for pushes side by side)."""
    if floor == "wide":
        scn = _floor((12.5, 15.0), (37.5, 15.0)).with_overrides(rules=rules, source_protocol="share")
    else:
        scn = load_scenario("s3", rules=rules, source_protocol="share")
    sim = CoveragePhase(scn, footprints=True)
    chosen, pushed = _pushed(sim)
    assert sim.run() == (True, "")
    for exps, paths in zip(chosen, pushed, strict=True):
        drivers = [e.path[-1] for e in exps]
        assert len(set(drivers)) == len(drivers)  # distinct drivers
        zones = [{e.path[-1], *e.keep} for e in exps]  # driver and kept robots of each drive
        assert all(a.isdisjoint(b) for a, b in itertools.combinations(zones, 2))
        for a, b in itertools.combinations(paths, 2):
            assert set(a).isdisjoint(b)  # no slot on two paths pushed in one step
        assert len(paths) <= len(exps)
    m = assess(sim, True, "", 0.0).metrics
    assert m["shared_steps"] == sum(len(e) >= 2 for e in chosen) >= 10
    assert m["push_contacts"] == 0  # robots of two pushes never came within 2R of each other
    if floor == "wide":
        assert sum(len(p) >= 2 for p in pushed) >= 10  # two pushes in one step, apart
    if floor == "s3" and rules == "thesis":
        planned = [{e.path for e in exps} for exps in chosen]
        detours = sum(p not in plan for plan, paths in zip(planned, pushed, strict=True) for p in paths)
        assert m["retracted"] + detours > 0


def _views(pos: dict[int, tuple[float, float]], r: float) -> dict[int, dict[int, float]]:
    """Every slot's bearings (world frame) to the slots closer than r: a floor without walls."""
    return {
        i: {j: math.atan2(q[1] - p[1], q[0] - p[0]) for j, q in pos.items() if j != i and math.dist(p, q) < r}
        for i, p in pos.items()
    }


def _planner(points: list[tuple[float, float]], bases: int, r: float, **kw) -> CoveragePlanner:
    p = CoveragePlanner(**kw)
    pos = {p.new_slot(base=k < bases): xy for k, xy in enumerate(points)}
    p.observe(_views(pos, r))
    return p


def test_protocol_defaults_follow_the_rules_and_bad_ones_are_refused() -> None:
    assert CoveragePlanner("swarmphys").protocol == "share"
    assert CoveragePlanner("thesis").protocol == "closest"
    assert CoveragePlanner("thesis", protocol="share").protocol == "share"
    with pytest.raises(ValueError, match="protocol"):
        CoveragePlanner(protocol="nearest")
    assert CoveragePhase(load_scenario("s3", rules="thesis")).planner.protocol == "closest"
    assert CoveragePhase(load_scenario("s3", source_protocol="closest")).planner.protocol == "closest"


def test_a_base_that_owns_nothing_takes_the_nearest_item_no_drive_of_the_step_involves() -> None:
    """A strip of equilateral triangles of side 3 (r = 4): base 1 at the origin, base 2 at
    (-3, 0) behind it. Every robot is at least as near base 1 in hops (ties go to the lower
    slot), so the closest protocol gives base 2 nothing but the items it drives itself, none
    of them free in the first step; shared, base 2 takes an item whose driver and kept robots
    are not base 1's item's, pushed along a shortest path from it that passes no other base."""
    h = 1.5 * math.sqrt(3.0)
    points = [(0.0, 0.0), (-3.0, 0.0)] + [(3.0 * k, 0.0) for k in range(1, 4)]
    points += [(3.0 * k - 1.5, h) for k in range(4)]
    closest = _planner(points, 2, 4.0, protocol="closest").next_round()
    assert [e.path[0] for e in closest] == [1]
    share = _planner(points, 2, 4.0, protocol="share")
    first, second = share.next_round()
    assert first == closest[0]  # the closest protocol's choice comes first, unchanged
    assert second.path[0] == 2 and len(second.path) > 1
    assert {second.path[-1], *second.keep}.isdisjoint({first.path[-1], *first.keep})
    g = share.graph()
    g.remove_node(1)  # base 1 passes no request on
    assert len(second.path) - 1 == nx.shortest_path_length(g, 2, second.path[-1])
    assert all(b in share.b[a] for a, b in itertools.pairwise(second.path))


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0, 12), st.floats(0, 12)), min_size=4, max_size=30, unique=True),
    st.data(),
)
def test_a_detour_is_a_shortest_path_around_the_other_pushes(points, data) -> None:
    p = _planner(points, 2, 3.5)
    slots = sorted(p.b)
    goal = data.draw(st.sampled_from(slots[2:]))
    avoid = set(data.draw(st.lists(st.sampled_from(slots[2:]), max_size=len(slots))))
    exp = Expansion(GapItem(goal, -1, 0), (1, goal), RayDrive(goal, 0.0), (goal,))
    got = p.detour(exp, avoid)
    g = p.graph()
    g.remove_nodes_from(avoid | {2})  # the other pushes' slots and the other base station
    if not (g.has_node(1) and g.has_node(goal) and nx.has_path(g, 1, goal)):
        assert got is None
        return
    assert got is not None and got[0] == 1 and got[-1] == goal
    assert len(got) - 1 == nx.shortest_path_length(g, 1, goal)
    assert all(b in p.b[a] for a, b in itertools.pairwise(got)) and not set(got) & (avoid | {2})


def test_a_retracted_slot_is_gone_and_its_item_is_tried_again() -> None:
    p = _planner([(0.0, 0.0)], 1, 4.0)
    exp = p.next_expansion()
    assert exp is not None
    p.close(exp.item)  # accepted: the item is closed and a slot made ...
    slot = p.new_slot()
    p.made_by[slot] = exp.item
    p.retract(slot, exp.item)  # ... then its push could not run
    assert slot not in p.b and slot not in p.made_by and exp.item not in p.closed
    later = []
    while (nxt := p.next_expansion()) is not None:  # the lone robot's probes, each closed
        later.append(nxt.item)
        p.close(nxt.item)
    assert later.count(exp.item) == 1
    linked = p.new_slot()
    p.observe({linked: {1: 0.0}, 1: {linked: math.pi}})
    with pytest.raises(ValueError, match="perceived"):
        p.retract(linked, exp.item)


def test_the_shared_protocol_is_reproducible() -> None:
    """Same seed, same run: the flood's order and every tie are fixed by slot ids."""
    runs = [run_coverage(load_scenario("s3", seed=2)) for _ in range(2)]
    timing = {"wall_time_s", "planner_time_s", "physics_time_s", "sensing_time_s"}
    a, b = ({k: v for k, v in r.metrics.items() if k not in timing} for r in runs)
    assert a == b and runs[0].robots == runs[1].robots
    assert a["shared_steps"] > 0


def test_footprints_compare_whole_drives_but_pushes_at_one_instant() -> None:
    """Drive footprints are compared whatever their timing; pushes at the same instants.
    R = 0.5, so a gap is the centre distance - 1."""
    where = {1: (0.0, 0.0), 2: (5.0, 0.0)}
    fp = Footprints(lambda r: where[r], 0.5)
    fp.own(1, base=10)
    fp.own(2, base=20)
    for x in (1.0, 2.0, 3.0):  # robot 1 drives to (3, 0) and back while robot 2 waits
        where[1] = (x, 0.0)
        fp.sample([1])
    where[1] = (0.0, 0.0)
    fp.sample([1])
    fp.pushes()  # the closest the two drives came: (3, 0) against (5, 0)
    fp.own(1, base=10)
    fp.own(2, base=20)
    for x1, x2 in ((1.0, 6.0), (2.0, 7.0), (3.0, 8.0)):  # both move right, 5 apart throughout
        where[1], where[2] = (x1, 0.0), (x2, 0.0)
        fp.sample([1, 2])
    fp.end(2)
    assert fp.figures() == {
        "drive_gap_min": 1.0,
        "drive_contacts": 0,
        "push_gap_min": 4.0,
        "push_contacts": 0,
    }
    fp.own(1, base=10)  # a step of one expansion records nothing
    fp.end(1)
    assert fp.drive_gaps == [1.0] and fp.push_gaps == [4.0]


def test_a_second_chance_counts_the_slots_of_its_steps_other_drivers_as_the_network() -> None:
    """Mistake caught: the drivers of a step of second chances are away from their slots, so a
    wall follower that reached a place only another driver's slot sees was cut off from the
    network and became a slot there (this open hall has nothing behind its walls: 22 robots
    instead of 16). Their slots hold links for it, as they do once the drivers are back."""
    sim = CoveragePhase(_hall("share"))
    placed: list[Expansion] = []
    place = sim.deployment.place

    def spy(trial, res, outcome, accepted):
        placed.append(trial.exp)
        return place(trial, res, outcome, accepted)

    sim.deployment.place = spy
    assert sim.run() == (True, "")
    m = assess(sim, True, "", 0.0).metrics
    assert m["second_chance_drives"] > 10 and m["coverage_fraction"] == 1.0
    assert not [e for e in placed if e.follow]  # no second chance placed a robot
    assert m["robots"] == 16
