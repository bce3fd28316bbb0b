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

`CoveragePlanner` is what the simulation talks to. Its parts live beside it: the network of
slots and hop labels (`network`, `hops`), the items and outcomes (`items`), the choice of one
expansion (`expansion`: fence classification in `fence`, gap probes in `gaps`, the queue of
open items and second chances in `open_items`, the second chances' screen in `screen`) and,
here, the steps of several base stations with their share protocol (`share`).
"""

from __future__ import annotations

from collections.abc import Mapping

from swarmphys.algorithms.expansion import ExpansionPlanner
from swarmphys.algorithms.items import EdgeItem, Expansion, GapItem, Item, Outcome, zone
from swarmphys.algorithms.open_items import Entry
from swarmphys.algorithms.share import Share, Step, beside
from swarmphys.scenario.spec import RULES, SOURCE_PROTOCOLS, Rules, SourceProtocol

__all__ = [
    "RULES",
    "SOURCE_PROTOCOLS",
    "CoveragePlanner",
    "EdgeItem",
    "Expansion",
    "GapItem",
    "Item",
    "Outcome",
]


class CoveragePlanner(ExpansionPlanner):
    """Chooses the next expansion, or one per base station, from bearings, neighbour ids and
    touch events only.

    `rules` "swarmphys" (improved) or "thesis"; `directions` the gap probes per turn (8.1.4);
    `seed` the probes' random start directions; `incremental` off recomputes everything every
    cycle; `angle_tol` the degenerate-angle tolerance; `frontier_only` skips the fence test of
    fictitious exceptions (8.1.4); `protocol` how several base stations share a step ("share",
    the swarmphys default, or "closest", the thesis's, 8.1.5); `second_chances` (swarmphys) a
    wall-following retry of wall-stopped items; `screen` skips those along watched walls;
    `followed` (swarmphys; the wall follower's give-up distance and the stall tolerance, metres)
    closes unrun those along walls their robot already followed (`algorithms.followed`)."""

    def __init__(
        self,
        rules: Rules = "swarmphys",
        directions: int = 8,
        seed: int = 1,
        incremental: bool = True,
        angle_tol: float = 1e-9,
        frontier_only: bool = False,
        protocol: SourceProtocol | None = None,
        second_chances: bool = True,
        screen: bool = False,
        second_chances_at_once: int = 1,
        followed: tuple[float, float] | None = None,
    ) -> None:
        super().__init__(
            rules, directions, seed, incremental, angle_tol, frontier_only, second_chances, screen, followed
        )
        self.second_chances_at_once = second_chances_at_once
        # Unset, the swarmphys rules share a step's work between base stations (`next_round`).
        protocol = protocol or ("share" if rules == "swarmphys" else "closest")
        if protocol not in SOURCE_PROTOCOLS:
            raise ValueError(f"protocol must be one of {SOURCE_PROTOCOLS}, got {protocol!r}")
        self.protocol = protocol

    # -- several base stations (8.1.5) ------------------------------------------------------
    def next_round(self, parallel: bool = True) -> list[Expansion]:
        """One deployment step (8.1.5, 9.4): every base station with an open item of its own
        (its driver is closest in hops to that base) gets one, all chosen at once; items whose
        path or kept slots overlap one already chosen wait for the next step. Under the "share"
        protocol a base left without an item of its own then takes one too (`_share`). With one
        base station, or `parallel` off, this is exactly `next_expansion`."""
        if not parallel or len(self.bases) < 2:
            exp = self.next_expansion()
            if exp is None:
                return []
            return [exp, *self._more_second_chances([exp])] if exp.follow else [exp]
        self.cycle += 1
        if not self.incremental:
            self._full_recompute()
        step = Step(len(self.bases))
        held: list[Entry] = []
        for attempt in range(2):
            while not step.full():
                got = self._open.pop_open(self.hop, self._still_open)
                if got is None:
                    break
                entry, d = got
                if not step.offer(self._expansion(entry[3], d)):
                    held.append(entry)
            if attempt == 0 and not step.full():
                self._refill_gaps()
        chosen = step.chosen
        if self.protocol == "share" and not step.full():
            chosen += self._share(chosen, [entry[3] for entry in held])
        for entry in held:
            self._open.push_back(entry)
        if not chosen:  # nothing else open: second chances, one per base station (disjoint)
            return self._second_chances()
        return chosen

    def _share(self, chosen: list[Expansion], held: list[Item]) -> list[Expansion]:
        """The "share" protocol (beyond 8.1.5; `share`): each base station left without an item
        of its own this step takes the open item nearest to it in hops whose drive involves no
        robot of another drive of the step. The request first goes round the paths of the step,
        so that two pushes would run apart; if that finds nothing it goes anywhere, and the path
        may come near another expansion's: the pushes of a step are settled after its test
        drives, when it is known which of them place a robot (most place none): `detour`,
        `retract`."""
        taken = {e.item for e in chosen}
        by_driver: dict[int, list[Item]] = {}
        for item in [*held, *self._open.queued_items()]:
            if item not in taken and item not in self.closed and not self._open.second_chance_given(item):
                by_driver.setdefault(self._driver(item), []).append(item)
        return self._sharing().idle_bases_take(chosen, by_driver)

    def _sharing(self) -> Share:
        """The share protocol over this network (its items' expansions and open test)."""
        return Share(self.b, self.bases, self._expansion, self._still_open)

    # -- second chances of several base stations, once nothing else is open ---------------
    def _second_chances(self) -> list[Expansion]:
        """A deployment step of several base stations once nothing else is open: each takes the
        nearest second chance of its own whose path and kept slots no other one of the step
        involves (as `next_round` chooses first drives); under the "share" protocol a base left
        without one then takes the nearest waiting second chance no drive of the step involves
        (`_share_later`, as `_share` does for first drives); the others wait."""
        step = Step(len(self.bases))
        held: list[Item] = []
        while not step.full():
            exp = self._second_chance()
            if exp is None:
                break
            if not step.offer(exp):
                held.append(exp.item)
        chosen = step.chosen
        if self.protocol == "share" and chosen and not step.full():
            extra = self._share_later(chosen, held)
            taken = {e.item for e in extra}
            held = [item for item in held if item not in taken]
            chosen += extra
        for item in held:
            self._push_later(item)
        return chosen + self._more_second_chances(chosen) if chosen else chosen

    def _more_second_chances(self, chosen: list[Expansion]) -> list[Expansion]:
        """With `second_chances_at_once` k (beyond the thesis): up to k per base station, the
        waiting second chances nearest a base station first whose drives run apart from every
        one of the step: no slot of one, nor a slot beside one, is a slot of another or beside
        one (driver and kept slots; beside them, base stations aside). They run in the same
        physics steps (`phases.second_chances`). Most place nothing (a wall follower goes on in
        covered space and drives back); one that places a robot is pushed after the step's
        drives, along its path or a detour, or retracted (`Deployment.routes`), like those of
        several base stations."""
        if self.second_chances_at_once < 2:
            return []
        busy = self._beside_zones(chosen)
        out: list[Expansion] = []
        held: list[Item] = []
        while len(chosen) + len(out) < self.second_chances_at_once * len(self.bases):
            exp = self._second_chance()
            if exp is None:
                break
            mine = self._beside_zones([exp])
            if mine & busy or exp.item in self.deferred:  # (a deferred one leads a step, or waits)
                held.append(exp.item)
                continue
            busy |= mine
            out.append(exp)
        for item in held:
            self._push_later(item)
        return out

    def _beside_zones(self, exps: list[Expansion]) -> set[int]:
        """The slots the test drives of `exps` involve (a base station too: its drivers leave it)
        and the slots beside them (base stations aside)."""
        zones = [zone(e) for e in exps]
        return {s for z in zones for s in z} | beside(self.b, self.bases, zones)

    def _share_later(self, chosen: list[Expansion], held: list[Item]) -> list[Expansion]:
        """The share protocol for second chances: each base station without one this step takes
        the waiting second chance nearest to it in hops whose drive involves no robot of another
        drive of the step, pushed along the flood's trail (see `_share`). Those taken leave
        the waiting list."""
        waiting = [*held, *self._open.waiting_items()]
        by_driver: dict[int, list[Item]] = {}
        for item in waiting:
            if self._open.second_chance_given(item) and item not in self.closed:
                by_driver.setdefault(self._driver(item), []).append(item)
        out = self._sharing().idle_bases_take(chosen, by_driver)
        if out:
            self._open.remove_later({e.item for e in out})
        return out

    # -- what the simulator reads and records ----------------------------------------------
    @property
    def bearings(self) -> Mapping[int, Mapping[int, float]]:
        """The network as the robots know it: slot -> {neighbour slot: bearing} (read only)."""
        return self.b

    def neighbours(self, slot: int) -> tuple[int, ...]:
        """The slots `slot` has links to, in the order they were perceived (none if unknown)."""
        return tuple(self.b.get(slot, ()))

    def record_origin(self, slot: int, item: Item) -> None:
        """The accepted expansion of `item` created `slot` (if the slot fails, `item` reopens)."""
        self.made_by[slot] = item
