"""Tests of swarmphys.analysis.grid: the reachable cells of an occupancy grid."""

from __future__ import annotations

import numpy as np

from swarmphys.analysis.grid import Grid, reachable

RADIUS = 0.3  # m; cells are 1 m, so every free cell centre is at least 0.5 m from an obstacle


def _grid(blocked: np.ndarray) -> Grid:
    return Grid(blocked, 1.0, (0.0, 0.0, 0.0))


def test_a_base_station_in_the_bottom_row_of_the_image_reaches_the_floor() -> None:
    """Catches the window around a base station's cell starting below it instead of two rows
    above: a 6 x 6 free grid, the base at map (2.5, 0.5), which is the image's bottom row (row
    5, as rows count from the top); every cell centre is 0.5 m or more from the edge of the
    image (an obstacle), above R = 0.3, so all 36 cells are reachable."""
    g = _grid(np.zeros((6, 6), dtype=bool))
    assert reachable(g, RADIUS, [(2.5, 0.5)]).all()


def test_a_base_station_on_an_obstacle_cell_reaches_free_cells_two_rows_up() -> None:
    """Catches the look for free cells near a base station whose own cell is an obstacle (a
    speck of map noise) searching the wrong rows: an 8 x 8 grid whose rows 4-7 are obstacles,
    the base at map (3.5, 2.5), row 5; row 3, two rows up, is free: rows 0-3 are reachable."""
    blocked = np.zeros((8, 8), dtype=bool)
    blocked[4:] = True
    got = reachable(_grid(blocked), RADIUS, [(3.5, 2.5)])
    assert got[:4].all() and not got[4:].any()
