"""The key of every frame: what the colours mean, and a scale bar in metres.

Drawn in a corner of the frame, below the caption strip, on a translucent panel so that the
network under it stays visible. The entries follow the colours of :mod:`swarmphys.render.draw`.
"""

from __future__ import annotations

import math
from typing import Any

from swarmphys.render._pg import pygame_module
from swarmphys.snapshot import EdgeKind

__all__ = [
    "LEGEND_ROBOTS",
    "draw_legend",
    "draw_scale_bar",
    "legend_entries",
    "legend_panel",
    "nice_length",
    "scale_bar",
]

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


def legend_panel(font: Any, colours: dict[str, Any], edge_colours: dict[int, Any], rows: list) -> Any:
    """The legend as a translucent panel surface (drawn once per renderer and set of rows)."""
    pg = pygame_module()
    s = max(8, font.get_linesize() - 2)
    labels = [font.render(label, True, (20, 20, 20)) for label, _, _ in rows]
    w = max(t.get_width() for t in labels) + s + 14
    h = len(rows) * (s + 2) + 8
    panel = pg.Surface((w, h), pg.SRCALPHA)
    panel.fill((255, 255, 255, 210))
    pg.draw.rect(panel, (180, 180, 180), (0, 0, w, h), 1)
    for k, ((_, glyph, key), text) in enumerate(zip(rows, labels, strict=True)):
        y = 4 + k * (s + 2)
        colour = edge_colours[key] if glyph == "edge" else colours[key]
        _glyph(panel, glyph, colour, 4, y, s)
        panel.blit(text, (s + 10, y + (s - text.get_height()) // 2))
    return panel


def draw_legend(surf: Any, panel: Any, top: int) -> None:
    """The legend panel in the top-right corner, just below the caption strip (`top` pixels)."""
    surf.blit(panel, (surf.get_width() - panel.get_width() - 6, top + 6))


def scale_bar(font: Any, pixels_per_metre: float, frame_width: int) -> Any | None:
    """A bar of a round length (about a fifth of the frame width) with its label, as a surface;
    None when the frame is too small for one."""
    pg = pygame_module()
    metres = nice_length(0.2 * frame_width / pixels_per_metre) if pixels_per_metre > 0 else 0.0
    px = round(metres * pixels_per_metre)
    if px < 4:
        return None
    label = font.render(f"{metres:g} m", True, (20, 20, 20))
    bar = pg.Surface((px + label.get_width() + 18, label.get_height() + 8), pg.SRCALPHA)
    bar.fill((255, 255, 255, 200))
    y = bar.get_height() - 6
    pg.draw.line(bar, (20, 20, 20), (4, y - 3), (4 + px, y - 3), 3)
    pg.draw.line(bar, (20, 20, 20), (4, y - 8), (4, y), 2)
    pg.draw.line(bar, (20, 20, 20), (4 + px, y - 8), (4 + px, y), 2)
    bar.blit(label, (px + 12, y - label.get_height()))
    return bar


def draw_scale_bar(surf: Any, bar: Any | None) -> None:
    """The scale bar in the bottom-left corner."""
    if bar is not None:
        surf.blit(bar, (6, surf.get_height() - bar.get_height() - 4))
