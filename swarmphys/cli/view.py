"""`swarmphys view STATE.json`: a finished state file in the live window (or as a PNG).

A state file holds the final robots, the neighbour edges and the metrics (formats.md), not the
floor: the floor is the bundled scenario the file names, or the file given with --scenario.
What the file does not hold is not drawn: headings (no ticks on the bodies) and edge kinds
(every edge is drawn as a plain one).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from swarmphys.cli.options import check_display, frame_size, writable
from swarmphys.cli.subcommand import BadInput, Subcommand
from swarmphys.render import render_png
from swarmphys.render.plan import fit_size
from swarmphys.render.viewer import Viewer
from swarmphys.scenario import Scenario, ScenarioError, bundled_scenarios
from swarmphys.scenario.maps.source import load_any
from swarmphys.snapshot import EdgeKind, Snapshot
from swarmphys.world.physics import DT

__all__ = ["VIEW", "StateError", "load_state", "state_snapshot"]


class StateError(ValueError):
    """A state file that cannot be shown: names the file, the key and the problem."""

    def __init__(self, file: str | Path, key: str, problem: str) -> None:
        super().__init__(f"{file}: {key}: {problem}")


def load_state(path: str | Path) -> dict[str, Any]:
    """Read and check what the window needs of a state file (format swarmphys-state/1)."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as e:
        raise StateError(path, "(file)", e.strerror or str(e)) from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise StateError(path, "(file)", f"not JSON ({e})") from None
    if not isinstance(data, dict):
        raise StateError(path, "(file)", "not a JSON object")
    if not str(data.get("format", "")).startswith("swarmphys-state/"):
        raise StateError(path, "format", f"expected 'swarmphys-state/1', got {data.get('format')!r}")
    for key, kind in (("scenario", str), ("robot", dict), ("robots", list), ("edges", list)):
        if not isinstance(data.get(key), kind):
            raise StateError(path, key, f"missing or not a {kind.__name__}")
    for key in ("radius", "visibility"):
        if not _number(data["robot"].get(key)) or data["robot"][key] <= 0:
            raise StateError(path, f"robot.{key}", "missing or not a positive number")
    ids = set()
    for i, r in enumerate(data["robots"]):
        if not (isinstance(r, dict) and isinstance(r.get("id"), int) and _number(r.get("x"))):
            raise StateError(path, f"robots[{i}]", "needs an integer id and numbers x, y")
        if not _number(r.get("y")):
            raise StateError(path, f"robots[{i}].y", "missing or not a number")
        ids.add(r["id"])
    for i, pair in enumerate(data["edges"]):
        if not (isinstance(pair, list) and len(pair) == 2 and all(v in ids for v in pair)):
            raise StateError(path, f"edges[{i}]", f"{pair!r} is not a pair of robot ids")
    if not isinstance(data.get("metrics", {}), dict):
        raise StateError(path, "metrics", "not an object")
    return data


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def state_snapshot(data: dict[str, Any]) -> Snapshot:
    """The snapshot a state file describes: robots (alive or not, base stations), edges, metrics."""
    robots = data["robots"]
    m = data.get("metrics", {})
    index = {r["id"]: k for k, r in enumerate(robots)}
    edges = np.array([(index[a], index[b]) for a, b in data["edges"]], dtype=int).reshape(-1, 2)
    if "complete" in m:
        verdict = "complete" if m["complete"] else f"incomplete: {m.get('incomplete_reason', '')}"
    else:
        verdict = ""
    steps = int(m.get("physics_steps", 0) or 0)
    cov = m.get("coverage_fraction")
    return Snapshot(
        time=steps * DT,
        step=steps,
        cycle=int(m.get("steps", 0) or 0),
        ids=np.array([r["id"] for r in robots], dtype=int),
        positions=np.array([(r["x"], r["y"]) for r in robots], dtype=float).reshape(-1, 2),
        angles=np.full(len(robots), np.nan),  # headings are not in the file
        alive=np.array([bool(r.get("alive", True)) for r in robots], dtype=bool),
        base=np.array([bool(r.get("base_station", False)) for r in robots], dtype=bool),
        moving=np.zeros(len(robots), dtype=bool),
        edges=edges,
        edge_kinds=np.full(len(edges), EdgeKind.NORMAL, dtype=int),
        just_placed=-1,
        radius=float(data["robot"]["radius"]),
        visibility=float(data["robot"]["visibility"]),
        coverage=float(cov) if _number(cov) else math.nan,
        caption=" ".join(p for p in ("state file:", verdict) if p),
    )


def _floor(data: dict[str, Any], state: str, scenario: str | None) -> Scenario:
    """The floor of the state file: --scenario, else the bundled scenario it names."""
    name = data["scenario"]
    if scenario is None and name not in bundled_scenarios():
        raise StateError(
            state, "scenario", f"{name!r} is not a bundled scenario; give its file with --scenario"
        )
    robot = data["robot"]
    # a ROS map YAML works here as in `swarmphys run MAP.yaml`
    return load_any(scenario or name, radius=robot["radius"], visibility=robot["visibility"])


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("state", help="a state file written by `swarmphys run --state`")
    p.add_argument("--scenario", help="the scenario file of the run (default: the bundled one it names)")
    p.add_argument("--size", type=frame_size, help="the box the window fits in, WxH")
    p.add_argument("--png", help="write the picture to this PNG instead of opening a window")


def _handler(a: argparse.Namespace) -> int:
    try:
        data = load_state(a.state)
        scn = _floor(data, a.state, a.scenario)
    except (StateError, ScenarioError) as e:
        raise BadInput(str(e)) from None
    snap = state_snapshot(data)
    if a.png:
        writable("--png", Path(a.png))
        render_png(scn, snap, a.png, size=fit_size(scn, a.size))
        return 0
    driver = check_display("view", "write a picture instead with --png FILE")
    with Viewer(scn, size=fit_size(scn, a.size), driver=driver, title=f"swarmphys: {a.state}") as viewer:
        viewer.hold(snap)
    return 0


VIEW = Subcommand(
    "view",
    "show a state file (the network at the end of a run) in the live window, or as a PNG",
    _arguments,
    _handler,
)
