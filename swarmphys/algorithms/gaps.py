"""Expansion from {i} in F0 (8.1.4): the lone-direction probes out of a robot's angular gaps."""

from __future__ import annotations

import math
from collections.abc import Mapping

from swarmphys.algorithms.items import GapItem
from swarmphys.algorithms.rips import Bearings, angular_gaps

__all__ = ["GAP_EXCLUSION", "THESIS_LONE_GAP", "gap_bearing", "gap_items"]

_TWO_PI = 2.0 * math.pi
# A lone-direction probe is not sent within this angle of a neighbour: the apex probes of the
# two bounding edges have already looked there (their apex lies 60-90 deg off the edge).
GAP_EXCLUSION = math.radians(80.0)
# The thesis expands from {i} in F0 only for a robot not attached to a fence edge, e.g. the end
# of a single file in a narrow passage (8.1.4): a gap of at least 240 degrees around it.
THESIS_LONE_GAP = 4.0 * math.pi / 3.0


def gap_items(b: Bearings, node: int, directions: int, thesis: bool, tol: float) -> list[GapItem]:
    """The probes out of `node`'s angular gaps, `directions` to a turn: every direction when it
    has no neighbour, else those more than `GAP_EXCLUSION` inside a gap (the thesis rules: only
    in a gap of at least `THESIS_LONE_GAP`)."""
    step = _TWO_PI / directions
    out = []
    for gap in angular_gaps(b, node, tol):
        if gap.start is None:
            out += [GapItem(node, -1, m) for m in range(directions)]
            continue
        if thesis and gap.width < THESIS_LONE_GAP:
            continue
        m = 1
        while m * step < gap.width - GAP_EXCLUSION:
            if m * step > GAP_EXCLUSION:
                out.append(GapItem(node, gap.start, m))
            m += 1
    return out


def gap_bearing(b: Bearings, start: Mapping[int, float], item: GapItem, directions: int) -> float:
    """The bearing (driver frame) of probe `item`: m steps counter-clockwise from its reference
    neighbour, or from the node's random start direction `start[node]` when it has none."""
    step = _TWO_PI / directions
    if item.ref < 0:
        return start[item.node] + item.m * step
    return b[item.node][item.ref] + item.m * step
