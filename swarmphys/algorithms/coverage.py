"""The coverage planner (Algorithm 1, 8.1): fence, shortest path and the next expansion.

The planner works on *slots*: the places of the network. A push moves every robot on the
path one slot forward, so slots persist while the robots in them change; what a slot has
learned (which of its sides were tried and found blocked) is handed from the robot that
leaves it to the one that arrives. That hand-over is what makes termination certain: a side
tried once stays closed, so every cycle either adds a slot or closes an item for good (a fence
side blocked at once may first be retried from its other end, and under the swarmphys rules an
item a wall stopped gets one second chance, a wall-following drive: at most three tries).

Incremental by default: only slots whose neighbourhood changed are re-examined, hop labels
are repaired locally and open fence sides wait in a priority queue, so the work per placed
robot does not grow with the swarm. `incremental=False` recomputes everything every cycle
(the baseline the benchmarks compare against).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections import deque
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, replace

import networkx as nx
import numpy as np

from swarmphys.algorithms.hops import repair_after_loss
from swarmphys.algorithms.placement import (
    BisectorDrive,
    Drive,
    RayDrive,
    edge_drive_swarmphys,
    edge_drive_thesis,
)
from swarmphys.algorithms.rips import (
    angular_gaps,
    ccw_angle,
    fence_subcomplex,
    is_fictitious_exception,
    uncovered_sides,
)
from swarmphys.snapshot import EdgeKind
from swarmphys.world.sensing import wrap_angle

__all__ = ["RULES", "SOURCE_PROTOCOLS", "CoveragePlanner", "EdgeItem", "Expansion", "GapItem", "Outcome"]

RULES = ("swarmphys", "thesis")
# How several base stations share the work of a step (8.1.5): "closest" is the thesis's (each
# base deploys only items closest to it in hops), "share" lets a base with no item of its own
# take one too (`CoveragePlanner.next_round`). Unset, the swarmphys rules share.
SOURCE_PROTOCOLS = ("share", "closest")
_TWO_PI = 2.0 * math.pi
# A lone-direction probe is not sent within this angle of a neighbour: the apex probes of the
# two bounding edges have already looked there (their apex lies 60-90 deg off the edge).
GAP_EXCLUSION = math.radians(80.0)
# The thesis expands from {i} in F0 only for a robot not attached to a fence edge, e.g. the end
# of a single file in a narrow passage (8.1.4): a gap of at least 240 degrees around it.
THESIS_LONE_GAP = 4.0 * math.pi / 3.0
# (swarmphys) The screen of second chances (`_watched`): a first drive a wall stopped head on
# (the touch ring's normal within SCREEN_HEAD_ON of the goal's bearing; 8 sensors resolve it to
# 22.5 degrees) with a robot of the network, or the place it started from, seen within
# SCREEN_ANGLE of each of the wall's two directions gets no second chance.
SCREEN_HEAD_ON = math.radians(25.0)
SCREEN_ANGLE = math.radians(75.0)


@dataclass(frozen=True, order=True)
class EdgeItem:
    """Side `side` (+1 left of a->b, a < b) of the 1-simplex {a, b}: a fence side (F1)."""

    a: int
    b: int
    side: int


@dataclass(frozen=True, order=True)
class GapItem:
    """Direction m * 2 pi / N_a counter-clockwise from neighbour `ref` (or from a random start
    when the node has no neighbour) out of node `node`: expansion from {i} in F0 (8.1.4)."""

    node: int
    ref: int
    m: int


Item = EdgeItem | GapItem


@dataclass(frozen=True)
class Expansion:
    """One deployment the planner asks for: drive `drive`, then push along `path`."""

    item: Item
    path: tuple[int, ...]  # slots from a base station to the driver's slot
    drive: Drive
    keep: tuple[int, ...]  # slots whose links must hold during the drive
    follow: int = 0  # swarmphys: follow a wall that holds the drive short (+1 on the left, -1 right)


@dataclass(frozen=True)
class Outcome:
    """How a drive ended, as the robot's own sensors tell it."""

    status: str  # "arrived", "wall", "robot", "sight" (a link was about to break) or "stuck"
    room: bool  # the body left its start by at least two diameters (room for a new robot, 7.4)
    wall_touches: tuple[float, ...] = ()  # touch-sensor bearings (driver frame) that hit a wall
    stalled: bool = False  # (a second chance) a wall held the drive short of its goal
    seen: tuple[int, ...] = ()  # (a second chance) slots it sees at the end (robots; the place it left)
    # (a first drive a wall stopped; all in the driver's frame where it stopped) the robots it sees
    # there (slot, bearing), and the bearings of its goal and of the place it started from (odometry)
    view: tuple[tuple[int, float], ...] = ()
    goal: float | None = None
    home: float | None = None


class CoveragePlanner:
    """Chooses the next expansion from bearings, neighbour ids and touch events only."""

    def __init__(
        self,
        rules: str = "swarmphys",
        directions: int = 8,
        seed: int = 1,
        incremental: bool = True,
        angle_tol: float = 1e-9,
        frontier_only: bool = False,
        protocol: str | None = None,
        second_chances: bool = True,
        screen: bool = False,
    ) -> None:
        if rules not in RULES:
            raise ValueError(f"rules must be one of {RULES}, got {rules!r}")
        protocol = protocol or ("share" if rules == "swarmphys" else "closest")
        if protocol not in SOURCE_PROTOCOLS:
            raise ValueError(f"protocol must be one of {SOURCE_PROTOCOLS}, got {protocol!r}")
        self.rules = rules
        self.protocol = protocol
        self.second_chances = second_chances and rules == "swarmphys"
        self.screen = screen  # skip second chances along walls watched both ways (`_watched`)
        self.screened = 0  # second chances skipped by the screen
        self.directions = int(directions)
        self.incremental = incremental
        self._rng = np.random.default_rng(seed)
        self.b: dict[int, dict[int, float]] = {}  # slot -> {neighbour slot: bearing}
        self.wall_memory: dict[int, list[dict[int, float]]] = {}  # slot -> per touch {ref: offset}
        self.bases: set[int] = set()
        self.hop: dict[int, int] = {}
        self.closed: set[Item] = set()
        self._uncovered: dict[tuple[int, int], tuple[int, ...]] = {}
        self._d0: dict[int, float] = {}
        self._heap: list[tuple[int, int, int, Item]] = []
        self._queued: set[Item] = set()
        self._gap_dirty: set[int] = set()
        self._alt: dict[EdgeItem, int] = {}  # fence sides retried from their other end
        self._hand: dict[Item, int] = {}  # items given their second chance -> wall-following hand
        self._later: list[tuple[float, int, Item]] = []  # second chances, nearest a base first
        self._stranded: dict[int, set[Item]] = {}  # driver slot cut off from every base -> items
        self._seq = itertools.count()
        self._ids = itertools.count(1)
        self.cycle = 0
        self.full_recomputes = 0
        self.tol = angle_tol  # angles closer than this to 0 or pi are degenerate (noisy bearings)
        self.frontier_only = frontier_only  # fictitious exceptions skip the fence test (8.1.4)
        self.computing: set[int] = set()  # slots that ran a fence test since the caller last cleared it
        self.full_checks = 0
        self._unchecked = 0  # fence tests skipped, slots dropped since the last whole-graph check
        self.made_by: dict[int, Item] = {}  # slot -> the item whose expansion created it

    # -- network bookkeeping ---------------------------------------------------------------
    def new_slot(self, base: bool = False) -> int:
        sid = next(self._ids)
        self.b[sid] = {}
        self.wall_memory[sid] = []
        self._d0[sid] = float(self._rng.uniform(0.0, _TWO_PI))
        if base:
            self.bases.add(sid)
            self.hop[sid] = 0
        self._gap_dirty.add(sid)
        return sid

    def graph(self) -> nx.Graph[int]:
        g: nx.Graph[int] = nx.Graph()
        g.add_nodes_from(self.b)
        g.add_edges_from((a, c) for a, ns in self.b.items() for c in ns if a < c)
        return g

    def observe(self, views: Mapping[int, Mapping[int, float]]) -> None:
        """New perceptions (slot -> {neighbour slot: bearing}) of every slot whose view changed.

        A link stands only while both ends report it; slots not in `views` keep their old view.
        """
        b = self.b
        removed, added = [], []
        for s, view in views.items():
            new = {n: float(x) for n, x in view.items() if n in b and n != s}
            removed += [(s, n) for n in b[s].keys() - new.keys()]
            added += [(s, n) for n in new.keys() - b[s].keys()]
            b[s] = new
        for s, n in removed:
            if n not in views:
                b[n].pop(s, None)
        for s in views:
            for n in [n for n in b[s] if s not in b[n]]:
                del b[s][n]  # the other end did not confirm the link
                removed.append((s, n))
        added = [(s, n) for s, n in added if n in b[s]]
        self._repair_hops(removed, added, views.keys())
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
                if self._is_obstacle(a, c, side):
                    self.closed.add(EdgeItem(a, c, side))

    def _wall_dirs(self, slot: int) -> list[float]:
        bs = self.b[slot]
        out = []
        for memo in self.wall_memory[slot]:  # each touch, relative to every neighbour it had
            ref = next((r for r in memo if r in bs), None)
            if ref is not None:
                out.append(bs[ref] + memo[ref])
        return out

    # -- hop labels (shortest path from the nearest base, 8.1.4) ---------------------------
    def _repair_hops(self, removed: list, added: list, changed: Iterable[int]) -> None:
        if not self.incremental:
            return
        hop = self.hop
        if any(self._orphaned(a, c) for a, c in removed):
            self._bfs_hops()
            self._requeue_stranded()
            return
        seeds = [s for s in changed if s not in hop] + [x for e in added for x in e]
        for s in seeds:
            if s not in hop:
                known = [hop[n] for n in self.b[s] if n in hop]
                if known:
                    hop[s] = min(known) + 1
        queue = deque(s for s in seeds if s in hop)
        while queue:
            s = queue.popleft()
            for n in self.b[s]:
                if hop.get(n, math.inf) > hop[s] + 1:
                    hop[n] = hop[s] + 1
                    queue.append(n)
        if self._stranded:
            self._requeue_stranded()

    def _orphaned(self, a: int, c: int) -> bool:
        """Did losing link a-c leave the farther end without a neighbour one hop nearer a base?"""
        hop = self.hop
        if a not in hop or c not in hop or abs(hop[a] - hop[c]) != 1:
            return False
        child = a if hop[a] > hop[c] else c
        return not any(hop.get(n) == hop[child] - 1 for n in self.b[child])

    def _bfs_hops(self) -> None:
        self.full_recomputes += 1
        lengths = nx.multi_source_dijkstra_path_length(self.graph(), self.bases) if self.bases else {}
        self.hop = {s: int(d) for s, d in lengths.items()}

    def _parent(self, s: int) -> int:
        h = self.hop[s]
        return min(n for n in self.b[s] if self.hop.get(n) == h - 1)

    def path_to(self, s: int) -> tuple[int, ...]:
        """Shortest path (in hops) from the nearest base station to slot s."""
        path = [s]
        while self.hop[path[-1]] > 0:
            path.append(self._parent(path[-1]))
        return tuple(reversed(path))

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
            if item in self.closed or item in self._queued or item in self._hand:
                continue
            if self._is_obstacle(a, c, side):
                self.closed.add(item)
                continue
            self._push(item)

    def _thesis_obstacle(self, a: int, c: int, side: int) -> bool:
        """An edge both of whose robots touched a wall on the same side is an obstacle edge.

        Fig. 9.1's caption says "obstacle with the same touch sensor"; sensor indices are in each
        robot's own frame, so two robots' indices cannot be compared: we read it as both robots
        touching a wall on this side of the edge, each judged against its bearing to the other."""
        ba, bc = self.b[a], self.b[c]

        def touched(node: int, other_bearing: float, want: int) -> bool:
            return any(
                (1 if ccw_angle(other_bearing, d) < math.pi else -1) == want for d in self._wall_dirs(node)
            )

        return touched(a, ba[c], side) and touched(c, bc[a], -side)

    def _driver(self, item: Item) -> int:
        if isinstance(item, GapItem):
            return item.node
        if item in self._alt:
            return self._alt[item]
        return min((item.a, item.b), key=lambda s: (self.hop.get(s, math.inf), s))

    def _push(self, item: Item, kind: int = 0) -> None:
        d = self._driver(item)
        if d not in self.hop:  # no path from a base yet: wait until the network reconnects
            self._stranded.setdefault(d, set()).add(item)
            return
        heapq.heappush(self._heap, (self.hop[d], kind, next(self._seq), item))
        self._queued.add(item)

    def _requeue_stranded(self) -> None:
        for d in [d for d in self._stranded if d in self.hop]:
            for item in sorted(self._stranded.pop(d), key=repr):
                if item in self._hand:  # it was waiting for its second chance when cut off
                    if item not in self.closed:
                        self._push_later(item)
                elif item not in self.closed and item not in self._queued:
                    self._push(item, kind=1 if isinstance(item, GapItem) else 0)

    def stranded(self) -> int:
        """Open items whose robots no base station can reach (the network is split)."""
        return sum(len(v) for v in self._stranded.values())

    def _full_recompute(self) -> None:
        """Baseline: rebuild hops, fence and queue from scratch (cost grows with the swarm)."""
        self._bfs_hops()
        self._heap.clear()
        self._queued.clear()
        self._stranded.clear()
        fs = fence_subcomplex(self.b, self._is_obstacle, tol=self.tol)  # Algorithm 3 over the whole network
        self._uncovered = {}
        for a, c, side in sorted(fs.fence | fs.obstacle):
            self._uncovered[(a, c)] = (*self._uncovered.get((a, c), ()), side)
        for a, c, side in sorted(fs.fence):
            if EdgeItem(a, c, side) not in self._hand:  # waiting for its second chance
                self._push(EdgeItem(a, c, side))
        self.closed.update(EdgeItem(*o) for o in fs.obstacle)
        self._gap_dirty = set(self.b)

    def _is_obstacle(self, a: int, c: int, side: int) -> bool:
        """A side tried and found blocked, or (thesis) one whose robots both touch a wall there."""
        return EdgeItem(a, c, side) in self.closed or (
            self.rules == "thesis" and self._thesis_obstacle(a, c, side)
        )

    # -- gaps: expansion from {i} in F0 -----------------------------------------------------
    def _gap_items(self, node: int) -> list[GapItem]:
        step = _TWO_PI / self.directions
        out = []
        for gap in angular_gaps(self.b, node, self.tol):
            if gap.start is None:
                out += [GapItem(node, -1, m) for m in range(self.directions)]
                continue
            if self.rules == "thesis" and gap.width < THESIS_LONE_GAP:
                continue
            m = 1
            while m * step < gap.width - GAP_EXCLUSION:
                if m * step > GAP_EXCLUSION:
                    out.append(GapItem(node, gap.start, m))
                m += 1
        return out

    def _gap_bearing(self, item: GapItem) -> float:
        step = _TWO_PI / self.directions
        if item.ref < 0:
            return self._d0[item.node] + item.m * step
        return self.b[item.node][item.ref] + item.m * step

    def _refill_gaps(self) -> None:
        for node in sorted(self._gap_dirty):
            if node in self.b:
                for item in self._gap_items(node):
                    if item not in self.closed and item not in self._queued and item not in self._hand:
                        self._push(item, kind=1)
        self._gap_dirty.clear()

    # -- choosing the next expansion --------------------------------------------------------
    def _still_open(self, item: Item) -> bool:
        if item in self.closed:
            return False
        if isinstance(item, EdgeItem):
            if item.a not in self.b or item.b not in self.b[item.a]:  # a slot left (removed, failed)
                return False
            if self._is_obstacle(item.a, item.b, item.side):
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
            got = self._pop_open()
            if got is not None:
                return self._expansion(got[0][3], got[1])
            if attempt == 0:
                self._refill_gaps()
        return self._second_chance()

    def _pop_open(self) -> tuple[tuple[int, int, int, Item], int] | None:
        """Pop queue entries until one is still open and its driver's hop label is current:
        (the entry, its driver); None when the queue runs empty."""
        while self._heap:
            entry = heapq.heappop(self._heap)
            key, kind, _, item = entry
            self._queued.discard(item)
            if item in self._hand or not self._still_open(item):
                continue  # (a stale entry of an item waiting for its second chance: `_later`)
            d = self._driver(item)
            if d not in self.hop:
                self._stranded.setdefault(d, set()).add(item)
                continue
            if self.hop[d] != key:
                self._push(item, kind)
                continue
            return entry, d
        return None

    def _expansion(self, item: Item, driver: int) -> Expansion:
        b = self.b
        if isinstance(item, GapItem):
            drive: Drive = RayDrive(item.node, self._gap_bearing(item))
            keep: tuple[int, ...] = (item.node,)
        else:
            rule = edge_drive_swarmphys if self.rules == "swarmphys" else edge_drive_thesis
            drive = rule(b, item.a, item.b, item.side)
            keep = (drive.i, drive.j, drive.k) if isinstance(drive, BisectorDrive) else (item.a, item.b)
        return Expansion(item, self.path_to(driver), drive, keep, self._follow_hand(item))

    def _follow_hand(self, item: Item) -> int:
        """0 for an item's first drives (stopped at the first wall contact, as the rules always
        were); +1 on its second chance (follow the wall on as it deflected the robot, then the
        other way round)."""
        return self._hand.get(item, 0)

    def accepts(self, outcome: Outcome, exp: Expansion | None = None) -> bool:
        """Does the drive's end become a new slot? (thesis: wherever the body stopped, if there is
        room, 7.4; swarmphys: only a drive that neither a wall nor a robot stopped, or a second
        chance that ends where no robot but its own links sees it: the frontier of coverage)."""
        if not outcome.room:
            return False
        if self.rules == "thesis":
            return True
        if exp is None or exp.item not in self._hand:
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
        hand = self._hand.get(item, 0)
        if hand == 0 and isinstance(item, EdgeItem) and not outcome.room and item not in self._alt:
            first = self._driver(item)
            other = item.b if first == item.a else item.a
            if other in self.hop:
                self._alt[item] = other
                self._push(item)
                return
        # Beyond the thesis (its 9.3 narrow passages, left as future work in 11.2): closing an
        # item whatever a probe hits stops coverage at the first corridor wall, door frame or
        # piece of furniture, so a wall-stopped item waits for a wall-following second chance.
        if hand == 0 and outcome.status == "wall" and self.second_chances:
            if self.screen and _watched(outcome):
                self.screened += 1
                self.closed.add(item)
                return
            self._hand[item] = 1
            self._push_later(item)
            return
        self.closed.add(item)

    # -- second chances: items a wall stopped, retried following the wall -------------------
    def _push_later(self, item: Item) -> None:
        d = self._driver(item)
        heapq.heappush(self._later, (self.hop.get(d, math.inf), next(self._seq), item))

    def _second_chances(self) -> list[Expansion]:
        """A deployment step of several base stations once nothing else is open: each takes the
        nearest second chance of its own whose path and kept slots no other one of the step
        involves (as `next_round` chooses first drives); under the "share" protocol a base left
        without one then takes the nearest waiting second chance no drive of the step involves
        (`_share_later`, as `_share` does for first drives); the others wait."""
        chosen: list[Expansion] = []
        roots: set[int] = set()
        busy: set[int] = set()
        held = []
        while len(roots) < len(self.bases):
            exp = self._second_chance()
            if exp is None:
                break
            slots = {*exp.path, *exp.keep}
            if exp.path[0] in roots or slots & busy:
                held.append(exp.item)
                continue
            roots.add(exp.path[0])
            busy |= slots
            chosen.append(exp)
        if self.protocol == "share" and chosen and len(roots) < len(self.bases):
            extra = self._share_later(chosen, held)
            taken = {e.item for e in extra}
            held = [item for item in held if item not in taken]
            chosen += extra
        for item in held:
            self._push_later(item)
        return chosen

    def _share_later(self, chosen: list[Expansion], held: list[Item]) -> list[Expansion]:
        """The share protocol for second chances: each base station without one this step takes
        the waiting second chance nearest to it in hops whose drive involves no robot of another
        drive of the step, pushed along the flood's trail (see `_share`). Those taken leave
        the waiting list."""
        waiting = [*held, *(item for _, _, item in self._later)]
        by_driver: dict[int, list[Item]] = {}
        for item in waiting:
            if item in self._hand and item not in self.closed:
                by_driver.setdefault(self._driver(item), []).append(item)
        out = self._idle_bases_take(chosen, by_driver)
        if out:
            gone = {e.item for e in out}
            self._later = [entry for entry in self._later if entry[2] not in gone]
            heapq.heapify(self._later)
        return out

    def _second_chance(self) -> Expansion | None:
        """The nearest item waiting for its second chance that is still open, if any."""
        while self._later:
            _, _, item = heapq.heappop(self._later)
            d = self._driver(item)
            if not self._still_open(item):
                self.closed.add(item)  # covered meanwhile
                continue
            if d not in self.hop:  # cut off from every base station: it waits, as first drives do
                self._stranded.setdefault(d, set()).add(item)
                continue
            return self._expansion(item, d)
        return None

    # -- what the renderer shows ------------------------------------------------------------
    def edge_kinds(self) -> dict[tuple[int, int], int]:
        """Kind of every edge: fence (open side), obstacle (closed side), frozen (a fictitious
        exception of 8.1.4: both ends at most f_distance - 2 hops from a base) or normal."""
        out = {}
        f_distance = self._heap[0][0] if self._heap else 0
        for a, ns in self.b.items():
            for c in ns:
                if a >= c:
                    continue
                unc = self._uncovered.get((a, c))
                if unc is None:
                    unc = tuple(uncovered_sides(self.b, a, c, self.tol))
                if any(EdgeItem(a, c, x) not in self.closed for x in unc):
                    out[(a, c)] = EdgeKind.FENCE
                elif unc:
                    out[(a, c)] = EdgeKind.OBSTACLE
                elif (
                    a in self.hop
                    and c in self.hop
                    and is_fictitious_exception(self.hop[a], self.hop[c], f_distance)
                ):
                    out[(a, c)] = EdgeKind.FROZEN
                else:
                    out[(a, c)] = EdgeKind.NORMAL
        return out

    def open_items(self) -> int:
        return len(self._queued) + len(self._later)

    # -- slots that leave, the forgetting factor, several base stations (8.1.3-8.1.5) ------
    def f_distance(self) -> int:
        """8.1.4's f_distance: hops from a base to the nearest open fence item (the queue's head;
        a stale head can only make it smaller, i.e. fewer exceptions)."""
        return self._heap[0][0] if self._heap else 0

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
        if reopen and made is not None:
            self.closed.discard(made)
            self._hand.pop(made, None)  # its slot is gone: its drives start afresh
            node = made.node if isinstance(made, GapItem) else made.a
            self._gap_dirty.add(node)
        ns = sorted(self.b.pop(s))
        for n in ns:
            self.b[n].pop(s, None)
            self._uncovered.pop((min(s, n), max(s, n)), None)
        self.wall_memory.pop(s, None)
        self._d0.pop(s, None)
        self._gap_dirty.discard(s)
        self._gap_dirty.update(ns)
        self._stranded.pop(s, None)  # every item it drove involves it: gone with it
        self._unchecked += 1
        if not self.incremental:
            self.hop.pop(s, None)
            return
        repair_after_loss(self.b, self.hop, self.bases, s, ns)
        if self._stranded:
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
        before = len(self._queued)
        fs = fence_subcomplex(self.b, self._is_obstacle, tol=self.tol)
        self.closed.update(EdgeItem(*o) for o in fs.obstacle)
        for a, c, side in sorted(fs.fence):
            item = EdgeItem(a, c, side)
            if item not in self.closed and item not in self._queued and item not in self._hand:
                self._push(item)
        self._gap_dirty.update(self.b)
        self.computing.update(self.b)
        return len(self._queued) - before

    def root(self, s: int) -> int:
        """The base station whose shortest path reaches slot s (8.1.5's closest source)."""
        return self.path_to(s)[0]

    def next_round(self, parallel: bool = True) -> list[Expansion]:
        """One deployment step (8.1.5, 9.4): every base station with an open item of its own
        (its driver is closest in hops to that base) gets one, all chosen at once; items whose
        path or kept slots overlap one already chosen wait for the next step. Under the "share"
        protocol a base left without an item of its own then takes one too (`_share`). With one
        base station, or `parallel` off, this is exactly `next_expansion`."""
        if not parallel or len(self.bases) < 2:
            exp = self.next_expansion()
            return [] if exp is None else [exp]
        self.cycle += 1
        if not self.incremental:
            self._full_recompute()
        chosen: list[Expansion] = []
        roots: set[int] = set()
        busy: set[int] = set()
        held = []
        for attempt in range(2):
            while len(roots) < len(self.bases):
                got = self._pop_open()
                if got is None:
                    break
                entry, d = got
                exp = self._expansion(entry[3], d)
                slots = {*exp.path, *exp.keep}
                if exp.path[0] in roots or slots & busy:
                    held.append(entry)
                    continue
                roots.add(exp.path[0])
                busy |= slots
                chosen.append(exp)
            if attempt == 0 and len(roots) < len(self.bases):
                self._refill_gaps()
        if self.protocol == "share" and len(roots) < len(self.bases):
            chosen += self._share(chosen, [entry[3] for entry in held])
        for entry in held:
            heapq.heappush(self._heap, entry)
            self._queued.add(entry[3])
        if not chosen:  # nothing else open: second chances, one per base station (disjoint)
            return self._second_chances()
        return chosen

    def _share(self, chosen: list[Expansion], held: list[Item]) -> list[Expansion]:
        """The "share" protocol (beyond 8.1.5): each base station left without an item of its
        own this step takes the open item nearest to it in hops whose drive involves no robot
        of another drive of the step.

        The base floods a request through the network (hop labels per base, which 8.1.5 assumes
        a robot can know); other base stations do not pass it on. The first robot it reaches
        that drives an open item answers if neither it nor a robot its drive keeps in sight
        drives or is kept by another drive of the step (a driver is nobody's reference, a
        robot drives once); the request's trail is the push path. The request first goes
        round the paths of the step (their slots and the slots beside them), so that two pushes
        would run apart; if that finds nothing it goes anywhere, and the path may come near
        another expansion's: the pushes of a step are settled after its test drives, when it is
        known which of them place a robot (most place none): `detour`, `retract`."""
        taken = {e.item for e in chosen}
        by_driver: dict[int, list[Item]] = {}
        for item in [*held, *(entry[3] for entry in self._heap)]:
            if item not in taken and item not in self.closed and item not in self._hand:
                by_driver.setdefault(self._driver(item), []).append(item)
        return self._idle_bases_take(chosen, by_driver)

    def _idle_bases_take(
        self, chosen: list[Expansion], by_driver: Mapping[int, list[Item]]
    ) -> list[Expansion]:
        """Each base station without an expansion in `chosen` takes the nearest item of
        `by_driver` (driver slot -> items) whose drive involves no robot of another drive of the
        step: its flood first goes round the step's paths, then anywhere (`_nearest_free`)."""
        taken = {e.item for e in chosen}
        zones = {s for e in chosen for s in _zone(e)}
        near = self.beside([e.path for e in chosen])
        out: list[Expansion] = []
        for base in sorted(self.bases - {e.path[0] for e in chosen}):
            exp = self._nearest_free(base, zones, by_driver, taken, near)
            exp = exp or self._nearest_free(base, zones, by_driver, taken, set())
            if exp is not None:
                taken.add(exp.item)
                zones |= set(_zone(exp))
                near |= self.beside([exp.path])
                out.append(exp)
        return out

    def beside(self, paths: Iterable[tuple[int, ...]]) -> set[int]:
        """The slots of `paths` and their neighbours, base stations aside: where another push
        of the step would run beside them."""
        return {n for path in paths for s in path for n in (s, *self.b[s]) if n not in self.bases}

    def _flood(self, base: int, avoid: set[int]) -> Iterator[tuple[int, dict[int, int]]]:
        """Slots in breadth-first order from `base` through no slot of `avoid` nor another base
        station, each with the search's parent links so far (neighbours in id order)."""
        parent = {base: base}
        queue = deque([base])
        while queue:
            s = queue.popleft()
            yield s, parent
            for n in sorted(self.b[s]):
                if n not in parent and n not in avoid and n not in self.bases:
                    parent[n] = s
                    queue.append(n)

    def _nearest_free(
        self,
        base: int,
        zones: set[int],
        by_driver: Mapping[int, list[Item]],
        taken: set[Item],
        avoid: set[int],
    ) -> Expansion | None:
        """The first open item the flood from `base` through no slot of `avoid` reaches whose
        drive involves no slot of `zones`, pushed along the flood's trail (None: none)."""
        for s, parent in self._flood(base, avoid):
            if s in zones:
                continue
            for item in sorted(by_driver.get(s, ()), key=_item_order):
                if item in taken or not self._still_open(item):
                    continue
                exp = self._expansion(item, s)
                if zones.isdisjoint(_zone(exp)):
                    return replace(exp, path=_trail(parent, s))
        return None

    def detour(self, exp: Expansion, avoid: set[int]) -> tuple[int, ...] | None:
        """A shortest path from exp's base station to its driver's slot through no slot of
        `avoid` (the step's other pushes and the slots next to them) nor another base station;
        None if there is none."""
        base, goal = exp.path[0], exp.path[-1]
        if base in avoid or goal in avoid:
            return None
        for s, parent in self._flood(base, avoid):
            if s == goal:
                return _trail(parent, s)
        return None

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
        if item in self._hand:  # a second chance: it waits for its turn again
            self._push_later(item)
        else:
            self._push(item, kind=1 if isinstance(item, GapItem) else 0)


def _watched(outcome: Outcome) -> bool:
    """Is the wall that stopped a first drive one that the network watches both ways?

    The touch ring gives the wall's normal (the circular mean of the sensors that hit it) and
    with it the wall's two directions, 90 degrees either side. The wall is watched both ways
    when the drive met it head on (the normal within `SCREEN_HEAD_ON` of the goal's bearing:
    the wall runs across the drive, as a room's wall runs along the fence side facing it) and
    in each of its two directions, within `SCREEN_ANGLE`, the robot sees a robot of the network
    or the place it started from (which its robot returns to). Along that wall, then, robots
    stand either way, their own items reach beyond them, and a wall-following drive from here
    would pass through space they see, place nothing and drive back: the item closes, as every
    wall-stopped item did before second chances. At a file's end in a corridor the robots are
    only behind it, at a wall met obliquely (a spike's side, the face of a pillar met at a slant)
    the wall leads somewhere the drive was not aimed at: those keep their second chance.
    Bearings, the touch ring and odometry only, in the driver's own frame."""
    if not outcome.wall_touches or outcome.goal is None:
        return False
    touches = outcome.wall_touches
    normal = math.atan2(sum(math.sin(t) for t in touches), sum(math.cos(t) for t in touches))
    if abs(wrap_angle(outcome.goal - normal)) > SCREEN_HEAD_ON:
        return False
    seen = [b for _, b in outcome.view] + ([] if outcome.home is None else [outcome.home])
    return all(
        any(abs(wrap_angle(b - normal - side * math.pi / 2.0)) <= SCREEN_ANGLE for b in seen)
        for side in (1, -1)
    )


def _trail(parent: Mapping[int, int], s: int) -> tuple[int, ...]:
    """The path from the flood's base to s along parent links."""
    path = [s]
    while parent[path[-1]] != path[-1]:
        path.append(parent[path[-1]])
    return tuple(reversed(path))


def _zone(exp: Expansion) -> tuple[int, ...]:
    """The robots a test drive involves: its driver and the slots it keeps in sight."""
    return (exp.path[-1], *exp.keep)


def _item_order(item: Item) -> tuple[int, int, int, int]:
    """Fence sides before gap probes, then by their fields (a deterministic order)."""
    if isinstance(item, EdgeItem):
        return (0, item.a, item.b, item.side)
    return (1, item.node, item.ref, item.m)
