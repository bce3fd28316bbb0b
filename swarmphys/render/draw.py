"""Draw one :class:`~swarmphys.snapshot.Snapshot` of a run the way the thesis figures do.

The renderer only *reads* the scenario and the snapshot.  Everything that does not change
between frames (the floor plan, the free-space mask of the visibility layer, the fonts) is
prepared once in the constructor, so a frame costs one background copy, one alpha blend
of the visibility layer and a few draw calls per robot and per edge.

pygame is imported lazily (see :mod:`swarmphys.render._pg`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from swarmphys.render._pg import even, pygame_module
from swarmphys.render.legend import draw_legend, draw_scale_bar, legend_entries, legend_panel, scale_bar
from swarmphys.scenario.spec import Point, Scenario
from swarmphys.snapshot import DispatchView, EdgeKind, Snapshot

__all__ = ["COLORS", "EDGE_COLORS", "FrameRenderer", "speed_label"]

RGB = tuple[int, int, int]

COLORS: dict[str, Any] = {
    "background": (255, 255, 255),
    "wall": (40, 40, 40),
    "obstacle_fill": (215, 215, 215),
    "visibility": (255, 236, 140, 90),  # pale yellow, low alpha (RGBA)
    "body": (70, 70, 70),
    "tick": (250, 250, 250),
    "base": (0, 200, 230),  # cyan
    "just_placed": (230, 0, 230),  # magenta
    "moving": (255, 140, 0),  # orange
    "failed": (120, 120, 120),  # grey X
    "caption_bg": (242, 242, 242),
    "caption_line": (180, 180, 180),
    "caption_text": (20, 20, 20),
    "unreached": (200, 0, 90),  # hatching of free space no robot saw at the end
    "event": (255, 70, 0),  # the intensity field (alpha follows the intensity) and its centre
    "leader": (220, 0, 0),
    "car": (130, 0, 200),  # rings of the cars, their trails and targets
    "route": (190, 150, 235),
    "moved": (150, 150, 150),
    "steer": (20, 20, 20),
}

HATCH_SPACING = 8  # pixels between the hatch lines of unreached regions

EDGE_COLORS: dict[int, RGB] = {
    EdgeKind.NORMAL: (0, 0, 0),
    EdgeKind.FENCE: (230, 0, 0),
    EdgeKind.OBSTACLE: (0, 60, 235),
    EdgeKind.FROZEN: (0, 170, 0),
}
# Draw order: the informative kinds on top of the plain ones.
_EDGE_ORDER = (EdgeKind.NORMAL, EdgeKind.FROZEN, EdgeKind.OBSTACLE, EdgeKind.FENCE)


def speed_label(speedup: float) -> str:
    """How much faster than real time a clock runs: "x40", "x2.5", "x0.5"."""
    return f"x{speedup:.0f}" if speedup >= 10 else f"x{speedup:.2g}"


def _scenario_points(scn: Scenario) -> list[Point]:
    pts: list[Point] = list(scn.boundary)
    for poly in (*scn.obstacles, *scn.barriers):
        pts.extend(poly)
    pts.extend(scn.base_stations)
    return pts


class FrameRenderer:
    """Turns snapshots of one scenario into pygame surfaces of a fixed size.

    ``size`` is rounded down to even numbers (libx264 needs even frame sizes).  The
    scenario's bounding box (boundary, obstacles, barriers, base stations) is fitted below
    a caption strip with a margin, keeping the aspect ratio, y axis pointing up.
    """

    def __init__(
        self,
        scn: Scenario,
        size: tuple[int, int] = (960, 720),
        *,
        margin: int | None = None,
        view: tuple[float, float, float] | None = None,
        speedup: float | None = None,
        legend: bool = True,
    ) -> None:
        pg = pygame_module()
        self.scn = scn
        self.legend = legend  # the key of the colours and a scale bar on every frame
        self._legends: dict[tuple[bool, bool], Any] = {}
        self._scale_bar: Any = None
        self.speedup = speedup  # simulated seconds per second of video, shown as "x40" in the caption
        w, h = even(size[0], 16), even(size[1], 16)
        self.size: tuple[int, int] = (w, h)

        # Caption strip and fonts.
        font_px = max(12, round(min(h / 30, w / 40)))
        self._font = pg.font.Font(None, font_px)
        self._small_font = pg.font.Font(None, max(11, round(0.75 * font_px)))
        self.caption_height = self._font.get_linesize() + 8

        # World -> screen transform fitting the bounding box.
        self.margin = margin if margin is not None else max(6, round(0.03 * min(w, h)))
        pts = np.asarray(_scenario_points(scn), dtype=float).reshape(-1, 2)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        span = np.maximum(hi - lo, 1e-9)
        avail_w = max(1, w - 2 * self.margin)
        avail_h = max(1, h - self.caption_height - 2 * self.margin)
        self.scale = float(min(avail_w / span[0], avail_h / span[1]))  # pixels per metre
        cx, cy = (lo + hi) / 2.0
        if view is not None:  # (centre x, centre y, pixels per metre): a zoomed or panned window
            cx, cy, self.scale = (float(v) for v in view)
        self.view: tuple[float, float, float] = (float(cx), float(cy), self.scale)
        self._sx0 = w / 2.0 - cx * self.scale  # screen x = sx0 + x * scale
        self._sy0 = (
            self.caption_height + self.margin + avail_h / 2.0 + cy * self.scale
        )  # screen y = sy0 - y*scale

        # Line widths (pixels).
        self.wall_width = max(2, round(min(w, h) / 240))
        self.edge_width = 1 if min(w, h) < 600 else 2

        # Static layers.
        self._walls = [(self.world_to_screen(*a), self.world_to_screen(*b)) for a, b in scn.walls()]
        self._wall_vertices = sorted({p for seg in self._walls for p in seg})
        self._background = pg.Surface((w, h))
        self._background.fill(COLORS["background"])
        for poly in scn.obstacles:
            spoly = [self.world_to_screen(*p) for p in poly]
            if len(spoly) >= 3:
                pg.draw.polygon(self._background, COLORS["obstacle_fill"], spoly)
        # Free-space mask: visibility disks are clipped to the inside of the boundary minus
        # the obstacles (multiplied into the alpha channel once per frame).
        self._free_mask = pg.Surface((w, h), pg.SRCALPHA)
        self._free_mask.fill((255, 255, 255, 0))
        if len(scn.boundary) >= 3:
            pg.draw.polygon(
                self._free_mask, (255, 255, 255, 255), [self.world_to_screen(*p) for p in scn.boundary]
            )
            for poly in scn.obstacles:
                if len(poly) >= 3:
                    pg.draw.polygon(
                        self._free_mask, (255, 255, 255, 0), [self.world_to_screen(*p) for p in poly]
                    )
        else:
            self._free_mask.fill((255, 255, 255, 255))
        self._vis_layer = pg.Surface((w, h), pg.SRCALPHA)
        self._base_markers = [self.world_to_screen(*p) for p in scn.base_stations]
        self._hatch_layer: Any = None
        self._fields: dict[tuple[float, float, float, float], Any] = {}

    # ------------------------------------------------------------------ geometry

    def world_to_screen(self, x: float, y: float) -> tuple[int, int]:
        """Pixel (column, row) of the world point (x, y)."""
        return (round(self._sx0 + x * self.scale), round(self._sy0 - y * self.scale))

    def screen_to_world(self, px: float, py: float) -> tuple[float, float]:
        """The world point under the pixel (column, row): the inverse of :meth:`world_to_screen`."""
        return ((px - self._sx0) / self.scale, (self._sy0 - py) / self.scale)

    def world_to_screen_array(self, points: np.ndarray | Sequence[Point]) -> np.ndarray:
        """Vectorised :meth:`world_to_screen`: (n, 2) world -> (n, 2) int pixels."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        out = np.empty(p.shape, dtype=np.int64)
        out[:, 0] = np.rint(self._sx0 + p[:, 0] * self.scale)
        out[:, 1] = np.rint(self._sy0 - p[:, 1] * self.scale)
        return out

    def length_to_pixels(self, length: float) -> float:
        return float(length) * self.scale

    # ------------------------------------------------------------------ drawing

    def render(self, snapshot: Snapshot) -> Any:
        """A new ``pygame.Surface`` of :attr:`size` showing ``snapshot``."""
        pg = pygame_module()
        surf = self._background.copy()
        snap = snapshot
        n = len(snap.ids)
        pos = np.asarray(snap.positions, dtype=float).reshape(-1, 2)
        spos = self.world_to_screen_array(pos)
        alive = np.asarray(snap.alive, dtype=bool).reshape(-1)
        alive_idx = np.flatnonzero(alive)

        # 1. visibility disks: one alpha layer, clipped to free space, blended once.
        rv = round(self.length_to_pixels(snap.visibility))
        if rv >= 1 and alive_idx.size:
            layer = self._vis_layer
            layer.fill((0, 0, 0, 0))
            col = COLORS["visibility"]
            circle = pg.draw.circle
            for x, y in spos[alive_idx].tolist():
                circle(layer, col, (x, y), rv)
            layer.blit(self._free_mask, (0, 0), special_flags=pg.BLEND_RGBA_MULT)
            surf.blit(layer, (0, 0))

        # 1b. free space that stayed uncovered (final frame): hatched, outlined.
        if snap.unreached:
            self._draw_unreached(surf, snap.unreached)

        if snap.dispatch is not None:
            surf.blit(self._field(snap.dispatch), (0, 0))

        # 2. walls (thick dark lines, obstacle outlines included) and base-station markers.
        self._draw_walls(surf)
        body_r = max(2, round(self.length_to_pixels(snap.radius)))
        for p in self._base_markers:
            pg.draw.circle(surf, COLORS["base"], p, body_r + 3, 1)

        # 3. network edges by kind.
        edges = np.asarray(snap.edges, dtype=np.int64).reshape(-1, 2)
        kinds = np.asarray(snap.edge_kinds, dtype=np.int64).reshape(-1)
        if edges.size and n:
            ok = (edges >= 0).all(axis=1) & (edges < n).all(axis=1)
            for kind in _EDGE_ORDER + tuple(k for k in np.unique(kinds).tolist() if k not in EDGE_COLORS):
                sel = ok & (kinds == kind)
                if not sel.any():
                    continue
                color = EDGE_COLORS.get(kind, (128, 128, 128))
                a = spos[edges[sel, 0]].tolist()
                b = spos[edges[sel, 1]].tolist()
                line = pg.draw.line
                for p, q in zip(a, b, strict=True):
                    line(surf, color, p, q, self.edge_width)

        if snap.dispatch is not None:
            self._draw_plan(surf, snap.dispatch, body_r)

        # 4. robot bodies at true size.
        if n:
            self._draw_robots(surf, snap, spos, alive, body_r)
        if snap.dispatch is not None:
            self._draw_group(surf, snap, spos, body_r)

        # 5. caption strip, then the key of the colours and a scale bar in metres.
        self._draw_caption(surf, snap, int(alive_idx.size), n)
        if self.legend:
            draw_legend(
                surf, self._legend(snap.dispatch is not None, bool(snap.unreached)), self.caption_height
            )
            if self._scale_bar is None:
                self._scale_bar = scale_bar(self._small_font, self.length_to_pixels(1.0), self.size[0])
            draw_scale_bar(surf, self._scale_bar)
        return surf

    def _hatch(self) -> Any:
        """A full-frame layer of diagonal hatch lines (made once)."""
        if self._hatch_layer is None:
            pg = pygame_module()
            w, h = self.size
            layer = pg.Surface((w, h), pg.SRCALPHA)
            layer.fill((0, 0, 0, 0))
            col = (*COLORS["unreached"], 255)
            for k in range(-h, w, HATCH_SPACING):
                pg.draw.line(layer, col, (k, h), (k + h, 0), 1)
            self._hatch_layer = layer
        return self._hatch_layer

    def _draw_unreached(self, surf: Any, regions: tuple[tuple[np.ndarray, ...], ...]) -> None:
        """Hatch each region (its outer ring filled, its holes cut out) and outline it."""
        pg = pygame_module()
        mask = pg.Surface(self.size, pg.SRCALPHA)
        mask.fill((0, 0, 0, 0))
        outlines = []
        for rings in regions:
            pts = [self.world_to_screen_array(r).tolist() for r in rings]
            if len(pts[0]) >= 3:
                pg.draw.polygon(mask, (255, 255, 255, 255), pts[0])
                outlines.append(pts[0])
            for hole in pts[1:]:
                if len(hole) >= 3:
                    pg.draw.polygon(mask, (0, 0, 0, 0), hole)
        mask.blit(self._hatch(), (0, 0), special_flags=pg.BLEND_RGBA_MULT)
        surf.blit(mask, (0, 0))
        for pts in outlines:
            pg.draw.polygon(surf, COLORS["unreached"], pts, 1)

    # ------------------------------------------------------------------ dispatch

    def _field(self, view: DispatchView) -> Any:
        """The event's intensity field out to R_E in six bands of f_E / peak (the contour circles
        of 7.6.1; bands also keep GIF palettes small), clipped to free space; cached per event."""
        key = (view.event[0], view.event[1], view.lam, view.support)
        layer = self._fields.get(key)
        if layer is not None:
            return layer
        pg = pygame_module()
        w, h = self.size
        cols = (np.arange(w) - self._sx0) / self.scale - view.event[0]
        rows = (self._sy0 - np.arange(h)) / self.scale - view.event[1]
        r2 = rows[:, None] ** 2 + cols[None, :] ** 2
        level = np.ceil(6.0 * np.exp(-0.5 * view.lam * r2)) / 6.0  # 1/6, 2/6, ... of the peak
        alpha = np.where(r2 <= view.support**2, 25.0 + 145.0 * level, 0.0)
        rgba = np.empty((h, w, 4), dtype=np.uint8)
        rgba[..., :3] = COLORS["event"]
        rgba[..., 3] = alpha.astype(np.uint8)
        layer = pg.image.frombuffer(rgba.tobytes(), (w, h), "RGBA").copy()
        layer.blit(self._free_mask, (0, 0), special_flags=pg.BLEND_RGBA_MULT)
        self._fields = {key: layer}  # one event at a time
        return layer

    def _draw_plan(self, surf: Any, view: DispatchView, r: int) -> None:
        """Routes, trails, targets (and where moved ones came from), the event's centre."""
        pg = pygame_module()
        for route, trail in zip(view.routes, view.trails or [None] * len(view.routes), strict=False):
            pts = ([tuple(trail[0])] if trail is not None and len(trail) else []) + list(route)
            if len(pts) >= 2:
                pg.draw.lines(surf, COLORS["route"], False, self.world_to_screen_array(pts).tolist(), 1)
        for trail in view.trails:
            if len(trail) >= 2:
                pg.draw.lines(surf, COLORS["car"], False, self.world_to_screen_array(trail).tolist(), 2)
        for p in view.moved_from:
            x, y = self.world_to_screen(*p)
            d = max(3, r // 2)
            pg.draw.line(surf, COLORS["moved"], (x - d, y - d), (x + d, y + d), 2)
            pg.draw.line(surf, COLORS["moved"], (x - d, y + d), (x + d, y - d), 2)
        for p in view.targets:
            x, y = self.world_to_screen(*p)
            pg.draw.circle(surf, COLORS["car"], (x, y), r, 2)
            pg.draw.line(surf, COLORS["car"], (x - r, y), (x + r, y), 1)
            pg.draw.line(surf, COLORS["car"], (x, y - r), (x, y + r), 1)
        ex, ey = self.world_to_screen(*view.event)
        pg.draw.circle(surf, COLORS["event"], (ex, ey), max(3, r // 2 + 2))
        pg.draw.circle(surf, COLORS["leader"], (ex, ey), max(3, r // 2 + 2), 1)

    def _draw_group(self, surf: Any, snap: Snapshot, spos: np.ndarray, r: int) -> None:
        """Rings round the leader and the cars; each car's front wheel at its steering angle."""
        pg = pygame_module()
        view = snap.dispatch
        assert view is not None
        index = {int(rid): k for k, rid in enumerate(np.asarray(snap.ids).reshape(-1))}
        if view.leader in index:
            pg.draw.circle(surf, COLORS["leader"], spos[index[view.leader]].tolist(), r + 3, 2)
        steer = dict(zip(view.cars, view.steering, strict=False))
        for rid in view.cars:
            if rid not in index:
                continue
            k = index[rid]
            x, y = spos[k].tolist()
            pg.draw.circle(surf, COLORS["car"], (x, y), r + 3, 2)
            heading = float(snap.angles[k])
            gamma = steer.get(rid, 0.0)
            fx, fy = x + 0.55 * r * math.cos(heading), y - 0.55 * r * math.sin(heading)
            a = heading + gamma
            half = 0.45 * r
            pg.draw.line(
                surf,
                COLORS["steer"],
                (fx - half * math.cos(a), fy + half * math.sin(a)),
                (fx + half * math.cos(a), fy - half * math.sin(a)),
                max(2, r // 4),
            )

    def _draw_walls(self, surf: Any) -> None:
        pg = pygame_module()
        col, wdt = COLORS["wall"], self.wall_width
        for a, b in self._walls:
            pg.draw.line(surf, col, a, b, wdt)
        if wdt >= 3:  # round the joints so corners do not show notches
            for p in self._wall_vertices:
                pg.draw.circle(surf, col, p, wdt // 2)

    def _draw_robots(self, surf: Any, snap: Snapshot, spos: np.ndarray, alive: np.ndarray, r: int) -> None:
        pg = pygame_module()
        n = len(spos)
        ids = np.asarray(snap.ids).reshape(-1)
        base = np.asarray(snap.base, dtype=bool).reshape(-1) & alive
        moving = np.asarray(snap.moving, dtype=bool).reshape(-1) & alive & ~base
        just = (ids == snap.just_placed) & alive if snap.just_placed >= 0 else np.zeros(n, dtype=bool)
        moving &= ~just
        plain = alive & ~base & ~moving & ~just
        angles = np.asarray(snap.angles, dtype=float).reshape(-1)
        ticks = r >= 4
        tick_w = max(1, r // 5)
        circle, line = pg.draw.circle, pg.draw.line

        def bodies(mask: np.ndarray, color: RGB) -> None:
            idx = np.flatnonzero(mask)
            if not idx.size:
                return
            pts = spos[idx].tolist()
            for x, y in pts:
                circle(surf, color, (x, y), r)
            idx = idx[np.isfinite(angles[idx])]  # a NaN heading is unknown (a replayed state file)
            if ticks and idx.size:
                a = angles[idx]
                c, s = np.cos(a), -np.sin(a)  # screen y points down
                p0 = spos[idx] + np.stack([c, s], axis=1) * (0.4 * r)
                p1 = spos[idx] + np.stack([c, s], axis=1) * (0.95 * r)
                for u, v in zip(np.rint(p0).tolist(), np.rint(p1).tolist(), strict=True):
                    line(surf, COLORS["tick"], u, v, tick_w)

        bodies(plain, COLORS["body"])
        bodies(moving, COLORS["moving"])
        bodies(base, COLORS["base"])
        bodies(just, COLORS["just_placed"])

        dead = np.flatnonzero(~alive)
        if dead.size:
            d = max(3, round(r * 0.8))
            wdt = max(2, r // 3)
            col = COLORS["failed"]
            for x, y in spos[dead].tolist():
                line(surf, col, (x - d, y - d), (x + d, y + d), wdt)
                line(surf, col, (x - d, y + d), (x + d, y - d), wdt)

    def _legend(self, dispatch: bool, unreached: bool) -> Any:
        """The legend panel for frames of this kind (made once, then blitted)."""
        key = (dispatch, unreached)
        if key not in self._legends:
            rows = legend_entries(dispatch, unreached)
            self._legends[key] = legend_panel(self._small_font, COLORS, EDGE_COLORS, rows)
        return self._legends[key]

    def caption_text(self, snap: Snapshot, n_alive: int | None = None, n: int | None = None) -> str:
        """The caption line of ``snap``: name, step, cycle, robots alive, coverage, caption."""
        if n is None:
            n = len(snap.ids)
        if n_alive is None:
            n_alive = int(np.count_nonzero(snap.alive))
        parts = [
            self.scn.name,
            f"step {snap.step}",
            f"cycle {snap.cycle}",
            f"t {snap.time:.1f} s" + (f" {speed_label(self.speedup)}" if self.speedup else ""),
            f"robots {n_alive}" + (f"/{n}" if n_alive != n else ""),
        ]
        try:
            cov = float(snap.coverage)
        except (TypeError, ValueError):
            cov = math.nan
        if not math.isnan(cov):
            parts.append(f"coverage {100.0 * cov:.1f}%")
        if snap.computing >= 0:  # the forgetting factor at work (8.1.4)
            parts.append(f"computing {snap.computing}")
        if snap.caption:
            parts.append(str(snap.caption))
        return "   ".join(parts)

    def _draw_caption(self, surf: Any, snap: Snapshot, n_alive: int, n: int) -> None:
        pg = pygame_module()
        w = self.size[0]
        ch = self.caption_height
        pg.draw.rect(surf, COLORS["caption_bg"], (0, 0, w, ch))
        pg.draw.line(surf, COLORS["caption_line"], (0, ch - 1), (w, ch - 1), 1)
        text = self._font.render(
            self.caption_text(snap, n_alive, n), True, COLORS["caption_text"], COLORS["caption_bg"]
        )
        surf.blit(text, (6, (ch - text.get_height()) // 2 + 1), area=pg.Rect(0, 0, w - 12, ch))
