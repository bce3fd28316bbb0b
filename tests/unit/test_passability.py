"""The passability check of a simplified floor (scenario/maps/passability.py), on small grids of
cells drawn by hand: a region lost, a region cut in two, a region that appears."""

from __future__ import annotations

import numpy as np

from swarmphys.scenario.maps.passability import passability_faults


def grid(rows: int, cols: int) -> np.ndarray:
    """An all-False grid of cells (nothing reachable)."""
    return np.zeros((rows, cols), dtype=bool)


def test_a_region_exactly_the_minimum_size_that_vanishes_is_a_fault() -> None:
    """Catches a tightened size test: a reachable region of exactly min_cells cells counts as
    sizeable (at least min_cells), so losing it must be reported."""
    before = grid(6, 8)
    before[1:5, 1:3] = True  # a big region, 8 cells, kept
    before[1:3, 5:7] = True  # a 2 x 2 region: 4 cells, exactly the minimum
    after = before.copy()
    after[1:3, 5:7] = False  # the simplified floor lost it
    faults = passability_faults(before, after, min_cells=4)
    lost = grid(6, 8)
    lost[1:3, 5:7] = True
    assert np.array_equal(faults, lost)


def test_a_region_cut_in_two_is_a_fault_only_where_the_parts_meet() -> None:
    """Catches the seam of a cut reported as the whole region: the faults must be the cells
    where the two parts meet, so the repair pins only the vertices there."""
    before = np.ones((3, 9), dtype=bool)
    after = before.copy()
    after[:, 4] = False  # column 4 closed: parts at columns 0-3 and 5-8
    faults = passability_faults(before, after, min_cells=1)
    # column 4 is nearest to both parts; whichever part it goes to, the seam is column 4 and
    # one neighbouring column (3 or 5): 2 columns of 3 cells, nothing at the far ends
    assert faults[:, 4].all()
    assert int(faults.sum()) == 6
    assert not faults[:, :3].any() and not faults[:, 6:].any()


def test_a_region_that_appears_is_a_fault() -> None:
    """Catches a new reachable region dropped from the faults (faults and-ed with it instead
    of or-ed): a room robots could not reach on the map must not open on the polygon."""
    before = grid(5, 9)
    before[1:4, 1:4] = True
    after = before.copy()
    after[1:4, 6:8] = True  # a region the map does not have: 6 cells
    faults = passability_faults(before, after, min_cells=2)
    new = grid(5, 9)
    new[1:4, 6:8] = True
    assert np.array_equal(faults, new)


def test_the_same_reach_has_no_faults() -> None:
    """Catches faults reported where nothing changed (two separate regions, kept as they are)."""
    before = grid(5, 9)
    before[1:4, 0:3] = True  # touches the edge of the grid
    before[1:4, 6:9] = True
    assert not passability_faults(before, before.copy(), min_cells=1).any()


def test_a_grid_with_no_cells_or_no_free_cell_has_no_faults() -> None:
    """Catches a crash on a raster with nothing in it (no region to label, no pair to key)."""
    assert not passability_faults(grid(0, 0), grid(0, 0), min_cells=1).any()
    assert not passability_faults(grid(3, 4), grid(3, 4), min_cells=1).any()
