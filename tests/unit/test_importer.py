"""A ROS map as a scenario (scenario/maps/importer.py): load_map's keyword overrides, split
between the import and the scenario."""

from __future__ import annotations

from pathlib import Path

from swarmphys import load_map
from swarmphys.scenario.spec import CoverageParams
from tests.floors.maps import small_room


def test_load_map_passes_import_keys_to_the_import_and_the_rest_to_the_scenario(tmp_path: Path) -> None:
    """Catches the overrides split the wrong way (or those with a value dropped): name goes to
    the import, seed to the scenario's coverage parameters."""
    seed = CoverageParams().seed + 6  # not the default, so the override shows
    scn = load_map(small_room(tmp_path), radius=0.05, visibility=1.0, name="lab", seed=seed)
    assert scn.name == "lab"
    assert scn.coverage.seed == seed


def test_load_map_keeps_the_defaults_for_overrides_given_as_none(tmp_path: Path) -> None:
    """Catches None overrides (what the command line passes for an option not given) applied
    as values: the scenario keeps its defaults."""
    scn = load_map(small_room(tmp_path), radius=0.05, visibility=1.0, name=None, seed=None)
    assert scn.name == "room"  # the map file's stem
    assert scn.coverage == CoverageParams()
