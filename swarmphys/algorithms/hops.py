"""Hop labels: each node's hops from the nearest base station (the shortest path of 8.1.4),
kept up to date locally as links come and go (a multi-source BFS repaired, not recomputed).

When a robot is removed as redundant or fails, only the nodes whose every shortest path to a
base station ran through it need new labels; recomputing the whole BFS would make each removal
cost grow with the swarm. This repairs the labels in time proportional to the nodes affected.
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from collections.abc import Iterable, Mapping, MutableMapping

__all__ = ["label_from", "orphaned", "path_to", "repair_after_loss"]


def repair_after_loss(
    adj: Mapping[int, Iterable[int]],
    hop: MutableMapping[int, int],
    bases: set[int],
    lost: int,
    neighbours: Iterable[int],
) -> set[int]:
    """Repair `hop` (shortest hop distance from the nearest base) after node `lost` left `adj`
    (`adj` no longer holds it; `neighbours` were its neighbours). Returns the nodes whose label
    changed; nodes left without a path to any base lose their label.

    A node keeps its label while some neighbour one hop nearer a base keeps its own; the others
    (the orphans) are relabelled from the nodes around them, nearest first.
    """
    old = hop.pop(lost, None)
    if old is None:
        return set()
    orphans: set[int] = set()
    queue = deque(n for n in neighbours if hop.get(n) == old + 1)
    while queue:
        x = queue.popleft()
        if x in orphans or x in bases or x not in hop:
            continue
        h = hop[x]
        if any(hop.get(y) == h - 1 and y not in orphans for y in adj[x]):
            continue
        orphans.add(x)
        queue.extend(y for y in adj[x] if hop.get(y) == h + 1)
    if not orphans:
        return set()
    previous = {x: hop.pop(x) for x in orphans}
    heap = []
    for x in orphans:
        known = [hop[y] for y in adj[x] if y in hop]
        if known:
            heap.append((min(known) + 1, x))
    heapq.heapify(heap)
    while heap:
        d, x = heapq.heappop(heap)
        if x in hop:
            continue
        hop[x] = d
        for y in adj[x]:
            if y in orphans and y not in hop:
                heapq.heappush(heap, (d + 1, y))
    return {x for x in orphans if hop.get(x) != previous[x]}


def label_from(adj: Mapping[int, Iterable[int]], hop: MutableMapping[int, int], seeds: Iterable[int]) -> None:
    """New nodes or links at `seeds`: an unlabelled seed takes one more than its nearest
    labelled neighbour, and labels that got shorter spread outwards, breadth first."""
    seeds = list(seeds)
    for s in seeds:
        if s not in hop:
            known = [hop[n] for n in adj[s] if n in hop]
            if known:
                hop[s] = min(known) + 1
    queue = deque(s for s in seeds if s in hop)
    while queue:
        s = queue.popleft()
        for n in adj[s]:
            if hop.get(n, math.inf) > hop[s] + 1:
                hop[n] = hop[s] + 1
                queue.append(n)


def orphaned(adj: Mapping[int, Iterable[int]], hop: Mapping[int, int], a: int, c: int) -> bool:
    """Did losing link a-c leave the farther end without a neighbour one hop nearer a base?"""
    if a not in hop or c not in hop or abs(hop[a] - hop[c]) != 1:
        return False
    child = a if hop[a] > hop[c] else c
    return not any(hop.get(n) == hop[child] - 1 for n in adj[child])


def path_to(adj: Mapping[int, Iterable[int]], hop: Mapping[int, int], s: int) -> tuple[int, ...]:
    """Shortest path (in hops) from the nearest base station to node s: each step to the
    neighbour one hop nearer a base (ties: the smallest id)."""
    path = [s]
    while hop[path[-1]] > 0:
        h = hop[path[-1]]
        path.append(min(n for n in adj[path[-1]] if hop.get(n) == h - 1))
    return tuple(reversed(path))
