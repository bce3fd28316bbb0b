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
from typing import Any

import networkx as nx
import numpy as np

from swarmphys.algorithms.detection import EventReading, choose_group, detect
from swarmphys.algorithms.localisation import Localisation, Pose, compose, invert, localise
from swarmphys.algorithms.roadmap import Roadmap
from swarmphys.algorithms.targets import min_radius
from swarmphys.bodies.car import Car
from swarmphys.control.car_follow import CarFollower, Look, car_model, law_params, least_gap
from swarmphys.control.car_law import Odometry
from swarmphys.control.rules import progressed
from swarmphys.phases.dispatch_plan import RoutePlanner, to_world
from swarmphys.phases.dispatch_record import new_entry, pose_list, record_localisation, rounded
from swarmphys.phases.dispatch_room import OUT, MakeRoom, away_sign
from swarmphys.phases.dispatch_trade import find_trade
from swarmphys.phases.episode import Episode, Stream, stream
from swarmphys.scenario.spec import EventSpec
from swarmphys.snapshot import DispatchView, EdgeKind, Snapshot
from swarmphys.world.events import Event
from swarmphys.world.physics import TouchEvent
from swarmphys.world.sensing import EventSensor

__all__ = ["Dispatcher"]

Point = tuple[float, float]

_STALL_S = 10.0  # a car that gets no nearer its waypoint for this long gives up
_REPLANS = 2  # new routes a stuck car asks for (after half of _STALL_S each) before it gives up


@dataclass
class _Drive:
    """One car's drive: its controller (route in the leader's frame), its odometry, what happened."""

    car: Car
    ctl: CarFollower
    start_local: Pose  # the localised start
    start_true: Pose  # where odometry starts counting (world)
    est: Pose  # the pose estimate now (leader frame)
    prev: Pose  # and one step ago
    trail: list[Point] = field(default_factory=list)
    done: bool = False
    arrived: bool = False  # done because it stands at its target (not because it gave up)
    best: float = math.inf
    since: float = 0.0
    wall_touches: int = 0
    robot_touches: int = 0
    link_lost: bool = False
    waited: bool = False
    replans: int = 0
    pressed: TouchEvent | None = None  # the push the world cut short in the last step
    room: MakeRoom | None = None  # an arrived car making room for a stuck one
    asked: bool = False  # it asked the arrived cars beside it for room (once)
    time_s: float = math.nan
    why: str = "time limit"  # why it stopped short of its target, when it did


class Dispatcher:
    """Runs the events of a scenario on the network the coverage phase left in `episode`."""

    def __init__(
        self,
        episode: Episode,
        edges: Sequence[tuple[int, int]],
        on_snapshot: Callable[[Snapshot], None] | None = None,
        every: int = 4,
    ) -> None:
        self.episode, self.world, self.camera = episode, episode.world, episode.camera
        self.scn = episode.scn
        self.params = self.scn.dispatch
        self.radius = self.scn.robot.radius
        self.model = car_model(self.radius, self.params)
        self.law = law_params(self.model, self.params)
        self.on_snapshot = on_snapshot
        self.every = max(1, every)
        self.graph: nx.Graph[int] = nx.Graph()
        self.graph.add_nodes_from(episode.placed_robots())
        self.graph.add_edges_from(edges)
        self.planner = RoutePlanner(self.world, self.scn)
        self.clearance = self.planner.clearance  # room a car needs around its path and its target
        self.margin = 0.3 * self.radius  # the gap a car's look ahead keeps to walls and bodies
        self.coverage_end = self.world.time
        self._last: tuple[DispatchView, str] | None = None
        self._moving: list[int] = []  # cars still driving
        self._rank: list[int] = []  # right of way: a car waits for those before it
        self._drives: dict[int, _Drive] = {}  # the cars of the event being driven
        self._swaps: list[tuple[int, ...]] = []  # trades: the stuck car, then the arrived cars
        self._rooms: list[tuple[int, int]] = []  # (arrived car, the stuck car it made room for)
        self.entries: list[dict[str, Any]] = []  # the events handled so far (a run can be stopped)

    # -- frames -------------------------------------------------------------------------------
    def _true_pose(self, rid: int) -> Pose:
        x, y = self.world.position(rid)
        return Pose(x, y, self.world.angle(rid))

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
        entry = new_entry(index, spec, event, appear, self.world.time, self.params)
        view = DispatchView(spec.at, spec.lam, event.radius, "detect")
        rng = stream(self.scn.coverage.seed, Stream.DISPATCH, index)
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
            record_localisation(entry, loc, group, {r: self._true_pose(r) for r in group})
            view = replace(view, leader=det.leader, group=group)
            if len(group) < 2:  # Algorithm 5: only a group of two or more is dispatched
                entry["status"] = "too few robots"
                self._emit(view, f"event {index + 1}: only the leader can go")
            else:
                self._dispatch(entry, view, loc, readings, group, index)
        entry["wall_time_s"] = round(time.perf_counter() - t_wall, 3)
        return entry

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
        rho = max(math.hypot(*loc.event), min_radius(len(group), self.planner.spacing))
        leader_moves = rho > math.hypot(*loc.event) + 1e-9  # too near the event for the polygon
        entry["polygon_radius"], entry["leader_moves"] = rounded(rho), leader_moves
        plan = self.planner.plan(
            loc, readings, group, list(group if leader_moves else group[1:]), frame, rho, leader_moves
        )
        cars = [r for r in group if r in plan.targets]
        entry["stayed"] = [r for r in group[0 if leader_moves else 1 :] if r not in plan.targets]
        world_targets = {r: to_world(frame, plan.targets[r]) for r in cars}
        entry["targets"] = {str(r): [rounded(v) for v in world_targets[r]] for r in cars}
        entry["targets_moved"] = {
            str(r): {"from": [rounded(v) for v in to_world(frame, f)], "reason": why}
            for r, (f, why) in plan.moved.items()
        }
        entry["routes"] = {
            str(r): [[rounded(v) for v in to_world(frame, p)] for p in plan.routes[r][:-1]] for r in cars
        }
        entry["direct"] = [r for r in cars if r in plan.direct]
        why_not = {str(r): why for r, why in plan.stays.items()}
        view = replace(
            view,
            phase="drive",
            targets=tuple(world_targets[r] for r in cars),
            moved_from=tuple(to_world(frame, f) for f, _ in plan.moved.values()),
            cars=tuple(cars),
            routes=tuple(tuple(to_world(frame, p) for p in plan.routes[r]) for r in cars),
        )
        drives = self._drive(view, loc, cars, plan.routes, loc.leader, index)
        if self._swaps:  # cars that traded targets on the way: record where each went
            world_targets = {r: to_world(frame, drives[r].ctl.route[-1]) for r in cars}
            entry["targets"] = {str(r): [rounded(v) for v in world_targets[r]] for r in cars}
        entry["traded"] = [list(chain) for chain in self._swaps]
        entry["made_room"] = [list(pair) for pair in self._rooms]
        final = {r: self._true_pose(r) for r in group}
        entry["final"] = {str(r): pose_list(final[r]) for r in group}
        left_over = {r: math.dist((final[r].x, final[r].y), world_targets[r]) for r in cars}
        entry["final_distance"] = {str(r): rounded(left_over[r]) for r in cars}
        entry["reached"] = {str(r): bool(left_over[r] <= self.model.wheelbase + 1e-9) for r in cars}
        for r in cars:
            if not entry["reached"][str(r)]:
                how = "drove straight (no route)" if r in plan.direct else drives[r].why
                why_not[str(r)] = f"stopped {left_over[r]:.2f} m short: {how}"
        entry["unreached"] = why_not
        entry["time_s"] = rounded(max((d.time_s for d in drives.values()), default=0.0))
        entry["wall_touches"] = {str(r): drives[r].wall_touches for r in cars}
        entry["robot_touches"] = {str(r): drives[r].robot_touches for r in cars}
        entry["link_lost"] = {str(r): drives[r].link_lost for r in cars}
        left, connected, parts = self._reconstruct(group)
        entry.update(links_left=left, connected=connected, components=parts, status="dispatched")
        caption = f"event {index + 1}: links left {left}, {'connected' if connected else 'SPLIT'}"
        view = replace(view, phase="done", steering=tuple(0.0 for _ in cars), trails=self._trails(drives))
        self._emit(view, caption)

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
            ctl = self._follower(routes[r])
            drives[r] = _Drive(Car(w, r, self.model), ctl, start, self._true_pose(r), start, start)
            drives[r].trail.append(w.position(r))
        w.drain_touches()
        t0, steps = w.time, 0
        limit = math.ceil(self.params.time_limit / dt)
        # Right of way: the car with the shorter route first; a car waits for those before it.
        self._rank = sorted(
            cars, key=lambda r: (Roadmap.length(_xy(drives[r].start_local), drives[r].ctl.route), r)
        )
        self._drives, self._swaps, self._rooms = drives, [], []
        while steps < limit and not all(d.done for d in drives.values()):
            self._moving = [r for r in cars if not drives[r].done]
            rank = list(self._rank)
            for k, r in enumerate(rank):
                d = drives[r]
                if not d.done:
                    ahead = (c for c in rank[:k] if not drives[c].done and drives[c].room is None)
                    self._control(d, frozenset(ahead))  # (a car making room is not waited for)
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
                if d.room is None:
                    self._check_done(d, w.time - t0, dt)
                elif d.room.phase in ("home", "blocked"):  # back where it stood, or not
                    d.done, d.arrived, d.time_s = True, d.room.phase == "home", w.time - t0
                    d.why = f"its way back blocked after making room for {d.room.for_car}"
                    d.room = None
                    w.set_driven(r, False)
            self.episode.check_stop()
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
                if d.room is not None:
                    d.why = f"time limit while making room for {d.room.for_car}"
            w.set_driven(r, False)
        return drives

    def _follower(self, route: list[Point]) -> CarFollower:
        return CarFollower(
            self.model,
            self.params.law,
            self.law,
            route,
            switch=self.clearance,
            dt=self.world.dt,
            margin=self.margin,
        )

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
            return min(self.world.gap(rid, to_world(pose, p), reach, ignore) for p in points)

        return look

    def _control(self, d: _Drive, give_way: frozenset[int]) -> None:
        if d.room is not None:
            self._room_control(d, d.room)
            return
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

    def _make_room(self, d: _Drive) -> bool:
        """Stuck car d asks the arrived cars it (nearly) touches to make room (`dispatch_room`);
        False when none can (a car that cannot reverse never can: out or back is backward)."""
        d.asked, here, made = True, _xy(d.est), False
        for b, e in self._drives.items() if self.model.max_reverse > 0.0 else ():
            sign = away_sign(e.est, here)
            near = math.dist(here, _xy(e.est)) < 2.0 * (self.radius + self.margin)
            if e.arrived and e.room is None and near and self._straight_clear(b, sign):
                e.room = MakeRoom(d.car.rid, sign, e.est, OUT * self.radius)
                e.done = e.arrived = False
                self.world.set_driven(b, True)
                self._rooms.append((b, d.car.rid))
                made = True
        return made

    def _room_control(self, d: _Drive, room: MakeRoom) -> None:
        """A car making room: out, hold until the stuck car has gone (left its stroke and a car's
        width with margins, or stopped), back."""
        other, rid = self._drives[room.for_car], d.car.rid
        away = math.dist(_xy(other.est), _xy(room.home)) - room.reach
        gone = other.done or away > 2.0 * (self.radius + self.margin)
        clear = lambda s: self._straight_clear(rid, s)  # noqa: E731
        d.car.command(*room.command(d.est, d.car.gamma, self.model, self.world.dt, clear, gone))

    def _straight_clear(self, rid: int, sign: float) -> bool:
        """Is the way clear for car rid driving straight (+1 forward, -1 back), by its look?"""
        look = self._look(rid)
        pts = [(sign * k * 0.5 * self.radius, 0.0) for k in (1, 2)]
        return look(pts) >= least_gap(look, self.margin, self.model.wheelbase)

    def _odometry(self, d: _Drive, dt: float) -> None:
        """The pose estimate: the localised start composed with the body's motion since (7.5: no slip)."""
        moved = compose(invert(d.start_true), self._true_pose(d.car.rid))
        d.prev, d.est = d.est, compose(d.start_local, moved)

    def _check_done(self, d: _Drive, elapsed: float, dt: float) -> None:
        if d.ctl.arrived(self._odometry_reading(d)):
            d.done, d.arrived, d.time_s = True, True, elapsed
            self.world.set_driven(d.car.rid, False)
            return
        dist = math.dist((d.est.x, d.est.y), d.ctl.target)
        if progressed(dist, d.best, self.radius):
            d.best, d.since = dist, 0.0
        elif not d.waited:  # waiting for a car with the right of way is not being stuck
            d.since += dt
            if d.since > _STALL_S / 2 and d.replans < _REPLANS and self.params.route:
                self._replan(d)
            elif d.since > _STALL_S and not d.asked and self.params.route and self._make_room(d):
                d.since, d.replans = 0.0, 0  # an arrived car beside it makes room: once more
            elif d.since > _STALL_S:  # no nearer for a long while: stuck on something
                d.done, d.time_s = True, elapsed
                d.why = f"no nearer for {_STALL_S:g} s (blocked)"
                self.world.set_driven(d.car.rid, False)

    def _replan(self, d: _Drive) -> None:
        """A new route from where the car is, with the cars that have arrived as obstacles
        (planning ignored every car; one that stands on its target may now be in the way).
        When an arrived car blocks the only way, the two trade targets (the corners of the
        polygon are interchangeable, 10.2): it drives on to this car's target and this car
        takes its place."""
        d.replans += 1
        d.best, d.since = math.inf, 0.0
        moving = frozenset(self._moving)
        here = (d.est.x, d.est.y)
        route = self.planner.reroute(d.car.rid, here, d.ctl.route[-1], moving)
        if route is None and self._trade(d, moving):
            return
        if route is not None:
            d.ctl.reroute(route)

    def _trade(self, d: _Drive, moving: frozenset[int]) -> bool:
        """Trade targets along a chain of arrived cars (`dispatch_trade`); False when none works."""
        arrived = {b: _xy(e.est) for b, e in self._drives.items() if e.arrived}
        found = find_trade(self.planner, d.car.rid, (d.est.x, d.est.y), d.ctl.route[-1], arrived, moving)
        if found is not None:
            self._commit_trade(*found)
        return found is not None

    def _commit_trade(self, chain: list[int], routes: list[list[Point]]) -> None:
        """Each car of the chain drives its new route (the first, stuck one, is already driving);
        the arrived ones drive again, the last of them first."""
        self._drives[chain[0]].ctl.reroute(routes[0])
        for b, route in zip(chain[1:], routes[1:], strict=True):
            e = self._drives[b]
            e.ctl = self._follower(route)
            e.done, e.arrived, e.best, e.since, e.replans = False, False, math.inf, 0.0, 0
            self.world.set_driven(b, True)
            self._rank.remove(b)
            self._rank.insert(0, b)
        self._swaps.append(tuple(chain))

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
        base = self.episode.snapshot(caption)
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


def _xy(p: Pose) -> Point:
    return (p.x, p.y)
