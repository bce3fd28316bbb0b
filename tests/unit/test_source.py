"""Any scenario source in one call (scenario/maps/source.py): a map YAML takes the overrides
given and the importer's defaults for those given as None."""

from __future__ import annotations

from pathlib import Path

from swarmphys.scenario.maps.importer import DEFAULT_RADIUS
from swarmphys.scenario.maps.source import load_any
from tests.floors.maps import small_room


def test_a_map_takes_the_overrides_given(tmp_path: Path) -> None:
    """Catches the overrides with a value dropped on the way to the map import: R = 0.05 asked
    for must be the robots' radius, not the importer's default."""
    scn = load_any(small_room(tmp_path), radius=0.05, visibility=1.0)
    assert scn.robot.radius == 0.05 and scn.robot.visibility == 1.0


def test_a_map_takes_the_importers_defaults_for_overrides_given_as_none(tmp_path: Path) -> None:
    """Catches None overrides (options not given on the command line) passed to the import as
    values: radius=None means the importer's default radius, not an error."""
    scn = load_any(small_room(tmp_path), radius=None, visibility=1.0)
    assert scn.robot.radius == DEFAULT_RADIUS
