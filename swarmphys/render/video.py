"""Write rendered frames to MP4 (libx264 through imageio-ffmpeg) or GIF (pillow), atomically.

A :class:`VideoWriter` writes into a temporary file next to the final path and renames
it into place (``os.replace``) only when it is closed successfully; if the ``with`` block
raises (or :meth:`VideoWriter.abort` is called) the temporary file is deleted and nothing
half-written is left behind.  PNG stills go the same way (:func:`save_png`).
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from swarmphys.render._pg import even, pygame_module

__all__ = ["SUPPORTED_EXTENSIONS", "VideoWriter", "open_writer", "save_png"]

SUPPORTED_EXTENSIONS = (".mp4", ".gif")

GIF_MAX_WIDTH = 480
GIF_MAX_FRAMES = 300
GIF_MIN_DURATION_MS = 20  # many viewers play shorter GIF delays as 100 ms


def _is_surface(frame: Any) -> bool:
    return hasattr(frame, "get_size") and hasattr(frame, "get_at")


def _frame_size(frame: Any) -> tuple[int, int]:
    if _is_surface(frame):
        w, h = frame.get_size()
        return (int(w), int(h))
    a = np.asarray(frame)
    return (int(a.shape[1]), int(a.shape[0]))


def _is_xrgb_surface(frame: Any, size: tuple[int, int]) -> bool:
    """A 32-bit pygame Surface of exactly ``size`` whose bytes are B, G, R, X with no row padding."""
    if not _is_surface(frame) or tuple(frame.get_size()) != tuple(size):
        return False
    masks = tuple(frame.get_masks())[:3]
    return bool(
        frame.get_bytesize() == 4
        and masks == (0xFF0000, 0xFF00, 0xFF)
        and frame.get_pitch() == 4 * size[0]
        and sys.byteorder == "little"
    )


def _to_rgb_array(frame: Any) -> np.ndarray:
    """(H, W, 3) uint8 copy of a pygame Surface or an (H, W, 3|4) array."""
    if _is_surface(frame):
        pg = pygame_module()
        w, h = frame.get_size()
        return np.frombuffer(pg.image.tobytes(frame, "RGB"), dtype=np.uint8).reshape(h, w, 3)
    a = np.asarray(frame)
    if a.ndim == 2:
        a = np.repeat(a[:, :, None], 3, axis=2)
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError(f"a frame must be a pygame.Surface or an (H, W, 3) array, got shape {a.shape}")
    if a.dtype != np.uint8:
        a = np.clip(a, 0, 255).astype(np.uint8)
    return np.ascontiguousarray(a[:, :, :3])


def rgb_array(frame: Any) -> np.ndarray:
    """A frame (pygame Surface or array) as an (H, W, 3) uint8 array."""
    return _to_rgb_array(frame)


def _resize_rgb(a: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    from PIL import Image

    if (a.shape[1], a.shape[0]) == tuple(size):
        return a
    return np.asarray(Image.fromarray(a, "RGB").resize(size, Image.Resampling.BILINEAR))


def _temp_path(final: Path, suffix: str) -> Path:
    """A fresh, empty file next to ``final`` whose name ends with ``suffix``."""
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f"{final.stem}.", suffix=suffix, dir=final.parent)
    os.close(fd)
    return Path(name)


def _unlink_quietly(p: Path | None) -> None:
    if p is not None:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(p)


class VideoWriter:
    """Context manager collecting frames into an MP4 or GIF file (chosen by extension).

    ``size`` is the (width, height) of the video; ``None`` takes the first frame's size.
    MP4 sizes are rounded down to even numbers (libx264, yuv420p); frames of another size
    are cropped (one spare pixel) or resized.  GIFs are downscaled to at most
    ``gif_max_width`` pixels wide and keep at most about ``gif_max_frames`` evenly spaced
    frames (every k-th frame, k doubling as needed; the last frame is always kept), with
    the frame delay stretched so the GIF still plays in real time.

    :attr:`frames_written` counts the frames passed to :meth:`add`.  Closing a writer
    that got no frame raises ``ValueError`` (and leaves no file).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        fps: float = 30.0,
        size: tuple[int, int] | None = None,
        *,
        crf: int = 23,
        preset: str = "veryfast",
        gif_max_width: int = GIF_MAX_WIDTH,
        gif_max_frames: int = GIF_MAX_FRAMES,
    ) -> None:
        self.path = Path(path)
        ext = self.path.suffix.lower()
        if ext not in SUPPORTED_EXTENSIONS:
            shown = ext or "(none)"
            raise ValueError(
                f"unsupported video file extension {shown!r} for {str(self.path)!r}: use .mp4 or .gif"
            )
        if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps must be a positive number, got {fps!r}")
        self.kind = ext[1:]
        self.fps = float(fps)
        self.crf, self.preset = int(crf), str(preset)
        self.gif_max_width = max(16, int(gif_max_width))
        self.gif_max_frames = max(2, int(gif_max_frames))
        self._size: tuple[int, int] | None = None
        if size is not None:
            self._size = self._target_size((int(size[0]), int(size[1])))
        self._frames = 0
        self._closed = False
        self._tmp: Path | None = _temp_path(self.path, f".part{ext}")
        # MP4 state: the encoder and the pixel format it reads (set by the first frame)
        self._gen: Any = None
        self._pix_in: str | None = None
        # GIF state: (index, palette image) pairs, every k-th frame
        self._gif: list[tuple[int, Any]] = []
        self._gif_k = max(1, math.ceil(self.fps * GIF_MIN_DURATION_MS / 1000.0 - 1e-9))
        self._gif_last: tuple[int, Any] | None = None

    # ------------------------------------------------------------------ properties

    @property
    def frames_written(self) -> int:
        """Frames passed to :meth:`add` so far (a GIF may keep fewer, see :attr:`frames_kept`)."""
        return self._frames

    @property
    def frames_kept(self) -> int:
        """Frames that end up in the file (equal to :attr:`frames_written` for MP4)."""
        if self.kind == "mp4":
            return self._frames
        return len(self._gif) + (1 if self._gif_last is not None else 0)

    @property
    def size(self) -> tuple[int, int] | None:
        """(width, height) of the frames in the file (None until known)."""
        return self._size

    @property
    def closed(self) -> bool:
        return self._closed

    # ------------------------------------------------------------------ frames

    def _target_size(self, size: tuple[int, int]) -> tuple[int, int]:
        w, h = max(1, size[0]), max(1, size[1])
        if self.kind == "mp4":
            return (even(w), even(h))
        if w > self.gif_max_width:
            h = max(1, round(h * self.gif_max_width / w))
            w = self.gif_max_width
        return (w, h)

    def add(self, frame: Any) -> None:
        """Append one frame: a pygame Surface or an (H, W, 3) uint8 array."""
        if self._closed:
            raise ValueError(f"{self.path}: writer is closed")
        if self._size is None:
            self._size = self._target_size(_frame_size(frame))
        if self.kind == "mp4":
            self._add_mp4(frame)
        else:
            self._add_gif(frame)
        self._frames += 1

    def _mp4_bytes(self, frame: Any) -> bytes | np.ndarray:
        """The frame in the encoder's input format (:attr:`_pix_in`, fixed by the first frame)."""
        assert self._size is not None
        fw, fh = _frame_size(frame)
        tw, th = self._size
        if self._pix_in is None:
            self._pix_in = "bgr0" if _is_xrgb_surface(frame, self._size) else "rgb24"
        if self._pix_in == "bgr0" and _is_xrgb_surface(frame, self._size):
            # The surface's own pixels, copied once: ten times faster than tobytes(..., "RGB"),
            # and ffmpeg converts them to yuv420p anyway.
            return bytes(frame.get_view("1"))
        a = _to_rgb_array(frame)
        # an odd size drops the spare row/column; anything else is resized
        a = a[:th, :tw] if tw <= fw <= tw + 1 and th <= fh <= th + 1 else _resize_rgb(a, (tw, th))
        if self._pix_in == "bgr0":
            a = np.dstack([a[:, :, ::-1], np.zeros(a.shape[:2], np.uint8)])
        return np.ascontiguousarray(a)

    def _add_mp4(self, frame: Any) -> None:
        data = self._mp4_bytes(frame)
        if self._gen is None:
            import imageio_ffmpeg

            assert self._size is not None and self._tmp is not None
            self._gen = imageio_ffmpeg.write_frames(
                str(self._tmp),
                self._size,
                fps=self.fps,
                codec="libx264",
                quality=None,
                macro_block_size=1,
                pix_fmt_in=self._pix_in,
                pix_fmt_out="yuv420p",
                output_params=["-preset", self.preset, "-crf", str(self.crf)],  # yuv420p via pix_fmt_out
            )
            self._gen.send(None)
        self._gen.send(data)

    def _gif_image(self, frame: Any) -> Any:
        from PIL import Image

        assert self._size is not None
        a = _resize_rgb(_to_rgb_array(frame), self._size)
        return Image.fromarray(a, "RGB").convert("P", palette=Image.Palette.ADAPTIVE, colors=256)

    def _add_gif(self, frame: Any) -> None:
        i = self._frames
        if i % self._gif_k == 0:
            self._gif.append((i, self._gif_image(frame)))
            if len(self._gif) > self.gif_max_frames:
                self._gif = self._gif[::2]  # keeps indices 0, 2k, 4k, ...
                self._gif_k *= 2
            self._gif_last = None
        else:
            # Keep only the newest skipped frame, so the final state always makes it in.
            self._gif_last = (i, frame.copy() if _is_surface(frame) else np.array(frame, copy=True))

    # ------------------------------------------------------------------ closing

    def close(self) -> Path:
        """Finish the file and move it into place; returns the final path."""
        if self._closed:
            return self.path
        if self._frames == 0:
            self.abort()
            raise ValueError(f"{self.path}: no frames were added; nothing written")
        try:
            if self.kind == "mp4":
                gen, self._gen = self._gen, None
                gen.close()  # waits for ffmpeg to finish
            else:
                self._write_gif()
            assert self._tmp is not None
            if not self._tmp.exists() or self._tmp.stat().st_size == 0:
                raise RuntimeError(f"{self.path}: the encoder produced no output")
            os.chmod(self._tmp, 0o644)
            os.replace(self._tmp, self.path)
            self._tmp = None
        except BaseException:
            self.abort()
            raise
        self._closed = True
        return self.path

    def _write_gif(self) -> None:
        assert self._tmp is not None
        images = [im for _, im in self._gif]
        if self._gif_last is not None:
            images.append(self._gif_image(self._gif_last[1]))
        duration = max(GIF_MIN_DURATION_MS, round(1000.0 * self._gif_k / self.fps))
        images[0].save(
            self._tmp,
            format="GIF",
            save_all=True,
            append_images=images[1:],
            duration=duration,
            loop=0,
        )
        self._gif, self._gif_last = [], None

    def abort(self) -> None:
        """Stop without writing: the temporary file is deleted, the final path untouched."""
        gen, self._gen = self._gen, None
        if gen is not None:
            with contextlib.suppress(Exception):
                gen.close()
        self._gif, self._gif_last = [], None
        _unlink_quietly(self._tmp)
        self._tmp = None
        self._closed = True

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()

    def __del__(self) -> None:  # never leave a temp file behind
        try:
            if not self._closed:
                self.abort()
        except Exception:
            pass

    def __repr__(self) -> str:
        return f"VideoWriter({str(self.path)!r}, fps={self.fps:g}, size={self._size}, frames={self._frames})"


def open_writer(
    path: str | os.PathLike[str], fps: float = 30.0, size: tuple[int, int] | None = None
) -> VideoWriter:
    """A :class:`VideoWriter` for ``path``: MP4 or GIF by extension, anything else ``ValueError``."""
    return VideoWriter(path, fps=fps, size=size)


def save_png(surface_or_frame: Any, path: str | os.PathLike[str]) -> Path:
    """Write a pygame Surface or an (H, W, 3) array as a PNG, atomically; returns the path."""
    pg = pygame_module()
    final = Path(path)
    if _is_surface(surface_or_frame):
        surf = surface_or_frame
    else:
        a = _to_rgb_array(surface_or_frame)
        surf = pg.image.frombuffer(a.tobytes(), (a.shape[1], a.shape[0]), "RGB")
    tmp = _temp_path(final, ".part.png")
    try:
        pg.image.save(surf, str(tmp))
        os.chmod(tmp, 0o644)
        os.replace(tmp, final)
    except BaseException:
        _unlink_quietly(tmp)
        raise
    return final
