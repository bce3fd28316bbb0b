"""Local repair of hop labels after a node leaves, against a fresh multi-source BFS (networkx)."""

from __future__ import annotations

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.algorithms.hops import repair_after_loss


def _bfs(g: nx.Graph, bases: set[int]) -> dict[int, int]:
    return {n: int(d) for n, d in nx.multi_source_dijkstra_path_length(g, bases).items()}


@settings(max_examples=200, deadline=None)
@given(
    n=st.integers(3, 40),
    p=st.floats(0.05, 0.5),
    seed=st.integers(0, 10_000),
    k=st.integers(1, 3),
    pick=st.integers(0, 10_000),
)
def test_repair_matches_a_fresh_bfs(n: int, p: float, seed: int, k: int, pick: int) -> None:
    g = nx.gnp_random_graph(n, p, seed=seed)
    bases = set(range(min(k, n - 1)))
    hop = _bfs(g, bases)
    others = [v for v in g if v not in bases and v in hop]
    if not others:
        return
    lost = others[pick % len(others)]
    neighbours = list(g[lost])
    g.remove_node(lost)
    adj = {v: set(g[v]) for v in g}
    before = dict(hop)
    changed = repair_after_loss(adj, hop, bases, lost, neighbours)
    truth = _bfs(g, bases)
    assert hop == truth  # labels equal the BFS; nodes cut off from every base have none
    assert changed == {v for v in before if v != lost and before[v] != truth.get(v)}


def test_a_node_with_another_parent_keeps_its_label() -> None:
    # base 0 - 1 - 3 and 0 - 2 - 3: losing 1 leaves 3 at hop 2 through 2
    adj = {0: {2}, 2: {0, 3}, 3: {2}}
    hop = {0: 0, 1: 1, 2: 1, 3: 2}
    assert repair_after_loss(adj, hop, {0}, 1, [0, 3]) == set()
    assert hop == {0: 0, 2: 1, 3: 2}
