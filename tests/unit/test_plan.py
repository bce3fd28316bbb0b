"""Videos people watch: the frame stride, the length of the video, the frame size."""

from __future__ import annotations

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import itertools
import json
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import swarmphys
from swarmphys import load_scenario
from swarmphys.render.draw import FrameRenderer
from swarmphys.render.plan import MAX_BOX, MIN_BOX, default_box, fit_size, frame_plan
from swarmphys.scenario.spec import RobotSpec, Scenario, validate

TIMINGS = ("wall_time_s", "planner_time_s", "sensing_time_s", "physics_time_s")


def test_frame_plan_hand_counts() -> None:
    # hall-100x60 takes 17850 physics steps; a minute at 30 frames/s is 1800 frames:
    # 17850 // 10 = 1785 (15 short) beats 17850 // 9 = 1983 (183 over)
    p = frame_plan([17850], fps=30, duration=60)
    assert (p.stride, p.frames, p.hold) == (10, 1785, 60)
    assert p.seconds == pytest.approx((1785 + 60) / 30)
    assert p.speedup == pytest.approx(10 * 30 / 30)  # 10 steps of 1/30 s per frame, 30 frames/s
    # phases add up: 1000 + 2600 steps, 1800 wanted -> every 2nd step
    assert frame_plan([1000, 2600], fps=30, duration=60).stride == 2
    # a fixed stride wins; a run shorter than the duration is not slowed down
    assert frame_plan([17850], fps=30, duration=60, every=7).frames == 17850 // 7
    short = frame_plan([500], fps=30, duration=60)
    assert (short.stride, short.frames, short.speedup) == (1, 500, pytest.approx(1.0))


@given(steps=st.integers(1, 600_000), seconds=st.floats(1, 600), fps=st.sampled_from([10, 24, 30, 60]))
def test_frame_plan_stride_is_the_best_one(steps, seconds, fps) -> None:
    """No other stride gives a frame count nearer the target (brute force over all strides)."""
    p = frame_plan([steps], fps=fps, duration=seconds)
    target = max(1.0, seconds * fps)
    best = np.abs(steps // np.arange(1, steps + 1) - target).min()
    assert abs(p.frames - target) <= best + 1e-9
    assert p.frames == steps // p.stride


def _floor(w: float, h: float, radius: float = 0.25) -> Scenario:
    return validate(
        Scenario(
            name="box",
            boundary=((0, 0), (w, 0), (w, h), (0, h)),
            base_stations=((w / 2, h / 2),),
            robot=RobotSpec(radius, 5.0),
        )
    )


@pytest.mark.parametrize(
    "w, h, box",
    [
        (25, 20, None),
        (100, 60, None),
        (300, 200, None),
        (10, 60, None),
        (100, 60, (1000, 700)),
        (20, 20, (640, 480)),
    ],
)
def test_fit_size_has_the_floor_aspect(w, h, box) -> None:
    scn = _floor(w, h)
    fw, fh = fit_size(scn, box)
    bw, bh = box or default_box(scn)
    assert fw % 16 == 0 and fh % 16 == 0 and fw <= bw and fh <= bh
    r = FrameRenderer(scn, size=(fw, fh))
    (x0, y1), (x1, y0) = r.world_to_screen(0, 0), r.world_to_screen(w, h)
    assert r.margin - 1 <= x0 and x1 <= fw - r.margin + 1  # the floor is inside the frame
    assert r.caption_height + r.margin - 1 <= y0 and y1 <= fh - r.margin + 1
    spare_x = fw - (x1 - x0) - 2 * r.margin
    spare_y = fh - (y1 - y0) - 2 * r.margin - r.caption_height
    assert min(spare_x, spare_y) <= 2  # the floor fills one axis ...
    assert max(spare_x, spare_y) <= 16 + 2  # ... and leaves no band wider than the rounding


def test_default_size_shows_a_robot() -> None:
    """Small floors get at least MIN_BOX, large ones at most MAX_BOX; in between a robot's
    radius is about two pixels."""
    assert default_box(_floor(25, 20)) == MIN_BOX
    assert default_box(_floor(300, 200)) == MAX_BOX
    scn = _floor(150, 100)
    r = FrameRenderer(scn, size=fit_size(scn))
    assert 1.8 <= r.scale * scn.robot.radius <= 2.6


def _state(path: Path) -> dict:
    data = json.loads(path.read_text())
    for k in TIMINGS:
        data["metrics"].pop(k)
    return data


@pytest.mark.slow
def test_video_lasts_the_duration_and_the_state_is_the_same(tmp_path: Path) -> None:
    """The headless pass counts exactly the steps the rendered run takes (frames = steps //
    stride, plus 2 s of the end), and the state file is the same with a planned stride, a
    fixed one, or no frames at all."""
    fps, seconds = 10.0, 4.0
    planned = swarmphys.run(
        "rect-25x20", video=tmp_path / "a.mp4", state=tmp_path / "a.json", fps=fps, duration=seconds
    )
    from swarmphys.api import plan_frames

    plan = plan_frames(load_scenario("rect-25x20"), fps=fps, duration=seconds)
    assert plan.steps == planned.metrics["physics_steps"]
    frames, secs = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "a.mp4"))
    assert frames == plan.frames + 20  # 20: the final frame held 2 s at 10 frames/s
    assert abs(plan.frames / fps - seconds) <= 0.15  # cycles that place nothing pass 8 x faster
    assert secs == pytest.approx(frames / fps, abs=0.2)
    swarmphys.run("rect-25x20", video=tmp_path / "b.mp4", state=tmp_path / "b.json", every=97, fps=fps)
    swarmphys.run("rect-25x20", state=tmp_path / "c.json")
    assert _state(tmp_path / "a.json") == _state(tmp_path / "b.json") == _state(tmp_path / "c.json")
    # the PNG beside the video is a frame of the video's size
    w, h = fit_size(load_scenario("rect-25x20"))
    from PIL import Image

    with Image.open(tmp_path / "a.png") as im:
        assert im.size == (w, h)
        assert np.asarray(im).shape[:2] == (h, w)


@pytest.mark.slow
def test_live_coverage_in_the_caption_grows_to_the_final_figure() -> None:
    """The caption's coverage so far never falls and ends at the run's coverage (the live one
    is sampled on a coarser grid, r_v / 8 against r_v / 25)."""
    shown: list[float] = []
    result = swarmphys.run_coverage(
        load_scenario("sb"), on_snapshot=lambda s: shown.append(s.coverage), every=50
    )
    assert len(shown) > 20 and all(b >= a for a, b in itertools.pairwise(shown))
    assert shown[0] < 0.2 and abs(shown[-1] - result.metrics["coverage_fraction"]) < 0.02


@pytest.mark.slow
def test_the_dispatch_phase_is_counted_in_the_plan(tmp_path: Path) -> None:
    """With an event, the headless pass counts the coverage steps and the drive's steps (and the
    event's one still): the video holds exactly the planned frames, then 2 s of the end."""
    from swarmphys.api import count_steps, plan_frames
    from swarmphys.scenario.spec import EventSpec

    scn = load_scenario("rect-25x20").with_overrides(events=(EventSpec((20, 10), lam=0.1, threshold=0.0005),))
    steps = count_steps(scn)
    assert len(steps) == 2 and steps[1] > 0  # coverage, then one drive
    plan = plan_frames(scn, fps=10, duration=4)
    assert plan.frames == frame_plan(steps, fps=10, every=plan.stride, stills=1, idle=plan.idle).frames
    assert plan.frames < steps[0] // plan.stride + steps[1] // plan.stride + 1  # idle cycles hurry
    result = swarmphys.run(scn, video=tmp_path / "e.mp4", fps=10, duration=4)
    assert result.dispatch["events"][0]["status"] == "dispatched"
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "e.mp4"))
    assert frames == plan.frames + 20
