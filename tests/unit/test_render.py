"""Rendering: frame contents, MP4/GIF writers, atomic files, PNG stills."""

from __future__ import annotations

import dataclasses
import os

import numpy as np
import pytest

from swarmphys.render import FrameRenderer, VideoWriter, open_writer, render_png, save_png
from swarmphys.scenario.spec import RobotSpec, Scenario
from swarmphys.snapshot import EdgeKind, Snapshot

SIZE = (640, 480)


def make_scenario() -> Scenario:
    return Scenario(
        name="t",
        boundary=((0, 0), (10, 0), (10, 8), (0, 8)),
        base_stations=((5, 4),),
        robot=RobotSpec(0.2, 2.0),
        obstacles=(((2, 2), (3, 2), (3, 3), (2, 3)),),
        barriers=(((8, 1), (8, 3)),),
    )


def make_snapshot(step: int = 10, **kw) -> Snapshot:
    # robot 0: base station at (5, 4); robot 1: just placed at (7, 4); robot 2 moving at (5, 6);
    # robot 3 failed at (6.5, 6.5)
    fields = dict(
        time=step * 0.01,
        step=step,
        cycle=3,
        ids=np.array([10, 11, 12, 13]),
        positions=np.array([[5.0, 4.0], [7.0, 4.0], [5.0, 6.0], [6.5, 6.5]]),
        angles=np.array([0.0, 1.0, 2.0, 0.5]),
        alive=np.array([True, True, True, False]),
        base=np.array([True, False, False, False]),
        moving=np.array([False, False, True, False]),
        edges=np.array([[0, 1], [0, 2], [1, 2], [2, 3]]),
        edge_kinds=np.array([EdgeKind.FENCE, EdgeKind.NORMAL, EdgeKind.OBSTACLE, EdgeKind.FROZEN]),
        just_placed=11,
        radius=0.2,
        visibility=2.0,
        coverage=0.4231,
        caption="demo",
    )
    fields.update(kw)
    return Snapshot(**fields)


@pytest.fixture(scope="module")
def renderer() -> FrameRenderer:
    return FrameRenderer(make_scenario(), size=SIZE)


def rgb(surface, xy) -> tuple[int, int, int]:
    c = surface.get_at(xy)
    return (c.r, c.g, c.b)


def test_size_even_and_requested(renderer):
    surf = renderer.render(make_snapshot())
    assert surf.get_size() == SIZE
    odd = FrameRenderer(make_scenario(), size=(641, 481))
    assert odd.size == (640, 480)
    assert odd.render(make_snapshot()).get_size() == (640, 480)


def test_world_to_screen_y_up_and_fits(renderer):
    x0, y0 = renderer.world_to_screen(0, 0)
    x1, y1 = renderer.world_to_screen(10, 8)
    assert x1 > x0 and y1 < y0  # y axis up
    w, h = renderer.size
    assert 0 <= x0 < x1 < w and renderer.caption_height <= y1 < y0 < h
    # aspect ratio kept
    assert (x1 - x0) / (y0 - y1) == pytest.approx(10 / 8, rel=0.02)


def test_colours_of_robots_and_edges(renderer):
    snap = make_snapshot()
    surf = renderer.render(snap)
    r, g, b = rgb(surf, renderer.world_to_screen(5, 4))  # base station
    assert r < 80 and g > 150 and b > 150, (r, g, b)
    r, g, b = rgb(surf, renderer.world_to_screen(7, 4))  # just placed
    assert r > 180 and g < 80 and b > 180, (r, g, b)
    r, g, b = rgb(surf, renderer.world_to_screen(5, 6))  # moving: orange
    assert r > 200 and 90 < g < 190 and b < 60, (r, g, b)
    r, g, b = rgb(surf, renderer.world_to_screen(6, 4))  # FENCE edge (0-1) midpoint
    assert r > 180 and g < 60 and b < 60, (r, g, b)
    # OBSTACLE edge (1-2) midpoint is blue, NORMAL edge (0-2) midpoint black
    r, g, b = rgb(surf, renderer.world_to_screen(6, 5))
    assert b > 150 and r < 60, (r, g, b)
    r, g, b = rgb(surf, renderer.world_to_screen(5, 5))
    assert max(r, g, b) < 60, (r, g, b)
    # inside the obstacle: light grey; far from robots in free space: white
    assert rgb(surf, renderer.world_to_screen(2.5, 2.5)) == (215, 215, 215)
    assert rgb(surf, renderer.world_to_screen(0.7, 7.3)) == (255, 255, 255)
    # inside a visibility disk (not on an edge or body): pale yellow tint
    r, g, b = rgb(surf, renderer.world_to_screen(4.0, 3.0))
    assert r > 240 and g > 225 and 150 < b < 245, (r, g, b)
    # boundary wall: dark
    assert max(rgb(surf, renderer.world_to_screen(0, 4))) < 90


def test_render_reads_only(renderer):
    snap = make_snapshot()
    before = {f.name: np.array(getattr(snap, f.name), copy=True) for f in dataclasses.fields(snap)}
    renderer.render(snap)
    for name, value in before.items():
        assert np.array_equal(np.asarray(getattr(snap, name)), value), name


def test_empty_and_nan_snapshot(renderer):
    empty = make_snapshot(
        ids=np.zeros(0, int),
        positions=np.zeros((0, 2)),
        angles=np.zeros(0),
        alive=np.zeros(0, bool),
        base=np.zeros(0, bool),
        moving=np.zeros(0, bool),
        edges=np.zeros((0, 2), int),
        edge_kinds=np.zeros(0, int),
        just_placed=-1,
        coverage=float("nan"),
        caption="",
    )
    assert renderer.render(empty).get_size() == SIZE
    text = renderer.caption_text(empty)
    assert "coverage" not in text and "step 10" in text and "cycle 3" in text
    full = renderer.caption_text(make_snapshot())
    assert "42.3%" in full and "demo" in full and full.startswith("t")


def test_mp4_roundtrip(tmp_path, renderer):
    import imageio_ffmpeg

    path = tmp_path / "run.mp4"
    with open_writer(path, fps=10, size=SIZE) as w:
        for k in range(10):
            w.add(renderer.render(make_snapshot(step=k)))
        assert w.frames_written == 10
    assert os.listdir(tmp_path) == ["run.mp4"]
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = gen.__next__()
    assert tuple(meta["size"]) == SIZE
    frames = list(gen)
    assert len(frames) == 10
    assert all(len(f) == SIZE[0] * SIZE[1] * 3 for f in frames)


@pytest.mark.parametrize("first", ["surface", "array"])
def test_mp4_keeps_colours_whichever_frame_comes_first(tmp_path, first):
    """Catches swapped red and blue: surfaces go to the encoder as raw B, G, R, X bytes and
    arrays as R, G, B; a video mixing both must show pure red as red in every frame."""
    import imageio_ffmpeg
    import pygame

    size = (64, 48)
    surface = pygame.Surface(size)
    surface.fill((255, 0, 0))
    array = np.zeros((size[1], size[0], 3), np.uint8)
    array[:, :, 0] = 255
    frames = [surface, array] if first == "surface" else [array, surface]
    path = tmp_path / "red.mp4"
    with open_writer(path, fps=10, size=size) as w:
        for f in frames * 3:
            w.add(f)
    gen = imageio_ffmpeg.read_frames(str(path))
    gen.__next__()
    for raw in gen:
        px = np.frombuffer(raw, np.uint8).reshape(size[1], size[0], 3)
        r, g, b = px[size[1] // 2, size[0] // 2].astype(int)
        assert r > 200 and g < 60 and b < 60, (r, g, b)


def test_gif_frames(tmp_path, renderer):
    from PIL import Image

    path = tmp_path / "run.gif"
    with open_writer(path, fps=10, size=SIZE) as w:
        for k in range(10):
            w.add(renderer.render(make_snapshot(step=k)))
    assert os.listdir(tmp_path) == ["run.gif"]
    with Image.open(path) as im:
        assert im.format == "GIF"
        assert im.n_frames == 10
        assert im.size == (480, 360)  # downscaled to at most 480 px wide
    # wide frames are downscaled to <= 480 px
    path2 = tmp_path / "wide.gif"
    with VideoWriter(path2, fps=10) as w:
        w.add(np.zeros((300, 1000, 3), np.uint8))
        w.add(np.full((300, 1000, 3), 255, np.uint8))
    with Image.open(path2) as im:
        assert im.size == (480, 144) and im.n_frames == 2


def test_gif_decimation_bounded(tmp_path):
    from PIL import Image

    path = tmp_path / "long.gif"
    w = VideoWriter(path, fps=25, gif_max_frames=20)
    for k in range(101):
        w.add(np.full((16, 16, 3), (k * 2) % 256, np.uint8))
        assert w.frames_kept <= 21 + 1
    assert w.frames_written == 101
    kept = w.frames_kept
    w.close()
    with Image.open(path) as im:
        assert im.n_frames == kept and 10 <= kept <= 22


def test_unsupported_extension(tmp_path):
    with pytest.raises(ValueError, match=r"\.avi"):
        open_writer(tmp_path / "run.avi", fps=10, size=SIZE)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("ext", [".mp4", ".gif"])
def test_exception_leaves_nothing(tmp_path, renderer, ext):
    path = tmp_path / f"run{ext}"
    with pytest.raises(RuntimeError, match="boom"), open_writer(path, fps=10, size=SIZE) as w:
        for k in range(3):
            w.add(renderer.render(make_snapshot(step=k)))
        raise RuntimeError("boom")
    assert os.listdir(tmp_path) == []


def test_existing_file_untouched_on_failure(tmp_path, renderer):
    path = tmp_path / "run.gif"
    path.write_bytes(b"old")
    with pytest.raises(KeyError), open_writer(path, fps=10, size=SIZE) as w:
        w.add(renderer.render(make_snapshot()))
        raise KeyError("x")
    assert path.read_bytes() == b"old" and os.listdir(tmp_path) == ["run.gif"]


def test_no_frames_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="no frames"), open_writer(tmp_path / "run.mp4", fps=10, size=SIZE):
        pass
    assert os.listdir(tmp_path) == []


def test_render_png(tmp_path):
    from PIL import Image

    path = tmp_path / "still.png"
    out = render_png(make_scenario(), make_snapshot(), path, size=(320, 240))
    assert out == path and os.listdir(tmp_path) == ["still.png"]
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size == (320, 240)


def test_save_png_array(tmp_path):
    from PIL import Image

    a = np.zeros((20, 30, 3), np.uint8)
    a[:, :, 0] = 200
    save_png(a, tmp_path / "a.png")
    with Image.open(tmp_path / "a.png") as im:
        assert im.size == (30, 20) and im.convert("RGB").getpixel((5, 5)) == (200, 0, 0)


def test_caption_shows_the_clock_speed_up():
    """A frame every 10 steps of 1/30 s at 30 frames/s: the clock runs 10x real time."""
    from swarmphys.render.draw import speed_label
    from swarmphys.render.plan import clock_speedup

    assert clock_speedup(10, 30.0) == pytest.approx(10.0)
    assert [speed_label(v) for v in (40.0, 10.0, 2.5, 0.5)] == ["x40", "x10", "x2.5", "x0.5"]
    r = FrameRenderer(make_scenario(), size=SIZE, speedup=clock_speedup(120, 10.0))
    assert "t 0.1 s x40" in r.caption_text(make_snapshot())
    assert " x" not in FrameRenderer(make_scenario(), size=SIZE).caption_text(make_snapshot())


def test_dispatch_layer(renderer):
    """The event's field (strongest at its centre, none beyond R_E), targets, trails, the car's steering."""
    from swarmphys.snapshot import DispatchView

    view = DispatchView(
        event=(8.0, 6.0),
        lam=1.0,
        support=1.2,
        phase="drive",
        leader=10,
        group=(10, 12),
        targets=((9.0, 7.0),),
        cars=(12,),
        steering=(0.5,),
        trails=(np.array([[5.0, 6.0], [5.5, 6.5], [6.0, 6.8]]),),
        routes=(((9.0, 7.0),),),
    )
    plain = renderer.render(make_snapshot())
    surf = renderer.render(make_snapshot(dispatch=view))
    near = rgb(surf, renderer.world_to_screen(8.3, 5.7))
    far = rgb(surf, renderer.world_to_screen(8.0 + 0.6, 6.0 - 0.6))
    outside = renderer.world_to_screen(9.5, 4.5)  # beyond R_E: the field leaves it as it was
    assert near[0] > 240 and near[2] < 150, near  # orange-red near the centre
    assert far[2] > near[2]  # paler farther out
    assert rgb(surf, outside) == rgb(plain, outside)
    # the target ring (purple) and the trail
    tx, ty = renderer.world_to_screen(9.0, 7.0)
    ring = [rgb(surf, (tx + dx, ty)) for dx in range(-12, 13)]
    assert any(r < 180 and g < 60 and b > 150 for r, g, b in ring), ring
    r, g, b = rgb(surf, renderer.world_to_screen(5.5, 6.5))
    assert r < 180 and g < 60 and b > 150, (r, g, b)
