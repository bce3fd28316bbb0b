"""The passability check of a simplified floor: the regions robot centres can reach (cells with
clearance >= R) must be connected the same way on the polygon written as on the map."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

__all__ = ["EIGHT", "passability_faults"]

EIGHT = np.ones((3, 3), dtype=bool)  # 8-connectivity of cells


def _components(reach: np.ndarray, min_cells: float) -> tuple[np.ndarray, set[int]]:
    """The 8-connected components of reach, and the labels of those of at least min_cells."""
    labels, n = ndimage.label(reach, structure=EIGHT)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    return labels, {k for k in range(1, n + 1) if sizes[k] >= min_cells}


def _seams(labels: np.ndarray, within: np.ndarray) -> np.ndarray:
    """Cells of `within` where the territories of different labels meet (each cell of `within`
    takes the label of its nearest labelled cell)."""
    seeds = within & (labels > 0)
    if not seeds.any():
        return within
    _, idx = ndimage.distance_transform_edt(~seeds, return_indices=True)
    owner = np.where(within, labels[idx[0], idx[1]], 0)
    hi = ndimage.maximum_filter(owner, footprint=EIGHT, mode="constant", cval=0)
    lo = ndimage.minimum_filter(np.where(within, owner, np.iinfo(owner.dtype).max), footprint=EIGHT)
    return within & (hi != lo)


def passability_faults(before: np.ndarray, after: np.ndarray, min_cells: float) -> np.ndarray:
    """Where the regions robot centres can reach (cells with clearance >= R) are connected
    differently after than before: the overlaps of sizeable components must pair them one to one.
    Returns the cells to fix (empty when none): where a region was cut or joined, or a region
    that vanished or appeared."""
    l0, big0 = _components(before, min_cells)
    l1, big1 = _components(after, min_cells)
    both = (l0 > 0) & (l1 > 0)
    # the (region before, region after) pairs that overlap, in (before, after) order: one key
    # per pair, as a row-wise unique of the two labels is a slow sort
    width = int(l1.max(initial=0)) + 1  # (initial: an empty raster has no regions, no pairs)
    keys = np.unique(l0[both].astype(np.int64) * width + l1[both])
    pairs = np.column_stack([keys // width, keys % width])
    to1: dict[int, set[int]] = {}
    to0: dict[int, set[int]] = {}
    for a, b in pairs.tolist():
        to1.setdefault(a, set()).add(b)
        to0.setdefault(b, set()).add(a)
    faults = np.zeros(before.shape, dtype=bool)
    for a in big0:
        into = to1.get(a, set()) & big1
        if not into:  # a region robots could reach is gone
            faults |= l0 == a
        elif len(into) > 1:  # cut in two: where the parts' territories meet
            part = l0 == a
            faults |= _seams(np.where(np.isin(l1, list(into)), l1, 0), part)
    for b in big1:
        into = to0.get(b, set()) & big0
        if not into:
            faults |= l1 == b
        elif len(into) > 1:  # joined: a new passage
            part = l1 == b
            faults |= _seams(np.where(np.isin(l0, list(into)), l0, 0), part)
    return faults
