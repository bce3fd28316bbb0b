"""`swarmphys scenarios`: the bundled scenarios, one line each (name and description)."""

from __future__ import annotations

import argparse

from swarmphys.cli.subcommand import Subcommand
from swarmphys.scenario import DEFAULT_SCENARIO, ScenarioError, bundled_scenarios, load_scenario

__all__ = ["SCENARIOS"]


def _arguments(p: argparse.ArgumentParser) -> None:
    """No arguments."""


def _handler(a: argparse.Namespace) -> int:
    for name, path in bundled_scenarios().items():
        try:
            desc = load_scenario(path).description
        except ScenarioError as e:  # pragma: no cover - bundled files are tested
            desc = f"(invalid: {e})"
        mark = " (default)" if name == DEFAULT_SCENARIO else ""
        print(f"{name}{mark}: {desc}")
    return 0


SCENARIOS = Subcommand("scenarios", "list the bundled scenarios", _arguments, _handler)
