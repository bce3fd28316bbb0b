"""The queue of open items (Algorithm 1, 8.1.4): fence sides and gap probes nearest a base
station first, the items waiting for their second chance, and the items whose driver no base
station can reach while the network is split.

An item is driven from one of its slots (its *driver*): a gap probe from its node, a fence side
from the end nearer a base (ties: the smaller id), or from its other end once it is retried
there. Entries carry the driver's hop label when queued; a stale label is re-queued on pop.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable, Collection, Iterator, Mapping

from swarmphys.algorithms.items import EdgeItem, GapItem, Item

__all__ = ["Entry", "OpenItems"]

# (the driver's hops from a base, 0 for a fence side or 1 for a gap probe, order queued, item)
Entry = tuple[int, int, int, Item]
Hops = Mapping[int, int]


def _kind(item: Item) -> int:
    """The queue's tie-break at equal hops: a fence side (0) before a gap probe (1)."""
    return 1 if isinstance(item, GapItem) else 0


class OpenItems:
    """Open items in hop order, second chances in hop order, and stranded items by driver."""

    def __init__(self) -> None:
        self._heap: list[Entry] = []
        self._queued: set[Item] = set()
        self._later: list[tuple[float, int, Item]] = []  # second chances, nearest a base first
        self._stranded: dict[int, set[Item]] = {}  # driver slot cut off from every base -> items
        self._alt: dict[EdgeItem, int] = {}  # fence sides retried from their other end
        self._hand: dict[Item, int] = {}  # items given their second chance -> wall-following hand
        self._seq = itertools.count()

    # -- who drives an item, and what state it is in ----------------------------------------
    def driver(self, item: Item, hop: Hops) -> int:
        """The slot whose robot drives `item` (see the module docstring)."""
        if isinstance(item, GapItem):
            return item.node
        if item in self._alt:
            return self._alt[item]
        return min((item.a, item.b), key=lambda s: (hop.get(s, math.inf), s))

    def pending(self, item: Item) -> bool:
        """Is `item` in the queue, or given its second chance (queued for it or being driven)?"""
        return item in self._queued or item in self._hand

    def second_chance_given(self, item: Item) -> bool:
        """Has `item` been given its second chance (waiting for it, or being driven)?"""
        return item in self._hand

    def hand(self, item: Item) -> int:
        """0 before an item's second chance, +1 once given (follow the wall on as it deflected
        the robot, then the other way round)."""
        return self._hand.get(item, 0)

    def give_second_chance(self, item: Item, hop: Hops) -> None:
        """A wall stopped `item`'s first drive: it waits for a wall-following second chance."""
        self._hand[item] = 1
        self.push_later(item, hop)

    def forget_second_chance(self, item: Item) -> None:
        """`item`'s slot is gone: its drives start afresh."""
        self._hand.pop(item, None)

    def retried(self, item: EdgeItem) -> bool:
        """Was fence side `item` already moved to its other end?"""
        return item in self._alt

    def retry_from(self, item: EdgeItem, other: int, hop: Hops) -> None:
        """Drive fence side `item` from its other end `other` from now on, and queue it."""
        self._alt[item] = other
        self.push(item, hop)

    # -- queueing ---------------------------------------------------------------------------
    def push(self, item: Item, hop: Hops, kind: int = 0) -> None:
        """Queue `item` at its driver's hops, or strand it while its driver has none."""
        d = self.driver(item, hop)
        if d not in hop:  # no path from a base yet: wait until the network reconnects
            self._stranded.setdefault(d, set()).add(item)
            return
        heapq.heappush(self._heap, (hop[d], kind, next(self._seq), item))
        self._queued.add(item)

    def push_back(self, entry: Entry) -> None:
        """Return a popped entry unchanged (a step that could not take it)."""
        heapq.heappush(self._heap, entry)
        self._queued.add(entry[3])

    def push_later(self, item: Item, hop: Hops) -> None:
        """Queue `item` for its second chance at its driver's hops (infinite while stranded)."""
        d = self.driver(item, hop)
        heapq.heappush(self._later, (hop.get(d, math.inf), next(self._seq), item))

    def strand(self, driver: int, item: Item) -> None:
        """`item` waits until its driver `driver` is reachable from a base station again."""
        self._stranded.setdefault(driver, set()).add(item)

    def pop_open(self, hop: Hops, still_open: Callable[[Item], bool]) -> tuple[Entry, int] | None:
        """Pop queue entries until one is still open and its driver's hop label is current:
        (the entry, its driver); None when the queue runs empty."""
        while self._heap:
            entry = heapq.heappop(self._heap)
            key, kind, _, item = entry
            self._queued.discard(item)
            if item in self._hand or not still_open(item):
                continue  # (a stale entry of an item waiting for its second chance: `_later`)
            d = self.driver(item, hop)
            if d not in hop:
                self._stranded.setdefault(d, set()).add(item)
                continue
            if hop[d] != key:
                self.push(item, hop, kind)
                continue
            return entry, d
        return None

    def pop_later(self) -> Item | None:
        """The item waiting for its second chance nearest a base station (None: none)."""
        if not self._later:
            return None
        return heapq.heappop(self._later)[2]

    def remove_later(self, gone: Collection[Item]) -> None:
        """Items of `gone` leave the second chances' queue (another base station took them)."""
        self._later = [entry for entry in self._later if entry[2] not in gone]
        heapq.heapify(self._later)

    def requeue_stranded(self, hop: Hops, closed: Collection[Item]) -> None:
        """Items whose driver a base station reaches again go back to their queue."""
        for d in [d for d in self._stranded if d in hop]:
            for item in sorted(self._stranded.pop(d), key=repr):
                if item in self._hand:  # it was waiting for its second chance when cut off
                    if item not in closed:
                        self.push_later(item, hop)
                elif item not in closed and item not in self._queued:
                    self.push(item, hop, kind=_kind(item))

    def drop_stranded(self, slot: int) -> None:
        """Slot `slot` left: the items it drove involve it and are gone with it."""
        self._stranded.pop(slot, None)

    def clear(self) -> None:
        """Empty the queue and the stranded items (second chances stay)."""
        self._heap.clear()
        self._queued.clear()
        self._stranded.clear()

    # -- what is held -----------------------------------------------------------------------
    def has_stranded(self) -> bool:
        """Is any item waiting for its driver to be reachable again?"""
        return bool(self._stranded)

    def head_hops(self) -> int:
        """Hops of the queue's head (0 when empty): 8.1.4's f_distance."""
        return self._heap[0][0] if self._heap else 0

    def queued_count(self) -> int:
        """Items in the queue."""
        return len(self._queued)

    def open_count(self) -> int:
        """Items in the queue plus entries waiting for their second chance."""
        return len(self._queued) + len(self._later)

    def stranded_count(self) -> int:
        """Items whose driver no base station reaches."""
        return sum(len(v) for v in self._stranded.values())

    def queued_items(self) -> Iterator[Item]:
        """The items of the queue's entries, in the heap's storage order (stale ones too)."""
        return (entry[3] for entry in self._heap)

    def waiting_items(self) -> Iterator[Item]:
        """The items of the second chances' entries, in the heap's storage order."""
        return (item for _, _, item in self._later)

    def stranded_items(self) -> Iterator[Item]:
        """The stranded items, by driver."""
        return (item for items in self._stranded.values() for item in items)
