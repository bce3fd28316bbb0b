"""The grid check after whole runs on real maps: on every bundled map, and on every map of the
shared collection (../shared/real-maps, when present), no robot centre lies closer than R - 1
cell to an occupied or unknown cell and none stands on one, measured on the raw grid by an
oracle that reads the image and YAML alone (swarmphys.analysis.grid), and the reachable free
cells are covered (at least 0.99, grid-measured)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from swarmphys import import_map, load_scenario, run_coverage
from swarmphys.analysis.grid import grid_check, read_grid
from swarmphys.scenario.spec import Scenario

# Whole runs of the largest real maps take a minute or more on a loaded 2-core machine (intel-lab
# 67-77 s measured): the 120 s limit of the rest of the suite is for hangs, not for these.
pytestmark = [pytest.mark.slow, pytest.mark.timeout(600)]

ROOT = Path(__file__).resolve().parent.parent.parent
SHARED = ROOT.parent / "shared" / "real-maps"
BUNDLED_MAPS = {  # bundled scenario -> its map, and the import's free_thresh (maps/import.sh)
    "gdc-3ne": ("maps/gdc-3ne/3ne.yaml", None),
    "aws-hospital": ("maps/aws-hospital/hospital.yaml", 0.196),
    "ipa-apartment": ("maps/ipa-apartment/map.yaml", None),
    "aws-bookstore": ("maps/aws-bookstore/map.yaml", None),
}


def _check(scn: Scenario, yaml_path: Path, free_thresh: float | None) -> None:
    result = run_coverage(scn)
    grid = read_grid(yaml_path, free_thresh)
    r = scn.robot
    check = grid_check(grid, result.positions(), r.radius, r.visibility, scn.base_stations)
    assert check.on_blocked == 0, check
    assert check.too_close == 0, check
    assert check.coverage >= 0.99, check


@pytest.mark.parametrize("name", sorted(BUNDLED_MAPS))
def test_no_robot_near_a_wall_cell_on_a_bundled_map(name: str) -> None:
    """Mistake caught: a floor whose walls the simplification moved (robots overlap the map's
    occupied cells), or obstacles dropped as specks (a robot stands on one)."""
    path, thresh = BUNDLED_MAPS[name]
    _check(load_scenario(name), ROOT / path, thresh)


def _shared() -> list[str]:
    return sorted(p.name for p in SHARED.iterdir() if p.is_dir()) if SHARED.is_dir() else []


def _import_shared(name: str) -> tuple[Scenario, Path, float | None]:
    """A shared map imported with the R, r_v and thresholds benchmarks/real_maps.py uses."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from real_maps import CHOICES, find_yaml
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    y = find_yaml(SHARED / name)
    made = import_map(y, name=name, **CHOICES.get(name, {}))
    return made.scenario, y, CHOICES.get(name, {}).get("free_thresh")


# The shared maps that are bundled (the same image and YAML) import to the bundled scenario
# (`test_a_shared_map_that_is_bundled_imports_to_its_scenario`), so the run of the bundled map
# checks them; the others run here.
@pytest.mark.skipif(not SHARED.is_dir(), reason="the shared map collection is not here")
@pytest.mark.parametrize("name", [n for n in _shared() if n not in BUNDLED_MAPS])
def test_no_robot_near_a_wall_cell_on_a_shared_real_map(name: str) -> None:
    """Mistake caught: the same on maps the importer was never tuned on (raw SLAM maps, laser
    fans, a 0.02 m grid)."""
    _check(*_import_shared(name))


@pytest.mark.skipif(not SHARED.is_dir(), reason="the shared map collection is not here")
@pytest.mark.parametrize("name", [n for n in _shared() if n in BUNDLED_MAPS])
def test_a_shared_map_that_is_bundled_imports_to_its_scenario(name: str) -> None:
    """Mistake caught: a bundled scenario that no longer is what its map imports to (a changed
    importer, or maps/import.sh and the benchmark's choices apart), which would leave the shared
    copy of the map unchecked by the bundled map's run: same floor, obstacles, robot and base."""
    scn, yaml_path, shared_thresh = _import_shared(name)
    bundled = load_scenario(name)
    assert (scn.boundary, scn.base_stations, scn.robot) == (
        bundled.boundary,
        bundled.base_stations,
        bundled.robot,
    )
    assert sorted(scn.obstacles) == sorted(bundled.obstacles)
    path, thresh = BUNDLED_MAPS[name]
    assert shared_thresh == thresh
    for mine, theirs in (
        (ROOT / path, yaml_path),
        *zip(_images(ROOT / path), _images(yaml_path), strict=True),
    ):
        assert mine.read_bytes() == theirs.read_bytes(), (mine, theirs)


def _images(yaml_path: Path) -> list[Path]:
    """The image files beside a map's YAML."""
    return sorted(p for p in yaml_path.parent.iterdir() if p.suffix in (".pgm", ".png"))
