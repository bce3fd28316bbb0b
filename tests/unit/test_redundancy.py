"""Redundant robots from angles alone (8.1.3) and the no-hole test of a removal."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from swarmphys import load_scenario
from swarmphys.algorithms.redundancy import (
    Without,
    degenerate_middle,
    inside_simplex,
    is_useless,
    opens_hole,
)
from swarmphys.analysis.metrics import coverage_fraction
from swarmphys.phases.coverage import CoveragePhase
from tests.unit.test_rips import bearings


def _max_angle(q, pts) -> float:
    """Largest angle at q between two of the three points (acos of dot products)."""
    best = 0.0
    for a in range(3):
        for c in range(a + 1, 3):
            u, v = np.subtract(pts[a], q), np.subtract(pts[c], q)
            best = max(best, math.acos(np.clip(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)), -1, 1)))
    return best


def _bary_inside(q, a, b, c) -> bool:
    m = np.array([[a[0] - c[0], b[0] - c[0]], [a[1] - c[1], b[1] - c[1]]])
    if abs(np.linalg.det(m)) < 1e-12:
        return False  # a flat triangle holds nothing strictly inside
    la, lb = np.linalg.solve(m, np.subtract(q, c))
    return min(la, lb, 1 - la - lb) > 0


coord = st.floats(-5, 5)

# The documented tolerances (module docstring of algorithms/redundancy.py), written out here so
# that the oracles do not move with the module: 1 degree short of pi inside, 3 degrees of pi
# for a degenerate triple.
INSIDE_MARGIN = math.radians(1.0)
DEGENERATE_TOL = math.radians(3.0)


@pytest.mark.slow
@settings(max_examples=200, deadline=None)
@given(
    pts=st.lists(st.tuples(coord, coord), min_size=4, max_size=4),
    heads=st.lists(st.floats(-math.pi, math.pi), min_size=4, max_size=4),
)
def test_inside_simplex_is_the_angle_sum_test(pts, heads) -> None:
    """Oracle: barycentric coordinates and the angles q sees between the vertices (acos)."""
    q, a, b, c = pts
    area = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    assume(area > 0.5 and min(math.dist(q, p) for p in (a, b, c)) > 1e-3)
    pos = {0: q, 1: a, 2: b, 3: c}
    bs = bearings(pos, 100.0, dict(enumerate(heads)))
    got = inside_simplex(bs, 0, 1, 2, 3)
    biggest = _max_angle(q, (a, b, c))
    if got:
        assert _bary_inside(q, a, b, c)
        assert biggest < math.pi - INSIDE_MARGIN + 1e-9
    elif _bary_inside(q, a, b, c):
        assert biggest >= math.pi - INSIDE_MARGIN - 1e-9  # only points (almost) on an edge are refused


@pytest.mark.parametrize(("off_deg", "inside"), [(0.8, False), (1.2, True), (1.8, True), (5.0, True)])
def test_a_robot_near_an_edge_is_inside_only_a_degree_short_of_pi(off_deg, inside) -> None:
    """Catches a margin that moved (0 or 2 degrees instead of 1) or whose sign turned: q sits
    just inside the edge a-b of a big triangle, so that it sees a and b pi - (off) apart; the
    random property above almost never puts a point within a degree of an edge."""
    a, b, c = (-10.0, 0.0), (10.0, 0.0), (0.0, 20.0)
    # at height h above the middle of a-b, q sees a and b 2 atan(10 / h) apart
    h = 10.0 * math.tan(math.radians(off_deg) / 2.0)
    pos = {0: (0.0, h), 1: a, 2: b, 3: c}
    bs = bearings(pos, 100.0, {0: 0.4, 1: -1.0, 2: 2.2, 3: 0.1})
    assert inside_simplex(bs, 0, 1, 2, 3) is inside
    # a noise tolerance widens the margin: 1 degree plus tol short of pi
    tol = math.radians(0.5)
    assert inside_simplex(bs, 0, 1, 2, 3, tol) is (off_deg > 1.5)


@pytest.mark.parametrize(("off_deg", "degenerate"), [(2.5, True), (3.5, False), (0.0, True)])
def test_a_triple_is_degenerate_within_three_degrees_of_a_line(off_deg, degenerate) -> None:
    """Catches a degenerate tolerance that moved (1 or 5 degrees) or a comparison turned: the
    middle robot sees its two neighbours pi - (off) apart."""
    h = 2.0 * math.tan(math.radians(off_deg) / 2.0)
    pos = {1: (0.0, 0.0), 2: (2.0, h), 3: (4.0, 0.0)}
    bs = bearings(pos, 5.0, {1: 0.3, 2: -1.2, 3: 2.0})
    assert degenerate_middle(bs, 2, 1, 3) is degenerate


def test_middle_of_three_collinear_robots_is_found() -> None:
    pos = {1: (0.0, 0.0), 2: (2.0, 0.0), 3: (4.0, 0.0)}
    bs = bearings(pos, 5.0, {1: 0.3, 2: -1.2, 3: 2.0})
    assert degenerate_middle(bs, 2, 1, 3)
    assert is_useless(bs, 2) and not is_useless(bs, 1) and not is_useless(bs, 3)
    # 10 degrees off the line: no longer degenerate
    pos[2] = (2.0, 2.0 * math.tan(math.radians(10)))
    assert not is_useless(bearings(pos, 5.0), 2)
    # the ends must see each other: spread out beyond r_v they do not
    far = {1: (0.0, 0.0), 2: (3.0, 0.0), 3: (6.0, 0.0)}
    assert not is_useless(bearings(far, 5.0), 2)


def _lattice(spacing: float, n: int = 2) -> dict[int, tuple[float, float]]:
    pos, k = {}, 0
    for row in range(-n, n + 1):
        for col in range(-n, n + 1):
            pos[k] = (spacing * (col + 0.5 * row), spacing * row * math.sqrt(3) / 2)
            k += 1
    return pos


def test_hexagonal_lattice_at_the_edge_of_visibility_has_nothing_to_remove() -> None:
    pos = _lattice(0.97 * 5.0)
    bs = bearings(pos, 5.0)
    centre = min(pos, key=lambda k: math.hypot(*pos[k]))
    assert not is_useless(bs, centre)
    # and removing the centre would open its hexagon's six sides
    assert opens_hole(bs, Without(bs, centre), sorted(bs[centre]), 1e-9)


def test_dense_lattice_centre_is_inside_a_simplex_and_can_go() -> None:
    # spacing below r_v / sqrt(3): every second neighbour sees the next, a triangle holds the centre
    pos = _lattice(2.5)
    bs = bearings(pos, 5.0)
    centre = min(pos, key=lambda k: math.hypot(*pos[k]))
    assert is_useless(bs, centre)
    assert not opens_hole(bs, Without(bs, centre), sorted(bs[centre]), 1e-9)


def test_a_removal_that_splits_the_network_opens_a_hole() -> None:
    # 2 is the only link between 1 and 3 (8 apart, r_v = 4.5)
    pos = {1: (0.0, 0.0), 2: (4.0, 0.0), 3: (8.0, 0.0)}
    bs = bearings(pos, 4.5)
    assert not is_useless(bs, 2)
    assert opens_hole(bs, Without(bs, 2), sorted(bs[2]), 1e-9)


def _finished(name: str, **kw) -> CoveragePhase:
    sim = CoveragePhase(load_scenario(name, p_rim=0.0, **kw))
    assert sim.run() == (True, "")
    return sim


def test_an_interior_robot_is_found_redundant_and_removed_with_coverage_kept() -> None:
    sim = _finished("rect-25x20")
    scn, b = sim.scn, sim.planner.b
    tri = next(
        (i, j, k) for i in sorted(b) for j in sorted(b[i]) for k in sorted(b[j]) if i < j < k and k in b[i]
    )
    before = coverage_fraction(scn, sim.episode.alive_positions())
    centre = tuple(np.mean([sim.episode.slot_pos[s] for s in tri], axis=0))
    extra_slot = sim.planner.new_slot()
    extra = sim.episode.spawn(centre)
    sim.episode.assign(extra_slot, extra)
    sim.perception.observe([extra_slot])
    assert sim.redundancy.candidates(sim.planner.b, sim.planner.bases) == [extra_slot]
    track: list[tuple[float, float]] = []
    sim.episode.on_snapshot = lambda s: track.extend(
        p for i, p in zip(s.ids, s.positions, strict=True) if i == extra
    )
    sim.episode.every = 1
    assert sim.removal.remove_redundant(final=True)
    assert (
        extra not in sim.episode.world.robot_ids()
        and sim.removal.removed == 1
        and sim.removal.return_failures == 0
    )
    # it drove home: its last position was at the base station, far from where it stood
    assert math.dist(track[-1], scn.base_stations[0]) < 0.05 * scn.robot.radius
    assert math.dist(track[0], centre) <= 0.8 * scn.robot.radius + 1e-9  # one physics step from its place
    assert coverage_fraction(scn, sim.episode.alive_positions()) == pytest.approx(before)
    assert sim.planner.next_expansion() is None  # no side opened
    assert not sim.removal.remove_redundant(final=True)  # nothing else to remove


def test_a_move_that_makes_a_bare_new_link_opens_a_hole() -> None:
    pos = {1: (0.0, 0.0), 2: (4.0, 0.0), 3: (10.0, 0.0)}
    before = bearings(pos, 4.5)
    pos[3] = (7.0, 0.0)  # now 2-3 is a link with no 2-simplex on either side: new fence
    after = bearings(pos, 4.5)
    assert 3 in after[2] and 3 not in before[2]
    assert opens_hole(before, after, [1, 2, 3], 1e-9)


def _useless_oracle(pos, q, r) -> bool:
    """Brute force on coordinates: a linked pair seen about pi apart (acos), or a linked triple
    holding q with every angle at q short of pi by the margin."""
    ns = [k for k in pos if k != q and math.dist(pos[k], pos[q]) < r]
    linked = {(i, k) for i in ns for k in ns if i != k and math.dist(pos[i], pos[k]) < r}

    def angle(i, k):
        u, v = np.subtract(pos[i], pos[q]), np.subtract(pos[k], pos[q])
        return math.acos(np.clip(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)), -1, 1))

    if any(abs(angle(i, k) - math.pi) < DEGENERATE_TOL for i, k in linked):
        return True
    for i in ns:
        for j in ns:
            for k in ns:
                tri = i < j < k and (i, j) in linked and (j, k) in linked and (i, k) in linked
                if (
                    tri
                    and _bary_inside(pos[q], pos[i], pos[j], pos[k])
                    and _max_angle(pos[q], (pos[i], pos[j], pos[k])) < math.pi - INSIDE_MARGIN
                ):
                    return True
    return False


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(pts=st.lists(st.tuples(st.floats(0, 6), st.floats(0, 6)), min_size=2, max_size=9))
def test_is_useless_matches_brute_force_on_coordinates(pts) -> None:
    pos = dict(enumerate(pts))
    assume(all(math.dist(a, c) > 1e-2 for x, a in enumerate(pts) for c in pts[x + 1 :]))
    b = bearings(pos, 4.0)
    for q in pos:
        assert is_useless(b, q) == _useless_oracle(pos, q, 4.0)
