"""The key of every frame: what the colours mean, and a scale bar in metres.

Drawn in a corner of the frame, below the caption strip, on a translucent panel so that the
network under it stays visible. The entries follow the colours of :mod:`swarmphys.render.draw`.
"""

from __future__ import annotations

import math
from typing import Any

from swarmphys.render._pg import pygame_module
from swarmphys.snapshot import EdgeKind

__all__ = ["LEGEND_ROBOTS", "draw_legend", "draw_scale_bar", "legend_entries", "nice_length"]

# (label, colour key, glyph): robots and markers of the coverage phase
LEGEND_ROBOTS: tuple[tuple[str, str, str], ...] = (
    ("robot", "body", "disc"),
    ("base station", "base", "disc"),
    ("moving", "moving", "disc"),
    ("just placed", "just_placed", "disc"),
    ("failed", "failed", "cross"),
)
# (label, edge kind): the thesis figures' edge colours (9.1)
LEGEND_EDGES: tuple[tuple[str, int], ...] = (
    ("link", EdgeKind.NORMAL),
    ("fence (open side)", EdgeKind.FENCE),
    ("obstacle side", EdgeKind.OBSTACLE),
    ("frozen (no work)", EdgeKind.FROZEN),
)
LEGEND_DISPATCH: tuple[tuple[str, str, str], ...] = (
    ("event", "event", "disc"),
    ("leader", "leader", "ring"),
    ("car, trail, target", "car", "ring"),
)


def nice_length(max_length: float) -> float:
    """The largest 1, 2 or 5 times a power of ten not above `max_length` (metres), for the bar."""
    if max_length <= 0.0 or not math.isfinite(max_length):
        return 0.0
    p = 10.0 ** math.floor(math.log10(max_length))
    for m in (5.0, 2.0, 1.0):
        if m * p <= max_length:
            return m * p
    return p


def legend_entries(dispatch: bool, unreached: bool) -> list[tuple[str, str, Any]]:
    """The rows of the legend of one frame: (label, glyph, colour key or edge kind)."""
    rows: list[tuple[str, str, Any]] = [(label, glyph, key) for label, key, glyph in LEGEND_ROBOTS]
    rows += [(label, "edge", kind) for label, kind in LEGEND_EDGES]
    rows.append(("in sight (r_v)", "patch", "visibility"))
    if unreached:
        rows.append(("not covered", "hatch", "unreached"))
    if dispatch:
        rows += [(label, glyph, key) for label, key, glyph in LEGEND_DISPATCH]
    return rows


def _glyph(surf: Any, glyph: str, colour: Any, x: int, y: int, s: int) -> None:
    pg = pygame_module()
    c = (x + s // 2, y + s // 2)
    if glyph == "disc":
        pg.draw.circle(surf, colour, c, s // 2 - 1)
    elif glyph == "ring":
        pg.draw.circle(surf, colour, c, s // 2 - 1, 2)
    elif glyph == "cross":
        pg.draw.line(surf, colour, (x + 2, y + 2), (x + s - 3, y + s - 3), 2)
        pg.draw.line(surf, colour, (x + 2, y + s - 3), (x + s - 3, y + 2), 2)
    elif glyph == "edge":
        pg.draw.line(surf, colour, (x, c[1]), (x + s, c[1]), 2)
    elif glyph == "hatch":
        for k in range(0, s, 4):
            pg.draw.line(surf, colour, (x + k, y + s - 1), (x + min(s - 1, k + s // 2), y + s // 2), 1)
    else:  # a patch of a translucent colour, drawn opaque
        pg.draw.rect(surf, colour[:3], (x, y + 2, s, s - 4))


def draw_legend(
    surf: Any, font: Any, colours: dict[str, Any], edge_colours: dict[int, Any], top: int, rows: list
) -> None:
    """The legend panel in the top-right corner, just below the caption strip (`top` pixels)."""
    pg = pygame_module()
    s = max(8, font.get_linesize() - 2)
    labels = [font.render(label, True, (20, 20, 20)) for label, _, _ in rows]
    w = max(t.get_width() for t in labels) + s + 14
    h = len(rows) * (s + 2) + 8
    x0 = surf.get_width() - w - 6
    panel = pg.Surface((w, h), pg.SRCALPHA)
    panel.fill((255, 255, 255, 210))
    surf.blit(panel, (x0, top + 6))
    pg.draw.rect(surf, (180, 180, 180), (x0, top + 6, w, h), 1)
    for k, ((_, glyph, key), text) in enumerate(zip(rows, labels, strict=True)):
        y = top + 10 + k * (s + 2)
        colour = edge_colours[key] if glyph == "edge" else colours[key]
        _glyph(surf, glyph, colour, x0 + 4, y, s)
        surf.blit(text, (x0 + s + 10, y + (s - text.get_height()) // 2))


def draw_scale_bar(surf: Any, font: Any, pixels_per_metre: float) -> float:
    """A bar of a round length (about a fifth of the frame width) in the bottom-left corner;
    returns its length in metres (0 when the frame is too small for one)."""
    pg = pygame_module()
    w, h = surf.get_size()
    metres = nice_length(0.2 * w / pixels_per_metre) if pixels_per_metre > 0 else 0.0
    px = round(metres * pixels_per_metre)
    if px < 4:
        return 0.0
    label = font.render(f"{metres:g} m", True, (20, 20, 20))
    x, y = 10, h - 10
    back = pg.Surface((px + label.get_width() + 18, label.get_height() + 8), pg.SRCALPHA)
    back.fill((255, 255, 255, 200))
    surf.blit(back, (x - 4, y - label.get_height() - 4))
    pg.draw.line(surf, (20, 20, 20), (x, y - 3), (x + px, y - 3), 3)
    pg.draw.line(surf, (20, 20, 20), (x, y - 8), (x, y), 2)
    pg.draw.line(surf, (20, 20, 20), (x + px, y - 8), (x + px, y), 2)
    surf.blit(label, (x + px + 8, y - label.get_height()))
    return metres
