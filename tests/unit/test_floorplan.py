"""A read map turned into a floor (scenario/maps/floorplan.py): what the report says about the
polygon it made, checked against the polygon itself."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from swarmphys import import_map


def room_with_pillar(tmp: Path) -> Path:
    """A 3 x 2 m room (0.1 m cells, 1-cell walls) with a 0.4 x 0.4 m pillar; its map YAML."""
    img = np.zeros((20, 30), dtype=np.uint8)
    img[1:19, 1:29] = 254
    img[8:12, 12:16] = 0
    Image.fromarray(img).save(tmp / "room.png")
    path = tmp / "room.yaml"
    path.write_text("image: room.png\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n")
    return path


def test_the_report_counts_the_vertices_of_the_boundary_and_every_obstacle(tmp_path: Path) -> None:
    """Catches a miscount of an obstacle's vertices (its closing point dropped twice): the report
    must count the points the scenario holds, boundary and obstacles."""
    made = import_map(room_with_pillar(tmp_path), radius=0.05, visibility=1.0, tolerance=0.1)
    scn = made.scenario
    assert len(scn.obstacles) == 1 and made.report.obstacles == 1
    assert made.report.vertices == len(scn.boundary) + sum(len(h) for h in scn.obstacles)


def test_a_tolerance_that_passes_is_reported_as_given(tmp_path: Path) -> None:
    """Catches the tolerance halved after a simplification that passed: a plain room passes at
    the tolerance given (0.1 m), and the report must say that tolerance, not 0.05 m."""
    made = import_map(room_with_pillar(tmp_path), radius=0.05, visibility=1.0, tolerance=0.1)
    assert made.report.tolerance == 0.1
    assert "simplified to 0.1 m" in "\n".join(made.report.lines())
