"""The package's shape: no import circles, nothing imports upward, small modules and functions,
a short top level, and a README whose map of the code matches the tree. Read from the source with
`ast` (imports inside functions count too), so a circle hidden in a function is caught."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "swarmphys"

# Layers, lowest first: a module may import its own layer and the ones below, never above. A
# module belongs to the layer of the longest prefix of its dotted name listed here. The ROS map
# importer builds floors with the ground-truth geometry of analysis/, so it sits above it.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("extras", "snapshot", "scenario"),
    ("world", "bodies", "algorithms", "analysis"),
    ("scenario.maps",),
    ("control",),
    ("phases",),
    ("state", "trajectories", "render"),
    ("api", "sweeps"),
    ("cli", "__init__", "__main__"),
)
# The event function (eq. 7.5 / 7.6) is a model the robots know, not physics: the algorithms
# invert it to read distances from intensities (8.3.2).
SHARED_MODELS = ("swarmphys.world.events",)
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 80
# Functions allowed over MAX_FUNCTION_LINES, each with the reason.
LONG_FUNCTIONS: dict[str, str] = {}


def _modules() -> dict[str, Path]:
    out = {}
    for p in sorted(PKG.rglob("*.py")):
        rel = p.relative_to(ROOT).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The swarmphys modules `name` imports, wherever the import statement stands."""
    tree = ast.parse(path.read_text(), str(path))
    pkg = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = pkg.split(".")[: len(pkg.split(".")) - (node.level - 1)]
                base = ".".join([*up, base] if base else up)
            found.add(base)
            found.update(f"{base}.{a.name}" for a in node.names)
    return {m for m in found if m in known and m != name}


def _graph() -> nx.DiGraph:
    mods = _modules()
    g = nx.DiGraph()
    g.add_nodes_from(mods)
    for name, path in mods.items():
        for dep in _imports(name, path, set(mods)):
            # importing a package's module runs the package's __init__ first: not an edge of its own
            if not name.startswith(dep + "."):
                g.add_edge(name, dep)
    return g


def _layer(module: str) -> int:
    parts = module.split(".")[1:] or ["__init__"]
    for n in range(len(parts), 0, -1):
        prefix = ".".join(parts[:n])
        for k, names in enumerate(LAYERS):
            if prefix in names:
                return k
    raise AssertionError(f"{module}: no prefix of it is in a layer of this test")


def test_no_import_circles() -> None:
    """Mistake caught: two modules that import each other (also from inside a function)."""
    cycles = [c for c in nx.simple_cycles(_graph()) if len(c) > 1]
    assert not cycles, f"import circles: {cycles[:5]}"


def test_nothing_imports_upward() -> None:
    """Mistake caught: a lower layer (say algorithms/) importing a higher one (world/, phases/)."""
    g = _graph()
    upward = [(a, b) for a, b in g.edges if _layer(b) > _layer(a)]
    assert not upward, f"upward imports: {upward}"


def test_algorithms_see_no_physics() -> None:
    """Mistake caught: the algorithms reading the simulator (world, bodies, control, phases)."""
    g = _graph()
    bad = [
        (a, b)
        for a, b in g.edges
        if a.startswith("swarmphys.algorithms")
        and b.split(".")[1] in ("world", "bodies", "control", "phases", "render")
        and b not in SHARED_MODELS
    ]
    assert not bad, bad


def test_top_level_holds_at_most_eight_modules() -> None:
    top = sorted(p.name for p in PKG.glob("*.py"))
    assert len(top) <= 8, top


@pytest.mark.parametrize("path", sorted(PKG.rglob("*.py")), ids=lambda p: str(p.relative_to(ROOT)))
def test_modules_and_functions_are_small(path: Path) -> None:
    """No module over 500 lines and no function over 80 (but the listed exceptions)."""
    src = path.read_text()
    assert src.count("\n") <= MAX_MODULE_LINES, f"{path.name}: {src.count(chr(10))} lines"
    long = []
    for node in ast.walk(ast.parse(src)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            start = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            n = (node.end_lineno or node.lineno) - start + 1
            key = f"{path.relative_to(ROOT)}:{node.name}"
            if n > MAX_FUNCTION_LINES and key not in LONG_FUNCTIONS:
                long.append(f"{node.name} ({n} lines)")
    assert not long, f"{path.name}: {long}"


def test_readme_map_of_the_code_matches_the_tree() -> None:
    """Every folder of the package has its line in the README's map of the code, and every folder
    the map names exists."""
    text = (ROOT / "README.md").read_text()
    named = set(re.findall(r"^[|\s]*[-*]?\s*`swarmphys/([\w/]+)/`", text, re.M))
    folders = {
        str(p.relative_to(PKG))
        for p in PKG.rglob("*")
        if p.is_dir() and p.name != "__pycache__" and any(p.glob("*.py"))
    }
    assert folders <= named, f"folders missing from the README's map: {sorted(folders - named)}"
    assert named <= folders | {str(p.relative_to(PKG)) for p in PKG.rglob("*") if p.is_dir()}, (
        f"the README's map names folders that do not exist: {sorted(named - folders)}"
    )


def test_no_two_test_files_share_a_name() -> None:
    """Catches a test file named like one in another test folder: the folders are not packages,
    so pytest imports both as one module and refuses the second ("import file mismatch"), an
    error that shows only when the whole suite runs."""
    names = [p.name for p in (ROOT / "tests").rglob("test_*.py")]
    assert sorted(n for n in set(names) if names.count(n) > 1) == []
