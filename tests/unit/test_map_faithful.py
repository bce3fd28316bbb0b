"""Maps kept faithful: every occupied or unknown island stays an obstacle, the simplified floor
reaches into no wall cell by more than half a cell, round pillars stay round, despeckling only
on request; the grid oracle (read from the image and YAML alone) and the corridor bound."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon

from swarmphys import import_map, load_scenario, run_coverage
from swarmphys.analysis.corridors import corridor_bound
from swarmphys.analysis.grid import Grid, cell_clearance, grid_check, reachable, read_grid, wall_gaps
from swarmphys.scenario import ScenarioError
from swarmphys.scenario.spec import Scenario
from tests.floors.maps import pillared_arena, write_grid, yard

ROOT = Path(__file__).resolve().parent.parent.parent
BUNDLED_MAPS = {  # bundled scenario -> its map, and the import's free_thresh (maps/import.sh)
    "gdc-3ne": ("maps/gdc-3ne/3ne.yaml", None),
    "aws-hospital": ("maps/aws-hospital/hospital.yaml", 0.196),
    "ipa-apartment": ("maps/ipa-apartment/map.yaml", None),
    "aws-bookstore": ("maps/aws-bookstore/map.yaml", None),
}


def _floor(scn: Scenario) -> Polygon:
    return Polygon(scn.boundary, list(scn.obstacles))


def _deepest(grid: Grid, scn: Scenario) -> float:
    """How far (cells) the floor's outline reaches into the wall cells at most: each outline
    point's distance to the nearest free cell, sampled every tenth of a cell."""
    inverse = Grid(~grid.blocked, grid.resolution, grid.origin)  # its "obstacles" are free cells
    pts = []
    for ring in (scn.boundary, *scn.obstacles):
        line = shapely.segmentize(shapely.LineString([*ring, ring[0]]), grid.resolution / 10)
        pts.append(shapely.get_coordinates(line))
    gaps, _ = wall_gaps(inverse, np.vstack(pts), 3 * grid.resolution)
    return float(gaps.max()) / grid.resolution


def _wall_centres_inside(grid: Grid, scn: Scenario) -> int:
    """Wall cells (occupied or unknown) whose centre the floor polygon holds (a centre on its
    outline, within rounding, is half a cell deep: allowed)."""
    xy = grid.to_map(np.argwhere(grid.blocked))
    floor = _floor(scn)
    shapely.prepare(floor)
    inside = xy[shapely.contains_xy(floor, xy[:, 0], xy[:, 1])]
    return int(np.count_nonzero(shapely.distance(floor.boundary, shapely.points(inside)) > 1e-7))


def test_a_one_cell_post_and_a_post_of_0_6_m_stay_obstacles_and_no_robot_stands_on_them(
    tmp_path: Path,
) -> None:
    """Mistake caught: dropping occupied islands smaller than a robot body (a 0.6 m post is
    0.28 m^2 against pi R^2 = 0.5 m^2 at R = 0.4), or simplifying a post away; then a robot
    stands on it."""
    y = yard(tmp_path)
    made = import_map(y, radius=0.4, visibility=3.0)
    assert len(made.scenario.obstacles) == 2
    floor = _floor(made.scenario)
    for x, yy in ((2.025, 2.025), (4.0, 4.0)):  # the one cell's centre, the post's centre
        assert not floor.contains(Point(x, yy))
    result = run_coverage(made.scenario)
    grid = read_grid(y)
    check = grid_check(grid, result.positions(), 0.4, 3.0, made.scenario.base_stations)
    assert check.on_blocked == 0 and check.too_close == 0
    assert check.coverage >= 0.99


def test_despeckling_is_an_option_with_a_size_and_is_reported(tmp_path: Path) -> None:
    """Mistake caught: the importer choosing to drop noise for the user, or dropping it without
    saying what and where."""
    y = yard(tmp_path, posts=((2.0, 2.0, 0.0), (4.0, 4.0, 0.6)))
    kept = import_map(y, radius=0.1, visibility=1.5)
    assert len(kept.scenario.obstacles) == 2 and not kept.report.despeckled
    assert "kept as an obstacle" in " ".join(kept.report.lines())
    for size in (4, "0.01 m2", "0.01m^2"):  # 4 cells of 0.05 m = 0.01 m^2
        made = import_map(y, radius=0.1, visibility=1.5, despeckle=size)
        assert len(made.scenario.obstacles) == 1  # the one cell freed, the 0.6 m post (113 cells) kept
        ((x, yy, area),) = made.report.despeckled
        assert math.dist((x, yy), (2.025, 2.025)) < 1e-6 and area == pytest.approx(0.0025)
        assert "despeckled: 1 islands" in " ".join(made.report.lines())
    with pytest.raises(ScenarioError, match="--despeckle"):
        import_map(y, despeckle="a lot")


def test_a_round_pillar_three_radii_across_keeps_eight_vertices(tmp_path: Path) -> None:
    """Mistake caught: simplifying a pillar 3 R across to a triangle or a square (Douglas-Peucker
    at a tolerance of R keeps three or four of its vertices)."""
    made = import_map(pillared_arena(tmp_path), radius=0.105, visibility=1.0)
    assert len(made.scenario.obstacles) == 9
    for pillar in made.scenario.obstacles:
        assert len(pillar) >= 8
        assert Polygon(pillar).area == pytest.approx(math.pi * 0.15**2, rel=0.35)


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_the_floor_never_reaches_more_than_half_a_cell_into_a_wall(
    tmp_path_factory: pytest.TempPathFactory, seed: int
) -> None:
    """Mistake caught: simplifying the free space outward into walls (to a tolerance of R the
    walls moved by up to R, and robots overlapped them by 0.10-0.15 m)."""
    rng = np.random.default_rng(seed)
    grey = np.full((60, 60), 0, dtype=np.uint8)
    grey[2:-2, 2:-2] = 254
    for _ in range(12):  # blobs and specks of occupied or unknown cells
        r, c, h, w = rng.integers(3, 55), rng.integers(3, 55), rng.integers(1, 7), rng.integers(1, 7)
        grey[r : r + h, c : c + w] = rng.choice([0, 205])
    y = write_grid(tmp_path_factory.mktemp("blobs"), "blobs", grey, 0.05)
    grid = read_grid(y)
    try:
        made = import_map(y, radius=0.1, visibility=1.0)
    except ScenarioError:  # the blobs left no room for a robot
        return
    assert _wall_centres_inside(grid, made.scenario) == 0
    assert _deepest(grid, made.scenario) <= 0.5 + 1e-6


@pytest.mark.parametrize("name", sorted(BUNDLED_MAPS))
def test_every_bundled_map_floor_holds_no_wall_cell(name: str) -> None:
    """Mistake caught: a bundled scenario traced by an older importer (specks filled, walls moved
    by R) that no longer matches its map."""
    path, thresh = BUNDLED_MAPS[name]
    grid = read_grid(ROOT / path, thresh)
    scn = load_scenario(name)
    assert _wall_centres_inside(grid, scn) == 0
    assert _deepest(grid, scn) <= 0.5 + 1e-6


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), res=st.sampled_from([0.05, 0.1, 1.0]))
def test_grid_clearance_is_the_exact_distance_to_the_wall_squares(seed: int, res: float) -> None:
    """Mistake caught: measuring clearance centre to centre (off by half a cell) or to the nearest
    centre's square only (off by up to 0.2 cell on diagonals)."""
    rng = np.random.default_rng(seed)
    blocked = rng.random((14, 17)) < 0.12
    grid = Grid(blocked, res, (0.0, 0.0, 0.0))
    clear = cell_clearance(grid)
    squares = np.argwhere(np.pad(blocked, 1, constant_values=True)) - 1.0  # the image's border too
    for i, j in np.argwhere(~blocked):
        dd = np.maximum(np.abs(squares - (i, j)) - 0.5, 0.0)
        assert clear[i, j] == pytest.approx(float(np.hypot(dd[:, 0], dd[:, 1]).min()) * res)
    pts = grid.to_map(rng.uniform(-0.5, [13.5, 16.5], size=(40, 2)))
    gaps, on = wall_gaps(grid, pts, 100.0)
    for p, g, o in zip(grid.to_cells(pts), gaps, on, strict=True):
        dd = np.maximum(np.abs(squares - p) - 0.5, 0.0)
        exact = float(np.hypot(dd[:, 0], dd[:, 1]).min()) * res
        assert (o and g == 0.0) or (not o and g == pytest.approx(exact))


def test_grid_oracle_reads_thresholds_and_connects_from_the_base(tmp_path: Path) -> None:
    """Mistake caught: counting unknown grey (205) as free, or cells a robot cannot get to as
    reachable (a room behind a gap narrower than 2 R)."""
    grey = np.full((40, 80), 0, dtype=np.uint8)
    grey[2:38, 2:38] = 254
    grey[2:38, 42:78] = 254
    grey[19:21, 38:42] = 254  # a gap of 0.1 m at 0.05 m per cell: too narrow for R = 0.1
    grey[30:36, 5:10] = 205  # unknown
    grid = read_grid(write_grid(tmp_path, "two", grey, 0.05))
    assert grid.blocked[32, 7] and not grid.blocked[10, 10]
    reach = reachable(grid, 0.1, [(0.5, 1.0)])
    assert reach[20, 20] and not reach[20, 60]
    assert not reach[32, 7]


def test_the_corridor_bound_counts_a_single_file_and_no_room(tmp_path: Path) -> None:
    """Mistake caught: a bound that charges a 40 m corridor by its area (4-11 robots where a
    single file of 17 is needed), or one that is not a lower bound (above the file's count), or
    that counts open rooms."""
    grey = np.full((24, 820), 0, dtype=np.uint8)
    grey[2:22, 10:810] = 254  # 40 x 1 m
    grid = read_grid(write_grid(tmp_path, "corridor", grey, 0.05))
    clear = cell_clearance(grid)
    reach = reachable(grid, 0.1, [(1.0, 0.6)], clear)
    bound = corridor_bound(~grid.blocked, clear, reach, 0.05, 2.5)
    area = math.floor(2 * 40.0 / (math.sqrt(3) * 2.5**2))
    assert area < bound.robots <= 17  # 17 robots cover it (docs/results.md, hard floors)
    room = np.full((204, 204), 0, dtype=np.uint8)
    room[2:202, 2:202] = 254  # 10 x 10 m
    grid = read_grid(write_grid(tmp_path, "room", room, 0.05))
    clear = cell_clearance(grid)
    reach = reachable(grid, 0.1, [(5.0, 5.0)], clear)
    assert corridor_bound(~grid.blocked, clear, reach, 0.05, 2.5).robots == 0


def test_the_command_line_despeckles_on_request_and_says_so(tmp_path: Path, capsys) -> None:
    """Mistake caught: --despeckle not reaching the import, or its report line missing."""
    from swarmphys.cli.app import main

    y = yard(tmp_path)
    out = tmp_path / "yard.toml"
    assert main(["import-map", str(y), "--despeckle", "4", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "despeckled: 1 islands under 4 cells" in printed and "(2.02, 2.02)" in printed
    assert "--despeckle 4" in out.read_text()  # the file's header says how it was made
    assert main(["import-map", str(y), "--despeckle", "lots", "--out", str(out)]) == 2
    assert "--despeckle" in capsys.readouterr().err


def test_a_map_without_negate_reads_as_negate_0_and_negate_1_inverts(tmp_path: Path) -> None:
    """Catches a default of `negate` other than map_server's 0: a YAML without the key must read
    as white free and black occupied."""
    grey = np.full((10, 12), 254, dtype=np.uint8)
    grey[:, :3] = 0
    path = write_grid(tmp_path, "m", grey, 0.1)
    with_key = read_grid(path).blocked
    path.write_text(path.read_text().replace("negate: 0\n", ""))
    assert (read_grid(path).blocked == with_key).all()
    assert with_key[:, :3].all() and not with_key[:, 3:].any()
    path.write_text(path.read_text() + "negate: 1\n")
    assert (read_grid(path).blocked == ~with_key).all()


@pytest.mark.parametrize("at", [(1.55, 1.25), (0.25, 2.85), (2.95, 0.15)])
def test_on_an_open_grid_a_robot_sees_exactly_the_target_cells_within_r_v(tmp_path: Path, at) -> None:
    """Catches a visibility window cut short on one side, or cells marked seen that are not
    targets: on a grid with no wall every target cell whose centre is within r_v of the robot is
    seen, and nothing else (brute force over every cell), wherever the robot stands."""
    from swarmphys.analysis.grid import grid_coverage

    grid = Grid(np.zeros((31, 32), dtype=bool), 0.1, (0.0, 0.0, 0.0))
    targets = np.ones((31, 32), dtype=bool)
    targets[::3, ::2] = False  # some cells are no target (a robot centre could not stand there)
    seen = grid_coverage(grid, targets, [at], 1.2)
    centres = grid.to_map(np.argwhere(np.ones((31, 32), dtype=bool))).reshape(31, 32, 2)
    within = np.hypot(centres[..., 0] - at[0], centres[..., 1] - at[1]) <= 1.2 - 1e-9
    near_edge = np.abs(np.hypot(centres[..., 0] - at[0], centres[..., 1] - at[1]) - 1.2) < 1e-6
    assert not (seen & ~targets).any()
    assert ((seen == (within & targets)) | near_edge).all()
    assert seen.sum() > 100


def test_a_plain_room_imports_as_its_four_walls_and_one_post_as_its_own_ring(tmp_path: Path) -> None:
    """Catches the report's vertex count off by a ring's closing point, and scenario keys passed
    to load_map lost or kept when None: a 4 m x 3 m room with one square post; the report
    counts the vertices the scenario holds, each ring's first point once."""
    from swarmphys import load_map

    grey = np.full((80, 100), 0, dtype=np.uint8)  # 0.05 m cells: 5 m x 4 m with walls
    grey[10:70, 10:90] = 254
    grey[30:40, 40:50] = 0  # a 0.5 m post
    y = write_grid(tmp_path, "room", grey, 0.05)
    made = import_map(y, radius=0.1, visibility=1.5)
    scn = made.scenario
    assert made.report.vertices == len(scn.boundary) + sum(len(o) for o in scn.obstacles)
    assert len(scn.obstacles) == 1 and len(scn.boundary) >= 4 and len(scn.obstacles[0]) >= 4
    loaded = load_map(y, radius=0.1, visibility=1.5, seed=7, max_robots=None)
    assert loaded.coverage.seed == 7 and loaded.coverage.max_robots is None
