"""Any scenario source in one call: a Scenario, a TOML file, a bundled name or a ROS map YAML."""

from __future__ import annotations

import os
from typing import Any

from swarmphys.scenario.load import load_scenario
from swarmphys.scenario.maps.importer import load_map
from swarmphys.scenario.maps.read import is_map_file
from swarmphys.scenario.spec import Scenario

__all__ = ["load_any"]


def load_any(source: str | os.PathLike[str] | Scenario, **overrides: Any) -> Scenario:
    """The validated scenario of `source` with overrides (radius=, seed=, rules=, ...): a map
    YAML is imported with the importer's defaults, anything else loads as a scenario file."""
    if isinstance(source, Scenario):
        return source.with_overrides(**overrides)
    if is_map_file(source):
        return load_map(source, **{k: v for k, v in overrides.items() if v is not None})
    return load_scenario(source, **overrides)
