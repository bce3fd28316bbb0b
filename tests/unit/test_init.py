"""Tests of the package's top level (swarmphys/__init__.py)."""

from __future__ import annotations

import subprocess
import sys

HEAVY = ("pandas", "dask", "distributed")  # what the sweep runner brings


def test_importing_the_package_leaves_the_sweep_stack_unloaded() -> None:
    """Catches the sweep runner imported eagerly with the package (the type-checking guard
    inverted): `import swarmphys` for one run must not load pandas and dask (seconds, and an
    ImportError without the `sweep` extra); `swarmphys.sweep` brings them on first use."""
    probe = f"import sys, swarmphys; print([m for m in {HEAVY!r} if m in sys.modules])"
    cmd = [sys.executable, "-c", probe]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, timeout=60)
    assert out.stdout.strip() == "[]"
