"""Write a Scenario back as a scenario file (TOML, formats.md) that load_scenario reads unchanged."""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import fields
from typing import Any

from swarmphys.scenario.spec import CoverageParams, DispatchParams, Point, Scenario

__all__ = ["scenario_toml"]

_PER_LINE = 6  # points per line in long point lists


def _num(v: float) -> str:
    """A float as TOML reads it back exactly (the shortest repr; always with a decimal point)."""
    text = repr(float(v))
    return "0.0" if text == "-0.0" else text


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return _num(v)
    return json.dumps(str(v))  # a basic TOML string: JSON escapes are valid TOML escapes


def _points(pts: Iterable[Point], indent: str) -> str:
    items = [f"[{_num(x)}, {_num(y)}]" for x, y in pts]
    if len(items) <= _PER_LINE:
        return "[" + ", ".join(items) + "]"
    rows = [", ".join(items[k : k + _PER_LINE]) for k in range(0, len(items), _PER_LINE)]
    inner = indent + "  "
    return "[\n" + ",\n".join(inner + r for r in rows) + ",\n" + indent + "]"


def _polys(polys: tuple[tuple[Point, ...], ...]) -> str:
    return "[\n" + "".join(f"  {_points(p, '  ')},\n" for p in polys) + "]"


def _changed(obj: Any, default: Any) -> list[tuple[str, Any]]:
    return [
        (f.name, getattr(obj, f.name))
        for f in fields(obj)
        if getattr(obj, f.name) != getattr(default, f.name)
    ]


def scenario_toml(scn: Scenario, comment: str = "") -> str:
    """The scenario as TOML text; `comment` lines go on top as `#` comments. Parameters at their
    defaults are left out."""
    out = [f"# {line}".rstrip() for line in comment.splitlines()]
    out.append(f"name = {_value(scn.name)}")
    if scn.description:
        out.append(f"description = {_value(scn.description)}")
    out.append(f"base_stations = {_points(scn.base_stations, '')}")
    out.append(f"boundary = {_points(scn.boundary, '')}")
    if scn.obstacles:
        out.append(f"obstacles = {_polys(scn.obstacles)}")
    if scn.barriers:
        out.append(f"barriers = {_polys(scn.barriers)}")
    out += ["", "[robot]", f"radius = {_num(scn.robot.radius)}", f"visibility = {_num(scn.robot.visibility)}"]
    cov = _changed(scn.coverage, CoverageParams())
    if cov:
        out += ["", "[coverage]", *(f"{k} = {_value(v)}" for k, v in cov)]
    for ev in scn.events:
        out += ["", "[[events]]", f"at = {_points([ev.at], '')[1:-1]}"]
        out += [f"lambda = {_num(ev.lam)}", f"threshold = {_num(ev.threshold)}"]
    disp = _changed(scn.dispatch, DispatchParams())
    if disp:
        out += ["", "[dispatch]", *(f"{k} = {_value(v)}" for k, v in disp)]
    return "\n".join(out) + "\n"
