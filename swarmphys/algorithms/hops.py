"""Hop labels after a node leaves the network: a local repair of the multi-source BFS (8.1.4).

When a robot is removed as redundant or fails, only the nodes whose every shortest path to a
base station ran through it need new labels; recomputing the whole BFS would make each removal
cost grow with the swarm. This repairs the labels in time proportional to the nodes affected.
"""

from __future__ import annotations

import heapq
from collections import deque
from collections.abc import Iterable, Mapping, MutableMapping

__all__ = ["repair_after_loss"]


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
