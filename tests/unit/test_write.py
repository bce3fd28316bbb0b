"""Writing a scenario back as TOML (scenario/write.py): what is written loads back unchanged."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from swarmphys.scenario import load_scenario
from swarmphys.scenario.write import scenario_toml

ROOM = """name = "room"
boundary = [[0, 0], [10, 0], [10, 8], [0, 8]]
base_stations = [[5.0, 4.0]]
barriers = [[[3, 0], [3, 5], [4, 5]]]

[robot]
radius = 0.25
visibility = 2.0
"""


def test_barriers_are_written_and_load_back(tmp_path: Path) -> None:
    """Catches a scenario's barriers (open walls) left out of the file written: the floor read
    back would lose its inner walls."""
    (tmp_path / "room.toml").write_text(ROOM)
    scn = load_scenario(tmp_path / "room.toml")
    assert scn.barriers == (((3.0, 0.0), (3.0, 5.0), (4.0, 5.0)),)
    (tmp_path / "again.toml").write_text(scenario_toml(scn))
    again = load_scenario(tmp_path / "again.toml")
    assert replace(again, source=scn.source) == scn


def test_no_barriers_key_without_barriers(tmp_path: Path) -> None:
    """Catches an empty `barriers` list written for a floor without barriers (a key that says
    nothing, in a file meant to be read)."""
    (tmp_path / "room.toml").write_text(ROOM.replace("barriers = [[[3, 0], [3, 5], [4, 5]]]\n", ""))
    text = scenario_toml(load_scenario(tmp_path / "room.toml"))
    assert "barriers" not in text
