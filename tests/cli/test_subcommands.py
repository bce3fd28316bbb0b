"""How the command line is put together: one module per subcommand, declared one way, none of
them importing cli/app.py; the run options derived from CoverageParams."""

from __future__ import annotations

import argparse
import ast
import dataclasses
from pathlib import Path

import swarmphys.cli
from swarmphys.cli.app import SUBCOMMANDS
from swarmphys.cli.coverage_options import COVERAGE_OPTIONS, add_coverage_options, coverage_overrides
from swarmphys.cli.subcommand import Subcommand
from swarmphys.scenario import RULES, SOURCE_PROTOCOLS, CoverageParams

CLI = Path(swarmphys.cli.__file__).parent


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
    return found


def test_no_subcommand_module_imports_main() -> None:
    for path in sorted(CLI.glob("*.py")):
        if path.name not in ("app.py", "__init__.py"):
            assert "swarmphys.cli.app" not in _imports(path), path.name
            assert "swarmphys.cli" not in _imports(path), path.name  # the package imports main


def test_every_subcommand_is_a_subcommand_constant_of_its_own_module() -> None:
    names = [cmd.name for cmd in SUBCOMMANDS]
    assert names == ["run", "scenarios", "import-map", "view", "sweep"]
    for cmd in SUBCOMMANDS:
        assert isinstance(cmd, Subcommand)
        module = cmd.handler.__module__
        assert module == f"swarmphys.cli.{cmd.name.replace('-', '_')}"
        assert cmd.add_arguments.__module__ == module


def test_run_options_are_the_coverage_fields() -> None:
    fields = [f.name for f in dataclasses.fields(CoverageParams)]
    assert list(COVERAGE_OPTIONS) == [f for f in fields if f not in ("touch_sensors", "directions")]
    p = argparse.ArgumentParser()
    add_coverage_options(p)
    unset = vars(p.parse_args([]))
    assert set(unset) == set(COVERAGE_OPTIONS)
    assert all(v is None for v in unset.values())  # unset: the scenario file's value stands
    text = p.format_help()
    for flag, modes in (("--rules", RULES), ("--source-protocol", SOURCE_PROTOCOLS)):
        assert f"{flag} {{{','.join(modes)}}}" in text
    args = p.parse_args(["--p-rim", "0.5", "--no-second-chances", "--rules", "thesis", "--seed", "3"])
    given = {k: v for k, v in coverage_overrides(args).items() if v is not None}
    assert given == {"p_rim": 0.5, "second_chances": False, "rules": "thesis", "seed": 3}
    assert isinstance(given["seed"], int) and isinstance(given["p_rim"], float)
