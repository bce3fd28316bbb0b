"""The live window: a run's snapshots drawn as they come, by the same renderer as the video.

A :class:`Viewer` is a snapshot sink like :class:`~swarmphys.render.Recorder`: the run calls it
with every snapshot, and it draws the frame, answers keys and mouse, paces frames to the
playback speed and, while paused, does not return (so the physics waits). It only reads
snapshots, so a run is the same with or without the window. ``q``, Esc or closing the window
raise :class:`~swarmphys.snapshot.StopRequested`, which ends the run cleanly.

pygame is imported lazily (see :mod:`swarmphys.render._pg`).
"""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from swarmphys.render._pg import pygame_module
from swarmphys.render.draw import COLORS, FrameRenderer, speed_label
from swarmphys.render.video import save_png
from swarmphys.snapshot import StopRequested
from swarmphys.world.physics import DT

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.scenario.spec import Scenario
    from swarmphys.snapshot import Snapshot

__all__ = ["HEADLESS_DRIVERS", "NoDisplay", "Viewer", "open_display"]

HEADLESS_DRIVERS = ("dummy", "offscreen")  # SDL video drivers that show nothing
RUN_HELP = "space pause  . one frame  +/- speed  s save PNG  wheel/drag zoom/pan  0 fit  q quit"
STILL_HELP = "s save PNG  wheel/drag zoom/pan  0 fit  q quit"
MIN_FPS, MAX_FPS = 0.5, 960.0  # playback speeds that + and - move between (frames per second)
POLL_S = 1.0 / 60.0  # how often events are read while waiting
ZOOM_STEP = 1.25  # one wheel notch


class NoDisplay(Exception):
    """There is no display to open a window on (the message says why)."""


@contextlib.contextmanager
def _stderr_silenced() -> Iterator[None]:
    """Send what C libraries write to file descriptor 2 to /dev/null for a moment."""
    saved = os.dup(2)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def open_display(driver: str | None = None) -> str:
    """Start SDL's video for a window and return the driver's name, or raise :class:`NoDisplay`.

    ``driver=None`` is the real check: DISPLAY or WAYLAND_DISPLAY must be set and SDL must open
    a video driver that shows something there. The headless default of the renderer
    (``SDL_VIDEODRIVER=dummy``, also set by scripts/setup.sh) is set aside for the window; any
    other driver the user named is kept. An explicit ``driver`` (tests: ``"dummy"``) is used as
    it is, without the check.
    """
    pg = pygame_module()
    if driver is None:
        x11, wayland = os.environ.get("DISPLAY"), os.environ.get("WAYLAND_DISPLAY")
        where = x11 or wayland
        if not where:
            raise NoDisplay("no display to open a window on (neither DISPLAY nor WAYLAND_DISPLAY is set)")
        if os.environ.get("SDL_VIDEODRIVER", "").lower() in (*HEADLESS_DRIVERS, ""):
            # the display that is set, so SDL does not try (and complain about) the other one
            os.environ.pop("SDL_VIDEODRIVER", None)
            if bool(x11) != bool(wayland):
                os.environ["SDL_VIDEODRIVER"] = "x11" if x11 else "wayland"
    else:
        os.environ["SDL_VIDEODRIVER"] = driver
    if pg.display.get_init() and (driver is None) == (pg.display.get_driver() in HEADLESS_DRIVERS):
        pg.display.quit()  # started earlier on the wrong kind of driver
    try:
        with _stderr_silenced():  # libwayland and X11 print their own complaints; ours is one line
            pg.display.init()
    except pg.error as e:
        raise NoDisplay(f"SDL cannot open the display {where!r}: {e}") from None
    name = str(pg.display.get_driver())
    if driver is None and (name in HEADLESS_DRIVERS or pg.display.get_num_displays() < 1):
        pg.display.quit()
        raise NoDisplay(f"SDL reports no display (video driver {name!r})")
    return name


def _is_key(ev: Any, chars: str, *keys: int) -> bool:
    return ev.key in keys or (getattr(ev, "unicode", "") or "") in tuple(chars)


class Viewer:
    """A resizable pygame window showing snapshots; a sink for ``run_coverage(on_snapshot=...)``.

    ``fps`` is the playback speed (frames drawn per second of wall time; the physics is the
    same at any speed), ``stride`` the physics steps between snapshots (for the speed-up shown;
    ``None`` for a still such as a replayed state file). ``wait`` is how the window lets wall
    time pass (``time.sleep``; tests pass a scripted one). PNGs that ``s`` saves go to ``png_dir``.
    """

    def __init__(
        self,
        scn: Scenario,
        *,
        size: tuple[int, int] = (960, 720),
        fps: float = 30.0,
        stride: int | None = None,
        png_dir: str | os.PathLike[str] = ".",
        driver: str | None = None,
        wait: Callable[[float], None] = time.sleep,
        title: str | None = None,
    ) -> None:
        self.driver = open_display(driver)
        pg = pygame_module()
        self.scn = scn
        self.fps = float(fps)
        self.stride = stride
        self.png_dir = Path(png_dir)
        self._wait = wait
        self._help_font = pg.font.Font(None, 20)
        self.help_height = self._help_font.get_linesize() + 6
        self.window = pg.display.set_mode(self._fit_desktop(size), pg.RESIZABLE)
        pg.display.set_caption(title or f"swarmphys: {scn.name}")
        self.view: tuple[float, float, float] | None = None  # (centre x, centre y, px/unit); None: fit
        self.renderer: FrameRenderer | None = None
        self._renderer_key: tuple[tuple[int, int], tuple[float, float, float] | None] | None = None
        self.paused = False
        self.finished = False  # the run is over: the window shows its last frame
        self.frames_drawn = 0  # snapshots shown
        self.last: Snapshot | None = None
        self.frame: Any = None  # the drawing of the last snapshot (what `s` saves)
        self.saved: list[Path] = []
        self.message = ""
        self._advance = False
        self._due = 0.0
        self._mouse: tuple[int, int] | None = None
        self._drag: tuple[int, int] | None = None

    # ------------------------------------------------------------------ layout

    def _fit_desktop(self, size: tuple[int, int]) -> tuple[int, int]:
        """The requested size, shrunk (aspect kept) to 90 % of the desktop when larger."""
        pg = pygame_module()
        w, h = int(size[0]), int(size[1]) + self.help_height
        desk = pg.display.get_desktop_sizes()
        if desk:
            dw, dh = desk[0]
            k = min(1.0, 0.9 * dw / w, 0.9 * dh / h)
            w, h = max(160, int(w * k)), max(120, int(h * k))
        return w, h

    @property
    def drawing_size(self) -> tuple[int, int]:
        """The part of the window the floor is drawn in (above the help line)."""
        w, h = self.window.get_size()
        return (max(16, w), max(16, h - self.help_height))

    def _renderer(self) -> FrameRenderer:
        """The renderer for the current drawing size and view (built again when they change)."""
        key = (self.drawing_size, self.view)
        r = self.renderer
        if r is None or key != self._renderer_key:
            r = self.renderer = FrameRenderer(self.scn, size=key[0], view=key[1])
            self._renderer_key = key
        r.speedup = None if self.stride is None else self.stride * DT * self.fps
        return r

    # ------------------------------------------------------------------ drawing

    def _show(self) -> None:
        """Draw the last snapshot and the help line, and put them on the screen."""
        pg = pygame_module()
        win = self.window
        win.fill(COLORS["caption_bg"])
        if self.last is not None:
            self.frame = self._renderer().render(self.last)
            win.blit(self.frame, (0, 0))
        w, h = win.get_size()
        y = h - self.help_height
        pg.draw.line(win, COLORS["caption_line"], (0, y), (w, y), 1)
        text = self._help_font.render(self._help_text(), True, COLORS["caption_text"], COLORS["caption_bg"])
        win.blit(text, (6, y + 4))
        pg.display.flip()

    def _help_text(self) -> str:
        if self.stride is None or self.finished:
            state = "end of run" if self.finished and self.stride is not None else ""
            parts = [STILL_HELP, state]
        else:
            speed = speed_label(self.stride * DT * self.fps)
            parts = [RUN_HELP, f"{self.fps:g} frames/s ({speed})", "PAUSED" if self.paused else ""]
        return "   |   ".join(p for p in (*parts, self.message) if p)

    # ------------------------------------------------------------------ the sink

    def __call__(self, snapshot: Snapshot) -> None:
        """Show one snapshot, then return when the next one is due (not while paused)."""
        self.last = snapshot
        self._show()
        self.frames_drawn += 1
        period = 1.0 / self.fps
        while True:
            self._handle_events()
            if self._advance:
                self._advance = False
                break
            if self.paused:
                self._wait(POLL_S)
                continue
            left = self._due - time.perf_counter()
            if left <= 0:
                break
            self._wait(min(left, POLL_S))
        self._due = max(self._due, time.perf_counter()) + period

    def hold(self, snapshot: Snapshot | None = None) -> None:
        """Show ``snapshot`` (the end of a run, or a replayed state) until q, Esc or close."""
        self.finished = True
        if snapshot is not None:
            self.last = snapshot
        self._show()
        try:
            while True:
                self._handle_events()
                self._wait(POLL_S)
        except StopRequested:
            return

    def close(self) -> None:
        pygame_module().display.quit()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ input

    def _handle_events(self) -> None:
        pg = pygame_module()
        redraw = False
        while not self._advance:  # events after a '.' wait for the frame it asked for
            ev = pg.event.poll()
            if ev.type == pg.NOEVENT:
                break
            if ev.type == pg.QUIT:
                raise StopRequested
            if ev.type == pg.KEYDOWN:
                redraw |= self._key(ev)
            elif ev.type == pg.VIDEORESIZE:
                if self.window.get_size() != (ev.w, ev.h):  # a real window is resized already
                    self.window = pg.display.set_mode((ev.w, ev.h), pg.RESIZABLE)
                self.window = pg.display.get_surface()
                redraw = True
            elif ev.type == pg.MOUSEWHEEL and ev.y:
                redraw |= self._zoom(ZOOM_STEP ** (1 if ev.y > 0 else -1))
            elif ev.type == pg.MOUSEBUTTONDOWN and ev.button == 1:
                self._drag = self._mouse = ev.pos
            elif ev.type == pg.MOUSEBUTTONUP and ev.button == 1:
                self._drag = None
            elif ev.type == pg.MOUSEMOTION:
                if self._drag is not None:
                    redraw |= self._pan(ev.pos[0] - self._drag[0], ev.pos[1] - self._drag[1])
                    self._drag = ev.pos
                self._mouse = ev.pos
        if redraw:
            self._show()

    def _key(self, ev: Any) -> bool:
        """Act on one key; True when the window must be drawn again."""
        pg = pygame_module()
        if _is_key(ev, "qQ", pg.K_q, pg.K_ESCAPE):
            raise StopRequested
        if _is_key(ev, "sS", pg.K_s):
            self._save()
            return True
        if _is_key(ev, "0", pg.K_0, pg.K_HOME):
            self.view = None
            return True
        if self.finished or self.stride is None:
            return False  # nothing comes after the last frame
        if ev.key == pg.K_SPACE:
            self.paused = not self.paused
            self._due = time.perf_counter()
        elif _is_key(ev, ".", pg.K_PERIOD, pg.K_KP_PERIOD):
            self._advance = self.paused  # one frame while paused; pauses a running window
            self.paused = True
        elif _is_key(ev, "+", pg.K_PLUS, pg.K_KP_PLUS, pg.K_EQUALS):
            self.fps = min(MAX_FPS, self.fps * 2.0)
        elif _is_key(ev, "-", pg.K_MINUS, pg.K_KP_MINUS):
            self.fps = max(MIN_FPS, self.fps / 2.0)
        else:
            return False
        return True

    def _save(self) -> None:
        """Write the drawing of the current snapshot (the frame, without the help line) as a PNG."""
        if self.frame is None or self.last is None:
            return
        stem = f"{self.scn.name}-step{self.last.step:07d}"
        path, k = self.png_dir / f"{stem}.png", 1
        while path.exists():
            path, k = self.png_dir / f"{stem}-{k}.png", k + 1
        self.saved.append(save_png(self.frame, path))
        self.message = f"saved {path}"

    def _zoom(self, factor: float) -> bool:
        """Zoom by ``factor`` about the mouse (the centre of the drawing when it is elsewhere)."""
        r = self._renderer()
        w, h = r.size
        px, py = self._mouse if self._mouse is not None and self._mouse[1] < h else (w / 2, h / 2)
        wx, wy = r.screen_to_world(px, py)
        cx, cy, scale = r.view
        k = factor
        # keep the world point under the mouse where it is: c' = w - (w - c) / k
        self.view = (wx - (wx - cx) / k, wy - (wy - cy) / k, scale * k)
        return True

    def _pan(self, dx: int, dy: int) -> bool:
        """Move the drawing by (dx, dy) pixels (y down on screen, up in the world)."""
        if not (dx or dy):
            return False
        cx, cy, scale = self._renderer().view
        self.view = (cx - dx / scale, cy + dy / scale, scale)
        return True
