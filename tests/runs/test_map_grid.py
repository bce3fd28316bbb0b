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

pytestmark = pytest.mark.slow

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


@pytest.mark.skipif(not SHARED.is_dir(), reason="the shared map collection is not here")
@pytest.mark.parametrize("name", _shared())
def test_no_robot_near_a_wall_cell_on_a_shared_real_map(name: str) -> None:
    """Mistake caught: the same on maps the importer was never tuned on (raw SLAM maps, laser
    fans, a 0.02 m grid)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from real_maps import CHOICES, find_yaml
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    y = find_yaml(SHARED / name)
    made = import_map(y, name=name, **CHOICES.get(name, {}))
    _check(made.scenario, y, CHOICES.get(name, {}).get("free_thresh"))
