"""Trading targets on the way (beyond the thesis; its corners are interchangeable, 10.2): a car
stuck behind cars that arrived first on its only way takes the spot of the nearest, that car
the spot of the next, and the last drives on to the stuck car's target.
"""

from __future__ import annotations

import math

from swarmphys.algorithms.roadmap import Roadmap
from swarmphys.phases.dispatch_plan import RoutePlanner

__all__ = ["CHAIN", "Trade", "find_trade"]

Point = tuple[float, float]
Trade = tuple[list[int], list[list[Point]]]  # the chain (the stuck car first), each one's new route

CHAIN = 3  # arrived cars at most in one trade of targets


def find_trade(
    planner: RoutePlanner,
    rid: int,
    here: Point,
    goal: Point,
    arrived: dict[int, Point],
    moving: frozenset[int],
) -> Trade | None:
    """A chain of up to CHAIN arrived cars (`arrived`: their spots), the nearest first: car rid
    (at `here`, bound for `goal`) drives to the spot of the first, which must lie on its way
    (nearer than its target), each to the spot of the next, and the last to `goal`. Every other
    car's way goes round rid, which stays where it is stuck until its new spot is free. None
    when no chain works."""
    paths: list[tuple[list[int], list[list[Point]]]] = [([rid], [])]
    for _ in range(CHAIN):
        longer = []
        for chain, legs in paths:
            x = chain[-1]
            at = here if x == rid else arrived[x]
            for y in sorted(arrived, key=lambda b: (math.dist(at, arrived[b]), b)):
                if y in chain:
                    continue
                ignore = moving | frozenset(chain[1:]) | {y}
                others = ignore - {rid}
                leg = planner.reroute(x, at, arrived[y], ignore if x == rid else others, into=y)
                if leg is None or (x == rid and Roadmap.length(here, leg) >= math.dist(here, goal)):
                    continue  # y's spot is not on the way (for rid: no nearer than its target)
                last = planner.reroute(y, arrived[y], goal, others)
                if last is not None:
                    return [*chain, y], [*legs, leg, last]
                longer.append(([*chain, y], [*legs, leg]))
        paths = longer
    return None
