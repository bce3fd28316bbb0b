"""Scenario files: the floor plan, the robot model and the run parameters (formats.md).

A scenario is loaded from TOML, validated up front and returned as frozen dataclasses.
Every rule broken raises :class:`ScenarioError` naming the file, the key and the problem.
"""

from __future__ import annotations

import difflib
import itertools
import math
import numbers
import os
import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import shapely
from shapely.geometry import LineString, Polygon
from shapely.geometry import Point as ShPoint
from shapely.ops import unary_union

__all__ = [
    "DEFAULT_SCENARIO",
    "LAWS",
    "CoverageParams",
    "DispatchParams",
    "EventSpec",
    "Point",
    "RobotSpec",
    "Scenario",
    "ScenarioError",
    "bundled_scenarios",
    "load_scenario",
    "validate",
]

Point = tuple[float, float]

DEFAULT_SCENARIO = "rect-25x20"


class ScenarioError(ValueError):
    """A scenario file that breaks a rule of formats.md: names the file, the key and the problem."""

    def __init__(self, file: str, key: str, problem: str) -> None:
        self.file, self.key, self.problem = file, key, problem
        super().__init__(f"{file}: {key}: {problem}")


@dataclass(frozen=True)
class RobotSpec:
    radius: float  # R, body radius (phi = 2R)
    visibility: float  # r_v, camera / communication range


@dataclass(frozen=True)
class CoverageParams:
    rules: str = "swarmphys"  # "swarmphys" (improved, default) or "thesis"
    seed: int = 1
    max_robots: int = 5000
    p_rim: float = 0.8  # 8.1.3
    p_failure: float = 0.0  # 8.1.4
    placement_noise: float = 0.0  # r_p (8.2)
    touch_sensors: int = 8  # N_s
    directions: int = 8  # N_a
    bearing_noise: float = 0.0  # standard deviation of every measured bearing, radians (beyond the thesis)
    full_check_every: int = 25  # cycles between whole-graph fence checks (8.1.4)
    frontier_only: bool = True  # forgetting factor: fictitious exceptions skip the fence test (8.1.4)
    parallel_bases: bool = True  # base stations deploy in the same step (8.1.5, 9.4)
    relax_junction: bool = True  # relax the mesh where two base stations' networks meet (9.4)
    # (swarmphys rules) wall-following drives (issue 8): an item a wall stopped gets a second
    # chance, and a push mover a wall corner holds goes round it
    second_chances: bool = True
    # (swarmphys rules) no second chance for an item whose first drive met, head on, a wall
    # the network watches both ways (CoveragePlanner's screen, `coverage._watched`); off by
    # default: it saves drives but loses rooms behind doors on real maps (README "Rules")
    screen_second_chances: bool = False
    # how base stations share a step's work: "share" (a base with no item of its own takes one
    # too) or "closest" (8.1.5: only items closest to it); unset: share under the swarmphys
    # rules, closest under the thesis rules
    source_protocol: str | None = None


@dataclass(frozen=True)
class EventSpec:
    at: Point  # mu_E
    lam: float = 1.0  # "lambda" in the file: A_E = lambda I
    threshold: float = 0.001  # F_E
    after: float = 0.0  # seconds after coverage ends that the event appears


LAWS = ("heuristic", "rough")


@dataclass(frozen=True)
class DispatchParams:
    """Detection (8.3.1), the front-wheeled car (7.5.2) and its control law (7.6.2, A.2).

    Lengths and speeds left unset scale with the robot radius R (`FrontWheeledCar.for_robot`)."""

    max_robots: int = 6  # M: robots in the group, the leader included
    k: float = 0.5  # 8.3.1
    law: str = "heuristic"  # or "rough" (A.2)
    route: bool = True  # route around walls through the covered network (beyond the thesis, 10.2)
    wheelbase: float | None = None  # L; default 1.5 R
    max_steer: float = 40.0  # gamma_max, degrees
    max_steer_rate: float = 120.0  # limit on |omega|, degrees per second
    max_speed: float | None = None  # v_FOR^MAX; default 4 R per second
    max_reverse: float | None = None  # |v_BACK^MAX|; default half of max_speed
    k_v: float = 1.0  # proportional velocity constant (1/s)
    k_o: float = 5.0  # proportional steering constant (1/s)
    b: float = 0.5  # in (0, 1)
    epsilon: float = 0.01  # 0 < epsilon << 1
    time_limit: float = 120.0  # simulated seconds a dispatch may take
    bearing_noise: float = 0.0  # standard deviation of every bearing measurement, radians
    intensity_noise: float = 0.0  # standard deviation of the relative error of an intensity reading


@dataclass(frozen=True)
class Scenario:
    name: str
    boundary: tuple[Point, ...]  # closed simple polygon, last vertex joins the first (not repeated)
    base_stations: tuple[Point, ...]
    robot: RobotSpec
    description: str = ""
    obstacles: tuple[tuple[Point, ...], ...] = ()
    barriers: tuple[tuple[Point, ...], ...] = ()  # open polylines
    coverage: CoverageParams = field(default_factory=CoverageParams)
    events: tuple[EventSpec, ...] = ()
    dispatch: DispatchParams = field(default_factory=DispatchParams)
    source: str = "<memory>"  # the file it came from, for messages

    def walls(self) -> list[tuple[Point, Point]]:
        """Every wall segment: boundary edges, obstacle edges, barrier segments (in that order)."""
        segs: list[tuple[Point, Point]] = []
        for poly in (self.boundary, *self.obstacles):
            n = len(poly)
            segs.extend((poly[k], poly[(k + 1) % n]) for k in range(n))
        for line in self.barriers:
            segs.extend(itertools.pairwise(line))
        return segs

    def with_overrides(self, **overrides: Any) -> Scenario:
        """A copy with command-line style overrides: radius, visibility, seed, max_robots, rules, ..."""
        robot_keys = {"radius", "visibility"}
        robot = replace(
            self.robot, **{k: v for k, v in overrides.items() if k in robot_keys and v is not None}
        )
        cov_keys = set(CoverageParams.__dataclass_fields__)
        cov = replace(
            self.coverage, **{k: v for k, v in overrides.items() if k in cov_keys and v is not None}
        )
        unknown = set(overrides) - robot_keys - cov_keys - {"events", "dispatch"}
        if unknown:
            raise TypeError(f"unknown override(s): {sorted(unknown)}")
        extra: dict[str, Any] = {}
        if overrides.get("events") is not None:  # replaces the file's events
            extra["events"] = tuple(overrides["events"])
        if overrides.get("dispatch") is not None:  # a mapping of DispatchParams fields
            extra["dispatch"] = replace(self.dispatch, **overrides["dispatch"])
        return validate(replace(self, robot=robot, coverage=cov, **extra))


# --------------------------------------------------------------------------- finding files

_NOT_FOUND = "no such file or bundled scenario (see `swarmphys scenarios`)"
_NAME_RE = re.compile(r"[A-Za-z0-9._-]+")
_RULES = ("swarmphys", "thesis")
_PROTOCOLS = ("share", "closest")  # coverage.source_protocol (algorithms.coverage.SOURCE_PROTOCOLS)


def bundled_scenarios() -> dict[str, Path]:
    """Name -> path of every scenario that ships inside the package (sorted by name)."""
    folder = resources.files("swarmphys.scenario.bundled")
    found = {
        entry.name[: -len(".toml")]: Path(str(entry))
        for entry in folder.iterdir()
        if entry.name.endswith(".toml") and entry.is_file()
    }
    return dict(sorted(found.items()))


def _resolve(source: str | os.PathLike[str]) -> Path:
    """A path to an existing file, or the bundled scenario of that name."""
    path = Path(source)
    if path.is_file():
        return path
    if isinstance(source, str):
        bundled = bundled_scenarios().get(source)
        if bundled is not None:
            return bundled
    raise ScenarioError(str(source), "file", _NOT_FOUND)


def _read_toml(path: Path) -> dict[str, Any]:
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


# --------------------------------------------------------------------------- small checks


def _show(value: Any) -> str:
    """A value as the message quotes it: TOML-like, short."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, Mapping):
        return "a table"
    text = repr(list(value)) if isinstance(value, tuple) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _fmt(p: Point) -> str:
    return f"({p[0]:g}, {p[1]:g})"


def _join(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def _is_real(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _number(file: str, key: str, value: Any) -> float:
    """A finite real number (not a bool, not a string)."""
    if not _is_real(value):
        raise ScenarioError(file, key, f"expected a number, got {_show(value)}")
    if not math.isfinite(value):
        raise ScenarioError(file, key, f"expected a finite number, got {_show(value)}")
    return float(value)


def _in_range(
    file: str,
    key: str,
    value: Any,
    lo: float,
    hi: float = math.inf,
    open_lo: bool = False,
    open_hi: bool = False,
) -> float:
    """A number within [lo, hi]; open_lo / open_hi exclude the ends."""
    x = _number(file, key, value)
    if (x > lo if open_lo else x >= lo) and (x < hi if open_hi else x <= hi):
        return x
    if hi == math.inf:
        need = f"greater than {lo:g}" if open_lo else f"at least {lo:g}"
    else:
        need = f"{'strictly ' if open_lo else ''}between {lo:g} and {hi:g}"
    raise ScenarioError(file, key, f"must be {need}, got {x:g}")


def _integer(file: str, key: str, value: Any, minimum: int) -> int:
    if not isinstance(value, numbers.Integral) or isinstance(value, bool):
        raise ScenarioError(file, key, f"expected an integer, got {_show(value)}")
    if value < minimum:
        raise ScenarioError(file, key, f"must be at least {minimum}, got {value}")
    return int(value)


def _boolean(file: str, key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ScenarioError(file, key, f"expected true or false, got {_show(value)}")
    return value


def _as_point(file: str, key: str, value: Any) -> Point:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ScenarioError(file, key, f"expected a point [x, y], got {_show(value)}")
    return (_number(file, f"{key}[0]", value[0]), _number(file, f"{key}[1]", value[1]))


def _as_list(file: str, key: str, value: Any, what: str) -> list[Any]:
    if not isinstance(value, (list, tuple)):
        raise ScenarioError(file, key, f"expected {what}, got {_show(value)}")
    return list(value)


def _as_points(file: str, key: str, value: Any) -> tuple[Point, ...]:
    items = _as_list(file, key, value, "a list of points [[x, y], ...]")
    return tuple(_as_point(file, f"{key}[{i}]", p) for i, p in enumerate(items))


def _as_closed(file: str, key: str, value: Any) -> tuple[Point, ...]:
    """Polygon vertices; a last vertex that repeats the first is dropped."""
    pts = _as_points(file, key, value)
    return pts[:-1] if len(pts) > 1 and pts[0] == pts[-1] else pts


# --------------------------------------------------------------------------- parsing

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


def _check_keys(
    file: str, table: Mapping[str, Any], allowed: Iterable[str], required: Iterable[str], prefix: str = ""
) -> None:
    allowed = tuple(allowed)
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ScenarioError(file, _join(prefix, key), f"unknown key{hint}")
    for key in required:
        if key not in table:
            raise ScenarioError(file, _join(prefix, key), "missing required key")


def _table(
    file: str, key: str, value: Any, allowed: Iterable[str], required: Iterable[str] = ()
) -> dict[str, Any]:
    """A TOML table with only allowed keys; float-typed values converted to float."""
    if not isinstance(value, Mapping):
        raise ScenarioError(file, key, f"expected a table, got {_show(value)}")
    _check_keys(file, value, allowed, required, key)
    # Values that are not numbers pass through untouched: validate() names the problem.
    return {k: float(v) if k in _FLOAT_KEYS and _is_real(v) else v for k, v in value.items()}


def _events(file: str, value: Any) -> tuple[EventSpec, ...]:
    items = _as_list(file, "events", value, "an array of tables [[events]]")
    events = []
    for i, item in enumerate(items):
        key = f"events[{i}]"
        t = _table(file, key, item, _EVENT_KEYS, ("at",))
        at = _as_point(file, f"{key}.at", t.pop("at"))
        events.append(EventSpec(at=at, **{"lam" if k == "lambda" else k: v for k, v in t.items()}))
    return tuple(events)


def _build(data: Mapping[str, Any], file: str) -> Scenario:
    """The Scenario a parsed TOML document describes (structure and types only)."""
    _check_keys(file, data, _TOP_KEYS, _TOP_REQUIRED)
    robot = _table(file, "robot", data["robot"], _ROBOT_KEYS, _ROBOT_KEYS)
    coverage = _table(file, "coverage", data.get("coverage", {}), _COVERAGE_KEYS)
    dispatch = _table(file, "dispatch", data.get("dispatch", {}), _DISPATCH_KEYS)
    obstacles = _as_list(file, "obstacles", data.get("obstacles", []), "a list of polygons")
    barriers = _as_list(file, "barriers", data.get("barriers", []), "a list of polylines")
    return Scenario(
        name=data["name"],
        description=data.get("description", ""),
        boundary=_as_closed(file, "boundary", data["boundary"]),
        base_stations=_as_points(file, "base_stations", data["base_stations"]),
        robot=RobotSpec(**robot),
        obstacles=tuple(_as_closed(file, f"obstacles[{k}]", o) for k, o in enumerate(obstacles)),
        barriers=tuple(_as_points(file, f"barriers[{k}]", b) for k, b in enumerate(barriers)),
        coverage=CoverageParams(**coverage),
        events=_events(file, data.get("events", [])),
        dispatch=DispatchParams(**dispatch),
        source=file,
    )


def load_scenario(source: str | os.PathLike[str], **overrides: Any) -> Scenario:
    """Load a scenario from a TOML path or a bundled name, validate it, apply overrides.

    Overrides set to None are ignored (unset command-line options); see Scenario.with_overrides.
    """
    path = _resolve(source)
    scn = validate(_build(_read_toml(path), str(path)))
    given = {k: v for k, v in overrides.items() if v is not None}
    if not given:
        return scn
    try:
        return scn.with_overrides(**given)
    except ScenarioError as err:
        shown = ", ".join(f"{k}={v!r}" for k, v in given.items())
        raise ScenarioError(err.file, err.key, f"{err.problem} (with override {shown})") from None


# --------------------------------------------------------------------------- validation


def _check_name(file: str, name: Any, description: Any) -> None:
    if not isinstance(name, str):
        raise ScenarioError(file, "name", f"expected a string, got {_show(name)}")
    if not _NAME_RE.fullmatch(name):
        problem = (
            "must not be empty"
            if not name
            else (f"may contain only letters, digits, '.', '_' and '-' (it names output files), got {name!r}")
        )
        raise ScenarioError(file, "name", problem)
    if not isinstance(description, str):
        raise ScenarioError(file, "description", f"expected a string, got {_show(description)}")


def _check_robot(file: str, robot: RobotSpec) -> None:
    r = _in_range(file, "robot.radius", robot.radius, 0.0, open_lo=True)
    v = _number(file, "robot.visibility", robot.visibility)
    if v <= 2 * r:
        raise ScenarioError(
            file, "robot.visibility", f"must be greater than 2*radius (2*{r:g} = {2 * r:g}), got {v:g}"
        )


def _check_coverage(file: str, cov: CoverageParams) -> None:
    if cov.rules not in _RULES:
        raise ScenarioError(
            file, "coverage.rules", f"expected 'swarmphys' or 'thesis', got {_show(cov.rules)}"
        )
    _integer(file, "coverage.seed", cov.seed, 0)
    _integer(file, "coverage.max_robots", cov.max_robots, 1)
    _in_range(file, "coverage.p_rim", cov.p_rim, 0.0, 1.0)
    _in_range(file, "coverage.p_failure", cov.p_failure, 0.0, 1.0)
    _in_range(file, "coverage.placement_noise", cov.placement_noise, 0.0)
    _integer(file, "coverage.touch_sensors", cov.touch_sensors, 1)
    _integer(file, "coverage.directions", cov.directions, 4)
    _in_range(file, "coverage.bearing_noise", cov.bearing_noise, 0.0)
    _integer(file, "coverage.full_check_every", cov.full_check_every, 1)
    for key in (
        "frontier_only",
        "parallel_bases",
        "relax_junction",
        "second_chances",
        "screen_second_chances",
    ):
        _boolean(file, f"coverage.{key}", getattr(cov, key))
    if cov.source_protocol is not None and cov.source_protocol not in _PROTOCOLS:
        raise ScenarioError(
            file,
            "coverage.source_protocol",
            f"expected 'share' or 'closest', got {_show(cov.source_protocol)}",
        )


def _check_events(file: str, events: tuple[EventSpec, ...], free: Any) -> None:
    """Each event in free space, with lambda > 0 and a threshold below the peak (detectable)."""
    for i, ev in enumerate(events):
        key = f"events[{i}]"
        at = _as_point(file, f"{key}.at", ev.at)
        if not free.contains(ShPoint(at)):
            raise ScenarioError(
                file, f"{key}.at", f"{_fmt(at)} is not in free space (7.6.1: mu_E is on the floor)"
            )
        lam = _in_range(file, f"{key}.lambda", ev.lam, 0.0, open_lo=True)
        f = _in_range(file, f"{key}.threshold", ev.threshold, 0.0, open_lo=True)
        top = lam / (2 * math.pi)
        if f >= top:
            raise ScenarioError(
                file,
                f"{key}.threshold",
                f"{f:g} is not below the peak intensity lambda / 2 pi = {top:g}: the event is undetectable",
            )
        _in_range(file, f"{key}.after", ev.after, 0.0)


def _optional(file: str, key: str, value: Any, lo: float, hi: float = math.inf) -> None:
    if value is not None:
        _in_range(file, key, value, lo, hi, open_lo=True)


def _check_dispatch(file: str, d: DispatchParams, radius: float) -> None:
    _integer(file, "dispatch.max_robots", d.max_robots, 2)
    _in_range(file, "dispatch.k", d.k, 0.0, 1.0, open_lo=True, open_hi=True)
    if d.law not in LAWS:
        raise ScenarioError(file, "dispatch.law", f"expected 'heuristic' or 'rough', got {_show(d.law)}")
    if not isinstance(d.route, bool):
        raise ScenarioError(file, "dispatch.route", f"expected true or false, got {_show(d.route)}")
    _optional(file, "dispatch.wheelbase", d.wheelbase, 0.0, 2.0 * radius)  # the car fits in the body
    _in_range(file, "dispatch.max_steer", d.max_steer, 0.0, 89.0, open_lo=True)
    _in_range(file, "dispatch.max_steer_rate", d.max_steer_rate, 0.0, open_lo=True)
    _optional(file, "dispatch.max_speed", d.max_speed, 0.0)
    if d.max_reverse is not None:
        top = d.max_speed if d.max_speed is not None else 4.0 * radius
        _in_range(file, "dispatch.max_reverse", d.max_reverse, 0.0, top)  # |v_BACK| <= v_FOR (A.2)
    _in_range(file, "dispatch.k_v", d.k_v, 0.0, open_lo=True)
    _in_range(file, "dispatch.k_o", d.k_o, 0.0, open_lo=True)
    _in_range(file, "dispatch.b", d.b, 0.0, 1.0, open_lo=True, open_hi=True)
    _in_range(file, "dispatch.epsilon", d.epsilon, 0.0, 1.0, open_lo=True, open_hi=True)
    _in_range(file, "dispatch.time_limit", d.time_limit, 0.0, open_lo=True)
    _in_range(file, "dispatch.bearing_noise", d.bearing_noise, 0.0, math.pi / 2, open_hi=True)
    _in_range(file, "dispatch.intensity_noise", d.intensity_noise, 0.0, 1.0, open_hi=True)


def _polygon(file: str, key: str, vertices: Any) -> Polygon:
    """A simple polygon with at least 3 distinct vertices, none repeated in a row."""
    pts = _as_points(file, key, vertices)
    if len(set(pts)) < 3:
        raise ScenarioError(file, key, f"needs at least 3 distinct vertices, got {len(set(pts))}")
    for i in range(len(pts)):
        if pts[i] == pts[i - 1]:
            j = i if i else len(pts) - 1
            raise ScenarioError(
                file, f"{key}[{j}]", f"repeats the {'previous' if i else 'first'} vertex {_fmt(pts[i])}"
            )
    poly = Polygon(pts)
    if poly.is_valid:
        return poly
    if poly.convex_hull.area == 0:
        raise ScenarioError(file, key, "has zero area (its vertices are collinear)")
    where = re.search(r"\[([-+0-9.eE]+) ([-+0-9.eE]+)\]", shapely.is_valid_reason(poly))
    near = f" near ({float(where[1]):g}, {float(where[2]):g})" if where else ""
    raise ScenarioError(file, key, f"self-intersecting: not a simple polygon (edges cross or touch{near})")


def _polyline(file: str, key: str, points: Any, boundary: Polygon) -> LineString:
    pts = _as_points(file, key, points)
    if len(pts) < 2:
        raise ScenarioError(file, key, f"needs at least 2 points, got {len(pts)}")
    for i in range(1, len(pts)):
        if pts[i] == pts[i - 1]:
            raise ScenarioError(file, f"{key}[{i}]", f"repeats the previous point {_fmt(pts[i])}")
    line = LineString(pts)
    if not line.relate_pattern(boundary, "T********"):
        raise ScenarioError(file, key, "lies outside the boundary")
    return line


def _check_floor(scn: Scenario) -> tuple[Polygon, list[Polygon], list[tuple[str, Any]]]:
    """Boundary, obstacles (overlapping the boundary) and every wall as (name, geometry)."""
    file = scn.source
    boundary = _polygon(file, "boundary", scn.boundary)
    obstacles = []
    for k, verts in enumerate(scn.obstacles):
        obs = _polygon(file, f"obstacles[{k}]", verts)
        if not obs.relate_pattern(boundary, "T********"):  # interiors do not meet
            raise ScenarioError(file, f"obstacles[{k}]", "lies outside the boundary")
        obstacles.append(obs)
    if boundary.difference(unary_union(obstacles)).area <= 1e-12 * boundary.area:
        raise ScenarioError(file, "obstacles", "leave no free space: they cover the whole boundary")
    walls: list[tuple[str, Any]] = [("the boundary", boundary.exterior)]
    walls += [(f"obstacles[{k}]", obs.exterior) for k, obs in enumerate(obstacles)]
    walls += [
        (f"barriers[{k}]", _polyline(file, f"barriers[{k}]", b, boundary)) for k, b in enumerate(scn.barriers)
    ]
    return boundary, obstacles, walls


def _check_bases(
    scn: Scenario, boundary: Polygon, obstacles: list[Polygon], walls: list[tuple[str, Any]]
) -> None:
    """Every base station in free space, at least R from every wall and from the other bases."""
    file, radius = scn.source, float(scn.robot.radius)
    bases = _as_points(file, "base_stations", scn.base_stations)
    if not bases:
        raise ScenarioError(file, "base_stations", "needs at least one base station")
    for k, p in enumerate(bases):
        key, pt = f"base_stations[{k}]", ShPoint(p)
        if not boundary.covers(pt):
            raise ScenarioError(file, key, f"{_fmt(p)} is not in free space: it lies outside the boundary")
        for j, obs in enumerate(obstacles):
            if obs.contains(pt):
                raise ScenarioError(
                    file, key, f"{_fmt(p)} is not in free space: it lies inside obstacles[{j}]"
                )
        for name, wall in walls:
            d = wall.distance(pt)
            if d < radius:
                raise ScenarioError(
                    file,
                    key,
                    f"{_fmt(p)} is {d:g} from a wall ({name}), closer than the robot radius R = {radius:g}",
                )
        for j in range(k):
            d = math.dist(p, bases[j])
            if d < 2 * radius:
                raise ScenarioError(
                    file,
                    key,
                    f"{_fmt(p)} overlaps base_stations[{j}]: centres {d:g} apart, "
                    f"less than 2*R = {2 * radius:g}",
                )


def validate(scn: Scenario) -> Scenario:
    """Check the geometric and numeric rules of formats.md; return scn or raise ScenarioError."""
    file = scn.source
    _check_name(file, scn.name, scn.description)
    _check_robot(file, scn.robot)
    boundary, obstacles, walls = _check_floor(scn)
    _check_bases(scn, boundary, obstacles, walls)
    _check_coverage(file, scn.coverage)
    free = boundary.difference(unary_union(obstacles)) if obstacles else boundary
    _check_events(file, scn.events, free)
    _check_dispatch(file, scn.dispatch, float(scn.robot.radius))
    return scn
