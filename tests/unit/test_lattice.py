"""The lattice of standing spots (algorithms/lattice.py) against exact geometry: a wall with one
slit in it, distances worked out from the segments alone (no constant of the module)."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.algorithms.lattice import Lattice

Point = tuple[float, float]
CLEARANCE = 0.21  # a car of R = 0.105 keeping 2 R
STEP = 0.042  # 0.4 R


def _to_segment(p: Point, a: Point, b: Point) -> float:
    ax, ay = b[0] - a[0], b[1] - a[1]
    den = ax * ax + ay * ay
    t = 0.0 if den == 0.0 else max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / den))
    return math.hypot(p[0] - a[0] - t * ax, p[1] - a[1] - t * ay)


def _segments_distance(p: Point, q: Point, a: Point, b: Point) -> float:
    """Distance between segments pq and ab: 0 when they cross, else the least of the four
    endpoint-to-segment distances."""

    def side(o: Point, u: Point, v: Point) -> float:
        return (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0])

    if side(p, q, a) * side(p, q, b) < 0 and side(a, b, p) * side(a, b, q) < 0:
        return 0.0
    return min(_to_segment(p, a, b), _to_segment(q, a, b), _to_segment(a, p, q), _to_segment(b, p, q))


def _slit(gap: float) -> list[tuple[Point, Point]]:
    """A wall along x = 0 from y = -3 to y = 3 with a slit `gap` wide centred on y = 0."""
    return [((0.0, gap / 2), (0.0, 3.0)), ((0.0, -3.0), (0.0, -gap / 2))]


def _clear_fn(walls: list[tuple[Point, Point]]):  # type: ignore[no-untyped-def]
    def clear(p: Point, q: Point) -> bool:
        return all(_segments_distance(p, q, a, b) >= CLEARANCE for a, b in walls)

    return clear


def _lattice(walls: list[tuple[Point, Point]]) -> Lattice:
    clear = _clear_fn(walls)
    return Lattice(lambda p: clear(p, p), STEP, (-1.5, -2.0), (1.5, 2.0))


def test_a_slanted_leg_through_a_slit_is_refused_but_the_lattice_threads_it() -> None:
    """Catches a lattice that never finds the slit: the straight leg from (-1, 0.8) to (1, 0.8)
    meets the wall, and the roadmap has no node in the slit. A slit 2 * 0.21 + 2 * 0.042 m wide
    holds a band of spots; the route dips through it, every leg keeping the clearance."""
    walls = _slit(2 * CLEARANCE + 2 * STEP)
    clear = _clear_fn(walls)
    start, goal = (-1.0, 0.8), (1.0, 0.8)
    assert not clear(start, goal)
    route = _lattice(walls).route(start, goal, clear)
    assert route is not None and route[-1] == goal
    pts = [start, *route]
    crossing = [
        (p, q) for p, q in itertools.pairwise(pts) if (p[0] < 0.0) != (q[0] < 0.0) or 0.0 in (p[0], q[0])
    ]
    assert crossing  # it goes through the wall's line, so through the slit
    # short lattice legs are joined unlooked: they may graze the wall by (step / 2)^2 / (2 c) at most
    graze = STEP**2 / CLEARANCE
    for p, q in itertools.pairwise(pts):
        assert min(_segments_distance(p, q, a, b) for a, b in walls) >= CLEARANCE - graze


def test_a_slit_narrower_than_the_car_s_band_has_no_route() -> None:
    """Catches a lattice that squeezes through: a slit of 2 * 0.21 - 0.01 m leaves no spot where
    the car keeps its clearance, and the box holds no way round."""
    walls = _slit(2 * CLEARANCE - 0.01)
    assert _lattice(walls).route((-1.0, 0.0), (1.0, 0.0), _clear_fn(walls)) is None


@settings(max_examples=12, deadline=None)
@given(
    extra=st.floats(1.01 * STEP, 0.3),
    y0=st.floats(-1.5, 1.5),
    y1=st.floats(-1.5, 1.5),
)
def test_any_slit_wider_than_the_band_plus_a_step_is_threaded(extra: float, y0: float, y1: float) -> None:
    """Property: whenever the slit leaves a band wider than one step, a route exists from any
    start to any goal on either side, and each of its legs keeps the clearance (up to the graze
    of an unlooked lattice leg)."""
    walls = _slit(2 * CLEARANCE + extra)
    clear = _clear_fn(walls)
    start, goal = (-1.0, y0), (1.0, y1)
    route = _lattice(walls).route(start, goal, clear)
    assert route is not None and route[-1] == goal
    pts = [start, *route]
    for p, q in itertools.pairwise(pts):
        assert min(_segments_distance(p, q, a, b) for a, b in walls) >= CLEARANCE - STEP**2 / CLEARANCE


def test_a_spot_outside_the_box_is_never_used() -> None:
    """Catches a box that does not bound the search: with the slit closed and the wall ending at
    y = 3, the way round lies outside the box (|y| <= 2) and is not taken."""
    walls = [((0.0, -3.0), (0.0, 3.0))]
    assert _lattice(walls).route((-1.0, 0.0), (1.0, 0.0), _clear_fn(walls)) is None
    wide = Lattice(lambda p: _clear_fn(walls)(p, p), 0.1, (-1.5, -4.0), (1.5, 4.0))
    assert wide.route((-1.0, 0.0), (1.0, 0.0), _clear_fn(walls)) is not None


def test_a_step_that_is_not_positive_is_refused() -> None:
    """Catches a lattice built with step 0 (an endless loop of spots at one point)."""
    with pytest.raises(ValueError, match="step must be positive"):
        Lattice(lambda p: True, 0.0, (0.0, 0.0), (1.0, 1.0))


def test_a_goal_closer_to_a_wall_than_the_clearance_is_reached_from_the_spots_round_it() -> None:
    """Catches a lattice that only joins a goal to the spots right next to it: a car's spot
    0.10 m from a wall (where the car that stood there had that little room) has no spot within
    two steps where the full clearance fits; the legs that end there keep 0.09 m, and the
    lattice finds one from farther round."""
    wall = [((-3.0, 0.0), (3.0, 0.0))]
    full = _clear_fn(wall)
    goal = (0.3, 0.10)

    def clear(p: Point, q: Point) -> bool:
        if goal in (p, q):
            return all(_segments_distance(p, q, a, b) >= 0.09 for a, b in wall)
        return full(p, q)

    lattice = Lattice(lambda p: full(p, p), STEP, (-1.5, -2.0), (1.5, 2.0))
    route = lattice.route((-0.5, 0.8), goal, clear)
    assert route is not None and route[-1] == goal


def test_the_box_s_edge_spots_count() -> None:
    """Catches a box that leaves out its own edge: a box one spot high (lo y = hi y = 0) or one
    spot wide still holds that row or column, and a route runs along it."""
    clear = _clear_fn([])
    row = Lattice(lambda p: clear(p, p), 0.1, (-1.0, 0.0), (1.0, 0.0))
    assert row.route((-1.0, 0.0), (1.0, 0.0), lambda p, q: math.dist(p, q) < 0.25) is not None
    column = Lattice(lambda p: clear(p, p), 0.1, (0.0, -1.0), (0.0, 1.0))
    assert column.route((0.0, -1.0), (0.0, 1.0), lambda p, q: math.dist(p, q) < 0.25) is not None


def test_the_route_takes_the_nearer_of_two_slits() -> None:
    """Catches a search that does not add up distances (Dijkstra with a wrong sign): with a slit
    level with start and goal and another 1.5 m below, the route goes through the first, about
    2 m long, not round by the second (over 3.5 m). Legs are short looks so the route keeps the
    lattice's shape."""
    gap = 2 * CLEARANCE + 3 * STEP
    walls = [
        ((0.0, gap / 2), (0.0, 3.0)),
        ((0.0, -1.5 + gap / 2), (0.0, -gap / 2)),
        ((0.0, -3.0), (0.0, -1.5 - gap / 2)),
    ]
    clear = _clear_fn(walls)

    def short(p: Point, q: Point) -> bool:
        return math.dist(p, q) <= 2.5 * STEP and clear(p, q)

    route = _lattice(walls).route((-1.0, 0.0), (1.0, 0.0), short)
    assert route is not None
    length = sum(math.dist(p, q) for p, q in itertools.pairwise([(-1.0, 0.0), *route]))
    assert length < 2.2


def test_each_spot_is_joined_to_its_eight_neighbours() -> None:
    """Catches a lattice missing a direction (a step table without -1 in x): where a leg may only
    be shorter than half a step (start and goal join their own spot alone), the spot at the
    origin reaches each of its eight neighbours, in a box two spots wide on either side of it
    (so that no detour through a third column exists)."""
    step = 0.1

    def own(p: Point, q: Point) -> bool:
        return math.dist(p, q) < 0.5 * step

    for side in (-1, 1):
        box = Lattice(lambda p: True, step, (min(0, side) * step, -step), (max(0, side) * step, step))
        for dy in (-1, 0, 1):
            for dx in (0, side):
                if (dx, dy) != (0, 0):
                    assert box.route((0.0, 0.0), (dx * step, dy * step), own) is not None, (dx, dy)
