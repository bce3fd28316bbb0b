"""The live window in a real X server (Xvfb): frames advance, keys sent with xdotool act, and
a screenshot of the display shows the swarm. Skipped where Xvfb, xdotool or ImageMagick's
`import` is missing (.ci/run installs them)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from swarmphys.cli.options import VIEW_DRIVER_ENV
from swarmphys.render.draw import COLORS, EDGE_COLORS
from swarmphys.snapshot import EdgeKind

TOOLS = ("Xvfb", "xdotool", "import")
pytestmark = pytest.mark.skipif(
    any(shutil.which(t) is None for t in TOOLS), reason="needs Xvfb, xdotool and ImageMagick's import"
)


@pytest.fixture
def xserver():
    """A fresh Xvfb on a free display number (it tells which on its stdout)."""
    proc = subprocess.Popen(
        ["Xvfb", "-displayfd", "1", "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert proc.stdout is not None
        number = proc.stdout.readline().strip()
        assert number.isdigit(), "Xvfb did not start"
        yield f":{number}"
    finally:
        proc.terminate()
        proc.wait(10)


def _x(display: str, *args: str) -> str:
    env = dict(os.environ, DISPLAY=display)
    return subprocess.run(args, env=env, check=True, capture_output=True, text=True, timeout=30).stdout


def _shot(display: str, window: str, tmp: Path) -> np.ndarray:
    """What the X display shows in the window's rectangle (`import -window root`)."""
    geo = dict(
        line.split("=") for line in _x(display, "xdotool", "getwindowgeometry", "--shell", window).split()
    )
    path = tmp / f"shot-{time.monotonic_ns()}.png"
    _x(display, "import", "-window", "root", str(path))
    with Image.open(path) as im:
        a = np.asarray(im.convert("RGB"))
    x, y, w, h = (int(geo[k]) for k in ("X", "Y", "WIDTH", "HEIGHT"))
    return a[y : y + h, x : x + w]


def _count(a: np.ndarray, rgb: tuple[int, int, int]) -> int:
    return int((a == np.array(rgb[:3], dtype=np.uint8)).all(axis=2).sum())


def test_real_window_shows_the_swarm_and_answers_keys(xserver: str, tmp_path: Path) -> None:
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("SDL_VIDEODRIVER", VIEW_DRIVER_ENV, "WAYLAND_DISPLAY")
    }
    env["DISPLAY"] = xserver
    state = tmp_path / "s.json"
    argv = ["run", "--view", "--no-video", "--every", "10", "--quiet", "--state", str(state)]
    proc = subprocess.Popen([sys.executable, "-m", "swarmphys", *argv], env=env, cwd=tmp_path)
    try:
        window = _x(xserver, "xdotool", "search", "--sync", "--pid", str(proc.pid)).split()[0]
        _x(xserver, "xdotool", "windowfocus", "--sync", window)
        time.sleep(0.5)
        a = _shot(xserver, window, tmp_path)
        time.sleep(0.4)
        b = _shot(xserver, window, tmp_path)
        assert not np.array_equal(a, b), "the window does not advance"

        _x(xserver, "xdotool", "key", "space")  # pause: nothing changes on screen
        time.sleep(0.3)
        c = _shot(xserver, window, tmp_path)
        time.sleep(0.5)
        d = _shot(xserver, window, tmp_path)
        assert np.array_equal(c, d), "paused, but the window still changes"

        _x(xserver, "xdotool", "key", "period")  # one frame on, then paused again
        time.sleep(0.3)
        e = _shot(xserver, window, tmp_path)
        time.sleep(0.3)
        assert not np.array_equal(d, e) and np.array_equal(e, _shot(xserver, window, tmp_path))

        for _ in range(4):  # 30 -> 480 frames/s, then on to the end, which stays on screen
            _x(xserver, "xdotool", "key", "plus")
        _x(xserver, "xdotool", "key", "space")
        deadline = time.monotonic() + 60
        while not state.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.5)
        end = _shot(xserver, window, tmp_path)
        Image.fromarray(end).save(tmp_path / "end.png")
        # the swarm: 25 robot bodies (R = 0.25 is 8 px here: 200 px each), the base station,
        # the network's edges in their colours
        assert _count(end, COLORS["body"]) > 24 * 100
        assert _count(end, COLORS["base"]) > 50
        assert _count(end, EDGE_COLORS[EdgeKind.NORMAL]) > 1000
        assert _count(end, EDGE_COLORS[EdgeKind.OBSTACLE]) > 100

        _x(xserver, "xdotool", "key", "q")
        assert proc.wait(20) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    m = json.loads(state.read_text())["metrics"]
    assert m["complete"] and m["robots"] == 25
