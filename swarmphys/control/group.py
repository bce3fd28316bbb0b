"""Several disc robots driven at once (the push along a path, 8.1.4), and keeping fast movers
from passing through each other."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from scipy.spatial import cKDTree

from swarmphys.control.mover import Mover
from swarmphys.control.rules import PUSH_STALL_STEPS, Progress
from swarmphys.control.steering import Steering

__all__ = ["keep_apart", "move_all"]

Point = tuple[float, float]
_COAST_STEPS = 32  # a mover in free flight is looked at again after at most this many steps
_COAST_MARGIN = 0.1  # (R) the gap a free flight keeps in hand


def move_all(
    m: Mover,
    targets: Mapping[int, Point],
    release: Mapping[int, Point] | None = None,
    avoid: bool = False,
) -> dict[int, bool]:
    """Drive several robots at once to their targets; returns which arrived. A robot in
    `release` leaves its base station's collision group once clear of it. With `avoid`, a robot
    blocked head-on by a resting body goes round it (dead bodies)."""
    w = m.world
    active = dict(targets)
    for rid in active:
        w.set_driven(rid, True)
    releasing = dict(release or {})
    steering = Steering(m)
    arrived = {rid: False for rid in targets}
    progress = {rid: Progress(m.robot.radius) for rid in targets}
    budget = max((m.step_budget(w.position(r), t) for r, t in targets.items()), default=0)
    wake = dict.fromkeys(targets, 0)  # the step at which each mover is next looked at
    coasts = not avoid and not m.robot.fast
    for k in range(budget):
        if not active:
            break
        for rid, tgt in list(active.items()):
            if wake[rid] > k:
                continue  # in free flight: its velocity holds and nothing is near
            p = w.position(rid)
            dist = math.dist(p, tgt)
            if dist <= m.tolerance or progress[rid].stalled(PUSH_STALL_STEPS):
                arrived[rid] = dist <= m.tolerance
                w.set_driven(rid, False)
                del active[rid]
                continue
            progress[rid].update(dist)
            if avoid:
                steering.command(rid, p, tgt, active)
            else:
                v = m.robot.velocity_toward(p, tgt, w.dt)
                free = free_steps(m, rid, p, dist, v) if coasts and rid not in releasing else 0
                if free:  # nothing within reach: no swept query, and no look for `free` steps
                    w.coast(rid, *v)
                    wake[rid] = k + free
                else:
                    w.set_velocity(rid, *v)
            if rid in releasing and m.release(rid, p, releasing[rid]):
                del releasing[rid]
        if active:
            if m.robot.fast:
                keep_apart(m, list(active))
            m.step()
    for rid in active:
        w.set_driven(rid, False)
    for rid in releasing:
        m.release(rid, w.position(rid), releasing[rid])
    w.drain_touches()
    return arrived


def free_steps(m: Mover, rid: int, p: Point, dist: float, v: Point) -> int:
    """How many physics steps velocity v (toward a goal `dist` away) can hold unchanged with no
    wall or body near enough to touch, even were every other mover to come straight at it at
    full speed; 0 when that is not even one step. Never beyond the goal: until then the
    per-step command would set the same velocity again, so the drive is the same."""
    w, dt = m.world, m.world.dt
    speed, full = math.hypot(*v), m.robot.max_speed(dt)
    closing = (speed + full) * dt  # the most a gap can shrink in one step
    last = speed < (1.0 - 1e-9) * full  # the last approach: it ends at the goal this step
    wanted = 1 if last else min(int(dist / (speed * dt)), _COAST_STEPS)
    margin = _COAST_MARGIN * m.robot.radius
    free = int((w.gap(rid, p, wanted * closing + margin) - margin) / closing)
    return max(0, min(free, wanted))


def keep_apart(m: Mover, movers: list[int]) -> None:
    """Fast regime (a step longer than the body): cut the velocities of two movers whose
    straight motions this step would bring them closer than 2R (a swept query only sees the
    other mover where it stands, so two fast movers could otherwise pass through each other)."""
    if len(movers) < 2:
        return
    w = m.world
    dt, two_r = w.dt, 2.0 * m.robot.radius
    pos = np.array([w.position(r) for r in movers])
    disp = np.array([w.velocity(r) for r in movers]) * dt
    reach = two_r + 2.0 * m.robot.max_speed(dt) * dt
    scale = np.ones(len(movers))
    for a, b in cKDTree(pos).query_pairs(reach, output_type="ndarray"):
        dp, dv = pos[b] - pos[a], disp[b] - disp[a]
        qa, qb, qc = float(dv @ dv), 2.0 * float(dp @ dv), float(dp @ dp) - two_r * two_r
        if qa <= 0.0 or qb >= 0.0:  # not approaching
            continue
        if qc <= 0.0:
            t = 0.0  # already touching and closing in
        else:
            disc = qb * qb - 4.0 * qa * qc
            if disc < 0.0:
                continue
            t = (-qb - math.sqrt(disc)) / (2.0 * qa)
            if t >= 1.0:
                continue
        scale[a], scale[b] = min(scale[a], t), min(scale[b], t)
    for k in np.flatnonzero(scale < 1.0):
        vx, vy = disp[k] / dt * scale[k]
        w.set_velocity(movers[k], float(vx), float(vy))
