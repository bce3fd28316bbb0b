"""Tests of swarmphys.metrics: chapter 5 worked examples, line-of-sight coverage, sanity checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, box

from swarmphys.metrics import (
    CoverageTracker,
    all_inside,
    area_bound,
    bounds,
    coverage_fraction,
    coverage_report,
    free_space,
    min_pair_gap,
    min_wall_clearance,
    n_m,
    n_m_rect,
    n_mc,
    n_mc_rect,
    no_overlaps,
    rectangle_dims,
    wall_distances,
)
from swarmphys.scenario import RobotSpec, Scenario


def rect(a: float, b: float, r_v: float = 2.0, radius: float = 0.1, **kw) -> Scenario:
    return Scenario(
        name="t",
        boundary=((0, 0), (a, 0), (a, b), (0, b)),
        base_stations=((a / 2, b / 2),),
        robot=RobotSpec(radius, r_v),
        **kw,
    )


def hex_lattice(a: float, b: float, s: float, margin: float = 0.05) -> np.ndarray:
    pts = []
    dy = s * math.sqrt(3) / 2
    for k in range(int(b / dy) + 2):
        y = margin + k * dy
        for j in range(int(a / s) + 2):
            x = margin + (k % 2) * s / 2 + j * s
            if margin <= x <= a - margin and margin <= y <= b - margin:
                pts.append((x, y))
    return np.array(pts)


# ---------------------------------------------------------------- chapter 5 worked examples


def test_n_m_worked_example():
    assert n_m(99.17, 65.2236, 10) == 27
    assert n_m(65.2236, 99.17, 10) == 29
    assert n_m_rect(99.17, 65.2236, 10) == 27


def test_n_mc_worked_examples():
    assert n_mc(99.17, 65.2236, 10) == 67
    assert n_mc(65.2236, 99.17, 10) == 64
    assert n_mc_rect(99.17, 65.2236, 10) == 64
    assert n_mc_rect(25, 20, 5) == 21


def test_area_bound_worked_example():
    assert area_bound(25 * 20, 5) == 23
    assert area_bound(1e-6, 5) == 1


def test_thin_cases():
    assert n_m(30, 5, 10) == math.ceil(30 / math.sqrt(400 - 25))
    assert n_m(5, 30, 10) == math.ceil(30 / math.sqrt(400 - 25))
    assert n_mc(30, 5, 10) == 3 and n_mc(5, 30, 10) == 3
    assert n_m(5, 5, 10) == 1 and n_mc(5, 5, 10) == 1


def test_bounds_rectangle_and_other():
    scn = rect(25, 20, r_v=5)
    assert rectangle_dims(scn) == pytest.approx((25, 20))
    out = bounds(scn)
    assert out["bound_n_m"] == n_m_rect(25, 20, 5)
    assert out["bound_n_mc"] == 21 and out["bound_area"] == 23
    assert out["free_area"] == pytest.approx(500)
    pillar = rect(25, 20, r_v=5, obstacles=(((10, 8), (12, 8), (12, 10), (10, 10)),))
    assert rectangle_dims(pillar) is None
    out = bounds(pillar)
    assert out["bound_n_m"] is None
    assert out["free_area"] == pytest.approx(496)
    assert out["bound_n_mc"] == out["bound_area"] == area_bound(496, 5)
    assert rectangle_dims(rect(25, 20, barriers=(((5, 0), (5, 12)),))) is None


def test_free_space_overlapping_obstacles():
    # an L of two overlapping rectangles, one of them sticking through the outer wall
    obs = (((-2, 0), (3, 0), (3, 2), (-2, 2)), ((1, 0), (3, 0), (3, 5), (1, 5)))
    scn = rect(10, 10, obstacles=obs)
    assert free_space(scn).area == pytest.approx(100 - 6 - 6)


# ---------------------------------------------------------------- coverage


def test_empty_set_covers_nothing():
    scn = rect(10, 10)
    assert coverage_fraction(scn, np.zeros((0, 2))) == 0.0
    assert coverage_fraction(scn, []) == 0.0


def test_hex_lattice_covers_rectangle():
    r_v = 2.0
    scn = rect(25, 20, r_v=r_v)
    assert coverage_fraction(scn, hex_lattice(25, 20, 0.95 * r_v)) > 0.99


def test_single_robot_disc_fraction():
    scn = rect(100, 100, r_v=5)
    f = coverage_fraction(scn, [(50, 50)])
    assert f == pytest.approx(math.pi * 25 / 1e4, rel=0.03)


def test_barrier_blocks_sight():
    # a thin wall crossing the room at x = 5; the robot at x = 3 sees only its own side
    r_v = 4.0
    scn = rect(10, 10, r_v=r_v, barriers=(((5, 0), (5, 10)),))
    expected = Point(3, 5).buffer(r_v, 256).intersection(box(0, 0, 5, 10)).area / 100
    f = coverage_fraction(scn, [(3, 5)], resolution=0.05)
    assert f == pytest.approx(expected, rel=0.02)
    open_room = coverage_fraction(rect(10, 10, r_v=r_v), [(3, 5)], resolution=0.05)
    assert open_room > f * 1.2
    rep = coverage_report(scn, [(3, 5)], resolution=0.05)
    assert (rep.uncovered[:, 0] > 5).sum() == 100 * 200  # every sample behind the wall is unseen
    assert not np.any(
        np.hypot(rep.uncovered[:, 0] - 3, rep.uncovered[:, 1] - 5)[rep.uncovered[:, 0] < 5] < r_v - 0.1
    )


def test_obstacle_shadow():
    # a pillar between the robot and the far side casts a shadow inside the disc
    r_v = 4.0
    pillar = (((4.5, 4), (5.5, 4), (5.5, 6), (4.5, 6)),)
    scn = rect(10, 10, r_v=r_v, obstacles=pillar)
    rep = coverage_report(scn, [(3, 5)], resolution=0.05)
    shadow = (
        (rep.uncovered[:, 0] > 5.6) & (np.abs(rep.uncovered[:, 1] - 5) < 0.5) & (rep.uncovered[:, 0] < 6.9)
    )
    assert shadow.any()
    # a robot that sees round the pillar removes that shadow
    rep2 = coverage_report(scn, [(3, 5), (6.5, 5)], resolution=0.05)
    assert rep2.fraction > rep.fraction


_monotone_scn = rect(
    10,
    8,
    r_v=2.5,
    obstacles=(((4, 3), (6, 3), (6, 5), (4, 5)),),
    barriers=(((2, 0), (2, 5)), ((7, 8), (7, 4))),
)
_coord = st.tuples(st.floats(0.1, 9.9), st.floats(0.1, 7.9))


@settings(max_examples=40, deadline=None)
@given(st.lists(_coord, min_size=0, max_size=8), _coord)
def test_coverage_monotone_and_bounded(pts, extra):
    f0 = coverage_fraction(_monotone_scn, pts, resolution=0.2)
    f1 = coverage_fraction(_monotone_scn, [*pts, extra], resolution=0.2)
    assert 0.0 <= f0 <= 1.0 and 0.0 <= f1 <= 1.0
    assert f1 >= f0 - 1e-12


# ---------------------------------------------------------------- sanity checks


def test_min_pair_gap():
    pts = [(0, 0), (1, 0), (0, 3)]
    assert min_pair_gap(pts, 0.25) == pytest.approx(0.5)
    assert no_overlaps(pts, 0.5)
    assert not no_overlaps(pts, 0.6)
    assert min_pair_gap([(0, 0)], 0.25) == math.inf


def test_min_wall_clearance():
    scn = rect(10, 10, barriers=(((5, 0), (5, 4)),))
    assert min_wall_clearance(scn, [(2, 5), (5, 6)]) == pytest.approx(2.0)  # (5, 6): 2 from barrier tip
    assert min_wall_clearance(scn, [(4.7, 2)]) == pytest.approx(0.3)
    np.testing.assert_allclose(wall_distances(scn, [(1, 1), (9, 5)]), [1, 1])
    assert min_wall_clearance(scn, []) == math.inf


def test_all_inside():
    scn = rect(10, 10, obstacles=(((4, 4), (6, 4), (6, 6), (4, 6)),))
    assert all_inside(scn, [(1, 1), (9, 9)])
    assert not all_inside(scn, [(1, 1), (5, 5)])
    assert not all_inside(scn, [(11, 1)])


_WALLED = Scenario(
    name="walled",
    boundary=((0, 0), (20, 0), (20, 12), (0, 12)),
    base_stations=((2, 2),),
    robot=RobotSpec(0.2, 3.0),
    obstacles=(((6, 3), (9, 3), (9, 6), (6, 6)),),
    barriers=(((12, 0), (12, 8)), ((14, 12), (16, 5))),
)


@settings(max_examples=25, deadline=None)
@given(
    pts=st.lists(st.tuples(st.floats(0.1, 19.9), st.floats(0.1, 11.9)), min_size=1, max_size=30),
    cell=st.sampled_from([0.25, 0.4, 0.7]),
)
def test_coverage_tracker_matches_coverage_report(pts, cell) -> None:
    """Robot by robot, the tracker sees exactly the samples the whole-floor computation sees."""
    t = CoverageTracker(_WALLED, cell)
    for p in pts:
        t.add(p)
    rep = coverage_report(_WALLED, np.array(pts), cell)
    assert len(t.samples) == rep.n_samples
    assert {tuple(q) for q in t.samples[~t.seen]} == {tuple(q) for q in rep.uncovered}
    assert t.fraction == pytest.approx(rep.fraction, abs=1e-12)
