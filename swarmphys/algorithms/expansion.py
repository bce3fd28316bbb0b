"""One expansion at a time (Algorithm 1, 8.1.2-8.1.4): the fence test of the slots whose
neighbourhood changed, the queue of open items, the drive each asks for, and what a drive's
outcome teaches (a side tried once stays closed; retries and second chances, swarmphys).

`CoveragePlanner` (in `coverage`) adds the steps of several base stations.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

from swarmphys.algorithms.fence import edge_kinds as classify_edges
from swarmphys.algorithms.fence import thesis_obstacle
from swarmphys.algorithms.followed import FollowedWalls
from swarmphys.algorithms.gaps import gap_bearing, gap_items
from swarmphys.algorithms.hops import repair_after_loss
from swarmphys.algorithms.items import EdgeItem, Expansion, GapItem, Item, Outcome
from swarmphys.algorithms.network import SlotNetwork
from swarmphys.algorithms.open_items import OpenItems
from swarmphys.algorithms.placement import (
    BisectorDrive,
    Drive,
    RayDrive,
    edge_drive_swarmphys,
    edge_drive_thesis,
)
from swarmphys.algorithms.rips import fence_subcomplex, is_fictitious_exception, uncovered_sides
from swarmphys.algorithms.screen import watched
from swarmphys.scenario.spec import RULES, Rules

__all__ = ["ExpansionPlanner"]


class ExpansionPlanner(SlotNetwork):
    """Chooses the next expansion from bearings, neighbour ids and touch events only, one at a
    time (see `CoveragePlanner` for the arguments)."""

    def __init__(
        self,
        rules: Rules = "swarmphys",
        directions: int = 8,
        seed: int = 1,
        incremental: bool = True,
        angle_tol: float = 1e-9,
        frontier_only: bool = False,
        second_chances: bool = True,
        screen: bool = False,
        followed: tuple[float, float] | None = None,
    ) -> None:
        if rules not in RULES:
            raise ValueError(f"rules must be one of {RULES}, got {rules!r}")
        super().__init__(seed, incremental)
        self.rules = rules
        self.second_chances = second_chances and rules == "swarmphys"
        self.screen = screen  # skip second chances along walls watched both ways (`screen.watched`)
        self.screened = 0  # second chances skipped by the screen
        # the walls each slot's robot followed (`followed`: the wall follower's give-up distance
        # and the stall tolerance, metres): a second chance along one of them closes unrun
        self.followed = None if followed is None else FollowedWalls(*followed)
        self.directions = int(directions)
        self.closed: set[Item] = set()
        self._uncovered: dict[tuple[int, int], tuple[int, ...]] = {}  # edge -> its uncovered sides
        self._open = OpenItems()  # queued items, second chances, stranded items
        # second chances whose drive met another of its step, or whose push could not run: they
        # lead a step of second chances, never join one as an extra (`_more_second_chances`)
        self.deferred: set[Item] = set()
        self.put_off = 0  # drives of second chances judged at a later step instead (`defer`)
        self._gap_dirty: set[int] = set()  # slots whose gap probes may have changed
        self.cycle = 0
        self.tol = angle_tol  # angles closer than this to 0 or pi are degenerate (noisy bearings)
        self.frontier_only = frontier_only  # fictitious exceptions skip the fence test (8.1.4)
        self.computing: set[int] = set()  # slots that ran a fence test since the caller last cleared it
        self.full_checks = 0
        self._unchecked = 0  # fence tests skipped, slots dropped since the last whole-graph check
        self.made_by: dict[int, Item] = {}  # slot -> the item whose expansion created it

    # -- network bookkeeping ---------------------------------------------------------------
    def new_slot(self, base: bool = False) -> int:
        """A new place of the network (a base station's: hop 0, 7.1.1); its id."""
        sid = super().new_slot(base)
        self._gap_dirty.add(sid)
        return sid

    def observe(self, views: Mapping[int, Mapping[int, float]]) -> None:
        """New perceptions (slot -> {neighbour slot: bearing}) of every slot whose view changed.

        A link stands only while both ends report it; slots not in `views` keep their old view.
        """
        b = self.b
        removed, added = self._update_links(views)
        self._repair_hops(removed, added, views.keys())
        if self.incremental and self._open.has_stranded():
            self._requeue_stranded()  # a base station may reach their drivers again
        touched = set(views)
        for s in views:
            touched.update(b[s])
        self._gap_dirty.update(touched)
        if self.incremental:
            for s, n in removed:
                self._uncovered.pop((min(s, n), max(s, n)), None)
            for s in views:
                for n in b[s]:
                    self._classify(s, n)

    def record_walls(self, slot: int, touch_bearings: Iterable[float]) -> None:
        """Remember wall touches of the robot in `slot`, relative to a neighbour, so the robot
        that takes the slot over next inherits them (thesis obstacle rule, 8.1.2)."""
        bs = self.b[slot]
        if not bs:
            return
        self.wall_memory[slot] += [{r: t - br for r, br in bs.items()} for t in touch_bearings]
        for n in bs:  # sides these touches close are obstacles now, not fence
            a, c = min(slot, n), max(slot, n)
            for side in uncovered_sides(self.b, a, c, self.tol):
                if self.is_obstacle(a, c, side):
                    self.closed.add(EdgeItem(a, c, side))

    # -- fence classification (8.1.2) ------------------------------------------------------
    def _classify(self, s: int, n: int) -> None:
        a, c = (s, n) if s < n else (n, s)
        if self.frontier_only and self._exception(a, c):
            self._uncovered.pop((a, c), None)
            self._unchecked += 1
            return
        self.computing.update((a, c))
        unc = tuple(uncovered_sides(self.b, a, c, self.tol))
        self._uncovered[(a, c)] = unc
        for side in unc:
            item = EdgeItem(a, c, side)
            if item in self.closed or self._open.pending(item):
                continue
            if self.is_obstacle(a, c, side):
                self.closed.add(item)
                continue
            self._push(item)

    def is_obstacle(self, a: int, c: int, side: int) -> bool:
        """Is side `side` of edge {a, c} (a < c) an obstacle side rather than fence (8.1.2):
        tried and found blocked, or (thesis) one whose robots both touch a wall there?"""
        return EdgeItem(a, c, side) in self.closed or (
            self.rules == "thesis" and thesis_obstacle(self.b, self.wall_memory, a, c, side)
        )

    def _driver(self, item: Item) -> int:
        return self._open.driver(item, self.hop)

    def _push(self, item: Item, kind: int = 0) -> None:
        self._open.push(item, self.hop, kind)

    def _push_later(self, item: Item) -> None:
        self._open.push_later(item, self.hop)

    def _requeue_stranded(self) -> None:
        self._open.requeue_stranded(self.hop, self.closed)

    def stranded(self) -> int:
        """Open items whose robots no base station can reach (the network is split)."""
        return self._open.stranded_count()

    def held_items(self) -> list[Item]:
        """Every item held for later: queued (stale entries too), waiting for its second chance,
        or stranded (its driver cut off from every base station)."""
        held = self._open
        return [*held.queued_items(), *held.waiting_items(), *held.stranded_items()]

    def _full_recompute(self) -> None:
        """Baseline: rebuild hops, fence and queue from scratch (cost grows with the swarm)."""
        self._bfs_hops()
        self._open.clear()
        fs = fence_subcomplex(self.b, self.is_obstacle, tol=self.tol)  # Algorithm 3 over the whole network
        self._uncovered = {}
        for a, c, side in sorted(fs.fence | fs.obstacle):
            self._uncovered[(a, c)] = (*self._uncovered.get((a, c), ()), side)
        for a, c, side in sorted(fs.fence):
            if not self._open.second_chance_given(EdgeItem(a, c, side)):  # waiting for it
                self._push(EdgeItem(a, c, side))
        self.closed.update(EdgeItem(*o) for o in fs.obstacle)
        self._gap_dirty = set(self.b)

    # -- gaps: expansion from {i} in F0 -----------------------------------------------------
    def _gap_items(self, node: int) -> list[GapItem]:
        return gap_items(self.b, node, self.directions, self.rules == "thesis", self.tol)

    def _refill_gaps(self) -> None:
        for node in sorted(self._gap_dirty):
            if node in self.b:
                for item in self._gap_items(node):
                    if item not in self.closed and not self._open.pending(item):
                        self._push(item, kind=1)
        self._gap_dirty.clear()

    # -- choosing the next expansion --------------------------------------------------------
    def _still_open(self, item: Item) -> bool:
        if item in self.closed:
            return False
        if isinstance(item, EdgeItem):
            if item.a not in self.b or item.b not in self.b[item.a]:  # a slot left (removed, failed)
                return False
            if self.is_obstacle(item.a, item.b, item.side):
                self.closed.add(item)  # (thesis) its robots have touched a wall since it was queued
                return False
            return item.side in uncovered_sides(self.b, item.a, item.b, self.tol)
        if item.node not in self.b:
            return False
        return item in self._gap_items(item.node)

    def next_expansion(self) -> Expansion | None:
        """The open fence side nearest a base station in hops (ties: first found); when no fence
        side is open, the lone-direction probes of angular gaps (F0) are queued, and from then on
        probes and fence sides come in hop order (a fence side first at equal hops; the baseline
        re-queues probes only when no fence side is open); None when nothing is open: coverage is
        complete by the algorithm's own verdict (see `stranded`)."""
        self.cycle += 1
        if not self.incremental:
            self._full_recompute()
        for attempt in range(2):
            got = self._open.pop_open(self.hop, self._still_open)
            if got is not None:
                return self._expansion(got[0][3], got[1])
            if attempt == 0:
                self._refill_gaps()
        return self._second_chance()

    def _expansion(self, item: Item, driver: int) -> Expansion:
        b = self.b
        if isinstance(item, GapItem):
            drive: Drive = RayDrive(item.node, gap_bearing(b, self._d0, item, self.directions))
            keep: tuple[int, ...] = (item.node,)
        else:
            rule = edge_drive_swarmphys if self.rules == "swarmphys" else edge_drive_thesis
            drive = rule(b, item.a, item.b, item.side)
            keep = (drive.i, drive.j, drive.k) if isinstance(drive, BisectorDrive) else (item.a, item.b)
        # An item's first drives stop at the first wall contact, as the rules always were; its
        # second chance follows the wall on as it deflected the robot, then the other way round.
        hand = self._open.hand(item)
        also = (
            ()
            if self.followed is None or not hand
            else self.followed.also(item, driver, self._waiting_at(driver))
        )
        return Expansion(item, self.path_to(driver), drive, keep, hand, also)

    def _waiting_at(self, slot: int) -> Callable[[Item], bool]:
        """Is an item waiting for its second chance (given one, not yet tried), driven from
        `slot`? (A fence side's driver is its end nearer a base in hops, which can change.)"""

        def waiting(item: Item) -> bool:
            return (
                item not in self.closed
                and self._open.second_chance_given(item)
                and self._driver(item) == slot
            )

        return waiting

    def accepts(self, outcome: Outcome, exp: Expansion | None = None) -> bool:
        """Does the drive's end become a new slot? (thesis: wherever the body stopped, if there is
        room, 7.4; swarmphys: only a drive that neither a wall nor a robot stopped, or a second
        chance that ends where no robot but its own links sees it: the frontier of coverage)."""
        if not outcome.room:
            return False
        if self.rules == "thesis":
            return True
        if exp is None or not self._open.second_chance_given(exp.item):
            return outcome.status in ("arrived", "sight")
        # A second chance slid along and followed walls, and went on while any robot of the
        # network still saw it. It stopped where that last link was about to break: no robot
        # sees that place (sight and coverage share r_v and walls), so free space just beyond
        # it is covered by nobody: a robot is needed there. Or it reached its goal (it went
        # round the obstacle): a robot there if no robot but those it was sent from sees it.
        # Anywhere else it saw some robot all the time, and so was in covered space: no robot,
        # which keeps open rooms free of rows of wall robots.
        if not outcome.seen:
            return False  # it would be cut off from the network
        if outcome.status == "sight":
            return True
        return outcome.status == "arrived" and set(outcome.seen) <= set(exp.keep)

    def close(self, item: Item) -> None:
        """A tried item stays closed for good (the termination guarantee)."""
        self.closed.add(item)

    def reject(self, item: Item, outcome: Outcome) -> None:
        """A drive that did not become a slot closes its item, except that (swarmphys) a fence side
        whose first driver had no room at all is tried once more from its other end (a wall end
        right beside one robot need not block the other), and an item whose drive a wall
        stopped gets a second chance once nothing else is open: a drive that follows the wall
        one way round, then the other (`_second_chance`). So an item costs at most three
        drives. The thesis rules close the item at once."""
        if self.rules == "thesis":
            self.closed.add(item)
            return
        hand = self._open.hand(item)
        if hand == 0 and isinstance(item, EdgeItem) and not outcome.room and not self._open.retried(item):
            first = self._driver(item)
            other = item.b if first == item.a else item.a
            if other in self.hop:
                self._open.retry_from(item, other, self.hop)
                return
        # Beyond the thesis (its 9.3 narrow passages, left as future work in 11.2): closing an
        # item whatever a probe hits stops coverage at the first corridor wall, door frame or
        # piece of furniture, so a wall-stopped item waits for a wall-following second chance.
        if hand == 0 and outcome.status == "wall" and self.second_chances:
            if self.screen and watched(outcome):
                self.screened += 1
                self.closed.add(item)
                return
            if self._followed_already(item, outcome):
                self.closed.add(item)  # its robot followed all that wall already
                return
            self._open.give_second_chance(item, self.hop)
            return
        self.closed.add(item)
        if hand != 0 and self.followed is not None and outcome.trace is not None:
            slot = self._driver(item)
            done = self.followed.followed(slot, outcome.trace, self._waiting_at(slot))
            if done:  # their robot has now followed all their walls: they close unrun
                self.closed.update(done)
                self._open.remove_later(done)

    def _followed_already(self, item: Item, outcome: Outcome) -> bool:
        """(walls followed) Record where a wall stopped `item`'s first drive; True when its
        robot has already followed all the wall its second chance would follow."""
        mem, trace = self.followed, outcome.trace
        return mem is not None and trace is not None and mem.stalled(item, self._driver(item), trace)

    def defer(self, item: Item) -> bool:
        """A second chance whose drive met another drive of its step (chosen apart, but wall
        followers go on along walls): it waits for its turn again, once; False the second time
        (then it is judged as it ended)."""
        if item in self.deferred:
            return False
        self.deferred.add(item)
        self.put_off += 1
        self._push_later(item)
        return True

    def _second_chance(self) -> Expansion | None:
        """The nearest item waiting for its second chance that is still open, if any."""
        while (item := self._open.pop_later()) is not None:
            d = self._driver(item)
            if not self._still_open(item):
                self.closed.add(item)  # covered meanwhile
                continue
            if d not in self.hop:  # cut off from every base station: it waits, as first drives do
                self._open.strand(d, item)
                continue
            return self._expansion(item, d)
        return None

    # -- what the renderer shows ------------------------------------------------------------
    def edge_kinds(self) -> dict[tuple[int, int], int]:
        """Kind of every edge: fence (open side), obstacle (closed side), frozen (a fictitious
        exception of 8.1.4: both ends at most f_distance - 2 hops from a base) or normal."""
        return classify_edges(self.b, self._uncovered, self.closed, self.hop, self.f_distance(), self.tol)

    def open_items(self) -> int:
        """Items queued or waiting for their second chance."""
        return self._open.open_count()

    # -- slots that leave, the forgetting factor (8.1.3, 8.1.4) ----------------------------
    def f_distance(self) -> int:
        """8.1.4's f_distance: hops from a base to the nearest open fence item (the queue's head;
        a stale head can only make it smaller, i.e. fewer exceptions)."""
        return self._open.head_hops()

    def _exception(self, a: int, c: int) -> bool:
        """A fictitious exception (8.1.4): both ends at most f_distance - 2 hops from a base."""
        hop = self.hop
        return a in hop and c in hop and is_fictitious_exception(hop[a], hop[c], self.f_distance())

    def drop_slot(self, s: int, reopen: bool = False) -> None:
        """Slot s has left the network (its robot was removed as redundant, or it failed and
        stopped answering): its neighbours drop their links, hop labels are repaired locally and
        the edges among its neighbours are tested again (frontier-only: exceptions are not).
        With `reopen` (a failure) the item whose expansion made the slot may be tried again: it
        was closed because the slot filled it, and the slot is gone. Base-station slots never
        leave (7.1.1)."""
        if s in self.bases:
            raise ValueError(f"slot {s} is a base station: it cannot leave")
        made = self.made_by.pop(s, None)
        if reopen and self.followed is not None:
            self.followed.forget()  # a robot failed: a wall once seen all along may not be now
        if reopen and made is not None:
            self.closed.discard(made)
            self._open.forget_second_chance(made)  # its slot is gone: its drives start afresh
            node = made.node if isinstance(made, GapItem) else made.a
            self._gap_dirty.add(node)
        ns = self._forget(s)
        for n in ns:
            self._uncovered.pop((min(s, n), max(s, n)), None)
        self._gap_dirty.discard(s)
        self._gap_dirty.update(ns)
        self._open.drop_stranded(s)  # every item it drove involves it: gone with it
        self._unchecked += 1
        if not self.incremental:
            self.hop.pop(s, None)
            return
        repair_after_loss(self.b, self.hop, self.bases, s, ns)
        if self._open.has_stranded():
            self._requeue_stranded()
        members = set(ns)
        for n in ns:
            for m in self.b[n]:
                if m in members and n < m:
                    self._classify(n, m)

    def full_check(self) -> int:
        """The periodic whole-graph fence check (8.1.4): every edge is tested, exceptions too, so
        a hole the frontier-only computation skipped (a robot that failed far from the frontier)
        is found. Returns how many items it opened. When no test was skipped and no slot left
        since the last check, the incremental fence is exact and there is nothing to find."""
        if not self._unchecked:
            return 0
        self._unchecked = 0
        self.full_checks += 1
        before = self._open.queued_count()
        fs = fence_subcomplex(self.b, self.is_obstacle, tol=self.tol)
        self.closed.update(EdgeItem(*o) for o in fs.obstacle)
        for a, c, side in sorted(fs.fence):
            item = EdgeItem(a, c, side)
            if item not in self.closed and not self._open.pending(item):
                self._push(item)
        self._gap_dirty.update(self.b)
        self.computing.update(self.b)
        return self._open.queued_count() - before

    def retract(self, slot: int, item: Item) -> None:
        """An accepted drive whose push cannot run this step (every path to its driver's slot
        comes near another push): its new slot, perceived by nobody yet, is given up and its item
        is open again. The step still made progress: its first expansion is never retracted."""
        if self.b.pop(slot):
            raise ValueError(f"slot {slot} has links: it was perceived and cannot be retracted")
        self.wall_memory.pop(slot, None)
        self._d0.pop(slot, None)
        self._gap_dirty.discard(slot)
        self.made_by.pop(slot, None)
        self.closed.discard(item)
        if self._open.second_chance_given(item):  # a second chance: it waits for its turn again,
            self._push_later(item)  # to lead a step (never an extra one: never retracted twice)
            self.deferred.add(item)
        else:
            self._push(item, kind=1 if isinstance(item, GapItem) else 0)
