"""The coverage phase: Algorithm 1 on the physics, scenario in, final network and figures out.

This is where truth and algorithm meet: the episode's world and camera produce perceptions,
the planner answers with bearing-defined drives, the controller moves bodies. A run is a pure
function of scenario, overrides and seed.

Beside the expansion itself (`deployment`) the loop removes redundant robots (`removal`,
8.1.3; each drives home), lets robots fail (`failures`, 8.1.4; their bodies stay), runs the
periodic whole-graph check, deploys from every base station in the same step (8.1.5) and relaxes
the junction where their networks met (`junction`, 9.4).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import networkx as nx
import numpy as np

from swarmphys.algorithms.coverage import CoveragePlanner
from swarmphys.algorithms.followed import FOLLOWED_TOL
from swarmphys.algorithms.redundancy import RedundancyTracker
from swarmphys.analysis import metrics
from swarmphys.analysis.assess import analyse
from swarmphys.analysis.footprints import Footprints
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import GIVE_UP, Controller
from swarmphys.control.homing import Homing
from swarmphys.phases.budget import budget_for
from swarmphys.phases.deployment import MIN_ROOM, Deployment
from swarmphys.phases.episode import Episode, Hooks, Stream, stream
from swarmphys.phases.failures import Failures
from swarmphys.phases.homing_moves import HomingMoves
from swarmphys.phases.junction import Junction
from swarmphys.phases.live import LiveCoverage
from swarmphys.phases.perception import Perception, Timers
from swarmphys.phases.removal import Removal
from swarmphys.phases.results import STOPPED, CoverageResult, Robot
from swarmphys.scenario.spec import Scenario
from swarmphys.snapshot import Snapshot, StopRequested
from swarmphys.world.sensing import Odometry

__all__ = ["CoveragePhase", "angle_tolerance", "assess", "cover"]

# A run stops once its fence holds more than GROWTH_PER_SLOT open items per robot while it holds
# more robots than GROWTH_FROM_BOUND times the area bound (and at least GROWTH_MIN_SLOTS): the
# fence grows faster than robots fill it, and would grow without bound. A sound run's fence is
# wide only early on (a peer map opens 3.3 items per robot at 20 robots) and narrows as robots
# reach the bound; every bundled floor ends within 2.3 x its bound.
GROWTH_PER_SLOT = 3.0
GROWTH_FROM_BOUND = 1.5
GROWTH_MIN_SLOTS = 20
# A drive's physics steps do not grow as R shrinks: a body moves at least r_v / 60 per step
# (below every shipped floor's 0.8 R, so their runs are unchanged).
_MIN_TRAVEL = 1.0 / 60.0


def angle_tolerance(bearing_noise: float) -> float:
    """Angles within this of 0 or pi are degenerate: 3 standard deviations of the difference of
    two noisy bearings (an angle a robot measures), or 1e-9 rad with exact bearings."""
    return max(1e-9, 3.0 * math.sqrt(2.0) * bearing_noise)


def _planner(scn: Scenario, disc: DiscRobot, incremental: bool, tol: float) -> CoveragePlanner:
    """The coverage planner the scenario's [coverage] table asks for."""
    cov = scn.coverage
    return CoveragePlanner(
        cov.rules,
        cov.directions,
        cov.seed,
        incremental,
        angle_tol=tol,
        frontier_only=cov.frontier_only,
        protocol=cov.source_protocol,
        # a robot that moves farther than its own size in a physics step cannot follow a wall
        # on its touch ring: it gets no wall-following drives (tiny robots, see DiscRobot.fast)
        second_chances=cov.second_chances and not disc.fast,
        screen=cov.screen_second_chances,
        second_chances_at_once=cov.second_chances_at_once,
        followed=(
            (GIVE_UP * scn.robot.visibility, FOLLOWED_TOL * scn.robot.radius)
            if cov.skip_followed_walls
            else None
        ),
    )


class CoveragePhase:
    """The coverage loop's parts on one episode: planner, controller, deployment, removal,
    failures and junction relaxation, and the loop's own counters."""

    def __init__(
        self,
        scn: Scenario,
        *,
        incremental: bool = True,
        on_snapshot: Callable[[Snapshot], None] | None = None,
        every: int = 4,
        live_coverage: bool = False,
        footprints: bool = False,
        hooks: Hooks | None = None,
    ) -> None:
        cov = scn.coverage
        self.scn = scn
        disc = DiscRobot(scn.robot.radius, min_travel=_MIN_TRAVEL * scn.robot.visibility)
        tol = angle_tolerance(cov.bearing_noise)
        self.planner = _planner(scn, disc, incremental, tol)
        self.episode = ep = Episode(
            scn, disc, self.planner, on_snapshot=on_snapshot, every=every, hooks=hooks
        )
        self.redundancy = RedundancyTracker(tol)
        self.timers = Timers()
        self.computing_log: list[int] = []  # robots that took part in the computation, per cycle
        self.cycle_log: list[tuple[int, int]] = []  # (physics steps at its end, robots placed), per cycle
        self.placement_rounds = 0  # deployment steps that placed at least one robot
        self.first_drives = 0  # test drives of items' first tries (and of tries from the other end)
        self.second_chance_drives = 0  # wall-following drives of second chances
        self.second_chance_steps = 0  # deployment steps of second chances only
        self.live = LiveCoverage(ep, live_coverage)
        self.controller = Controller(ep.world, disc, scn.robot.visibility, hook=self._after_step)
        homing = None
        if cov.motion == "homing":  # 7.2.2 closed: drives steered by the camera and odometry
            odometry = Odometry(ep.world, cov.odometry_drift, stream(cov.seed, Stream.ODOMETRY))
            homing = HomingMoves(ep, Homing(ep.world, disc, ep.camera, odometry, hook=self._after_step))
        self.perception = Perception(ep, self.planner, self.redundancy, self.timers, homing is not None)
        # ground truth of the steps of several base stations, on request (it costs about a
        # quarter of the run's time)
        prints = (
            Footprints(ep.world.position, scn.robot.radius)
            if footprints and len(scn.base_stations) > 1
            else None
        )
        self.deployment = Deployment(
            ep,
            self.planner,
            self.controller,
            self.perception,
            self.live,
            self.timers,
            stream(cov.seed, Stream.PLACEMENT),
            prints,
            homing,
        )
        rim_rng = stream(cov.seed, Stream.REMOVAL)
        self.removal = Removal(
            ep, self.planner, self.redundancy, self.controller, self.live, self.timers, rim_rng
        )
        self.failures = Failures(
            ep, self.planner, self.redundancy, self.live, stream(cov.seed, Stream.FAILURE)
        )
        self.junction = Junction(
            ep, self.planner, self.redundancy, self.controller, self.perception, self.live
        )
        for p in scn.base_stations:
            ep.add_base(self.planner.new_slot(base=True), p)
        self.perception.observe(list(ep.bases))
        self.live.track(list(ep.bases))

    def _after_step(self) -> None:
        self.deployment.sample()
        self.episode.after_step()

    def run(
        self,
        progress: Callable[[int, int], None] | None = None,
        max_cycles: int | None = None,
        started: float | None = None,
    ) -> tuple[bool, str]:
        """Algorithm 1's loop until the fence is empty or the budget runs out: remove a useless
        robot first, check the whole graph every full_check_every cycles, deploy (one expansion
        per base station), let a robot fail. Returns (complete, why not)."""
        cov = self.scn.coverage
        planner, ep = self.planner, self.episode
        bound = float(metrics.bounds(self.scn)["bound_area"])
        budget = budget_for(cov, bound, max_cycles)
        growth_from = max(GROWTH_MIN_SLOTS, GROWTH_FROM_BOUND * bound)
        t_start = time.perf_counter() if started is None else started
        stalled, closed = 0, len(planner.closed)
        rejoins: dict[int, int] = {}  # slot -> attempts to rejoin the network (`Deployment.rejoin`)
        while True:
            self.removal.remove_redundant()
            exps = self._next_round()
            if not exps:
                ended = self._fence_empty(rejoins)
                if ended is None:  # a cut-off piece drove back into sight: deploy on
                    continue
                return ended
            why = budget.exceeded(
                ep.deployed - len(ep.bases), planner.cycle, stalled, time.perf_counter() - t_start
            )
            if why is not None:
                return False, why
            self._count(exps)
            placed = self.deployment.round(exps)
            if placed:
                self.placement_rounds += 1
                self.failures.maybe_fail()
            self.cycle_log.append((ep.world.steps, placed))
            stalled = 0 if placed or len(planner.closed) > closed else stalled + 1
            closed = len(planner.closed)
            self.computing_log.append(len(planner.computing))
            planner.computing.clear()
            slots, fence = len(ep.robot_at), planner.open_items()
            if progress is not None:
                progress(slots, fence)
            if slots >= growth_from and fence > GROWTH_PER_SLOT * slots:
                return False, self._why_growing(slots, fence)

    def _count(self, exps: list) -> None:
        """A step's drives by kind: first tries, and second chances (`follow` set)."""
        chances = sum(1 for e in exps if e.follow)
        self.first_drives += len(exps) - chances
        self.second_chance_drives += chances
        self.second_chance_steps += chances == len(exps)

    def _next_round(self) -> list:
        """The next deployment step's expansions, after the periodic whole-graph check; none
        only when the fence is empty in the whole graph."""
        cov, planner = self.scn.coverage, self.planner
        t0 = time.perf_counter()
        if planner.cycle and planner.cycle % cov.full_check_every == 0:
            checks = planner.full_checks
            planner.full_check()
            if planner.full_checks > checks:
                self.episode.say("whole-graph check")
        exps = planner.next_round(cov.parallel_bases)
        if not exps and planner.full_check():  # the fence must be empty in the whole graph
            exps = planner.next_round(cov.parallel_bases)
        self.timers.planner += time.perf_counter() - t0
        return exps

    def _fence_empty(self, rejoins: dict[int, int]) -> tuple[bool, str] | None:
        """Nothing is left to try: complete, unless items are stranded (then None while a cut-off
        robot can still drive back into sight, `Deployment.rejoin`) or a base station stands
        alone. A robot with no neighbour has open sides all round (8.1.1's F0): when every drive
        from it was given up, the fence is not empty but nothing can fill it."""
        stranded = self.planner.stranded()
        if stranded and self.deployment.rejoin(rejoins):
            self.episode.say("a cut-off robot drives to rejoin the network")
            return None
        if stranded:
            return False, f"network split: {stranded} open fence items no base station can reach"
        lone = [s for s in sorted(self.episode.bases) if not self.planner.neighbours(s)]
        if lone:
            return False, self._why_alone(len(lone))
        return True, ""

    def _why_growing(self, slots: int, fence: int) -> str:
        """The fence outgrows the network: each robot placed opens more sides than it closes."""
        head = f"the fence grows without bound ({fence} open items for {slots} robots)"
        sigma = self.scn.coverage.bearing_noise
        if sigma <= 0.0:
            return head
        tol = angle_tolerance(sigma)
        return (
            f"{head}: bearing noise of {math.degrees(sigma):.1f} deg makes the fence test flicker "
            f"(angles within {math.degrees(tol):.0f} deg of a line count as degenerate, and each "
            "new reading re-decides covered sides), so robots are placed where robots already are"
        )

    def _why_alone(self, lone: int) -> str:
        """Why base stations were left without a neighbour, from how their drives ended."""
        r, rv = self.scn.robot.radius, self.scn.robot.visibility
        head = "a base station has" if lone == 1 else f"{lone} base stations have"
        why = self.deployment.rejections
        room = max(4.0 * r, MIN_ROOM * rv)
        if self.episode.dead:
            return (
                f"{head} no neighbour left: {len(self.episode.dead)} robots failed and their "
                "bodies block the way"
            )
        if why and all(not has_room for _, has_room in why):
            return (
                f"{head} no neighbour: no robot finds room beside it (a robot of radius {r:g} "
                f"needs {room:g} m of travel, its sight r_v is {rv:g})"
            )
        return f"{head} no neighbour: every drive from it was given up"

    def finish(self, complete: bool) -> None:
        """Algorithm 1's last loop: the rest of the useless robots, one at a time, each re-checked
        (p_rim = 0 switches removal off altogether, this loop included); then, on a complete
        run, the junction's relaxation."""
        while self.scn.coverage.p_rim > 0.0 and self.removal.remove_redundant(final=True):
            pass
        if complete:
            self.junction.relax()


def cover(
    scn: Scenario,
    *,
    incremental: bool = True,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    every: int = 4,
    progress: Callable[[int, int], None] | None = None,
    max_cycles: int | None = None,
    footprints: bool = False,
    hooks: Hooks | None = None,
) -> tuple[CoverageResult, Episode]:
    """The coverage phase on a validated scenario until the fence is empty or robots/time run
    out: its result and the episode it leaves (for the dispatch phase). `footprints` measures
    how close the expansions of the steps of several base stations came (`drive_gap_min`,
    `push_gap_min`; slower). `hooks` stop the run, log its touches, skip frames (`Hooks`)."""
    t_start = time.perf_counter()
    phase = CoveragePhase(
        scn,
        incremental=incremental,
        on_snapshot=on_snapshot,
        every=every,
        live_coverage=on_snapshot is not None,
        footprints=footprints,
        hooks=hooks,
    )
    stop_reason = None
    try:
        complete, reason = phase.run(progress, max_cycles, t_start)
        phase.finish(complete)
    except StopRequested as stop:  # the live window's q or Ctrl-C: outputs written as for any end
        phase.episode.recall_in_flight()
        complete, reason = False, str(stop) or STOPPED
        stop_reason = reason
    result = assess(phase, complete, reason, time.perf_counter() - t_start)
    return replace(result, stop_reason=stop_reason), phase.episode


def _linked_to_a_base(g: nx.Graph[int], bases: set[int]) -> bool:
    """Every robot can reach a base station through links: no piece of the network is split off
    (with several base stations, their networks may merge or stay apart)."""
    return g.number_of_nodes() > 0 and all(not bases.isdisjoint(c) for c in nx.connected_components(g))


def _links(ep: Episode, ids: list[int]) -> nx.Graph[int]:
    """The network as the cameras see it now (ground truth of who sees whom)."""
    g: nx.Graph[int] = nx.Graph()
    g.add_nodes_from(ids)
    for r in ids:
        g.add_edges_from((r, o) for o in ep.camera.neighbours(r) if o > r and o in g)
    return g


def assess(phase: CoveragePhase, complete: bool, reason: str, wall: float) -> CoverageResult:
    """The result of the coverage phase as it stands: the network, ground truth, and the state
    file's metrics; from now on the episode's frames show the final coverage fraction."""
    ep, scn = phase.episode, phase.scn
    ids = ep.placed_robots()
    robots = tuple(Robot(r, *ep.world.position(r), r in ep.base_robots) for r in ids)
    dead = tuple(Robot(r, *p, False, alive=False) for r, p in sorted(ep.dead.items()))
    pos = np.array([(r.x, r.y) for r in robots], dtype=float).reshape(-1, 2)
    bodies = np.vstack([pos, np.array([(r.x, r.y) for r in dead]).reshape(-1, 2)])
    g = _links(ep, ids)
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
    ep.show_coverage(final.coverage)
    m = _metrics(phase, complete, reason, wall, len(robots), final.coverage)
    m["connected"] = _linked_to_a_base(g, ep.base_robots)
    m["min_pair_gap"] = round(float(metrics.min_pair_gap(bodies, scn.robot.radius)), 6)
    m["min_wall_clearance"] = round(float(metrics.min_wall_clearance(scn, bodies)), 6)
    m.update(_tail(phase))
    m.update(final.metrics())
    caption = "complete" if complete else f"incomplete: {reason}"
    shot = replace(ep.snapshot(caption), unreached=tuple(r.rings for r in final.unreached))
    return CoverageResult(
        scn,
        robots + dead,
        tuple(sorted(g.edges())),
        m,
        scn.coverage.seed,
        shot,
        cycles=tuple(phase.cycle_log),
    )


def _metrics(
    phase: CoveragePhase, complete: bool, reason: str, wall: float, robots: int, cov: float
) -> dict[str, Any]:
    """The state file's metrics up to `connected` (which the caller adds next, keeping the order)."""
    ep, scn, planner = phase.episode, phase.scn, phase.planner
    bounds = metrics.bounds(scn)
    return {
        "complete": complete,
        "robots": robots,
        "deployed": ep.deployed,
        "removed": phase.removal.removed,
        "failed": len(ep.dead),
        "steps": planner.cycle,
        "coverage_fraction": round(cov, 6),
        "bound_n_mc": bounds["bound_n_mc"],
        "wall_time_s": round(wall, 3),
        "incomplete_reason": reason,
        "rules": scn.coverage.rules,
        "bound_area": bounds["bound_area"],
        "bound_n_m": bounds["bound_n_m"],
        "ratio": round(robots / bounds["bound_area"], 4),
        "free_area": round(bounds["free_area"], 4),
        "physics_steps": ep.world.steps,
        "drives_rejected": phase.deployment.rejected,
        "second_chances_screened": planner.screened,
        "second_chances_followed": 0 if planner.followed is None else planner.followed.skipped,
        "first_drives": phase.first_drives,
        "second_chance_drives": phase.second_chance_drives,
        "second_chance_steps": phase.second_chance_steps,
        "second_chances_deferred": planner.put_off,
    }


def _tail(phase: CoveragePhase) -> dict[str, Any]:
    """The state file's metrics after `min_wall_clearance`, in their order."""
    timers, log = phase.timers, phase.computing_log
    return {
        "planner_time_s": round(timers.planner, 4),
        "sensing_time_s": round(timers.sensing, 4),
        "physics_time_s": round(timers.physics, 4),
        "hop_recomputes": phase.planner.full_recomputes,
        "placement_rounds": phase.placement_rounds,
        **phase.deployment.figures(),
        "full_checks": phase.planner.full_checks,
        "return_failures": phase.removal.return_failures,
        "computing_mean": round(float(np.mean(log)), 3) if log else 0.0,
        "computing_max": max(log, default=0),
        "computing_per_cycle": list(log),
        **phase.junction.figures,
    }
