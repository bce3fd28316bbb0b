"""A coverage certificate without a map (de Silva and Ghrist): the Betti numbers of the Rips
complex of the network, to compare with the holes of the floor.

The complex is the flag complex of the neighbour graph up to its 2-simplices: vertices are
robots, edges pairs that see each other (within r_v, clear line of sight), triangles triples
that see each other pairwise. Only neighbour ids go in, so the robots could compute it
themselves; b0 = 1 and b1 = the floor's holes say that the network has no coverage hole.
"""

from __future__ import annotations

from collections.abc import Iterable

from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.ops import unary_union

from swarmphys.analysis.metrics import free_space
from swarmphys.scenario.spec import Scenario

__all__ = ["betti_numbers", "floor_holes"]


def betti_numbers(vertices: Iterable[int], edges: Iterable[tuple[int, int]]) -> tuple[int, int]:
    """(b0, b1) over Z2 of the 2-skeleton of the flag complex of the graph (gudhi)."""
    import gudhi

    st = gudhi.SimplexTree()
    for v in vertices:
        st.insert([int(v)])
    for a, b in edges:
        if a != b:
            st.insert([int(a), int(b)])
    if st.num_vertices() == 0:
        return (0, 0)
    st.expansion(2)
    st.compute_persistence(persistence_dim_max=True)  # all filtration values 0: plain homology
    betti = [*st.betti_numbers(), 0, 0]
    return (int(betti[0]), int(betti[1]))


def floor_holes(scn: Scenario, free: BaseGeometry | None = None) -> int:
    """Holes of the free space the base stations stand in: the obstacles (and free-standing
    barriers) that stand apart in it; obstacles touching the boundary or each other count as
    the one shape they make. `free` is the scenario's free space if at hand."""
    free = free_space(scn) if free is None else free
    if scn.barriers:  # a barrier is a wall of no thickness: cut it out with a hair's width
        minx, miny, maxx, maxy = free.bounds
        hair = 1e-7 * max(maxx - minx, maxy - miny, 1.0)
        free = free.difference(unary_union([LineString(b) for b in scn.barriers]).buffer(hair))
    parts = [p for p in getattr(free, "geoms", [free]) if isinstance(p, Polygon)]
    r = scn.robot.radius
    held = [p for p in parts if any(p.distance(Point(b)) < r for b in scn.base_stations)]
    return sum(len(p.interiors) for p in held)
