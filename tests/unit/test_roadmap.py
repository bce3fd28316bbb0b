"""The roadmap of link midpoints (algorithms/roadmap.py) on points placed by hand."""

from __future__ import annotations

import math

from swarmphys.algorithms.roadmap import Roadmap

Point = tuple[float, float]
LEG = 5.0  # the longest leg, r_v


def _short(a: Point, b: Point) -> bool:
    """A look that sees no farther than LEG (and lets everything that near through)."""
    return math.dist(a, b) <= LEG + 1e-9


def test_legs_exactly_the_longest_allowed_are_joined() -> None:
    """Catches a strict comparison where the roadmap joins legs of at most r_v: start, two
    waypoints and goal lie 5 apart in a row along (3, 4) (3-4-5 triangles, exact in floats),
    and the only route takes those three legs of exactly r_v."""
    start, a, b, goal = (-3.0, -4.0), (0.0, 0.0), (3.0, 4.0), (6.0, 8.0)
    assert [math.dist(p, q) for p, q in ((start, a), (a, b), (b, goal))] == [LEG, LEG, LEG]
    assert Roadmap([a, b], _short, LEG).route(start, goal) == [a, b, goal]
