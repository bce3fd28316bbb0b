"""Fence classification (8.1.2): which sides of an edge are open fence, which are obstacle,
from the bearings and the wall touches the slots remember."""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence

from swarmphys.algorithms.items import EdgeItem, Item
from swarmphys.algorithms.rips import Bearings, ccw_angle, is_fictitious_exception, uncovered_sides
from swarmphys.snapshot import EdgeKind

__all__ = ["WallMemory", "edge_kinds", "thesis_obstacle", "wall_dirs"]

# slot -> one entry per wall touch: {neighbour slot: the touch's bearing minus that neighbour's}
WallMemory = Mapping[int, Sequence[Mapping[int, float]]]


def wall_dirs(b: Bearings, memory: WallMemory, slot: int) -> list[float]:
    """The bearings (slot's frame now) of the wall touches `slot` remembers, each relative to
    the first neighbour it had that is still a neighbour (touches with none left are lost)."""
    bs = b[slot]
    out = []
    for memo in memory[slot]:  # each touch, relative to every neighbour it had
        ref = next((r for r in memo if r in bs), None)
        if ref is not None:
            out.append(bs[ref] + memo[ref])
    return out


def thesis_obstacle(b: Bearings, memory: WallMemory, a: int, c: int, side: int) -> bool:
    """An edge both of whose robots touched a wall on the same side is an obstacle edge.

    Fig. 9.1's caption says "obstacle with the same touch sensor"; sensor indices are in each
    robot's own frame, so two robots' indices cannot be compared: we read it as both robots
    touching a wall on this side of the edge, each judged against its bearing to the other."""
    ba, bc = b[a], b[c]

    def touched(node: int, other_bearing: float, want: int) -> bool:
        return any(
            (1 if ccw_angle(other_bearing, d) < math.pi else -1) == want for d in wall_dirs(b, memory, node)
        )

    return touched(a, ba[c], side) and touched(c, bc[a], -side)


def edge_kinds(
    b: Bearings,
    uncovered: Mapping[tuple[int, int], tuple[int, ...]],
    closed: Collection[Item],
    hop: Mapping[int, int],
    f_distance: int,
    tol: float,
) -> dict[tuple[int, int], int]:
    """Kind of every edge: fence (open side), obstacle (closed side), frozen (a fictitious
    exception of 8.1.4: both ends at most f_distance - 2 hops from a base) or normal.
    `uncovered` holds the uncovered sides already computed (others are computed here)."""
    out = {}
    for a, ns in b.items():
        for c in ns:
            if a >= c:
                continue
            unc = uncovered.get((a, c))
            if unc is None:
                unc = tuple(uncovered_sides(b, a, c, tol))
            if any(EdgeItem(a, c, x) not in closed for x in unc):
                out[(a, c)] = EdgeKind.FENCE
            elif unc:
                out[(a, c)] = EdgeKind.OBSTACLE
            elif a in hop and c in hop and is_fictitious_exception(hop[a], hop[c], f_distance):
                out[(a, c)] = EdgeKind.FROZEN
            else:
                out[(a, c)] = EdgeKind.NORMAL
    return out
