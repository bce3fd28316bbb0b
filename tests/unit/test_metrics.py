"""Tests of swarmphys.analysis.metrics: chapter 5 worked examples, line-of-sight coverage, sanity checks."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, box

from swarmphys import load_scenario
from swarmphys.analysis.metrics import (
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
    sample_grid,
    wall_distances,
)
from swarmphys.scenario.spec import RobotSpec, Scenario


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
    # 5.1, 99.17 x 65.2236, r = 10: ceil(208.34 / 30) = 7, ceil(65.2236 / 17.3205) = 4 -> 27;
    # swapped: ceil(140.4472 / 30) = 5, ceil(99.17 / 17.3205) = 6 -> 29 (the thesis's N_M1, N_M2)
    assert n_m(99.17, 65.2236, 10) == 27
    assert n_m(65.2236, 99.17, 10) == 29
    assert n_m_rect(99.17, 65.2236, 10) == 27


def test_n_mc_worked_examples():
    # 5.2, 99.17 x 65.2236, r = 10: ceil(181.0195 / 17.3205) = 11, floor(6.52) = 6 -> 67;
    # swapped: ceil(113.1267 / 17.3205) = 7, floor(9.917) = 9 -> 64 (the thesis's N_MC1, N_MC2)
    assert n_mc(99.17, 65.2236, 10) == 67
    assert n_mc(65.2236, 99.17, 10) == 64
    assert n_mc_rect(99.17, 65.2236, 10) == 64
    # 25 x 20, r = 5: ceil(41.34 / 8.66) = 5, floor(4) = 4 -> 21; ceil(31.34 / 8.66) = 4,
    # floor(5) = 5 -> 21
    assert n_mc(25, 20, 5) == n_mc(20, 25, 5) == n_mc_rect(25, 20, 5) == 21


def test_area_bound_worked_example():
    assert area_bound(25 * 20, 5) == 23  # floor(1000 / 43.301) = floor(23.09)
    assert area_bound(496, 5) == 22  # floor(992 / 43.301) = floor(22.91)
    assert area_bound(1e-6, 5) == 1  # never below one robot


def test_n_m_rectangle_by_hand():
    # 25 x 20, r = 5: ceil(55 / 15) = 4 * ceil(20 / 8.66) = 3, minus 1 -> 11;
    # 20 x 25: (2 * 20 + 5) / 15 = 3 exactly -> 3 * ceil(25 / 8.66) = 3, minus 1 -> 8
    assert n_m(25, 20, 5) == 11
    assert n_m(20, 25, 5) == 8
    assert n_m_rect(25, 20, 5) == 8


def test_thin_cases():
    # b <= r: ceil(30 / sqrt(400 - 25)) = ceil(1.549) = 2; a <= r: floor(30 / 10) = 3 exactly
    assert n_m(30, 5, 10) == 2
    assert n_m(5, 30, 10) == 2
    assert n_mc(30, 5, 10) == 3 and n_mc(5, 30, 10) == 3
    assert n_m(5, 5, 10) == 1 and n_mc(5, 5, 10) == 1
    assert n_m(38.72, 5, 10) == 2 and n_m(38.74, 5, 10) == 3  # sqrt(375) = 19.3649, twice 38.7298


_r = st.floats(0.1, 100.0)


@settings(max_examples=200, deadline=None)
@given(k=st.integers(1, 5000), r=_r)
def test_area_bound_closed_form(k, r):
    """k robots' worth of area, sqrt(3) r^2 / 2 each, is exactly k, in spite of float noise;
    a little more is still k, a little less is k - 1."""
    unit = math.sqrt(3) * r * r / 2
    assert area_bound(k * unit, r) == k
    assert area_bound((k + 0.5) * unit, r) == k
    if k > 1:
        assert area_bound((k - 0.01) * unit, r) == k - 1


@settings(max_examples=200, deadline=None)
@given(k=st.integers(2, 60), m=st.integers(1, 60), r=_r)
def test_n_m_closed_form(k, m, r):
    """Eq. 5.1 where both brackets are integers: a = (3k - 1) r / 2 and b = m sqrt(3) r give
    exactly k m - 1; stretching a or b by 0.1 % adds a column or a row."""
    a, b = (3 * k - 1) * r / 2, m * math.sqrt(3) * r
    assert n_m(a, b, r) == k * m - 1
    assert n_m(a * 1.001, b, r) == (k + 1) * m - 1
    assert n_m(a, b * 1.001, r) == k * (m + 1) - 1


@settings(max_examples=200, deadline=None)
@given(k=st.integers(1, 60), m=st.integers(2, 60), r=_r)
def test_n_mc_closed_form(k, m, r):
    """Eq. 5.2 (first bracket a ceiling) where both brackets are integers: a = (k + 1) sqrt(3) r / 2
    and b = m r give exactly k m + 1; a 0.1 % longer a adds a column, a 0.1 % shorter b drops a row."""
    a, b = (k + 1) * math.sqrt(3) * r / 2, m * r
    assert n_mc(a, b, r) == k * m + 1
    assert n_mc(a * 1.001, b, r) == (k + 1) * m + 1
    assert n_mc(a, b * 0.999, r) == k * (m - 1) + 1


def test_bounds_rectangle_and_other():
    scn = rect(25, 20, r_v=5)
    assert rectangle_dims(scn) == pytest.approx((25, 20))
    out = bounds(scn)
    assert out["bound_n_m"] == 8 and out["bound_n_mc"] == 21 and out["bound_area"] == 23  # by hand above
    assert out["free_area"] == pytest.approx(500)
    pillar = rect(25, 20, r_v=5, obstacles=(((10, 8), (12, 8), (12, 10), (10, 10)),))
    assert rectangle_dims(pillar) is None
    out = bounds(pillar)
    assert out["bound_n_m"] is None
    assert out["free_area"] == pytest.approx(496)
    assert out["bound_n_mc"] == out["bound_area"] == 22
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


def _brute_force_seen(scn: Scenario, samples: np.ndarray, robots: np.ndarray) -> np.ndarray:
    """Every sample against every robot against every wall, no pruning: seen when some robot is
    closer than r_v and the straight sight line meets no wall (shapely's own intersection test)."""
    walls = shapely.multilinestrings([list(w) for w in scn.walls()])
    shapely.prepare(walls)
    seen = np.zeros(len(samples), dtype=bool)
    for p in robots:
        near = np.flatnonzero(np.hypot(*(samples - p).T) < scn.robot.visibility)
        ends = np.stack([samples[near], np.broadcast_to(p, (len(near), 2))], axis=1)
        # building lines from finite points divides nothing, yet after some earlier tests (order
        # dependent) numpy reports a divide-by-zero floating-point flag here: not ours to judge
        with np.errstate(divide="ignore", invalid="ignore"):
            lines = shapely.linestrings(ends)
        seen[near[~shapely.intersects(walls, lines)]] = True
    return seen


def _comb(n: int = 8) -> Scenario:
    """A 60 x 40 hall with r_v = 1.2 (so pruning tiles are wider than r_v) and a comb of thin
    walls and pillars at every scale: most sight lines near a wall end are blocked."""
    barriers = tuple(((4.0 + 7 * k, 0.0), (4.0 + 7 * k, 25.0 - 2 * k)) for k in range(n))
    barriers += tuple(((2.0 + 7 * k, 40.0), (5.5 + 7 * k, 30.0)) for k in range(n))
    pillars = tuple(
        ((x, 27.0), (x + 0.4, 27.0), (x + 0.4, 27.3), (x, 27.3)) for x in np.arange(1.0, 58.0, 2.3)
    )
    return Scenario(
        name="comb",
        boundary=((0, 0), (60, 0), (60, 40), (0, 40)),
        base_stations=((1.0, 1.0),),
        robot=RobotSpec(0.1, 1.2),
        barriers=barriers,
        obstacles=pillars,
    )


COVERAGE_FLOORS = [
    *sorted(str(p) for p in (Path(__file__).parents[1] / "floors").glob("*.toml")),
    "sb",
    "sim_006",
    "sim_009",
]


@pytest.mark.slow
@pytest.mark.parametrize("floor", [*COVERAGE_FLOORS, "comb"], ids=lambda f: Path(f).stem)
def test_coverage_equals_brute_force(floor):
    """The fast coverage (KD-tree candidates, walls pruned per tile) marks exactly the samples a
    brute force marks, for robots scattered at random over floors where walls block sight."""
    scn = _comb() if floor == "comb" else load_scenario(floor)
    free = free_space(scn)
    rng = np.random.default_rng(sum(map(ord, floor)))
    minx, miny, maxx, maxy = free.bounds
    n = 400 if floor == "comb" else 40
    cand = rng.uniform((minx, miny), (maxx, maxy), size=(20 * n, 2))
    robots = cand[shapely.contains_xy(free, cand[:, 0], cand[:, 1])][:n]
    assert len(robots) == n
    cell = scn.robot.visibility / 6
    rep = coverage_report(scn, robots, resolution=cell)
    samples, used = sample_grid(free, cell)
    assert used == rep.cell and len(samples) == rep.n_samples > 1000
    seen = _brute_force_seen(scn, samples, robots)
    assert 0.3 < seen.mean() < 0.97  # walls and gaps matter on these floors
    np.testing.assert_array_equal(rep.uncovered, samples[~seen])
    assert rep.fraction == seen.mean()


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


@settings(max_examples=60, deadline=None)
@given(w=st.floats(0.5, 400.0), h=st.floats(0.5, 400.0), max_points=st.integers(50, 2000))
def test_the_coverage_grid_never_holds_more_samples_than_asked(w: float, h: float, max_points: int) -> None:
    """Catches a grid whose cell stops growing too early (the count of cells computed wrongly, so
    a big floor is sampled more finely than `max_points` allows, and coverage takes minutes): a
    w x h rectangle asked for a 0.05 grid holds at most max_points samples, and no fewer than a
    third of them once the cap binds (the cell grows a tenth of a percent at a time)."""
    from shapely.geometry import box

    from swarmphys.analysis.metrics import sample_grid

    pts, cell = sample_grid(box(0.0, 0.0, w, h), 0.05, max_points)
    assert len(pts) <= max_points
    assert cell >= 0.05
    if (w / 0.05) * (h / 0.05) > max_points and min(w, h) > 2 * cell:
        assert len(pts) >= max_points / 3


# a 2 x 2 room with a 1 x 1 pillar in its middle: sampled with a 3 m cell the grid is one
# cell, whose centre (1, 1) lies inside the pillar, so the floor has no sample at all
HOLLOW = Scenario(
    name="t",
    boundary=((0, 0), (2, 0), (2, 2), (0, 2)),
    base_stations=((0.25, 0.25),),
    robot=RobotSpec(0.1, 1.0),
    obstacles=(((0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (0.5, 1.5)),),
)


def test_a_tracker_with_no_samples_reports_what_coverage_report_does() -> None:
    """Catches the live tracker calling a floor with no coverage samples fully covered (1.0)
    while the whole-floor computation reports 0.0: the caption would claim a coverage the
    state file does not."""
    t = CoverageTracker(HOLLOW, 3.0)
    t.add((0.25, 0.25))
    assert len(t.samples) == 0 == coverage_report(HOLLOW, np.array([[0.25, 0.25]]), 3.0).n_samples
    assert t.fraction == 0.0 == coverage_fraction(HOLLOW, np.array([[0.25, 0.25]]), 3.0)
