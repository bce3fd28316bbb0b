"""Vietoris-Rips complex and fence sides from neighbour lists and bearings only (8.1.1, 8.1.2).

`Bearings` maps every node to {neighbour: bearing of that neighbour in the node's own frame}.
Nothing here knows a coordinate: sides come from the sign of angles a node measures itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

__all__ = [
    "Bearings",
    "FenceSubcomplex",
    "Gap",
    "RipsComplex",
    "angular_gaps",
    "ccw_angle",
    "covered_sides",
    "fence_sides",
    "fence_subcomplex",
    "is_fictitious_exception",
    "next_neighbour",
    "rips_complex",
    "side_of",
    "uncovered_sides",
]

Bearings = Mapping[int, Mapping[int, float]]
_TWO_PI = 2.0 * math.pi
_EPS = 1e-9


def ccw_angle(frm: float, to: float) -> float:
    """Counter-clockwise angle from bearing `frm` to bearing `to`, in [0, 2 pi)."""
    return (to - frm) % _TWO_PI


@dataclass(frozen=True)
class RipsComplex:
    """The 0-, 1- and 2-simplices R0, R1, R2 of R_{r_v} (Algorithm 2)."""

    vertices: frozenset[int]
    edges: frozenset[tuple[int, int]]
    triangles: frozenset[tuple[int, int, int]]


def rips_complex(adj: Mapping[int, Iterable[int]]) -> RipsComplex:
    """computeRipsComplex (Algorithm 2): vertices, neighbour pairs and neighbour triples."""
    nbrs = {i: set(ns) for i, ns in adj.items()}
    edges = {(min(i, j), max(i, j)) for i, ns in nbrs.items() for j in ns}
    tris: set[tuple[int, int, int]] = set()
    for i, j in edges:
        for k in nbrs[i] & nbrs[j]:
            a, b, c = sorted((i, j, k))
            tris.add((a, b, c))
    return RipsComplex(frozenset(nbrs), frozenset(edges), frozenset(tris))


def side_of(b: Bearings, i: int, j: int, k: int, tol: float = _EPS) -> int:
    """+1 if k lies counter-clockwise of the ray i->j as seen from i, -1 clockwise, 0 collinear
    (within `tol` radians of the line: with noisy bearings a near-collinear k covers no side)."""
    a = ccw_angle(b[i][j], b[i][k])
    if a < tol or abs(a - math.pi) < tol or a > _TWO_PI - tol:
        return 0  # a degenerate 2-simplex covers neither side (8.1.3)
    return 1 if a < math.pi else -1


def covered_sides(b: Bearings, i: int, j: int, tol: float = _EPS) -> set[int]:
    """The sides (+1 left of i->j, -1 right) of edge {i, j} that carry a 2-simplex (Fig. 8.1)."""
    common = b[i].keys() & b[j].keys()
    return {s for k in common if (s := side_of(b, i, j, k, tol)) != 0}


def uncovered_sides(b: Bearings, i: int, j: int, tol: float = _EPS) -> list[int]:
    """Sides of edge {i, j}, seen from i, with no 2-simplex on them."""
    cov = covered_sides(b, i, j, tol)
    return [s for s in (1, -1) if s not in cov]


def fence_sides(b: Bearings, tol: float = _EPS) -> set[tuple[int, int, int]]:
    """Every (i, j, side) with i < j whose side has no 2-simplex: the raw fence of 8.1.2."""
    out: set[tuple[int, int, int]] = set()
    for i, ns in b.items():
        for j in ns:
            if i < j:
                out.update((i, j, s) for s in uncovered_sides(b, i, j, tol))
    return out


def next_neighbour(b: Bearings, i: int, j: int, direction: int) -> tuple[int, float] | None:
    """The first neighbour of i met turning from j (counter-clockwise if direction=+1) and the angle."""
    best: tuple[int, float] | None = None
    for k, bk in b[i].items():
        if k == j:
            continue
        a = ccw_angle(b[i][j], bk) if direction > 0 else ccw_angle(bk, b[i][j])
        if a > _EPS and (best is None or a < best[1]):
            best = (k, a)
    return best


@dataclass(frozen=True)
class Gap:
    """An angular wedge around a node, from neighbour `start` counter-clockwise over `width` rad,
    that no 2-simplex fills; `start` is None for a node with no neighbours (width 2 pi)."""

    node: int
    start: int | None
    end: int | None
    width: float


def angular_gaps(b: Bearings, i: int, tol: float = _EPS) -> list[Gap]:
    """Wedges between angularly consecutive neighbours of i that are not 2-simplices (a wedge
    within `tol` of pi is a degenerate 2-simplex and counts as a gap)."""
    ns = sorted(b[i], key=lambda k: b[i][k] % _TWO_PI)
    if not ns:
        return [Gap(i, None, None, _TWO_PI)]
    if len(ns) == 1:
        return [Gap(i, ns[0], ns[0], _TWO_PI)]
    gaps = []
    for a, c in zip(ns, ns[1:] + ns[:1], strict=True):
        w = ccw_angle(b[i][a], b[i][c])
        if w <= tol:
            continue
        if w >= math.pi - tol or c not in b[a]:
            gaps.append(Gap(i, a, c, w))
    return gaps


def is_fictitious_exception(hop_i: int, hop_j: int, f_distance: int) -> bool:
    """8.1.4: an edge whose nodes are both at most f_distance - 2 hops from the base is not tested."""
    return hop_i <= f_distance - 2 and hop_j <= f_distance - 2


@dataclass(frozen=True)
class FenceSubcomplex:
    """Algorithm 3's output: fence sides F, obstacle sides O and the exception edges E."""

    fence: frozenset[tuple[int, int, int]]
    obstacle: frozenset[tuple[int, int, int]]
    exceptions: frozenset[tuple[int, int]]


def fence_subcomplex(
    b: Bearings,
    is_obstacle: Callable[[int, int, int], bool],
    hop: Mapping[int, int] | None = None,
    f_distance: int | None = None,
    tol: float = _EPS,
) -> FenceSubcomplex:
    """fenceSubcomplex (Algorithm 3): every uncovered side of an edge that is not an exception
    goes to O if `is_obstacle(i, j, side)` (tried and blocked, or touching a wall) else to F.

    With hop labels and f_distance, edges deep inside the network are fictitious exceptions
    (8.1.4) and are not examined at all: the frontier-only computation.
    """
    fence: set[tuple[int, int, int]] = set()
    obstacle: set[tuple[int, int, int]] = set()
    exceptions: set[tuple[int, int]] = set()
    for i, ns in b.items():
        for j in ns:
            if i >= j:
                continue
            if (
                hop is not None
                and f_distance is not None
                and i in hop
                and j in hop
                and is_fictitious_exception(hop[i], hop[j], f_distance)
            ):
                exceptions.add((i, j))
                continue
            for s in uncovered_sides(b, i, j, tol):
                (obstacle if is_obstacle(i, j, s) else fence).add((i, j, s))
    return FenceSubcomplex(frozenset(fence), frozenset(obstacle), frozenset(exceptions))
