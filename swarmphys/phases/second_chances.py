"""The second chances of one deployment step in the same physics steps (beyond the thesis).

The planner chose them apart (`CoveragePlanner._more_second_chances`: no slot of one drive
beside a slot of another), so each wall-following drive, and each driver's way back, runs as it
would alone; only the physics steps are shared, as the pushes of several base stations share
theirs (8.1.5). Each outcome is then judged in the planner's order, as one at a time would be,
except that a base station places one robot a step: a second drive that would place one from
the same base waits for a later step.
"""

from __future__ import annotations

import time
from collections.abc import Collection
from typing import Protocol

from swarmphys.algorithms.coverage import CoveragePlanner
from swarmphys.algorithms.items import Expansion, Outcome
from swarmphys.control.drives import Controller, WallDrive
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.phases.episode import Episode
from swarmphys.phases.perception import Perception, Timers
from swarmphys.phases.trial import Placed, Trial, also_goals

__all__ = ["drive_together"]

Point = tuple[float, float]


class Deployment(Protocol):
    """What the batch needs of `deployment.Deployment`: its test drive's parts and its world."""

    episode: Episode
    planner: CoveragePlanner
    controller: Controller
    perception: Perception
    timers: Timers

    def begin(self, exp: Expansion) -> Trial: ...
    def assess(self, trial: Trial, res: DriveResult, away: Collection[int] = ()) -> tuple[Outcome, bool]: ...
    def record(self, trial: Trial, outcome: Outcome, accepted: bool) -> None: ...
    def place(self, trial: Trial, res: DriveResult, outcome: Outcome, accepted: bool) -> Placed: ...
    def held_back(self, driver: int, slot: int, stay: bool) -> bool: ...
    def note_follow(self, driver: int) -> None: ...
    def origin(self, driver: int, start: Point) -> Point: ...
    def homes(self, driver: int) -> bool: ...
    def go_back(
        self, driver: int, slot: int, from_base: bool, path: tuple[tuple[float, float], ...], stay: bool
    ) -> bool: ...


def drive_together(dep: Deployment, exps: list[Expansion]) -> list[Placed]:
    """Test-drive the second chances `exps` at once; the placed ones, in the planner's order."""
    ep = dep.episode
    t0 = time.perf_counter()
    trials = [dep.begin(e) for e in exps]
    for t in trials:
        dep.note_follow(t.driver)
    ep.moving = {t.driver for t in trials}
    # The other drivers of the step hold no link while they drive, but their slots do: they come
    # back to them, so a place one of those sees is not beyond the network.
    slots = [(t.driver, t.start) for t in trials if not t.from_base]
    drives = [
        WallDrive(
            t.driver,
            t.goal,
            [*t.keep, *(p for d, p in slots if d != t.driver)],
            ep.bases.get(t.exp.path[-1]),
            t.exp.follow,
            also_goals(t.exp, t.driver, dep.origin(t.driver, t.start)),
        )
        for t in trials
    ]
    results = dep.controller.wall_drives(drives, inert=ep.dead.keys())
    judged = _judge_all(dep, trials, results)
    back = _go_back_all(
        dep, [(t, r) for t, r, j in zip(trials, results, judged, strict=True) if not (j and j[1])]
    )
    dep.timers.physics += time.perf_counter() - t0
    placed = [
        dep.place(t, r, *j)
        for t, r, j in zip(trials, results, judged, strict=True)
        if j is not None and (j[1] or not back[t.driver])
    ]
    ep.moving = {p.driver for p in placed}
    return placed


def _judge_all(
    dep: Deployment, trials: list[Trial], results: list[DriveResult]
) -> list[tuple[Outcome, bool] | None]:
    """Each drive's outcome and acceptance, in the planner's order; None for a drive that waits
    for a later step to lead (`CoveragePlanner.defer`): one that met another driver of the step,
    or a second to place a robot from the same base station (one at a time, the first one's
    robot would have changed what it found; its item may be covered by then)."""
    drivers = {t.driver for t in trials}
    out: list[tuple[Outcome, bool] | None] = []
    placing: set[int] = set()  # the base stations whose push of this step is taken
    for t, r in zip(trials, results, strict=True):
        outcome, ok = dep.assess(t, r, drivers - {t.driver})
        met = r.status == DriveStatus.ROBOT and not drivers.isdisjoint(r.touched)
        if (met or (ok and t.exp.path[0] in placing)) and dep.planner.defer(t.exp.item):
            out.append(None)
            continue
        dep.record(t, outcome, ok)
        out.append((outcome, ok))
        if ok:
            placing.add(t.exp.path[0])
    return out


def _go_back_all(dep: Deployment, rejected: list[tuple[Trial, DriveResult]]) -> dict[int, bool]:
    """`Deployment.go_back` for the rejected drivers at once: back along the walls they
    followed, then to their slots. False for a driver that could not get back but sees the
    network: it stays where it is, as a new slot."""
    ep = dep.episode
    out: dict[int, bool] = {}
    driving = []
    for t, r in rejected:
        if t.from_base or dep.homes(t.driver):  # into its base station, or home on bearings
            out[t.driver] = dep.go_back(t.driver, t.driver_slot, t.from_base, r.path, stay=True)
        else:
            driving.append((t, r))
    ep.moving = {t.driver for t, _ in driving}
    dep.controller.retrace_all({t.driver: r.path for t, r in driving if len(r.path) > 2})
    home = {t.driver: ep.slot_pos[t.driver_slot] for t, _ in driving}
    arrived = dep.controller.move_all(home, avoid=bool(ep.dead))
    for t, _ in driving:
        out[t.driver] = arrived[t.driver] or dep.held_back(t.driver, t.driver_slot, stay=True)
    return out
