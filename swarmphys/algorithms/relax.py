"""Relaxing the mesh where two base stations' networks meet (9.4: "hexagonal packing is not
guaranteed in the junction ... This can be solved by adopting a mesh/graph relaxing policy").

From bearings alone a robot knows the shape, not the size, of every 2-simplex it belongs to:
its own angle and the angles its two neighbours measure fix the triangle up to scale (law of
sines). Chaining the triangles around it gives its neighbours' places in its own frame, in units
of the distance to one of them. The relaxed place is where the distances to the neighbours are
closest to the typical edge length among them (springs of one rest length, the hexagonal
lattice's); the robot moves part of the way there.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from swarmphys.algorithms.rips import Bearings, ccw_angle

__all__ = ["RelaxMove", "local_shape", "relax_move", "spread"]


def _angle(b: Bearings, at: int, u: int, v: int) -> float:
    """The unsigned angle at `at` between its neighbours u and v, in [0, pi]."""
    a = ccw_angle(b[at][u], b[at][v])
    return min(a, 2.0 * math.pi - a)


def local_shape(b: Bearings, s: int) -> tuple[dict[int, np.ndarray], list[float]] | None:
    """Neighbours of s in s's frame, in units of the distance to the first one reached, and the
    lengths (same unit) of the links among them; None when no 2-simplex holds s."""
    ns = sorted(b[s])
    dist: dict[int, float] = {}
    edges: list[float] = []
    for j0 in ns:
        if any(k in b[j0] for k in ns):
            dist[j0] = 1.0
            break
    if not dist:
        return None
    queue = deque(dist)
    while queue:
        j = queue.popleft()
        for k in ns:
            if k == j or k not in b[j] or s not in b[k] or j not in b[k]:
                continue
            aj, ak, a_s = _angle(b, j, s, k), _angle(b, k, s, j), _angle(b, s, j, k)
            if min(aj, ak, a_s) < 1e-6:
                continue  # a degenerate triangle fixes no ratio
            edges.append(dist[j] * math.sin(a_s) / math.sin(ak))
            if k not in dist:
                dist[k] = dist[j] * math.sin(aj) / math.sin(ak)  # law of sines: |sk| / |sj|
                queue.append(k)
    pts = {k: d * np.array([math.cos(b[s][k]), math.sin(b[s][k])]) for k, d in dist.items()}
    return pts, edges


def spread(b: Bearings, s: int) -> float | None:
    """Coefficient of variation of s's distances to its neighbours (scale-free; 0 in a lattice)."""
    shape = local_shape(b, s)
    if shape is None or len(shape[0]) < 2:
        return None
    d = np.array([np.linalg.norm(p) for p in shape[0].values()])
    return float(d.std() / d.mean())


@dataclass(frozen=True)
class RelaxMove:
    """Move from s along `bearing` (its own frame) by `length` times its distance to `ref`."""

    s: int
    ref: int
    bearing: float
    length: float


def relax_move(b: Bearings, s: int, step: float = 0.5, cap: float = 0.25) -> RelaxMove | None:
    """The move toward the place whose distances to s's neighbours best match the median link
    length among them (a few gradient steps on the spring energy), `step` of the way, at most
    `cap` link lengths; None when s cannot tell its neighbourhood's shape."""
    shape = local_shape(b, s)
    if shape is None or len(shape[0]) < 3 or not shape[1]:
        return None
    pts, edges = shape
    ref = next(iter(pts))
    rest = float(np.median(edges))
    p = np.array(list(pts.values()))
    x = np.zeros(2)
    for _ in range(50):
        d = p - x
        r = np.linalg.norm(d, axis=1)
        grad = -((r - rest) / np.maximum(r, 1e-12))[:, None] * d
        x = x - 0.25 * grad.mean(axis=0) * 2.0
    move = step * x
    n = float(np.linalg.norm(move))
    if n < 1e-3 * rest:
        return None
    if n > cap * rest:
        move *= cap * rest / n
        n = cap * rest
    return RelaxMove(s, ref, math.atan2(move[1], move[0]), n)
