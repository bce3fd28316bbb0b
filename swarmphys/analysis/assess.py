"""What a finished network achieved, on ground truth: the uncovered regions of free space
(saying what was missed), the area no robot could reach (9.3), the Voronoi hexagonality
(7.3.1) and the Betti numbers of the Rips complex against the floor's holes (a coverage
certificate without a map). Computed once per run, from true positions and the floor plan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import ndimage
from shapely.geometry import MultiPolygon, Polygon

from swarmphys.analysis.cells import outline
from swarmphys.analysis.homology import betti_numbers, floor_holes
from swarmphys.analysis.metrics import coverage_report, free_space
from swarmphys.analysis.reach import body_reach, coverable, robot_region
from swarmphys.analysis.voronoi import network_hexagonality
from swarmphys.scenario.spec import Point, Scenario

__all__ = ["FinalAnalysis", "UnreachedRegion", "analyse", "unreached_regions"]


@dataclass(frozen=True)
class UnreachedRegion:
    """A connected uncovered part of free space larger than a robot."""

    area: float  # m^2 (sample cells)
    at: Point  # a sample point inside it
    unreachable: float  # the part of it that no robot could see from anywhere it can get to
    rings: tuple[np.ndarray, ...]  # its outline in world coordinates, the outer ring first (for pictures)

    def as_json(self) -> dict[str, Any]:
        return {
            "area": round(self.area, 4),
            "at": [round(self.at[0], 4), round(self.at[1], 4)],
            "unreachable": round(self.unreachable, 4),
        }


@dataclass(frozen=True)
class FinalAnalysis:
    coverage: float  # coverage_fraction
    unreached: tuple[UnreachedRegion, ...]  # largest first
    unreachable_area: float  # free area no robot could see from where robots can get to
    coverage_reachable: float  # coverage of the rest of free space
    hexagonality: float | None
    betti: tuple[int, int]
    floor_holes: int

    def metrics(self) -> dict[str, Any]:
        """The state-file metrics (formats.md names: unreachable_area, hexagonality, betti, floor_holes)."""
        return {
            "unreached": [r.as_json() for r in self.unreached],
            "unreached_area": round(sum(r.area for r in self.unreached), 4),
            "unreachable_area": round(self.unreachable_area, 4),
            "coverage_reachable": round(self.coverage_reachable, 6),
            "hexagonality": None if self.hexagonality is None else round(self.hexagonality, 4),
            "betti": list(self.betti),
            "floor_holes": self.floor_holes,
        }


def unreached_regions(
    scn: Scenario,
    uncovered: np.ndarray,
    cell: float,
    unreachable: np.ndarray,
    free: Polygon | MultiPolygon | None = None,
) -> tuple[UnreachedRegion, ...]:
    """Uncovered sample points of the coverage grid (cell size `cell`, over free space's bounding
    box) grouped into 4-connected regions; those larger than a robot (pi R^2), largest first.
    `unreachable` marks the samples no robot could see; `free` is free space if at hand."""
    if not len(uncovered):
        return ()
    minx, miny = (free_space(scn) if free is None else free).bounds[:2]
    col = np.rint((uncovered[:, 0] - minx) / cell - 0.5).astype(np.int64)
    row = np.rint((uncovered[:, 1] - miny) / cell - 0.5).astype(np.int64)
    grid = np.zeros((row.max() + 1, col.max() + 1), dtype=bool)
    grid[row, col] = True
    labels, n = ndimage.label(grid)
    lab = labels[row, col]
    counts = np.bincount(lab, minlength=n + 1)
    lost = np.bincount(lab, weights=unreachable.astype(float), minlength=n + 1)
    robot = math.pi * scn.robot.radius**2
    out = []
    for k in np.flatnonzero(counts * cell * cell > robot):
        if k == 0:
            continue
        members = np.flatnonzero(lab == k)
        pts = uncovered[members]
        at = pts[np.argmin(np.linalg.norm(pts - pts.mean(axis=0), axis=1))]
        r0, c0 = row[members].min(), col[members].min()
        mask = labels[r0 : row[members].max() + 1, c0 : col[members].max() + 1] == k
        rings = tuple(
            np.column_stack([minx + cell * (c0 + r[:, 1] + 0.5), miny + cell * (r0 + r[:, 0] + 0.5)])
            for r in outline(mask)
        )
        area = float(counts[k]) * cell * cell
        out.append(UnreachedRegion(area, (float(at[0]), float(at[1])), float(lost[k]) * cell * cell, rings))
    return tuple(sorted(out, key=lambda r: -r.area))


def analyse(
    scn: Scenario, positions: np.ndarray, ids: list[int], edges: list[tuple[int, int]]
) -> FinalAnalysis:
    """The final figures of a network: positions (n, 2) of the alive robots, their ids (same
    order) and the neighbour pairs among them."""
    free = free_space(scn)  # computed once: every figure below needs it
    rep = coverage_report(scn, positions, free=free)
    # An uncovered point is out of reach (9.3) when no robot could see it from anywhere it can
    # get to, or when no robot's body can come within R of it (farther than 2R from every place
    # a robot centre can get to): the slivers between specks and the notches of ragged walls of
    # a raw map, which the grid check does not count among the reachable cells either.
    lost = np.zeros(0, bool)
    if len(rep.uncovered):
        region = robot_region(scn, free)
        lost = ~(coverable(scn, rep.uncovered, region) & body_reach(scn, rep.uncovered, region))
    unreachable = float(np.count_nonzero(lost)) * rep.cell * rep.cell
    reachable_samples = rep.n_samples - int(np.count_nonzero(lost))
    covered = rep.n_samples - len(rep.uncovered)
    return FinalAnalysis(
        coverage=rep.fraction,
        unreached=unreached_regions(scn, rep.uncovered, rep.cell, lost, free),
        unreachable_area=unreachable,
        coverage_reachable=covered / reachable_samples if reachable_samples > 0 else 0.0,
        hexagonality=network_hexagonality(scn, positions, free),
        betti=betti_numbers(ids, edges),
        floor_holes=floor_holes(scn, free),
    )
