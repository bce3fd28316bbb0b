"""The Voronoi partition of a final network, drawn as the thesis draws it (Figs. 8.8 and 9.3b):
each robot's cell clipped to free space, six-sided interior cells told apart from the others.

Reads the scenario, a snapshot and the cells (swarmphys.analysis.voronoi); changes nothing.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from shapely.geometry import MultiPolygon, Polygon

from swarmphys.render._pg import pygame_module
from swarmphys.render.draw import COLORS, FrameRenderer
from swarmphys.render.video import save_png

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.analysis.voronoi import VoronoiCell
    from swarmphys.scenario.spec import Scenario
    from swarmphys.snapshot import Snapshot

__all__ = ["CELL_COLORS", "render_voronoi", "render_voronoi_png"]

CELL_COLORS = {
    "hexagon": (186, 228, 179),  # interior cell with six sides
    "other": (253, 208, 162),  # interior cell with another number of sides
    "boundary": (228, 228, 228),  # cell cut by a wall
    "edge": (90, 90, 90),
    "robot": (20, 20, 20),
}


def _polygons(geom: Polygon | MultiPolygon) -> list[Polygon]:
    return [g for g in getattr(geom, "geoms", [geom]) if isinstance(g, Polygon) and not g.is_empty]


def render_voronoi(
    scn: Scenario, snapshot: Snapshot, cells: list[VoronoiCell], size: tuple[int, int] = (960, 720)
) -> Any:
    """A pygame Surface: the floor, every cell filled by kind and outlined, the robots as dots."""
    pg = pygame_module()
    fr = FrameRenderer(scn, size=size)
    surf = fr._background.copy()
    for c in cells:
        kind = "boundary" if not c.interior else ("hexagon" if c.sides == 6 else "other")
        for poly in _polygons(c.polygon):
            outer = fr.world_to_screen_array(np.asarray(poly.exterior.coords)).tolist()
            if len(outer) >= 3:
                pg.draw.polygon(surf, CELL_COLORS[kind], outer)
                pg.draw.polygon(surf, CELL_COLORS["edge"], outer, 1)
    fr._draw_walls(surf)
    alive = np.asarray(snapshot.alive, dtype=bool).reshape(-1)
    pos = fr.world_to_screen_array(np.asarray(snapshot.positions, dtype=float).reshape(-1, 2))
    dot = max(2, round(fr.length_to_pixels(snapshot.radius)))
    for (x, y), ok in zip(pos.tolist(), alive.tolist(), strict=True):
        pg.draw.circle(surf, CELL_COLORS["robot"] if ok else COLORS["failed"], (x, y), dot)
    inner = [c for c in cells if c.interior]
    hexes = sum(1 for c in inner if c.sides == 6)
    share = f"{hexes / len(inner):.2f}" if inner else "n/a"
    text = (
        f"{scn.name}   Voronoi partition of {len(cells)} robots   hexagonality {share} "
        f"({hexes} of {len(inner)} interior cells have six sides)"
    )
    w, ch = fr.size[0], fr.caption_height
    pg.draw.rect(surf, COLORS["caption_bg"], (0, 0, w, ch))
    label = fr._font.render(text, True, COLORS["caption_text"], COLORS["caption_bg"])
    surf.blit(label, (6, (ch - label.get_height()) // 2 + 1), area=pg.Rect(0, 0, w - 12, ch))
    return surf


def render_voronoi_png(
    scn: Scenario,
    snapshot: Snapshot,
    cells: list[VoronoiCell],
    path: str | os.PathLike[str],
    size: tuple[int, int] = (960, 720),
) -> Path:
    """Write :func:`render_voronoi` as a PNG (atomically); returns the path."""
    return save_png(render_voronoi(scn, snapshot, cells, size=size), path)
