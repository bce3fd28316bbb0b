"""Option helpers that several subcommands share: frame sizes, output paths, the display check, and
the map-file options of `swarmphys run MAP.yaml` and `swarmphys import-map MAP.yaml`.

Each refuses bad input with :class:`BadInput` before anything runs, so a bad option never leaves
a half-written output behind.
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

from swarmphys.cli.subcommand import BadInput
from swarmphys.render.viewer import NoDisplay, open_display
from swarmphys.scenario import Point
from swarmphys.scenario.maps import DEFAULT_RADIUS, DEFAULT_VISIBILITY
from swarmphys.state import unwritable

__all__ = [
    "MAP_ONLY_OPTIONS",
    "VIEW_DRIVER_ENV",
    "add_map_options",
    "check_display",
    "frame_size",
    "map_options",
    "parse_point",
    "writable",
]

VIEW_DRIVER_ENV = "SWARMPHYS_VIEW_DRIVER"  # names the window's SDL driver, skipping the display check

# The options of add_map_options, by their argparse names: they mean nothing for a .toml scenario.
MAP_ONLY_OPTIONS = ("base", "free_thresh", "occupied_thresh", "resolution", "despeckle")


def frame_size(text: str) -> tuple[int, int]:
    """argparse type of --size: WxH, each side 64 to 8192 pixels."""
    w, sep, h = text.lower().partition("x")
    if sep and w.isdigit() and h.isdigit() and 64 <= int(w) <= 8192 and 64 <= int(h) <= 8192:
        return int(w), int(h)
    raise argparse.ArgumentTypeError(f"expected WxH, each from 64 to 8192 pixels, got {text!r}")


def writable(option: str, path: Path) -> None:
    """Refuse an output path before the run rather than after it."""
    why = unwritable(path)
    if why is not None:
        raise BadInput(f"{option}: {why}")


def check_display(option: str, instead: str) -> str | None:
    """Before anything runs: the SDL driver for a window, or BadInput saying there is no display."""
    driver = os.environ.get(VIEW_DRIVER_ENV) or None
    try:
        open_display(driver)
    except NoDisplay as e:
        raise BadInput(f"{option}: {e}; {instead}") from None
    return driver


def parse_point(option: str, text: str | None) -> Point | None:
    """`X,Y` as a point (None when the option was not given)."""
    if text is None:
        return None
    parts = text.split(",")
    try:
        x, y = (float(p) for p in parts)
    except ValueError:
        raise BadInput(
            f"{option}: expected X,Y (two numbers, e.g. {option}=-12.5,3.0), got {text!r}"
        ) from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise BadInput(f"{option}: expected finite numbers, got {text!r}")
    return (x, y)


def add_map_options(p: argparse.ArgumentParser) -> None:
    """Options that only apply to map files (.yaml); `--radius` and `--visibility` come with the command."""
    g = p.add_argument_group("map files (.yaml)")
    g.add_argument(
        "--base",
        help="base station X,Y in the map frame (write --base=-1.5,2 for a negative X); "
        "default: the free point farthest from any wall",
    )
    g.add_argument("--free-thresh", type=float, help="override the map's free_thresh")
    g.add_argument("--occupied-thresh", type=float, help="override the map's occupied_thresh")
    g.add_argument("--resolution", type=float, help="override the map's resolution (m per pixel)")
    g.add_argument(
        "--despeckle",
        metavar="SIZE",
        help="free the enclosed occupied/unknown islands smaller than SIZE cells (4) or m^2 (0.01m2); "
        "default: every island stays an obstacle",
    )


def map_options(a: argparse.Namespace) -> dict[str, Any]:
    """The import_map keywords the command line gave (radius and visibility with their defaults)."""
    return {
        "radius": DEFAULT_RADIUS if a.radius is None else a.radius,
        "visibility": DEFAULT_VISIBILITY if a.visibility is None else a.visibility,
        "base": parse_point("--base", a.base),
        "free_thresh": a.free_thresh,
        "occupied_thresh": a.occupied_thresh,
        "resolution": a.resolution,
        "despeckle": a.despeckle,
    }
