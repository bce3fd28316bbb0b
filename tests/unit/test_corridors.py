"""The free ends of a corridor's axis (analysis/corridors.py), on axes drawn by hand: what
pruning may take off without cutting the axis."""

from __future__ import annotations

import numpy as np

from swarmphys.analysis.corridors import _ends, _prune


def _axis(rows: list[str]) -> np.ndarray:
    return np.array([[c == "#" for c in r] for r in rows], dtype=bool)


def test_a_line_s_two_tips_are_its_free_ends_and_nothing_else() -> None:
    """A straight run of five cells: its two tips (one neighbour each) are the free ends; the
    inner cells have two neighbours on opposite sides and are not."""
    ends = _ends(_axis(["#####"]))
    assert ends.tolist() == [[True, False, False, False, True]]


def test_a_block_of_four_is_no_free_end() -> None:
    """Catches "at most two neighbours" dropped from the rule (either of the two conditions
    enough): each cell of a 2 x 2 block has three neighbours side by side, one group, and is no
    free end by the documented rule (at most two neighbours, and those side by side); with the
    conditions joined by `or` all four would be, and pruning would eat the block."""
    block = _axis(["##", "##"])
    assert not _ends(block).any()
    assert _prune(block, 5).sum() == 4


def test_a_corner_and_a_branch_point_are_no_free_ends() -> None:
    """The corner of an L (two neighbours not side by side) and the middle of a T (three in
    three groups) hold the axis together; only the tips of the arms are free ends."""
    ell = _axis(["#..", "#..", "###"])
    assert _ends(ell).tolist() == [[True, False, False], [False, False, False], [False, False, True]]
    tee = _axis(["#####", "..#..", "..#.."])
    assert _ends(tee).tolist() == [
        [True, False, False, False, True],
        [False, False, False, False, False],
        [False, False, True, False, False],
    ]
