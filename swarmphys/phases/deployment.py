"""One deployment step of the coverage phase (7.3-7.4, 8.1.5): each base station's expansion
is test-driven; each accepted one's push then runs, all in the same physics steps, and the
robots that moved perceive again.

Where robots really go is the world's; what they decide is the planner's. The acceptance test
of 7.4 (is there room for a new robot after an impact?) is decided here on the drive's record.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Collection
from dataclasses import replace
from typing import Any

import numpy as np

from swarmphys.algorithms.coverage import CoveragePlanner, Expansion, Outcome
from swarmphys.algorithms.items import Trace
from swarmphys.analysis.footprints import Footprints
from swarmphys.control.drives import Controller
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.phases import reconnect
from swarmphys.phases.episode import Episode
from swarmphys.phases.homing_moves import HomingMoves
from swarmphys.phases.live import LiveCoverage
from swarmphys.phases.perception import Perception, Timers
from swarmphys.phases.second_chances import drive_together
from swarmphys.phases.trial import Placed, Trial, also_goals
from swarmphys.world.sensing import wrap_angle

__all__ = ["MIN_ROOM", "Deployment", "Placed", "Trial"]

Point = tuple[float, float]

# Room for a new robot (7.4) needs at least this fraction of r_v of travel (below every shipped
# floor's two diameters, 4 R >= 0.1 r_v, so their runs are unchanged).
MIN_ROOM = 0.09


class Deployment:
    """Test drives and pushes on the episode, as the planner chooses them."""

    def __init__(
        self,
        episode: Episode,
        planner: CoveragePlanner,
        controller: Controller,
        perception: Perception,
        live: LiveCoverage,
        timers: Timers,
        place_rng: np.random.Generator,
        footprints: Footprints | None = None,
        homing: HomingMoves | None = None,
    ) -> None:
        self.episode, self.planner, self.controller = episode, planner, controller
        self.perception, self.live, self.timers = perception, live, timers
        self.place_rng = place_rng
        # ground truth of the steps of several base stations, on request: how close the bodies
        # of two expansions of a step came
        self.footprints = footprints
        self.shared_steps = 0  # steps in which two or more base stations deployed
        self.rejected = 0
        # why drives were rejected, as the drivers' sensors told it: (status, room) -> count
        self.rejections: Counter[tuple[str, bool]] = Counter()
        self.retracted = 0  # accepted drives of a step whose push could not run (several bases)
        self._tracing: Footprints | None = None  # set while a step of several expansions runs
        # the homing motion (7.2.2 closed): test drives, pushes and returns steered by the camera;
        # None: the ideal motion (the controller drives to the goal's world point)
        self.homing = homing
        self._drivers: set[int] = set()  # the robots that test-drove this step (homing)
        self._origins: dict[int, Point] = {}  # (walls followed) each robot's odometric origin

    def sample(self) -> None:
        """The physics-step hook's part: where the bodies of a step of several expansions are."""
        if self._tracing is not None:
            self._tracing.sample(self.episode.moving)

    def figures(self) -> dict[str, Any]:
        """Several base stations only: steps that deployed from two or more of them, accepted
        drives retracted because their push could not run, and (with footprints) the
        smallest gaps (centre distance - 2R), ground truth, between two test drives of one
        step (whole footprints) and between the robots of two pushes (at one instant)."""
        out: dict[str, Any] = {}
        if len(self.episode.bases) >= 2:
            out = {"shared_steps": self.shared_steps, "retracted": self.retracted}
            if self.footprints is not None:
                out.update(self.footprints.figures())
        if self.homing is not None:
            out.update(self.homing.figures())
        return out

    # -- one step -----------------------------------------------------------------------------
    def cycle(self, exp: Expansion) -> bool:
        """Test drive, then push along the path if the planner accepts; True if a slot was added."""
        self._drivers = set()
        placed = self.try_drive(exp)
        if placed is None:
            return False
        self.settle([placed])
        return True

    def round(self, exps: list[Expansion]) -> int:
        """One deployment step (8.1.5): each base station's expansion is test-driven, then every
        accepted one's push runs in the same physics steps. Returns the robots placed."""
        if len(exps) == 1:
            return int(self.cycle(exps[0]))
        self.shared_steps += len({e.path[0] for e in exps}) > 1
        self._drivers = set()
        self._tracing = self.footprints
        try:
            if all(e.follow for e in exps):
                placed = drive_together(self, exps)  # second chances apart: the same physics steps
            else:
                placed = [p for e in exps if (p := self.try_drive(e)) is not None]
            if self._tracing is not None:
                self._tracing.pushes()
                for p in placed:  # a placed driver stands in its new slot while the pushes run
                    self._tracing.own(p.driver, p.exp.path[0])  # (or drives back, retracted)
            placed = self.routes(placed)
            if placed:
                self.settle(placed)
        finally:
            if self._tracing is not None:
                self._tracing.end(len(exps))
            self._tracing = None
        return len(placed)

    def routes(self, placed: list[Placed]) -> list[Placed]:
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
        out, retracted = [], []
        for p in placed:
            path = p.exp.path
            if near & set(path[1:] if apart else path):
                detour = self.planner.detour(p.exp, near)
                if detour is None:
                    retracted.append(p)
                    continue
                p = replace(p, exp=replace(p.exp, path=detour))
                path = detour
            near |= self.planner.beside([path]) if apart else set(path)
            out.append(p)
        # every slot given up before any driver drives back: a driver blocked on its way
        # perceives where it stops, and must not link to a slot given up after it
        for p in retracted:
            self._retract(p)
        for p in retracted:
            self._return(p)
        return out

    def _retract(self, p: Placed) -> None:
        """An accepted drive whose push cannot run this step: its new slot is given up."""
        ep = self.episode
        del ep.robot_at[p.slot]
        del ep.slot_pos[p.slot]
        ep.slot_of[p.driver] = p.exp.path[-1]
        self.planner.retract(p.slot, p.exp.item)
        self.retracted += 1

    def _return(self, p: Placed) -> None:
        """The driver of a retracted drive goes back to the slot it left."""
        ep = self.episode
        ep.moving = {p.driver}
        t0 = time.perf_counter()
        self.go_back(p.driver, p.exp.path[-1], p.from_base, p.path)
        self.timers.physics += time.perf_counter() - t0
        ep.moving = set()

    # -- the test drive (7.3, 7.4) ------------------------------------------------------------
    def try_drive(self, exp: Expansion) -> Placed | None:
        """The test drive of one expansion; on acceptance the driver holds a new slot."""
        trial = self.begin(exp)
        res = self._drive(exp, trial.driver, trial.goal, trial.keep, trial.from_base)
        outcome, accepted = self.assess(trial, res)
        self.record(trial, outcome, accepted)
        if not accepted:
            path, stay = res.path, bool(exp.follow)
            if self.go_back(trial.driver, trial.driver_slot, trial.from_base, path, stay=stay):
                self.timers.physics += time.perf_counter() - trial.t0
                self.episode.moving = set()
                return None
            # a wall follower that cannot find its way back but still sees the network stays
            # where it is, as a new slot, and the push refills the slot it left
        self.timers.physics += time.perf_counter() - trial.t0
        return self.place(trial, res, outcome, accepted)

    def begin(self, exp: Expansion) -> Trial:
        """Before a test drive: its driver (a new robot from the base station, or the robot of
        the driver's slot) and the world point of its goal."""
        ep = self.episode
        path = exp.path
        driver_slot = path[-1]
        from_base = driver_slot in ep.bases
        where = ep.slot_pos
        heading = {s: ep.world.angle(ep.robot_at[s]) for s in set(exp.keep) | {driver_slot}}
        driver = ep.spawn(ep.bases[driver_slot]) if from_base else ep.robot_at[driver_slot]
        if from_base and self.homing is not None:
            self.homing.launch(driver, ep.robot_at[driver_slot])
        self._drivers.add(driver)
        if self._tracing is not None:
            self._tracing.own(driver, path[0])
        goal = self.controller.goal(exp.drive, where, heading)
        ideal = goal
        r_p = ep.scn.coverage.placement_noise
        # footnote 6: newPlace = targetPlace + N(0, r_p^2 I), the controller misses (homing's
        # misses are its own)
        if r_p > 0.0 and self.homing is None:
            dx, dy = self.place_rng.normal(0.0, r_p, 2)
            goal = (goal[0] + float(dx), goal[1] + float(dy))
        keep = [where[k] for k in exp.keep]
        start = ep.world.position(driver)
        ep.moving = {driver}
        return Trial(exp, driver, driver_slot, from_base, goal, ideal, keep, start, time.perf_counter())

    def assess(self, trial: Trial, res: DriveResult, away: Collection[int] = ()) -> tuple[Outcome, bool]:
        """What the driver's sensors tell after its drive, and whether the planner would accept
        it; `away`: the other drivers of its step (`seen`)."""
        ep, exp, driver = self.episode, trial.exp, trial.driver
        status = res.status
        if status == DriveStatus.ROBOT and res.touched and all(t in ep.dead for t in res.touched):
            status = DriveStatus.INERT  # the body it touched answers no message: a dead robot (8.1.4)
        # 7.4 asks whether there is "enough space for a new robot" after an impact; the thesis
        # decides it with its metric impact model, we with the body having moved two diameters
        # and (for robots tiny against r_v) at least MIN_ROOM r_v: a place a step away from the
        # old one adds nothing to the network.
        radius, visibility = ep.scn.robot.radius, ep.scn.robot.visibility
        walled = status == DriveStatus.WALL and not exp.follow
        view, goal, home = (
            self.stop_view(driver, trial.goal, trial.start)
            if walled and self.planner.screen
            else ((), None, None)
        )
        outcome = Outcome(
            status,
            res.travelled >= max(4.0 * radius, MIN_ROOM * visibility),
            tuple(s * 2 * math.pi / ep.world.touch_sensors for s in res.wall_sensors),
            res.stalled,
            self.seen(driver, None if trial.from_base else trial.driver_slot, away) if exp.follow else (),
            view,
            goal,
            home,
            self.trace(trial, res) if exp.follow or walled else None,
        )
        # A drive stopped by a dead body stays where it stopped, under both rule sets: the dead
        # robot stood where a robot was needed, and its replacement takes the place beside it.
        accepted = outcome.room if status == DriveStatus.INERT else self.planner.accepts(outcome, exp)
        return outcome, accepted

    def trace(self, trial: Trial, res: DriveResult) -> Trace | None:
        """(walls followed, `algorithms.followed`) What the driver's odometry tells of its drive,
        in its own odometric frame (from where it stood at its first such drive, so that a slot
        that moves under it since does not shift what it remembers): where it stopped, the goal
        it aimed at (without the controller's miss), the wall points it pressed on."""
        if self.planner.followed is None:
            return None
        ox, oy = self.origin(trial.driver, trial.start)
        x, y = self.episode.world.position(trial.driver)
        gx, gy = trial.ideal
        track = tuple((px - ox, py - oy) for px, py in res.wall_track)
        return Trace(trial.driver, (x - ox, y - oy), (gx - ox, gy - oy), track, res.turned)

    def origin(self, driver: int, start: Point) -> Point:
        """The origin of the driver's odometric frame: where it stood at its first traced drive."""
        return self._origins.setdefault(driver, start)

    def record(self, trial: Trial, outcome: Outcome, accepted: bool) -> None:
        """The planner learns the outcome: an accepted item closes; a rejected one is closed,
        retried or given its second chance."""
        if accepted:
            self.planner.close(trial.exp.item)
        else:
            self.planner.reject(trial.exp.item, outcome)
            self.rejected += 1
            self.rejections[(str(outcome.status), outcome.room)] += 1

    def place(self, trial: Trial, res: DriveResult, outcome: Outcome, accepted: bool) -> Placed:
        """The driver holds a new slot where its drive ended."""
        ep, exp, driver = self.episode, trial.exp, trial.driver
        new_slot = self.planner.new_slot()
        if self.homing is not None:  # odometry's length of the new link; how far from the ideal
            self.homing.lengths[frozenset((trial.driver_slot, new_slot))] = res.travelled
            if accepted and res.status in (DriveStatus.ARRIVED, DriveStatus.SIGHT) and not exp.follow:
                self.homing.record(ep.world.position(driver), trial.ideal)
        self.planner.record_origin(new_slot, exp.item)
        ep.assign(new_slot, driver)
        return Placed(exp, new_slot, driver, outcome, trial.from_base, res.path)

    def _drive(
        self, exp: Expansion, driver: int, goal: Point, keep: list[Point], from_base: bool
    ) -> DriveResult:
        """The test drive itself: the wall follower of a second chance, the homing one or the ideal."""
        ep = self.episode
        release = ep.bases.get(exp.path[-1])
        keep_all = self.planner.rules == "thesis"
        if exp.follow:  # a second chance: slide along and follow the walls it meets
            self.note_follow(driver)
            return self.controller.wall_drive(
                driver,
                goal,
                keep,
                release=release,
                hand=exp.follow,
                inert=ep.dead.keys(),
                also=also_goals(exp, driver, self.origin(driver, ep.world.position(driver))),
            )
        if self.homing is not None:
            return self.homing.test_drive(exp, driver, keep_all, from_base)
        return self.controller.test_drive(driver, goal, keep, release=release, keep_all=keep_all)

    def stop_view(
        self, rid: int, goal: Point, start: Point
    ) -> tuple[tuple[tuple[int, float], ...], float, float]:
        """What a driver a wall stopped knows where it stands, in its own frame: (slot, bearing)
        of each robot of the network its camera sees, and the bearings of its goal and of the
        place it started from (odometry of the drive: the controller's record of where it went)."""
        ep = self.episode
        per = ep.camera.perceive(rid)
        view = tuple(sorted((ep.slot_of[o], b) for o, b in per.bearings.items() if o in ep.slot_of))
        (x, y), heading = ep.world.position(rid), ep.world.angle(rid)
        goal_b = wrap_angle(math.atan2(goal[1] - y, goal[0] - x) - heading)
        home_b = wrap_angle(math.atan2(start[1] - y, start[0] - x) - heading)
        return view, goal_b, home_b

    def seen(self, rid: int, left: int | None = None, away: Collection[int] = ()) -> tuple[int, ...]:
        """Slots whose robots rid sees (its camera, at the end of a drive), and the slot `left`
        that rid left if it sees that place (the push refills it). The robots `away` (the other
        drivers of a step of second chances) are where their drives took them, not in their
        slots: their slots count where rid sees the place, as for `left`."""
        ep = self.episode
        here = [o for o in ep.camera.neighbours(rid) if o in ep.slot_of and o != rid and o not in away]
        out = [ep.slot_of[o] for o in here]
        for slot in [left, *(ep.slot_of.get(o) for o in away)]:
            if slot is not None and slot not in out and self._sees_place(rid, ep.slot_pos[slot]):
                out.append(slot)
        return tuple(out)

    def _sees_place(self, rid: int, q: Point) -> bool:
        """Would rid's camera see a robot standing at q?"""
        p = self.episode.world.position(rid)
        return math.dist(p, q) < self.episode.scn.robot.visibility and self.episode.world.line_of_sight(p, q)

    def go_back(
        self, driver: int, slot: int, from_base: bool, path: tuple[Point, ...] = (), stay: bool = False
    ) -> bool:
        """The rejected driver returns to its slot (or into its base station); False when it
        could not and stays where it is (`stay`, and it sees a robot of the network)."""
        ep = self.episode
        if from_base:  # it goes back into its base station (the base robot stands there)
            ep.unspawn(driver)
            return True
        if self.homes(driver):
            assert self.homing is not None
            back = self.homing.go_back(driver, self._drivers)
        else:
            if len(path) > 2:  # it went along walls: back the way it came
                self.controller.retrace(driver, path)
            back = self.controller.move_all({driver: ep.slot_pos[slot]}, avoid=bool(ep.dead))[driver]
        return back or self.held_back(driver, slot, stay)

    def held_back(self, driver: int, slot: int, stay: bool) -> bool:
        """A driver blocked on its way back: False when it stays where it is as a new slot
        (`stay`, and it sees a robot of the network); otherwise its slot is where it stopped."""
        if stay and self.seen(driver, slot):
            return False
        self.episode.assign(slot, driver)
        self.perception.observe([slot])
        return True

    def homes(self, driver: int) -> bool:
        """Does a rejected driver go back by homing on bearings? Under the homing motion, after a
        guided test drive (odometry kept its way). A second chance's wall-following drive runs on
        the controller and goes back the way it recorded, even when it touched no wall: homing
        back from it would start from no displacement, and "arrive" where it stands."""
        return self.homing is not None and self.homing.has_way_back(driver)

    def note_follow(self, driver: int) -> None:
        """(homing) A second chance begins: the push that refills its slot reads where it left;
        the way of the driver's last guided drive is no longer its way back."""
        if self.homing is not None:
            self.homing.note_start(driver)
            self.homing.forget_way(driver)

    # -- the push (7.3, 8.1.4) ----------------------------------------------------------------
    def settle(self, placed: list[Placed]) -> None:
        """Push along every accepted expansion's path at once, then perceive what changed."""
        ep = self.episode
        t0 = time.perf_counter()
        changed = [p.slot for p in placed]
        paths = [p.exp.path for p in placed if not p.from_base]
        if paths:
            changed += self.push_paths(paths)
        self._drivers = set()
        self.timers.physics += time.perf_counter() - t0
        ep.moving = set()
        ep.just_placed = placed[-1].driver
        self.perception.observe(changed)
        for p in placed:
            if p.slot in self.planner.hop or p.slot not in ep.robot_at:
                continue
            if len(p.path) > 2 or self.homes(p.driver):
                reconnect.into_sight(self, p, self.homing)
        self.live.track(changed)
        for p in placed:
            if p.outcome.wall_touches and self.planner.rules == "thesis":
                self.planner.record_walls(p.slot, p.outcome.wall_touches)

    def rejoin(self, tried: dict[int, int]) -> bool:
        """A cut-off piece of the network drives back into sight (`reconnect.rejoin`)."""
        return reconnect.rejoin(self, tried, self.homing)

    def push_paths(self, paths: list[tuple[int, ...]]) -> list[int]:
        """Every robot on each path moves one slot forward and a new robot leaves each path's base
        (8.1.4); the paths (one per base station) move in the same physics steps. Returns the
        slots whose robots did not arrive (they need a new look).

        Each mover drives to where the robot ahead stood and, as the visual-homing controller
        converges to the bearings its predecessor saw (7.2.2), takes its heading too; so only
        movers that did not arrive need a new look. Pushes go round dead bodies.
        """
        ep = self.episode
        movers: list[int] = []
        dest: list[int] = []
        release: dict[int, Point] = {}
        for path in paths:
            newcomer = ep.spawn(ep.bases[path[0]])
            release[newcomer] = ep.bases[path[0]]
            movers += [newcomer] + [ep.robot_at[s] for s in path[1:-1]]
            if self._tracing is not None:
                for r in movers[len(movers) - len(path) + 1 :]:
                    self._tracing.own(r, path[0])
            dest += list(path[1:])
        if self.homing is not None:
            return self._home_paths(paths, movers, dest, release)
        targets = {r: ep.slot_pos[d] for r, d in zip(movers, dest, strict=True)}
        headings = {r: ep.world.angle(ep.robot_at[d]) for r, d in zip(movers, dest, strict=True)}
        ep.moving = set(movers)
        arrived = self.controller.move_all(targets, release=release, avoid=bool(ep.dead))
        if self.planner.second_chances:  # (swarmphys) a mover a wall corner holds goes round it
            arrived |= {r: self.controller.drive_round(r, targets[r]) for r, ok in arrived.items() if not ok}
        stale = []
        for r, d in zip(movers, dest, strict=True):
            ep.robot_at[d], ep.slot_of[r] = r, d
            if arrived[r]:  # within tolerance of the slot; the slot itself does not drift
                ep.world.set_angle(r, headings[r])
            else:
                ep.slot_pos[d] = ep.world.position(r)
                stale.append(d)
        return stale

    def _home_paths(
        self, paths: list[tuple[int, ...]], movers: list[int], dest: list[int], release: dict[int, Point]
    ) -> list[int]:
        """The push under the homing motion: each mover homes on its predecessor's bearings
        (`HomingMoves.push`); every mover looks again where it ended."""
        ep = self.episode
        assert self.homing is not None
        froms = [s for path in paths for s in path[:-1]]
        for r, path in zip([m for m in movers if m in release], paths, strict=True):
            self.homing.launch(r, ep.robot_at[path[0]])
        ep.moving = set(movers)
        self.homing.push(movers, dest, froms, self._drivers, release.keys())
        for r, d in zip(movers, dest, strict=True):
            ep.robot_at[d], ep.slot_of[r] = r, d
            ep.slot_pos[d] = ep.world.position(r)  # bookkeeping: where its robot stands
        return list(dest)
