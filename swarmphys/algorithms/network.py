"""The network as the coverage planner knows it (8.1): slots, their links with the bearings
both ends report, the wall touches each slot remembers, and hop labels from the base stations.

A *slot* is a place of the network: a push moves every robot on a path one slot forward, so
slots persist while the robots in them change (see `coverage`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping

import networkx as nx
import numpy as np

from swarmphys.algorithms.hops import label_from, orphaned
from swarmphys.algorithms.hops import path_to as hop_path
from swarmphys.algorithms.items import Expansion
from swarmphys.algorithms.share import beside as slots_beside
from swarmphys.algorithms.share import detour as find_detour

__all__ = ["Link", "SlotNetwork"]

_TWO_PI = 2.0 * math.pi
Link = tuple[int, int]  # (slot that reported it, its neighbour)


class SlotNetwork:
    """Slots, links, wall memory and hop labels; `incremental` repairs hop labels locally
    (off: the caller recomputes them from scratch, `_bfs_hops`)."""

    def __init__(self, seed: int, incremental: bool) -> None:
        self.incremental = incremental
        self._rng = np.random.default_rng(seed)
        self.b: dict[int, dict[int, float]] = {}  # slot -> {neighbour slot: bearing}
        self.wall_memory: dict[int, list[dict[int, float]]] = {}  # slot -> per touch {ref: offset}
        self.bases: set[int] = set()
        self.hop: dict[int, int] = {}
        self._d0: dict[int, float] = {}  # slot -> random start direction of its gap probes
        self._ids = itertools.count(1)
        self.full_recomputes = 0  # whole-network hop relabellings

    def new_slot(self, base: bool = False) -> int:
        """A new place of the network (a base station's: hop 0, 7.1.1); its id."""
        sid = next(self._ids)
        self.b[sid] = {}
        self.wall_memory[sid] = []
        self._d0[sid] = float(self._rng.uniform(0.0, _TWO_PI))
        if base:
            self.bases.add(sid)
            self.hop[sid] = 0
        return sid

    def graph(self) -> nx.Graph[int]:
        """The network's links as a graph of slots."""
        g: nx.Graph[int] = nx.Graph()
        g.add_nodes_from(self.b)
        g.add_edges_from((a, c) for a, ns in self.b.items() for c in ns if a < c)
        return g

    def _update_links(self, views: Mapping[int, Mapping[int, float]]) -> tuple[list[Link], list[Link]]:
        """Take the new views (slot -> {neighbour slot: bearing}); a link stands only while both
        ends report it. Returns the links lost and the links made."""
        b = self.b
        removed: list[Link] = []
        added: list[Link] = []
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
        return removed, added

    def _forget(self, s: int) -> list[int]:
        """Slot s leaves: it and its links are forgotten. Returns its neighbours, in id order."""
        ns = sorted(self.b.pop(s))
        for n in ns:
            self.b[n].pop(s, None)
        self.wall_memory.pop(s, None)
        self._d0.pop(s, None)
        return ns

    # -- hop labels (shortest path from the nearest base, 8.1.4) ---------------------------
    def _repair_hops(self, removed: list[Link], added: list[Link], changed: Iterable[int]) -> None:
        """Links came and went: a lost link that orphaned its farther end relabels the whole
        network, otherwise labels spread locally from the changed slots and the new links."""
        if not self.incremental:
            return
        if any(orphaned(self.b, self.hop, a, c) for a, c in removed):
            self._bfs_hops()
            return
        seeds = [s for s in changed if s not in self.hop] + [x for e in added for x in e]
        label_from(self.b, self.hop, seeds)

    def _bfs_hops(self) -> None:
        self.full_recomputes += 1
        lengths = nx.multi_source_dijkstra_path_length(self.graph(), self.bases) if self.bases else {}
        self.hop = {s: int(d) for s, d in lengths.items()}

    def path_to(self, s: int) -> tuple[int, ...]:
        """Shortest path (in hops) from the nearest base station to slot s."""
        return hop_path(self.b, self.hop, s)

    def root(self, s: int) -> int:
        """The base station whose shortest path reaches slot s (8.1.5's closest source)."""
        return self.path_to(s)[0]

    def beside(self, paths: Iterable[tuple[int, ...]]) -> set[int]:
        """The slots of `paths` and their neighbours, base stations aside: where another push
        of the step would run beside them."""
        return slots_beside(self.b, self.bases, paths)

    def detour(self, exp: Expansion, avoid: set[int]) -> tuple[int, ...] | None:
        """A shortest path from exp's base station to its driver's slot through no slot of
        `avoid` (the step's other pushes and the slots next to them) nor another base station;
        None if there is none."""
        return find_detour(self.b, self.bases, exp, avoid)
