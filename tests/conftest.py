"""Suite-wide settings, and a guard that fails any test which leaks state into the next one:
the working directory, environment variables, the global random generators (random, numpy),
or files left in the repository outside tmp_path."""

from __future__ import annotations

import os
import random
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

ROOT = Path(__file__).resolve().parent.parent
# Folders whose files a test could leave behind by writing to a relative path; caches excluded.
_WATCHED = (ROOT, ROOT / "tests", ROOT / "tests" / "floors", ROOT / "swarmphys", ROOT / "benchmarks")

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # no display: pygame renders off-screen
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

# The suite is reproducible: hypothesis draws the same examples on every run and machine, so CI
# never fails on an example a previous run did not see. Explore new examples on purpose with
# `bash scripts/test.sh --hypothesis-profile=explore` (random, more of them).
settings.register_profile("default", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("explore", derandomize=False, deadline=None, print_blob=True, max_examples=200)
settings.load_profile("default")


def _env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k != "PYTEST_CURRENT_TEST"}  # pytest's own


def _files() -> set[str]:
    return {str(p.relative_to(ROOT)) for folder in _WATCHED if folder.is_dir() for p in folder.iterdir()}


def _numpy_state() -> tuple:
    name, keys, pos, has_gauss, cached = np.random.get_state(legacy=True)
    return (name, keys.tobytes(), pos, has_gauss, cached)


@pytest.fixture(autouse=True)
def _no_leaks() -> Iterator[None]:
    cwd, env, files = os.getcwd(), _env(), _files()
    py_rng, np_rng = random.getstate(), _numpy_state()
    yield
    leaks = []
    if os.getcwd() != cwd:
        leaks.append(f"working directory changed to {os.getcwd()}")
    if _env() != env:
        changed = sorted(set(env.items()) ^ set(_env().items()))
        leaks.append(f"environment changed: {changed}")
    if random.getstate() != py_rng:
        leaks.append("the global `random` generator was used or reseeded")
    if _numpy_state() != np_rng:
        leaks.append("numpy's global generator was used or reseeded (derive a default_rng instead)")
    now = _files()
    if now != files:
        leaks.append(f"files appeared or vanished in the repository: {sorted(now ^ files)}")
    assert not leaks, "; ".join(leaks)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Whole runs (tests/runs/) are slow: `pytest -m "not slow"` is the fast lane of unit tests."""
    runs = ROOT / "tests" / "runs"
    for item in items:
        if runs in Path(item.path).parents:
            item.add_marker(pytest.mark.slow)
