"""The library of scenarios that ship inside the package (the files of scenario/bundled/), by name."""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

from swarmphys.scenario.values import ScenarioError

__all__ = ["DEFAULT_SCENARIO", "bundled_scenarios", "resolve"]

DEFAULT_SCENARIO = "rect-25x20"

_NOT_FOUND = "no such file or bundled scenario (see `swarmphys scenarios`)"


def bundled_scenarios() -> dict[str, Path]:
    """Name -> path of every scenario that ships inside the package (sorted by name)."""
    folder = resources.files("swarmphys.scenario.bundled")
    found = {
        entry.name[: -len(".toml")]: Path(str(entry))
        for entry in folder.iterdir()
        if entry.name.endswith(".toml") and entry.is_file()
    }
    return dict(sorted(found.items()))


def resolve(source: str | os.PathLike[str]) -> Path:
    """A path to an existing file, or the bundled scenario of that name (else ScenarioError)."""
    path = Path(source)
    if path.is_file():
        return path
    if isinstance(source, str):
        bundled = bundled_scenarios().get(source)
        if bundled is not None:
            return bundled
    raise ScenarioError(str(source), "file", _NOT_FOUND)
