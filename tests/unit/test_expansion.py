"""Tests of swarmphys.algorithms.expansion: the planner's bookkeeping of its own work."""

from __future__ import annotations

import math

from swarmphys.algorithms.coverage import CoveragePlanner

# a file of three slots 1 m apart, base station 1 at the left end: 1 - 2 - 3
FILE = {1: {2: 0.0}, 2: {1: math.pi, 3: 0.0}, 3: {2: math.pi}}


def test_the_whole_graph_checks_are_counted_from_zero() -> None:
    """Catches the count of whole-graph fence checks (the state file's `full_checks`) starting
    above zero: a network no slot left has nothing unchecked, so a check asked for does not
    run and the count stays 0; once slot 3 leaves, the next check runs: 1."""
    p = CoveragePlanner("swarmphys")
    for s in FILE:
        p.new_slot(base=(s == 1))
    p.observe(FILE)
    assert p.full_check() == 0
    assert p.full_checks == 0
    p.drop_slot(3)
    p.full_check()
    assert p.full_checks == 1
