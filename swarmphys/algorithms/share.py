"""Several base stations (8.1.5): the expansions of one deployment step, and the "share"
protocol by which a base station with no item of its own floods the network for one.

A step takes at most one expansion per base station, none of whose path or kept slots another
expansion of the step involves (`Step`). Under "share" a base station left without one floods
a request through the network (hop labels per base, which 8.1.5 assumes a robot can know;
other base stations do not pass it on); the first robot it reaches that drives an open item
answers if neither it nor a robot its drive keeps in sight drives or is kept by another drive
of the step (`Share`); the request's trail is the push path.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping, Set
from dataclasses import dataclass, replace

from swarmphys.algorithms.items import Expansion, Item, item_order, zone
from swarmphys.algorithms.rips import Bearings

__all__ = ["Share", "Step", "beside", "detour", "flood", "trail"]


class Step:
    """The expansions chosen for one deployment step so far: one per base station at most, no
    two sharing a slot of their paths or kept slots."""

    def __init__(self, bases: int) -> None:
        self.chosen: list[Expansion] = []
        self._bases = bases
        self._roots: set[int] = set()
        self._busy: set[int] = set()

    def full(self) -> bool:
        """Has every base station an expansion of this step?"""
        return len(self._roots) >= self._bases

    def offer(self, exp: Expansion) -> bool:
        """Take `exp` unless its base already has one or it shares a slot with one taken."""
        slots = {*exp.path, *exp.keep}
        if exp.path[0] in self._roots or slots & self._busy:
            return False
        self._roots.add(exp.path[0])
        self._busy |= slots
        self.chosen.append(exp)
        return True


def flood(b: Bearings, bases: Set[int], base: int, avoid: Set[int]) -> Iterator[tuple[int, dict[int, int]]]:
    """Slots in breadth-first order from `base` through no slot of `avoid` nor another base
    station, each with the search's parent links so far (neighbours in id order)."""
    parent = {base: base}
    queue = deque([base])
    while queue:
        s = queue.popleft()
        yield s, parent
        for n in sorted(b[s]):
            if n not in parent and n not in avoid and n not in bases:
                parent[n] = s
                queue.append(n)


def trail(parent: Mapping[int, int], s: int) -> tuple[int, ...]:
    """The path from the flood's base to s along parent links."""
    path = [s]
    while parent[path[-1]] != path[-1]:
        path.append(parent[path[-1]])
    return tuple(reversed(path))


def beside(b: Bearings, bases: Set[int], paths: Iterable[tuple[int, ...]]) -> set[int]:
    """The slots of `paths` and their neighbours, base stations aside: where another push
    of the step would run beside them."""
    return {n for path in paths for s in path for n in (s, *b[s]) if n not in bases}


def detour(b: Bearings, bases: Set[int], exp: Expansion, avoid: Set[int]) -> tuple[int, ...] | None:
    """A shortest path from exp's base station to its driver's slot through no slot of
    `avoid` nor another base station; None if there is none."""
    base, goal = exp.path[0], exp.path[-1]
    if base in avoid or goal in avoid:
        return None
    for s, parent in flood(b, bases, base, avoid):
        if s == goal:
            return trail(parent, s)
    return None


@dataclass(frozen=True)
class Share:
    """The share protocol over the planner's network: `expand(item, driver)` makes an item's
    expansion, `still_open(item)` tells whether it is still worth a drive."""

    b: Bearings
    bases: Set[int]
    expand: Callable[[Item, int], Expansion]
    still_open: Callable[[Item], bool]

    def idle_bases_take(
        self, chosen: list[Expansion], by_driver: Mapping[int, list[Item]]
    ) -> list[Expansion]:
        """Each base station without an expansion in `chosen` takes the nearest item of
        `by_driver` (driver slot -> items) whose drive involves no robot of another drive of the
        step: its flood first goes round the step's paths (their slots and the slots beside them,
        so that two pushes would run apart), then anywhere (`nearest_free`)."""
        taken = {e.item for e in chosen}
        zones = {s for e in chosen for s in zone(e)}
        near = beside(self.b, self.bases, [e.path for e in chosen])
        out: list[Expansion] = []
        for base in sorted(self.bases - {e.path[0] for e in chosen}):
            exp = self.nearest_free(base, zones, by_driver, taken, near)
            exp = exp or self.nearest_free(base, zones, by_driver, taken, set())
            if exp is not None:
                taken.add(exp.item)
                zones |= set(zone(exp))
                near |= beside(self.b, self.bases, [exp.path])
                out.append(exp)
        return out

    def nearest_free(
        self,
        base: int,
        zones: Set[int],
        by_driver: Mapping[int, list[Item]],
        taken: Set[Item],
        avoid: Set[int],
    ) -> Expansion | None:
        """The first open item the flood from `base` through no slot of `avoid` reaches whose
        drive involves no slot of `zones`, pushed along the flood's trail (None: none)."""
        for s, parent in flood(self.b, self.bases, base, avoid):
            if s in zones:
                continue
            for item in sorted(by_driver.get(s, ()), key=item_order):
                if item in taken or not self.still_open(item):
                    continue
                exp = self.expand(item, s)
                if zones.isdisjoint(zone(exp)):
                    return replace(exp, path=trail(parent, s))
        return None
