"""Trajectories out: robot paths, the per-cycle series and the touch events of a run, as files a
user's own pytest can read back with pandas and assert on."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import swarmphys
from swarmphys.cli import main


@pytest.fixture(scope="module")
def default_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, swarmphys.CoverageResult]:
    out = tmp_path_factory.mktemp("traj")
    result = swarmphys.run("rect-25x20", trajectories=out / "t.csv", state=out / "s.json")
    return out, result


def test_one_row_per_robot_per_sample_ending_at_the_state(default_run) -> None:
    """Mistake caught: samples missing robots, or a last sample that is not the state file's
    network (the end of coverage after the last frame)."""
    out, _ = default_run
    df = pd.read_csv(out / "t.csv")
    assert list(df.columns) == ["time", "step", "phase", "id", "x", "y", "heading", "alive", "moving"]
    per_step = df.groupby("step")["id"].agg(["count", "nunique"])
    assert (per_step["count"] == per_step["nunique"]).all()  # one row per robot per sample
    last = df[df.step == df.step.max()].set_index("id")
    state = json.loads((out / "s.json").read_text())
    assert sorted(last.index) == sorted(r["id"] for r in state["robots"])
    for r in state["robots"]:
        assert last.loc[r["id"], "x"] == pytest.approx(r["x"], abs=1e-6)
        assert last.loc[r["id"], "y"] == pytest.approx(r["y"], abs=1e-6)
    assert df.step.max() == state["metrics"]["physics_steps"]
    assert df.step.is_monotonic_increasing


def test_cycles_and_touches_are_written_beside_it(default_run) -> None:
    """Mistake caught: a per-cycle series out of step with the run, or touch events lost."""
    out, result = default_run
    cycles = pd.read_csv(out / "t.cycles.csv")
    assert len(cycles) == len(result.metrics["computing_per_cycle"])
    assert list(cycles.computing) == result.metrics["computing_per_cycle"]
    assert cycles.robots.iloc[-1] == result.metrics["robots"]
    assert cycles.fence_items.iloc[-1] == 0  # the fence is empty at the end of a complete run
    touches = pd.read_csv(out / "t.touches.csv")
    assert len(touches) > 0 and set(touches.kind) <= {"wall", "robot"}
    assert touches.sensor.between(0, 7).all()  # N_s = 8
    assert touches.time.is_monotonic_increasing


def test_the_api_returns_the_same_tables(default_run) -> None:
    """Mistake caught: the DataFrames of the API differing from the files."""
    out, result = default_run
    frames = result.trajectories.frames()
    pd.testing.assert_frame_equal(frames["robots"], pd.read_csv(out / "t.csv"), check_dtype=False)
    assert len(frames["touches"]) == len(pd.read_csv(out / "t.touches.csv"))


def test_parquet_by_extension_from_the_cli(tmp_path: Path) -> None:
    """Mistake caught: --trajectories ignoring the extension (Parquet asked, CSV written)."""
    assert main(["run", "--no-video", "--quiet", "--trajectories", str(tmp_path / "t.parquet")]) == 0
    df = pd.read_parquet(tmp_path / "t.parquet")
    assert len(df) > 0 and (tmp_path / "t.touches.parquet").exists()


def test_a_bad_trajectories_file_is_refused_before_the_run(tmp_path: Path, capsys) -> None:
    """Mistake caught: a run that goes for minutes, then fails to write its trajectories."""
    assert main(["run", "--no-video", "--trajectories", str(tmp_path / "t.txt")]) == 2
    assert "ends in .csv or .parquet" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_render_rgb_gives_a_frame_for_notebooks(default_run) -> None:
    """Mistake caught: an RGB render of the wrong shape or a blank frame."""
    _, result = default_run
    a = swarmphys.render_rgb(result.scenario, result.final, size=(320, 240))
    assert a.shape == (240, 320, 3) and a.dtype == np.uint8
    assert len(np.unique(a.reshape(-1, 3), axis=0)) > 5
