"""Optional dependencies: a clear one-line message naming the extra to install when one is missing.

The runtime install (`pip install swarmphys`) runs coverage and dispatch and renders videos;
sweeps and ROS map import need extras. Code that needs one calls :func:`require` before importing.
"""

from __future__ import annotations

import importlib.util

__all__ = ["EXTRAS", "MissingExtra", "require"]

# extra -> the import names it provides (pyproject.toml's [project.optional-dependencies])
EXTRAS: dict[str, tuple[str, ...]] = {
    "sweep": ("dask", "distributed", "pandas", "pyarrow", "matplotlib"),
    "maps": ("yaml",),
}


class MissingExtra(ImportError):
    """An optional dependency is not installed; the message says which extra brings it."""


def require(extra: str, what: str) -> None:
    """Raise MissingExtra unless every module of `extra` can be imported; `what` names the
    feature in the message (e.g. "swarmphys sweep")."""
    missing = [m for m in EXTRAS[extra] if importlib.util.find_spec(m) is None]
    if missing:
        raise MissingExtra(
            f"{what} needs the '{extra}' extra ({', '.join(missing)} not installed): "
            f"pip install 'swarmphys[{extra}]'"
        )
