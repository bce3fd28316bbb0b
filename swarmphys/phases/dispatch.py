"""The dispatch phase after coverage (Algorithm 5): for each event, detect -> localise ->
targets -> drive the group as front-wheeled cars -> reconstruct the network.

This is the simulator's side of the phase: it turns the world into sensor readings
(`EventSensor`: intensities, bearings, neighbour ids), hands them to the algorithms
(detection, localisation, targets, roadmap, car law) and drives the chosen bodies as cars.
Besides converting poses for the state file and the video, it uses the truth only where a
sensor or a stand-in is named:

- odometry: a car knows how its body really moved since its localised start (wheel encoders
  and a gyro, rolling without slipping, 7.5); its pose estimate is the localised start
  composed with that motion, so localisation errors carry over and nothing else is added;
- the look along a leg (`World.path_clear`): whether a car's body fits along a straight leg or
  on a target spot, standing in for the car's camera checking the way ahead, as the
  visual-homing controller of 7.2.2 stands in for the coverage moves.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import networkx as nx
import numpy as np
from scipy.optimize import linear_sum_assignment
from shapely.geometry import Point as ShPoint

from swarmphys.algorithms.detection import EventReading, choose_group, detect
from swarmphys.algorithms.localisation import Localisation, Pose, compose, invert, localise
from swarmphys.algorithms.roadmap import Roadmap, link_midpoints
from swarmphys.algorithms.targets import circle_search, min_radius, polygon_targets
from swarmphys.analysis.metrics import free_space
from swarmphys.bodies.car import Car, FrontWheeledCar
from swarmphys.control.car_follow import CarController, Look
from swarmphys.control.car_law import LawParams, Odometry
from swarmphys.scenario.spec import DispatchParams, EventSpec
from swarmphys.snapshot import DispatchView, EdgeKind, Snapshot
from swarmphys.world.events import Event
from swarmphys.world.physics import TouchEvent
from swarmphys.world.sensing import EventSensor

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.phases.coverage import Simulation

__all__ = ["Dispatcher", "car_model", "law_params"]

Point = tuple[float, float]

_STREAM = 6  # RNG stream id of the dispatch phase: default_rng([seed, 6, event index])
_STALL_S = 10.0  # a car that gets no nearer its waypoint for this long gives up
_WIDER = 4  # circles of radius d_0 + R, ..., d_0 + 4 R searched when the polygon's has no room
_REPLANS = 2  # new routes a stuck car asks for (after half of _STALL_S each) before it gives up


def car_model(radius: float, d: DispatchParams) -> FrontWheeledCar:
    return FrontWheeledCar.for_robot(
        radius,
        wheelbase=d.wheelbase,
        max_steer_deg=d.max_steer,
        max_steer_rate_deg=d.max_steer_rate,
        max_speed=d.max_speed,
        max_reverse=d.max_reverse,
    )


def law_params(model: FrontWheeledCar, d: DispatchParams) -> LawParams:
    return LawParams(model.wheelbase, model.max_speed, model.max_reverse, d.k_v, d.k_o, d.b, d.epsilon)


def _r(x: float) -> float:
    return round(float(x), 6)


def _pose_list(p: Pose) -> list[float]:
    return [_r(p.x), _r(p.y), _r(p.theta)]


@dataclass
class _Drive:
    """One car's drive: its controller (route in the leader's frame), its odometry, what happened."""

    car: Car
    ctl: CarController
    start_local: Pose  # the localised start
    start_true: Pose  # where odometry starts counting (world)
    est: Pose  # the pose estimate now (leader frame)
    prev: Pose  # and one step ago
    trail: list[Point] = field(default_factory=list)
    done: bool = False
    best: float = math.inf
    since: float = 0.0
    wall_touches: int = 0
    robot_touches: int = 0
    link_lost: bool = False
    waited: bool = False
    replans: int = 0
    pressed: TouchEvent | None = None  # the push the world cut short in the last step
    time_s: float = math.nan


class Dispatcher:
    """Runs the events of a scenario on the network a coverage run left in `sim`."""

    def __init__(
        self,
        sim: Simulation,
        edges: Sequence[tuple[int, int]],
        on_snapshot: Callable[[Snapshot], None] | None = None,
        every: int = 4,
    ) -> None:
        self.sim, self.world, self.camera = sim, sim.world, sim.camera
        self.scn = sim.scn
        self.params = self.scn.dispatch
        self.radius = self.scn.robot.radius
        self.model = car_model(self.radius, self.params)
        self.law = law_params(self.model, self.params)
        self.on_snapshot = on_snapshot
        self.every = max(1, every)
        self.graph: nx.Graph[int] = nx.Graph()
        self.graph.add_nodes_from(sim.placed_robots())
        self.graph.add_edges_from(edges)
        self.clearance = 2.0 * self.radius  # room a car needs around its path and its target
        self.margin = 0.3 * self.radius  # the gap a car's look ahead keeps to walls and bodies
        # Corners of the polygon are at least `spacing` apart (room for a car to pass between two
        # that have arrived); a target that has to move keeps at least `near` from the others.
        self.spacing = 2.0 * self.radius + 2.0 * self.clearance
        self.near = 2.0 * self.radius + self.clearance
        self.coverage_end = self.world.time
        self._free = free_space(self.scn)
        self._last: tuple[DispatchView, str] | None = None
        self._waypoints: list[Point] = []  # the roadmap's nodes of the event being handled (leader frame)
        self._frame = Pose(0.0, 0.0, 0.0)  # the leader's true pose (leader frame -> world)
        self._moving: list[int] = []  # cars still driving
        self.entries: list[dict[str, Any]] = []  # the events handled so far (a run can be stopped)

    # -- frames -------------------------------------------------------------------------------
    def _true_pose(self, rid: int) -> Pose:
        x, y = self.world.position(rid)
        return Pose(x, y, self.world.angle(rid))

    @staticmethod
    def _apply(frame: Pose, p: Point) -> Point:
        q = compose(frame, Pose(p[0], p[1], 0.0))
        return (q.x, q.y)

    # -- the phase ----------------------------------------------------------------------------
    def run(self, events: Sequence[EventSpec]) -> dict[str, Any]:
        """Every event in order of appearance; the `dispatch` part of the state file."""
        order = sorted(range(len(events)), key=lambda i: (events[i].after, i))
        self.entries = []
        for i in order:
            self.entries.append(self.handle(i, events[i]))
        return {"events": self.entries}

    def handle(self, index: int, spec: EventSpec) -> dict[str, Any]:
        """One event: wait for it, detect, localise, place targets, drive, reconstruct."""
        t_wall = time.perf_counter()
        event = Event(spec.at, spec.lam, spec.threshold)
        appear = self.coverage_end + spec.after
        self.world.wait(appear - self.world.time)  # an event that appears later is waited for
        entry = self._new_entry(index, spec, event, appear)
        view = DispatchView(spec.at, spec.lam, event.radius, "detect")
        rng = np.random.default_rng([self.scn.coverage.seed, _STREAM, index])
        sensor = EventSensor(self.camera, event, rng, self.params.bearing_noise, self.params.intensity_noise)
        readings = {
            rid: sensor.reading(rid) for rid in sorted(self.world.robots_within(spec.at, event.radius))
        }
        det = detect(readings, spec.lam, self.scn.robot.visibility, self.params.k)
        entry["sensed_by"] = sum(1 for r in readings.values() if r.intensity > 0)
        if det.leader is None:
            entry["status"] = "not seen" if entry["sensed_by"] else "not sensed"
            self._emit(view, f"event {index + 1}: {entry['status']}")
        else:
            loc = localise(readings, spec.lam, det.leader)
            group = choose_group(det, loc.poses, self.params.max_robots)
            entry.update(detected=[det.leader, *det.kept], leader=det.leader, robots=list(group))
            self._record_localisation(entry, loc, group)
            view = replace(view, leader=det.leader, group=group)
            if len(group) < 2:  # Algorithm 5: only a group of two or more is dispatched
                entry["status"] = "too few robots"
                self._emit(view, f"event {index + 1}: only the leader can go")
            else:
                self._dispatch(entry, view, loc, readings, group, index)
        entry["wall_time_s"] = round(time.perf_counter() - t_wall, 3)
        return entry

    def _new_entry(self, index: int, spec: EventSpec, event: Event, appear: float) -> dict[str, Any]:
        """The event's entry in the state file, with the keys of formats.md (filled as it goes)."""
        return {
            "event": index,
            "at": [_r(spec.at[0]), _r(spec.at[1])],
            "lambda": spec.lam,
            "threshold": spec.threshold,
            "after": spec.after,
            "appeared_s": _r(appear),
            "started_s": _r(self.world.time),
            "support_radius": _r(event.radius),
            "status": "",
            "leader": None,
            "robots": [],
            "localised": {},
            "true": {},
            "targets": {},
            "final": {},
            "reached": {},
            "time_s": 0.0,
            "links_left": None,
            "connected": None,
            "law": self.params.law,
            "route": self.params.route,
        }

    def _record_localisation(self, entry: dict[str, Any], loc: Localisation, group: Sequence[int]) -> None:
        """`localised` as the robots computed it, `true` from the world, and (ground truth) how
        far apart they are, unrounded for the noise study."""
        truth = {r: self._true_pose(r) for r in group}
        entry["localised"] = {str(r): _pose_list(loc.poses[r]) for r in group}
        entry["true"] = {str(r): _pose_list(truth[r]) for r in group}
        to_leader = invert(truth[loc.leader])
        errors = {}
        for r in group:
            t, p = compose(to_leader, truth[r]), loc.poses[r]
            errors[r] = (
                math.hypot(p.x - t.x, p.y - t.y),
                abs(math.remainder(p.theta - t.theta, 2 * math.pi)),
            )
        entry["localisation_errors"] = {
            str(r): [float(f"{a:.4g}"), float(f"{b:.4g}")] for r, (a, b) in errors.items()
        }
        entry["localisation_error"] = float(f"{max(a for a, _ in errors.values()):.4g}")
        entry["heading_error"] = float(f"{max(b for _, b in errors.values()):.4g}")

    def _dispatch(
        self,
        entry: dict[str, Any],
        view: DispatchView,
        loc: Localisation,
        readings: dict[int, EventReading],
        group: Sequence[int],
        index: int,
    ) -> None:
        """Targets, routes, the drive and the reconstruct of a group of two or more."""
        frame = self._true_pose(loc.leader)  # leader frame -> world (for the state file and the look)
        rho = max(math.hypot(*loc.event), min_radius(len(group), self.spacing))
        leader_moves = rho > math.hypot(*loc.event) + 1e-9  # too near the event for the polygon
        entry["polygon_radius"], entry["leader_moves"] = _r(rho), leader_moves
        plan = self._plan(
            loc, readings, group, list(group if leader_moves else group[1:]), frame, rho, leader_moves
        )
        cars = [r for r in group if r in plan.targets]
        entry["stayed"] = [r for r in group[0 if leader_moves else 1 :] if r not in plan.targets]
        world_targets = {r: self._apply(frame, plan.targets[r]) for r in cars}
        entry["targets"] = {str(r): [_r(v) for v in world_targets[r]] for r in cars}
        entry["targets_moved"] = {
            str(r): {"from": [_r(v) for v in self._apply(frame, f)], "reason": why}
            for r, (f, why) in plan.moved.items()
        }
        entry["routes"] = {
            str(r): [[_r(v) for v in self._apply(frame, p)] for p in plan.routes[r][:-1]] for r in cars
        }
        entry["direct"] = [r for r in cars if r in plan.direct]
        view = replace(
            view,
            phase="drive",
            targets=tuple(world_targets[r] for r in cars),
            moved_from=tuple(self._apply(frame, f) for f, _ in plan.moved.values()),
            cars=tuple(cars),
            routes=tuple(tuple(self._apply(frame, p) for p in plan.routes[r]) for r in cars),
        )
        drives = self._drive(view, loc, cars, plan.routes, loc.leader, index)
        final = {r: self._true_pose(r) for r in group}
        entry["final"] = {str(r): _pose_list(final[r]) for r in group}
        left_over = {r: math.dist((final[r].x, final[r].y), world_targets[r]) for r in cars}
        entry["final_distance"] = {str(r): _r(left_over[r]) for r in cars}
        entry["reached"] = {str(r): bool(left_over[r] <= self.model.wheelbase + 1e-9) for r in cars}
        entry["time_s"] = _r(max((d.time_s for d in drives.values()), default=0.0))
        entry["wall_touches"] = {str(r): drives[r].wall_touches for r in cars}
        entry["robot_touches"] = {str(r): drives[r].robot_touches for r in cars}
        entry["link_lost"] = {str(r): drives[r].link_lost for r in cars}
        left, connected, parts = self._reconstruct(group)
        entry.update(links_left=left, connected=connected, components=parts, status="dispatched")
        caption = f"event {index + 1}: links left {left}, {'connected' if connected else 'SPLIT'}"
        view = replace(view, phase="done", steering=tuple(0.0 for _ in cars), trails=self._trails(drives))
        self._emit(view, caption)

    # -- planning -----------------------------------------------------------------------------
    def _plan(
        self,
        loc: Localisation,
        readings: dict[int, EventReading],
        group: Sequence[int],
        cars: list[int],
        frame: Pose,
        rho: float,
        leader_moves: bool,
    ) -> _Plan:
        """Targets on the polygon (moved off walls and obstacles), routes, and who goes where."""
        ignore = frozenset(cars)
        starts = {r: (loc.poses[r].x, loc.poses[r].y) for r in cars}
        nominal = polygon_targets(loc.event, len(group), rho)
        if not leader_moves:
            nominal = nominal[1:]  # corner 0 is where the leader stands
        if not self.params.route:  # the thesis (10.2): straight at the targets, walls or not
            order = self._assign_keys(cars, len(nominal), lambda r, k: math.dist(starts[r], nominal[k]))
            targets = {r: nominal[order[r]] for r in cars}
            return _Plan(targets, {}, {r: [targets[r]] for r in cars}, set(cars))

        def clear(a: Point, b: Point) -> bool:
            return self.world.path_clear(
                self._apply(frame, a), self._apply(frame, b), self.clearance, ignore=ignore
            )

        standing = {r: (p.x, p.y) for r, p in loc.poses.items() if r not in ignore}
        links = [(a, b) for a in standing for b in readings[a].bearings if b in standing and a < b]
        self._waypoints, self._frame = link_midpoints(standing, links), frame
        roadmap = Roadmap(self._waypoints, clear, self.scn.robot.visibility)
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
                moved[len(fixed)] = (t, self._why(self._apply(frame, t), ignore))
            taken.append(p)
            fixed.append(p)
        routes_for: dict[tuple[int, int], list[Point] | None] = {
            (r, k): roadmap.route(starts[r], fixed[k], first[r]) for r in cars for k in range(len(fixed))
        }

        def cost(r: int, k: int) -> float:
            route = routes_for[(r, k)]
            return 1e9 if route is None else Roadmap.length(starts[r], route)

        order = self._assign_keys(cars, len(fixed), cost)  # with fewer corners, some cars stay
        targets = {r: fixed[order[r]] for r in cars if r in order}
        routes, direct = {}, set()
        for r in targets:
            route = routes_for[(r, order[r])]
            if route is None:  # no chain of clear legs: straight at it (and maybe into a wall)
                route = [targets[r]]
                direct.add(r)
            routes[r] = route
        moved_by_car = {r: moved[order[r]] for r in targets if order[r] in moved}
        return _Plan(targets, moved_by_car, routes, direct)

    def _leaving(self, rid: int, frame: Pose, ignore: frozenset[int]) -> Callable[[Point, Point], bool]:
        """The look along a leg that leaves where car rid stands: the margin is what it has there
        when that is less than the roadmap's (a robot coverage parked against a wall)."""
        here = self.world.position(rid)
        room = self.world.gap(rid, here, self.clearance, ignore - {rid}) + self.radius
        radius = min(self.clearance, 0.999 * room)

        def clear(a: Point, b: Point) -> bool:
            return self.world.path_clear(self._apply(frame, a), self._apply(frame, b), radius, ignore=ignore)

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

    @staticmethod
    def _assign_keys(cars: list[int], n: int, cost: Callable[[int, int], float]) -> dict[int, int]:
        """Cars to corners with the least total route length (Hungarian method)."""
        m = np.array([[cost(r, k) for k in range(n)] for r in cars])
        rows, cols = linear_sum_assignment(m)
        return {cars[i]: int(k) for i, k in zip(rows, cols, strict=True)}

    # -- driving ------------------------------------------------------------------------------
    def _drive(
        self,
        view: DispatchView,
        loc: Localisation,
        cars: list[int],
        routes: dict[int, list[Point]],
        leader: int,
        index: int,
    ) -> dict[int, _Drive]:
        w, dt = self.world, self.world.dt
        drives = {}
        for r in cars:
            w.set_driven(r, True)
            start = loc.poses[r]
            ctl = CarController(
                self.model,
                self.params.law,
                self.law,
                routes[r],
                switch=self.clearance,
                dt=dt,
                margin=self.margin,
            )
            drives[r] = _Drive(Car(w, r, self.model), ctl, start, self._true_pose(r), start, start)
            drives[r].trail.append(w.position(r))
        w.drain_touches()
        t0, steps = w.time, 0
        limit = math.ceil(self.params.time_limit / dt)
        # Right of way: the car with the shorter route first; a car waits for those before it.
        rank = sorted(
            cars, key=lambda r: (Roadmap.length(_xy(drives[r].start_local), drives[r].ctl.route), r)
        )
        while steps < limit and not all(d.done for d in drives.values()):
            self._moving = [r for r in cars if not drives[r].done]
            for k, r in enumerate(rank):
                d = drives[r]
                if not d.done:
                    self._control(d, frozenset(c for c in rank[:k] if not drives[c].done))
            w.step()
            steps += 1
            for t in w.drain_touches():
                if t.robot in drives and not drives[t.robot].done:
                    if t.kind == "wall":
                        drives[t.robot].wall_touches += 1
                    else:
                        drives[t.robot].robot_touches += 1
            for r, d in drives.items():
                if d.done:
                    continue
                d.car.settle()
                d.trail.append(w.position(r))
                self._odometry(d, dt)
                if not d.link_lost and not self._sees(r, leader):
                    d.link_lost = True
                self._check_done(d, w.time - t0, dt)
            if self.on_snapshot is not None and steps % self.every == 0:
                self._emit(
                    replace(
                        view, steering=tuple(drives[r].car.gamma for r in cars), trails=self._trails(drives)
                    ),
                    f"event {index + 1}: driving, t {w.time - t0:.1f} s",
                )
        for r, d in drives.items():
            if not d.done:
                d.done, d.time_s = True, w.time - t0
            w.set_driven(r, False)
        return drives

    def _odometry_reading(self, d: _Drive) -> Odometry:
        dt = self.world.dt
        return Odometry(
            d.est.x,
            d.est.y,
            d.est.theta,
            (d.est.x - d.prev.x) / dt,
            (d.est.y - d.prev.y) / dt,
            math.remainder(d.est.theta - d.prev.theta, 2 * math.pi) / dt,
            d.car.speed,
        )

    def _look(self, rid: int, ignore: frozenset[int] = frozenset()) -> Look:
        """The car's look ahead: the smallest gap its body would have at points of its own frame
        (robots in `ignore` left out)."""
        pose, reach = self._true_pose(rid), 4.0 * self.radius

        def look(points: Sequence[Point]) -> float:
            return min(self.world.gap(rid, self._apply(pose, p), reach, ignore) for p in points)

        return look

    def _control(self, d: _Drive, give_way: frozenset[int]) -> None:
        leg, waits = d.ctl.leg, d.ctl.waits
        if self.params.route:
            look = self._look(d.car.rid)
            past = self._look(d.car.rid, give_way) if give_way else None
            v, omega = d.ctl.command(
                self._odometry_reading(d), d.car.gamma, look, past, pressed=d.pressed is not None
            )
        else:  # the thesis: the law alone
            v, omega = d.ctl.command(self._odometry_reading(d), d.car.gamma)
        if d.ctl.leg != leg:
            d.best, d.since = math.inf, 0.0
        d.waited = d.ctl.waits != waits
        d.car.command(v, omega)
        press = self.world.pressed(d.car.rid)  # the touch sensor of a push the world cut short
        if press is not None and d.pressed is None:  # one push episode counts once
            if press.kind == "wall":
                d.wall_touches += 1
            else:
                d.robot_touches += 1
        d.pressed = press

    def _odometry(self, d: _Drive, dt: float) -> None:
        """The pose estimate: the localised start composed with the body's motion since (7.5: no slip)."""
        moved = compose(invert(d.start_true), self._true_pose(d.car.rid))
        d.prev, d.est = d.est, compose(d.start_local, moved)

    def _check_done(self, d: _Drive, elapsed: float, dt: float) -> None:
        if d.ctl.arrived(self._odometry_reading(d)):
            d.done, d.time_s = True, elapsed
            self.world.set_driven(d.car.rid, False)
            return
        dist = math.dist((d.est.x, d.est.y), d.ctl.target)
        if dist < d.best - 0.05 * self.radius:
            d.best, d.since = dist, 0.0
        elif not d.waited:  # waiting for a car with the right of way is not being stuck
            d.since += dt
            if d.since > _STALL_S / 2 and d.replans < _REPLANS and self.params.route:
                self._replan(d)
            elif d.since > _STALL_S:  # no nearer for a long while: stuck on something
                d.done, d.time_s = True, elapsed
                self.world.set_driven(d.car.rid, False)

    def _replan(self, d: _Drive) -> None:
        """A new route from where the car is, with the cars that have arrived as obstacles
        (planning ignored every car; one that stands on its target may now be in the way)."""
        d.replans += 1
        d.best, d.since = math.inf, 0.0
        frame, moving = self._frame, frozenset(self._moving)

        def clear(a: Point, b: Point) -> bool:
            return self.world.path_clear(
                self._apply(frame, a), self._apply(frame, b), self.clearance, ignore=moving
            )

        route = Roadmap(self._waypoints, clear, self.scn.robot.visibility).route(
            (d.est.x, d.est.y), d.ctl.route[-1]
        )
        if route is not None:
            d.ctl.reroute(route)

    def _sees(self, a: int, b: int) -> bool:
        pa, pb = self.world.position(a), self.world.position(b)
        return math.dist(pa, pb) < self.scn.robot.visibility and self.world.line_of_sight(pa, pb)

    @staticmethod
    def _trails(drives: dict[int, _Drive]) -> tuple[np.ndarray, ...]:
        return tuple(np.asarray(d.trail, dtype=float).reshape(-1, 2) for d in drives.values())

    # -- reconstruct --------------------------------------------------------------------------
    def _reconstruct(self, group: Sequence[int]) -> tuple[int, bool, int]:
        """Algorithm 5's reconstruct: the group's links seen anew; the links that still join the
        group to the rest, whether the network is one piece, and how many pieces it has."""
        g, members = self.graph, set(group)
        g.remove_edges_from([e for r in group for e in list(g.edges(r))])
        for r in group:
            g.add_edges_from((r, o) for o in self.camera.neighbours(r) if o in g)
        left = sum(1 for a, b in g.edges() if (a in members) != (b in members))
        parts = nx.number_connected_components(g)
        return left, parts == 1, parts

    # -- video --------------------------------------------------------------------------------
    def _emit(self, view: DispatchView, caption: str) -> None:
        self._last = (view, caption)
        if self.on_snapshot is not None:
            self.on_snapshot(self.frame(view, caption))

    def final_snapshot(self) -> Snapshot | None:
        """The last frame of the phase (None when no event ran)."""
        return None if self._last is None else self.frame(*self._last)

    def frame(self, view: DispatchView, caption: str) -> Snapshot:
        """A snapshot of the world with the dispatch drawn on it: the current links (a car's are
        seen anew), the group, the targets and the cars."""
        base = self.sim.snapshot(caption)
        index = {int(r): k for k, r in enumerate(base.ids)}
        moving = set(view.cars) if view.phase == "drive" else set()
        g = self.graph
        edges = {(a, b) for a, b in g.edges() if a not in moving and b not in moving}
        for r in moving:
            edges.update((min(r, o), max(r, o)) for o in self.camera.neighbours(r) if o in index)
        pairs = [(index[a], index[b]) for a, b in sorted(edges) if a in index and b in index]
        return replace(
            base,
            edges=np.array(pairs, dtype=int).reshape(-1, 2),
            edge_kinds=np.full(len(pairs), EdgeKind.NORMAL, dtype=int),
            moving=np.isin(base.ids, list(moving)),
            just_placed=-1,
            dispatch=view,
        )


@dataclass(frozen=True)
class _Plan:
    targets: dict[int, Point]  # car -> target (leader frame)
    moved: dict[int, tuple[Point, str]]  # car -> (the corner its target moved from, why)
    routes: dict[int, list[Point]]  # car -> waypoints, the target last
    direct: set[int]  # cars with no route around the walls (they drive straight)


def _xy(p: Pose) -> Point:
    return (p.x, p.y)
