"""Robots cut off from the network find it again: a driver placed where the push could not
refill the slot it left in its sight, and, once nothing else is open, a piece of the network no
base station reaches (8.1: the network is connected; a piece no base station reaches is a piece
no expansion can ever leave)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from functools import partial
from typing import Protocol

from swarmphys.algorithms.coverage import CoveragePlanner
from swarmphys.control.drives import Controller
from swarmphys.phases.episode import Episode
from swarmphys.phases.homing_moves import HomingMoves
from swarmphys.phases.live import LiveCoverage
from swarmphys.phases.perception import Perception, Timers
from swarmphys.phases.trial import Placed

__all__ = ["into_sight", "rejoin"]

Point = tuple[float, float]


class Deployment(Protocol):
    """What reconnecting needs of `deployment.Deployment`: the episode and how robots move and look."""

    episode: Episode
    planner: CoveragePlanner
    controller: Controller
    perception: Perception
    live: LiveCoverage
    timers: Timers


def into_sight(dep: Deployment, p: Placed, homing: HomingMoves | None) -> None:
    """A driver placed where its last link was to the slot it left sees nobody if the push could
    not refill that slot in its sight: a wall follower's mover went round a corner and got
    stuck; under homing, a wall stands between the driver's new place and where the mover
    stopped (odometry judged that link by distance alone). It drives back along its way until
    it sees a robot of the network again (a wall follower by the way points it recorded, a
    guided driver by odometry), and its slot is where it stops."""
    ep = dep.episode
    rid, hop = p.driver, dep.planner.hop
    ep.moving = {rid}
    if len(p.path) > 2:
        for q in reversed(p.path[:-1]):
            if any(ep.slot_of.get(o) in hop for o in ep.camera.neighbours(rid)):
                break
            dep.controller.move_all({rid: q})
    else:
        assert homing is not None
        homing.back_into_sight(rid)
    ep.moving = set()
    ep.slot_pos[p.slot] = ep.world.position(rid)
    dep.perception.observe([p.slot])


def rejoin(dep: Deployment, tried: dict[int, int], homing: HomingMoves | None = None) -> bool:
    """The fence is empty where a base station reaches, but robots stand cut off from every
    base station (`stranded`): a push left a link a hair beyond r_v, or a bump of wall beside
    a link held a mover short of its slot. Each piece's robot nearest a robot the base
    stations reach drives toward it, a tenth of r_v at a time, until the two see each other;
    its slot is where it stops, and the fence test runs on the network joined again (the
    network of 8.1 is connected; a piece no base station reaches is a piece no expansion can
    ever leave). `tried` counts each slot's attempts (at most two). True if a robot drove.
    Under the ideal motion the simulator picks the pair and the way (ground truth: the stand-in
    for a controller that always finds its goal); under homing the robots' memory does
    (`_rejoin_by_memory`)."""
    ep, hop = dep.episode, dep.planner.hop
    cut = {s for s in ep.robot_at if s not in hop and s not in ep.bases}
    if homing is not None:
        return _rejoin_by_memory(dep, homing, cut, tried)
    linked = [s for s in ep.robot_at if s in hop]
    pos = ep.world.position
    pairs = sorted(
        (math.dist(pos(ep.robot_at[s]), pos(ep.robot_at[t])), s, t)
        for s in cut
        if tried.get(s, 0) < 2
        for t in linked
        if ep.world.line_of_sight(pos(ep.robot_at[s]), pos(ep.robot_at[t]))
    )
    if not pairs:
        return False
    _, s, t = pairs[0]
    tried[s] = tried.get(s, 0) + 1
    rid, goal = ep.robot_at[s], ep.robot_at[t]

    def drive() -> None:
        for q in _way_back(ep, pos(goal), rid)[-2::-1]:
            if goal in ep.camera.neighbours(rid):
                break
            dep.controller.move_all({rid: q})

    _drive_alone(dep, s, drive)
    return True


def _rejoin_by_memory(dep: Deployment, homing: HomingMoves, cut: set[int], tried: dict[int, int]) -> bool:
    """Rejoin on sensing alone: a cut-off robot drives slowly, by odometry, along the bearing at
    which it last saw a robot a base station reaches (`Perception.last_link`), at most r_v, and
    at its second try back along its last move, until its camera finds one (then a margin on);
    it drives back if it never does (`HomingMoves.seek_network`). The first cut-off slot, by id,
    that remembers such a bearing and has tries left goes."""
    ep, hop = dep.episode, dep.planner.hop
    memory = dep.perception.last_link
    for s in sorted(cut):
        rid = ep.robot_at[s]
        if tried.get(s, 0) >= 2 or rid not in memory:
            continue
        tried[s] = tried.get(s, 0) + 1
        watch = {ep.robot_at[t] for t in hop if t in ep.robot_at}
        _drive_alone(dep, s, partial(homing.seek_network, rid, memory[rid], watch, tried[s]))
        return True  # it drove: the fence test runs again, found or not
    return False


def _drive_alone(dep: Deployment, s: int, drive: Callable[[], object]) -> None:
    """The robot of slot s makes a rejoin drive alone; its slot is where it stops (the state's
    bookkeeping, not the robot's), and it and its neighbours look again."""
    ep = dep.episode
    rid = ep.robot_at[s]
    ep.moving = {rid}
    t0 = time.perf_counter()
    drive()
    dep.timers.physics += time.perf_counter() - t0
    ep.moving = set()
    ep.slot_pos[s] = ep.world.position(rid)
    dep.perception.observe([s])
    dep.live.track([s])


def _way_back(ep: Episode, start: Point, rid: int) -> tuple[Point, ...]:
    """Way points every 0.1 r_v on the straight line from `start` to where `rid` stands
    (start first)."""
    end = ep.world.position(rid)
    n = max(1, math.ceil(math.dist(start, end) / (0.1 * ep.scn.robot.visibility)))
    dx, dy = end[0] - start[0], end[1] - start[1]
    return tuple((start[0] + dx * k / n, start[1] + dy * k / n) for k in range(n + 1))
