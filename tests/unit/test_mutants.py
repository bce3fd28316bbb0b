"""The mutation benchmark's mutants: each kind of mistake is made where it should be, the rest of
the file is left byte for byte, and what must not be mutated is not."""

from __future__ import annotations

import ast
import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _module():
    spec = importlib.util.spec_from_file_location("bench_mutants", ROOT / "benchmarks" / "mutants.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["bench_mutants"] = mod
    spec.loader.exec_module(mod)
    return mod


M = _module()

SOURCE = '''"""Doc 3."""
__all__ = ["f"]
LIMIT = 3  # the limit, in R (a comment with a degree sign: 30 \u00b0)


def f(a: int = 2, b: float = 0.5) -> bool:
    """Docstring 7."""
    if a < LIMIT and b >= 0.0:
        return min(a, 4) + b * 2 > 1
    return not a == b
'''


def _texts(source: str) -> dict[str, str]:
    data = source.encode()
    return {m.what + f"@{m.line}": m.apply(data).decode() for m in M.mutants("x.py", data)}


def test_each_kind_of_mistake_is_made_and_leaves_the_rest_of_the_file():
    """Catches a mutator that rewrites more than its node (comments or other lines lost) or
    misses a kind of mistake the table counts."""
    texts = _texts(SOURCE)
    assert "if (a <= LIMIT) and b >= 0.0:" in texts["Lt -> LtE@8"]
    assert "(a < LIMIT or b >= 0.0)" in texts["And -> Or@8"]
    assert "return max(a, 4) + b * 2 > 1" in texts["min -> max@9"]
    assert "(min(a, 4) - b * 2)" in texts["Add -> Sub@9"]
    assert "LIMIT = 4  # the limit, in R (a comment with a degree sign: 30 \u00b0)" in texts["3 -> 4@3"]
    assert "return (a == b)" in texts["Not dropped@10"]
    assert "if (not (a < LIMIT and b >= 0.0)):" in texts["condition negated@8"]
    for text in texts.values():  # one change, everything else byte for byte
        changed = [(x, y) for x, y in zip(SOURCE.splitlines(), text.splitlines(), strict=True) if x != y]
        assert len(changed) == 1
        ast.parse(text)


def test_annotations_defaults_docstrings_and_all_are_handled_apart():
    """Catches mutants of what changes nothing at run time (annotations, docstrings, `__all__`)
    drawn into the sample, where they would count as survivors the tests cannot kill."""
    keys = _texts(SOURCE).keys()
    assert not any(k.endswith("@1") or k.endswith("@2") or k.endswith("@7") for k in keys)
    # the defaults are values the function uses: they are mutated
    assert "2 -> 3@6" in keys and "0.5 -> 0.75@6" in keys
    # but not the annotations of the same line
    assert all("int" not in k and "float" not in k for k in keys)


def test_the_sample_is_the_same_for_the_same_seed_and_differs_between_modules():
    """Catches a draw that depends on the order modules are read in (tables that cannot be
    compared before and after)."""
    data = (ROOT / "swarmphys" / "algorithms" / "rips.py").read_bytes()
    found = M.mutants("swarmphys/algorithms/rips.py", data)
    a = M.sample(found, 5, 0)
    assert a == M.sample(list(reversed(found)), 5, 0)
    assert a != M.sample(found, 5, 1)
    assert len(a) == 5 and a == sorted(a, key=lambda m: (m.start, m.what))
    assert M.sample(found, len(found) + 3, 0) == found
