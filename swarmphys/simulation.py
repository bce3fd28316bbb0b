"""One coverage run: scenario in, metrics and final network out (Algorithm 1 on the physics).

This is the only place where truth and algorithm meet: the world and camera produce
perceptions, the planner answers with bearing-defined drives, the controller moves bodies.
A run is a pure function of scenario, overrides and seed.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import networkx as nx
import numpy as np

from . import metrics
from .algorithms.coverage import CoveragePlanner, Expansion, Outcome
from .bodies.disc import DiscRobot
from .controller import Controller
from .outcome import analyse
from .scenario import Scenario
from .sensing import Camera
from .snapshot import Snapshot, StopRequested
from .world import World

__all__ = ["STOPPED", "CoverageResult", "Robot", "Simulation", "run_coverage"]

STOPPED = "stopped by the user"  # incomplete_reason of a run a snapshot sink ended (StopRequested)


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
    ) -> None:
        cov = scn.coverage
        self.scn = scn
        self.rng = np.random.default_rng(cov.seed)
        self.disc = DiscRobot(scn.robot.radius)
        self.world = World(scn.walls(), scn.robot.radius, touch_sensors=cov.touch_sensors)
        self.camera = Camera(self.world, scn.robot.visibility)
        self.planner = CoveragePlanner(cov.rules, cov.directions, cov.seed, incremental)
        self.on_snapshot = on_snapshot
        self.every = max(1, int(every))
        # the caption's coverage so far, robot by robot (the final metric is computed afresh)
        self._live = metrics.CoverageTracker(scn, scn.robot.visibility / 8) if live_coverage else None
        self.controller = Controller(self.world, self.disc, scn.robot.visibility, hook=self._after_step)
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
        self.timers.sensing += t1 - t0
        self.timers.planner += time.perf_counter() - t1

    def _track(self, slots: list[int]) -> None:
        if self._live is not None:
            for s in slots:
                self._live.add(self.slot_pos[s])
            self._coverage_now = self._live.fraction

    def _after_step(self) -> None:
        if self.on_snapshot is not None and self.world.steps % self.every == 0:
            self.on_snapshot(self.snapshot())

    # -- one cycle --------------------------------------------------------------------------------
    def cycle(self, exp: Expansion) -> bool:
        """Test drive, then push along the path if the planner accepts; True if a slot was added."""
        path = exp.path
        driver_slot = path[-1]
        from_base = driver_slot in self.bases
        where = self.slot_pos
        heading = {s: self.world.angle(self.robot_at[s]) for s in set(exp.keep) | {driver_slot}}
        driver = self._spawn(self.bases[driver_slot]) if from_base else self.robot_at[driver_slot]
        goal = self.controller.goal(exp.drive, where, heading)
        keep = [where[k] for k in exp.keep]
        self.moving = {driver}
        t0 = time.perf_counter()
        res = self.controller.test_drive(
            driver, goal, keep, release=self.bases.get(driver_slot), keep_all=self.planner.rules == "thesis"
        )
        # 7.4 asks whether there is "enough space for a new robot" after an impact; the thesis
        # decides it with its metric impact model, we with the body having moved two diameters.
        outcome = Outcome(
            res.status,
            res.travelled >= 4.0 * self.scn.robot.radius,
            tuple(s * 2 * math.pi / self.world.touch_sensors for s in res.wall_sensors),
        )
        accepted = self.planner.accepts(outcome)
        if not accepted:
            self.planner.reject(exp.item, outcome)
            self.rejected += 1
            self._go_back(driver, driver_slot, from_base)
            self.timers.physics += time.perf_counter() - t0
            self.moving = set()
            return False
        self.planner.close(exp.item)
        new_slot = self.planner.new_slot()
        self._assign(new_slot, driver)
        changed = [new_slot]
        if not from_base:
            changed += self._push(path)
        self.timers.physics += time.perf_counter() - t0
        self.moving = set()
        self.just_placed = driver
        self._observe(changed)
        self._track(changed)
        if outcome.wall_touches and self.planner.rules == "thesis":
            self.planner.record_walls(new_slot, outcome.wall_touches)
        return True

    def _go_back(self, driver: int, slot: int, from_base: bool) -> None:
        if from_base:  # it goes back into its base station (the base robot stands there)
            self.world.remove_robot(driver)
            self.deployed -= 1
            return
        if not self.controller.move_all({driver: self.slot_pos[slot]})[driver]:
            self._assign(slot, driver)  # blocked on the way back: the slot is where it stopped
            self._observe([slot])

    def _push(self, path: tuple[int, ...]) -> list[int]:
        """Every robot on the path moves one slot forward; a new robot leaves the base (8.1.4).

        Each mover drives to where the robot ahead stood and, as the visual-homing controller
        converges to the bearings its predecessor saw (7.2.2), takes its heading too; so only
        movers that did not arrive need a new look.
        """
        base = path[0]
        newcomer = self._spawn(self.bases[base])
        movers = [newcomer] + [self.robot_at[s] for s in path[1:-1]]
        dest = list(path[1:])
        targets = {r: self.slot_pos[d] for r, d in zip(movers, dest, strict=True)}
        headings = {r: self.world.angle(self.robot_at[d]) for r, d in zip(movers, dest, strict=True)}
        self.moving = set(movers)
        arrived = self.controller.move_all(targets, release={newcomer: self.bases[base]})
        stale = []
        for r, d in zip(movers, dest, strict=True):
            self.robot_at[d], self.slot_of[r] = r, d
            if arrived[r]:  # within tolerance of the slot; the slot itself does not drift
                self.world.set_angle(r, headings[r])
            else:
                self.slot_pos[d] = self.world.position(r)
                stale.append(d)
        return stale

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
            alive=np.ones(len(ids), bool),
            base=np.array([int(r) in self.base_robots for r in ids], bool),
            moving=np.array([int(r) in self.moving for r in ids], bool),
            edges=np.array(edges, dtype=int).reshape(-1, 2),
            edge_kinds=np.array(ek, dtype=int),
            just_placed=self.just_placed,
            radius=self.scn.robot.radius,
            visibility=self.scn.robot.visibility,
            coverage=self._coverage_now,
            caption=caption,
        )

    def recall_in_flight(self) -> None:
        """Take robots that hold no slot yet (a test drive or a newcomer cut short) out of the
        world, so a run stopped mid-cycle ends with the network as it stands."""
        for rid in sorted(set(self.world.robot_ids()) - self.slot_of.keys()):
            self.world.remove_robot(rid)
            self.deployed -= 1
        self.moving = set()

    def placed_robots(self) -> list[int]:
        return sorted(self.robot_at.values())


def run_coverage(
    scn: Scenario,
    *,
    incremental: bool = True,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    every: int = 4,
    progress: Callable[[int, int], None] | None = None,
    max_cycles: int | None = None,
    dispatch: bool = True,
) -> CoverageResult:
    """Run coverage on a validated scenario until the fence is empty or robots/time run out;
    then, when the scenario has events and `dispatch` is set, the dispatch phase (Algorithm 5)."""
    t_start = time.perf_counter()
    sim = Simulation(
        scn,
        incremental=incremental,
        on_snapshot=on_snapshot,
        every=every,
        live_coverage=on_snapshot is not None,
    )
    max_robots = scn.coverage.max_robots
    cycle_cap = max_cycles or 20 * max_robots + 100
    reason, complete = "", False
    while True:
        t0 = time.perf_counter()
        exp = sim.planner.next_expansion()
        sim.timers.planner += time.perf_counter() - t0
        if exp is None:
            stranded = sim.planner.stranded()
            complete = stranded == 0
            if stranded:
                reason = f"network split: {stranded} open fence items no base station can reach"
            break
        if len(sim.robot_at) - len(sim.bases) >= max_robots:
            reason = f"max_robots ({max_robots}) reached with the fence still open"
            break
        if sim.planner.cycle > cycle_cap:
            reason = f"cycle limit ({cycle_cap}) reached"
            break
        try:
            sim.cycle(exp)
        except StopRequested:  # the live window's q: end here, outputs written as for any end
            sim.recall_in_flight()
            reason = STOPPED
            break
        if progress is not None:
            progress(len(sim.robot_at), sim.planner.open_items())
    wall = time.perf_counter() - t_start
    result = _result(sim, complete, reason, wall)
    if dispatch and scn.events:
        from .dispatch import Dispatcher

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
    pos = np.array([(r.x, r.y) for r in robots], dtype=float).reshape(-1, 2)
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
        "removed": 0,
        "failed": 0,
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
        "connected": _linked_to_a_base(g, sim.base_robots),
        "min_pair_gap": round(float(metrics.min_pair_gap(pos, scn.robot.radius)), 6),
        "min_wall_clearance": round(float(metrics.min_wall_clearance(scn, pos)), 6),
        "planner_time_s": round(sim.timers.planner, 4),
        "sensing_time_s": round(sim.timers.sensing, 4),
        "physics_time_s": round(sim.timers.physics, 4),
        "hop_recomputes": sim.planner.full_recomputes,
        **final.metrics(),
    }
    caption = "complete" if complete else f"incomplete: {reason}"
    shot = replace(sim.snapshot(caption), unreached=tuple(r.rings for r in final.unreached))
    return CoverageResult(scn, robots, tuple(sorted(g.edges())), m, scn.coverage.seed, shot)
