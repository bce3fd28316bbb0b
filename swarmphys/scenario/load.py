"""Loading a scenario: a TOML file (or a bundled name) parsed into the spec and validated.

Parsing checks structure and types only (known keys, tables, points); :func:`validate` then
checks the rules of formats.md. Every problem raises :class:`ScenarioError`.
"""

from __future__ import annotations

import difflib
import os
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from swarmphys.scenario.library import resolve
from swarmphys.scenario.spec import (
    CoverageParams,
    DispatchParams,
    EventSpec,
    RobotSpec,
    Scenario,
    validate,
)
from swarmphys.scenario.values import (
    ScenarioError,
    as_closed,
    as_list,
    as_point,
    as_points,
    is_real,
    join_key,
    show,
)

__all__ = ["load_scenario", "read_toml", "scenario_from_toml"]

_TOP_KEYS = (
    "name",
    "description",
    "boundary",
    "obstacles",
    "barriers",
    "base_stations",
    "robot",
    "coverage",
    "events",
    "dispatch",
)
_TOP_REQUIRED = ("name", "boundary", "base_stations", "robot")
_ROBOT_KEYS = ("radius", "visibility")
_COVERAGE_KEYS = tuple(CoverageParams.__dataclass_fields__)
_EVENT_KEYS = ("at", "lambda", "threshold", "after")
_DISPATCH_KEYS = tuple(DispatchParams.__dataclass_fields__)
_FLOAT_KEYS = {
    "radius",
    "visibility",
    "p_rim",
    "p_failure",
    "placement_noise",
    "lambda",
    "threshold",
    "after",
    "k",
    "wheelbase",
    "max_steer",
    "max_steer_rate",
    "max_speed",
    "max_reverse",
    "k_v",
    "k_o",
    "b",
    "epsilon",
    "time_limit",
    "bearing_noise",
    "intensity_noise",
}


def read_toml(path: Path) -> dict[str, Any]:
    """The parsed TOML document of a file (unreadable, not UTF-8 or bad TOML: ScenarioError)."""
    file = str(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise ScenarioError(file, "file", f"cannot read it: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(file, "toml", f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(file, "toml", str(exc)) from None


def _check_keys(
    file: str, table: Mapping[str, Any], allowed: Iterable[str], required: Iterable[str], prefix: str = ""
) -> None:
    """Only allowed keys (a misspelt one gets a hint), and every required one."""
    allowed = tuple(allowed)
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ScenarioError(file, join_key(prefix, key), f"unknown key{hint}")
    for key in required:
        if key not in table:
            raise ScenarioError(file, join_key(prefix, key), "missing required key")


def _table(
    file: str, key: str, value: Any, allowed: Iterable[str], required: Iterable[str] = ()
) -> dict[str, Any]:
    """A TOML table with only allowed keys; float-typed values converted to float."""
    if not isinstance(value, Mapping):
        raise ScenarioError(file, key, f"expected a table, got {show(value)}")
    _check_keys(file, value, allowed, required, key)
    # Values that are not numbers pass through untouched: validate() names the problem.
    return {k: float(v) if k in _FLOAT_KEYS and is_real(v) else v for k, v in value.items()}


def _events(file: str, value: Any) -> tuple[EventSpec, ...]:
    items = as_list(file, "events", value, "an array of tables [[events]]")
    events = []
    for i, item in enumerate(items):
        key = f"events[{i}]"
        t = _table(file, key, item, _EVENT_KEYS, ("at",))
        at = as_point(file, f"{key}.at", t.pop("at"))
        events.append(EventSpec(at=at, **{"lam" if k == "lambda" else k: v for k, v in t.items()}))
    return tuple(events)


def scenario_from_toml(data: Mapping[str, Any], file: str) -> Scenario:
    """The Scenario a parsed TOML document describes (structure and types only, not validated)."""
    _check_keys(file, data, _TOP_KEYS, _TOP_REQUIRED)
    robot = _table(file, "robot", data["robot"], _ROBOT_KEYS, _ROBOT_KEYS)
    coverage = _table(file, "coverage", data.get("coverage", {}), _COVERAGE_KEYS)
    dispatch = _table(file, "dispatch", data.get("dispatch", {}), _DISPATCH_KEYS)
    obstacles = as_list(file, "obstacles", data.get("obstacles", []), "a list of polygons")
    barriers = as_list(file, "barriers", data.get("barriers", []), "a list of polylines")
    return Scenario(
        name=data["name"],
        description=data.get("description", ""),
        boundary=as_closed(file, "boundary", data["boundary"]),
        base_stations=as_points(file, "base_stations", data["base_stations"]),
        robot=RobotSpec(**robot),
        obstacles=tuple(as_closed(file, f"obstacles[{k}]", o) for k, o in enumerate(obstacles)),
        barriers=tuple(as_points(file, f"barriers[{k}]", b) for k, b in enumerate(barriers)),
        coverage=CoverageParams(**coverage),
        events=_events(file, data.get("events", [])),
        dispatch=DispatchParams(**dispatch),
        source=file,
    )


def load_scenario(source: str | os.PathLike[str], **overrides: Any) -> Scenario:
    """Load a scenario from a TOML path or a bundled name, validate it, apply overrides.

    Overrides set to None are ignored (unset command-line options); see Scenario.with_overrides.
    """
    path = resolve(source)
    scn = validate(scenario_from_toml(read_toml(path), str(path)))
    given = {k: v for k, v in overrides.items() if v is not None}
    if not given:
        return scn
    try:
        return scn.with_overrides(**given)
    except ScenarioError as err:
        shown = ", ".join(f"{k}={v!r}" for k, v in given.items())
        raise ScenarioError(err.file, err.key, f"{err.problem} (with override {shown})") from None
