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


def _displaced(d: tuple[float, float]):
    pos = _lattice(4.0)
    centre = min(pos, key=lambda k: math.hypot(*pos[k]))
    site = pos[centre]
    pos[centre] = (site[0] + d[0], site[1] + d[1])
    heads = {k: 0.7 * k for k in pos}
    return pos, centre, site, heads


def _moved_to(pos, centre, heads, move) -> tuple[float, float]:
    unit = math.dist(pos[centre], pos[move.ref])
    a = heads[centre] + move.bearing
    step = move.length * unit
    return (pos[centre][0] + step * math.cos(a), pos[centre][1] + step * math.sin(a))


def test_a_robot_a_little_off_its_site_goes_half_way_back_exactly() -> None:
    """Catches a spring gradient of the wrong sign or size: all six neighbours of a lattice site
    are one link away from it, so the site is where the springs rest, and `step` 0.5 takes the
    robot exactly half way there (worked out from the lattice, not from the module)."""
    pos, centre, site, heads = _displaced((0.4, -0.2))
    move = relax_move(bearings(pos, 5.0, heads), centre)
    assert move is not None
    new = _moved_to(pos, centre, heads, move)
    half = ((pos[centre][0] + site[0]) / 2.0, (pos[centre][1] + site[1]) / 2.0)
    assert math.dist(new, half) < 1e-3 * 4.0


def test_a_move_is_at_most_a_quarter_of_the_typical_link() -> None:
    """Catches a move cap that moved from a quarter of the median link among the neighbours (in
    units of the distance to the reference neighbour), or that divides where it multiplies: a
    full step back to the site would be 0.28 such links, so it is cut to 0.25, still toward the
    site."""
    pos, centre, site, heads = _displaced((1.0, -0.6))
    move = relax_move(bearings(pos, 5.0, heads), centre, step=1.0)
    assert move is not None
    unit = math.dist(pos[centre], pos[move.ref])
    ns = [k for k in pos if k != centre and math.dist(pos[k], pos[centre]) < 5.0]
    links = [math.dist(pos[i], pos[j]) for i in ns for j in ns if i < j and math.dist(pos[i], pos[j]) < 5.0]
    typical = float(np.median(links)) / unit
    assert math.dist(pos[centre], site) / unit > 0.27 * typical  # the full step would be longer
    assert move.length == pytest.approx(0.25 * typical, rel=1e-6)
    to_site = math.atan2(site[1] - pos[centre][1], site[0] - pos[centre][0])
    assert abs(math.remainder(heads[centre] + move.bearing - to_site, 2 * math.pi)) < math.radians(1.0)


def test_the_spread_of_a_robot_with_one_neighbour_is_unknown() -> None:
    """Catches `spread` claiming a shape from too few neighbours: with one neighbour a robot
    is in no 2-simplex; with two that see each other, it knows a triangle."""
    pos = {1: (0.0, 0.0), 2: (3.0, 0.0), 3: (1.5, 2.0)}
    assert spread(bearings({1: pos[1], 2: pos[2]}, 5.0), 1) is None
    s = spread(bearings(pos, 5.0), 1)
    d = np.array([3.0, math.hypot(1.5, 2.0)])
    assert s == pytest.approx(float(d.std() / d.mean()))
