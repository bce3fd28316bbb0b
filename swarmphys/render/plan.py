"""How a run becomes a video people watch: the frame stride, the clock's speed-up, the frame size.

A run takes tens of thousands of physics steps (150 000 on a 3000-robot floor); a frame every
few steps gives videos of many minutes that take longer to render than the run. The stride is
chosen instead so the video lasts about ``duration`` seconds whatever the floor, and the frame
size so a robot is a few pixels across. Everything here is plain arithmetic on step counts,
so one function (:func:`frame_plan`) decides the stride for every phase of a run.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from swarmphys.render.draw import FrameRenderer, _scenario_points
from swarmphys.world.physics import DT

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.scenario.spec import Scenario

__all__ = [
    "DEFAULT_DURATION",
    "FAST_FORWARD",
    "HOLD_SECONDS",
    "FramePlan",
    "clock_speedup",
    "default_box",
    "fit_size",
    "frame_plan",
    "hold_frames",
    "idle_ranges",
]

DEFAULT_DURATION = 60.0  # seconds of video for the run itself
FAST_FORWARD = 8  # of the frames of a cycle that placed no robot, a video keeps one in this many
HOLD_SECONDS = 2.0  # the final frame is held this long at the end of a video
ROBOT_PIXELS = 2.0  # a robot's radius in pixels that the default frame size aims at
MIN_BOX = (960, 720)  # the default size is at least this (small floors) ...
MAX_BOX = (1920, 1088)  # ... and at most this (1080p, a multiple of 16)


def clock_speedup(stride: int, fps: float, dt: float = DT) -> float:
    """Simulated seconds per second of video when a frame is taken every ``stride`` steps."""
    return stride * dt * fps


def hold_frames(fps: float) -> int:
    """Frames that hold the final state for :data:`HOLD_SECONDS` at ``fps``."""
    return max(1, round(HOLD_SECONDS * fps))


@dataclass(frozen=True)
class FramePlan:
    """A frame every ``stride`` of the run's ``steps`` physics steps: ``frames`` frames of the run,
    then ``hold`` frames of its end."""

    steps: int
    stride: int
    frames: int
    hold: int
    fps: float
    speedup: float  # simulated seconds per second of video ("x40" in the caption)
    # coverage steps (lo, hi] of cycles that placed no robot: their frames pass `fast` times faster
    idle: tuple[tuple[int, int], ...] = ()
    fast: int = 1

    def hurried(self, step: int) -> bool:
        """Does coverage step `step` lie in a cycle that placed no robot?"""
        k = bisect.bisect_left(self.idle, (step, step)) - 1
        return any(lo < step <= hi for lo, hi in self.idle[max(0, k) : k + 2])

    def keeps(self, step: int) -> bool:
        """Is the coverage frame of `step` (a multiple of the stride) in the video?"""
        return self.fast <= 1 or not self.hurried(step) or step % (self.stride * self.fast) == 0

    @property
    def seconds(self) -> float:
        """Length of the video, the final hold included."""
        return (self.frames + self.hold) / self.fps


def frame_plan(
    phase_steps: Sequence[int],
    *,
    fps: float,
    duration: float = DEFAULT_DURATION,
    every: int | None = None,
    stills: int = 0,
    idle: Sequence[tuple[int, int]] = (),
    fast: int = FAST_FORWARD,
) -> FramePlan:
    """The stride that makes the phases (physics steps of coverage, of each dispatch drive, ...)
    last about ``duration`` seconds of video at ``fps``; ``every`` (a fixed stride) wins.

    Each phase takes a snapshot when its own step counter is a multiple of the stride, so the
    run gives ``sum(steps // stride) + stills`` frames (``stills``: frames that come whatever
    the stride, one per event of the dispatch phase). The stride is the one whose frame count
    is nearest ``duration * fps`` (frames fall as the stride grows, so it is the largest stride
    that reaches the target or the one after it). It is at least 1: a run shorter than
    ``duration`` at one frame per step gives a shorter video rather than a slow-motion one.

    ``idle`` are the coverage steps (lo, hi] of cycles that placed no robot: the video keeps one
    in ``fast`` of their frames, so that its time goes to robots moving into place.
    """
    steps = [int(p) for p in phase_steps]
    total = sum(steps)
    ranges = _merged(idle) if fast > 1 else ()

    def frames(k: int) -> int:
        hurried = sum(hi // k - lo // k - (hi // (k * fast) - lo // (k * fast)) for lo, hi in ranges)
        return sum(p // k for p in steps) + stills - hurried

    if every is None:
        target = max(1.0, duration * fps)
        # frames(k) never grows with k: find the largest stride that still gives at least
        # `target` frames by bisection; the best stride is it or the next one. (steps / target
        # rounded is not enough: 1098 steps for 28.875 frames wants stride 37, not 38 or 39.)
        lo, hi = 1, max(1, total)
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if frames(mid) >= target:
                lo = mid
            else:
                hi = mid - 1
        stride = min((lo, lo + 1), key=lambda k: (abs(frames(k) - target), k))
    else:
        stride = max(1, int(every))
    return FramePlan(
        total,
        stride,
        frames(stride),
        hold_frames(fps),
        float(fps),
        clock_speedup(stride, fps),
        ranges,
        fast if ranges else 1,
    )


def _merged(idle: Sequence[tuple[int, int]]) -> tuple[tuple[int, int], ...]:
    """Step ranges (lo, hi] sorted, with touching or overlapping ones joined."""
    out: list[tuple[int, int]] = []
    for lo, hi in sorted((int(a), int(b)) for a, b in idle if b > a):
        if out and lo <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return tuple(out)


def idle_ranges(cycles: Sequence[tuple[int, int]]) -> tuple[tuple[int, int], ...]:
    """The steps (lo, hi] of the cycles that placed no robot, from (end step, placed) per cycle."""
    out, lo = [], 0
    for end, placed in cycles:
        if not placed and end > lo:
            out.append((lo, end))
        lo = end
    return _merged(out)


def _extent(scn: Scenario) -> tuple[float, float]:
    pts = np.asarray(_scenario_points(scn), dtype=float).reshape(-1, 2)
    span = np.maximum(pts.max(axis=0) - pts.min(axis=0), 1e-9)
    return float(span[0]), float(span[1])


def default_box(scn: Scenario) -> tuple[int, int]:
    """The box the default frame fits in: a robot about :data:`ROBOT_PIXELS` in radius,
    within :data:`MIN_BOX` .. :data:`MAX_BOX` (margins and caption take about 10 %)."""
    sx, sy = _extent(scn)
    s = ROBOT_PIXELS / scn.robot.radius
    w = min(MAX_BOX[0], max(MIN_BOX[0], math.ceil(sx * s / 0.92)))
    h = min(MAX_BOX[1], max(MIN_BOX[1], math.ceil(sy * s / 0.88)))
    return w, h


def fit_size(scn: Scenario, box: tuple[int, int] | None = None, multiple: int = 16) -> tuple[int, int]:
    """The frame size within ``box`` (default :func:`default_box`) that has the floor's aspect
    ratio (no empty bands beside the floor), both sides multiples of ``multiple``.

    The renderer at the box size says how many pixels per unit the floor gets; the frame is cut
    to the floor's extent at that scale plus margins and caption, and checked once more at the
    cut size (the caption and margins scale a little with the frame).
    """
    bw, bh = box if box is not None else default_box(scn)
    cap_w, cap_h = max(multiple, bw // multiple * multiple), max(multiple, bh // multiple * multiple)
    sx, sy = _extent(scn)
    w, h = cap_w, cap_h
    for _ in range(2):
        r = FrameRenderer(scn, size=(w, h))
        used_w = sx * r.scale + 2 * r.margin
        used_h = sy * r.scale + 2 * r.margin + r.caption_height
        w = min(cap_w, max(multiple, math.ceil(used_w / multiple - 1e-9) * multiple))
        h = min(cap_h, max(multiple, math.ceil(used_h / multiple - 1e-9) * multiple))
    return w, h
