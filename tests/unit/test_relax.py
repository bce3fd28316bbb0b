"""Relaxing the junction of two networks from bearings only (9.4)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys import load_scenario, run_coverage
from swarmphys.algorithms.relax import local_shape, relax_move, spread
from swarmphys.scenario.spec import validate
from tests.unit.test_redundancy import _lattice
from tests.unit.test_rips import bearings


@settings(max_examples=60, deadline=None)
@given(
    jitter=st.lists(st.tuples(st.floats(-0.6, 0.6), st.floats(-0.6, 0.6)), min_size=25, max_size=25),
    heads=st.lists(st.floats(-math.pi, math.pi), min_size=25, max_size=25),
)
def test_the_shape_of_a_neighbourhood_comes_from_bearings(jitter, heads) -> None:
    """Oracle: the true distances, divided by the distance to the reference neighbour."""
    pos = {k: (x + dx, y + dy) for (k, (x, y)), (dx, dy) in zip(_lattice(3.0).items(), jitter, strict=True)}
    b = bearings(pos, 5.0, dict(enumerate(heads)))
    centre = min(pos, key=lambda k: math.hypot(*_lattice(3.0)[k]))
    shape = local_shape(b, centre)
    assert shape is not None
    pts, _ = shape
    ref = next(iter(pts))
    unit = math.dist(pos[centre], pos[ref])
    for k, p in pts.items():
        assert np.linalg.norm(p) == pytest.approx(math.dist(pos[centre], pos[k]) / unit, rel=1e-6)


def test_a_displaced_lattice_robot_moves_back_toward_its_site() -> None:
    pos = _lattice(4.0)
    centre = min(pos, key=lambda k: math.hypot(*pos[k]))
    site = pos[centre]
    pos[centre] = (site[0] + 0.8, site[1] - 0.5)
    heads = {k: 0.7 * k for k in pos}
    b = bearings(pos, 5.0, heads)
    move = relax_move(b, centre)
    assert move is not None
    unit = math.dist(pos[centre], pos[move.ref])
    a = heads[centre] + move.bearing
    new = (
        pos[centre][0] + move.length * unit * math.cos(a),
        pos[centre][1] + move.length * unit * math.sin(a),
    )
    assert math.dist(new, site) < 0.7 * math.dist(pos[centre], site)
    pos[centre] = new
    assert spread(bearings(pos, 5.0), centre) < spread(b, centre)


def test_a_lattice_robot_in_place_does_not_move() -> None:
    pos = _lattice(4.0)
    centre = min(pos, key=lambda k: math.hypot(*pos[k]))
    assert relax_move(bearings(pos, 5.0), centre) is None


@pytest.mark.slow
@pytest.mark.parametrize("rules", ["swarmphys", "thesis"])
def test_the_junction_gets_more_hexagonal_and_stays_covered(rules: str) -> None:
    base = load_scenario("hall-100x60", rules=rules)
    scn = validate(
        replace(
            base, boundary=((0, 0), (60, 0), (60, 30), (0, 30)), base_stations=((15.0, 15.0), (45.0, 15.0))
        )
    )
    off = run_coverage(scn.with_overrides(relax_junction=False)).metrics
    on = run_coverage(scn).metrics
    assert "junction_moves" not in off
    assert on["complete"] and on["connected"] and on["coverage_fraction"] >= 0.99
    assert on["junction_moves"] > 0
    assert on["junction_hexagonality_after"] >= on["junction_hexagonality_before"]
    assert on["robots"] == off["robots"]  # relaxing moves robots, it neither adds nor removes
