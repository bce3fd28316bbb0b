"""docs/formats.md stays in step with the code: every TOML example in it loads as a scenario and
every JSON example parses as a state file of the current format."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from swarmphys import load_scenario
from swarmphys.state import FORMAT

ROOT = Path(__file__).resolve().parents[2]
FORMATS = ROOT / "docs" / "formats.md"


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"^```{lang}\n(.*?)^```", FORMATS.read_text(), re.M | re.S)


def test_formats_has_examples() -> None:
    """Mistake caught: a fence typo that hides every example from the tests below."""
    assert len(_blocks("toml")) >= 2 and len(_blocks("json")) >= 1


@pytest.mark.parametrize("k", range(len(_blocks("toml"))))
def test_toml_examples_load(k: int, tmp_path: Path) -> None:
    """Mistake caught: a documented key the loader refuses (or a renamed key)."""
    f = tmp_path / "example.toml"
    f.write_text(_blocks("toml")[k])
    scn = load_scenario(f)
    assert scn.name and scn.base_stations


@pytest.mark.parametrize("k", range(len(_blocks("json"))))
def test_json_examples_are_states(k: int) -> None:
    """Mistake caught: a documented state that is not JSON, or of another format."""
    state = json.loads(_blocks("json")[k])
    assert state["format"] == FORMAT
    assert {"robots", "edges", "metrics"} <= state.keys()
