"""Saying what was missed, unreachable area (9.3), the Rips certificate and the
Voronoi picture, against hand counts and independent computations."""

from __future__ import annotations

import itertools
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, box

from swarmphys import load_scenario, run_coverage
from swarmphys.analysis.assess import FinalAnalysis, analyse
from swarmphys.analysis.homology import betti_numbers, floor_holes
from swarmphys.analysis.metrics import free_space, sample_grid
from swarmphys.analysis.reach import coverable, robot_region
from swarmphys.cli.summary import certificate_clause, summary_line, verdict
from swarmphys.render.draw import COLORS, FrameRenderer
from swarmphys.scenario.spec import RobotSpec, Scenario, validate

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


# --------------------------------------------------------------------------- Betti numbers


def z2_rank(rows: list[set[int]], ncols: int) -> int:
    """Rank over Z2 of a 0/1 matrix given as the set of nonzero columns of each row (dense
    Gaussian elimination: the oracle)."""
    m = np.zeros((len(rows), ncols), dtype=np.uint8)
    for i, r in enumerate(rows):
        m[i, list(r)] = 1
    rank = 0
    for c in range(ncols):
        piv = next((i for i in range(rank, len(m)) if m[i, c]), None)
        if piv is None:
            continue
        m[[rank, piv]] = m[[piv, rank]]
        for i in range(len(m)):
            if i != rank and m[i, c]:
                m[i] ^= m[rank]
        rank += 1
    return rank


def brute_betti(n: int, edges: set[tuple[int, int]]) -> tuple[int, int]:
    """b0, b1 of the flag complex's 2-skeleton from the boundary ranks: b0 = V - rank d1,
    b1 = E - rank d1 - rank d2."""
    e = sorted(edges)
    index = {ed: k for k, ed in enumerate(e)}
    tris = [
        t
        for t in itertools.combinations(range(n), 3)
        if all(p in edges for p in itertools.combinations(t, 2))
    ]
    d1 = [{a, b} for a, b in e]  # row per edge, columns vertices
    d2 = [{index[p] for p in itertools.combinations(t, 2)} for t in tris]
    r1, r2 = z2_rank(d1, n), z2_rank(d2, len(e))
    return n - r1, len(e) - r1 - r2


HEX = [(k, (k + 1) % 6) for k in range(6)]
CASES = {
    "triangle": (3, [(0, 1), (1, 2), (0, 2)], (1, 0)),
    "square ring": (4, [(0, 1), (1, 2), (2, 3), (0, 3)], (1, 1)),
    "hexagon ring": (6, HEX, (1, 1)),
    "filled hexagon": (7, HEX + [(k, 6) for k in range(6)], (1, 0)),
    "two components": (5, [(0, 1), (1, 2), (0, 2), (3, 4)], (2, 0)),
    "two rings": (8, [(0, 1), (1, 2), (2, 3), (0, 3), (4, 5), (5, 6), (6, 7), (4, 7)], (2, 2)),
    "lone robot": (1, [], (1, 0)),
}


@pytest.mark.parametrize("name", list(CASES))
def test_betti_of_hand_built_complexes(name: str) -> None:
    n, edges, expected = CASES[name]
    assert betti_numbers(range(n), edges) == expected


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 9), data=st.data())
def test_betti_matches_a_dense_rank_computation(n: int, data: st.DataObject) -> None:
    pairs = list(itertools.combinations(range(n), 2))
    edges = set(data.draw(st.lists(st.sampled_from(pairs), unique=True)) if pairs else [])
    assert betti_numbers(range(n), edges) == brute_betti(n, edges)


def test_removing_a_robot_from_the_middle_opens_a_hole() -> None:
    result = run_coverage(load_scenario("rect-25x20"))
    m = result.metrics
    ids = [r.id for r in result.robots]
    assert m["betti"] == [1, 0] and m["floor_holes"] == 0  # covered room, no obstacle
    degree = {i: sum(i in e for e in result.edges) for i in ids}
    middle = max(ids, key=lambda i: degree[i])
    assert degree[middle] == 6
    left = [e for e in result.edges if middle not in e]
    rest = [i for i in ids if i != middle]
    assert betti_numbers(rest, left) == (1, 1)
    index = {i: k for k, i in enumerate(rest)}
    assert brute_betti(len(rest), {(index[a], index[b]) for a, b in left}) == (1, 1)


def _scn(boundary, obstacles=(), barriers=(), base=(1.0, 1.0), r=0.2, rv=3.0, name="t") -> Scenario:
    return validate(
        Scenario(
            name=name,
            boundary=tuple(boundary),
            obstacles=tuple(tuple(o) for o in obstacles),
            barriers=tuple(tuple(b) for b in barriers),
            base_stations=(base,),
            robot=RobotSpec(r, rv),
        )
    )


def rect(x0: float, y0: float, x1: float, y1: float) -> list[tuple[float, float]]:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def test_floor_holes_count_obstacles_that_stand_apart() -> None:
    scn = _scn(
        rect(0, 0, 20, 10),
        obstacles=[
            rect(2, 2, 3, 3),  # apart: a hole
            rect(6, 2, 8, 4),
            rect(7, 3, 9, 5),  # overlaps the one before: together one hole
            rect(12, 0, 13, 2),  # against the wall: no hole
        ],
        barriers=[[(15, 4), (17, 6)], [(19, 5), (20, 5)]],  # free-standing: a hole; touching: none
    )
    assert floor_holes(scn) == 3


# --------------------------------------------------------------------------- unreachable area

# Room A (10 x 10) holds the base; a slot 0.3 wide (narrower than 2R = 0.4) runs 3.92 east to
# room B (3.96 x 3.96). Robot centres reach at most x = 10 - sqrt(R^2 - 0.15^2) = 9.8677 in the
# slot's mouth, and see r_v = 3 from there: the slot up to x = 12.867 is visible, the rest of
# it and all of B (4.05 or more away) are not. Unreachable: 3.96^2 + (13.92 - 12.867) * 0.3.
SLOT = [
    *[(0, 0), (10, 0), (10, 4.85), (13.92, 4.85), (13.92, 3.0), (17.88, 3.0), (17.88, 6.96)],
    *[(13.92, 6.96), (13.92, 5.15), (10, 5.15), (10, 10), (0, 10)],
]
SLOT_UNREACHABLE = 3.96**2 + (13.92 - (10 - (0.2**2 - 0.15**2) ** 0.5 + 3.0)) * 0.3


def test_unreachable_area_behind_a_narrow_slot() -> None:
    scn = _scn(SLOT, base=(5.0, 5.0))
    region = robot_region(scn)
    assert region.geom_type == "Polygon" and region.bounds[2] == pytest.approx(9.8677, abs=1e-3)
    samples, cell = sample_grid(free_space(scn), 0.02)
    lost = ~coverable(scn, samples, region)
    assert lost.sum() * cell * cell == pytest.approx(SLOT_UNREACHABLE, rel=0.01)
    assert box(13.92, 3.0, 17.88, 6.96).contains(Point(samples[lost].mean(axis=0)))


def test_an_uncovered_sliver_no_body_gets_into_is_unreachable() -> None:
    """Catches counting a sliver narrower than a robot as reachable free space because a robot
    standing at its mouth could see into it: on raw SLAM maps (the notches of ragged walls, the
    gaps between specks) that made the project's coverage of the reachable read 0.94-0.97 where
    the grid check, counting only cells a robot centre can reach, read 0.999. With one robot in
    room A, the whole slot (0.3 wide, 2R = 0.4) is uncovered: all of it beyond 2R of where robot
    centres get to (a body's reach, R, past a body's edge) is unreachable, not only the part
    beyond sight."""
    scn = _scn(SLOT, base=(5.0, 5.0))
    fa = analyse(scn, np.array([[5.0, 5.0]]), [0], [])
    # the coverage samples are r_v / 25 = 0.12 apart: three rows of them run down the slot,
    # reachable up to 2R past the robot region's tip at x = 9.8677
    beyond = 13.92 - (9.8677 + 0.4)
    assert fa.unreachable_area == pytest.approx(3.96**2 + beyond * 3 * 0.12, rel=0.01)
    assert fa.unreachable_area > SLOT_UNREACHABLE + 0.8


def test_run_reports_unreachable_area_and_coverage_of_the_rest() -> None:
    m = run_coverage(_scn(SLOT, base=(5.0, 5.0))).metrics
    # no robot gets into the slot and none sees far into it from room A: all of it is
    # uncovered, and no robot body comes within R of it past its mouth: unreachable with room B
    assert m["unreachable_area"] == pytest.approx(3.96**2 + (13.92 - 10.27) * 0.3, rel=0.03)
    assert m["coverage_reachable"] >= 0.99 > m["coverage_fraction"]
    if m["complete"] and all(r["area"] - r["unreachable"] < 1e-9 for r in m["unreached"]):
        assert verdict(m) == f"complete ({m['unreachable_area']:.1f} m^2 unreachable)"


# --------------------------------------------------------------------------- unreached regions

# A 14 x 10 room and a 3 x 3 pocket sealed by four walls 0.5 thick: 625 grid cells of 0.12
# (r_v / 25) fit it exactly, 9 m^2, and no robot can get in.
POCKET = [
    rect(8.5, 2.5, 12.5, 3.0),
    rect(8.5, 6.0, 12.5, 6.5),
    rect(8.5, 2.5, 9.0, 6.5),
    rect(12.0, 2.5, 12.5, 6.5),
]


@pytest.mark.slow
def test_a_sealed_pocket_is_reported_unreached_and_hatched() -> None:
    scn = _scn(rect(0, 0, 14, 10), obstacles=POCKET, base=(3.0, 5.0))
    result = run_coverage(scn)
    m = result.metrics
    pocket = box(9.0, 3.0, 12.0, 6.0)
    inside = [r for r in m["unreached"] if pocket.contains(Point(r["at"]))]
    assert len(inside) == 1
    assert inside[0]["area"] == pytest.approx(9.0, abs=0.05) == inside[0]["unreachable"]
    assert m["unreachable_area"] >= 9.0 - 0.05
    assert all(r["area"] > np.pi * 0.2**2 for r in m["unreached"])  # nothing smaller than a robot
    # the final frame hatches the pocket and nothing is hatched where robots stand
    shot = result.final
    assert shot is not None and len(shot.unreached) == len(m["unreached"])
    fr = FrameRenderer(scn)
    surf = fr.render(shot)
    (x0, y1), (x1, y0) = fr.world_to_screen(9.1, 3.1), fr.world_to_screen(11.9, 5.9)
    pix = {tuple(surf.get_at((x, y)))[:3] for x in range(x0, x1) for y in range(y0, y1)}
    assert COLORS["unreached"] in pix
    xr, yr = fr.world_to_screen(3.0, 5.0)
    around = {tuple(surf.get_at((xr + dx, yr + dy)))[:3] for dx in range(-20, 21) for dy in range(-20, 21)}
    assert COLORS["unreached"] not in around


def _m(**kw: object) -> dict:
    base = {
        "complete": True,
        "incomplete_reason": "",
        "coverage_fraction": 0.435,
        "unreached": [],
        "unreachable_area": 0.0,
        "robots": 3,
        "bound_area": 9,
        "ratio": 0.333,
        "steps": 5,
        "physics_steps": 50,
        "wall_time_s": 0.1,
        "coverage_reachable": 0.435,
    }
    base.update(kw)
    return base


def test_summary_says_what_was_missed() -> None:
    missed = [{"area": 500.0, "at": [1, 1], "unreachable": 0.0}] + [
        {"area": 3.0, "at": [2, 2], "unreachable": 0.0}
    ] * 13
    assert verdict(_m(unreached=missed)) == "fence empty; 43.5 % covered: 14 unreached regions, 539.0 m^2"
    sealed = [{"area": 9.0, "at": [1, 1], "unreachable": 9.0}]
    assert verdict(_m(unreached=sealed, unreachable_area=9.0)) == "complete (9.0 m^2 unreachable)"
    assert verdict(_m()) == "complete"
    assert verdict(_m(complete=False, incomplete_reason="max_robots (3) reached")).startswith("INCOMPLETE")
    line = summary_line("x", _m(unreached=sealed, unreachable_area=9.0, betti=[1, 2], floor_holes=2))
    assert "complete (9.0 m^2 unreachable)" in line and "no coverage hole" not in line  # 43.5 %
    full = _m(unreached=sealed, unreachable_area=9.0, betti=[1, 2], floor_holes=2, coverage_reachable=1.0)
    assert "no coverage hole" in summary_line("x", full)


def test_certificate_clause() -> None:
    """Mistake caught: the certificate claimed where it does not hold (43.5 % measured covered,
    or a fence that is not empty)."""
    covered = {"coverage_fraction": 1.0, "coverage_reachable": 1.0}
    assert certificate_clause(_m(betti=[1, 2], floor_holes=2, **covered)).endswith("no coverage hole")
    assert certificate_clause(_m(betti=[1, 2], floor_holes=2)).endswith("the certificate does not apply")
    open_fence = _m(betti=[1, 0], floor_holes=0, complete=False, **covered)
    assert certificate_clause(open_fence).endswith("(the fence is not empty: no certificate)")
    assert "1 possible coverage hole" in certificate_clause(_m(betti=[1, 3], floor_holes=2))
    assert "in 2 pieces" in certificate_clause(_m(betti=[2, 0], floor_holes=0))
    assert certificate_clause(_m()) is None


def test_hexagonality_and_voronoi_png(tmp_path) -> None:
    from PIL import Image

    from swarmphys.analysis.voronoi import hexagonality, voronoi_cells
    from swarmphys.api import render_voronoi_png
    from swarmphys.render.voronoi_png import CELL_COLORS

    result = run_coverage(load_scenario("rect-25x20"))
    cells = voronoi_cells(load_scenario("rect-25x20"), result.positions())
    assert result.metrics["hexagonality"] == pytest.approx(hexagonality(cells), abs=1e-4)
    out = render_voronoi_png(result.scenario, result.final, tmp_path / "v.png")
    with Image.open(out) as im:
        colours = {c for _, c in im.convert("RGB").getcolors(1 << 20)}
    assert CELL_COLORS["hexagon"] in colours and CELL_COLORS["boundary"] in colours


@settings(max_examples=80, deadline=None)
@given(
    radii=st.lists(st.floats(0.5, 3.0), min_size=3, max_size=12),
    cx=st.floats(-5, 5),
    cy=st.floats(-5, 5),
)
def test_shoelace_is_the_signed_area_of_any_star_shaped_ring(radii, cx, cy) -> None:
    """Catches a shoelace formula with the wrong neighbour (a ring rolled by two, which a
    triangle hides) or the wrong sign: a ring of 3-12 vertices round (cx, cy), one per equal
    angle at the given radii, against shapely's area; clockwise the area is negative."""
    from shapely.geometry import Polygon

    from swarmphys.analysis.cells import shoelace

    n = len(radii)
    a = 2 * np.pi * np.arange(n) / n
    ring = np.column_stack([cx + np.array(radii) * np.cos(a), cy + np.array(radii) * np.sin(a)])
    area = Polygon(ring).area
    assert shoelace(ring) == pytest.approx(area, rel=1e-9, abs=1e-9)
    assert shoelace(ring[::-1]) == pytest.approx(-area, rel=1e-9, abs=1e-9)


@settings(max_examples=80, deadline=None)
@given(
    pts=st.lists(st.tuples(st.floats(-3.0, 14.0), st.floats(-3.0, 11.0)), min_size=3, max_size=8),
)
def test_rasterise_marks_exactly_the_cell_centres_inside_the_polygon(pts) -> None:
    """Catches a scanline fill that drops the first or last row or column, or loses cells of a
    polygon reaching past the grid: every cell (r, c) of a 12 x 9 grid against shapely's
    point-in-polygon test at (r, c), for the convex hull of random points (partly off the grid)."""
    from shapely.geometry import MultiPoint

    from swarmphys.analysis.cells import rasterise

    hull = MultiPoint([(x + 0.013, y + 0.029) for x, y in pts]).convex_hull  # no vertex on a centre
    if hull.geom_type != "Polygon" or hull.area < 1e-3:
        return
    got = rasterise(hull, (12, 9))
    rr, cc = np.mgrid[0:12, 0:9]
    import shapely

    truth = shapely.contains_xy(hull, rr.ravel().astype(float), cc.ravel().astype(float)).reshape(12, 9)
    assert (got == truth).all()


def test_the_betti_numbers_of_no_robot_at_all_are_zero() -> None:
    """Catches an empty network reported as one component: no vertex, no component, no hole."""
    assert betti_numbers([], []) == (0, 0)
    assert betti_numbers([7], [(7, 7)]) == (1, 0)  # a self-link is no edge


def test_the_reachable_coverage_is_written_like_coverage_fraction() -> None:
    """Catches the state file's coverage_reachable written at another precision than
    coverage_fraction (6 decimals): with nothing unreachable the two are the same measure, so
    a run that saw 2 samples of 3 must read 0.666667 in both, not 0.6666667 in one."""
    two_thirds = 2.0 / 3.0
    fa = FinalAnalysis(two_thirds, (), 0.0, two_thirds, None, (1, 0), 0)
    assert fa.metrics()["coverage_reachable"] == 0.666667
