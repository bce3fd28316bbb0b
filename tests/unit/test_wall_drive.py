"""The wall-following drive of a second chance and the planner's contract for it."""

from __future__ import annotations

import math

import pytest
from shapely.geometry import LineString, Point, Polygon

from swarmphys.algorithms.coverage import CoveragePlanner, Expansion, GapItem, Outcome
from swarmphys.algorithms.items import zone
from swarmphys.algorithms.placement import RayDrive
from swarmphys.algorithms.screen import watched
from swarmphys.algorithms.share import beside
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller, WallDrive
from swarmphys.world.physics import World

R, RV = 0.1, 2.5


def _ring(pts):
    return [(pts[k], pts[(k + 1) % len(pts)]) for k in range(len(pts))]


def _world(walls, start, heading=0.0):
    w = World(walls, R)
    w.add_robot(1, *DiscRobot(R).build(start, heading))
    return w, Controller(w, DiscRobot(R), RV)


def _track(ctl: Controller):
    pts: list[tuple[float, float]] = []
    ctl.hook = lambda: pts.append(ctl.world.position(1))
    return pts


PILLAR = [(2.0, -0.5), (3.0, -0.5), (3.0, 0.5), (2.0, 0.5)]


@pytest.mark.parametrize("hand", [1, -1])
def test_a_goal_straight_behind_a_pillar_is_reached_round_it(hand: int) -> None:
    w, ctl = _world(_ring(PILLAR), (0.0, 0.0))
    goal = (4.5, 0.0)  # straight behind the middle of the face it hits: no slide gets round
    first = ctl.test_drive(1, goal, [])
    assert first.status == "wall"  # the straight test drive (no wall following) stops there
    w.move_back(1, (0.0, 0.0))
    pts = _track(ctl)
    res = ctl.wall_drive(1, goal, [], hand=hand)
    assert res.status == "arrived" and res.stalled and res.rounded
    assert math.dist(w.position(1), goal) <= 0.02 * R
    pillar = Polygon(PILLAR)
    assert min(pillar.distance(Point(p)) for p in pts) > 0.9 * R  # never inside the pillar
    # it went round one side: hand +1 counter-clockwise (below), -1 clockwise (above)
    assert max(-hand * p[1] for p in pts) > 0.5 + 0.9 * R


def test_a_goal_beyond_a_long_wall_is_given_up_without_crossing_it() -> None:
    wall = ((-20.0, 1.0), (20.0, 1.0))
    w, ctl = _world([wall], (0.0, 0.0))
    pts = _track(ctl)
    res = ctl.wall_drive(1, (0.3, 2.4), [], hand=1)
    assert res.status == "stuck" and res.stalled and not res.rounded
    assert max(p[1] for p in pts) < 1.0 - 0.9 * R  # on its own side all the way
    # it gave up once GIVE_UP r_v farther from its goal than where the wall held it
    held = math.dist((0.3, 1.0 - R), (0.3, 2.4))
    assert math.dist(w.position(1), (0.3, 2.4)) == pytest.approx(held + 0.3 * RV, abs=2 * R)


def test_in_a_corridor_it_follows_the_wall_until_its_last_link_is_about_to_break() -> None:
    corridor = [(-0.5, -0.5), (40.0, -0.5), (40.0, 0.5), (-0.5, 0.5)]  # 1.0 wide, narrower than r_v
    w, ctl = _world(_ring(corridor), (0.0, 0.0))
    a = math.radians(45.0)
    goal = (0.97 * RV * math.cos(a), 0.97 * RV * math.sin(a))  # into the wall, as a probe goes
    res = ctl.wall_drive(1, goal, [(0.0, 0.0)], hand=1)
    assert res.status == "sight" and res.stalled
    x, y = w.position(1)
    assert y == pytest.approx(0.5 - R, abs=0.05 * R)  # along the wall
    assert RV - 1.0 * R <= math.dist((x, y), (0.0, 0.0)) < RV  # at the edge of the link


def test_a_link_to_any_robot_of_the_network_keeps_it_going() -> None:
    corridor = [(-0.5, -0.5), (40.0, -0.5), (40.0, 0.5), (-0.5, 0.5)]
    w, ctl = _world(_ring(corridor), (0.0, 0.0))
    w.add_robot(2, *DiscRobot(R).build((2.0, -0.3), 0.0))  # another robot down the corridor
    res = ctl.wall_drive(1, (10.0, 1.0), [(0.0, 0.0)], hand=1)  # slides along the wall
    assert res.status == "sight"
    assert math.dist(w.position(1), (0.0, 0.0)) > RV  # its own link broke long before
    assert math.dist(w.position(1), (2.0, -0.3)) == pytest.approx(RV, abs=1.0 * R)


def test_it_backs_off_a_neck_narrower_than_the_robot_and_retraces_its_way() -> None:
    # a wall along y = 0.5 and a post whose tip is 1.9 R below it: the neck is too narrow
    walls = [((-5.0, 0.5), (5.0, 0.5)), ((3.0, 0.5 - 1.9 * R), (3.0, -3.0))]
    w, ctl = _world(walls, (0.0, 0.0))
    pts = _track(ctl)
    res = ctl.wall_drive(1, (3.5, 2.0), [], hand=1)
    neck = LineString([(3.0, 0.5), (3.0, 0.5 - 1.9 * R)])
    assert all(neck.distance(Point(p)) > 0.9 * R or p[0] < 3.0 for p in pts)  # never through it
    assert res.path[0] == (0.0, 0.0) and len(res.path) > 2
    assert ctl.retrace(1, res.path)
    assert math.dist(w.position(1), (0.0, 0.0)) <= 1.0 * R


def test_wall_normal_points_away_from_what_it_touches() -> None:
    w, _ = _world([((-5.0, 0.0), (5.0, 0.0)), ((0.0, -5.0), (0.0, 5.0))], (2.0, R))
    nx, ny = w.wall_normal(1)
    assert (nx, ny) == pytest.approx((0.0, 1.0))
    w.move_back(1, (R, R))  # in the corner: the bisector
    assert w.wall_normal(1) == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)))
    w.move_back(1, (2.0, 2.0))
    assert w.wall_normal(1) is None


# -- the planner's side: second chances ---------------------------------------------------------


def _lone_planner(rules: str = "swarmphys") -> CoveragePlanner:
    p = CoveragePlanner(rules, directions=4, seed=3)
    p.new_slot(base=True)  # one robot alone: four lone-direction probes, nothing else
    p.observe({1: {}})
    return p


def test_an_item_a_wall_stopped_comes_back_once_following_the_wall_then_closes() -> None:
    p = _lone_planner()
    first = [p.next_expansion() for _ in range(4)]
    assert all(e is not None and e.follow == 0 for e in first)
    probe = first[0].item
    p.reject(probe, Outcome("wall", True))  # a wall stopped it: a second chance later
    for e in first[1:]:
        p.reject(e.item, Outcome("stuck", True))  # not a wall: closed for good
    assert probe not in p.closed
    again = p.next_expansion()  # nothing else is open: the second chance
    assert again is not None and again.item == probe and again.follow == 1
    p.reject(probe, Outcome("stuck", True, stalled=True))  # the wall held it both ways round
    assert probe in p.closed
    assert p.next_expansion() is None and p.open_items() == 0


def test_the_thesis_rules_give_no_second_chance() -> None:
    p = _lone_planner("thesis")
    items = [p.next_expansion() for _ in range(4)]
    for e in items:
        p.reject(e.item, Outcome("wall", True))
    assert p.next_expansion() is None
    assert {e.item for e in items} <= p.closed


def test_what_a_second_chance_must_see_to_become_a_slot() -> None:
    p = _lone_planner()
    exp = p.next_expansion()
    p.reject(exp.item, Outcome("wall", True))
    for _ in range(3):
        p.reject(p.next_expansion().item, Outcome("stuck", True))
    second = p.next_expansion()
    assert second.follow == 1 and second.keep == (1,)
    # at the edge of every link (no robot of the network would see one step on): a robot there
    assert p.accepts(Outcome("sight", True, stalled=True, seen=(1,)), second)
    assert not p.accepts(Outcome("sight", True, stalled=True, seen=()), second)  # cut off
    assert not p.accepts(Outcome("sight", False, stalled=True, seen=(1,)), second)  # no room
    # at its goal, round the obstacle: only if no robot but those it was sent from sees it
    assert p.accepts(Outcome("arrived", True, stalled=True, seen=(1,)), second)
    assert not p.accepts(Outcome("arrived", True, stalled=True, seen=(1, 7)), second)
    # gave up or wedged: it was in covered space all along
    assert not p.accepts(Outcome("stuck", True, stalled=True, seen=(1,)), second)
    # a first drive (no wall following) is judged as the straight test drive is
    first = Expansion(GapItem(1, -1, 2), (1,), RayDrive(1, 0.0), (1,))
    assert p.accepts(Outcome("sight", True), first) and not p.accepts(Outcome("wall", True), first)


def test_a_dead_body_holds_no_link() -> None:
    corridor = [(-0.5, -0.5), (40.0, -0.5), (40.0, 0.5), (-0.5, 0.5)]
    w, ctl = _world(_ring(corridor), (0.0, 0.0))
    w.add_robot(2, *DiscRobot(R).build((2.0, -0.3), 0.0))  # a failed robot's body (8.1.4)
    res = ctl.wall_drive(1, (10.0, 1.0), [(0.0, 0.0)], hand=1, inert={2})
    assert res.status == "sight"
    # only its own link held it: it stopped where that one was about to break, short of where
    # a link to robot 2 would have let it go (2.0 + r_v, the test above)
    assert math.dist(w.position(1), (0.0, 0.0)) == pytest.approx(RV, abs=1.0 * R)


def test_without_second_chances_an_item_a_wall_stopped_is_closed() -> None:
    p = CoveragePlanner("swarmphys", directions=4, seed=3, second_chances=False)
    p.new_slot(base=True)
    p.observe({1: {}})
    items = [p.next_expansion() for _ in range(4)]
    for e in items:
        p.reject(e.item, Outcome("wall", True))
    assert p.next_expansion() is None and p.open_items() == 0
    assert {e.item for e in items} <= p.closed


# -- the screen of second chances ------------------------------------------------------------
def _wall_stop(view: list[float], goal: float, home: float, touches: tuple[float, ...] = (0.0,)) -> Outcome:
    """A first drive a wall stopped, its wall touched by the sensors at `touches` (degrees, driver
    frame), seeing robots at bearings `view`, its goal and start at `goal` and `home`."""
    rad = math.radians
    return Outcome(
        "wall",
        True,
        tuple(rad(t) for t in touches),
        view=tuple((10 + k, rad(b)) for k, b in enumerate(view)),
        goal=rad(goal),
        home=rad(home),
    )


def test_the_screen_skips_a_wall_met_head_on_with_robots_along_it_both_ways() -> None:
    """The wall lies across sensor 0 (tangents at +-90 degrees). A room's wall facing a fence
    side: robots stand beside the stop both ways (here 30 degrees off the wall each way, as the
    edge's two ends 0.4 r_v either side and 0.23 r_v back would be seen)."""
    assert watched(_wall_stop([120.0], goal=0.0, home=-120.0))
    assert watched(_wall_stop([125.0, -150.0], goal=10.0, home=180.0))
    # two sensors pressed (0 and 45 degrees): the wall's normal is their mean, 22.5 degrees
    assert watched(_wall_stop([140.0], goal=20.0, home=-100.0, touches=(0.0, 45.0)))


def test_the_screen_keeps_a_corridor_end_an_oblique_wall_and_a_blind_stop() -> None:
    # a file's end in a corridor: robots only behind it (the drive hit the end wall or a side)
    assert not watched(_wall_stop([180.0, 170.0], goal=0.0, home=178.0))
    assert not watched(_wall_stop([175.0], goal=0.0, home=100.0))  # behind and one side only
    # a wall met at a slant (a spike's side, a pillar's face): it leads somewhere else
    assert not watched(_wall_stop([120.0], goal=45.0, home=-120.0))
    assert not watched(_wall_stop([120.0], goal=-40.0, home=-120.0))
    # robots near one tangent only (a pillar face with a pocket beyond its end)
    assert not watched(_wall_stop([100.0, 130.0], goal=0.0, home=150.0))
    # no touch (a drive a robot stopped) or no odometry: nothing to screen on
    assert not watched(Outcome("wall", True, (), view=((3, 2.0), (4, -2.0)), goal=0.0, home=math.pi))


@pytest.mark.parametrize("screen", [True, False])
def test_a_screened_item_closes_without_a_second_chance(screen: bool) -> None:
    p = CoveragePlanner("swarmphys", directions=4, seed=3, screen=screen)
    p.new_slot(base=True)
    p.observe({1: {}})
    items = [p.next_expansion() for _ in range(4)]
    watched, blind = _wall_stop([120.0], goal=0.0, home=-120.0), _wall_stop([], goal=0.0, home=180.0)
    for e in items[:3]:
        p.reject(e.item, watched)
    p.reject(items[3].item, blind)
    later = []
    while (e := p.next_expansion()) is not None:
        assert e.follow != 0
        later.append(e.item)
        p.reject(e.item, Outcome("stuck", True))
    if screen:  # three closed at once, counted; only the blind one is followed
        assert later == [items[3].item] and p.screened == 3
    else:
        assert sorted(later, key=repr) == sorted((e.item for e in items), key=repr) and p.screened == 0
    assert p.open_items() == 0 and {e.item for e in items} <= p.closed


def test_drive_round_gets_round_a_pillar_or_comes_back_where_it_started() -> None:
    """Catches `drive_round` reporting success for a drive that did not arrive, or sending an
    arrived robot back: round a pillar to a goal behind it, it is there and says so; to a goal
    inside a closed box, it says it failed and stands where it started."""
    w, ctl = _world(_ring(PILLAR), (0.0, 0.0))
    assert ctl.drive_round(1, (4.5, 0.0)) is True
    assert math.dist(w.position(1), (4.5, 0.0)) <= 0.05 * R
    box = [(2.0, -1.0), (4.0, -1.0), (4.0, 1.0), (2.0, 1.0)]
    w, ctl = _world(_ring(box), (0.0, 0.0))
    assert ctl.drive_round(1, (3.0, 0.0)) is False
    assert math.dist(w.position(1), (0.0, 0.0)) <= R


def test_a_route_home_that_cannot_get_there_says_so() -> None:
    """Catches a route reported as driven when the robot stalled on the way: a route through a
    wall's far side ends against the wall, not arrived."""
    wall = ((1.0, -5.0), (1.0, 5.0))
    w, ctl = _world([wall], (0.0, 0.0))
    assert ctl.drive_route(1, [(2.0, 0.0)], 0.1) is False
    assert w.position(1)[0] < 1.0
    assert ctl.drive_route(1, [(0.5, 0.0), (2.0, 0.0)], 0.1) is False
    w, ctl = _world([], (0.0, 0.0))
    assert ctl.drive_route(1, [(0.5, 0.3), (1.0, 0.0)], 0.1) is True
    assert math.dist(w.position(1), (1.0, 0.0)) <= 0.02 * R + 1e-9


def test_a_robot_leaves_its_base_station_s_collision_group_only_clear_of_it() -> None:
    """Catches a release reported for a robot still inside its base station's reach."""
    _, ctl = _world([], (0.0, 0.0))
    assert ctl.release(1, (0.1 * R, 0.0), (0.0, 0.0)) is False
    assert ctl.release(1, (3.0 * R, 0.0), (0.0, 0.0)) is True


@pytest.mark.parametrize(("off", "moves"), [(0.015, False), (0.025, True)])
def test_a_robot_within_a_fiftieth_of_a_radius_of_its_goal_has_arrived(off: float, moves: bool) -> None:
    """Catches an arrival tolerance other than 0.02 R (the motion rules' arrival): a
    robot 0.015 R from its goal has arrived and does not move; one 0.025 R away drives there."""
    _, ctl = _world([], (0.0, 0.0))
    res = ctl.test_drive(1, (off * R, 0.0), [])
    assert res.status == "arrived"
    assert (res.travelled > 0.0) is moves


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_robot_held_by_a_resting_robot_goes_round_it_on_its_target_s_side(side: float) -> None:
    """Catches steering round a resting body along something other than its tangent, or toward
    the wrong side: a robot driving home meets a parked robot head on; its target lies a little
    to the left (side +1) or right, so it slides round that side and gets there."""
    w, ctl = _world([], (0.0, 0.0))
    w.add_robot(2, *DiscRobot(R).build((0.4, 0.0), 0.0))
    pts = _track(ctl)
    target = (1.0, side * 0.05)
    assert ctl.drive_route(1, [target], 0.1) is True
    assert math.dist(w.position(1), target) <= 0.05 * R
    assert max(side * p[1] for p in pts) > 1.5 * R  # round the parked robot on that side
    assert math.dist(w.position(2), (0.4, 0.0)) < 1e-9  # the parked robot did not move


# -- several second chances at once ----------------------------------------------------------
TWO_CORRIDORS = [  # two corridors 1 m wide and 40 m long, 3 m apart (a wall between)
    *_ring([(-0.5, -0.5), (40.0, -0.5), (40.0, 0.5), (-0.5, 0.5)]),
    *_ring([(-0.5, 2.5), (40.0, 2.5), (40.0, 3.5), (-0.5, 3.5)]),
]


def _pair() -> tuple[World, Controller]:
    w = World(TWO_CORRIDORS, R)
    for rid, y in ((1, 0.0), (2, 3.0)):
        w.add_robot(rid, *DiscRobot(R).build((0.0, y), 0.0))
    return w, Controller(w, DiscRobot(R), RV)


def test_wall_drives_together_end_as_each_would_alone() -> None:
    """Mistake caught: drives of one step that share physics steps but not their state cleanly
    (one's touches or steps counted for the other, one ended by the other's end): a drive into
    each corridor's wall, together, ends where and as the same drive alone ends (the same path,
    to the last bit), its last link about to break."""
    a = math.radians(45.0)
    goal = {1: (0.97 * RV * math.cos(a), 0.97 * RV * math.sin(a))}
    goal[2] = (goal[1][0] * 0.5, 3.0 + goal[1][1])  # a steeper drive: it ends at another step
    alone = {}
    for rid in (1, 2):
        w, ctl = _pair()
        alone[rid] = ctl.wall_drive(rid, goal[rid], [w.position(rid)], hand=1)
    w, ctl = _pair()
    both = ctl.wall_drives([WallDrive(r, goal[r], [w.position(r)], None, 1) for r in (1, 2)])
    for rid, res in zip((1, 2), both, strict=True):
        assert res == alone[rid]
        assert res.status == "sight" and res.stalled
    assert len(both[0].path) != len(both[1].path)  # they ended at different steps


def test_a_driver_of_the_same_step_holds_no_link() -> None:
    """Mistake caught: a wall follower kept going by another driver of its step, which is on its
    way and not where the network stands: beside robot 2 (driving the other way, 0.6 m off),
    robot 1 still stops where its one link (its start) is about to break."""
    corridor = _ring([(-0.5, -0.5), (40.0, -0.5), (40.0, 1.5), (-0.5, 1.5)])
    w = World(corridor, R)
    w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), 0.0))
    w.add_robot(2, *DiscRobot(R).build((3.0, 0.6), 0.0))
    ctl = Controller(w, DiscRobot(R), RV)
    drives = [
        WallDrive(1, (10.0, -1.0), [(0.0, 0.0)], None, 1),
        WallDrive(2, (2.5, 1.4), [], None, 1),
    ]
    res = ctl.wall_drives(drives)[0]
    assert res.status == "sight"
    assert math.dist(w.position(1), (0.0, 0.0)) == pytest.approx(RV, abs=1.0 * R)


def test_retrace_all_brings_each_robot_back_as_retrace_does() -> None:
    """Mistake caught: a batch way back that mixes up whose way points are whose or gives up
    with the first robot home: both followers of the neck test come back to their starts."""
    walls = [((-5.0, 0.5), (5.0, 0.5)), ((3.0, 0.5 - 1.9 * R), (3.0, -3.0))]
    walls += [((-5.0, 10.5), (5.0, 10.5)), ((3.0, 10.5 - 1.9 * R), (3.0, 7.0))]
    w = World(walls, R)
    ctl = Controller(w, DiscRobot(R), RV)
    for rid, y in ((1, 0.0), (2, 10.0)):
        w.add_robot(rid, *DiscRobot(R).build((0.0, y), 0.0))
    res = ctl.wall_drives([WallDrive(r, (3.5, 2.0 + 10.0 * (r - 1)), [], None, 1) for r in (1, 2)])
    assert all(len(r.path) > 2 for r in res)
    assert ctl.retrace_all({1: res[0].path, 2: res[1].path}) == {1: True, 2: True}
    assert math.dist(w.position(1), (0.0, 0.0)) <= 1.0 * R
    assert math.dist(w.position(2), (0.0, 10.0)) <= 1.0 * R


def _chain(n: int, at_once: int) -> CoveragePlanner:
    """A planner on a file of n slots (slot 1 the base station), each seeing the next."""
    p = CoveragePlanner("swarmphys", directions=4, seed=3, second_chances_at_once=at_once)
    p.new_slot(base=True)
    for _ in range(n - 1):
        p.new_slot()
    b: dict[int, dict[int, float]] = {s: {} for s in range(1, n + 1)}
    for s in range(1, n):
        b[s][s + 1], b[s + 1][s] = 0.0, math.pi
    p.observe(b)
    return p


def _second_chances_of(p: CoveragePlanner) -> list[Expansion]:
    """Every first drive stopped by a wall; the first step of second chances."""
    while (step := p.next_round()) and all(e.follow == 0 for e in step):
        for e in step:
            p.reject(e.item, Outcome("wall", True))
    return step


@pytest.mark.parametrize("at_once", [1, 2, 8])
def test_a_step_takes_the_second_chances_whose_drives_run_apart(at_once: int) -> None:
    """Mistake caught: second chances of one step whose drivers or kept slots are the same or
    side by side (their drives could meet), or more than asked for: on a file of 12 slots, at
    most `at_once` of them, nearest the base first, no slot of one beside a slot of another;
    every waiting one left out of a step of fewer than `at_once` is beside a chosen one."""
    p = _chain(12, at_once)
    step = _second_chances_of(p)
    assert all(e.follow for e in step) and 1 <= len(step) <= at_once
    near = [beside(p.b, p.bases, [zone(e)]) for e in step]
    assert all(a.isdisjoint(b) for k, a in enumerate(near) for b in near[k + 1 :])
    hops = [p.hop[e.path[-1]] for e in step]
    assert hops == sorted(hops)
    if at_once == 8:
        assert [e.path[-1] for e in step] == [1, 5, 9]  # the file's first, fifth and ninth slots
        for item in p._open.waiting_items():
            mine = beside(p.b, p.bases, [zone(p._expansion(item, p._driver(item)))])
            assert any(mine & other for other in near)


def test_a_deferred_second_chance_waits_once_and_then_leads_a_step() -> None:
    """Mistake caught: a second chance deferred for ever (a run that never ends) or deferred into
    a step as an extra again (where it can be deferred again): the second deferral is refused,
    and it comes back once, as the first of a later step (when it is the nearest waiting)."""
    p = _chain(12, 8)
    step = _second_chances_of(p)
    later = step[1].item
    assert p.defer(later) and not p.defer(later)  # its drive met another: it waits
    for e in step:
        if e.item != later:
            p.reject(e.item, Outcome("stuck", True, stalled=True))
    firsts = []
    while step := p.next_round():
        assert all(e.item != later for e in step[1:])  # never an extra
        firsts.append(step[0].item)
        for e in step:
            p.reject(e.item, Outcome("stuck", True, stalled=True))
    assert firsts.count(later) == 1 and later in p.closed


@pytest.mark.parametrize("x0", [3.0 + 1.37 * k for k in range(12)])
def test_the_way_back_from_a_wall_is_one_straight_leg(x0: float) -> None:
    """Mistake caught: a way back that cannot cut straight to its start from where it slid along a
    wall (it stands at the sweep's distance from the wall, to a rounding error, and a sweep from
    a point in contact meets the wall at once even leading away) stops at every way point, R
    apart: up to three times the steps (at 4 of these 12 places along the wall)."""
    r, rv = 0.25, 5.0
    w = World([((0.0, 0.0), (100.0, 0.0))], r)
    w.add_robot(1, *DiscRobot(r).build((x0, 3.4), 0.0))
    ctl = Controller(w, DiscRobot(r), rv)
    res = ctl.wall_drive(1, (x0 + 0.5, -3.0), [], hand=1)  # stalls at the wall, follows it, gives up
    assert res.status == "stuck" and res.walled and len(res.path) > 10
    end, start, steps0 = w.position(1), res.path[0], w.steps
    assert ctl.retrace(1, res.path)
    assert math.dist(w.position(1), start) <= ctl.tolerance
    straight = math.dist(end, start) / (ctl.robot.max_speed(w.dt) * w.dt)  # at full speed
    assert w.steps - steps0 <= straight + 3  # (it slows down for the last step or two)
