"""The state file (formats.md): the network at the end of coverage plus its figures."""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from swarmphys.phases.results import CoverageResult

__all__ = ["FORMAT", "state_dict", "unwritable", "write_atomic", "write_atomic_with", "write_state"]

FORMAT = "swarmphys-state/1"


def state_dict(result: CoverageResult, dispatch: dict[str, Any] | None = None) -> dict[str, Any]:
    """The JSON-ready state of a finished coverage run."""
    scn = result.scenario
    return {
        "format": FORMAT,
        "scenario": scn.name,
        "robot": {"radius": scn.robot.radius, "visibility": scn.robot.visibility},
        "seed": result.seed,
        "robots": [
            {
                "id": r.id,
                "x": round(r.x, 6),
                "y": round(r.y, 6),
                "base_station": r.base_station,
                "alive": r.alive,
            }
            for r in result.robots
        ],
        "edges": [list(e) for e in result.edges],
        "metrics": dict(result.metrics),
        "dispatch": dispatch or result.dispatch or {},
        # the run's goal, as the exit status tells it: fence empty, coverage, events
        "goal": {"ok": result.ok, "min_coverage": result.min_coverage, "reason": result.why_not},
    }


def unwritable(path: str | os.PathLike[str]) -> str | None:
    """Why an output file cannot be written at `path` (checked before a run, not after it), or
    None when it can: a folder there, a missing folder, a folder that is not writable."""
    p = Path(path)
    parent = p.resolve().parent
    if p.is_dir():
        return f"{p}: is a folder, not a file"
    if not parent.is_dir():
        return f"{p}: folder {parent} does not exist"
    if not os.access(parent, os.W_OK):
        return f"{p}: folder {parent} is not writable"
    return None


def write_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write text to a temporary file beside path, then rename it into place."""
    return write_atomic_with(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def write_atomic_with(path: str | os.PathLike[str], write: Callable[[str], object]) -> Path:
    """`write(tmp)` fills a temporary file beside path, which is then renamed into place (on any
    error it is removed: nothing half-written is left)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".part", dir=path.parent)
    try:
        os.close(fd)
        write(tmp)
        os.chmod(tmp, 0o644)  # mkstemp makes files private; a state file is for everyone
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def write_state(result: CoverageResult, path: str | os.PathLike[str]) -> Path:
    return write_atomic(path, json.dumps(state_dict(result), indent=1) + "\n")
