"""Every run ends, and ends telling the truth: a lone base station is not an empty fence, each
budget ends a run incomplete with its reason, the certificate is claimed only where coverage is
measured complete, the exit status follows the goal, and Ctrl-C keeps what was done."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import imageio
import pytest

import swarmphys
from swarmphys import run_coverage
from swarmphys.cli import main
from swarmphys.cli.summary import summary_line
from swarmphys.scenario import load_scenario


def test_all_robots_failing_is_not_an_empty_fence() -> None:
    """Mistake caught: p_failure = 1 ending "complete" (fence empty) with only the base left."""
    m = run_coverage(load_scenario("rect-25x20", p_failure=1.0)).metrics
    assert not m["complete"]
    assert "no neighbour left" in m["incomplete_reason"] and "failed" in m["incomplete_reason"]
    assert m["robots"] == 1 and m["failed"] > 0


def test_a_robot_that_cannot_fit_beside_the_base_ends_incomplete() -> None:
    """Mistake caught: R = 2.4 in a 5 m sight range (no room for a neighbour) called complete."""
    m = run_coverage(load_scenario("rect-25x20", radius=2.4)).metrics
    assert not m["complete"]
    assert "no robot finds room" in m["incomplete_reason"] and "9.6" in m["incomplete_reason"]


@pytest.mark.parametrize(
    "limit, needle",
    [
        ({"max_cycles": 5}, "cycle limit (5) reached"),
        ({"max_robots": 3}, "max_robots (3) reached"),
        ({"stall_cycles": 1}, "no progress in 1 cycles"),
        ({"max_wall_s": 1e-6}, "wall-time limit"),
    ],
)
def test_each_budget_ends_the_run_incomplete_with_its_reason(limit: dict, needle: str) -> None:
    """Mistake caught: a budget that is ignored, or that ends a run without saying which."""
    m = run_coverage(load_scenario("rect-25x20", **limit)).metrics
    assert not m["complete"] and needle in m["incomplete_reason"]
    if "max_cycles" in limit:
        assert m["steps"] == 6  # the cycle after the fifth is the one refused


def test_the_default_budget_follows_the_floor() -> None:
    """Mistake caught: a fixed robot cap (5000) that cuts a large floor or lets a small one run on:
    unset, the cap is 10 x the area bound (at least 100)."""
    from swarmphys.phases.budget import budget_for

    cov = load_scenario("rect-25x20").coverage
    assert budget_for(cov, 23).max_robots == 230
    assert budget_for(cov, 3).max_robots == 100
    assert budget_for(cov, 2000).max_robots == 20000
    assert budget_for(cov, 23).max_cycles == 20 * 230 + 100


def test_no_certificate_for_a_lone_base() -> None:
    """Mistake caught: the summary of the one-robot case saying "no coverage hole"."""
    m = run_coverage(load_scenario("rect-25x20", radius=2.4)).metrics
    line = summary_line("rect-25x20", m)
    assert "no coverage hole" not in line and "no certificate" in line and "INCOMPLETE" in line


def test_exit_status_1_when_a_robot_does_not_fit(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """Mistake caught: exit 0 at 15.6 % coverage (the goal missed, the reason unsaid)."""
    state = tmp_path / "s.json"
    assert main(["run", "--radius", "2.4", "--no-video", "--state", str(state)]) == 1
    out = capsys.readouterr().out
    assert "INCOMPLETE" in out and "no robot finds room" in out  # the summary is on stdout
    goal = json.loads(state.read_text())["goal"]
    assert goal["ok"] is False and "no robot finds room" in goal["reason"]


def test_exit_status_0_when_the_goal_is_reached(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """Mistake caught: a complete, fully covered run that does not exit 0."""
    state = tmp_path / "s.json"
    assert main(["run", "--no-video", "--state", str(state)]) == 0
    assert "complete" in capsys.readouterr().out
    assert json.loads(state.read_text())["goal"] == {"ok": True, "min_coverage": 0.99, "reason": ""}


def test_a_coverage_goal_above_what_was_measured_exits_1(capsys: pytest.CaptureFixture) -> None:
    """Mistake caught: --min-coverage ignored (a run of measured coverage 1.0 cannot meet 1.01, but
    the option refuses that; 1.0 on a floor that ends at 0.98 must exit 1)."""
    assert main(["run", "--no-video", "--min-coverage", "1.5"]) == 2
    r = swarmphys.run("rect-25x20", min_coverage=1.0, max_robots=20)
    assert not r.ok and "max_robots (20)" in r.why_not


def test_sigint_keeps_a_valid_state_and_a_playable_video(tmp_path: Path) -> None:
    """Mistake caught: Ctrl-C leaving nothing of the run (or a half-written video or state)."""
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy"}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "swarmphys",
            "run",
            "hall-100x60",
            "--out",
            "v.mp4",
            "--state",
            "s.json",
            "--every",
            "8",
            "--quiet",
        ],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    while not any(tmp_path.glob("v.*")) and time.monotonic() < deadline:  # the video (its temp) has begun
        time.sleep(0.2)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    state = json.loads((tmp_path / "s.json").read_text())
    assert state["metrics"]["incomplete_reason"] == "interrupted"
    assert state["goal"]["ok"] is False
    reader = imageio.get_reader(tmp_path / "v.mp4")  # a whole MP4: ffmpeg reads it to the end
    assert reader.count_frames() > 0
    reader.close()
    assert not list(tmp_path.glob("*.part")) and not list(tmp_path.glob(".*.part"))


def test_api_refuses_what_the_cli_refuses(tmp_path: Path) -> None:
    """Mistake caught: swarmphys.run(video="/nonexist/x.mp4") creating the folder the CLI refuses."""
    with pytest.raises(ValueError, match="does not exist"):
        swarmphys.run("rect-25x20", video=tmp_path / "nowhere" / "x.mp4")
    assert not (tmp_path / "nowhere").exists()
    with pytest.raises(ValueError, match="unsupported video extension"):
        swarmphys.run("rect-25x20", video=tmp_path / "x.avi")


def test_bearing_noise_the_fence_test_cannot_take_ends_the_run_early() -> None:
    """Mistake caught: 17 degrees of bearing noise running on for minutes (the fence grew to
    thousands of items while robots piled up): it ends as soon as the fence outgrows the network,
    with the noise named as the reason."""
    import math
    import time

    t0 = time.perf_counter()
    m = run_coverage(load_scenario("rect-25x20", bearing_noise=math.radians(17.0))).metrics
    assert not m["complete"] and "fence grows without bound" in m["incomplete_reason"]
    assert "bearing noise of 17.0 deg" in m["incomplete_reason"]
    assert m["robots"] <= 2 * 23 and time.perf_counter() - t0 < 60
