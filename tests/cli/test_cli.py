"""The command line: exit status, messages on bad input, outputs written whole."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

from swarmphys.cli import main


def test_run_default_complete_writes_state(tmp_path: Path, capsys) -> None:
    state = tmp_path / "s.json"
    assert main(["run", "--no-video", "--quiet", "--state", str(state)]) == 0
    data = json.loads(state.read_text())
    assert data["scenario"] == "rect-25x20" and data["metrics"]["complete"] is True


def test_incomplete_exits_1(tmp_path: Path) -> None:
    state = tmp_path / "s.json"
    assert main(["run", "--no-video", "--quiet", "--max-robots", "3", "--state", str(state)]) == 1
    assert json.loads(state.read_text())["metrics"]["complete"] is False


def test_bad_scenario_exits_2_with_one_message(tmp_path: Path, capsys) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'name = "x"\nboundary = [[0,0],[4,0],[4,4],[0,4]]\nbase_stations = [[2,2]]\n'
        '[robot]\nradius = 0.1\nvisibility = 1.0\ncolour = "red"\n'
    )
    state = tmp_path / "s.json"
    assert main(["run", str(bad), "--quiet", "--state", str(state)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "robot.colour" in err and "unknown key" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not state.exists() and list(tmp_path.iterdir()) == [bad]


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--radius", "-1"], "robot.radius"),
        (["--visibility", "0.3"], "robot.visibility"),
        (["--out", "run.avi"], ".avi"),
        (["--out", "nowhere/run.mp4"], "does not exist"),
        (["--state", "."], "is a folder"),
        (["--every", "0"], "--every must be >= 1"),
        (["--fps", "0"], "--fps and --duration > 0"),
        (["--max-robots", "0"], "coverage.max_robots: must be at least 1, got 0"),
        (["--seed", "-1"], "coverage.seed: must be at least 0, got -1"),
        (["--p-rim", "1.5"], "coverage.p_rim"),
        (["--p-failure", "-0.1"], "coverage.p_failure"),
        (["--p-failure", "2"], "coverage.p_failure"),
        (["--placement-noise", "-0.01"], "coverage.placement_noise"),
        (["--bearing-noise", "-1"], "coverage.bearing_noise"),
        (["--full-check-every", "0"], "coverage.full_check_every"),
        (["--full-check-every", "x"], "invalid int value"),
        (["--second-chances-at-once", "0"], "coverage.second_chances_at_once: must be at least 1, got 0"),
        (["--event", "30,10"], "--event 30,10: at: (30, 10) is not in free space"),
        (["--event", "20,10,0"], "--event 20,10,0: lambda: must be greater than 0"),
        (["--event", "20,10,0.001"], "undetectable"),
        (["--event", "20"], "expected X,Y or X,Y,LAMBDA"),
        (["--law", "fast"], "invalid choice"),
    ],
)
def test_bad_options_exit_2(tmp_path: Path, capsys, monkeypatch, args, needle) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--quiet", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_dynamics_options_reach_the_run(tmp_path: Path) -> None:
    state = tmp_path / "s.json"
    args = ["run", "--no-video", "--quiet", "--state", str(state), "--p-failure", "0.3", "--seed", "2"]
    assert main([*args, "--no-frontier-only", "--bearing-noise", "0.01", "--full-check-every", "5"]) == 0
    m = json.loads(state.read_text())["metrics"]
    assert m["failed"] > 0
    assert m["robots"] == m["deployed"] - m["removed"] - m["failed"]


@pytest.mark.slow
def test_gif_and_png_written(tmp_path: Path) -> None:
    out = tmp_path / "run.gif"
    assert main(["run", "--quiet", "--out", str(out), "--every", "40", "--fps", "10"]) == 0
    with Image.open(out) as im:
        assert im.n_frames > 10
    with Image.open(out.with_suffix(".png")) as im:
        # the default box 960 x 720 cut to the 25 x 20 room's aspect: the height is the limit
        w, h = im.size
        assert h == 720 and w % 16 == 0 and 25 / 20 * (h - 100) < w < 960
    with Image.open(tmp_path / "run-voronoi.png") as im:  # the Voronoi partition beside the video
        assert im.size == (w, h)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run-voronoi.png", "run.gif", "run.png"]


def test_scenarios_lists_bundled(capsys) -> None:
    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    assert "rect-25x20 (default)" in out and "sim_006" in out and "sb" in out


@pytest.mark.slow
def test_module_entry_point_runs_from_any_folder(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "swarmphys", "run", "--no-video", "--quiet", "--state", "s.json"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "s.json").exists()


@pytest.mark.slow
def test_same_seed_same_state_across_processes(tmp_path: Path) -> None:
    """--seed fixes every random choice, whatever Python's hash seed."""
    states = []
    for hash_seed in ("1", "2"):
        out = tmp_path / f"s{hash_seed}.json"
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        subprocess.run(
            [
                sys.executable,
                "-m",
                "swarmphys",
                "run",
                "sim_002",
                "--seed",
                "5",
                "--no-video",
                "--quiet",
                "--state",
                str(out),
            ],
            check=True,
            env=env,
        )
        states.append(json.loads(out.read_text()))
    assert states[0]["robots"] == states[1]["robots"]
    assert states[0]["metrics"]["physics_steps"] == states[1]["metrics"]["physics_steps"]


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["run", "--bogus"], "unrecognized arguments: --bogus"),
        (["run", "--radius", "x"], "invalid float value: 'x'"),
        (["run", "--rules", "mine"], "invalid choice: 'mine'"),
        (["run", "--source-protocol", "nearest"], "invalid choice: 'nearest'"),
        ([], "required: command"),
    ],
)
def test_bad_cli_options_are_one_line_and_exit_2(capsys, argv, needle) -> None:
    assert main(argv) == 2  # returned, not raised as SystemExit
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1 and "usage:" not in err


def test_version_is_printed_and_exits_0(capsys) -> None:
    """Mistake caught: a `--version` that is missing or reports another version than the package's."""
    import swarmphys

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"swarmphys {swarmphys.__version__}"


@pytest.mark.parametrize(
    "typo, meant", [("--visibilty", "--visibility"), ("--radus", "--radius"), ("--max-robts", "--max-robots")]
)
def test_a_typo_in_an_option_gets_a_suggestion(capsys, typo, meant) -> None:
    """Mistake caught: an unknown option refused without naming the option it is close to."""
    assert main(["run", typo, "3"]) == 2
    err = capsys.readouterr().err
    assert f"did you mean {meant}" in err and len(err.strip().splitlines()) == 1


def test_errors_have_one_prefix(capsys) -> None:
    """Mistake caught: "swarmphys: error: swarmphys run: ..." (the command named twice)."""
    assert main(["run", "--radius", "x"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("swarmphys run: error: argument --radius") and err.count("swarmphys") == 2


def test_help_returns_0(capsys) -> None:
    assert main(["run", "--help"]) == 0
    assert "--visibility" in capsys.readouterr().out


@pytest.mark.slow
def test_bad_option_in_a_process_is_one_line_and_exit_2(tmp_path: Path) -> None:
    """The real process, not just main()'s return value: one line on stderr, status 2, no output."""
    proc = subprocess.run(
        [sys.executable, "-m", "swarmphys", "run", "--radius", "x", "--state", "s.json"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        "swarmphys run: error: argument --radius: invalid float value: 'x' (see `swarmphys run --help`)"
    ]
    assert proc.stdout == "" and list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_the_cli_video_follows_the_plan_it_printed(tmp_path: Path, monkeypatch) -> None:
    """Mistake caught: `swarmphys run` planning the stride itself, then rendering every frame of
    the idle cycles the plan hurries through (a video three times too long and slow to make)."""
    import imageio_ffmpeg

    from swarmphys.api import plan_frames
    from swarmphys.scenario import load_scenario

    monkeypatch.chdir(tmp_path)
    assert main(["run", "--out", "v.mp4", "--quiet", "--fps", "10", "--duration", "4"]) == 0
    plan = plan_frames(load_scenario("rect-25x20"), fps=10, duration=4)
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "v.mp4"))
    assert plan.fast > 1 and frames == plan.frames + 20  # 20: the end held 2 s at 10 frames/s
