"""Routes round walls (beyond the thesis, 10.2): the roadmap, the world's look along a leg, and a
car driven through the physics round a pillar."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, Polygon

from swarmphys.algorithms.roadmap import Roadmap, link_midpoints
from swarmphys.bodies.car import Car, FrontWheeledCar
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.car_follow import CarFollower
from swarmphys.control.car_law import LawParams, Odometry
from swarmphys.control.drives import Controller
from swarmphys.world.physics import World

R = 0.25
MODEL = FrontWheeledCar.for_robot(R)
PARAMS = LawParams(MODEL.wheelbase, MODEL.max_speed, MODEL.max_reverse)
ROOM = [(0.0, 0.0), (10.0, 0.0), (10.0, 6.0), (0.0, 6.0)]
PILLAR = [(4.0, 1.5), (6.0, 1.5), (6.0, 4.5), (4.0, 4.5)]
SHAPE = Polygon(PILLAR)


def _walls() -> list:
    segs = []
    for poly in (ROOM, PILLAR):
        segs += [(poly[k], poly[(k + 1) % len(poly)]) for k in range(len(poly))]
    return segs


def _shapely_clear(a, b, radius: float) -> bool:
    """Independent oracle: a disc swept from a to b keeps clear of the pillar and the room's walls."""
    swept = (LineString([a, b]) if a != b else Point(a)).buffer(radius)
    room = Polygon(ROOM).exterior
    return not swept.intersects(SHAPE) and not swept.intersects(room)


@settings(max_examples=200, deadline=None)
@given(
    st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 5.5)), st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 5.5))
)
def test_world_look_along_a_leg_matches_geometry(a, b) -> None:
    if SHAPE.contains(Point(a)) or SHAPE.contains(Point(b)):
        return  # a disc wholly inside the closed pillar meets no wall segment: no claim there
    radius = 2 * R
    swept = LineString([a, b]) if a != b else Point(a)
    gap = min(swept.distance(Polygon(ROOM).exterior), swept.distance(SHAPE))
    if abs(gap - radius) < 1e-6:
        return  # grazing: either answer is right
    assert World(_walls(), R).path_clear(a, b, radius) == _shapely_clear(a, b, radius)


def test_world_gap_to_walls_and_robots() -> None:
    w = World(_walls(), R)
    w.add_robot(1, *DiscRobot(R).build((2.0, 3.0), 0.0))
    w.add_robot(2, *DiscRobot(R).build((2.0, 4.0), 0.0))
    assert w.gap(1, (2.0, 3.0), 5.0) == pytest.approx(1.0 - 2 * R)  # to robot 2's body
    assert w.gap(1, (2.0, 3.0), 5.0, ignore=frozenset({2})) == pytest.approx(2.0 - R)  # to the pillar
    assert w.gap(1, (1.0, 1.0), 0.3) == pytest.approx(0.3)  # nothing within reach


def _network():
    """Robots standing round the pillar (as coverage leaves them) and their links."""
    robots = {1: (2.0, 5.2), 2: (5.0, 5.3), 3: (8.0, 5.2), 4: (2.0, 0.8), 5: (5.0, 0.7), 6: (8.0, 0.8)}
    links = [(1, 2), (2, 3), (4, 5), (5, 6), (1, 4), (3, 6)]
    return robots, links


def test_roadmap_route_goes_round_the_pillar() -> None:
    robots, links = _network()

    def clear(a, b) -> bool:
        return _shapely_clear(a, b, 2 * R)

    roadmap = Roadmap(link_midpoints(robots, links), clear, 5.0)
    start, goal = (2.5, 3.0), (7.5, 3.0)
    assert not clear(start, goal)
    route = roadmap.route(start, goal)
    assert route is not None and route[-1] == goal and len(route) >= 2
    legs = [start, *route]
    assert all(clear(a, b) for a, b in itertools.pairwise(legs))
    assert roadmap.route(start, (5.0, 3.0)) is None  # inside the pillar: no clear leg reaches it
    assert roadmap.route(start, (3.0, 2.0)) == [(3.0, 2.0)]  # in sight: straight there


def _drive(route, start, heading, guard: bool, seconds: float = 60.0):
    w = World(_walls(), R)
    w.add_robot(1, *DiscRobot(R).build(start, heading))
    w.set_driven(1, True)
    car = Car(w, 1, MODEL)
    ctl = CarFollower(MODEL, "heuristic", PARAMS, route, switch=2 * R, dt=w.dt, margin=0.3 * R)
    prev, walls = (start[0], start[1], heading), 0
    for _ in range(round(seconds / w.dt)):
        x, y = w.position(1)
        th = w.angle(1)
        o = Odometry(x, y, th, (x - prev[0]) / w.dt, (y - prev[1]) / w.dt, (th - prev[2]) / w.dt, car.speed)
        if ctl.arrived(o):
            break
        prev = (x, y, th)

        def look(points, x=x, y=y, th=th):
            c, s = math.cos(th), math.sin(th)
            return min(w.gap(1, (x + c * px - s * py, y + s * px + c * py), 4 * R) for px, py in points)

        car.command(*ctl.command(o, car.gamma, look if guard else None))
        press = w.pressed(1)
        w.step()
        car.settle()
        walls += sum(t.kind == "wall" for t in w.drain_touches()) + (
            press is not None and press.kind == "wall"
        )
    return w.position(1), walls


def test_a_car_routed_round_a_pillar_reaches_its_target_without_touching() -> None:
    robots, links = _network()
    w = World(_walls(), R)
    roadmap = Roadmap(link_midpoints(robots, links), lambda a, b: w.path_clear(a, b, 2 * R), 5.0)
    start, goal = (2.5, 3.0), (7.5, 3.0)
    route = roadmap.route(start, goal)
    assert route is not None and len(route) >= 2
    end, walls = _drive(route, start, math.pi / 2, guard=True)
    assert math.dist(end, goal) <= MODEL.wheelbase
    assert walls == 0


def test_straight_at_it_the_thesis_car_hits_the_pillar() -> None:
    """10.2: without a route the law drives into the pillar and stays there."""
    end, walls = _drive([(7.5, 3.0)], (2.5, 3.0), 0.0, guard=False, seconds=20.0)
    assert walls >= 1
    assert end[0] < 4.0  # held on the near side of the pillar


def _blocked_by_wall(a, b) -> bool:
    """A straight leg is clear unless it crosses the wall from (-1, 1) to (1.5, 1)."""
    return not LineString([a, b]).intersects(LineString([(-1.0, 1.0), (1.5, 1.0)]))


def test_a_route_is_pulled_tight_from_each_waypoint_to_the_farthest_clear_one() -> None:
    """Catches a route that is not pulled tight (a waypoint kept though the leg past it is
    clear), or that judges a later leg by the start's own rule: round the end of a wall from S
    to G through a chain of short legs, the tight route is B, D, G (worked out by hand: S-D and
    B-G cross the wall, S-B and B-D and D-G do not)."""
    S, G = (0.0, 0.0), (0.0, 2.0)
    A, B, C, D = (1.0, 0.2), (2.0, 0.5), (2.0, 1.5), (1.0, 1.8)
    rm = Roadmap([A, B, C, D], _blocked_by_wall, max_leg=1.2)
    assert rm.route(S, G) == [B, D, G]
    # a start allowed one more leg (S-C, say a car that may back off a wall) uses it, and only
    # from the start: from C the roadmap's own rule goes on to G
    start_clear = lambda p, q: _blocked_by_wall(p, q) or (p == S and q == C)  # noqa: E731
    assert rm.route(S, G, start_clear) == [C, G]
    assert Roadmap.length(S, [B, D, G]) == pytest.approx(math.dist(S, B) + math.dist(B, D) + math.dist(D, G))
    # no chain of legs within 1.2 of each other: no route
    assert Roadmap([B, C], _blocked_by_wall, max_leg=1.2).route(S, G) is None


def test_a_target_moves_round_its_circle_as_far_as_the_opposite_side() -> None:
    """Catches a circle search that stops short of half a turn (the point straight across from
    the start is the last one tried) or tries one side only: a target that fits only on the far
    side of the event is found there; the nearest fitting point either way round comes first."""
    from swarmphys.algorithms.targets import circle_search

    centre, radius, start = (1.0, 1.0), 2.0, (3.0, 1.0)  # start at angle 0
    opposite = circle_search(centre, radius, start, lambda p: p[0] < -0.99999)
    assert opposite == pytest.approx((-1.0, 1.0), abs=1e-9)
    # 10 degrees clockwise fits, and 12 counter-clockwise: the clockwise one is nearer in angle
    cw, ccw = math.radians(-10.0), math.radians(12.0)

    def fits(p) -> bool:
        a = math.atan2(p[1] - centre[1], p[0] - centre[0])
        return abs(a - cw) < 1e-6 or abs(a - ccw) < 1e-6

    got = circle_search(centre, radius, start, fits)
    assert got == pytest.approx((centre[0] + radius * math.cos(cw), centre[1] + radius * math.sin(cw)))
    assert circle_search(centre, radius, start, lambda p: False) is None


def test_a_robot_exactly_at_the_arrival_tolerance_of_its_last_point_is_home_and_stays() -> None:
    """Catches a tightened arrival test on a route: a robot 0.02 R (the arrival tolerance) from
    the route's only point is there already; it reports success without moving."""
    w = World([((-5.0, -5.0), (5.0, -5.0))], R)
    home = (0.0, 0.0)
    start = (0.02 * R, 0.0)  # exactly 0.02 R east of it (at the origin no rounding blurs it)
    w.add_robot(1, *DiscRobot(R).build(start, 0.0))
    ctl = Controller(w, DiscRobot(R), 5.0)
    assert ctl.drive_route(1, [home], near=R)
    assert w.position(1) == start
