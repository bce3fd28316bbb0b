"""Reading a ROS `map_server` occupancy map: the YAML file and its image, the map_server way.

`image` is relative to the YAML file, `resolution` is m per pixel, `origin` [x, y, yaw] the map
pose of the bottom-left pixel, then `negate`, `occupied_thresh`, `free_thresh` and `mode`
(trinary, scale or raw). A cell is free when its occupancy is below `free_thresh`; occupied and
unknown cells are walls, because a robot must not be sent where the map knows nothing.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from swarmphys.scenario.values import Point, ScenarioError

__all__ = ["MAP_KEYS", "MODES", "ROS_UNKNOWN_GREY", "OccupancyMap", "is_map_file", "read_map"]

MODES = ("trinary", "scale", "raw")
MAP_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")
_DEFAULTS = {"negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196, "mode": "trinary"}
ROS_UNKNOWN_GREY = 205  # what map_saver writes for unknown cells: occupancy 0.196
_MAP_SUFFIXES = (".yaml", ".yml")


def is_map_file(source: str | os.PathLike[str]) -> bool:
    """A map_server YAML file (by its extension)."""
    return Path(source).suffix.lower() in _MAP_SUFFIXES


@dataclass(frozen=True)
class OccupancyMap:
    """A map read the map_server way: which cells are free, and where the pixels lie."""

    file: str  # the YAML file
    image: Path
    resolution: float  # m per pixel
    origin: tuple[float, float, float]  # map pose (x, y, yaw) of the bottom-left pixel's corner
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: str
    free: np.ndarray  # (rows, cols) bool, row 0 at the top of the image
    warnings: tuple[str, ...] = ()

    def to_map(self, rc: np.ndarray) -> np.ndarray:
        """(n, 2) map coordinates of (row, col) positions (pixel centres at integer row, col)."""
        rc = np.asarray(rc, dtype=float).reshape(-1, 2)
        h = self.free.shape[0]
        local = np.column_stack([(rc[:, 1] + 0.5) * self.resolution, (h - rc[:, 0] - 0.5) * self.resolution])
        ox, oy, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        return np.column_stack(
            [ox + c * local[:, 0] - s * local[:, 1], oy + s * local[:, 0] + c * local[:, 1]]
        )

    def to_pixel(self, p: Point) -> tuple[float, float]:
        """(row, col) position of a map point (pixel centres at integer values)."""
        ox, oy, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = p[0] - ox, p[1] - oy
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        h = self.free.shape[0]
        return (h - ly / self.resolution - 0.5, lx / self.resolution - 0.5)


@dataclass(frozen=True)
class _Settings:
    """The YAML's values, checked: where the image is and how its pixels are read."""

    image: Path
    resolution: float
    origin: tuple[float, float, float]
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: str


def _number(file: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ScenarioError(file, key, f"expected a finite number, got {value!r}")
    return float(value)


def _yaml(path: Path) -> dict[str, Any]:
    """The YAML file as a mapping of known keys, the required ones present."""
    from swarmphys.extras import require

    require("maps", f"reading the ROS map {path}")
    import yaml

    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(file, "file", f"cannot read it: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise ScenarioError(file, "yaml", "not UTF-8 text") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        where = getattr(exc, "problem_mark", None)
        at = f" at line {where.line + 1}" if where is not None else ""
        raise ScenarioError(file, "yaml", f"malformed YAML{at}: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(data, dict):
        raise ScenarioError(file, "yaml", "expected a mapping of keys (image, resolution, origin, ...)")
    for key in data:
        if key not in MAP_KEYS:
            raise ScenarioError(file, str(key), f"unknown key (a map_server map has {', '.join(MAP_KEYS)})")
    for key in ("image", "resolution", "origin"):
        if key not in data:
            raise ScenarioError(file, key, "missing required key")
    return data


def _settings(path: Path, data: dict[str, Any]) -> _Settings:
    """The YAML's values checked one by one (types, ranges, free_thresh <= occupied_thresh)."""
    file = str(path)
    if not isinstance(data["image"], str) or not data["image"]:
        raise ScenarioError(file, "image", f"expected a file name, got {data['image']!r}")
    res = _number(file, "resolution", data["resolution"])
    if res <= 0:
        raise ScenarioError(file, "resolution", f"must be greater than 0 (m per pixel), got {res:g}")
    origin = data["origin"]
    if not isinstance(origin, list) or len(origin) != 3:
        raise ScenarioError(file, "origin", f"expected [x, y, yaw], got {origin!r}")
    ox, oy, yaw = (_number(file, f"origin[{k}]", v) for k, v in enumerate(origin))
    negate = data.get("negate", _DEFAULTS["negate"])
    if negate not in (0, 1) or isinstance(negate, float):
        raise ScenarioError(file, "negate", f"expected 0 or 1, got {negate!r}")
    mode = data.get("mode", _DEFAULTS["mode"])
    if mode not in MODES:
        raise ScenarioError(file, "mode", f"unknown mode {mode!r} (expected trinary, scale or raw)")
    occ_t = _number(file, "occupied_thresh", data.get("occupied_thresh", _DEFAULTS["occupied_thresh"]))
    free_t = _number(file, "free_thresh", data.get("free_thresh", _DEFAULTS["free_thresh"]))
    for key, value in (("occupied_thresh", occ_t), ("free_thresh", free_t)):
        if not 0.0 <= value <= 1.0:
            raise ScenarioError(
                file, key, f"must be between 0 and 1 (an occupancy probability), got {value:g}"
            )
    if free_t > occ_t:
        raise ScenarioError(
            file, "free_thresh", f"{free_t:g} is above occupied_thresh {occ_t:g}: a cell would be both"
        )
    image = (path.parent / data["image"]) if not os.path.isabs(data["image"]) else Path(data["image"])
    return _Settings(image, res, (ox, oy, yaw), bool(negate), occ_t, free_t, mode)


def _pixels(file: str, image: Path, mode: str) -> np.ndarray:
    """(rows, cols, channels) float array of the image's values, 0-255."""
    from PIL import Image, UnidentifiedImageError

    if not image.is_file():
        raise ScenarioError(file, "image", f"{image}: no such file")
    try:
        with Image.open(image) as opened:
            opened.load()
            im: Image.Image = opened
            if im.mode == "P":
                im = im.convert("RGBA" if "transparency" in im.info else "RGB")
            elif im.mode == "1":
                im = im.convert("L")
            if im.mode in ("I;16", "I;16B", "I"):  # 16-bit PGM: scale to 8 bits as map_server's 0-255
                arr16 = np.asarray(im, dtype=float)
                arr = arr16 * 255.0 / (65535.0 if arr16.max() > 255 else 255.0)
            elif im.mode in ("L", "LA", "RGB", "RGBA"):
                arr = np.asarray(im, dtype=float)
            else:
                raise ScenarioError(file, "image", f"{image}: unsupported pixel format {im.mode}")
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        raise ScenarioError(file, "image", f"{image}: not a readable PGM/PNG image ({exc})") from None
    arr = arr.reshape(arr.shape[0], arr.shape[1], -1)
    if arr.shape[0] < 2 or arr.shape[1] < 2:
        raise ScenarioError(file, "image", f"{image}: {arr.shape[1]} x {arr.shape[0]} pixels, too small")
    # map_server averages every channel, but leaves the alpha channel out in scale and raw mode
    if arr.shape[2] in (2, 4) and mode != "trinary":
        arr = arr[:, :, :-1]
    return arr


def _unknown_warning(file: str, s: _Settings, values: np.ndarray, free: np.ndarray) -> list[str]:
    """A warning when free_thresh reads map_saver's grey 'unknown' cells as free."""
    free_t = s.free_thresh
    if s.mode != "raw" and free_t > (255 - ROS_UNKNOWN_GREY) / 255 and free[values == ROS_UNKNOWN_GREY].any():
        count = int(np.count_nonzero(free & (values == ROS_UNKNOWN_GREY)))
        return [
            f"{file}: free_thresh {free_t:g} reads the {count} grey-{ROS_UNKNOWN_GREY} cells (map_saver's "
            f"'unknown', occupancy 0.196) as free; pass --free-thresh 0.196 to read them as unknown"
        ]
    return []


def read_map(
    path: str | os.PathLike[str],
    *,
    free_thresh: float | None = None,
    occupied_thresh: float | None = None,
    resolution: float | None = None,
) -> OccupancyMap:
    """Read a map_server YAML and its image; the keyword arguments override the YAML's values."""
    path = Path(path)
    file = str(path)
    data = _yaml(path)
    for key, value in (
        ("free_thresh", free_thresh),
        ("occupied_thresh", occupied_thresh),
        ("resolution", resolution),
    ):
        if value is not None:
            data[key] = value
    s = _settings(path, data)
    values = _pixels(file, s.image, s.mode).mean(axis=2)
    if s.negate:
        values = 255.0 - values
    # raw: the value is the occupancy in percent, and above 100 (255 = -1) unknown
    occ = np.where(values <= 100.0, values / 100.0, np.inf) if s.mode == "raw" else (255.0 - values) / 255.0
    free = occ < s.free_thresh
    warnings = _unknown_warning(file, s, values, free)
    return OccupancyMap(
        file,
        s.image,
        s.resolution,
        s.origin,
        s.negate,
        s.occupied_thresh,
        s.free_thresh,
        s.mode,
        free,
        tuple(warnings),
    )
