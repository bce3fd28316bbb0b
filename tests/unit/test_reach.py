"""Tests of swarmphys.analysis.reach: where robots can stand to see a point."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree
from shapely.geometry import box

from swarmphys.analysis.reach import _stand_points

R_V = 1.0
SPACING = 0.125  # exact in binary, so the grid's columns fall where the hand count says
HALF_DIAGONAL = SPACING * math.sqrt(0.5)  # the farthest any point of a square grid is from it


def _probes(centre: tuple[float, float], radius: float, step: float = 0.05) -> np.ndarray:
    """A lattice of points (step `step`) within `radius` of `centre`."""
    k = np.arange(-radius, radius + step, step)
    xx, yy = np.meshgrid(centre[0] + k, centre[1] + k)
    p = np.column_stack([xx.ravel(), yy.ravel()])
    return p[np.hypot(p[:, 0] - centre[0], p[:, 1] - centre[1]) <= radius]


def test_stand_points_fill_the_whole_disc_of_sight_round_a_point() -> None:
    """Catches the stand-point grid stopping short of the far side (right or top) of the window
    round the points to be seen: in a 10 x 10 region, round one point at its centre, every
    place within r_v - 0.75 spacing of it (0.906 m) has a stand point within half a grid
    diagonal (0.088 m). A grid ending a column early leaves (0.9, 0) 0.15 m from the nearest."""
    region = box(-5.0, -5.0, 5.0, 5.0)
    near = np.array([[0.0, 0.0]])
    stands = _stand_points(region, SPACING, near, R_V)
    assert (np.hypot(stands[:, 0], stands[:, 1]) <= R_V + 1e-9).all()
    probes = _probes((0.0, 0.0), R_V - 0.75 * SPACING)
    gap, _ = cKDTree(stands).query(probes)
    assert gap.max() <= HALF_DIAGONAL + 1e-9, probes[np.argmax(gap)]
