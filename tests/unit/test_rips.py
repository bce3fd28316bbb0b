"""Tests of swarmphys.algorithms.rips: Rips complex, sides, fence, gaps, fictitious exceptions."""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from swarmphys.algorithms.rips import (
    angular_gaps,
    ccw_angle,
    covered_sides,
    fence_sides,
    fence_subcomplex,
    is_fictitious_exception,
    next_neighbour,
    rips_complex,
    side_of,
    uncovered_sides,
)

TWO_PI = 2.0 * math.pi
H = math.sqrt(3.0) / 2.0


def bearings(pos: dict[int, tuple[float, float]], r: float, heading: dict[int, float] | None = None):
    """{i: {j: bearing of j in i's frame}} for every pair closer than r."""
    heading = heading or {}
    out: dict[int, dict[int, float]] = {i: {} for i in pos}
    for i, (xi, yi) in pos.items():
        for j, (xj, yj) in pos.items():
            if i != j and math.hypot(xj - xi, yj - yi) < r:
                out[i][j] = math.atan2(yj - yi, xj - xi) - heading.get(i, 0.0)
    return out


def adjacency(b):
    return {i: list(ns) for i, ns in b.items()}


STRIP = {0: (0.0, 0.0), 1: (1.0, 0.0), 2: (0.5, H), 3: (1.5, H)}  # triangles 0-1-2 and 1-3-2
TRIANGLE = {0: (0.0, 0.0), 1: (1.0, 0.0), 2: (0.5, H)}
SQUARE = {0: (0.0, 0.0), 1: (1.0, 0.0), 2: (1.0, 1.0), 3: (0.0, 1.0)}
HEADINGS = {0: 0.3, 1: -2.0, 2: 4.0, 3: 1.1}


@pytest.mark.parametrize("heads", [None, HEADINGS], ids=["aligned", "rotated"])
def test_triangle_strip_complex_and_fence(heads):
    b = bearings(STRIP, 1.2, heads)
    rc = rips_complex(adjacency(b))
    assert rc.vertices == {0, 1, 2, 3}
    assert rc.edges == {(0, 1), (0, 2), (1, 2), (1, 3), (2, 3)}
    assert rc.triangles == {(0, 1, 2), (1, 2, 3)}
    assert uncovered_sides(b, 1, 2) == [] and uncovered_sides(b, 2, 1) == []
    assert covered_sides(b, 1, 2) == {1, -1}
    fs = fence_sides(b)
    assert len(fs) == 4
    # Outer sides: 0->1 has triangle 0-1-2 on its left, so its right (-1) is open, etc.
    assert fs == {(0, 1, -1), (0, 2, 1), (1, 3, -1), (2, 3, 1)}
    for i, j in [(0, 1), (0, 2), (1, 3), (2, 3)]:
        assert len(uncovered_sides(b, i, j)) == 1
        # Seen from the other end the same side has the opposite sign.
        assert uncovered_sides(b, j, i) == [-uncovered_sides(b, i, j)[0]]


def test_single_triangle_has_three_fence_sides():
    b = bearings(TRIANGLE, 1.2)
    rc = rips_complex(adjacency(b))
    assert (len(rc.vertices), len(rc.edges), len(rc.triangles)) == (3, 3, 1)
    assert fence_sides(b) == {(0, 1, -1), (0, 2, 1), (1, 2, -1)}


def test_square_without_diagonals_is_fenced_on_both_sides():
    b = bearings(SQUARE, 1.2, HEADINGS)  # side 1 < 1.2 < sqrt(2) diagonal
    rc = rips_complex(adjacency(b))
    assert len(rc.edges) == 4 and len(rc.triangles) == 0
    fs = fence_sides(b)
    assert len(fs) == 8
    assert fs == {(i, j, s) for (i, j) in rc.edges for s in (1, -1)}


def test_square_with_diagonals_has_four_triangles_and_outer_fence_only():
    b = bearings(SQUARE, 1.5)
    rc = rips_complex(adjacency(b))
    assert len(rc.edges) == 6 and len(rc.triangles) == 4
    fs = fence_sides(b)
    # Only the four outer edges keep an uncovered (outer) side; the diagonals are covered twice.
    assert len(fs) == 4
    assert {(i, j) for i, j, _ in fs} == {(0, 1), (1, 2), (2, 3), (0, 3)}


def test_isolated_edge_and_empty_graph():
    b = bearings({0: (0.0, 0.0), 1: (1.0, 0.0), 2: (9.0, 9.0)}, 1.2)
    rc = rips_complex(adjacency(b))
    assert rc.vertices == {0, 1, 2} and rc.edges == {(0, 1)} and rc.triangles == frozenset()
    assert fence_sides(b) == {(0, 1, 1), (0, 1, -1)}
    empty = rips_complex({})
    assert not empty.vertices and not empty.edges and not empty.triangles


# -- a corner (L of three nodes) --------------------------------------------------------------

CORNER = {0: (0.0, 0.0), 1: (1.0, 0.0), 2: (0.0, 1.0)}  # i = 0, j = 1, k = 2; j-k = sqrt 2 > r


@pytest.mark.parametrize("heads", [None, {0: 2.5, 1: -0.7, 2: 1.0}], ids=["aligned", "rotated"])
def test_corner_gaps_and_next_neighbour(heads):
    b = bearings(CORNER, 1.2, heads)
    assert 2 not in b[1]
    gaps = angular_gaps(b, 0)
    assert len(gaps) == 2
    by_start = {g.start: g for g in gaps}
    assert by_start[1].end == 2 and by_start[1].width == pytest.approx(math.pi / 2)
    assert by_start[2].end == 1 and by_start[2].width == pytest.approx(3 * math.pi / 2)
    assert all(g.node == 0 for g in gaps)
    nn = next_neighbour(b, 0, 1, +1)
    assert nn[0] == 2 and nn[1] == pytest.approx(math.pi / 2)
    nn = next_neighbour(b, 0, 1, -1)
    assert nn[0] == 2 and nn[1] == pytest.approx(3 * math.pi / 2)
    nn = next_neighbour(b, 0, 2, +1)
    assert nn[0] == 1 and nn[1] == pytest.approx(3 * math.pi / 2)
    nn = next_neighbour(b, 0, 2, -1)
    assert nn[0] == 1 and nn[1] == pytest.approx(math.pi / 2)
    # An end of the L has a single neighbour: no next neighbour, one full-circle gap.
    assert next_neighbour(b, 1, 0, +1) is None and next_neighbour(b, 1, 0, -1) is None
    (g,) = angular_gaps(b, 1)
    assert (g.start, g.end, g.width) == (0, 0, pytest.approx(TWO_PI))


def test_gaps_of_a_lone_node_and_of_a_filled_fan():
    b = bearings({0: (0.0, 0.0)}, 1.0)
    (g,) = angular_gaps(b, 0)
    assert (g.start, g.end, g.width) == (None, None, TWO_PI)
    # A centre node surrounded by six neighbours at unit distance, adjacent ones within range:
    # every wedge is a 2-simplex, so no gaps.
    hexa = {0: (0.0, 0.0)}
    hexa.update({k: (math.cos(k * math.pi / 3), math.sin(k * math.pi / 3)) for k in range(1, 7)})
    b = bearings(hexa, 1.2)
    assert angular_gaps(b, 0) == []
    # Remove one rim node: the wedge it filled (2 pi / 3 wide) becomes a gap.
    del hexa[4]
    b = bearings(hexa, 1.2)
    (g,) = angular_gaps(b, 0)
    assert (g.start, g.end) == (3, 5) and g.width == pytest.approx(2 * math.pi / 3)


def test_wide_wedge_is_a_gap_even_between_adjacent_neighbours():
    # j and k are neighbours of each other but the wedge j-i-k the other way round is > pi.
    pos = {0: (0.0, 0.0), 1: (1.0, 0.0), 2: (0.5, 0.5)}
    b = bearings(pos, 1.2)
    gaps = angular_gaps(b, 0)
    assert [(g.start, g.end) for g in gaps] == [(2, 1)]
    assert gaps[0].width == pytest.approx(TWO_PI - math.pi / 4)


# -- side_of ------------------------------------------------------------------------------------

coord = st.floats(-10.0, 10.0, allow_nan=False)
angle = st.floats(-4 * math.pi, 4 * math.pi, allow_nan=False)


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(pts=st.tuples(*(st.tuples(coord, coord) for _ in range(3))), heads=st.tuples(angle, angle, angle))
def test_side_of_is_frame_independent(pts, heads):
    (xi, yi), (xj, yj), (xk, yk) = pts
    cross = (xj - xi) * (yk - yi) - (yj - yi) * (xk - xi)
    lij, lik = math.hypot(xj - xi, yj - yi), math.hypot(xk - xi, yk - yi)
    assume(lij > 1e-3 and lik > 1e-3 and math.hypot(xk - xj, yk - yj) > 1e-3)
    assume(abs(cross) > 1e-6 * lij * lik)  # clearly not collinear
    pos = {0: pts[0], 1: pts[1], 2: pts[2]}
    ref = bearings(pos, 1e9)
    rot = bearings(pos, 1e9, dict(enumerate(heads)))
    expected = 1 if cross > 0 else -1
    for i, j, k in [(0, 1, 2), (1, 2, 0), (2, 0, 1)]:
        sign = expected
        assert side_of(ref, i, j, k) == sign
        assert side_of(rot, i, j, k) == sign
        assert side_of(rot, i, k, j) == -sign  # swapping the ray and the point flips the side


@pytest.mark.parametrize("k_at", [(2.0, 0.0), (-1.0, 0.0), (1.0, 0.0)])
@pytest.mark.parametrize("heading", [0.0, 1.3, -2.9])
def test_side_of_collinear_is_zero(k_at, heading):
    pos = {0: (0.0, 0.0), 1: (1.0, 0.0) if k_at != (1.0, 0.0) else (3.0, 0.0), 2: k_at}
    b = bearings(pos, 10.0, {0: heading})
    assert side_of(b, 0, 1, 2) == 0
    # A degenerate 2-simplex covers neither side of the edge.
    assert covered_sides(b, 0, 1) == set()
    assert uncovered_sides(b, 0, 1) == [1, -1]


def test_ccw_angle_range():
    assert ccw_angle(0.0, math.pi / 2) == pytest.approx(math.pi / 2)
    assert ccw_angle(math.pi / 2, 0.0) == pytest.approx(3 * math.pi / 2)
    assert ccw_angle(1.0, 1.0) == 0.0
    assert 0.0 <= ccw_angle(-7.0, 11.0) < TWO_PI


# -- fictitious exceptions (8.1.4) -------------------------------------------------------------


@pytest.mark.parametrize(
    "hi, hj, f, expected",
    [
        (3, 3, 5, True),
        (3, 4, 5, False),
        (4, 3, 5, False),
        (4, 4, 6, True),
        (0, 0, 2, True),
        (0, 1, 2, False),
        (2, 2, 3, False),
        (0, 0, 1, False),
        (1, 2, 10, True),
    ],
)
def test_is_fictitious_exception(hi, hj, f, expected):
    assert is_fictitious_exception(hi, hj, f) is expected


# -- Algorithm 3: fence and obstacle subcomplexes with exceptions -----------------------------

ROW = {k: (float(k), 0.0) for k in range(5)}  # a file of robots 0-1-2-3-4 along a corridor
ROW.update({10 + k: (k + 0.5, H) for k in range(4)})  # and a second row: a strip of triangles


def test_fence_subcomplex_splits_fence_obstacle_and_exceptions():
    b = bearings(ROW, 1.01)
    blocked = {(0, 1, -1), (1, 2, -1)}  # two sides below the strip were tried and blocked
    plain = fence_subcomplex(b, lambda i, j, s: (i, j, s) in blocked)
    assert plain.exceptions == frozenset()
    assert plain.obstacle == frozenset(blocked)
    assert plain.fence | plain.obstacle == fence_sides(b)  # every uncovered side is in one of them
    # With hop labels from base 0 and the frontier 4 hops out, the edges whose two ends are at
    # most f_distance - 2 = 2 hops from the base are fictitious exceptions (8.1.4): not examined.
    hop = {0: 0, 1: 1, 10: 1, 2: 2, 11: 2, 3: 3, 12: 3, 4: 4, 13: 4}
    deep = fence_subcomplex(b, lambda i, j, s: (i, j, s) in blocked, hop, f_distance=4)
    near_base = {(i, j) for i in b for j in b[i] if i < j and hop[i] <= 2 and hop[j] <= 2}
    assert deep.exceptions == frozenset(near_base)
    assert deep.obstacle == frozenset()  # both blocked sides lie in the exception zone
    assert all((i, j) not in near_base for i, j, _ in deep.fence)
    assert (3, 4, -1) in deep.fence and (12, 13, 1) in deep.fence  # the frontier is still fenced
