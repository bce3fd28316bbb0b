"""Occupancy-grid maps (map_server PGM + YAML) built cell by cell: the pillared arena whose
dispatch benchmarks/dispatch.py measures, and the yard of posts the map tests import.

Each builder writes `<name>.pgm` and `<name>.yaml` into a folder and returns the YAML's path; the
same arguments give the same bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = ["ARENA_EVENTS", "ARENA_PILLARS", "pillared_arena", "small_room", "write_grid", "yard"]

FREE, OCCUPIED = 254, 0
# The arena: 5 x 5 m, nine round pillars 0.3 m across on a 0.8 m pitch (gaps of 0.5 m, 2.4
# diameters of a robot of R = 0.105), centred on (2.5, 2.5).
ARENA_PILLARS: tuple[tuple[float, float], ...] = tuple(
    (1.7 + 0.8 * i, 1.7 + 0.8 * j) for j in range(3) for i in range(3)
)
# Ten fires among the pillars: the middles of the four squares they make, and six gaps between
# two pillars side by side.
ARENA_EVENTS: tuple[tuple[float, float], ...] = (
    (2.1, 2.1),
    (2.9, 2.1),
    (2.1, 2.9),
    (2.9, 2.9),
    (2.1, 1.7),
    (2.9, 2.5),
    (2.5, 2.1),
    (1.7, 2.9),
    (2.1, 3.3),
    (3.3, 2.1),
)


def write_grid(folder: Path, name: str, grey: np.ndarray, resolution: float) -> Path:
    """A binary PGM of the grey values (row 0 at the top) and its YAML, origin (0, 0)."""
    folder.mkdir(parents=True, exist_ok=True)
    h, w = grey.shape
    (folder / f"{name}.pgm").write_bytes(f"P5\n{w} {h}\n255\n".encode() + grey.astype(np.uint8).tobytes())
    text = (
        f"image: {name}.pgm\nresolution: {resolution}\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    path = folder / f"{name}.yaml"
    path.write_text(text)
    return path


def small_room(folder: Path, pillar: bool = False) -> Path:
    """A 3 x 2 m room of 0.1 m cells with 1-cell walls (with `pillar`, a 0.4 x 0.4 m pillar in
    it); its map YAML."""
    grey = np.full((20, 30), OCCUPIED, dtype=np.uint8)
    grey[1:19, 1:29] = FREE
    if pillar:
        grey[8:12, 12:16] = OCCUPIED
    return write_grid(folder, "room", grey, 0.1)


def _room(size: float, resolution: float, wall: int = 2) -> np.ndarray:
    n = round(size / resolution)
    grey = np.full((n, n), OCCUPIED, dtype=np.uint8)
    grey[wall:-wall, wall:-wall] = FREE
    return grey


def _disc(grey: np.ndarray, resolution: float, centre: tuple[float, float], diameter: float) -> None:
    """The cells whose centre lies within diameter / 2 of a map point, made occupied."""
    n = grey.shape[0]
    rows, cols = np.mgrid[0:n, 0:n]
    x, y = (cols + 0.5) * resolution, (n - rows - 0.5) * resolution
    grey[np.hypot(x - centre[0], y - centre[1]) <= diameter / 2.0] = OCCUPIED


def pillared_arena(folder: Path, resolution: float = 0.05, diameter: float = 0.3) -> Path:
    """The 5 x 5 m arena with the nine round pillars of ARENA_PILLARS."""
    grey = _room(5.0, resolution)
    for c in ARENA_PILLARS:
        _disc(grey, resolution, c, diameter)
    return write_grid(folder, "arena", grey, resolution)


def yard(
    folder: Path,
    posts: Sequence[tuple[float, float, float]] = ((2.0, 2.0, 0.0), (4.0, 4.0, 0.6)),
    size: float = 6.0,
    resolution: float = 0.05,
) -> Path:
    """A square yard with posts (x, y, diameter); a diameter of 0 is the one cell at (x, y)."""
    grey = _room(size, resolution)
    n = grey.shape[0]
    for x, y, d in posts:
        if d <= 0.0:
            grey[n - 1 - int(y / resolution), int(x / resolution)] = OCCUPIED
        else:
            _disc(grey, resolution, (x, y), d)
    return write_grid(folder, "yard", grey, resolution)
