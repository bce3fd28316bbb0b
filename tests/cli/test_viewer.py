"""The live window on SDL's dummy video driver, driven by posted pygame events.

The window's ``wait`` (how it lets wall time pass) is scripted here, so what happens while it
is paused is seen step by step: no snapshot is taken (the physics waits for the window).
"""

from __future__ import annotations

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import json
import threading
import time
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pygame
import pytest
from PIL import Image

from swarmphys import load_scenario, run_coverage
from swarmphys.cli import main
from swarmphys.cli.options import VIEW_DRIVER_ENV
from swarmphys.render.draw import COLORS, FrameRenderer
from swarmphys.render.viewer import Viewer, open_display
from swarmphys.state import write_state
from swarmphys.world.physics import DT

SCN = load_scenario("rect-25x20")
TIMINGS = ("wall_time_s", "planner_time_s", "sensing_time_s", "physics_time_s")


def key(k: int, char: str = "") -> pygame.event.Event:
    return pygame.event.Event(pygame.KEYDOWN, key=k, unicode=char, mod=0, scancode=0)


SPACE, DOT, Q, S = (
    key(pygame.K_SPACE, " "),
    key(pygame.K_PERIOD, "."),
    key(pygame.K_q, "q"),
    key(pygame.K_s, "s"),
)


def post(*events: pygame.event.Event) -> None:
    for e in events:
        pygame.event.post(e)


@pytest.fixture
def dummy_display():
    open_display("dummy")
    pygame.event.clear()
    yield
    if pygame.display.get_init():
        pygame.event.clear()


def pixels(surface) -> np.ndarray:
    w, h = surface.get_size()
    return np.frombuffer(pygame.image.tobytes(surface, "RGB"), dtype=np.uint8).reshape(h, w, 3)


def test_pause_stops_frames_and_physics_dot_advances_one(dummy_display) -> None:
    log: list[tuple] = []
    paused_waits = 0

    def wait(dt: float) -> None:
        nonlocal paused_waits
        log.append(("wait", viewer.frames_drawn, viewer.paused))
        if viewer.paused:
            paused_waits += 1
            if paused_waits == 5:
                post(DOT)
            if paused_waits == 10:
                post(SPACE)

    viewer = Viewer(SCN, driver="dummy", fps=960, stride=20, wait=wait)

    def sink(s) -> None:
        log.append(("snap", s.step))
        if s.step == 200:
            post(Q)
        viewer(s)

    post(SPACE)  # read after the first frame is drawn
    result = run_coverage(SCN, on_snapshot=sink, every=20)
    assert result.metrics["incomplete_reason"] == "stopped by the user"
    assert result.metrics["physics_steps"] == 200  # stopped on the frame where q came

    snaps = [e[1] for e in log if e[0] == "snap"]
    assert snaps == list(range(20, 201, 20))  # every frame shown, none skipped or repeated
    paused = [i for i, e in enumerate(log) if e[0] == "wait" and e[2]]
    assert len(paused) == 10
    first, fifth, sixth, tenth = paused[0], paused[4], paused[5], paused[9]
    # paused on frame 1: five waits and not one snapshot taken in between (the physics waits)
    assert all(log[i][1] == 1 for i in paused[:5])
    assert not any(e[0] == "snap" for e in log[first:fifth])
    # '.' drew exactly one more frame, then it was paused again
    assert [e for e in log[fifth:sixth] if e[0] == "snap"] == [("snap", 40)]
    assert all(log[i][1] == 2 for i in paused[5:])
    assert not any(e[0] == "snap" for e in log[sixth:tenth])
    # after space it ran on
    assert any(e[0] == "snap" for e in log[tenth:])


def test_s_saves_the_frame_as_png(dummy_display, tmp_path: Path) -> None:
    shown = []
    viewer = Viewer(SCN, driver="dummy", fps=960, stride=30, png_dir=tmp_path, wait=lambda dt: post(Q))

    def sink(s) -> None:
        shown.append(s)
        if len(shown) == 3:
            post(SPACE, S)  # pause on the third frame, save it; the wait then posts q
        viewer(s)

    run_coverage(SCN, on_snapshot=sink, every=30)
    assert len(viewer.saved) == 1 and viewer.saved[0].parent == tmp_path
    assert viewer.saved[0].name == f"rect-25x20-step{3 * 30:07d}.png"
    with Image.open(viewer.saved[0]) as im:
        png = np.asarray(im.convert("RGB"))
    # the same as a renderer of the drawing's size makes of that snapshot on its own ...
    alone = FrameRenderer(SCN, size=viewer.drawing_size, speedup=30 * DT * 960).render(shown[2])
    assert np.array_equal(png, pixels(alone))
    # ... and as what the window shows above its help line
    h, w = png.shape[:2]
    assert np.array_equal(pixels(viewer.window)[:h, :w], png)
    assert (png == COLORS["base"]).all(axis=2).any()  # the base station robot is in it


def test_resize_zoom_pan_and_fit(dummy_display) -> None:
    snap = run_coverage(SCN).final
    views: list = []
    script = [
        [pygame.event.Event(pygame.VIDEORESIZE, w=500, h=400, size=(500, 400))],
        [
            pygame.event.Event(pygame.MOUSEMOTION, pos=(200, 150), rel=(0, 0), buttons=(0, 0, 0)),
            pygame.event.Event(pygame.MOUSEWHEEL, x=0, y=1, flipped=False),
        ],
        [
            pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(100, 100), button=1),
            pygame.event.Event(pygame.MOUSEMOTION, pos=(160, 130), rel=(60, 30), buttons=(1, 0, 0)),
            pygame.event.Event(pygame.MOUSEBUTTONUP, pos=(160, 130), button=1),
        ],
        [key(pygame.K_0, "0")],
        [Q],
    ]

    def wait(dt: float) -> None:
        views.append(viewer.renderer)
        post(*script[len(views) - 1])

    viewer = Viewer(SCN, driver="dummy", size=(800, 600), wait=wait)
    viewer.hold(snap)
    start, resized, zoomed, panned, fitted = views
    # resized: the drawing is rebuilt at the new size and the floor fits in it
    assert viewer.window.get_size() == (500, 400)
    assert resized.size == (500, 400 - viewer.help_height - (400 - viewer.help_height) % 2)
    x0, y0 = resized.world_to_screen(0, 20)
    x1, y1 = resized.world_to_screen(25, 0)
    assert 0 <= x0 < x1 <= 500 and 0 <= y0 < y1 <= resized.size[1]
    # zoomed one notch about the mouse: 1.25x, the point under the mouse stays put
    assert zoomed.scale == pytest.approx(1.25 * resized.scale)
    wx, wy = resized.screen_to_world(200, 150)
    assert np.allclose(zoomed.world_to_screen(wx, wy), (200, 150), atol=1)
    # dragged by (60, 30): the point that was under the button moved with it
    wx, wy = zoomed.screen_to_world(100, 100)
    assert np.allclose(panned.world_to_screen(wx, wy), (160, 130), atol=1)
    # '0' fits the floor again
    assert fitted.view == pytest.approx(FrameRenderer(SCN, size=viewer.drawing_size).view)
    assert start.size != resized.size


def _strip(path: Path) -> dict:
    data = json.loads(path.read_text())
    for k in TIMINGS:
        data["metrics"].pop(k)
    return data


@pytest.mark.slow
def test_q_ends_the_run_with_a_valid_state_and_partial_video(dummy_display, tmp_path, monkeypatch) -> None:
    monkeypatch.setenv(VIEW_DRIVER_ENV, "dummy")
    state, video = tmp_path / "s.json", tmp_path / "v.mp4"
    post(SPACE, *[DOT] * 30, Q)  # pause on frame 1, 30 frames one at a time, then q
    argv = ["run", "--view", "--out", str(video), "--state", str(state), "--every", "20", "--fps", "30"]
    assert main([*argv, "--quiet"]) == 1
    data = json.loads(state.read_text())
    m = data["metrics"]
    assert m["incomplete_reason"] == "stopped by the user" and m["complete"] is False
    assert m["physics_steps"] == 31 * 20
    ids = {r["id"] for r in data["robots"]}
    assert 1 < m["robots"] == len(ids) == m["deployed"] - m["removed"] - m["failed"]
    assert all(a in ids and b in ids for a, b in data["edges"])
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(video))
    assert frames == 31 + 60  # 31 frames of the run, the end held 2 s at 30 frames/s
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.json", "v-voronoi.png", "v.mp4", "v.png"]


@pytest.mark.slow
def test_same_state_with_and_without_the_window(dummy_display, tmp_path, monkeypatch) -> None:
    monkeypatch.setenv(VIEW_DRIVER_ENV, "dummy")
    plain, viewed = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["run", "--no-video", "--quiet", "--seed", "4", "--state", str(plain)]) == 0

    def quit_at_the_end() -> None:  # the window holds the last frame until q
        deadline = time.monotonic() + 60
        while not viewed.exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        post(Q)

    threading.Thread(target=quit_at_the_end, daemon=True).start()
    post(*[key(pygame.K_PLUS, "+")] * 5)  # 30 -> 960 frames/s in the window; the video keeps 30
    argv = ["run", "--view", "--out", str(tmp_path / "b.mp4"), "--every", "15", "--fps", "30"]
    assert main([*argv, "--quiet", "--seed", "4", "--state", str(viewed)]) == 0
    assert _strip(plain) == _strip(viewed)


@pytest.mark.parametrize(
    "env, needle",
    [
        ({}, "neither DISPLAY nor WAYLAND_DISPLAY is set"),
        ({"DISPLAY": ":987"}, "SDL cannot open the display ':987'"),  # no X server there
        ({"DISPLAY": ":987", "WAYLAND_DISPLAY": "nowhere-987"}, "SDL reports no display"),
    ],
)
def test_no_display_exits_2_before_anything_runs(tmp_path, monkeypatch, capfd, env, needle) -> None:
    for var in ("DISPLAY", "WAYLAND_DISPLAY", VIEW_DRIVER_ENV):
        monkeypatch.delenv(var, raising=False)
    for var, value in env.items():
        monkeypatch.setenv(var, value)
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")  # what scripts/setup.sh sets: not a display
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--view", "--state", "s.json"]) == 2
    err = capfd.readouterr().err
    assert needle in err and "--out" in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []  # nothing ran, nothing written


def test_view_replays_a_state_file(dummy_display, tmp_path, monkeypatch) -> None:
    result = run_coverage(SCN)
    state = write_state(result, tmp_path / "s.json")
    png = tmp_path / "s.png"
    assert main(["view", str(state), "--png", str(png)]) == 0
    with Image.open(png) as im:
        a = np.asarray(im.convert("RGB"))
    r = FrameRenderer(SCN, size=(a.shape[1], a.shape[0]))
    for rob in result.robots:  # every robot of the file is drawn where it stood
        x, y = r.world_to_screen(rob.x, rob.y)
        want = COLORS["base"] if rob.base_station else COLORS["body"]
        assert tuple(a[y, x]) == want
    # the window shows the same picture; s saves it, q closes it
    monkeypatch.setenv(VIEW_DRIVER_ENV, "dummy")
    monkeypatch.chdir(tmp_path)
    post(key(pygame.K_SPACE, " "), S, Q)  # space does nothing on a still
    assert main(["view", str(state), "--size", f"{a.shape[1]}x{a.shape[0] + 40}"]) == 0
    saved = sorted(tmp_path.glob("rect-25x20-step*.png"))
    assert len(saved) == 1
    with Image.open(saved[0]) as im:
        b = np.asarray(im.convert("RGB"))
    r2 = FrameRenderer(SCN, size=(b.shape[1], b.shape[0]))
    x, y = r2.world_to_screen(*SCN.base_stations[0])
    assert tuple(b[y, x]) == COLORS["base"]


@pytest.mark.parametrize(
    "content, needle",
    [
        ("{not json", "(file): not JSON"),
        ('{"format": "other"}', "format: expected 'swarmphys-state/1'"),
        (
            '{"format": "swarmphys-state/1", "scenario": "rect-25x20", "robot": {"radius": 0.25, '
            '"visibility": 5}, "robots": [{"id": 1, "x": 1}], "edges": []}',
            "robots[0].y: missing or not a number",
        ),
        (
            '{"format": "swarmphys-state/1", "scenario": "rect-25x20", "robot": {"radius": 0.25, '
            '"visibility": 5}, "robots": [{"id": 1, "x": 1, "y": 2}], "edges": [[1, 7]]}',
            "edges[0]: [1, 7] is not a pair of robot ids",
        ),
        (
            '{"format": "swarmphys-state/1", "scenario": "my-floor", "robot": {"radius": 0.25, '
            '"visibility": 5}, "robots": [], "edges": []}',
            "scenario: 'my-floor' is not a bundled scenario; give its file with --scenario",
        ),
    ],
)
def test_view_bad_state_file_exits_2(tmp_path, capsys, content, needle) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    assert main(["view", str(bad), "--png", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: {needle}" in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == [bad]


def test_q_during_dispatch_keeps_the_coverage_and_marks_the_dispatch_stopped(
    dummy_display, tmp_path, monkeypatch
) -> None:
    """rect-25x20 covers in 1822 steps (without wall-following drives, whose steps depend on the
    rules, not the viewer): 30 frames at a stride of 60; the event's drive then takes 72 steps,
    one frame: q there stops the dispatch phase, not the coverage."""
    monkeypatch.setenv(VIEW_DRIVER_ENV, "dummy")
    state = tmp_path / "s.json"
    post(SPACE, *[DOT] * 30, Q)
    argv = ["run", "--view", "--no-video", "--every", "60", "--event", "20,10,0.1", "--state", str(state)]
    assert main([*argv, "--no-second-chances", "--quiet"]) == 1
    data = json.loads(state.read_text())
    assert data["metrics"]["complete"] and data["metrics"]["physics_steps"] == 1822
    assert data["dispatch"]["stopped"] == "stopped by the user"
