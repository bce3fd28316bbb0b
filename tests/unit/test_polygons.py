"""From free cells to a floor (scenario/maps/polygons.py): despeckling frees only the enclosed
wall islands, never a wall that reaches the edge of the map."""

from __future__ import annotations

import numpy as np

from swarmphys.scenario.maps.polygons import despeckle


def test_a_small_wall_touching_the_top_edge_is_not_despeckled() -> None:
    """Catches the top row of the map left out of the border: a wall notch on the top edge is
    part of the wall around the map (cells outside count as walls), not an island to free."""
    region = np.ones((6, 7), dtype=bool)
    region[0, 2:4] = False  # a 2-cell notch on the top edge only
    region[3, 5] = False  # a 1-cell island enclosed by free cells
    freed, islands = despeckle(region, max_cells=10)
    assert islands == [(3.0, 5.0, 1)]  # the island: its middle (row, col) and its size in cells
    expected = np.ones((6, 7), dtype=bool)
    expected[0, 2:4] = False
    assert np.array_equal(freed, expected)


def test_walls_on_every_edge_stay() -> None:
    """Catches any edge of the map treated as enclosed: a notch on each edge stays a wall."""
    region = np.ones((6, 7), dtype=bool)
    notches = [(0, 3), (5, 3), (2, 0), (2, 6)]  # top, bottom, left, right
    for r, c in notches:
        region[r, c] = False
    freed, islands = despeckle(region, max_cells=10)
    assert islands == [] and np.array_equal(freed, region)
