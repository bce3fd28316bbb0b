"""From free cells to a floor (scenario/maps/polygons.py): despeckling frees only the enclosed
wall islands, never a wall that reaches the edge of the map; the simplification cuts every ring
at its pinned vertices into chains whose ends it never moves."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from swarmphys.scenario.maps.polygons import _chains, _simplify, despeckle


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


@st.composite
def rings_and_pins(draw):
    rings, pins = [], []
    for _ in range(draw(st.integers(1, 4))):
        n = draw(st.integers(3, 12))
        rings.append(np.array([(float(k), float(draw(st.integers(0, 5)))) for k in range(n)]))
        pins.append(np.array(draw(st.lists(st.booleans(), min_size=n, max_size=n))))
    return rings, pins


@settings(max_examples=200, deadline=None)
@given(rings_and_pins())
def test_chains_run_from_pin_to_pin_and_give_back_each_ring(case) -> None:
    rings, pins = case
    points, chain_of, owners = _chains(rings, pins)
    assert np.all(np.diff(chain_of) >= 0)  # a chain's points are together, chains in order
    for k, (ring, pin) in enumerate(zip(rings, pins, strict=True)):
        mine = [c for c in range(len(owners)) if owners[c] == k]
        assert len(mine) == max(1, int(pin.sum()))
        start = int(np.flatnonzero(pin)[0]) if pin.any() else 0
        walked = np.vstack([points[chain_of == c][:-1] for c in mine])
        assert np.array_equal(walked, np.roll(ring, -start, axis=0))  # every vertex once, in order
        for c in mine:
            ends = points[chain_of == c][[0, -1]]
            assert all(any(np.array_equal(e, v) for v in ring[pin]) or not pin.any() for e in ends)


def test_no_tolerance_keeps_every_corner_and_a_large_one_keeps_the_pins() -> None:
    ring = np.array([(0.0, 0.0), (2.0, 0.1), (4.0, 0.0), (4.0, 3.0), (2.0, 3.1), (0.0, 3.0)])
    pins = [np.array([True, False, False, True, False, False])]
    assert Polygon(ring).equals(_simplify([ring], pins, 0.0))
    coarse = _simplify([ring], pins, 10.0)
    kept = {tuple(p) for p in np.asarray(coarse.exterior.coords)}
    assert {(0.0, 0.0), (4.0, 3.0)} <= kept and len(kept) < len(ring)
