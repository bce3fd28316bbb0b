"""Where the cars of an event go and by which way (10.2): the polygon's corners moved off walls
and obstacles, a roadmap of the network's link midpoints, and cars assigned to corners.

Planning works in the leader's frame; the look along a leg (`World.path_clear`) stands in for a
car's camera checking the way ahead and is the only truth it uses (besides the state file's
"why a corner moved", which is ground truth for the record only).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment
from shapely.geometry import Point as ShPoint

from swarmphys.algorithms.detection import EventReading
from swarmphys.algorithms.lattice import Lattice
from swarmphys.algorithms.localisation import Localisation, Pose, compose
from swarmphys.algorithms.roadmap import Roadmap, link_midpoints
from swarmphys.algorithms.targets import circle_search, polygon_targets
from swarmphys.analysis.metrics import free_space
from swarmphys.scenario.spec import Scenario
from swarmphys.world.physics import World

__all__ = ["Plan", "RoutePlanner", "to_world"]

Point = tuple[float, float]
Clear = Callable[[Point, Point], bool]

_WIDER = 4  # circles of radius d_0 + R, ..., d_0 + 4 R searched when the polygon's has no room
_STEP = 0.4  # the lattice of standing spots, in robot radii: finer than a gap's clearance band


def to_world(frame: Pose, p: Point) -> Point:
    """A point of the leader's frame in the world (`frame`: the leader's true pose)."""
    q = compose(frame, Pose(p[0], p[1], 0.0))
    return (q.x, q.y)


@dataclass(frozen=True)
class Plan:
    targets: dict[int, Point]  # car -> target (leader frame)
    moved: dict[int, tuple[Point, str]]  # car -> (the corner its target moved from, why)
    routes: dict[int, list[Point]]  # car -> waypoints, the target last
    direct: set[int]  # cars with no route around the walls (they drive straight)
    stays: dict[int, str] = field(default_factory=dict)  # car -> why it has no target it can reach


class RoutePlanner:
    """Targets and routes of the events of one episode's world."""

    def __init__(self, world: World, scn: Scenario) -> None:
        self.world, self.scn = world, scn
        self.route = scn.dispatch.route
        self.radius = scn.robot.radius
        self.clearance = 2.0 * self.radius  # room a car needs around its path and its target
        # Corners of the polygon are at least `spacing` apart (room for a car to pass between two
        # that have arrived); a target that has to move keeps at least `near` from the others.
        self.spacing = 2.0 * self.radius + 2.0 * self.clearance
        self.near = 2.0 * self.radius + self.clearance
        self._free = free_space(scn)
        self._waypoints: list[Point] = []  # the roadmap's nodes of the event being handled (leader frame)
        self._box: tuple[Point, Point] = ((0.0, 0.0), (0.0, 0.0))  # where its lattice lies
        self._frame = Pose(0.0, 0.0, 0.0)  # the leader's true pose (leader frame -> world)

    def plan(
        self,
        loc: Localisation,
        readings: dict[int, EventReading],
        group: Sequence[int],
        cars: list[int],
        frame: Pose,
        rho: float,
        leader_moves: bool,
    ) -> Plan:
        """Targets on the polygon (moved off walls and obstacles), routes, and who goes where."""
        ignore = frozenset(cars)
        starts = {r: (loc.poses[r].x, loc.poses[r].y) for r in cars}
        nominal = polygon_targets(loc.event, len(group), rho)
        if not leader_moves:
            nominal = nominal[1:]  # corner 0 is where the leader stands
        if not self.route:  # the thesis (10.2): straight at the targets, walls or not
            order = _assign_keys(cars, len(nominal), lambda r, k: math.dist(starts[r], nominal[k]))
            targets = {r: nominal[order[r]] for r in cars}
            return Plan(targets, {}, {r: [targets[r]] for r in cars}, set(cars))

        clear = self._look(frame, self.clearance, ignore)
        standing = {r: (p.x, p.y) for r, p in loc.poses.items() if r not in ignore}
        links = [(a, b) for a in standing for b in readings[a].bearings if b in standing and a < b]
        self._waypoints, self._frame = link_midpoints(standing, links), frame
        self._box = _box([*starts.values(), loc.event], rho + 2.0 * self.clearance + _WIDER * self.radius)
        roadmap = Roadmap(self._waypoints, clear, self.scn.robot.visibility, self._lattice(clear))
        taken: list[Point] = [] if leader_moves else [(0.0, 0.0)]
        moved: dict[int, tuple[Point, str]] = {}
        fixed: list[Point] = []

        first = {r: self._leaving(r, frame, ignore) for r in cars}

        def ok(p: Point) -> bool:
            return (
                clear(p, p)
                and all(math.dist(p, q) >= self.near for q in taken)
                and any(roadmap.route(starts[r], p, first[r]) is not None for r in cars)
            )

        centre = loc.event
        for t in nominal:
            p = t if ok(t) else None
            for grow in range(_WIDER + 1):  # no room on the circle: a little farther out
                if p is None:
                    p = circle_search(centre, rho + grow * self.radius, t, ok)
            if p is None:  # no room anywhere near the circle: one car fewer goes
                continue
            if p != t:
                moved[len(fixed)] = (t, self._why(to_world(frame, t), ignore))
            taken.append(p)
            fixed.append(p)
        routes_for: dict[tuple[int, int], list[Point] | None] = {
            (r, k): roadmap.route(starts[r], fixed[k], first[r]) for r in cars for k in range(len(fixed))
        }
        plan = _assign(cars, starts, fixed, routes_for, moved)
        if not plan.direct:
            return plan

        def reachable_by(r: int, others: list[Point]) -> Callable[[Point], bool]:
            def ok_for(p: Point) -> bool:
                return (
                    clear(p, p)
                    and all(math.dist(p, q) >= self.near for q in others)
                    and roadmap.route(starts[r], p, first[r]) is not None
                )

            return ok_for

        leader = [] if leader_moves else [(0.0, 0.0)]
        return self._retarget(
            plan, leader, centre, rho, reachable_by, lambda r, p: roadmap.route(starts[r], p, first[r])
        )

    def _retarget(
        self,
        plan: Plan,
        leader: list[Point],
        centre: Point,
        rho: float,
        reachable_by: Callable[[int, list[Point]], Callable[[Point], bool]],
        route: Callable[[int, Point], list[Point] | None],
    ) -> Plan:
        """A car with no route to its corner (no chain of legs keeping 2 R from every wall and
        standing robot) takes the point nearest that corner, on the polygon's circle or a little
        farther out, that it has a route to; with none it stays where it is, and says why."""
        targets, routes, moved = dict(plan.targets), dict(plan.routes), dict(plan.moved)
        stays: dict[int, str] = {}
        for r in sorted(plan.direct):
            corner = targets.pop(r)
            ok = reachable_by(r, leader + list(targets.values()))
            p = None
            for grow in range(_WIDER + 1):
                if p is None:
                    p = circle_search(centre, rho + grow * self.radius, corner, ok)
            found = route(r, p) if p is not None else None
            if p is None or found is None:
                routes.pop(r)
                moved.pop(r, None)
                stays[r] = (
                    f"no route keeping {self.clearance:.3g} m from every wall and standing robot "
                    "to a point near the polygon"
                )
                continue
            targets[r], routes[r] = p, found
            moved.setdefault(r, (corner, "unreachable for its car"))
        return Plan(targets, moved, routes, set(), stays)

    def reroute(
        self, rid: int, start: Point, goal: Point, moving: frozenset[int], into: int | None = None
    ) -> list[Point] | None:
        """A new route (leader frame) for car rid from where it is, on the event's roadmap, with
        every car but the `moving` ones as obstacles (None: no chain of clear legs). The legs
        that leave its spot keep what room it has there, as at the start of the drive; with
        `into` (a car whose spot is the goal, leaving it), the legs that end there keep what
        room that car has."""
        frame = self._frame
        mine = self._room(rid, moving | {rid})
        theirs = self.clearance if into is None else self._room(into, moving | {into})

        def look(radius: float) -> Clear:
            plain, tight = self._look(frame, radius, moving), self._look(frame, min(radius, theirs), moving)

            def clear(a: Point, b: Point) -> bool:
                return tight(a, b) if goal in (a, b) else plain(a, b)

            return clear

        full = self._look(frame, self.clearance, moving)
        roadmap = Roadmap(
            self._waypoints, look(self.clearance), self.scn.robot.visibility, self._lattice(full)
        )
        return roadmap.route(start, goal, look(mine))

    def _lattice(self, clear: Clear) -> Lattice:
        """The standing spots of the event's box, with the same look as the legs."""
        return Lattice(lambda p: clear(p, p), _STEP * self.radius, *self._box)

    def _room(self, rid: int, ignore: frozenset[int]) -> float:
        """The clearance a leg leaving where car rid stands keeps: what it has there when that is
        less than the roadmap's (a robot coverage parked against a wall)."""
        room = self.world.gap(rid, self.world.position(rid), self.clearance, ignore - {rid}) + self.radius
        return min(self.clearance, 0.999 * room)

    def _leaving(self, rid: int, frame: Pose, ignore: frozenset[int]) -> Clear:
        """The look along a leg that leaves where car rid stands, with the room it has there."""
        return self._look(frame, self._room(rid, ignore), ignore)

    def _look(self, frame: Pose, radius: float, ignore: frozenset[int]) -> Clear:
        """The look along a leg of the leader's frame: whether a disc of `radius` slides from a
        to b (a == b: stands at a) past every wall and every robot not in `ignore`."""

        def clear(a: Point, b: Point) -> bool:
            return self.world.path_clear(to_world(frame, a), to_world(frame, b), radius, ignore=ignore)

        return clear

    def _why(self, p: Point, cars: frozenset[int]) -> str:
        """Why a corner had to move (ground truth, for the state file only)."""
        if not self._free.contains(ShPoint(p)):
            return "in an obstacle or outside the floor"
        if not self.world.path_clear(p, p, self.clearance, robots=False):
            return "too close to a wall"
        if not self.world.path_clear(p, p, self.clearance, ignore=cars):
            return "too close to a standing robot"
        return "unreachable or too close to another target"


def _box(pts: Sequence[Point], pad: float) -> tuple[Point, Point]:
    """The corners of the box round the points, `pad` wider on every side."""
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return (min(xs) - pad, min(ys) - pad), (max(xs) + pad, max(ys) + pad)


def _assign(
    cars: list[int],
    starts: dict[int, Point],
    fixed: list[Point],
    routes_for: dict[tuple[int, int], list[Point] | None],
    moved: dict[int, tuple[Point, str]],
) -> Plan:
    """Cars to the corners that have room, by the least total route length; a car with no
    route drives straight at its corner."""

    def cost(r: int, k: int) -> float:
        route = routes_for[(r, k)]
        return 1e9 if route is None else Roadmap.length(starts[r], route)

    order = _assign_keys(cars, len(fixed), cost)  # with fewer corners, some cars stay
    targets = {r: fixed[order[r]] for r in cars if r in order}
    routes, direct = {}, set()
    for r in targets:
        route = routes_for[(r, order[r])]
        if route is None:  # no chain of clear legs: straight at it (and maybe into a wall)
            route = [targets[r]]
            direct.add(r)
        routes[r] = route
    moved_by_car = {r: moved[order[r]] for r in targets if order[r] in moved}
    return Plan(targets, moved_by_car, routes, direct)


def _assign_keys(cars: list[int], n: int, cost: Callable[[int, int], float]) -> dict[int, int]:
    """Cars to corners with the least total route length (Hungarian method)."""
    m = np.array([[cost(r, k) for k in range(n)] for r in cars])
    rows, cols = linear_sum_assignment(m)
    return {cars[i]: int(k) for i, k in zip(rows, cols, strict=True)}
