"""The scenario spec: the floor plan, the robot model and the run parameters (formats.md).

A scenario is a tree of frozen dataclasses; :func:`validate` checks every rule of formats.md
and raises :class:`ScenarioError` naming the file, the key and the problem. Each mode the
file names by a string is a ``Literal`` type defined here once, with the tuple of its values.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field, replace
from typing import Any, Literal, get_args

from swarmphys.scenario.floor import check_bases, check_floor, check_on_floor, free_space
from swarmphys.scenario.values import (
    Point,
    ScenarioError,
    as_point,
    boolean,
    in_range,
    integer,
    number,
    one_of,
    show,
)

__all__ = [
    "LAWS",
    "MOTIONS",
    "RULES",
    "SOURCE_PROTOCOLS",
    "CoverageParams",
    "DispatchParams",
    "EventSpec",
    "Law",
    "Motion",
    "Point",
    "RobotSpec",
    "Rules",
    "Scenario",
    "ScenarioError",
    "SourceProtocol",
    "validate",
]

Rules = Literal["swarmphys", "thesis"]  # the deployment rules: improved (default) or the thesis's
RULES: tuple[Rules, ...] = get_args(Rules)
SourceProtocol = Literal["share", "closest"]  # how base stations share a step's work (8.1.5)
SOURCE_PROTOCOLS: tuple[SourceProtocol, ...] = get_args(SourceProtocol)
Law = Literal["heuristic", "rough"]  # the cars' control law (A.2)
LAWS: tuple[Law, ...] = get_args(Law)
# how the disc robots' drives are realised: "ideal" computes where a bearing-defined goal lies
# in the world and drives the body there (the thesis assumes its controller converges, 7.2.2);
# "homing" steers each robot by what its camera, touch ring and odometry sense (7.2.2 closed)
Motion = Literal["ideal", "homing"]
MOTIONS: tuple[Motion, ...] = get_args(Motion)

_NAME_RE = re.compile(r"[A-Za-z0-9._-]+")


@dataclass(frozen=True)
class RobotSpec:
    radius: float  # R, body radius (phi = 2R)
    visibility: float  # r_v, camera / communication range


@dataclass(frozen=True)
class CoverageParams:
    rules: Rules = "swarmphys"  # "swarmphys" (improved, default) or "thesis"
    seed: int = 1
    # Budgets: every run ends. Unset, each follows the floor (phases/budget.py): robots 10 times
    # the area bound (at least 100), cycles 20 per robot, wall time generous for the floor's size.
    max_robots: int | None = None
    max_cycles: int | None = None
    max_wall_s: float | None = None  # wall-clock seconds of the coverage phase
    # cycles in a row in which no robot is placed and no fence item closes (unset: 4 x max_robots)
    stall_cycles: int | None = None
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
    # (swarmphys rules) wall-following drives: an item a wall stopped gets a second chance, and
    # a push mover a wall corner holds goes round it (9.3)
    second_chances: bool = True
    # (swarmphys rules) no second chance for an item whose first drive met, head on, a wall
    # the network watches both ways (CoveragePlanner's screen, `coverage._watched`); off by
    # default: it saves drives but loses rooms behind doors on real maps (README "Rules")
    screen_second_chances: bool = False
    # (swarmphys rules) no second chance for an item whose robot, from the same slot, already
    # followed all the wall its drive would follow, a wall that never turned away from it
    # (`algorithms.followed`: its own odometry only)
    skip_followed_walls: bool = True
    # (swarmphys rules) second chances a deployment step may run at once, their drives apart (no
    # slot of one beside a slot of another); 1: one per base station a step
    second_chances_at_once: int = 32
    # how base stations share a step's work: "share" (a base with no item of its own takes one
    # too) or "closest" (8.1.5: only items closest to it); unset: share under the swarmphys
    # rules, closest under the thesis rules
    source_protocol: SourceProtocol | None = None
    # the motion layer: "ideal" (the stand-in for 7.2.2) or "homing" (bearing-only visual homing)
    motion: Motion = "ideal"
    # (homing) odometry's error per metre travelled: a relative standard deviation of each
    # drive's measured displacement (0.01 = 1 % drift); the ideal motion uses none
    odometry_drift: float = 0.0


@dataclass(frozen=True)
class EventSpec:
    at: Point  # mu_E
    lam: float = 1.0  # "lambda" in the file: A_E = lambda I
    threshold: float = 0.001  # F_E
    after: float = 0.0  # seconds after coverage ends that the event appears


@dataclass(frozen=True)
class DispatchParams:
    """Detection (8.3.1), the front-wheeled car (7.5.2) and its control law (7.6.2, A.2).

    Lengths and speeds left unset scale with the robot radius R (`FrontWheeledCar.for_robot`)."""

    max_robots: int = 6  # M: robots in the group, the leader included
    k: float = 0.5  # 8.3.1
    law: Law = "heuristic"  # or "rough" (A.2)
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


# --------------------------------------------------------------------------- validation


def _check_name(file: str, name: Any, description: Any) -> None:
    if not isinstance(name, str):
        raise ScenarioError(file, "name", f"expected a string, got {show(name)}")
    if not _NAME_RE.fullmatch(name):
        problem = (
            "must not be empty"
            if not name
            else (f"may contain only letters, digits, '.', '_' and '-' (it names output files), got {name!r}")
        )
        raise ScenarioError(file, "name", problem)
    if not isinstance(description, str):
        raise ScenarioError(file, "description", f"expected a string, got {show(description)}")


def _check_robot(file: str, robot: RobotSpec) -> None:
    r = in_range(file, "robot.radius", robot.radius, 0.0, open_lo=True)
    v = number(file, "robot.visibility", robot.visibility)
    if v <= 2 * r:
        raise ScenarioError(
            file, "robot.visibility", f"must be greater than 2*radius (2*{r:g} = {2 * r:g}), got {v:g}"
        )


def _check_coverage(file: str, cov: CoverageParams) -> None:
    one_of(file, "coverage.rules", cov.rules, RULES)
    integer(file, "coverage.seed", cov.seed, 0)
    for key in ("max_robots", "max_cycles", "stall_cycles"):
        if getattr(cov, key) is not None:
            integer(file, f"coverage.{key}", getattr(cov, key), 1)
    if cov.max_wall_s is not None:
        in_range(file, "coverage.max_wall_s", cov.max_wall_s, 0.0, open_lo=True)
    in_range(file, "coverage.p_rim", cov.p_rim, 0.0, 1.0)
    in_range(file, "coverage.p_failure", cov.p_failure, 0.0, 1.0)
    in_range(file, "coverage.placement_noise", cov.placement_noise, 0.0)
    integer(file, "coverage.touch_sensors", cov.touch_sensors, 1)
    integer(file, "coverage.directions", cov.directions, 4)
    in_range(file, "coverage.bearing_noise", cov.bearing_noise, 0.0)
    integer(file, "coverage.full_check_every", cov.full_check_every, 1)
    integer(file, "coverage.second_chances_at_once", cov.second_chances_at_once, 1)
    for key in (
        "frontier_only",
        "parallel_bases",
        "relax_junction",
        "second_chances",
        "screen_second_chances",
        "skip_followed_walls",
    ):
        boolean(file, f"coverage.{key}", getattr(cov, key))
    if cov.source_protocol is not None:
        one_of(file, "coverage.source_protocol", cov.source_protocol, SOURCE_PROTOCOLS)
    one_of(file, "coverage.motion", cov.motion, MOTIONS)
    in_range(file, "coverage.odometry_drift", cov.odometry_drift, 0.0, 0.5)


def _check_events(file: str, events: tuple[EventSpec, ...], free: Any) -> None:
    """Each event in free space, with lambda > 0 and a threshold below the peak (detectable)."""
    for i, ev in enumerate(events):
        key = f"events[{i}]"
        check_on_floor(file, f"{key}.at", as_point(file, f"{key}.at", ev.at), free)
        lam = in_range(file, f"{key}.lambda", ev.lam, 0.0, open_lo=True)
        f = in_range(file, f"{key}.threshold", ev.threshold, 0.0, open_lo=True)
        top = lam / (2 * math.pi)
        if f >= top:
            raise ScenarioError(
                file,
                f"{key}.threshold",
                f"{f:g} is not below the peak intensity lambda / 2 pi = {top:g}: the event is undetectable",
            )
        in_range(file, f"{key}.after", ev.after, 0.0)


def _optional(file: str, key: str, value: Any, lo: float, hi: float = math.inf) -> None:
    if value is not None:
        in_range(file, key, value, lo, hi, open_lo=True)


def _check_dispatch(file: str, d: DispatchParams, radius: float) -> None:
    integer(file, "dispatch.max_robots", d.max_robots, 2)
    in_range(file, "dispatch.k", d.k, 0.0, 1.0, open_lo=True, open_hi=True)
    one_of(file, "dispatch.law", d.law, LAWS)
    boolean(file, "dispatch.route", d.route)
    _optional(file, "dispatch.wheelbase", d.wheelbase, 0.0, 2.0 * radius)  # the car fits in the body
    in_range(file, "dispatch.max_steer", d.max_steer, 0.0, 89.0, open_lo=True)
    in_range(file, "dispatch.max_steer_rate", d.max_steer_rate, 0.0, open_lo=True)
    _optional(file, "dispatch.max_speed", d.max_speed, 0.0)
    if d.max_reverse is not None:
        top = d.max_speed if d.max_speed is not None else 4.0 * radius
        in_range(file, "dispatch.max_reverse", d.max_reverse, 0.0, top)  # |v_BACK| <= v_FOR (A.2)
    in_range(file, "dispatch.k_v", d.k_v, 0.0, open_lo=True)
    in_range(file, "dispatch.k_o", d.k_o, 0.0, open_lo=True)
    in_range(file, "dispatch.b", d.b, 0.0, 1.0, open_lo=True, open_hi=True)
    in_range(file, "dispatch.epsilon", d.epsilon, 0.0, 1.0, open_lo=True, open_hi=True)
    in_range(file, "dispatch.time_limit", d.time_limit, 0.0, open_lo=True)
    in_range(file, "dispatch.bearing_noise", d.bearing_noise, 0.0, math.pi / 2, open_hi=True)
    in_range(file, "dispatch.intensity_noise", d.intensity_noise, 0.0, 1.0, open_hi=True)


def validate(scn: Scenario) -> Scenario:
    """Check the geometric and numeric rules of formats.md; return scn or raise ScenarioError."""
    file = scn.source
    _check_name(file, scn.name, scn.description)
    _check_robot(file, scn.robot)
    floor = check_floor(file, scn.boundary, scn.obstacles, scn.barriers)
    check_bases(file, scn.base_stations, float(scn.robot.radius), floor)
    _check_coverage(file, scn.coverage)
    _check_events(file, scn.events, free_space(floor))
    _check_dispatch(file, scn.dispatch, float(scn.robot.radius))
    return scn
