"""The coverage phase's moves under the homing motion (7.2.2 closed): what robots tell each other
so that a mover can steer by its own camera, and the ground-truth record of how far each homing
placement ended from where the ideal controller would have put it.

Messages carry bearings only: a robot's view (ids and bearings in its own frame) and, with the
mutual bearings of sender and receiver, how the sender's frame is turned from the receiver's
(`algorithms.homing.frame_rotation`). Slots keep, as their robots' memory, the length odometry
measured the last time a robot came along a link (for places the landmarks do not fix).
The truth (`slot_pos`, `world.position`) is read here only for the placement-error record and
the state's bookkeeping, never to steer.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Collection, Mapping
from dataclasses import dataclass

from swarmphys.algorithms.angles import wrap_angle
from swarmphys.algorithms.homing import frame_rotation, in_frame, side_by_sines
from swarmphys.algorithms.items import Expansion
from swarmphys.control.guided import FRAME, brief_for, guided_drive
from swarmphys.control.homing import Homing, HomingEnd, HomingGoal
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.phases.episode import Episode

__all__ = ["KEEP_REACH", "RECONNECT_MARGIN", "HomingMoves", "StartView"]

Point = tuple[float, float]

# A mover that drives back to find its path again goes this much further (times R) once it sees
# it: a link found on the very edge of sight breaks at the next look. No more: every centimetre
# it drives back is taken from the link ahead of it.
RECONNECT_MARGIN = 0.1
# A mover that lost a link its slot had seeks it this far at most (times R): homing leaves a mover
# millimetres from its goal, so a link lost farther than this was not lost by that error.
KEEP_REACH = 1.0


@dataclass(frozen=True)
class StartView:
    """What a driver and the robots around it saw of each other when it set off (a push reads
    it once the driver has gone): the driver's view, and for each robot that saw it then, its
    bearing of the driver and how the driver's frame was turned from its own."""

    view: dict[int, float]  # the driver's view, by robot id
    to_driver: dict[int, float]  # robot -> its bearing of the driver
    rotation: dict[int, float]  # robot -> h_driver - h_robot


class HomingMoves:
    """Test drives, pushes and returns of one episode, steered by homing."""

    def __init__(self, episode: Episode, homing: Homing) -> None:
        self.episode, self.homing = episode, homing
        self.lengths: dict[frozenset[int], float] = {}  # link -> the length odometry last measured
        self.errors: list[float] = []  # ground truth: each placement's distance from the ideal's
        self.dead_reckoned = 0  # push movers whose landmarks did not fix their goal
        self.starts: dict[int, StartView] = {}  # driver -> what it and its follower saw when it set off
        self.set_off: dict[int, dict[int, float]] = {}  # driver -> its view where it set off
        self.launched: dict[int, int] = {}  # a robot that left a base station -> its base robot
        self.lost = 0  # push movers that knew nothing of their goal and stayed
        self.reconnected = 0  # push movers that saw nobody of their path and drove back
        self.returns_reconnected = 0  # rejected drivers that did not get home, out of sight
        self.links_kept = 0  # push movers that found again a link their slot had
        self.rejoined = 0  # robots cut off from the network that drove back by memory
        # push mover -> its last push move by odometry (kept through later wall-following drives,
        # which keep no odometry way: it still leads toward where the network saw it)
        self.ways: dict[int, tuple[float, float]] = {}

    @property
    def margin(self) -> float:
        """How far past first sight a robot that drives to see one again goes (RECONNECT_MARGIN R)."""
        return RECONNECT_MARGIN * self.homing.robot.radius

    def _network(self, but: int, moved: Collection[int] = ()) -> set[int]:
        """The robots of the network a robot may find again: every living one holding a slot,
        but itself and those that `moved`."""
        ep = self.episode
        return {o for o in ep.slot_of if o != but and o not in moved and o not in ep.dead}

    # -- messages -------------------------------------------------------------------------
    def _view(self, rid: int) -> dict[int, float]:
        return dict(self.episode.camera.perceive(rid).bearings)

    def _rotation(self, me: int, mine: Mapping[int, float], other: int, theirs: Mapping[int, float]) -> float:
        """The other's frame against mine from our mutual bearings (0 when we cannot see each
        other: a newcomer leaving a base station is launched in the base robot's frame)."""
        if other in mine and me in theirs:
            return frame_rotation(mine[other], theirs[me])
        return 0.0

    def launch(self, newcomer: int, base_robot: int) -> None:
        """A robot leaves a base station in the base robot's frame (the base launches it so)."""
        w = self.episode.world
        w.set_angle(newcomer, w.angle(base_robot))
        self.launched[newcomer] = base_robot

    # -- the test drive -------------------------------------------------------------------
    def note_start(self, driver: int) -> tuple[dict[int, float], dict[int, dict[int, float]]]:
        """What the driver and the robots around it see of each other as it sets off (every
        test drive, the wall follower's too: the push that refills its slot reads it). Returns
        the driver's view and theirs."""
        ep = self.episode
        own = self._view(driver)
        self.set_off[driver] = own
        around = [o for o in own if o in ep.slot_of and o not in ep.dead]
        views = {o: self._view(o) for o in around}
        self.starts[driver] = StartView(
            own,
            {o: v[driver] for o, v in views.items() if driver in v},
            {o: self._rotation(o, v, driver, own) for o, v in views.items() if driver in v},
        )
        return own, views

    def test_drive(self, exp: Expansion, driver: int, keep_all: bool, from_base: bool) -> DriveResult:
        """Steer the test drive by the planner's bearings and the driver's camera (`guided`)."""
        ep = self.episode
        self.forget_way(driver)  # a drive that cannot set off has no way back
        role = exp.path[-1]
        robot_of = {s: ep.robot_at[s] for s in (*exp.keep, *_slots(exp)) if s in ep.robot_at}
        robot_of[role] = ep.robot_at[role] if from_base else driver
        own, views = self.note_start(driver)

        def message(other: int) -> dict[int, float]:
            theirs = views[other] if other in views else self._view(other)
            rot = self._rotation(driver, own, other, theirs)
            return {**in_frame(theirs, rot), FRAME: rot}

        try:
            brief = brief_for(exp.drive, role, driver, robot_of, own, message, exp.keep, self.homing.reach)
        except KeyError:  # it does not see a robot its drive is defined by (a link the planner
            return DriveResult(DriveStatus.STUCK, 0.0, ())  # still has): it cannot set off
        return guided_drive(self.homing, driver, brief, own, keep_all, leaving=from_base)

    def has_way_back(self, driver: int) -> bool:
        """Did the driver's last drive go by homing, so that odometry kept its way back?"""
        return driver in self.homing.last_displacement

    def forget_way(self, driver: int) -> None:
        """A new drive begins: the way of the driver's last one is not its way back."""
        self.homing.last_displacement.pop(driver, None)

    def go_back(self, driver: int, moved: Collection[int] = ()) -> bool:
        """A rejected driver returns to where it set off: back along its way by odometry, then
        homing on the bearings it saw there (`moved`: robots that have moved since). True if it
        got there."""
        start = self.set_off.pop(driver, {})
        dx, dy = self.homing.last_displacement.pop(driver, (0.0, 0.0))
        still = {k: b for k, b in start.items() if k not in moved and k in self.episode.slot_of}
        goal = HomingGoal(still, math.atan2(-dy, -dx), math.hypot(dx, dy), reckon_first=True)
        end = self.homing.home_all({driver: goal})[driver]
        if not end.arrived:
            self._find_way_back(driver, (dx + end.way[0], dy + end.way[1]), set(still), moved)
        return end.arrived

    def back_into_sight(self, driver: int) -> None:
        """A placed driver that sees no robot of the network drives back along its last guided
        drive (odometry) until it sees one (`_find_way_back`)."""
        away = self.homing.last_displacement.get(driver, (0.0, 0.0))
        self._find_way_back(driver, away, set(), ())

    def _find_way_back(
        self, driver: int, away: tuple[float, float], watch: set[int], moved: Collection[int]
    ) -> None:
        """A driver that did not get home and sees none of the robots it left (`watch`; with none
        left, any robot of the network) drives on toward where it set off, `away` from it by
        odometry, until its camera finds one: where it stops then is its slot, in sight of the
        network, not a robot cut off with open sides all round."""
        watch = watch or self._network(driver, moved)
        if self.episode.camera.look(driver, watch).bearings:
            return
        self.returns_reconnected += 1
        self.homing.back_until(driver, away, watch, self.margin)

    def seek_network(self, rid: int, bearing: float, watch: Collection[int], attempt: int) -> bool:
        """A robot cut off from the network looks for it (`reconnect.rejoin`): first along
        `bearing` (own frame), at most r_v; then back along the way of its last move (odometry),
        which started in the network's sight if the move is what cut it off. Either way it goes
        until it sees one of `watch`, and back to where it began if it never does."""
        self.rejoined += 1
        if attempt == 1:
            return self.homing.seek(rid, bearing, self.homing.visibility, watch, (), self.margin)
        way = self.ways.get(rid, self.homing.last_displacement.get(rid, (0.0, 0.0)))
        return self.homing.back_until(rid, way, watch, self.margin, undo=True)

    # -- the push -------------------------------------------------------------------------
    def push(
        self,
        movers: list[int],
        dest: list[int],
        froms: list[int],
        drivers: Collection[int],
        leaving: Collection[int],
    ) -> dict[int, bool]:
        """Every mover homes on the bearings its predecessor measured in the slot it takes:
        `froms[k]` is the slot movers[k] leaves, `dest[k]` the one it takes; `drivers` are the
        robots that test-drove this step (their views are those of when they set off)."""
        ep = self.episode
        moving = set(movers) | set(drivers)
        ahead = {d: ep.robot_at[d] for d in dest}
        truth = {r: ep.slot_pos[d] for r, d in zip(movers, dest, strict=True)}  # for the record only
        goals: dict[int, HomingGoal] = {}
        for r, d, f in zip(movers, dest, froms, strict=True):
            q = ahead[d]
            # one look each, which the length and the goal share (a driver's view is its start's)
            mine, theirs = self._view(r), ({} if q in self.starts else self._view(q))
            length = self._link_length(r, q, f, d, mine, theirs)
            goal = self._goal(r, q, moving | {r, q}, length, mine, theirs)
            if goal is None:
                self.lost += 1
            else:
                goals[r] = goal
        ends = self.homing.home_all(goals, leaving)
        for r in set(movers) - goals.keys():  # it knows nothing of its goal: it stays
            ends[r] = HomingEnd(False, False, 0.0)
            if r in leaving:
                self.homing.release_by_odometry(r, force=True)
        self._reconnect(movers, dest, froms, ahead, ends)
        self._keep_links(goals, ends, self._behind(movers, dest, froms))
        self.ways.update((r, e.way) for r, e in ends.items())
        for r, d, f in zip(movers, dest, froms, strict=True):
            self.dead_reckoned += not ends[r].by_landmarks
            # dead reckoning on the nominal link measures nothing: it drove the length it assumed
            if ends[r].arrived and (ends[r].by_landmarks or goals[r].length is not None):
                self.lengths[frozenset((f, d))] = ends[r].travelled
            self.errors.append(math.dist(ep.world.position(r), truth[r]))
        self.starts.clear()
        return {r: e.arrived for r, e in ends.items()}

    def _reconnect(
        self,
        movers: list[int],
        dest: list[int],
        froms: list[int],
        ahead: Mapping[int, int],
        ends: Mapping[int, HomingEnd],
    ) -> None:
        """A mover that, the push over, does not see the robot behind it on its path (the one
        that took the slot it left, or its base robot: a file of robots dead-reckoned apart,
        collinear landmarks do not fix a place, 7.2.2) drives back along its way by odometry
        until it sees it again. Movers are reconnected from the base end, so the chain to the
        base station holds link by link (a mover left short of the one ahead is found by it).
        One that never finds it goes forward again to where the push put it, unless it sees no
        robot there at all (a dead-reckoned move past a wall's corner): then it backs off until
        it sees any robot of the network."""
        for r, behind in self._behind(movers, dest, froms).items():
            watch = {behind}
            if self.episode.camera.look(r, watch).bearings:
                continue
            self.reconnected += 1
            if self.homing.back_until(r, ends[r].way, watch, self.margin, undo=True):
                continue
            network = self._network(r)  # where the push put it it sees nobody at all: back to any
            if not self.episode.camera.look(r, network).bearings:
                self.homing.back_until(r, ends[r].way, network, self.margin)

    def _behind(self, movers: list[int], dest: list[int], froms: list[int]) -> dict[int, int]:
        """Each mover's robot behind it on its path: the one that took the slot it left, or the
        robot still there (its base robot); movers with none living are left out."""
        ep = self.episode
        taker = {d: r for r, d in zip(movers, dest, strict=True)}
        out = {}
        for r, f in zip(movers, froms, strict=True):
            behind = taker.get(f, ep.robot_at.get(f))
            if behind is not None and behind not in ep.dead:
                out[r] = behind
        return out

    def _keep_links(
        self, goals: Mapping[int, HomingGoal], ends: Mapping[int, HomingEnd], behind: Mapping[int, int]
    ) -> None:
        """A mover that, the push over, does not see a landmark its predecessor saw from the slot
        (a link near r_v, or past a wall's corner, that a few millimetres of homing error broke:
        for the robots behind that link it may be their only one into the network) drives
        slowly toward where that landmark was wanted, at most R, until it sees it; it undoes the
        move if it never does or if the move costs it a landmark it saw."""
        ep = self.episode
        for r, goal in goals.items():
            wanted = {k for k in goal.desired if k in ep.slot_of and k not in ep.dead}
            seen = set(ep.camera.look(r, wanted).bearings)
            lost = sorted(wanted - seen)
            if not lost:
                continue
            if r in behind:  # the link to the base side, which `_reconnect` made good, holds too
                seen |= set(ep.camera.look(r, {behind[r]}).bearings)
            turn = goal.turn if ends[r].arrived else 0.0  # it took on the frame it was given
            self.links_kept += self.homing.seek(
                r,
                wrap_angle(goal.desired[lost[0]] - turn),
                KEEP_REACH * self.homing.robot.radius,
                {lost[0]},
                seen,
                self.margin,
            )

    def _link_length(
        self, r: int, q: int, f: int, d: int, mine: Mapping[int, float], theirs: Mapping[int, float]
    ) -> float | None:
        """The length of link f-d that mover r (in f) drives to predecessor q's slot d: as odometry
        last measured it, or else from a triangle r-q-k whose other side k-f or k-d odometry
        measured, its angles at r and q from their bearings (law of sines; the median of every
        such triangle not too flat; `mine`, `theirs`: r's and q's views now). None when neither
        is known: the nominal link is assumed."""
        known = self.lengths.get(frozenset((f, d)))
        if known is not None or q in self.starts:
            return known
        if q not in mine or r not in theirs:
            return None
        estimates = []
        for k in sorted((set(mine) & set(theirs)) - {r, q}):
            sk = self.episode.slot_of.get(k)
            if sk is None:
                continue
            at_r = abs(wrap_angle(mine[q] - mine[k]))
            at_q = abs(wrap_angle(theirs[r] - theirs[k]))
            for side, near, far in ((frozenset((f, sk)), at_r, at_q), (frozenset((d, sk)), at_q, at_r)):
                if side in self.lengths:
                    est = side_by_sines(near, far, self.lengths[side])
                    if est is not None:
                        estimates.append(est)
        return statistics.median(estimates) if estimates else None

    def _goal(
        self,
        r: int,
        q: int,
        exclude: set[int],
        length: float | None,
        mine: Mapping[int, float],
        now: Mapping[int, float],
    ) -> HomingGoal | None:
        """Mover r's goal: predecessor q's view (`now`, or when it set off as a driver), turned
        into r's frame (`mine`: r's view); landmarks are robots that stand still and hold a slot.
        None when r and q did not see each other: r cannot turn q's bearings into its own frame."""
        ep = self.episode
        start = self.starts.get(q)
        theirs: Mapping[int, float]
        if start is not None:  # q test-drove this step: r saw it set off (or r's base robot did)
            theirs = start.view
            who = r if r in start.rotation else self.launched.get(r, r)
            if who not in start.rotation:
                return None
            rot, heading = start.rotation[who], start.to_driver[who]
        else:
            theirs = now
            if q not in mine or r not in theirs:
                return None
            rot = self._rotation(r, mine, q, theirs)
            heading = mine[q]
        landmarks = {
            k: b for k, b in theirs.items() if k not in exclude and k in ep.slot_of and k not in ep.dead
        }
        return HomingGoal(in_frame(landmarks, rot), heading, length, rot)

    def record(self, where: Point, ideal: Point) -> None:
        """Ground truth: a homing placement ended at `where`; the ideal controller's was `ideal`."""
        self.errors.append(math.dist(where, ideal))

    def figures(self) -> dict[str, float | int]:
        """The state's homing figures: placement error against the ideal (mean, max, count)
        and the push movers that went by dead reckoning."""
        errs = self.errors
        return {
            "placement_error_mean": round(sum(errs) / len(errs), 6) if errs else 0.0,
            "placement_error_max": round(max(errs), 6) if errs else 0.0,
            "placements_measured": len(errs),
            "dead_reckoned": self.dead_reckoned,
            "homing_lost": self.lost,
            "reconnected": self.reconnected,
            "returns_reconnected": self.returns_reconnected,
            "links_kept": self.links_kept,
            "rejoined": self.rejoined,
        }


def _slots(exp: Expansion) -> tuple[int, ...]:
    """The slots the expansion's drive names."""
    d = exp.drive
    return tuple(
        x for x in (getattr(d, "i", None), getattr(d, "j", None), getattr(d, "k", None)) if x is not None
    )
