"""One coverage run: scenario in, metrics and final network out (Algorithm 1 on the physics).

This is the only place where truth and algorithm meet: the world and camera produce
perceptions, the planner answers with bearing-defined drives, the controller moves bodies.
A run is a pure function of scenario, overrides and seed.

Beyond the expansion itself the loop removes redundant robots (8.1.3; each drives home), lets
robots fail (8.1.4; their bodies stay), runs the periodic whole-graph check, deploys from every
base station in the same step (8.1.5) and relaxes the junction where their networks met (9.4).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import networkx as nx
import numpy as np

from swarmphys.algorithms.coverage import CoveragePlanner, Expansion, Outcome
from swarmphys.algorithms.redundancy import RedundancyTracker, Without, opens_hole
from swarmphys.algorithms.relax import relax_move, spread
from swarmphys.analysis import metrics
from swarmphys.analysis.assess import analyse
from swarmphys.analysis.footprints import Footprints
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.scenario.spec import Scenario
from swarmphys.snapshot import Snapshot, StopRequested
from swarmphys.world.physics import World
from swarmphys.world.sensing import Camera, wrap_angle

__all__ = ["STOPPED", "CoverageResult", "Robot", "Simulation", "angle_tolerance", "run_coverage"]

STOPPED = "stopped by the user"  # incomplete_reason of a run a snapshot sink ended (StopRequested)

# Random streams, each derived from the scenario seed: [seed, stream] (one per random choice).
_REMOVAL, _FAILURE, _PLACEMENT, _BEARING = 1, 2, 3, 4
# A drive's physics steps do not grow as R shrinks: a body moves at least r_v / 60 per step
# (below every shipped floor's 0.8 R, so their runs are unchanged).
_MIN_TRAVEL = 1.0 / 60.0
# Room for a new robot (7.4) needs at least this fraction of r_v of travel (below every shipped
# floor's two diameters, 4 R >= 0.1 r_v, so their runs are unchanged).
_MIN_ROOM = 0.09
# Useless robots a cycle tries to remove before it gives up until the next cycle (8.1.3 removes
# one per iteration; the final clean-up tries them all).
_REMOVAL_TRIES = 3


def angle_tolerance(bearing_noise: float) -> float:
    """Angles within this of 0 or pi are degenerate: 3 standard deviations of the difference of
    two noisy bearings (an angle a robot measures), or 1e-9 rad with exact bearings."""
    return max(1e-9, 3.0 * math.sqrt(2.0) * bearing_noise)


@dataclass(frozen=True)
class Robot:
    id: int
    x: float
    y: float
    base_station: bool
    alive: bool = True


@dataclass(frozen=True)
class CoverageResult:
    """What a coverage run returns: the final network (true positions) and its figures."""

    scenario: Scenario
    robots: tuple[Robot, ...]
    edges: tuple[tuple[int, int], ...]
    metrics: dict[str, Any]
    seed: int
    final: Snapshot | None = None
    dispatch: dict[str, Any] | None = None  # the state file's "dispatch" part, when events ran
    last: Snapshot | None = None  # the last frame of the dispatch phase, when events ran

    @property
    def complete(self) -> bool:
        return bool(self.metrics["complete"])

    @property
    def stopped(self) -> bool:
        """The user ended the run (the live window's q) during coverage or dispatch."""
        return self.metrics["incomplete_reason"] == STOPPED or bool((self.dispatch or {}).get("stopped"))

    @property
    def events_handled(self) -> bool:
        """Every event was dispatched and every car reached its target (True without events)."""
        if self.stopped:
            return False
        events = (self.dispatch or {}).get("events", [])
        return all(e["status"] == "dispatched" and all(e["reached"].values()) for e in events)

    def positions(self) -> np.ndarray:
        return np.array([(r.x, r.y) for r in self.robots if r.alive], dtype=float).reshape(-1, 2)


@dataclass(frozen=True)
class _Placed:
    """An accepted test drive: its expansion, the new slot and the robot holding it."""

    exp: Expansion
    slot: int
    driver: int
    outcome: Outcome
    from_base: bool
    path: tuple[tuple[float, float], ...] = ()  # where a wall-following drive went (to retrace)


@dataclass
class _Timers:
    planner: float = 0.0
    physics: float = 0.0
    sensing: float = 0.0


class Simulation:
    """The run loop's state: world, camera, planner, controller and the slot <-> robot map."""

    def __init__(
        self,
        scn: Scenario,
        *,
        incremental: bool = True,
        on_snapshot: Callable[[Snapshot], None] | None = None,
        every: int = 4,
        live_coverage: bool = False,
        footprints: bool = False,
    ) -> None:
        cov = scn.coverage
        self.scn = scn
        self.rng = np.random.default_rng(cov.seed)
        self.disc = DiscRobot(scn.robot.radius, min_travel=_MIN_TRAVEL * scn.robot.visibility)
        self.world = World(scn.walls(), scn.robot.radius, touch_sensors=cov.touch_sensors)
        self.camera = Camera(
            self.world, scn.robot.visibility, cov.bearing_noise, np.random.default_rng([cov.seed, _BEARING])
        )
        tol = angle_tolerance(cov.bearing_noise)
        self.planner = CoveragePlanner(
            cov.rules,
            cov.directions,
            cov.seed,
            incremental,
            angle_tol=tol,
            frontier_only=cov.frontier_only,
            protocol=cov.source_protocol,
            # a robot that moves farther than its own size in a physics step cannot follow a wall
            # on its touch ring: it gets no wall-following drives (tiny robots, see DiscRobot.fast)
            second_chances=cov.second_chances and not self.disc.fast,
            screen=cov.screen_second_chances,
        )
        self.redundancy = RedundancyTracker(tol)
        self.rim_rng = np.random.default_rng([cov.seed, _REMOVAL])
        self.fail_rng = np.random.default_rng([cov.seed, _FAILURE])
        self.place_rng = np.random.default_rng([cov.seed, _PLACEMENT])
        self.dead: dict[int, tuple[float, float]] = {}  # failed robot -> where its body stays
        self.removed = 0
        self.return_failures = 0  # removed robots that could not drive all the way home
        self.computing_log: list[int] = []  # robots that took part in the computation, per cycle
        self.placement_rounds = 0  # deployment steps that placed at least one robot
        self.junction: dict[str, Any] = {}
        self.note = ""  # what the video caption says is going on (a robot driving home, ...)
        self._note_cycle = 0
        self.on_snapshot = on_snapshot
        self.every = max(1, int(every))
        # the caption's coverage so far, robot by robot (the final metric is computed afresh)
        self._live = metrics.CoverageTracker(scn, scn.robot.visibility / 8) if live_coverage else None
        self.controller = Controller(self.world, self.disc, scn.robot.visibility, hook=self._after_step)
        # ground truth of the steps of several base stations, on request (it costs about a
        # quarter of the run's time): how close the bodies of two expansions of a step came
        self.footprints = (
            Footprints(self.world.position, scn.robot.radius)
            if footprints and len(scn.base_stations) > 1
            else None
        )
        self.shared_steps = 0  # steps in which two or more base stations deployed
        self._tracing: Footprints | None = None  # set while a step of several expansions runs
        self.robot_at: dict[int, int] = {}  # slot -> robot id
        self.slot_of: dict[int, int] = {}  # robot id -> slot
        self.slot_pos: dict[int, tuple[float, float]] = {}  # slot -> where its robot ended
        self.bases: dict[int, tuple[float, float]] = {}  # base slot -> base point
        self.base_robots: set[int] = set()
        self.moving: set[int] = set()
        self.just_placed = -1
        self.next_id = 1
        self.deployed = 0
        self.rejected = 0
        self.retracted = 0  # accepted drives of a step whose push could not run (several bases)
        self.timers = _Timers()
        self._coverage_now = math.nan
        for p in scn.base_stations:
            slot = self.planner.new_slot(base=True)
            rid = self._spawn(p, base=True)
            self.base_robots.add(rid)
            self._assign(slot, rid)
            self.bases[slot] = p
        self._observe(list(self.bases))
        self._track(list(self.bases))

    # -- bookkeeping ---------------------------------------------------------------------------
    def _spawn(self, p: tuple[float, float], base: bool = False) -> int:
        """A new robot at a base station; it passes through the base robot until clear of it."""
        rid = self.next_id
        self.next_id += 1
        self.world.add_robot(rid, *self.disc.build(p, float(self.rng.uniform(-math.pi, math.pi))), base=base)
        if not base:
            self.world.set_passes_bases(rid, True)
        self.deployed += 1
        return rid

    def _assign(self, slot: int, rid: int) -> None:
        self.robot_at[slot] = rid
        self.slot_of[rid] = slot
        self.slot_pos[slot] = self.world.position(rid)

    def _view(self, slot: int) -> dict[int, float]:
        per = self.camera.perceive(self.robot_at[slot])
        return {self.slot_of[o]: b for o, b in per.bearings.items() if o in self.slot_of}

    def _observe(self, slots: list[int]) -> None:
        """Perceive `slots` and their neighbours (old and new) and hand the views to the planner."""
        t0 = time.perf_counter()
        views = {s: self._view(s) for s in slots}
        around: set[int] = set()
        for s in slots:
            around.update(views[s])
            around.update(self.planner.b.get(s, ()))
        for s in around - views.keys():
            views[s] = self._view(s)
        t1 = time.perf_counter()
        self.planner.observe(views)
        self.redundancy.touch(self.planner.b, views)
        self.timers.sensing += t1 - t0
        self.timers.planner += time.perf_counter() - t1

    def _say(self, text: str) -> None:
        """Caption text for the video frames of this cycle and the next."""
        self.note, self._note_cycle = text, self.planner.cycle

    def _track(self, slots: list[int]) -> None:
        if self._live is not None:
            for s in slots:
                self._live.add(self.slot_pos[s])
            self._coverage_now = self._live.fraction

    def _after_step(self) -> None:
        if self._tracing is not None:
            self._tracing.sample(self.moving)
        if self.on_snapshot is not None and self.world.steps % self.every == 0:
            self.on_snapshot(self.snapshot())

    # -- one cycle ---------------------------------------------------------------------------
    def cycle(self, exp: Expansion) -> bool:
        """Test drive, then push along the path if the planner accepts; True if a slot was added."""
        placed = self._try(exp)
        if placed is None:
            return False
        self._settle([placed])
        return True

    def round(self, exps: list[Expansion]) -> int:
        """One deployment step (8.1.5): each base station's expansion is test-driven, then every
        accepted one's push runs in the same physics steps. Returns the robots placed."""
        if len(exps) == 1:
            return int(self.cycle(exps[0]))
        self.shared_steps += 1
        self._tracing = self.footprints
        try:
            placed = [p for e in exps if (p := self._try(e)) is not None]
            if self._tracing is not None:
                self._tracing.pushes()
                for p in placed:  # a placed driver stands in its new slot while the pushes run
                    self._tracing.own(p.driver, p.exp.path[0])  # (or drives back, retracted)
            placed = self._routes(placed)
            if placed:
                self._settle(placed)
        finally:
            if self._tracing is not None:
                self._tracing.end(len(exps))
            self._tracing = None
        return len(placed)

    def _routes(self, placed: list[_Placed]) -> list[_Placed]:
        """The pushes of a step. Under the closest protocol their paths and kept slots are
        disjoint by construction (`CoveragePlanner.next_round`), as before. Under the share
        protocol paths run apart: no slot of one is on another or next to one (base stations
        aside): side by side, movers of two pushes bump into each other, and two links that
        cross have neighbouring ends, so paths apart never cross. In the order the planner
        chose them (its first is never moved), an accepted expansion whose path comes near an
        earlier push is pushed along a detour from its base station, or, with none, retracted:
        its driver goes back and its item is open again (`CoveragePlanner.detour`, `retract`)."""
        apart = self.planner.protocol == "share"
        near: set[int] = set()  # the slots of the paths pushed so far (and, apart, their neighbours)
        out = []
        for p in placed:
            path = p.exp.path
            if near & set(path[1:] if apart else path):
                detour = self.planner.detour(p.exp, near)
                if detour is None:
                    self._retract(p)
                    continue
                p = replace(p, exp=replace(p.exp, path=detour))
                path = detour
            near |= self.planner.beside([path]) if apart else set(path)
            out.append(p)
        return out

    def _retract(self, p: _Placed) -> None:
        """An accepted drive whose push cannot run this step: back to the slot it left."""
        driver_slot = p.exp.path[-1]
        del self.robot_at[p.slot]
        del self.slot_pos[p.slot]
        self.slot_of[p.driver] = driver_slot
        self.planner.retract(p.slot, p.exp.item)
        self.retracted += 1
        self.moving = {p.driver}
        t0 = time.perf_counter()
        self._go_back(p.driver, driver_slot, p.from_base, p.path)
        self.timers.physics += time.perf_counter() - t0
        self.moving = set()

    def _try(self, exp: Expansion) -> _Placed | None:
        """The test drive of one expansion; on acceptance the driver holds a new slot."""
        path = exp.path
        driver_slot = path[-1]
        from_base = driver_slot in self.bases
        where = self.slot_pos
        heading = {s: self.world.angle(self.robot_at[s]) for s in set(exp.keep) | {driver_slot}}
        driver = self._spawn(self.bases[driver_slot]) if from_base else self.robot_at[driver_slot]
        if self._tracing is not None:
            self._tracing.own(driver, path[0])
        goal = self.controller.goal(exp.drive, where, heading)
        r_p = self.scn.coverage.placement_noise
        if r_p > 0.0:  # footnote 6: newPlace = targetPlace + N(0, r_p^2 I), the controller misses
            dx, dy = self.place_rng.normal(0.0, r_p, 2)
            goal = (goal[0] + float(dx), goal[1] + float(dy))
        keep = [where[k] for k in exp.keep]
        start = self.world.position(driver)
        self.moving = {driver}
        t0 = time.perf_counter()
        release = self.bases.get(driver_slot)
        if exp.follow:  # a second chance: slide along and follow the walls it meets
            res = self.controller.wall_drive(
                driver, goal, keep, release=release, hand=exp.follow, inert=self.dead.keys()
            )
        else:
            res = self.controller.test_drive(
                driver, goal, keep, release=release, keep_all=self.planner.rules == "thesis"
            )
        status = res.status
        if status == "robot" and res.touched and all(t in self.dead for t in res.touched):
            status = "inert"  # the body it touched answers no message: a dead robot (8.1.4)
        # 7.4 asks whether there is "enough space for a new robot" after an impact; the thesis
        # decides it with its metric impact model, we with the body having moved two diameters
        # and (for robots tiny against r_v) at least _MIN_ROOM r_v: a place a step away from the
        # old one adds nothing to the network.
        outcome = Outcome(
            status,
            res.travelled >= max(4.0 * self.scn.robot.radius, _MIN_ROOM * self.scn.robot.visibility),
            tuple(s * 2 * math.pi / self.world.touch_sensors for s in res.wall_sensors),
            res.stalled,
            self._seen(driver, None if from_base else driver_slot) if exp.follow else (),
            *(
                self._stop_view(driver, goal, start)
                if status == "wall" and not exp.follow and self.planner.screen
                else ((), None, None)
            ),
        )
        # A drive stopped by a dead body stays where it stopped, under both rule sets: the dead
        # robot stood where a robot was needed, and its replacement takes the place beside it.
        accepted = outcome.room if status == "inert" else self.planner.accepts(outcome, exp)
        if not accepted:
            self.planner.reject(exp.item, outcome)
            self.rejected += 1
            if self._go_back(driver, driver_slot, from_base, res.path, stay=bool(exp.follow)):
                self.timers.physics += time.perf_counter() - t0
                self.moving = set()
                return None
            # a wall follower that cannot find its way back but still sees the network stays
            # where it is, as a new slot, and the push refills the slot it left
        else:
            self.planner.close(exp.item)
        self.timers.physics += time.perf_counter() - t0
        new_slot = self.planner.new_slot()
        self.planner.made_by[new_slot] = exp.item
        self._assign(new_slot, driver)
        return _Placed(exp, new_slot, driver, outcome, from_base, res.path)

    def _settle(self, placed: list[_Placed]) -> None:
        """Push along every accepted expansion's path at once, then perceive what changed."""
        t0 = time.perf_counter()
        changed = [p.slot for p in placed]
        paths = [p.exp.path for p in placed if not p.from_base]
        if paths:
            changed += self._push_paths(paths)
        self.timers.physics += time.perf_counter() - t0
        self.moving = set()
        self.just_placed = placed[-1].driver
        self._observe(changed)
        for p in placed:
            if len(p.path) > 2 and p.slot not in self.planner.hop and p.slot in self.robot_at:
                self._reconnect(p)
        self._track(changed)
        for p in placed:
            if p.outcome.wall_touches and self.planner.rules == "thesis":
                self.planner.record_walls(p.slot, p.outcome.wall_touches)

    def _reconnect(self, p: _Placed) -> None:
        """A wall follower placed where its last link was to the slot it left sees nobody if the
        push could not refill that slot where it was (the mover went round a corner and got
        stuck): it drives back along its way (odometry) until it sees a robot of the network
        again, and its slot is where it stops."""
        rid, hop = p.driver, self.planner.hop
        self.moving = {rid}
        for q in reversed(p.path[:-1]):
            if any(self.slot_of.get(o) in hop for o in self.camera.neighbours(rid)):
                break
            self.controller.move_all({rid: q})
        self.moving = set()
        self.slot_pos[p.slot] = self.world.position(rid)
        self._observe([p.slot])

    def _alive_positions(self) -> np.ndarray:
        return np.array([self.world.position(r) for r in self.robot_at.values()]).reshape(-1, 2)

    def _retrack(self) -> None:
        """The caption's coverage afresh (a robot left or moved: the tracker only adds)."""
        if self._live is not None:
            self._live = metrics.CoverageTracker(self.scn, self.scn.robot.visibility / 8)
            self._track(list(self.robot_at))

    def _stop_view(
        self, rid: int, goal: tuple[float, float], start: tuple[float, float]
    ) -> tuple[tuple[tuple[int, float], ...], float, float]:
        """What a driver a wall stopped knows where it stands, in its own frame: (slot, bearing)
        of each robot of the network its camera sees, and the bearings of its goal and of the
        place it started from (odometry of the drive: the controller's record of where it went)."""
        per = self.camera.perceive(rid)
        view = tuple(sorted((self.slot_of[o], b) for o, b in per.bearings.items() if o in self.slot_of))
        (x, y), heading = self.world.position(rid), self.world.angle(rid)
        goal_b = wrap_angle(math.atan2(goal[1] - y, goal[0] - x) - heading)
        home_b = wrap_angle(math.atan2(start[1] - y, start[0] - x) - heading)
        return view, goal_b, home_b

    def _seen(self, rid: int, left: int | None = None) -> tuple[int, ...]:
        """Slots whose robots rid sees (its camera, at the end of a drive), and the slot `left`
        that rid left if it sees that place (the push refills it)."""
        out = [self.slot_of[o] for o in self.camera.neighbours(rid) if o in self.slot_of and o != rid]
        if left is not None and left not in out:
            p, q = self.world.position(rid), self.slot_pos[left]
            if math.dist(p, q) < self.scn.robot.visibility and self.world.line_of_sight(p, q):
                out.append(left)
        return tuple(out)

    def _go_back(
        self,
        driver: int,
        slot: int,
        from_base: bool,
        path: tuple[tuple[float, float], ...] = (),
        stay: bool = False,
    ) -> bool:
        """The rejected driver returns to its slot (or into its base station); False when it
        could not and stays where it is (`stay`, and it sees a robot of the network)."""
        if from_base:  # it goes back into its base station (the base robot stands there)
            self.world.remove_robot(driver)
            self.deployed -= 1
            return True
        if len(path) > 2:  # it went along walls: back the way it came
            self.controller.retrace(driver, path)
        if not self.controller.move_all({driver: self.slot_pos[slot]}, avoid=bool(self.dead))[driver]:
            if stay and self._seen(driver, slot):
                return False
            self._assign(slot, driver)  # blocked on the way back: the slot is where it stopped
            self._observe([slot])
        return True

    def _push(self, path: tuple[int, ...]) -> list[int]:
        return self._push_paths([path])

    def _push_paths(self, paths: list[tuple[int, ...]]) -> list[int]:
        """Every robot on each path moves one slot forward and a new robot leaves each path's base
        (8.1.4); the paths (one per base station) move in the same physics steps.

        Each mover drives to where the robot ahead stood and, as the visual-homing controller
        converges to the bearings its predecessor saw (7.2.2), takes its heading too; so only
        movers that did not arrive need a new look. Pushes go round dead bodies.
        """
        movers: list[int] = []
        dest: list[int] = []
        release: dict[int, tuple[float, float]] = {}
        for path in paths:
            newcomer = self._spawn(self.bases[path[0]])
            release[newcomer] = self.bases[path[0]]
            movers += [newcomer] + [self.robot_at[s] for s in path[1:-1]]
            if self._tracing is not None:
                for r in movers[len(movers) - len(path) + 1 :]:
                    self._tracing.own(r, path[0])
            dest += list(path[1:])
        targets = {r: self.slot_pos[d] for r, d in zip(movers, dest, strict=True)}
        headings = {r: self.world.angle(self.robot_at[d]) for r, d in zip(movers, dest, strict=True)}
        self.moving = set(movers)
        arrived = self.controller.move_all(targets, release=release, avoid=bool(self.dead))
        if self.planner.second_chances:  # (swarmphys) a mover a wall corner holds goes round it
            arrived |= {r: self.controller.drive_round(r, targets[r]) for r, ok in arrived.items() if not ok}
        stale = []
        for r, d in zip(movers, dest, strict=True):
            self.robot_at[d], self.slot_of[r] = r, d
            if arrived[r]:  # within tolerance of the slot; the slot itself does not drift
                self.world.set_angle(r, headings[r])
            else:
                self.slot_pos[d] = self.world.position(r)
                stale.append(d)
        return stale

    # -- robots that leave: redundant ones (8.1.3) and failures (8.1.4) --------------------------
    def remove_redundant(self, final: bool = False) -> bool:
        """Algorithm 1's removeUseless: with probability p_rim (always in the final clean-up) one
        useless robot leaves: it must open no hole, judged first on the bearings the network has
        and then on fresh perceptions of its neighbours without it; it then drives back along the
        network to its base station and leaves there. True if a robot left."""
        t0 = time.perf_counter()
        cands = self.redundancy.candidates(self.planner.b, self.planner.bases)
        self.timers.planner += time.perf_counter() - t0
        if not cands or (not final and self.rim_rng.random() >= self.scn.coverage.p_rim):
            return False
        order = self.rim_rng.permutation(len(cands))
        if not final:  # a cycle tries a few, so a crowd of candidates that may not go costs little
            order = order[:_REMOVAL_TRIES]
        return any(self._remove(int(cands[k])) for k in order)

    def _remove(self, q: int) -> bool:
        b, tol = self.planner.b, self.planner.tol
        if q not in self.planner.hop:
            return False  # cut off from every base station: it has no way home
        near = sorted(b[q])
        self.planner.computing.update([q, *near])
        if opens_hole(b, Without(b, q), near, tol):
            self.redundancy.reject(q)
            return False
        rid = self.robot_at[q]
        del self.slot_of[rid]  # its neighbours look again, without it (the re-check)
        t0 = time.perf_counter()
        fresh = {s: self._view(s) for s in near}
        self.timers.sensing += time.perf_counter() - t0
        if opens_hole(b, Without(b, q, fresh), near, tol):
            self.slot_of[rid] = q  # it stays
            self.redundancy.reject(q)
            return False
        route = [self.slot_pos[s] for s in reversed(self.planner.path_to(q)[:-1])]  # ends at the base
        del self.robot_at[q]
        del self.slot_pos[q]
        self.redundancy.forget(q)
        self.planner.drop_slot(q)
        self.planner.observe(fresh)
        self.redundancy.touch(self.planner.b, near)
        self.removed += 1
        self._retrack()
        self._drive_home(rid, route)
        return True

    def _drive_home(self, rid: int, route: list[tuple[float, float]]) -> None:
        """A removed robot drives back along the network and enters its base station."""
        t0 = time.perf_counter()
        self.moving = {rid}
        self._say(f"redundant robot {rid} drives home")
        self.world.set_passes_bases(rid, True)
        try:
            if not self.controller.drive_route(rid, route, near=0.25 * self.scn.robot.visibility):
                self.return_failures += 1  # wedged on the way: it is taken out where it stopped
        finally:  # (a run stopped on the way still counts it removed)
            self.world.remove_robot(rid)
        self.moving = set()
        self._say("")
        self.timers.physics += time.perf_counter() - t0

    def maybe_fail(self) -> None:
        """With probability p_failure a random alive robot (not a base station) fails (8.1.4).

        Drawn once per deployment step that placed a robot: the thesis's iteration deploys a
        robot, while our cycles also count rejected test drives, which take a fraction of the
        time; drawn per cycle, p_failure = 1/3 would kill robots faster than they are placed."""
        p = self.scn.coverage.p_failure
        if p <= 0.0 or self.fail_rng.random() >= p:
            return
        slots = sorted(s for s in self.robot_at if s not in self.bases)
        if slots:
            self.fail(slots[int(self.fail_rng.integers(len(slots)))])

    def fail(self, slot: int) -> int:
        """The robot in `slot` stops for good: its body stays as an inert STATIC obstacle, it
        answers no message, and its neighbours drop their links to it. Returns its id."""
        rid = self.robot_at.pop(slot)
        del self.slot_of[rid]
        del self.slot_pos[slot]
        self.dead[rid] = self.world.position(rid)
        self._say(f"robot {rid} failed")
        near = sorted(self.planner.b[slot])
        self.redundancy.forget(slot)
        self.planner.drop_slot(slot, reopen=True)
        self.redundancy.touch(self.planner.b, near)
        self._retrack()
        return rid

    # -- relaxing the junction of two networks (9.4) -----------------------------------------------
    def relax_junction(self, sweeps: int = 3) -> None:
        """Where networks from different base stations meet, a few local moves toward the
        hexagonal lattice (relax.py, bearings only); a move that would open a hole or does not
        make its robot's neighbour distances more even is undone. The junction's hexagonality
        (share of its interior Voronoi cells with six sides) is measured before and after."""
        if len(self.bases) < 2 or not self.scn.coverage.relax_junction:
            return
        band = self._junction_band()
        if not band:
            return
        before = self._band_hexagonality(band)
        self._say("relaxing the junction")
        moves = 0
        for _ in range(sweeps):
            moves += sum(self._relax(s) for s in band if s in self.robot_at)
        self.junction = {
            "junction_robots": len(band),
            "junction_hexagonality_before": before,
            "junction_hexagonality_after": self._band_hexagonality(band),
            "junction_moves": moves,
        }
        self._retrack()
        self._say("")

    def _junction_band(self) -> list[int]:
        """Slots (not bases) with a neighbour reached from another base, and their neighbours."""
        b = self.planner.b
        root = {s: self.planner.root(s) for s in b if s in self.planner.hop}
        edge = {s for s in root if any(root.get(n, root[s]) != root[s] for n in b[s])}
        band = edge | {n for s in edge for n in b[s]}
        return sorted(s for s in band if s not in self.bases and s in self.robot_at)

    def _band_hexagonality(self, band: list[int]) -> float | None:
        from swarmphys.analysis.voronoi import hexagonality, voronoi_cells

        slots = sorted(self.robot_at)
        cells = voronoi_cells(self.scn, [self.slot_pos[s] for s in slots])
        where = {s: k for k, s in enumerate(slots)}
        h = hexagonality([cells[where[s]] for s in band])
        return None if h is None else round(h, 4)

    def _relax(self, s: int) -> bool:
        b, tol = self.planner.b, self.planner.tol
        move = relax_move(b, s)
        was = spread(b, s)
        if move is None or was is None:
            return False
        rid = self.robot_at[s]
        p = self.slot_pos[s]
        # the controller realises the bearing-defined goal (7.2.2): along move.bearing by
        # move.length times the distance to move.ref
        a = self.world.angle(rid) + move.bearing
        d = move.length * math.dist(p, self.slot_pos[move.ref])
        self.moving = {rid}
        self.controller.move_all({rid: (p[0] + d * math.cos(a), p[1] + d * math.sin(a))}, avoid=True)
        self.slot_pos[s] = self.world.position(rid)
        fresh = {s: self._view(s)}
        for n in set(b[s]) | set(fresh[s]):
            fresh[n] = self._view(n)
        after = Without(b, None, fresh)
        better = spread(after, s)
        if better is not None and better < was and not opens_hole(b, after, fresh, tol):
            self.planner.observe(fresh)
            self.redundancy.touch(self.planner.b, fresh)
            self.moving = set()
            return True
        self.controller.move_all({rid: p}, avoid=True)  # undo: back to its place
        self.slot_pos[s] = self.world.position(rid)
        if math.dist(self.slot_pos[s], p) > self.controller.tolerance:
            self._observe([s])
        self.moving = set()
        return False

    # -- results ------------------------------------------------------------------------------------
    def snapshot(self, caption: str = "") -> Snapshot:
        ids = np.array(sorted(self.world.robot_ids()), dtype=int)
        index = {int(r): k for k, r in enumerate(ids)}
        pos = np.array([self.world.position(int(r)) for r in ids], dtype=float).reshape(-1, 2)
        ang = np.array([self.world.angle(int(r)) for r in ids], dtype=float)
        kinds = self.planner.edge_kinds()
        edges, ek = [], []
        for (a, c), kind in kinds.items():
            ra, rc = self.robot_at.get(a), self.robot_at.get(c)
            if ra in index and rc in index:
                edges.append((index[ra], index[rc]))
                ek.append(kind)
        return Snapshot(
            time=self.world.time,
            step=self.world.steps,
            cycle=self.planner.cycle,
            ids=ids,
            positions=pos,
            angles=ang,
            alive=np.array([int(r) not in self.dead for r in ids], bool),
            base=np.array([int(r) in self.base_robots for r in ids], bool),
            moving=np.array([int(r) in self.moving for r in ids], bool),
            edges=np.array(edges, dtype=int).reshape(-1, 2),
            edge_kinds=np.array(ek, dtype=int),
            just_placed=self.just_placed,
            radius=self.scn.robot.radius,
            visibility=self.scn.robot.visibility,
            coverage=self._coverage_now,
            caption=caption or (self.note if self.planner.cycle - self._note_cycle <= 1 else ""),
            computing=len(self.planner.computing),
        )

    def recall_in_flight(self) -> None:
        """Take robots that hold no slot yet (a test drive or a newcomer cut short) out of the
        world, so a run stopped mid-cycle ends with the network as it stands."""
        for rid in sorted(set(self.world.robot_ids()) - self.slot_of.keys()):
            self.world.remove_robot(rid)
            self.deployed -= 1
        self.moving = set()

    def round_figures(self) -> dict[str, Any]:
        """Several base stations only: steps that deployed from two or more of them, accepted
        drives retracted because their push could not run, and (with `footprints`) the
        smallest gaps (centre distance - 2R), ground truth, between two test drives of one
        step (whole footprints) and between the robots of two pushes (at one instant)."""
        if len(self.bases) < 2:
            return {}
        out: dict[str, Any] = {"shared_steps": self.shared_steps, "retracted": self.retracted}
        if self.footprints is not None:
            out.update(self.footprints.figures())
        return out

    def placed_robots(self) -> list[int]:
        return sorted(self.robot_at.values())

    def run(
        self, progress: Callable[[int, int], None] | None = None, max_cycles: int | None = None
    ) -> tuple[bool, str]:
        """Algorithm 1's loop until the fence is empty or robots or cycles run out: remove a
        useless robot first, check the whole graph every full_check_every cycles, deploy (one
        expansion per base station), let a robot fail. Returns (complete, why not)."""
        cov = self.scn.coverage
        planner = self.planner
        cycle_cap = max_cycles or 20 * cov.max_robots + 100
        while True:
            self.remove_redundant()
            t0 = time.perf_counter()
            if planner.cycle and planner.cycle % cov.full_check_every == 0:
                checks = planner.full_checks
                planner.full_check()
                if planner.full_checks > checks:
                    self._say("whole-graph check")
            exps = planner.next_round(cov.parallel_bases)
            if not exps and planner.full_check():  # the fence must be empty in the whole graph
                exps = planner.next_round(cov.parallel_bases)
            self.timers.planner += time.perf_counter() - t0
            if not exps:
                stranded = planner.stranded()
                if stranded:
                    return False, f"network split: {stranded} open fence items no base station can reach"
                return True, ""
            if self.deployed - len(self.bases) >= cov.max_robots:
                return False, f"max_robots ({cov.max_robots}) reached with the fence still open"
            if planner.cycle > cycle_cap:
                return False, f"cycle limit ({cycle_cap}) reached"
            if self.round(exps):
                self.placement_rounds += 1
                self.maybe_fail()
            self.computing_log.append(len(planner.computing))
            planner.computing.clear()
            if progress is not None:
                progress(len(self.robot_at), planner.open_items())


def run_coverage(
    scn: Scenario,
    *,
    incremental: bool = True,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    every: int = 4,
    progress: Callable[[int, int], None] | None = None,
    max_cycles: int | None = None,
    dispatch: bool = True,
    footprints: bool = False,
) -> CoverageResult:
    """Run coverage on a validated scenario until the fence is empty or robots/time run out;
    then, when the scenario has events and `dispatch` is set, the dispatch phase (Algorithm 5).
    `footprints` measures how close the expansions of the steps of several base stations came
    (`drive_gap_min`, `push_gap_min`; slower)."""
    t_start = time.perf_counter()
    sim = Simulation(
        scn,
        incremental=incremental,
        on_snapshot=on_snapshot,
        every=every,
        live_coverage=on_snapshot is not None,
        footprints=footprints,
    )
    try:
        complete, reason = sim.run(progress, max_cycles)
        # Algorithm 1's last loop: the rest of the useless robots, one at a time, each re-checked
        # (p_rim = 0 switches removal off altogether, this loop included)
        while scn.coverage.p_rim > 0.0 and sim.remove_redundant(final=True):
            pass
        if complete:
            sim.relax_junction()
    except StopRequested:  # the live window's q: end here, outputs written as for any end
        sim.recall_in_flight()
        complete, reason = False, STOPPED
    wall = time.perf_counter() - t_start
    result = _result(sim, complete, reason, wall)
    if dispatch and scn.events:
        from swarmphys.phases.dispatch import Dispatcher

        phase = Dispatcher(sim, result.edges, on_snapshot=on_snapshot, every=every)
        try:
            part = phase.run(scn.events)
        except StopRequested:  # q in the live window: the events handled so far, and why no more
            part = {"events": phase.entries, "stopped": STOPPED}
        result = replace(result, dispatch=part, last=phase.final_snapshot())
    return result


def _linked_to_a_base(g: nx.Graph[int], bases: set[int]) -> bool:
    """Every robot can reach a base station through links: no piece of the network is split off
    (with several base stations, their networks may merge or stay apart)."""
    return g.number_of_nodes() > 0 and all(not bases.isdisjoint(c) for c in nx.connected_components(g))


def _result(sim: Simulation, complete: bool, reason: str, wall: float) -> CoverageResult:
    scn = sim.scn
    ids = sim.placed_robots()
    robots = tuple(Robot(r, *sim.world.position(r), r in sim.base_robots) for r in ids)
    dead = tuple(Robot(r, *p, False, alive=False) for r, p in sorted(sim.dead.items()))
    pos = np.array([(r.x, r.y) for r in robots], dtype=float).reshape(-1, 2)
    bodies = np.vstack([pos, np.array([(r.x, r.y) for r in dead]).reshape(-1, 2)])
    g: nx.Graph[int] = nx.Graph()
    g.add_nodes_from(ids)
    for r in ids:
        g.add_edges_from((r, o) for o in sim.camera.neighbours(r) if o > r and o in g)
    bounds = metrics.bounds(scn)
    # only alive robots see, and only they make the Rips complex
    alive = [r for r in robots if r.alive]
    alive_ids = {r.id for r in alive}
    alive_pos = np.array([(r.x, r.y) for r in alive], dtype=float).reshape(-1, 2)
    final = analyse(
        scn,
        alive_pos,
        [r.id for r in alive],
        [(a, b) for a, b in g.edges() if a in alive_ids and b in alive_ids],
    )
    cov = final.coverage
    sim._coverage_now = cov
    m: dict[str, Any] = {
        "complete": complete,
        "robots": len(robots),
        "deployed": sim.deployed,
        "removed": sim.removed,
        "failed": len(sim.dead),
        "steps": sim.planner.cycle,
        "coverage_fraction": round(cov, 6),
        "bound_n_mc": bounds["bound_n_mc"],
        "wall_time_s": round(wall, 3),
        "incomplete_reason": reason,
        "rules": scn.coverage.rules,
        "bound_area": bounds["bound_area"],
        "bound_n_m": bounds["bound_n_m"],
        "ratio": round(len(robots) / bounds["bound_area"], 4),
        "free_area": round(bounds["free_area"], 4),
        "physics_steps": sim.world.steps,
        "drives_rejected": sim.rejected,
        "second_chances_screened": sim.planner.screened,
        "connected": _linked_to_a_base(g, sim.base_robots),
        "min_pair_gap": round(float(metrics.min_pair_gap(bodies, scn.robot.radius)), 6),
        "min_wall_clearance": round(float(metrics.min_wall_clearance(scn, bodies)), 6),
        "planner_time_s": round(sim.timers.planner, 4),
        "sensing_time_s": round(sim.timers.sensing, 4),
        "physics_time_s": round(sim.timers.physics, 4),
        "hop_recomputes": sim.planner.full_recomputes,
        "placement_rounds": sim.placement_rounds,
        **sim.round_figures(),
        "full_checks": sim.planner.full_checks,
        "return_failures": sim.return_failures,
        "computing_mean": round(float(np.mean(sim.computing_log)), 3) if sim.computing_log else 0.0,
        "computing_max": max(sim.computing_log, default=0),
        "computing_per_cycle": list(sim.computing_log),
        **sim.junction,
        **final.metrics(),
    }
    caption = "complete" if complete else f"incomplete: {reason}"
    shot = replace(sim.snapshot(caption), unreached=tuple(r.rings for r in final.unreached))
    return CoverageResult(scn, robots + dead, tuple(sorted(g.edges())), m, scn.coverage.seed, shot)
