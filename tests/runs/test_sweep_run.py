"""Sweeps on Dask: a LocalCluster sweep, error and timeout rows, kill -9 and --resume, an external
scheduler and worker started as separate processes, and bad input refused before anything runs."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import psutil
import pytest
from PIL import Image

import swarmphys
from swarmphys.cli.app import main
from swarmphys.sweeps.table import read_results
from tests.floors.builders import TINY_TOML

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
VENV_BIN = Path(sys.executable).parent
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _dask_leaves_no_trace():
    """Dask's LocalCluster and client, run in this process, set thread and hash-seed variables in
    os.environ (MALLOC_TRIM_THRESHOLD_, OMP_NUM_THREADS, PYTHONHASHSEED, ...) and draw from the
    global `random`; put both back so later tests, and the processes they start, do not inherit
    them (tests/conftest.py checks)."""
    env, state = dict(os.environ), random.getstate()
    yield
    os.environ.clear()
    os.environ.update(env)
    random.setstate(state)


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_TOML)
    return path


def _children(pid: int) -> set[int]:
    return {p.pid for p in psutil.Process(pid).children(recursive=True)}


def test_local_cluster_sweep_rows_errors_timeouts_and_files(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "sw"
    # 2 radii x 2 visibilities x 2 seeds = 8 runs, chosen so that by hand:
    #  (0.05, 0.25): ~1500 robots, about 3.5 s alone -> stopped by the 1 s limit (timeout rows;
    #                0.4 took only 1.2 s here and finished inside the limit on a faster CI machine)
    #  (0.9, 0.25):  visibility <= 2R -> the worker's scenario check raises (error rows)
    #  (0.05, 4), (0.9, 4): small runs that finish; area bound floor(2*80 / (sqrt(3) * 16)) = 5
    df = swarmphys.sweep(
        tiny, out=out, radius="0.05,0.9", visibility="0.25,4", seeds=2, workers=2,
        run_timeout=1.0, video_every=3, progress=False,
    )  # fmt: skip
    assert len(df) == 8 and Counter(df["seed"]) == {1: 4, 2: 4}
    errors = {(r.radius, r.visibility): r.error for r in df.itertuples() if r.error}
    assert set(errors) == {(0.05, 0.25), (0.9, 0.25)}
    timeouts = df[(df["radius"] == 0.05) & (df["visibility"] == 0.25)]
    assert all(e.startswith("timeout: run time limit of 1 s") for e in timeouts["error"])
    assert all(1.0 <= t < 1.9 for t in timeouts["wall_time_s"])  # stopped within a cycle or so
    invalid = df[(df["radius"] == 0.9) & (df["visibility"] == 0.25)]
    assert all("ScenarioError" in e and "robot.visibility" in e for e in invalid["error"])
    ok = df[df["error"] == ""]
    assert len(ok) == 4 and (ok["bound"] == 5).all() and (ok["bound_area"] == 5).all()
    assert (ok["robots"] == ok["deployed"] - ok["removed"] - ok["failed"]).all()
    assert ((ok["ratio"] - ok["robots"] / 5).abs() < 1e-4).all()
    assert ok["coverage_fraction"].between(0.99, 1.0).all() and ok["complete"].all()
    # each finished run left its state file; its robots are the row's robots
    states = sorted(p.stem for p in (out / "runs").glob("*.json"))
    assert states == sorted(ok["run_id"])
    for r in ok.itertuples():
        state = json.loads((out / "runs" / f"{r.run_id}.json").read_text())
        assert len(state["robots"]) == r.robots and state["robot"]["radius"] == r.radius
    # every run ran in a LocalCluster worker process, a child of this one
    assert {int(w.rsplit(":", 1)[1]) for w in df["worker"]}.isdisjoint({os.getpid()})
    # --video-every 3: cells 0 and 3 of (0.05,0.25),(0.05,4),(0.9,0.25),(0.9,4); cell 0 timed out
    gifs = sorted(p.name for p in (out / "videos").iterdir())
    assert gifs == ["r0.9_v4_s1.gif"]
    with Image.open(out / "videos" / gifs[0]) as im:
        assert im.format == "GIF" and im.n_frames > 5
    for name in ("heatmap_coverage", "heatmap_complete", "heatmap_ratio", "robots_vs_rv"):
        with Image.open(out / f"{name}.png") as im:
            assert im.format == "PNG" and im.size[0] > 300
    # the table on disk is the frame returned
    on_disk = read_results(out / "results.csv")
    assert sorted(on_disk["run_id"]) == sorted(df["run_id"])


def _alive(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def _rows(path: Path) -> list[str]:
    return path.read_text().splitlines()[1:] if path.exists() else []


def test_kill_9_then_resume_runs_each_cell_exactly_once(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "sw"
    # 2 x 2 x 2 = 8 runs of about 0.3-0.6 s each on one worker
    args = [
        sys.executable, "-m", "swarmphys", "sweep", str(tiny), "--radius", "0.05,0.06",
        "--visibility", "0.7,0.8", "--seeds", "2", "--workers", "1", "--out", str(out), "--no-plots",
    ]  # fmt: skip
    results = out / "results.csv"
    proc = subprocess.Popen([*args, "--quiet"], cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 90
        while len(_rows(results)) < 2 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert proc.poll() is None, f"the sweep ended before it could be killed: {proc.stderr.read()}"
        workers = _children(proc.pid)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    before = _rows(results)
    assert 2 <= len(before) < 8
    # the Dask workers of the killed sweep exit on their own (they watch their parent)
    gone_by = time.monotonic() + 20
    while any(_alive(p) for p in workers):
        if time.monotonic() > gone_by:
            pytest.fail(f"worker processes {workers} outlived the killed sweep")
        time.sleep(0.2)
    again = subprocess.run([*args, "--resume"], cwd=tmp_path, capture_output=True, text=True, timeout=100)
    assert again.returncode == 0, again.stderr
    summary = again.stderr.strip().splitlines()[-1]
    assert f"({8 - len(before)} ran now, {len(before)} kept)" in summary
    after = _rows(results)
    assert after[: len(before)] == before  # no finished row lost or rewritten
    df = read_results(results)
    assert len(after) == 8 and Counter(df["run_id"]).most_common(1)[0][1] == 1
    expected = {f"r{r}_v{v}_s{s}" for r in (0.05, 0.06) for v in (0.7, 0.8) for s in (1, 2)}
    assert set(df["run_id"]) == expected and (df["error"] == "").all()
    assert {p.stem for p in (out / "runs").glob("*.json")} == expected


def test_progress_bar_shows_done_failed_running(capsys: pytest.CaptureFixture[str]) -> None:
    from swarmphys.sweeps.runner import _Bar

    bar = _Bar(total=5, done=1, enabled=True)
    bar.update(failed=False, running=2)
    bar.update(failed=True, running=1)
    bar.close()
    err = capsys.readouterr().err
    assert "3/5" in err and "failed 1, running 1" in err


def _wait_for(predicate: object, what: str, timeout: float = 60) -> None:
    end = time.monotonic() + timeout
    while not predicate():  # type: ignore[operator]
        if time.monotonic() > end:
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.1)


def test_external_scheduler_and_worker_processes(tiny: Path, tmp_path: Path) -> None:
    from distributed import Client

    sched_file = tmp_path / "scheduler.json"
    common = {"cwd": tmp_path, "stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen(
        [str(VENV_BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
         "--no-dashboard", "--scheduler-file", str(sched_file)],
        **common,  # type: ignore[call-overload]
    )  # fmt: skip
    worker = None
    try:
        _wait_for(lambda: sched_file.exists() and sched_file.stat().st_size > 0, "the scheduler file")
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker = subprocess.Popen(
            [str(VENV_BIN / "dask"), "worker", address, "--nthreads", "1", "--nworkers", "1",
             "--no-dashboard", "--host", "127.0.0.1"],
            **common,  # type: ignore[call-overload]
        )  # fmt: skip
        with Client(address, timeout=30) as c:
            c.wait_for_workers(1, timeout=60)
        out = tmp_path / "sw"
        code = main(["sweep", str(tiny), "--visibility", "3,4", "--set", "coverage.max_robots=3,5000",
                     "--scheduler", address, "--out", str(out), "--quiet"])  # fmt: skip
        assert code == 0
        df = read_results(out / "results.csv")
        assert len(df) == 4 and (df["error"] == "").all()
        # every run ran in the worker process that `dask worker` started, not here
        pids = {int(w.rsplit(":", 1)[1]) for w in df["worker"]}
        assert pids <= _children(worker.pid) and os.getpid() not in pids
        assert (df[df["visibility"] == 3]["bound"] == 10).all()  # floor(160 / (sqrt(3) * 9)) = 10
        # a --set parameter is a column named as on the command line; 3 emitted robots + the base
        capped = df[df["coverage.max_robots"] == 3]
        assert len(capped) == 2 and (capped["robots"] == 4).all() and not capped["complete"].any()
        assert df[df["coverage.max_robots"] == 5000]["complete"].all()
    finally:
        for proc in (worker, scheduler):
            if proc is not None:
                proc.terminate()
        for proc in (worker, scheduler):
            if proc is not None:
                try:
                    proc.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    proc.kill()


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--radius", "0.1:0.5:0"], "--radius: '0.1:0.5:0': count must be at least 1"),
        (["--radius", "0.5:0.1:3"], "start must be below stop"),
        (["--visibility", "3,four"], "--visibility: 'four' is not a number"),
        (["--seeds", "0"], "--seeds: the number of seeds must be at least 1"),
        (["--set", "coverage.p_failur=0,0.1"], "did you mean 'coverage.p_failure'"),
        (["--set", "nosuch.key=1"], "--set nosuch.key: unknown scenario parameter"),
        (["--set", "coverage.rules=thesis,best"], "coverage.rules: expected 'swarmphys' or 'thesis'"),
        (["--set", "coverage.max_robots=10.5"], "is not an integer"),
        (["--run-timeout", "0"], "--run-timeout: must be a positive"),
        (["--video-every", "0"], "--video-every: must be at least 1"),
        (["--workers", "0"], "--workers: must be at least 1"),
        (["--workers", "2", "--scheduler", "tcp://127.0.0.1:9"], "--workers: only for a LocalCluster"),
    ],
)
def test_bad_input_is_one_line_exit_2(
    tiny: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    out = tmp_path / "sw"
    assert main(["sweep", str(tiny), "--out", str(out), "--quiet", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    if "--scheduler" not in args:
        assert not out.exists()  # refused before anything was written


def test_unusable_out_folders_are_refused(
    tiny: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    base = ["sweep", str(tiny), "--radius", "0.1", "--quiet", "--no-plots"]
    assert main([*base, "--out", str(blocker)]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err
    assert main([*base, "--out", str(blocker / "sub")]) == 2
    assert "cannot write there" in capsys.readouterr().err
    # a folder that holds a sweep: not without --resume, and not another sweep with it
    done = tmp_path / "done"
    (done / "results.csv").parent.mkdir()
    (done / "results.csv").write_text("radius\n")
    (done / "sweep.json").write_text(json.dumps({"format": "swarmphys-sweep/1", "scenario": "tiny"}))
    assert main([*base, "--out", str(done)]) == 2
    assert "already holds a sweep" in capsys.readouterr().err
    assert main([*base, "--out", str(done), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "holds a different sweep" in err and len(err.strip().splitlines()) == 1
    assert (done / "results.csv").read_text() == "radius\n"


def test_an_unreachable_scheduler_is_one_line_exit_2(tiny: Path, tmp_path: Path, capsys) -> None:
    import dask

    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        code = main(["sweep", str(tiny), "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and "--scheduler tcp://127.0.0.1:9: cannot connect" in err
    assert len(err.strip().splitlines()) == 1
